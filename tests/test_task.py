"""Tests of pymoo_sgr.task: schema, validation, file I/O, builders, the paper's tasks."""

from __future__ import annotations

import copy
import json
import math
import pickle
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from pymoo_sgr.core.errors import SGRError
from pymoo_sgr.model.geometry import approach_direction
from pymoo_sgr.task import (
    SCHEMA_VERSION,
    Cylinder,
    HomeBase,
    Target,
    Task,
    TaskError,
    box_around,
    dumps_task,
    load_task,
    loads_task,
    paper_task,
    paper_tasks,
    resolve_task,
    save_task,
    task_from_dict,
    task_to_dict,
    validate_task,
    wall,
    wall_with_hole,
)

REFERENCE = json.loads((Path(__file__).parent / "data" / "tasks.json").read_text())["tasks"]


def base_dict() -> dict:
    """A small valid task in dict form."""
    return {
        "version": 1,
        "name": "t",
        "targets": [
            {"position": [100, 0, 100], "orientation": [0, 30]},
            {"position": [50, 50, 120]},
        ],
        "obstacles": [{"x": 60, "y": 0, "z_base": 150, "radius": 10, "height": 100}],
    }


def problems_of(d: dict) -> list[str]:
    with pytest.raises(TaskError) as info:
        task_from_dict(d)
    assert str(info.value).count("\n") == len(info.value.problems)  # one line per problem
    return info.value.problems


def assert_problem(d: dict, field: str, *words: str) -> None:
    """Exactly one problem names ``field`` (as its path) and contains ``words``."""
    probs = problems_of(d)
    hits = [p for p in probs if p.startswith(field + ":")]
    assert len(hits) == 1, probs
    for w in words:
        assert w in hits[0], hits[0]


# ------------------------------------------------------------------------------ round trips

def test_base_dict_is_valid_and_defaults_match_dataclass():
    t = task_from_dict(base_dict())
    default = Task(targets=())
    for f in ("n_links", "length_bounds", "angle_bounds_x", "angle_bounds_y",
              "first_joint_fixed", "first_joint_angle", "home_base", "z_limits", "description"):
        assert getattr(t, f) == getattr(default, f)
    assert t.targets[1] == Target((50.0, 50.0, 120.0))
    assert all(isinstance(v, float) for v in t.targets[0].position)


@pytest.mark.parametrize("suffix", [".yaml", ".yml", ".json"])
def test_file_round_trip(tmp_path, suffix):
    t = Task(
        targets=(Target((1.0 / 3.0, -0.1, 1e-7), (12.5, -0.0),
                        tuple((np.array([1.0 / 3.0, -0.1, 1e-7])
                               - 1e3 / 3.0 * approach_direction((12.5, -0.0))).tolist())),
                 Target((5.0, 6.0, 7.0))),
        obstacles=(Cylinder(100.1, 0.2, 150.0, 1.0 / 7.0, 33.3),),
        name="yes", description="a: b # not a comment",
        n_links=7, length_bounds=(1e-3, 70.5), angle_bounds_x=(-10.0, 20.0),
        angle_bounds_y=(-179.9, 179.9), first_joint_fixed=False,
        first_joint_angle=(0.5, -0.5), home_base=HomeBase((0.0, 0.0, 2.0), (1.0, 2.0)),
        z_limits=(-20.25, 150.0),
    )
    path = save_task(t, tmp_path / f"task{suffix}")
    back = load_task(path)
    assert back == t
    assert task_to_dict(back) == task_to_dict(t)
    assert math.copysign(1.0, back.targets[0].orientation[1]) == -1.0  # -0.0 kept


