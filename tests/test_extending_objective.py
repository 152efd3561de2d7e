"""The recipe "An objective" of docs/extending.md, exercised: the toy objective BENDS of
docs/extending/bends.py (the very code the page shows), loaded from a folder outside the
package through PYMOO_SGR_PLUGINS, without editing the package."""

from __future__ import annotations

import csv
import json
import re
import sys
from pathlib import Path

import numpy as np
import pytest
from pymoo.core.population import Population

from conftest import run_cli
from hand_designs import THETA_A, hand_design, hand_task
from pymoo_sgr import Ranking, SGRProblem, load_design, paper_task
from pymoo_sgr.core import registry as reg
from pymoo_sgr.core.registry import PluginError
from pymoo_sgr.model.objective_registry import OBJECTIVE_REGISTRY
from pymoo_sgr.survival.rank_partitioning import ranking as ranking_module
from pymoo_sgr.survival.rank_partitioning.penalty import PENALTY_KEY

DOCS = Path(__file__).resolve().parents[1] / "docs"
TOY = DOCS / "extending" / "bends.py"


def _plugin(tmp_path, monkeypatch, name: str, text: str) -> None:
    """Make ``name`` (a module with ``text`` in tmp_path) the one plugin to load."""
    (tmp_path / f"{name}.py").write_text(text, encoding="utf-8")
    monkeypatch.syspath_prepend(str(tmp_path))
    monkeypatch.setenv(reg.PLUGINS_ENV, name)
    monkeypatch.setattr(reg, "_LOADED", [])
    monkeypatch.delitem(sys.modules, name, raising=False)


@pytest.fixture
def bends(tmp_path, monkeypatch):
    """BENDS registered from a copy of docs/extending/bends.py outside the package."""
    plugins = tmp_path / "plugins"
    plugins.mkdir()
    _plugin(plugins, monkeypatch, "bends", TOY.read_text(encoding="utf-8"))
    assert "BENDS" in OBJECTIVE_REGISTRY  # the first read imports it
    yield OBJECTIVE_REGISTRY["BENDS"]
    OBJECTIVE_REGISTRY.unregister("BENDS")
    sys.modules.pop("bends", None)
    ranking_module._spec_cached.cache_clear()


def _bends_by_hand(design) -> float:
    """Σ |θx| + |θy| over the design's configurations, from the Design a person reads."""
    return float(sum(np.abs(c.joint_angles).sum() for c in design.configurations))


def test_the_toy_is_a_sixth_column_worked_on_paper(bends):
    assert OBJECTIVE_REGISTRY.names()[-1] == "BENDS" and not OBJECTIVE_REGISTRY.is_builtin(
        "BENDS")
    # the hand design: every joint straight but joint 3 of target A, re-aimed by
    # atan(30/40) = 36.87 deg about y
    d = hand_design(objectives=("BENDS",))
    assert list(d.objectives)[5:] == ["BENDS"]
    assert d.objectives["BENDS"] == pytest.approx(THETA_A, abs=1e-9)
    assert "BENDS 36.9 deg" in d.summary()
    problem = SGRProblem(hand_task(), objectives=("bends",))  # names are case-insensitive
    assert problem.n_obj == 6 and problem.objective_names[5] == "BENDS"
    assert problem.options["objectives"] == ["BENDS"]
    F = problem.evaluate(np.atleast_2d(d.x), return_values_of=["F"])
    assert F[0, 5] == pytest.approx(THETA_A, abs=1e-9)


@pytest.mark.parametrize("k", [1, 2, 3])
def test_the_toy_column_is_the_hand_sum_and_the_five_stay_bit_identical(bends, k):
    five = SGRProblem(paper_task(k))
    six = SGRProblem(paper_task(k), objectives=("BENDS",))
    X = np.random.default_rng(k).uniform(five.xl, five.xu, (5, five.n_var))
    F5 = five.evaluate(X, return_values_of=["F"])
    F6 = six.evaluate(X, return_values_of=["F"])
    np.testing.assert_array_equal(F6[:, :5], F5)
    for x, f in zip(X, F6, strict=True):
        assert f[5] == pytest.approx(_bends_by_hand(six.decode(x)), rel=1e-12)
    # with TRAVEL too, in the order asked for
    seven = SGRProblem(paper_task(k), objectives=("BENDS", "TRAVEL"))
    F7 = seven.evaluate(X, return_values_of=["F"])
    np.testing.assert_array_equal(F7[:, :6], F6)
    np.testing.assert_array_equal(
        F7[:, 6], SGRProblem(paper_task(k), travel=True).evaluate(X, return_values_of=["F"])[:, 5])


