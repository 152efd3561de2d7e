"""Reading input files safely: regular files only, bounded size, UTF-8, bounded nesting.

Every file the package reads from a user (task files, design files, study manifests and
run records, convergence logs) goes through :func:`read_text` and then :func:`parse_json`
or :func:`parse_yaml`, which refuse what would block, exhaust memory or overflow the
stack: FIFOs and devices (a read would wait forever), files over the ``file_size`` limit,
bytes that are not UTF-8, nesting deeper than the ``depth`` limit, YAML alias bombs.
Problems raise :class:`InputError` (one line, no file name: callers add theirs).

YAML is read as YAML 1.2 reads numbers: ``1e-5`` is a float; ``1:30`` (a YAML 1.1
sexagesimal 90), ``0o17``/``017``, ``0x1f`` and ``1_000`` are not numbers (they stay
strings, which validation then reports); ``2024-01-01`` stays a string too; only
``true``/``false`` are booleans (``yes``, ``no``, ``on`` and ``off``, YAML 1.1's, stay
strings). Duplicate keys are an error.
"""

from __future__ import annotations

import json
import os
import re
import stat
from pathlib import Path
from typing import Any

import yaml

from .errors import SGRError
from .validation import limit, limit_hint

__all__ = ["YAML_EXPONENT_FLOAT", "YAML_FLOAT", "YAML_INT", "InputError", "YamlLoader",
           "parse_json", "parse_yaml", "read_text", "yaml_message"]


class InputError(SGRError, ValueError):
    """A file that cannot be read or parsed safely (the message names no file)."""


# ----------------------------------------------------------------------------- files

def read_text(path: str | os.PathLike[str]) -> str:
    """The text of a regular UTF-8 file of at most the ``file_size`` limit.

    Opened without blocking (a FIFO, a device or a socket is refused without waiting for
    a writer). Raises :class:`InputError` whose message is the reason (callers say
    "cannot read FILE: <reason>").
    """
    flags = os.O_RDONLY | getattr(os, "O_NONBLOCK", 0) | getattr(os, "O_CLOEXEC", 0)
    try:
        fd = os.open(path, flags)
    except OSError as exc:
        raise InputError(exc.strerror or str(exc)) from None
    try:
        st = os.fstat(fd)
        if stat.S_ISDIR(st.st_mode):
            raise InputError("it is a folder, not a file")
        if not stat.S_ISREG(st.st_mode):
            raise InputError("it is not a regular file (a FIFO, a device or a socket)")
        max_bytes = limit("file_size")
        if st.st_size > max_bytes:
            raise InputError(f"it is {st.st_size} bytes, more than {max_bytes} "
                             f"({limit_hint('file_size')})")
        with os.fdopen(fd, "rb", closefd=True) as fh:
            fd = -1
            data = fh.read(max_bytes + 1)
    except OSError as exc:
        raise InputError(exc.strerror or str(exc)) from None
    finally:
        if fd >= 0:
            os.close(fd)
    if len(data) > max_bytes:
        raise InputError(f"it is more than {max_bytes} bytes ({limit_hint('file_size')})")
    if b"\x00" in data:
        raise InputError("it is not a text file (it contains NUL bytes: a binary file?)")
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise InputError(f"it is not UTF-8 text (byte {exc.start} is "
                         f"{data[exc.start]:#04x}); save it as UTF-8") from None


def is_regular_file_or_absent(path: Path) -> bool:
    """True if ``path`` does not exist or is a regular file (writing it cannot block)."""
    try:
        st = path.stat()
    except OSError:
        return True
    return stat.S_ISREG(st.st_mode)


# ----------------------------------------------------------------------------- JSON

_JSON_TOKEN = re.compile(r'"(?:[^"\\]|\\.)*"|[\[\]{}]', re.DOTALL)


def _json_depth_error(text: str) -> json.JSONDecodeError | None:
    """A JSONDecodeError at the first bracket nested deeper than the ``depth`` limit."""
    max_depth = limit("depth")
    if text.count("[") + text.count("{") <= max_depth:
        return None
    depth = 0
    for m in _JSON_TOKEN.finditer(text):
        c = m.group()
        if c in "[{":
            depth += 1
            if depth > max_depth:
                return json.JSONDecodeError(
                    f"nested deeper than {max_depth} levels ({limit_hint('depth')})", text,
                    m.start())
        elif c in "]}":
            depth -= 1
    return None


