"""Statics: the weight of the body and the tip against the wrinkling moment.

A straight horizontal robot against the closed form, a property test against a plain
implementation (with and without material lost in bends), the task keys and their bad
inputs, G's shape, and the outputs a builder reads."""

from __future__ import annotations

import csv
import dataclasses
import json
import math

import numpy as np
import pytest
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

from pymoo_sgr import SGRProblem, Target, Task, TaskError, paper_task, statics, validate_task
from pymoo_sgr.model.bending import GRAVITY, max_moment, wrinkling_moment
from pymoo_sgr.model.constraints import CONSTRAINT_NAMES, G_WRINKLING, N_G
from pymoo_sgr.model.material_loss import built_nodes, largest_body_radius
from pymoo_sgr.task import task_from_dict, task_to_dict
from test_properties import tasks

# --- a straight horizontal robot: the closed form ------------------------------------------

L_TOTAL = 100.0  # cm from the home base to the target, along +x


def _horizontal(body_mass: float, tip_mass: float, pressure: float | None = 10.0,
                radius: float = 2.0) -> tuple[SGRProblem, np.ndarray]:
    """Three 40 cm links grow straight along +x from the home base (turned by ry = 90°);
    the target at (100, 0, 0) is approached along +x, so link 3 is everted 20 cm."""
    task = validate_task(Task(
        targets=(Target(position=(L_TOTAL, 0.0, 0.0), orientation=(0.0, 90.0),
                        segment_end=(60.0, 0.0, 0.0)),),
        n_links=3, length_bounds=(10.0, 50.0), body_radius=radius, pressure=pressure,
        body_mass=body_mass, tip_mass=tip_mass,
        home_base=dataclasses.replace(Task(targets=()).home_base, orientation=(0.0, 90.0))))
    p = SGRProblem(task)
    return p, np.array([0.0, 0.0, 0.0, 0.0, 40.0, 40.0, 40.0])  # θx_2,3, θy_2,3, l_1..3


@pytest.mark.parametrize("mu, mt", [(0.3, 20.0), (0.0, 50.0), (1.0, 0.0)])
def test_straight_horizontal_robot_matches_the_closed_form(mu, mt):
    p, x = _horizontal(mu, mt)
    d = p.decode(x)
    c = d.configurations[0]
    assert c.eps == 3 and c.n_bar == 3 and c.l_cut == pytest.approx(20.0)
    np.testing.assert_allclose(c.nodes[:, 0], [0, 40, 80, 100], atol=1e-9)
    s = statics(d)
    # M_k = g·(m_t·(L − x_k) + μ·(L − x_k)²/2): masses in kg, levers in m
    lever = (L_TOTAL - np.array([0.0, 40.0, 80.0])) / 100.0
    expected = GRAVITY * (mt / 1e3 * lever + mu * 100.0 / 1e3 * lever ** 2 / 2.0)
    np.testing.assert_allclose(s.moment[0], expected, rtol=1e-9)
    base = GRAVITY * (mt / 1e3 * 1.0 + mu * 100 / 1e3 * 1.0 ** 2 / 2)  # L = 1 m
    assert s.moment[0, 0] == pytest.approx(base, rel=1e-9)
    # the wrinkling moment π p r³ / 2 (p in Pa, r in m), the ratio and the pressure needed
    limit = math.pi * 10e3 * 0.02 ** 3 / 2.0
    assert s.limit == pytest.approx(limit, rel=1e-12)
    assert s.ratio[0] == pytest.approx(base / limit, rel=1e-9)
    assert s.pressure_needed[0] == pytest.approx(2 * base / (math.pi * 0.02 ** 3) / 1e3,
                                                 rel=1e-9)
    assert s.worst_node[0] == 1
    # the kernel's g10: the worst ratio − 1, violated (0.3 g/cm + 20 g at 1 m need 30 kPa)
    g10 = c.constraints[G_WRINKLING]
    assert g10 == pytest.approx(max(0.0, base / limit - 1.0), rel=1e-9)
    assert bool(s.holds[0]) == (g10 <= 0) == (s.pressure_needed[0] <= 10.0)
    assert ("g10_wrinkling" in c.violated) == (g10 > 0)