def test_dict_round_trip_and_schema_forms():
    d = base_dict()
    d["angle_bounds"] = {"x": [-30, 30], "y": [-45, 45]}
    d["first_joint_angle"] = [1, 2]
    t = task_from_dict(d)
    assert t.angle_bounds_x == (-30.0, 30.0) and t.angle_bounds_y == (-45.0, 45.0)
    assert t.first_joint_angle == (1.0, 2.0)
    out = task_to_dict(t)
    assert out["version"] == SCHEMA_VERSION
    assert out["angle_bounds"] == {"x": [-30.0, 30.0], "y": [-45.0, 45.0]}
    assert out["first_joint_angle"] == [1.0, 2.0]
    assert task_from_dict(out) == t
    # equal axes collapse to the short forms
    short = task_to_dict(task_from_dict(base_dict()))
    assert short["angle_bounds"] == [-45.0, 45.0] and short["first_joint_angle"] == 0.0


def test_yaml_reads_exponent_floats_without_dot():
    t = loads_task("version: 1\ntargets: [{position: [1e2, 1E-1, 5]}]\n")
    assert t.targets[0].position == (100.0, 0.1, 5.0)


def test_yaml_and_json_text_agree():
    t = paper_task(3)
    assert loads_task(dumps_task(t, "json"), "json") == loads_task(dumps_task(t, "yaml")) == t


# ---------------------------------------------------------------------------- paper tasks

def _ref_task(k: int) -> dict:
    return REFERENCE[k - 1]


@pytest.mark.parametrize("k", [1, 2, 3])
def test_paper_task_exact(k):
    ref, t = _ref_task(k), paper_task(k)
    assert t.name == ref["name"] == f"paper-task-{k}"
    assert t.n_links == ref["n_links"]
    assert t.length_bounds == tuple(ref["length_bounds"])
    assert t.angle_bounds_x == t.angle_bounds_y == tuple(ref["angle_bounds"])
    assert t.first_joint_fixed is ref["first_joint_fixed"]
    assert t.first_joint_angle == (ref["first_joint_angle"],) * 2
    assert t.home_base.position == tuple(ref["home_base"]["position"])
    assert t.home_base.orientation == tuple(ref["home_base"]["orientation"])
    assert t.z_limits == tuple(ref["z_limits"])
    assert len(t.targets) == len(ref["targets"])
    for tg, rt in zip(t.targets, ref["targets"], strict=True):
        # bit-exact: compare the float's hex form
        for got, want in ((tg.position, rt["position"]), (tg.orientation, rt["orientation"]),
                          (tg.segment_end, rt["segment_end"])):
            assert [float(v).hex() for v in got] == [float(v).hex() for v in want]
    assert len(t.obstacles) == len(ref["obstacles"])
    for c, rc in zip(t.obstacles, ref["obstacles"], strict=True):
        assert [getattr(c, k).hex() for k in rc] == [float(v).hex() for v in rc.values()]


def test_paper_task_spellings_and_cache():
    assert paper_task("paper:2") is paper_task(2) is paper_task("2") is paper_task("paper-task-2")
    assert resolve_task("paper:1") == paper_task(1)
    assert [t.n_targets for t in paper_tasks()] == [2, 4, 8]
    with pytest.raises(TaskError, match="paper task"):
        paper_task(4)
    with pytest.raises(TaskError, match="paper task"):
        paper_task("paper:0")


def test_resolve_task_path_and_task(tmp_path):
    p = save_task(paper_task(2), tmp_path / "t2.json")
    assert resolve_task(p) == resolve_task(str(p)) == paper_task(2)
    assert resolve_task(paper_task(1)) == paper_task(1)
    with pytest.raises(TaskError, match="no such task file"):
        resolve_task(tmp_path / "missing.yaml")


# ----------------------------------------------------------------------------- validation

def test_error_type_and_message_lines():
    d = base_dict()
    d["n_links"] = 1
    d["z_limits"] = [5, 5]
    with pytest.raises(ValueError) as info:  # TaskError is a ValueError and an SGRError
        task_from_dict(d)
    err = info.value
    assert isinstance(err, TaskError) and isinstance(err, SGRError)
    assert len(err.problems) == 2
    assert str(err).splitlines()[1:] == ["  " + p for p in err.problems]
    again = pickle.loads(pickle.dumps(err))
    assert again.problems == err.problems


