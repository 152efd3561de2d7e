"""Reading and writing task files (YAML or JSON, the same schema; docs/task_files.md).

Floats are written with ``repr`` precision, so ``load_task(save_task(t, p)) == t`` exactly.
"""

from __future__ import annotations

import json
import os
from pathlib import Path
from typing import Any, Literal

import yaml

from ..core._atomic import write_text_atomic
from ..core.errors import TaskError
from ..core.readers import (
    YAML_EXPONENT_FLOAT,
    YAML_FLOAT,
    YAML_INT,
    InputError,
    parse_json,
    parse_yaml,
    read_text,
    yaml_message,
)
from .model import Task
from .schema import task_from_dict, task_to_dict

__all__ = ["load_task", "save_task", "dumps_task", "loads_task", "task_format"]

Format = Literal["yaml", "json"]
_SUFFIXES: dict[str, Format] = {".yaml": "yaml", ".yml": "yaml", ".json": "json"}


class _Dumper(yaml.SafeDumper):
    """SafeDumper writing lists/mappings of scalars in flow style ([1.0, 2.0])."""


# The dumper knows the reader's number forms too, so it quotes strings such as "1e5" or
# "-.5" that the reader would take for numbers.
_Dumper.add_implicit_resolver("tag:yaml.org,2002:float", YAML_EXPONENT_FLOAT,
                              list("-+0123456789"))
_Dumper.add_implicit_resolver("tag:yaml.org,2002:float", YAML_FLOAT, list("-+0123456789."))
_Dumper.add_implicit_resolver("tag:yaml.org,2002:int", YAML_INT, list("-+0123456789"))


def _flat(values: Any) -> bool:
    return all(isinstance(v, (int, float, str, bool)) or v is None for v in values)


def _represent_str(dumper: yaml.SafeDumper, v: str) -> yaml.ScalarNode:
    # line breaks YAML knows beyond \n (NEL, LS, PS) survive only escaped, in double quotes
    style = '"' if any(c in v for c in "\x85\u2028\u2029") else None
    return dumper.represent_scalar("tag:yaml.org,2002:str", v, style=style)


_Dumper.add_representer(str, _represent_str)
_Dumper.add_representer(
    list, lambda d, v: d.represent_sequence("tag:yaml.org,2002:seq", v, flow_style=_flat(v)))
_Dumper.add_representer(
    dict, lambda d, v: d.represent_mapping("tag:yaml.org,2002:map", v.items(),
                                           flow_style=_flat(v.values())))


def task_format(path: str | os.PathLike[str]) -> Format:
    """'yaml' or 'json' from the file suffix (.yaml, .yml, .json)."""
    fmt = _SUFFIXES.get(Path(path).suffix.lower())
    if fmt is None:
        raise TaskError([f"unsupported file suffix {Path(path).suffix!r} "
                         f"(expected one of {sorted(_SUFFIXES)})"], source=str(path))
    return fmt


def dumps_task(task: Task, fmt: Format = "yaml") -> str:
    """The task file text (YAML or JSON) of a validated task."""
    d = task_to_dict(task)
    if fmt == "json":
        return json.dumps(d, indent=2, allow_nan=False) + "\n"
    if fmt == "yaml":
        return yaml.dump(d, Dumper=_Dumper, sort_keys=False, allow_unicode=True, width=4096)
    raise ValueError(f"fmt: expected 'yaml' or 'json', got {fmt!r}")


def loads_task(text: str, fmt: Format = "yaml", source: str | None = None) -> Task:
    """Parse task file text; ``source`` (e.g. a file name) is named in errors."""
    if fmt not in ("yaml", "json"):
        raise ValueError(f"fmt: expected 'yaml' or 'json', got {fmt!r}")
    try:
        data = parse_json(text) if fmt == "json" else parse_yaml(text)
    except json.JSONDecodeError as exc:
        raise TaskError([f"malformed JSON: {exc.msg} at line {exc.lineno}, "
                         f"column {exc.colno}"], source=source) from None
    except yaml.YAMLError as exc:
        raise TaskError([f"malformed YAML: {yaml_message(exc)}"], source=source) from None
    except ValueError as exc:  # a duplicate JSON key, too many digits
        raise TaskError([f"malformed {fmt.upper()}: {exc}"], source=source) from None
    try:
        return task_from_dict(data)
    except TaskError as exc:
        raise TaskError(exc.problems, source=source) from None


def load_task(path: str | os.PathLike[str]) -> Task:
    """Read and validate a task file (.yaml/.yml or .json).

    Raises:
        TaskError: naming the file, if it cannot be read, is malformed or invalid.
    """
    fmt = task_format(path)
    try:
        text = read_text(path)
    except InputError as exc:
        raise TaskError([f"cannot read the file: {exc}"], source=str(path)) from None
    return loads_task(text, fmt, source=str(path))


def save_task(task: Task, path: str | os.PathLike[str]) -> Path:
    """Validate ``task`` and write it to ``path`` (format by suffix); return the path."""
    fmt = task_format(path)
    text = dumps_task(task, fmt)
    return write_text_atomic(path, text)  # the old file or the whole new one
