"""The validation module and the safe readers: typed checks, limits, escaping, parsing.

Property-based where the family is open-ended: random values of random types and nesting
depths never end in anything but the one error class with a field path; random nesting
depths parse or are refused without a RecursionError; sizes around the limits.
"""

from __future__ import annotations

import json
import math
import string

import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from pymoo_sgr.core.errors import SGRError, TaskError
from pymoo_sgr.core.readers import InputError, parse_json, parse_yaml, read_text
from pymoo_sgr.core.validation import LIMITS, LIMITS_ENV, Problems, escape, limit, show
from pymoo_sgr.task import Target, Task, box_around, loads_task, task_from_dict, wall

# ----------------------------------------------------------------------------- values

#: JSON-like values of any type and nesting (what a task file can hold), plus the Python
#: values a hand-built dict can hold.
_scalars = (st.none() | st.booleans() | st.integers() | st.integers(-10**400, 10**400)
            | st.floats() | st.text(max_size=8) | st.binary(max_size=4)
            | st.sampled_from([float("nan"), float("inf"), -0.0, "1:30", "no"])
            | st.builds(lambda: 10**5000))  # more digits than Python prints
values = st.recursive(_scalars, lambda kids: st.lists(kids, max_size=4)
                      | st.dictionaries(st.text(max_size=6), kids, max_size=4)
                      | st.tuples(kids, kids), max_leaves=20)
_TASK_KEYS = ["version", "name", "description", "n_links", "length_bounds", "angle_bounds",
              "first_joint_fixed", "first_joint_angle", "home_base", "z_limits", "targets",
              "obstacles"]


@settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.dictionaries(st.sampled_from(_TASK_KEYS) | st.text(max_size=5), values,
                       max_size=8) | values)
def test_any_value_is_a_task_or_one_task_error(data):
    try:
        task_from_dict(data)
    except TaskError as exc:
        assert exc.problems
        for prob in exc.problems:  # each names its field (or the top level) and is short
            assert ": " in prob and "\x1b" not in prob and len(prob) < 600, prob


@settings(max_examples=200, deadline=None)
@given(st.sampled_from(["targets", "obstacles", "home_base", "angle_bounds"]), values)
def test_any_value_in_a_nested_field_names_that_field(key, value):
    d = {"version": 1, "targets": [{"position": [100, 0, 100]}], key: value}
    try:
        task_from_dict(d)
    except TaskError as exc:
        assert all(p.split(":")[0].split(".")[0].split("[")[0] in (key, "targets",
                                                                    "home_base", "task")
                   for p in exc.problems), exc.problems


@given(values)
def test_show_is_short_escaped_and_never_fails(v):
    s = show(v)
    assert len(s) <= 80 and s.isprintable()


@given(st.text())
def test_escape_leaves_no_control_character(text):
    out = escape(text)
    assert all(c.isprintable() or c == " " or not (ord(c) < 32 or 0x7f <= ord(c) < 0xa0)
               for c in out)
    assert "\x1b" not in out and "\n" not in out
    if text.isprintable():
        assert out == text


# ----------------------------------------------------------------------------- checks

_NOT_BOOLS = st.one_of(st.integers(), st.floats(), st.text(), st.none(),
                       st.sampled_from(["no", "false", "yes", 0, 1, "True"]))


@given(_NOT_BOOLS)
def test_only_true_and_false_are_booleans(v):
    p = Problems()
    assert p.boolean("flag", v) is None
    assert p.items == [f"flag: expected true or false, got {show(v)}"]


@given(st.one_of(st.booleans(), st.text(), st.none(), st.floats(allow_nan=True),
                 st.integers(-10**400, 10**400)))
def test_numbers_are_finite_reals_within_their_limit(v):
    p = Problems()
    got = p.number("x", v, magnitude="coordinate")
    ok = (not isinstance(v, (bool, str)) and v is not None and math.isfinite(float(v)
          if not isinstance(v, int) or abs(v) < 10**300 else math.inf)
          and abs(v) <= limit("coordinate"))
    assert (got is not None) == ok and (got is None) == bool(p.items)
    if got is not None:
        assert isinstance(got, float) and got == v


