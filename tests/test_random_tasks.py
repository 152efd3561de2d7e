"""Random test tasks (``pymoo_sgr.task.random``, ``pymoo-sgr tasks random``): valid,
reproducible from their seed, within the documented ranges, and hard now and then."""

from __future__ import annotations

import numpy as np
import pytest

from conftest import run_cli
from pymoo_sgr.task import TaskError, dumps_task, load_task, loads_task, validate_task
from pymoo_sgr.task.random import RANDOM_LINKS, RANDOM_TARGETS, random_task

SEEDS = range(40)


@pytest.fixture(scope="module")
def tasks():
    return [random_task(s) for s in SEEDS]


def test_same_seed_same_task_and_every_task_is_valid(tasks):
    assert random_task(7) == tasks[7]
    assert len({dumps_task(t) for t in tasks}) == len(tasks)
    for t in tasks:
        assert validate_task(t) == t
        assert loads_task(dumps_task(t)) == t  # a task file says all of it


def test_tasks_stay_within_the_documented_ranges(tasks):
    for t in tasks:
        assert RANDOM_TARGETS[0] <= t.n_targets <= RANDOM_TARGETS[1]
        assert RANDOM_LINKS[0] <= t.n_links <= RANDOM_LINKS[1]
        lo, hi = t.length_bounds
        assert 10.0 <= lo <= 30.0 and lo + 15.0 <= hi <= lo + 45.0 + 1e-9
        for a, b in (t.angle_bounds_x, t.angle_bounds_y):
            assert -60.0 <= a < 0.0 < b <= 60.0
        assert max(abs(v) for v in t.home_base.orientation) <= 30.0
        assert -40.0 <= t.z_limits[0] <= -5.0 and 90.0 <= t.z_limits[1] <= 200.0
        assert len(t.obstacles) <= 8
        for tg in t.targets:
            assert 0.0 < tg.position[2] < t.z_limits[1]
            assert np.linalg.norm(tg.position) <= t.n_links * hi
    # the draws spread over the ranges: tilted and untilted bases, tasks with and
    # without cylinders, all the target counts
    assert {t.home_base.orientation == (0.0, 0.0) for t in tasks} == {True, False}
    assert {len(t.obstacles) == 0 for t in tasks} == {True, False}
    assert {t.n_targets for t in tasks} == set(range(1, 7))


def test_some_targets_are_hard_on_purpose(tasks):
    """Some targets lie beyond 85 % of the mean reach (up to the longest), some point back
    at the robot: the generator makes tasks without a feasible design too."""
    far = back = 0
    for t in tasks:
        mean = t.n_links * sum(t.length_bounds) / 2
        for tg in t.targets:
            p = np.asarray(tg.position)
            far += np.linalg.norm(p) > 0.85 * mean
            rx, ry = np.radians(tg.orientation)
            u = np.array([np.sin(ry), -np.sin(rx) * np.cos(ry), np.cos(rx) * np.cos(ry)])
            back += u @ p / np.linalg.norm(p) < -0.2
    assert far >= 3 and back >= 3


def test_fixed_counts_and_bad_arguments():
    t = random_task(3, targets=2, links=(5, 6))
    assert t.n_targets == 2 and t.n_links in (5, 6)
    for kwargs, field in (({"seed": -1}, "seed"), ({"seed": 1.5}, "seed"),
                          ({"seed": 1, "targets": 0}, "targets"),
                          ({"seed": 1, "links": (9, 4)}, "links"),
                          ({"seed": 1, "links": 99}, "links")):
        with pytest.raises(TaskError) as info:
            random_task(**kwargs)
        assert info.value.problems[0].startswith(f"{field}: ")


def test_cli_prints_or_writes_the_task(tmp_path, capsys):
    code, out, err = run_cli(capsys, "tasks", "random", "--seed", "5")
    assert code == 0 and out == dumps_task(random_task(5)) and "random-5" in err
    path = tmp_path / "t.json"
    code, out, _ = run_cli(capsys, "tasks", "random", "--seed", "5", "--links", "6",
                           "--out", str(path))
    assert code == 0 and f"wrote {path}" in out
    assert load_task(path) == random_task(5, links=6)
    code, out, _ = run_cli(capsys, "tasks", "validate", str(path))
    assert code == 0 and ": ok (" in out


@pytest.mark.parametrize(("argv", "message"), [
    (["--seed", "-2"], "--seed: expected an integer >= 0"),
    (["--targets", "0"], "--targets: expected an integer >= 1"),
    (["--links", "41"], "--links: expected an integer <= 40"),
    (["--out", "task.txt"], "--out task.txt: unsupported file suffix"),
])
def test_cli_usage_errors_exit_2(argv, message, capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    code, out, err = run_cli(capsys, "tasks", "random", *argv)
    assert code == 2 and message in err and out == ""
    assert not list(tmp_path.iterdir())