def test_missing_key():
    d = base_dict()
    del d["targets"]
    assert_problem(d, "targets", "missing")
    d = base_dict()
    del d["version"]
    assert_problem(d, "version", "missing")
    d = base_dict()
    del d["obstacles"][0]["radius"]
    assert_problem(d, "obstacles[0].radius", "missing")
    d = base_dict()
    del d["targets"][0]["position"]
    assert_problem(d, "targets[0].position", "missing")


def test_unknown_key():
    d = base_dict()
    d["colour"] = "red"
    assert_problem(d, "colour", "unknown key")
    d = base_dict()
    d["targets"][1]["orientaton"] = [0, 0]
    assert_problem(d, "targets[1].orientaton", "unknown key", "did you mean 'orientation'")
    d = base_dict()
    d["home_base"] = {"pos": [0, 0, 0]}
    assert_problem(d, "home_base.pos", "unknown key")
    d = base_dict()
    d["angle_bounds"] = {"x": [-1, 1], "z": [-1, 1]}
    probs = problems_of(d)
    assert any(p.startswith("angle_bounds.z: unknown key") for p in probs)
    assert any(p.startswith("angle_bounds.y: missing") for p in probs)


@pytest.mark.parametrize(
    ("key", "value", "field"),
    [
        ("name", 3, "name"),
        ("n_links", "20", "n_links"),
        ("first_joint_fixed", "yes", "first_joint_fixed"),
        ("length_bounds", [25, 70, 80], "length_bounds"),
        ("length_bounds", "25-70", "length_bounds"),
        ("angle_bounds", 45, "angle_bounds"),
        ("first_joint_angle", "0", "first_joint_angle"),
        ("home_base", [0, 0, 0], "home_base"),
        ("targets", {"position": [1, 2, 3]}, "targets"),
        ("obstacles", 5, "obstacles"),
    ],
)
def test_wrong_type(key, value, field):
    d = base_dict()
    d[key] = value
    assert_problem(d, field, "expected")


def test_wrong_type_nested():
    d = base_dict()
    d["targets"][0]["position"] = [1, 2]
    assert_problem(d, "targets[0].position", "expected 3 finite numbers, got [1, 2]")
    d = base_dict()
    d["targets"][0] = [1, 2, 3]
    assert_problem(d, "targets[0]", "expected a mapping")
    d = base_dict()
    d["obstacles"][0]["x"] = True
    assert_problem(d, "obstacles[0].x", "expected a finite number, got True")


def test_nan_and_inf():
    d = base_dict()
    d["targets"][1]["position"] = [1, math.nan, 2]
    assert_problem(d, "targets[1].position", "expected 3 finite numbers, got [1, nan, 2]")
    d = base_dict()
    d["obstacles"][0]["y"] = math.inf
    assert_problem(d, "obstacles[0].y", "inf")
    d = base_dict()
    d["targets"][0]["segment_end"] = [0, 0, -math.inf]
    assert_problem(d, "targets[0].segment_end", "-inf")
    d = base_dict()
    d["first_joint_angle"] = math.nan
    assert_problem(d, "first_joint_angle", "nan")


@pytest.mark.parametrize("key", ["radius", "height"])
@pytest.mark.parametrize("value", [0, -2.5])
def test_non_positive_radius_height(key, value):
    d = base_dict()
    d["obstacles"][0][key] = value
    assert_problem(d, f"obstacles[0].{key}", "positive")


@pytest.mark.parametrize("bounds", [[0, 70], [-5, 70]])
def test_non_positive_lengths(bounds):
    d = base_dict()
    d["length_bounds"] = bounds
    assert_problem(d, "length_bounds", "lmin must be > 0")