@given(st.integers(-10**30, 10**30) | st.floats() | st.booleans())
def test_integers_have_bounds_and_no_bools(v):
    p = Problems()
    got = p.integer("n", v, 2, 1000, integral_float=True)
    if isinstance(v, bool) or not (isinstance(v, int) or (math.isfinite(v)
                                                          and float(v).is_integer())):
        assert got is None
    else:
        assert (got is not None) == (2 <= v <= 1000)


def test_first_raises_at_once_with_the_callers_class():
    class MyError(SGRError):
        pass

    p = Problems(lambda probs: MyError(probs[0]), first=True)
    with pytest.raises(MyError, match="R: expected a finite number, got 'x'"):
        p.number("R", "x")


def test_unknown_keys_say_did_you_mean():
    p = Problems()
    p.keys("targets[0]", {"positon": 1}, ("position",), ("orientation",))
    assert p.items == ["targets[0].positon: unknown key (did you mean 'position'?)",
                       "targets[0].position: missing required key"]


# ----------------------------------------------------------------------------- limits

def test_limits_are_overridable_and_checked(monkeypatch):
    d = {"version": 1, "n_links": 2000, "targets": [{"position": [100, 0, 100]}]}
    with pytest.raises(TaskError, match=r"n_links: expected an integer <= 1000 .*"
                                        f"{LIMITS_ENV}=links="):
        task_from_dict(d)
    monkeypatch.setenv(LIMITS_ENV, "links=5000, coordinate=1e7")
    assert task_from_dict(d).n_links == 2000
    assert limit("coordinate") == 1e7 and limit("links") == 5000
    for bad in ("links", "links=0", "links=2.5", "colour=3", "links=nan"):
        monkeypatch.setenv(LIMITS_ENV, bad)
        with pytest.raises(SGRError, match=LIMITS_ENV):
            limit("links")


def test_every_limit_is_documented():
    from pathlib import Path

    docs = (Path(__file__).parents[1] / "docs" / "task_files.md").read_text(encoding="utf-8")
    for name, lim in LIMITS.items():
        assert f"`{name}`" in docs, name
        assert f"{lim.value:g}" in docs.replace(",", "").replace(" ", "") or \
            f"{int(lim.value)}" in docs.replace(",", "").replace(" ", ""), name


@settings(max_examples=40, deadline=None)
@given(st.integers(1, 10**9), st.floats(1e-6, 1e6), st.floats(1e-9, 1e3))
def test_walls_are_refused_before_their_cylinders_are_made(length, spacing, radius):
    try:
        cyls = wall((0, 0), (min(length, 10**6), 0), radius=radius, height=1.0,
                    spacing=spacing)
    except TaskError as exc:
        assert "more than 500 cylinders" in str(exc) or "count" in str(exc)
    else:
        assert len(cyls) <= limit("cylinders") + 1


def test_box_walls_share_the_limit():
    with pytest.raises(TaskError, match="spacing: a wall of length"):
        box_around((0, 0), half_size=1000, radius=0.5, height=1, spacing=0.5)


@pytest.mark.parametrize(("n", "ok"), [(100, True), (101, False)])
def test_target_count_limit(n, ok):
    d = {"version": 1, "n_links": 4,
         "targets": [{"position": [100 + i, 0, 100]} for i in range(n)]}
    if ok:
        assert task_from_dict(d).n_targets == n
    else:
        with pytest.raises(TaskError, match="targets: has 101 targets, more than 100"):
            task_from_dict(d)


def test_validate_task_applies_the_same_limits():
    t = Task(targets=(Target((1e7, 0.0, 0.0)),), n_links=5000)
    with pytest.raises(TaskError) as info:
        from pymoo_sgr.task import validate_task

        validate_task(t)
    assert {p.split(":")[0] for p in info.value.problems} == {"n_links",
                                                             "targets[0].position"}


# ----------------------------------------------------------------------------- parsing

