"""The default workspace keeps the robot at or below its mount; ``tasks validate`` warns
about limits that let the body rise above its home base."""

from __future__ import annotations

import numpy as np

from conftest import run_cli
from pymoo_sgr import HomeBase, SGRProblem, Target, Task
from pymoo_sgr.task import dumps_task, loads_task, paper_task
from pymoo_sgr.task.model import DEFAULT_DROP
from pymoo_sgr.task.sanity import task_warnings

#: A robot mounted sideways (its first link grows along −y), so that its body often
#: rises above the mount.
_FILE = ("version: 1\nn_links: 6\nangle_bounds: [-60, 60]\ntargets:\n- position: [10, -90, 3]\n"
         "  orientation: [90, 0]\n")
_SIDEWAYS = "home_base: {orientation: [90, 0]}\n"


def test_default_is_from_the_base_down():
    assert Task(targets=(Target((0.0, 0.0, 50.0)),)).z_limits == (0.0, DEFAULT_DROP)
    raised = Task(targets=(Target((0.0, 0.0, 50.0)),), home_base=HomeBase((0.0, 0.0, 10.0)))
    assert raised.z_limits == (10.0, 10.0 + DEFAULT_DROP)
    assert loads_task(_FILE).z_limits == (0.0, 150.0)
    with_base = _FILE + "home_base: {position: [0, 0, -5]}\n"
    assert loads_task(with_base).z_limits == (-5.0, 145.0)
    for k in (1, 2, 3):  # the paper's tasks give their own limits, as the original
        assert paper_task(k).z_limits == (-20.0, 150.0)


def test_default_limits_count_every_node_above_the_base_as_a_collision():
    """Random genotypes of a task without z_limits: a configuration whose everted body
    (nodes q_1..q_n̄) rises above the base (z < 0) violates g7; one that stays below does
    not (there are no obstacles)."""
    task = loads_task(_FILE + _SIDEWAYS)
    problem = SGRProblem(task)
    rng = np.random.default_rng(3)
    X = problem.xl + rng.random((300, problem.n_var)) * (problem.xu - problem.xl)
    above = below = 0
    for x in X:
        d = problem.decode(x)
        for c in d.configurations:
            rises = bool(np.any(c.nodes[: c.n_bar, 2] < -1e-9))
            g7 = c.constraints[6]
            assert (g7 > 0) == rises
            above += rises
            below += not rises
    assert above >= 5 and below >= 5, (above, below)  # both cases were seen


def test_validate_warns_on_limits_above_the_base(tmp_path, capsys):
    paper = tmp_path / "paper.yaml"
    paper.write_text(dumps_task(paper_task(1)))
    own = tmp_path / "own.yaml"
    own.write_text(_FILE)
    code, out, _ = run_cli(capsys, "tasks", "validate", str(paper), str(own))
    assert code == 0
    warnings = [line for line in out.splitlines() if ": warning: " in line]
    assert len(warnings) == 1 and warnings[0].startswith(f"{paper}: warning: z_limits")
    assert "rise up to 20 cm above its home base" in warnings[0]
    assert task_warnings(loads_task(_FILE)) == []