@pytest.mark.parametrize("bounds", [[70, 25], [30, 30]])
def test_lmin_not_below_lmax(bounds):
    d = base_dict()
    d["length_bounds"] = bounds
    assert_problem(d, "length_bounds", "lmin must be < lmax")


def test_theta_min_not_below_theta_max():
    d = base_dict()
    d["angle_bounds"] = [45, -45]
    assert_problem(d, "angle_bounds", "θmin must be < θmax")
    d["angle_bounds"] = {"x": [-45, 45], "y": [10, 10]}
    assert_problem(d, "angle_bounds.y", "θmin must be < θmax")


@pytest.mark.parametrize("bounds", [[-180, 45], [-45, 180], [-200, 200], [10, 190]])
def test_angle_bounds_outside_open_interval(bounds):
    d = base_dict()
    d["angle_bounds"] = {"x": bounds, "y": [-45, 45]}
    assert_problem(d, "angle_bounds.x", "open interval (-180, 180)")


@pytest.mark.parametrize("n", [1, 0, -3])
def test_n_links_too_small(n):
    d = base_dict()
    d["n_links"] = n
    assert_problem(d, "n_links", "integer >= 2")


@pytest.mark.parametrize("n", [2.5, "x", True, math.nan])
def test_n_links_not_integer(n):
    d = base_dict()
    d["n_links"] = n
    assert_problem(d, "n_links", "integer >= 2")


def test_n_links_integral_float_accepted():
    d = base_dict()
    d["n_links"] = 20.0
    assert task_from_dict(d).n_links == 20


def test_no_targets():
    d = base_dict()
    d["targets"] = []
    assert_problem(d, "targets", "at least one target")


@pytest.mark.parametrize(
    "position",
    [[60, 0, 100], [70, 0, 50], [60, 10, 150], [60, 0, 50]],  # inside, on the side/top/bottom
)
def test_target_inside_obstacle(position):
    d = base_dict()
    d["targets"][1]["position"] = position
    assert_problem(d, "targets[1].position", "lies inside obstacles[0]")


@pytest.mark.parametrize("position", [[60, 0, 49.9], [70.01, 0, 100], [60, 0, 150.5]])
def test_target_next_to_obstacle_is_fine(position):
    d = base_dict()
    d["z_limits"] = [-20, 151]
    d["targets"][1]["position"] = position
    task_from_dict(d)


def test_target_inside_compound_obstacle_names_entry():
    d = base_dict()
    d["obstacles"].append({"wall": {"start": [0, 200], "end": [40, 200], "radius": 5,
                                    "height": 100}})
    d["targets"][1]["position"] = [20, 203, 100]
    assert_problem(d, "targets[1].position", "obstacles[1] (wall, cylinder 3 of 5)")


@pytest.mark.parametrize("z", [-20.5, 151])
def test_target_outside_z_limits(z):
    d = base_dict()
    d["targets"][0]["position"] = [100, 0, z]
    assert_problem(d, "targets[0].position", "outside z_limits")


def test_target_on_z_limit_is_fine():
    d = base_dict()
    d["targets"][0]["position"] = [100, 0, 150]
    task_from_dict(d)


def test_home_base_inside_obstacle():
    d = base_dict()
    d["home_base"] = {"position": [60, 5, 60]}
    assert_problem(d, "home_base.position", "lies inside obstacles[0]")


def test_home_base_outside_z_limits():
    d = base_dict()
    d["home_base"] = {"position": [0, 0, -30]}
    d["z_limits"] = [-20, 150]
    assert_problem(d, "home_base.position", "outside z_limits")
    del d["z_limits"]  # the default follows the home base: [-30, 120]
    assert task_from_dict(d).z_limits == (-30.0, 120.0)


@pytest.mark.parametrize("limits", [[150, -20], [10, 10]])
def test_z_limits_order(limits):
    d = base_dict()
    d["z_limits"] = limits
    assert_problem(d, "z_limits", "zmin must be < zmax")