def test_enough_pressure_holds_and_the_summary_says_so():
    p, x = _horizontal(0.3, 20.0, pressure=40.0)  # needs 2·0.343/(π·8e-6) Pa ≈ 27.3 kPa
    d = p.decode(x)
    s = statics(d)
    assert d.feasible and s.holds_all and s.ratio[0] == pytest.approx(27.3 / 40, abs=2e-3)
    assert ("statics: holds its weight at 40 kPa: worst node 1 of target 1 at 68 % of the "
            "wrinkling moment; needs ≥ 27.3 kPa") in d.summary()
    p, x = _horizontal(0.3, 20.0, pressure=20.0)
    d = p.decode(x)
    assert not d.feasible and d.violations == (
        "target 1: g10 wrinkles under its own weight",)
    assert "statics: WRINKLES at 20 kPa: worst node 1 of target 1 at 137 %" in d.summary()
    # g10 enters the static penalty as g6..g9 do: R·(ratio − 1)
    assert d.penalty == pytest.approx(100 * (27.3134 / 20 - 1), rel=1e-4)


def test_masses_without_pressure_report_the_pressure_needed_and_change_nothing():
    p, x = _horizontal(0.3, 20.0, pressure=None)
    d = p.decode(x)
    assert p.n_ieq_constr == N_G and d.G.shape == (N_G,)
    s = statics(d)
    assert s.limit is None and s.ratio is None and s.holds is None
    assert s.pressure_needed[0] == pytest.approx(27.3134, rel=1e-4)
    assert "statics: largest bending moment 0.343 N·m (node 1 of target 1); needs ≥ 27.3 kPa" \
        in d.summary()


# --- against a plain implementation ------------------------------------------------------

def _plain_moments(nodes: np.ndarray, everted: np.ndarray, n_bar: int, mu: float,
                   mt: float) -> np.ndarray:
    """M_k (N·m), k = 1..n, written out as the model reads, with loops."""
    n = len(everted)
    out = np.zeros(n)
    tip = nodes[n_bar]
    for k in range(n_bar):
        qk = nodes[k]
        sx = sy = 0.0
        for j in range(k, n_bar):
            m = mu * everted[j] / 1e3                      # kg
            mid = (nodes[j] + nodes[j + 1]) / 2.0
            sx += m * (mid[0] - qk[0]) / 100.0               # kg·m
            sy += m * (mid[1] - qk[1]) / 100.0
        sx += mt / 1e3 * (tip[0] - qk[0]) / 100.0
        sy += mt / 1e3 * (tip[1] - qk[1]) / 100.0
        out[k] = GRAVITY * math.hypot(sx, sy)
    return out


@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow,
                                                                  HealthCheck.filter_too_much])
@given(task=tasks(), loss=st.booleans(), f=st.floats(0.05, 0.9), mu=st.floats(0.0, 2.0),
       mt=st.floats(0.0, 200.0), seed=st.integers(0, 2**32 - 1))