def test_rank_partitioning_ranks_by_the_toy_after_len(bends):
    problem = SGRProblem(paper_task(1), objectives=("BENDS",))
    # one partition of the paper's five (same IK bin, counts, LEN bin); only BENDS differs
    # beyond the exact IK, which comes after it
    F = np.array([[0.10, 2, 0, 3, 201.0, 300.0],
                  [0.30, 2, 0, 3, 202.0, 100.0],
                  [0.20, 2, 0, 3, 203.0, 200.0]])
    pop = Population.new("F", F)
    pop.set(PENALTY_KEY, np.zeros(3))
    assert Ranking().order(problem, pop).tolist() == [1, 2, 0]
    assert Ranking().order(SGRProblem(paper_task(1)), Population.new(
        "F", F[:, :5], **{PENALTY_KEY: np.zeros(3)})).tolist() == [0, 2, 1]
    # named in a priority: BENDS before UND
    F2 = np.array([[0.1, 2, 10, 3, 201.0, 100.0], [0.1, 2, 0, 3, 201.0, 200.0]])
    pop2 = Population.new("F", F2, **{PENALTY_KEY: np.zeros(2)})
    assert Ranking().order(problem, pop2).tolist() == [1, 0]
    chosen = Ranking(priority=("IK", "LtS", "BENDS", "UND", "LoS", "LEN"))
    assert chosen.order(problem, pop2).tolist() == [0, 1]
    # a bin for it, and the one clear error when the problem lacks it
    assert Ranking(bins={"BENDS": 500.0}).order(problem, pop).tolist() == [0, 2, 1]
    with pytest.raises(Exception, match=r"ranks BENDS, but the problem has 5 objectives.*"
                                        r"objectives=\('BENDS',\)"):
        chosen.check_problem(SGRProblem(paper_task(1)))


def test_optimize_writes_the_toy_everywhere(bends, tmp_path, capsys):
    out = tmp_path / "out"
    code, stdout, err = run_cli(capsys, "optimize", "paper:1", "-a", "GA", "--pop", "20",
                                "--gen", "3", "--objective", "BENDS", "--out", str(out),
                                "--no-plot", "--display", "none")
    assert code == 0, err
    data = json.loads((out / "design.json").read_text())
    assert list(data["objectives"])[5:] == ["BENDS"]
    assert data["problem"]["objectives"] == ["BENDS"]
    with (out / "log.csv").open() as fh:
        rows = list(csv.DictReader(fh))
    assert list(rows[0])[6:9] == ["LEN", "BENDS", "penalty"] and len(rows) == 3
    shown = re.search(r"BENDS (\d+\.\d) deg", stdout)
    assert shown and float(shown.group(1)) == round(data["objectives"]["BENDS"], 1)
    design = load_design(out / "design.json", verify=True)  # evaluated again: the same
    assert design.objectives["BENDS"] == data["objectives"]["BENDS"]
    assert design.objectives["BENDS"] == pytest.approx(_bends_by_hand(design), rel=1e-12)


def test_the_toys_help_and_choices_come_from_its_registration(bends, capsys):
    code, out, _ = run_cli(capsys, "optimize", "--help")
    assert code == 0
    text = " ".join(out.split())
    assert "--objective {TRAVEL,BENDS}" in text
    assert "BENDS (deg): the sum of |joint angles| over every configuration" in text


def test_a_design_file_with_the_toy_needs_its_plugin(bends, tmp_path, monkeypatch):
    path = tmp_path / "d.json"
    from pymoo_sgr import save_design

    save_design(hand_design(objectives=("BENDS",)), path)
    assert load_design(path).objectives["BENDS"] == pytest.approx(THETA_A)
    OBJECTIVE_REGISTRY.unregister("BENDS")  # the plugin is not loaded now
    monkeypatch.setenv(reg.PLUGINS_ENV, "")
    try:
        with pytest.raises(Exception, match=r"problem.objectives\[0\]: unknown objective "
                                            r"'BENDS'.*PYMOO_SGR_PLUGINS"):
            load_design(path, verify=False)
    finally:
        OBJECTIVE_REGISTRY.register(bends)


@pytest.mark.parametrize("body, message", [
    ("Objective(name='', compute=f)", "non-empty string name"),
    ("Objective(name='LEN', compute=f)", "objective 'LEN' is registered already"),
    ("Objective(name='STEPS', compute=3)", "objective 'STEPS': compute must be a function"),
    ("Objective(name='penalty', compute=f)", "the run log has a column of that name"),
    ("Objective(name='TWO WORDS', compute=f)", "a name is letters, digits and '_'"),
    ("Objective(name='STEPS', compute=f, bin=-1.0)", "bin must be a positive number"),
    ("type('NotAnObjective', (), {'name': 'STEPS'})()", "register an Objective"),
])
def test_a_bad_toy_registration_is_one_clear_error(tmp_path, monkeypatch, body, message):
    _plugin(tmp_path, monkeypatch, "bad_toy_objective",
            "from pymoo_sgr import Objective, register_objective\n"
            "def f(inputs):\n    return inputs.x[:, 0]\n"
            f"register_objective({body})\n")
    before = OBJECTIVE_REGISTRY.builtin_names()
    with pytest.raises(PluginError, match=r"plugin 'bad_toy_objective' \(named in the "
                       r"environment variable PYMOO_SGR_PLUGINS\): .*" + re.escape(message)):
        OBJECTIVE_REGISTRY.names()
    monkeypatch.setenv(reg.PLUGINS_ENV, "")
    assert OBJECTIVE_REGISTRY.names() == before  # nothing registered


def test_the_docs_show_the_tested_toy():
    page = (DOCS / "extending.md").read_text(encoding="utf-8")
    section = page.split("## An objective", 1)[1].split("\n## ", 1)[0]
    blocks = re.findall(r"```python\n(.*?)```", section, flags=re.S)
    assert TOY.read_text(encoding="utf-8") in blocks