@pytest.mark.parametrize("version", [2, 0, "1", None])
def test_unsupported_version(version):
    d = base_dict()
    d["version"] = version
    assert_problem(d, "version", "unsupported version")


def test_top_level_not_a_mapping():
    with pytest.raises(TaskError, match="task: expected a mapping"):
        task_from_dict([1, 2])  # type: ignore[arg-type]


def test_many_problems_collected():
    d = base_dict()
    d["n_links"] = 1
    d["length_bounds"] = [70, 25]
    d["targets"][0]["position"] = [1, math.nan, 2]
    d["obstacles"][0]["radius"] = -1
    d["extra"] = 1
    fields = [p.split(":")[0] for p in problems_of(d)]
    assert set(fields) == {"n_links", "length_bounds", "targets[0].position",
                           "obstacles[0].radius", "extra"}


def test_malformed_yaml_names_file(tmp_path):
    p = tmp_path / "bad.yaml"
    p.write_text("version: 1\ntargets: [\n")
    with pytest.raises(TaskError) as info:
        load_task(p)
    assert info.value.source == str(p)
    assert str(p) in str(info.value) and "malformed YAML" in str(info.value)
    assert "line 3" in info.value.problems[0]


def test_malformed_json_names_file(tmp_path):
    p = tmp_path / "bad.json"
    p.write_text('{"version": 1, "targets": [}')
    with pytest.raises(TaskError) as info:
        load_task(p)
    assert str(p) in str(info.value) and "malformed JSON" in str(info.value)


@pytest.mark.parametrize(("name", "text"), [
    ("dup.yaml", "version: 1\nversion: 1\ntargets: []\n"),
    ("dup.json", '{"version": 1, "version": 1, "targets": []}'),
])
def test_duplicate_keys_rejected(tmp_path, name, text):
    p = tmp_path / name
    p.write_text(text)
    with pytest.raises(TaskError, match="duplicate key 'version'"):
        load_task(p)


def test_invalid_file_content_names_file_and_field(tmp_path):
    d = base_dict()
    d["targets"][1]["position"] = [1, "a", 2]
    p = tmp_path / "t.json"
    p.write_text(json.dumps(d))
    with pytest.raises(TaskError) as info:
        load_task(p)
    assert str(p) in str(info.value)
    assert info.value.problems == ["targets[1].position: expected 3 finite numbers, "
                                   "got [1, 'a', 2]"]


def test_file_errors(tmp_path):
    with pytest.raises(TaskError, match="cannot read"):
        load_task(tmp_path / "missing.yaml")
    with pytest.raises(TaskError, match="unsupported file suffix"):
        load_task(tmp_path / "task.txt")
    with pytest.raises(TaskError, match="expected a mapping"):
        loads_task("")
    with pytest.raises(TaskError, match="unsupported file suffix"):
        save_task(paper_task(1), tmp_path / "t.toml")


def test_save_refuses_invalid_task(tmp_path):
    bad = Task(targets=(Target((0.0, 0.0, 500.0)),))
    with pytest.raises(TaskError, match="z_limits"):
        save_task(bad, tmp_path / "t.yaml")
    assert not (tmp_path / "t.yaml").exists()


# ------------------------------------------------------------------------- validate_task

def test_validate_task_normalises():
    t = Task(targets=[Target([1, 2, 3])], obstacles=[Cylinder(50, 0, 150, 5, 10)],  # type: ignore
             length_bounds=(25, 70))
    v = validate_task(t)
    assert isinstance(v.targets, tuple) and isinstance(v.obstacles, tuple)
    assert v.targets[0].position == (1.0, 2.0, 3.0)
    assert all(isinstance(x, float) for x in v.targets[0].position + v.length_bounds)
    assert validate_task(paper_task(3)) == paper_task(3)