def test_statics_match_a_plain_implementation(task, loss, f, mu, mt, seed):
    lmin = task.length_bounds[0]
    wx, wy = max(map(abs, task.angle_bounds_x)), max(map(abs, task.angle_bounds_y))
    radius = f * largest_body_radius(lmin, wx, wy) if loss else 0.0
    # a tiny pressure makes every loaded configuration violate g10 by ratio − 1, so the
    # kernel's worst ratio can be read back from G
    # the body's radius also counts in the collision checks: the home base must keep it
    # from the z-limits (as the default limits do) and from every obstacle
    zmin, zmax = task.z_limits
    zl = (min(zmin, task.home_base.position[2] - radius), zmax)
    try:
        task = validate_task(dataclasses.replace(task, body_radius=radius, body_mass=mu,
                                                 tip_mass=mt, z_limits=zl,
                                                 pressure=1e-6 if loss else None))
    except TaskError as exc:
        assume("home_base.position" not in str(exc))  # an obstacle within the radius
        raise
    p = SGRProblem(task)
    X = np.random.default_rng(seed).uniform(p.xl, p.xu, (3, p.n_var))
    ev = p.evaluation(X)
    assert ev.G.shape == (3, (N_G + loss) * task.n_targets)
    for i in range(len(X)):
        d = p.decode(X[i])
        s = statics(d)
        for c in d.configurations:
            # the nodes as built: rebuilt from the angles and the material they match
            np.testing.assert_allclose(
                built_nodes(c.joint_angles, c.everted_lengths, radius,
                            task.home_base.position, task.home_base.orientation),
                c.nodes, atol=1e-9)
            plain = _plain_moments(c.nodes, c.everted_lengths, c.n_bar, mu, mt)
            np.testing.assert_allclose(s.moment[c.target], plain, rtol=1e-9, atol=1e-12)
            worst = plain.max()
            # the kernel's form (g·cm, converted)
            got = max_moment(np.ascontiguousarray(c.nodes), d.link_lengths, c.n_bar,
                             c.l_cut, mu, mt) * GRAVITY * 1e-5
            assert got == pytest.approx(worst, rel=1e-9, abs=1e-12)
            if loss:
                limit = wrinkling_moment(1e-6, radius)
                ratio = worst / limit
                assert s.ratio[c.target] == pytest.approx(ratio, rel=1e-9, abs=1e-9)
                assert ev.g[i, c.target, G_WRINKLING] == pytest.approx(
                    max(0.0, ratio - 1.0), rel=1e-9, abs=1e-9)
                assert s.pressure_needed[c.target] == pytest.approx(
                    2 * worst / (math.pi * (radius / 100) ** 3) / 1e3, rel=1e-9, abs=1e-12)


# --- the task keys ------------------------------------------------------------------------

def _file(**extra) -> dict:
    return {**task_to_dict(paper_task(1)), **extra}


def test_keys_round_trip_and_are_left_out_when_absent():
    d = _file(body_radius=2.5, pressure=8, body_mass=0.1, tip_mass=5)
    t = task_from_dict(d)
    assert (t.pressure, t.body_mass, t.tip_mass) == (8.0, 0.1, 5.0)
    assert task_from_dict(task_to_dict(t)) == t
    assert {"pressure", "body_mass", "tip_mass"}.isdisjoint(task_to_dict(paper_task(1)))
    # without a pressure: G keeps its shape (the paper's g1..g9 per target)
    assert SGRProblem(dataclasses.replace(t, pressure=None)).n_ieq_constr == N_G * 2
    assert SGRProblem(t).n_ieq_constr == len(CONSTRAINT_NAMES) * 2


@pytest.mark.parametrize("extra, message", [
    ({"pressure": 8}, "pressure: the wrinkling check needs the body's radius: give "
                      "body_radius > 0 (cm) too"),
    ({"pressure": 0, "body_radius": 2}, "pressure: expected a number > 0 (kPa"),
    ({"pressure": -3, "body_radius": 2}, "pressure: expected a number > 0 (kPa"),
    ({"pressure": "10", "body_radius": 2}, "pressure: expected a number > 0 (kPa"),
    ({"pressure": True, "body_radius": 2}, "pressure: expected a number > 0 (kPa"),
    ({"pressure": math.inf, "body_radius": 2}, "pressure: expected a number > 0 (kPa"),
    ({"pressure": 1e9, "body_radius": 2}, "pressure: 1000000000.0 is larger in magnitude "
                                          "than 10000 kPa"),
    ({"body_mass": -0.1}, "body_mass: expected a finite number >= 0 (g per cm), got -0.1"),
    ({"body_mass": math.nan}, "body_mass: expected a finite number >= 0 (g per cm)"),
    ({"tip_mass": "heavy"}, "tip_mass: expected a finite number >= 0 (g), got 'heavy'"),
    ({"tip_mass": False}, "tip_mass: expected a finite number >= 0 (g), got False"),
    ({"tip_mas": 5}, "tip_mas: unknown key (did you mean 'tip_mass'?)"),
])
def test_bad_values_name_the_key(extra, message):
    with pytest.raises(TaskError) as exc:
        task_from_dict(_file(**extra))
    assert any(message in prob for prob in exc.value.problems), exc.value.problems