def _no_duplicates(pairs: list[tuple[str, Any]]) -> dict[str, Any]:
    out: dict[str, Any] = {}
    for k, v in pairs:
        if k in out:
            raise ValueError(f"duplicate key {k!r}")
        out[k] = v
    return out


def parse_json(text: str) -> Any:
    """``json.loads`` with the nesting checked first and duplicate keys refused.

    Raises:
        json.JSONDecodeError: malformed or too deeply nested (``msg``, ``lineno``,
            ``colno`` say what and where).
        ValueError: a duplicate key, or an integer of more digits than Python converts.
    """
    err = _json_depth_error(text)
    if err is not None:
        raise err
    return json.loads(text, object_pairs_hook=_no_duplicates, parse_int=_parse_int)


def _parse_int(text: str) -> int:
    if len(text) > MAX_DIGITS:
        raise ValueError(f"an integer of {len(text)} digits")
    return int(text)


# ----------------------------------------------------------------------------- YAML

#: YAML 1.2's float without a dot, e.g. ``1e-5`` (YAML 1.1 needs ``1.0e-5``).
YAML_EXPONENT_FLOAT = re.compile(r"^[-+]?[0-9][0-9_]*(?:\.[0-9_]*)?[eE][-+]?[0-9]+$")
YAML_INT = re.compile(r"^[-+]?(?:0|[1-9][0-9]*)$")  # no leading zeros, as in JSON
#: Integers of more digits are refused by the readers (Python converts at most 4300).
MAX_DIGITS = 4000
YAML_FLOAT = re.compile(r"""^(?:[-+]?(?:[0-9]+\.[0-9]*|\.[0-9]+)(?:[eE][-+]?[0-9]+)?
                        |[-+]?[0-9]+[eE][-+]?[0-9]+
                        |[-+]?\.(?:inf|Inf|INF)
                        |\.(?:nan|NaN|NAN))$""", re.VERBOSE)
#: YAML 1.2's booleans: ``yes``, ``no``, ``on`` and ``off`` (YAML 1.1 booleans) stay strings.
YAML_BOOL = re.compile(r"^(?:true|True|TRUE|false|False|FALSE)$")
_INT_TAG, _FLOAT_TAG = "tag:yaml.org,2002:int", "tag:yaml.org,2002:float"
_BOOL_TAG = "tag:yaml.org,2002:bool"
_DROPPED_TAGS = (_INT_TAG, _FLOAT_TAG, _BOOL_TAG, "tag:yaml.org,2002:timestamp")


class YamlLoader(yaml.SafeLoader):
    """SafeLoader with YAML 1.2 numbers and booleans, no duplicate keys and bounded
    aliases / depth."""

    yaml_implicit_resolvers = {
        first: [(tag, rx) for tag, rx in resolvers if tag not in _DROPPED_TAGS]
        for first, resolvers in yaml.SafeLoader.yaml_implicit_resolvers.items()
    }

    def __init__(self, stream: Any) -> None:
        super().__init__(stream)
        self._depth = 0
        self._aliases = 0
        self._nodes = 0

    def compose_node(self, parent: Any, index: Any) -> Any:
        self._nodes += 1
        if self._nodes > limit("yaml_nodes"):  # PyYAML composes some 10^5 values a second
            raise yaml.composer.ComposerError(
                None, None, f"more than {limit('yaml_nodes')} values "
                f"({limit_hint('yaml_nodes')})", self.peek_event().start_mark)
        if self.check_event(yaml.AliasEvent):
            self._aliases += 1
            if self._aliases > limit("yaml_aliases"):
                event = self.peek_event()
                raise yaml.composer.ComposerError(
                    None, None, f"more than {limit('yaml_aliases')} aliases "
                    f"({limit_hint('yaml_aliases')})", event.start_mark)
        nests = self.check_event(yaml.SequenceStartEvent, yaml.MappingStartEvent)
        self._depth += nests  # lists and mappings count, as in JSON
        try:
            if self._depth > limit("depth"):
                event = self.peek_event()
                raise yaml.composer.ComposerError(
                    None, None, f"nested deeper than {limit('depth')} levels "
                    f"({limit_hint('depth')})", event.start_mark)
            return super().compose_node(parent, index)
        finally:
            self._depth -= nests

    def construct_mapping(self, node: yaml.MappingNode, deep: bool = False) -> dict:
        seen: set[Any] = set()
        for key_node, _ in node.value:
            if key_node.tag == "tag:yaml.org,2002:merge":
                continue
            key = self.construct_object(key_node, deep=deep)
            try:
                dup = key in seen
                seen.add(key)
            except TypeError:  # unhashable key: let the base class report it
                break
            if dup:
                raise yaml.constructor.ConstructorError(
                    "while constructing a mapping", node.start_mark,
                    f"found duplicate key {key!r}", key_node.start_mark)
        return super().construct_mapping(node, deep=deep)

    def construct_yaml_int(self, node: yaml.ScalarNode) -> int:
        value = self.construct_scalar(node)
        if not YAML_INT.match(value):
            raise yaml.constructor.ConstructorError(
                None, None, f"{value[:40]!r} is not a decimal integer", node.start_mark)
        if len(value) > MAX_DIGITS:
            raise yaml.constructor.ConstructorError(
                None, None, f"an integer of {len(value)} digits", node.start_mark)
        return int(value)

    def construct_yaml_float(self, node: yaml.ScalarNode) -> float:
        value = self.construct_scalar(node)
        if not YAML_FLOAT.match(value):
            raise yaml.constructor.ConstructorError(
                None, None, f"{value!r} is not a number", node.start_mark)
        return super().construct_yaml_float(node)