def test_validate_task_names_attributes():
    obst = (Cylinder(0.0, 50.0, 150.0, 10.0, 100.0), Cylinder(0.0, 0.0, 150.0, -1.0, 10.0))
    t = Task(targets=(Target((0.0, 50.0, 100.0)), Target((1.0, float("nan"), 2.0))),
             obstacles=obst, n_links=1, angle_bounds_y=(50.0, -50.0), z_limits=(1.0, 0.0),
             home_base=HomeBase((0.0, 0.0, 0.0)))
    with pytest.raises(TaskError) as info:
        validate_task(t)
    fields = {p.split(":")[0] for p in info.value.problems}
    assert fields == {"n_links", "angle_bounds_y", "z_limits", "targets[1].position",
                      "obstacles[1].radius", "targets[0].position"}
    assert any("lies inside obstacles[0]" in p for p in info.value.problems)


def test_validate_task_wrong_element_types():
    t = Task(targets=({"position": [0, 0, 0]},), obstacles=(5,),  # type: ignore[arg-type]
             home_base=(0, 0, 0))  # type: ignore[arg-type]
    with pytest.raises(TaskError) as info:
        validate_task(t)
    assert {p.split(":")[0] for p in info.value.problems} == {"targets[0]", "obstacles[0]",
                                                             "home_base"}
    with pytest.raises(TaskError, match="expected a Task"):
        validate_task({"version": 1})  # type: ignore[arg-type]


# ------------------------------------------------------------------------------- builders

def test_wall_touching_default_spacing():
    cyls = wall((0, 0), (100, 0), radius=5, height=50, z_base=140)
    assert len(cyls) == 11
    assert [c.x for c in cyls] == [10.0 * k for k in range(11)]
    assert all(c.y == 0 and c.radius == 5 and c.height == 50 and c.z_base == 140 for c in cyls)


def test_wall_spacing_never_exceeded_and_ends_exact():
    start, end = (0.3, -7.1), (31.7, 55.9)
    cyls = wall(start, end, radius=2.0, height=10, spacing=7.0)
    length = math.dist(start, end)
    assert len(cyls) == math.ceil(length / 7.0) + 1
    assert (cyls[0].x, cyls[0].y) == start and (cyls[-1].x, cyls[-1].y) == end
    gaps = [math.dist((a.x, a.y), (b.x, b.y)) for a, b in zip(cyls, cyls[1:], strict=False)]
    assert max(gaps) <= 7.0 and max(gaps) - min(gaps) < 1e-9
    assert wall((0, 0), (0, 0), 1, 1) == (Cylinder(0.0, 0.0, 150.0, 1.0, 1.0),)


def test_wall_count():
    cyls = wall((0, 0), (0, 90), radius=1, height=5, count=4)
    assert [c.y for c in cyls] == [0.0, 30.0, 60.0, 90.0]
    with pytest.raises(TaskError, match="spacing"):
        wall((0, 0), (0, 90), 1, 5, spacing=3, count=4)
    with pytest.raises(TaskError, match="count"):
        wall((0, 0), (0, 90), 1, 5, count=1)


def test_wall_bad_arguments():
    with pytest.raises(TaskError) as info:
        wall((0, 0, 0, 0), (1, 0), radius=0, height=-1, spacing=0)
    assert {p.split(":")[0] for p in info.value.problems} == {"start_xy", "radius", "height",
                                                             "spacing"}


def test_wall_with_hole_gap():
    cyls = wall_with_hole((0, 0), (100, 0), radius=5, height=50, hole_center_xy=(50, 0),
                          hole_width=20)
    xs = [c.x for c in cyls]
    assert xs == [0.0, 10.0, 20.0, 30.0, 70.0, 80.0, 90.0, 100.0]
    # the clear opening between the remaining cylinders is at least hole_width
    inner = min(x for x in xs if x > 50) - 5 - (max(x for x in xs if x < 50) + 5)
    assert inner >= 20