@settings(max_examples=30, deadline=None)
@given(st.integers(1, 3000), st.sampled_from(["[", "{\"a\": "]))
def test_json_nesting_is_checked_before_parsing(depth, opener):
    closer = "]" if opener == "[" else "}"
    text = opener * depth + "1" + closer * depth
    if depth <= limit("depth"):
        parse_json(text)
    else:
        with pytest.raises(json.JSONDecodeError, match="nested deeper than 64"):
            parse_json(text)


@settings(max_examples=30, deadline=None)
@given(st.integers(1, 3000), st.booleans())
def test_yaml_nesting_is_checked_before_composing(depth, flow):
    text = ("[" * depth + "1" + "]" * depth) if flow else "".join(
        "  " * i + "- \n" for i in range(depth)) + "  " * depth + "- 1\n"
    if depth <= limit("depth") - 1:
        parse_yaml(text)
    elif depth > limit("depth"):
        with pytest.raises(yaml.YAMLError, match="nested deeper than 64"):
            parse_yaml(text)


def test_brackets_inside_strings_do_not_count():
    text = json.dumps({"name": "[" * 500, "x": [[1]]})
    assert parse_json(text)["x"] == [[1]]


@pytest.mark.parametrize(("text", "value"), [
    ("1:30", "1:30"), ("020", "020"), ("0x14", "0x14"), ("0o17", "0o17"), ("1_000", "1_000"),
    ("2024-01-01", "2024-01-01"), ("1e5", 1e5), ("-1.5E-3", -1.5e-3), (".5", 0.5),
    ("20", 20), ("-0", 0), ("yes", "yes"), ("true", True), ("null", None), (".inf", math.inf),
])
def test_yaml_reads_numbers_and_booleans_as_yaml_1_2(text, value):
    assert parse_yaml(f"v: {text}\n")["v"] == value


@pytest.mark.parametrize("text", ["!!int 1:30", "!!float 1_0.5", "!!int 0x1f"])
def test_explicit_tags_follow_the_same_rules(text):
    with pytest.raises(yaml.YAMLError, match="not a"):
        parse_yaml(f"v: {text}\n")


@settings(max_examples=40, deadline=None)
@given(st.text(alphabet=string.printable + "\x1b\u2028é", max_size=12))
def test_names_round_trip_through_yaml_and_json(name):
    from pymoo_sgr.task import dumps_task, paper_task
    from pymoo_sgr.task.model import Task as T

    t = T(**{**paper_task(1).__dict__, "name": name})
    for fmt in ("yaml", "json"):
        assert loads_task(dumps_task(t, fmt), fmt).name == name


def test_yaml_aliases_are_bounded():
    few = "a: &a [1, 2]\nb: [*a, *a]\n"
    assert parse_yaml(few)["b"] == [[1, 2], [1, 2]]
    many = "a: &a 1\nb: [" + ", ".join(["*a"] * 101) + "]\n"
    with pytest.raises(yaml.YAMLError, match="more than 100 aliases"):
        parse_yaml(many)


def test_read_text_refuses_what_would_block_or_is_not_text(tmp_path):
    import os

    fifo = tmp_path / "f"
    os.mkfifo(fifo)
    with pytest.raises(InputError, match="not a regular file"):
        read_text(fifo)
    with pytest.raises(InputError, match="folder"):
        read_text(tmp_path)
    (tmp_path / "b").write_bytes(b"\xff\xfe")
    with pytest.raises(InputError, match="not UTF-8"):
        read_text(tmp_path / "b")
    with pytest.raises(InputError, match="No such file"):
        read_text(tmp_path / "none")


@pytest.mark.parametrize("word", ["yes", "no", "on", "off", "Yes", "NO"])
def test_yaml_1_1_booleans_stay_strings(word):
    """Only true/false are booleans (YAML 1.2): `first_joint_fixed: yes` is an error, not
    True, and a name `NO` is the string "NO"."""
    from pymoo_sgr.core.readers import parse_yaml

    assert parse_yaml(f"a: {word}\n") == {"a": word}
    d = {"version": 1, "targets": [{"position": [10, 0, 100]}]}
    text = yaml.safe_dump(d) + f"first_joint_fixed: {word}\nname: {word}\n"
    with pytest.raises(TaskError, match=f"first_joint_fixed: expected true or false, got '{word}'"):
        loads_task(text)