YamlLoader.add_implicit_resolver(_BOOL_TAG, YAML_BOOL, list("tTfF"))
YamlLoader.add_implicit_resolver(_INT_TAG, YAML_INT, list("-+0123456789"))
YamlLoader.add_implicit_resolver(_FLOAT_TAG, YAML_FLOAT, list("-+0123456789."))
YamlLoader.add_constructor(_INT_TAG, YamlLoader.construct_yaml_int)
YamlLoader.add_constructor(_FLOAT_TAG, YamlLoader.construct_yaml_float)


def _check_expanded(root: Any) -> None:
    """Refuse a node graph whose aliases expand beyond the ``yaml_nodes`` or ``depth``
    limits, or refer to themselves (iterative, memoised: linear in the composed graph)."""
    max_nodes, max_depth = limit("yaml_nodes"), limit("depth")
    size: dict[int, int] = {}
    depth: dict[int, int] = {}
    stack: list[tuple[Any, bool]] = [(root, False)]
    active: set[int] = set()
    while stack:
        node, done = stack.pop()
        key = id(node)
        if done:
            active.discard(key)
            kids = _children(node)
            size[key] = 1 + sum(size[id(k)] for k in kids)
            depth[key] = (not isinstance(node, yaml.ScalarNode)) + max(
                (depth[id(k)] for k in kids), default=0)  # lists and mappings count
            if size[key] > max_nodes:
                raise yaml.composer.ComposerError(
                    None, None, f"expands to more than {max_nodes} values through its "
                    f"aliases ({limit_hint('yaml_nodes')})",
                    node.start_mark)
            if depth[key] > max_depth:
                raise yaml.composer.ComposerError(
                    None, None, f"nests deeper than {max_depth} levels through its aliases "
                    f"({limit_hint('depth')})", node.start_mark)
            continue
        if key in size:
            continue
        if key in active:
            raise yaml.composer.ComposerError(None, None, "an alias refers to the list or "
                                              "mapping it is in", node.start_mark)
        active.add(key)
        stack.append((node, True))
        stack.extend((k, False) for k in _children(node) if id(k) not in size)


def _children(node: Any) -> list[Any]:
    if isinstance(node, yaml.SequenceNode):
        return list(node.value)
    if isinstance(node, yaml.MappingNode):
        return [n for pair in node.value for n in pair]
    return []


def parse_yaml(text: str) -> Any:
    """One YAML document with :class:`YamlLoader` (aliases, depth and size bounded).

    Raises:
        yaml.YAMLError: malformed, or beyond a limit (``problem`` and ``problem_mark``
            say what and where).
    """
    loader = YamlLoader(text)
    try:
        node = loader.get_single_node()
        if node is None:
            return None
        _check_expanded(node)
        return loader.construct_document(node)
    finally:
        loader.dispose()


def yaml_message(exc: yaml.YAMLError) -> str:
    """One line: what went wrong and where (1-based line and column)."""
    mark = getattr(exc, "problem_mark", None)
    what = getattr(exc, "problem", None) or str(exc)
    context = getattr(exc, "context", None)
    msg = f"{context}, {what}" if context else str(what)
    if mark is not None:
        msg += f" at line {mark.line + 1}, column {mark.column + 1}"
    return " ".join(msg.split())