def test_wall_with_hole_window():
    cyls = wall_with_hole((0, 0), (100, 0), radius=5, height=100, hole_center_xy=(50, 0),
                          hole_width=5, z_base=150, hole_z=(80, 120))
    full = [c for c in cyls if c.height == 100]
    assert len(full) == 10  # 11 cylinders, only the one at x = 50 reaches into the opening
    parts = sorted(c.z_range for c in cyls if c.x == 50.0)
    assert parts == [(50.0, 80.0), (120.0, 150.0)]  # lintel and lower part


def test_wall_with_hole_errors():
    with pytest.raises(TaskError, match="hole_center_xy"):
        wall_with_hole((0, 0), (100, 0), 5, 50, hole_center_xy=(50, 30), hole_width=10)
    with pytest.raises(TaskError, match="misses the wall"):
        wall_with_hole((0, 0), (100, 0), 5, 50, hole_center_xy=(300, 0), hole_width=10)
    with pytest.raises(TaskError, match="hole_z"):
        wall_with_hole((0, 0), (100, 0), 5, 50, (50, 0), 10, hole_z=(120, 110))


def test_box_around_closed_and_open():
    closed = box_around((10, -5), half_size=20, radius=5, height=30, z_base=150)
    assert len(closed) == 16  # 4 sides × 5 cylinders, 4 shared corners
    assert len({(c.x, c.y) for c in closed}) == 16
    for c in closed:
        assert max(abs(c.x - 10), abs(c.y + 5)) == 20
    opened = box_around(Target((10.0, -5.0, 140.0)), 20, 5, 30, open_side="+x")
    assert len(opened) == 13  # the +x side's three inner cylinders are gone
    assert not [c for c in opened if c.x == 30 and -25 < c.y < 15]
    with pytest.raises(TaskError, match="open_side"):
        box_around((0, 0), 20, 5, 30, open_side="top")  # type: ignore[arg-type]


def test_compound_obstacles_in_files():
    d = base_dict()
    d["obstacles"] = [
        {"wall": {"start": [0, 200], "end": [100, 200], "radius": 5, "height": 50}},
        {"wall_with_hole": {"start": [0, -200], "end": [100, -200], "radius": 5, "height": 50,
                            "hole_center": [50, -200], "hole_width": 20, "z_base": 140}},
        {"box": {"target": 0, "half_size": 20, "radius": 5, "height": 10, "open_side": "-x"}},
        {"box": {"center": [300, 300], "half_size": 20, "radius": 5, "height": 10,
                 "spacing": 40}},
    ]
    t = task_from_dict(d)
    expected = (wall((0, 200), (100, 200), 5, 50)
                + wall_with_hole((0, -200), (100, -200), 5, 50, (50, -200), 20, z_base=140)
                + box_around(t.targets[0], 20, 5, 10, open_side="-x")
                + box_around((300, 300), 20, 5, 10, spacing=40))
    assert t.obstacles == expected
    # written back as plain cylinders
    assert task_from_dict(task_to_dict(t)) == t


def test_compound_obstacle_errors_name_entry():
    d = base_dict()
    d["obstacles"] = [
        {"wall": {"start": [0, 200], "end": [100, 200], "radius": -5, "height": 50,
                  "colour": 1}},
        {"box": {"half_size": 20, "radius": 5, "height": 10}},
        {"box": {"target": 5, "half_size": 20, "radius": 5, "height": 10}},
        {"wall": {"start": [0, 1], "end": [0, 2], "radius": 1, "height": 1}, "x": 1},
        {"wall_with_hole": {"start": [0, 300], "end": [100, 300], "radius": 5, "height": 50,
                            "hole_center": [50, 400], "hole_width": 20}},
    ]
    fields = [p.split(":")[0] for p in problems_of(d)]
    assert fields == ["obstacles[0].wall.colour", "obstacles[0].wall.radius", "obstacles[1].box",
                      "obstacles[2].box.target", "obstacles[3]",
                      "obstacles[4].wall_with_hole.hole_center"]