def test_task_objects_are_checked_the_same_way():
    with pytest.raises(TaskError, match="pressure: the wrinkling check needs"):
        validate_task(dataclasses.replace(paper_task(1), pressure=5.0))
    with pytest.raises(TaskError, match="tip_mass: expected a finite number >= 0"):
        validate_task(dataclasses.replace(paper_task(1), tip_mass=-1.0))


# --- what a builder reads -------------------------------------------------------------------

@pytest.fixture(scope="module")
def loaded_design():
    p, x = _horizontal(0.3, 20.0, pressure=40.0)
    return p.decode(x)


def test_build_sheet_and_design_file_show_the_pressure_needed(loaded_design, tmp_path):
    from pymoo_sgr import load_design, save_design, write_build_sheet

    sheet = write_build_sheet(loaded_design, tmp_path / "build_sheet.csv")
    text = sheet.read_text()
    assert "# statics: holds its weight at 40 kPa" in text
    rows = list(csv.DictReader(line for line in text.splitlines() if not line.startswith("#")))
    assert {r["pressure_needed_kpa"] for r in rows} == {"27.3136"}
    assert float(rows[0]["moment_nm"]) == pytest.approx(0.343233, rel=1e-5)
    path = save_design(loaded_design, tmp_path / "design.json")
    data = json.loads(path.read_text())
    st_ = data["statics"]
    assert st_["pressure_kpa"] == 40.0 and st_["holds"] is True
    assert st_["configurations"][0]["pressure_needed_kpa"] == pytest.approx(27.3134, rel=1e-5)
    assert data["configurations"][0]["constraints"]["g10_wrinkling"] == 0.0
    back = load_design(path, verify=True)
    assert back.G.shape == (10,) and statics(back).holds_all


def test_plot_colours_links_by_moment_ratio(loaded_design):
    from pymoo_sgr.plot import plot_design

    fig = plot_design(loaded_design, views="top")
    bands = [a for ax in fig.axes for a in ax.lines if (a.get_gid() or "").startswith("moment-")]
    assert [b.get_gid() for b in bands] == ["moment-0-1", "moment-0-2", "moment-0-3"]
    ratios = statics(loaded_design).node_ratio[0]
    assert ratios[0] > ratios[1] > ratios[2]  # the base carries most
    assert bands[0].get_color() != bands[2].get_color()
    assert "holds its weight at 40 kPa" in fig._suptitle.get_text()


def test_tolerance_reports_the_share_that_holds(loaded_design):
    from pymoo_sgr import tolerance

    exact = tolerance(loaded_design, samples=4, sigma_length=0.0, sigma_angle=0.0)
    np.testing.assert_allclose(exact.ratio, statics(loaded_design).ratio[None].repeat(4, 0),
                               rtol=1e-9)
    assert exact.p_holds == 1.0
    # built with 5 mm / 2° errors, some robots bend more; near the limit some wrinkle
    p, x = _horizontal(0.3, 20.0, pressure=27.5)
    t = tolerance(p.decode(x), samples=400, sigma_length=0.5, sigma_angle=2.0)
    assert 0.0 < t.p_holds < 1.0
    assert f"P(holds its weight at 27.5 kPa) = {t.p_holds:.4f}" in t.summary()
    # without a pressure there is nothing to report
    p, x = _horizontal(0.3, 20.0, pressure=None)
    t = tolerance(p.decode(x), samples=4)
    assert t.ratio is None and t.p_holds is None and "holds" not in t.summary()


