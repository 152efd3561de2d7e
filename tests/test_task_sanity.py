"""Stale segment ends and targets out of reach are errors naming the target's field."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest
import yaml
from hypothesis import given, settings
from hypothesis import strategies as st

from pymoo_sgr import HomeBase, Target, Task, TaskError, paper_task, validate_task
from pymoo_sgr.cli import main
from pymoo_sgr.model.geometry import approach_direction
from pymoo_sgr.task import dumps_task, loads_task
from pymoo_sgr.task.sanity import SEGMENT_END_TOLERANCE


def _problems(task_or_text) -> list[str]:
    with pytest.raises(TaskError) as info:
        if isinstance(task_or_text, str):
            loads_task(task_or_text)
        else:
            validate_task(task_or_text)
    return info.value.problems


def test_the_paper_tasks_pass_with_their_rounded_segment_ends():
    for k in (1, 2, 3):
        assert validate_task(paper_task(k)) == paper_task(k)


def test_a_moved_target_with_its_old_segment_end_is_an_error(tmp_path, capsys):
    """The docs' start, `tasks show paper:1 > my_task.yaml`, then a target moved by 20 cm."""
    d = yaml.safe_load(dumps_task(paper_task(1)))
    d["targets"][1]["position"][1] += 20.0
    text = yaml.safe_dump(d)
    (problem,) = _problems(text)
    assert problem.startswith("targets[1].segment_end: lies ")
    off = float(problem.split("lies ")[1].split(" cm")[0])
    assert off == pytest.approx(20.0 * np.linalg.norm(np.cross(
        approach_direction(paper_task(1).targets[1].orientation), [0, 1, 0])), rel=0.01)
    assert "Remove segment_end and the package computes it" in problem
    # the same through the CLI: one line, exit 1
    path = tmp_path / "my_task.yaml"
    path.write_text(text)
    assert main(["tasks", "validate", str(path)]) == 1
    out = capsys.readouterr()
    assert "targets[1].segment_end: lies " in out.out + out.err
    assert "Traceback" not in out.out + out.err
    # without the stale end the package computes it, and the task is fine
    del d["targets"][1]["segment_end"]
    assert loads_task(yaml.safe_dump(d)).targets[1].segment_end is None


def test_a_turned_target_and_an_end_in_front_are_errors():
    t = paper_task(1)
    turned = replace(t, targets=(replace(t.targets[0], orientation=(0.0, 0.0)), t.targets[1]))
    assert _problems(turned)[0].startswith("targets[0].segment_end: lies ")
    a = np.array(t.targets[0].position)
    front = tuple((a + 30 * approach_direction(t.targets[0].orientation)).tolist())
    (problem,) = _problems(replace(t, targets=(replace(t.targets[0], segment_end=front),
                                               t.targets[1])))
    assert "in front of the target instead of behind it" in problem


@settings(max_examples=80, deadline=None)
@given(st.floats(-179, 179), st.floats(-179, 179), st.floats(1e-3, 500),
       st.floats(0.0, 0.95) | st.floats(1.5, 50.0))
def test_ends_on_the_line_pass_and_ends_off_it_fail(rx, ry, behind, how_far_off):
    """On the approach line (within the tolerance of the original's rounding) it passes;
    farther off it is reported."""
    pos = np.array([10.0, -5.0, 80.0])
    u = approach_direction((rx, ry))
    side = np.cross(u, [0.3, 0.4, 0.5])
    side /= np.linalg.norm(side)
    off = how_far_off * (SEGMENT_END_TOLERANCE * behind + 1e-6)  # the rule's allowance
    end = pos - behind * u + off * side
    task = Task(targets=(Target(tuple(pos), (rx, ry), tuple(end.tolist())),), n_links=5)
    if how_far_off < 1.0:
        assert validate_task(task).targets[0].segment_end is not None
    else:
        assert _problems(task)[0].startswith("targets[0].segment_end: lies ")


def test_a_target_beyond_n_times_lmax_is_an_error():
    t = Task(targets=(Target((0.0, 0.0, 100.0)), Target((1500.0, 0.0, 100.0))), n_links=20,
             length_bounds=(25.0, 70.0))
    (problem,) = _problems(t)
    assert problem == ("targets[1].position: 1503 cm from the home base, farther than the "
                       "robot can reach: n_links · lmax = 20 · 70 = 1400 cm")
    assert validate_task(replace(t, n_links=23))  # 23 · 70 = 1610 cm: possible


def test_a_fixed_first_link_shortens_the_reach():
    """The first link of a fixed first joint points straight down (the base's axis): a
    target 130 cm above the base is 155 cm from wherever that link can end (25–70 cm
    down), more than the other link reaches (70 cm) — though within 2 · 70 cm of the base."""
    t = Task(targets=(Target((0.0, 0.0, -130.0)),), n_links=2, length_bounds=(25.0, 70.0),
             z_limits=(-200.0, 150.0))
    (problem,) = _problems(t)
    assert problem.startswith("targets[0].position: 155 cm from wherever the first link can "
                              "end (the first joint is fixed")
    assert validate_task(replace(t, first_joint_fixed=False))  # a steering first joint may
    # a base tilted upside down points the first link at the target: reachable again
    assert validate_task(replace(t, home_base=HomeBase((0.0, 0.0, 0.0), (180.0, 0.0))))