# ----------------------------------------------------------------------- property tests

_coord = st.floats(-400, 400, allow_nan=False, width=64)
_ang = st.floats(-179.99, 179.99, allow_nan=False)
_pos = st.floats(1e-3, 1e3, allow_nan=False)


@st.composite
def _targets(draw, zs) -> Target:
    """A target, with an explicit segment end on its approach line (behind it) or none."""
    pos = (draw(_coord), draw(_coord), draw(zs))
    ori = (draw(_ang), draw(_ang))
    behind = draw(st.none() | st.floats(0, 500))
    end = None if behind is None else tuple(
        (np.asarray(pos) - behind * approach_direction(ori)).tolist())
    return Target(pos, ori, end)


@st.composite
def tasks(draw) -> Task:
    zmin = draw(st.floats(-100, 0))
    zmax = draw(st.floats(100, 300))
    zs = st.floats(zmin, zmax, allow_nan=False)
    targets = draw(st.lists(_targets(zs), min_size=1, max_size=5))
    # obstacles live at x >= 500, away from the targets and the home base
    obstacles = draw(st.lists(st.builds(
        Cylinder, st.floats(1000, 2000), _coord, _coord, st.floats(1e-3, 400),
        _pos), max_size=5))
    lo, hi = sorted(draw(st.lists(_ang, min_size=2, max_size=2, unique=True)))
    lmin = draw(st.floats(1e-3, 50))
    n = draw(st.integers(2, 40))
    home = HomeBase((draw(_coord), draw(_coord), draw(zs)), (draw(_ang), draw(_ang)))
    # links long enough that no target is certainly out of reach (checked by validation)
    far = max(float(np.linalg.norm(np.subtract(t.position, home.position))) for t in targets)
    lmax = max(lmin + draw(_pos), far / max(n - 2, 1) * 1.001 + 1e-3)
    return Task(
        targets=tuple(targets), obstacles=tuple(obstacles),
        name=draw(st.text(max_size=10)), description=draw(st.text(max_size=20)),
        n_links=n, length_bounds=(lmin, lmax),
        angle_bounds_x=(lo, hi), angle_bounds_y=draw(st.sampled_from([(lo, hi), (-45.0, 45.0)])),
        first_joint_fixed=draw(st.booleans()) and n > 2,
        first_joint_angle=draw(st.tuples(_ang, _ang) | _ang.map(lambda a: (a, a))),
        home_base=home, z_limits=(zmin, zmax),
    )


@settings(max_examples=60, deadline=None)
@given(tasks())
def test_round_trip_property(task):
    for fmt in ("yaml", "json"):
        back = loads_task(dumps_task(task, fmt), fmt)
        assert back == task
        assert task_to_dict(back) == task_to_dict(task)


def test_task_to_dict_is_a_fresh_copy():
    t = paper_task(1)
    d = task_to_dict(t)
    d2 = copy.deepcopy(d)
    d["targets"][0]["position"][0] = -1
    assert task_to_dict(t) == d2


def test_docs_example_loads():
    doc = Path(__file__).parent.parent / "docs" / "task_files.md"
    if not doc.exists():
        pytest.skip("docs not present")
    block = doc.read_text(encoding="utf-8").split("```yaml\n", 1)[1].split("```", 1)[0]
    t = loads_task(block)
    assert t.name == "shelf" and len(t.obstacles) == 11


def test_save_task_replaces_the_file_whole_or_not_at_all(tmp_path, rename_fails):
    out = tmp_path / "task.yaml"
    out.write_text("the old task", encoding="utf-8")  # a plain write: not affected
    with pytest.raises(OSError, match="disk full"):
        save_task(paper_task(1), out)
    assert out.read_text(encoding="utf-8") == "the old task"
    assert [p.name for p in tmp_path.iterdir()] == ["task.yaml"]
    rename_fails.undo()
    save_task(paper_task(1), out)
    assert load_task(out) == paper_task(1)