# --- the search and the paper's GA on a paper task ----------------------------------------

#: A 2.5 cm tube of 0.1 g/cm with a 5 g tip on a paper task. The tube's radius also counts
#: in the collision checks, which leaves the designs little room: without a pressure the
#: search's design (tiny budget, seed 1) for Task 1 needs 8.05 kPa and the paper GA's
#: (setting 1, N = G = 100, seed 2) for Task 2 needs 8.12 kPa, so at the pressures below
#: the check is active, and satisfiable (measured: 7.96 and 7.93 kPa needed). A pressure
#: only a few per mille below what a design needs is not: a violation of g10 below 0.005
#: costs less than Rank Partitioning's first bin (docs/statics.md).
PAPER_STATICS = {"body_radius": 2.5, "body_mass": 0.1, "tip_mass": 5.0}
SEARCH_TASK, SEARCH_PRESSURE = 1, 7.97
GA_TASK, GA_PRESSURE = 2, 7.95


def _task(key: int) -> Task:
    return validate_task(dataclasses.replace(paper_task(key), **PAPER_STATICS))


def _holds(design, pressure: float) -> None:
    s = statics(design)
    assert design.feasible and s.holds_all, (design.violations, s.pressure_needed)
    assert s.max_pressure_needed <= pressure
    assert f"statics: holds its weight at {pressure:g} kPa" in design.summary()


def test_the_default_search_returns_a_design_that_holds():
    from pymoo_sgr import design_robot

    free_task = _task(SEARCH_TASK)
    free = design_robot(free_task, seed=1, workers=1, budget="tiny").design
    assert statics(free).max_pressure_needed > SEARCH_PRESSURE  # the check is active
    task = dataclasses.replace(free_task, pressure=SEARCH_PRESSURE)
    _holds(design_robot(task, seed=1, workers=1, budget="tiny").design, SEARCH_PRESSURE)


def test_the_paper_ga_returns_a_design_that_holds():
    from pymoo.optimize import minimize

    from pymoo_sgr import paper_settings

    def run(task):
        p = SGRProblem(task)
        res = minimize(p, paper_settings()[0].build(pop_size=100), ("n_gen", 100), seed=2)
        return p.decode(res.X)

    free_task = _task(GA_TASK)
    assert statics(run(free_task)).max_pressure_needed > GA_PRESSURE
    _holds(run(dataclasses.replace(free_task, pressure=GA_PRESSURE)), GA_PRESSURE)


def test_the_command_line_reads_the_keys_and_writes_the_pressure_needed(tmp_path, capsys):
    from conftest import run_cli
    from pymoo_sgr.task import save_task

    task = dataclasses.replace(paper_task(1), name="weighty", pressure=30.0, **PAPER_STATICS)
    save_task(task, tmp_path / "weighty.yaml")
    code, out, _ = run_cli(capsys, "tasks", "validate", str(tmp_path / "weighty.yaml"))
    assert code == 0 and "pressure 30 kPa (must hold its weight)" in out
    code, out, _ = run_cli(capsys, "optimize", str(tmp_path / "weighty.yaml"), "-a", "ga",
                           "--pop", "8", "--gen", "3", "--out", str(tmp_path / "o"),
                           "--display", "none", "--no-plot")
    assert code == 0 and "statics: " in out and "kPa" in out
    sheet = (tmp_path / "o" / "build_sheet.csv").read_text()
    assert "pressure_needed_kpa" in sheet and "# statics: " in sheet
    data = json.loads((tmp_path / "o" / "design.json").read_text())
    assert data["task"]["pressure"] == 30.0 and "statics" in data
    assert len(data["G"]) == 10 * 2


def test_masses_alone_leave_every_number_as_it_was():
    """Without a pressure the masses only add outputs: F, G and the penalty bit for bit."""
    plain = SGRProblem(paper_task(3))
    heavy = SGRProblem(dataclasses.replace(paper_task(3), body_mass=0.4, tip_mass=50.0))
    X = np.random.default_rng(5).uniform(plain.xl, plain.xu, (20, plain.n_var))
    a, b = plain.evaluation(X), heavy.evaluation(X)
    for name in ("F", "G", "penalty"):
        assert np.array_equal(getattr(a, name), getattr(b, name)), name
    assert heavy.scene.wrinkling_moment == 0.0


def test_a_study_expects_ten_constraints_per_target_with_a_pressure():
    from pymoo_sgr.study.checks import _design_sizes

    d = task_to_dict(dataclasses.replace(paper_task(2), pressure=8.0, **PAPER_STATICS))
    n_var, n_g = _design_sizes(d)
    assert n_g == 10 * 4 and n_var == SGRProblem(task_from_dict(d)).n_var
    assert _design_sizes(task_to_dict(paper_task(2)))[1] == 9 * 4


def test_html_view_colours_links_by_moment_ratio():
    pytest.importorskip("plotly")
    from matplotlib import colormaps
    from matplotlib.colors import to_hex

    from pymoo_sgr.plot import scene_plotly

    p, x = _horizontal(0.3, 20.0, pressure=20.0)  # wrinkles at the base: 0.343 / 0.251 N·m
    d = p.decode(x)
    ratios = statics(d).node_ratio[0]
    assert ratios[0] > 1.25 > 1.0 > ratios[1] > ratios[2]  # beyond the scale's red end
    fig = scene_plotly(d)
    bands = [t for t in fig.data if t.name.startswith("moment ratio ")]
    assert [t.name for t in bands] == ["moment ratio 1-1", "moment ratio 1-2",
                                       "moment ratio 1-3"]
    nodes = d.configurations[0].nodes
    for j, t in enumerate(bands):  # each band spans its link, root node j to node j + 1
        np.testing.assert_allclose(np.column_stack([t.x, t.y, t.z]), nodes[j:j + 2])
    # the colour rule by hand: red-yellow-green reversed over 0 .. 1.25, clipped above
    cmap = colormaps["RdYlGn_r"]
    assert [t.line.color for t in bands] == [to_hex(cmap(min(r / 1.25, 1.0))) for r in ratios]
    bars = [t for t in fig.data if getattr(t, "marker", None) is not None
            and t.marker.showscale]
    assert len(bars) == 1
    bar = bars[0].marker
    assert bands[0].line.color == bar.colorscale[-1][1] == to_hex(cmap(1.0))  # the top
    assert bar.cmin == 0.0 and bar.cmax == 1.25
    np.testing.assert_allclose(bar.color, ratios)  # at the root nodes 1..3
    np.testing.assert_allclose(np.column_stack([bars[0].x, bars[0].y, bars[0].z]), nodes[:3])
    assert bar.colorbar.title.text.startswith("bending moment / wrinkling moment at 20 kPa")
    assert len({t.line.color for t in bands}) == 3

    # the masses without a pressure: no bands, no colour bar, the same traces as a task
    # that says nothing about the weight
    p0, x0 = _horizontal(0.3, 20.0, pressure=None)
    plain = scene_plotly(p0.decode(x0))
    assert not [t for t in plain.data if t.name.startswith("moment ratio")]
    assert not [t for t in plain.data if getattr(t, "marker", None) is not None
                and t.marker.showscale]
    assert len(plain.data) == len(fig.data) - 4
    p1 = SGRProblem(validate_task(dataclasses.replace(p0.task, body_mass=0.0, tip_mass=0.0)))
    bare = scene_plotly(p1.decode(x0))  # the very same traces (only the caption differs)
    assert bare.to_json().split('"layout"')[0] == plain.to_json().split('"layout"')[0]
