"""Pictures: the scene views (task, design), convergence plots, the plotly HTML view."""

from __future__ import annotations

import csv
import importlib.util
import json
import re
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import matplotlib.image as mpimg  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402
from pymoo.core.callback import Callback  # noqa: E402
from pymoo.optimize import minimize  # noqa: E402

from pymoo_sgr import GA, ConvergenceCallback, SGRError, SGRProblem, paper_task  # noqa: E402
from pymoo_sgr.model.geometry import orientation_segments  # noqa: E402
from pymoo_sgr.plot import (  # noqa: E402
    VIEWS,
    PlotError,
    design_html,
    plot_convergence,
    plot_design,
    plot_task,
    read_log,
    scene_plotly,
)
from pymoo_sgr.plot.convergence import REQUIRED  # noqa: E402

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"


class _Both(Callback):
    """Forward every generation to several callbacks (pymoo's collection skips notify)."""

    def __init__(self, *callbacks: Callback) -> None:
        super().__init__()
        self.callbacks = callbacks

    def __call__(self, algorithm) -> None:
        for cb in self.callbacks:
            cb(algorithm)


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    """A quick GA run on paper Task 1, logged in memory, to CSV and to JSONL."""
    folder = tmp_path_factory.mktemp("run")
    mem = ConvergenceCallback()
    to_csv = ConvergenceCallback(folder / "log.csv")
    to_jsonl = ConvergenceCallback(folder / "log.jsonl")
    problem = SGRProblem(paper_task(1))
    res = minimize(problem, GA(pop_size=20), ("n_gen", 5), seed=1,
                   callback=_Both(mem, to_csv, to_jsonl))
    return {"design": problem.decode(res.X), "mem": mem, "csv": folder / "log.csv",
            "jsonl": folder / "log.jsonl"}


@pytest.fixture(scope="module")
def random_design():
    """A random (almost surely infeasible) design for paper Task 3 (8 targets)."""
    problem = SGRProblem(paper_task(3))
    rng = np.random.default_rng(3)
    return problem.decode(rng.uniform(problem.xl, problem.xu))


def _gid(ax, gid):
    return [a for a in ax.get_children() if a.get_gid() == gid]


def _config_line(ax, i):
    lines = [a for a in ax.get_lines() if a.get_gid() == f"configuration-{i}"]
    assert len(lines) == 1
    return np.column_stack(lines[0].get_data_3d())


# --- the data the pictures rely on ------------------------------------------------------

@pytest.mark.parametrize("which", ["run", "random"])
def test_nodes_end_at_the_everted_length_and_fold_onto_the_tip(which, run, random_design):
    design = run["design"] if which == "run" else random_design
    for c in design.configurations:
        nodes = np.asarray(c.nodes)
        last = np.linalg.norm(nodes[c.n_bar] - nodes[c.n_bar - 1])
        assert last == pytest.approx(c.l_cut, abs=1e-9)
        assert c.everted_lengths[c.n_bar - 1] == pytest.approx(c.l_cut)
        np.testing.assert_allclose(nodes[c.n_bar:], np.broadcast_to(nodes[c.n_bar],
                                                                     nodes[c.n_bar:].shape))


# --- the design figure --------------------------------------------------------------------

@pytest.mark.parametrize("which", ["run", "random"])
def test_design_draws_only_the_everted_links(which, run, random_design):
    design = run["design"] if which == "run" else random_design
    n = design.task.n_links
    assert any(c.n_bar < n for c in design.configurations)  # there are folded links to hide
    fig = plot_design(design)
    assert len(fig.axes) == 3  # isometric, top (x–y), side (x–z)
    for ax in fig.axes:
        for c in design.configurations:
            pts = _config_line(ax, c.target)
            assert len(pts) - 1 == c.n_bar  # one drawn segment per everted link
            np.testing.assert_allclose(pts, np.asarray(c.nodes)[: c.n_bar + 1])
            assert np.linalg.norm(pts[-1] - pts[-2]) == pytest.approx(c.l_cut, abs=1e-9)
            seglen = np.linalg.norm(np.diff(pts, axis=0), axis=1)
            np.testing.assert_allclose(seglen, c.everted_lengths[: c.n_bar], atol=1e-9)
        configs = [a for a in ax.get_lines() if str(a.get_gid()).startswith("configuration")]
        assert len(configs) == len(design.configurations)


def test_design_axes_are_equal_scaled_with_z_down(run):
    fig = plot_design(run["design"], views=tuple(VIEWS))
    assert len(fig.axes) == len(VIEWS)
    for ax, (view, (elev, azim)) in zip(fig.axes, VIEWS.items(), strict=True):
        (name,) = [t.get_text() for t in ax.texts if t.get_gid() == "view-name"]
        plane = {"top": " (x–y)", "front": " (x–z)", "side": " (y–z)"}.get(view, "")
        assert name == view + plane
        assert ax.zaxis_inverted() and ax.yaxis_inverted() and not ax.xaxis_inverted()
        lo, hi = np.array([ax.get_xlim(), ax.get_ylim(), ax.get_zlim()]).T
        assert hi[2] < lo[2]  # z limits run from the floor (bottom) up
        spans = np.abs(hi - lo)
        box = np.asarray(ax.get_box_aspect())
        np.testing.assert_allclose(box / box[0], spans / spans[0], rtol=1e-9)
        assert (ax.elev, ax.azim) == (elev, azim)
        labels = [ax.get_xlabel(), ax.get_ylabel(), ax.get_zlabel()]
        flat = {"top": 2, "front": 1, "side": 0}.get(view)
        expected = ["x (cm)", "y (cm)", "z (cm, down)"]
        if flat is not None:  # the axis along the line of sight: no ticks, no label
            expected[flat] = ""
            assert len([ax.get_xticks(), ax.get_yticks(), ax.get_zticks()][flat]) == 0
        assert labels == expected
        # every drawn node lies inside the axes box
        for c in run["design"].configurations:
            pts = _config_line(ax, c.target)
            assert np.all(pts >= np.minimum(lo, hi)) and np.all(pts <= np.maximum(lo, hi))


def test_design_caption_and_legend(run, random_design):
    d = run["design"]
    fig = plot_design(d, title="my robot")
    text = fig.get_suptitle()
    assert text.startswith("my robot\n")
    assert f"IK {d.objectives['IK']:.3f} cm" in text and f"LEN {d.objectives['LEN']:.2f} cm" \
        in text and "UND" in text and "LtS" in text and "LoS" in text
    assert ("feasible" in text) and (("INFEASIBLE" in text) == (not d.feasible))
    labels = [t.get_text() for t in fig.legends[0].get_texts()]
    for c in d.configurations:
        assert any(lab.startswith(f"target {c.target + 1}: ε={c.eps}, n̄={c.n_bar}")
                   for lab in labels)
    bad = plot_design(random_design).get_suptitle()
    assert not random_design.feasible and "INFEASIBLE" in bad


def test_design_numbers_every_everted_joint_at_its_node(run):
    d = run["design"]
    for ax in plot_design(d).axes:
        for c in d.configurations:
            labels = {t.get_gid(): t for t in ax.texts
                      if str(t.get_gid()).startswith(f"joint-{c.target}-")}
            assert sorted(labels) == sorted(f"joint-{c.target}-{j}"
                                            for j in range(1, c.n_bar + 1))
            for j in range(1, c.n_bar + 1):
                t = labels[f"joint-{c.target}-{j}"]
                assert t.get_text().strip() == str(j)
                np.testing.assert_allclose(t.get_position_3d(), c.nodes[j - 1])
    bare = plot_design(d, joint_numbers=False).axes[0]
    assert not [t for t in bare.texts if str(t.get_gid()).startswith("joint-")]


def test_design_scene_has_obstacles_targets_and_home(run):
    d = run["design"]
    ax = plot_design(d, views="iso").axes[0]
    for k in range(len(d.task.obstacles)):
        assert len(_gid(ax, f"obstacle-{k}")) == 5  # side, two caps, two rims
    for c in d.configurations:
        (seg,) = _gid(ax, f"segment-{c.target}")
        np.testing.assert_allclose(np.column_stack(seg.get_data_3d()), c.segment)
        assert len(_gid(ax, f"target-{c.target}")) == 1
        assert len(_gid(ax, f"approach-{c.target}")) == 1
    assert len(_gid(ax, "home")) == 1 and len(_gid(ax, "home-orientation")) == 1


def test_design_into_a_given_figure(run):
    fig = Figure()
    assert plot_design(run["design"], fig=fig) is fig and len(fig.axes) == 3
    with pytest.raises(PlotError, match="fig: expected an empty figure"):
        plot_design(run["design"], fig=fig)


@pytest.mark.parametrize("views, message", [
    (("iso", "bird"), "unknown view 'bird'"),
    ((), "at least one"),
])
def test_bad_views_raise(run, views, message):
    with pytest.raises(PlotError, match=message):
        plot_design(run["design"], views=views)
    with pytest.raises(SGRError, match=message):
        plot_task(paper_task(1), views=views)


def test_wrong_object_types_raise(run):
    with pytest.raises(PlotError, match="design: expected a pymoo_sgr Design, got Task"):
        plot_design(paper_task(1))
    with pytest.raises(PlotError, match="task: expected a pymoo_sgr Task, got Design"):
        plot_task(run["design"])


# --- the task figure ----------------------------------------------------------------------

@pytest.mark.parametrize("k", [1, 2, 3])
def test_task_figure(k):
    task = paper_task(k)
    fig = plot_task(task)
    ends = orientation_segments(task)
    for ax in fig.axes:
        assert ax.zaxis_inverted()
        texts = {t.get_gid(): t.get_text().strip() for t in ax.texts}
        assert texts.pop("view-name").split(" ")[0] in VIEWS
        assert texts == {f"label-{i}": f"T{i + 1}" for i in range(task.n_targets)}
        for i, t in enumerate(task.targets):
            (seg,) = _gid(ax, f"segment-{i}")
            np.testing.assert_allclose(np.column_stack(seg.get_data_3d()),
                                       [t.position, ends[i]])
        obstacles = {a.get_gid() for a in ax.get_children()
                     if str(a.get_gid()).startswith("obstacle-")}
        assert len(obstacles) == len(task.obstacles)
        assert not [a for a in ax.get_lines() if str(a.get_gid()).startswith("configuration")]
        assert len(_gid(ax, "floor")) == 1
        # the floor (z_max) is inside the box, at its bottom
        assert max(ax.get_zlim()) >= task.z_limits[1]
    assert f"{task.n_targets} targets" in fig.get_suptitle()


@pytest.mark.parametrize("fmt", ["png", "svg", "pdf"])
def test_figures_save(fmt, tmp_path, run):
    for name, fig in (("design", plot_design(run["design"])), ("task", plot_task(paper_task(2))),
                      ("conv", plot_convergence(run["mem"]))):
        path = tmp_path / f"{name}.{fmt}"
        fig.savefig(path, dpi=50)
        data = path.read_bytes()
        assert len(data) > 1000
        if fmt == "png":
            img = mpimg.imread(path)
            assert img.ndim == 3 and img.shape[0] > 100 and img.shape[1] > 100
            assert img[..., :3].std() > 0.01  # not a blank picture
        elif fmt == "svg":
            assert b"<svg" in data[:2000]
        else:
            assert data.startswith(b"%PDF") and b"%%EOF" in data[-64:]


# --- convergence --------------------------------------------------------------------------

def test_convergence_sources_give_identical_data(run):
    sources = [run["mem"], run["mem"].data, run["csv"], str(run["jsonl"])]
    logs = [read_log(s) for s in sources]
    assert set(logs[0]) == set(REQUIRED) and len(logs[0]["n_gen"]) == 5
    np.testing.assert_array_equal(logs[0]["n_gen"], [1, 2, 3, 4, 5])
    for other in logs[1:]:
        for k in REQUIRED:
            np.testing.assert_array_equal(other[k], logs[0][k], err_msg=k)
    plotted = []
    for s in sources:
        fig = plot_convergence(s)
        plotted.append({a.get_gid(): a.get_ydata() for ax in fig.axes for a in ax.get_lines()})
    for other in plotted[1:]:
        assert other.keys() == plotted[0].keys()
        for k in other:
            np.testing.assert_array_equal(other[k], plotted[0][k])


def _fake_log(ik, feasible):
    n = len(ik)
    return {"n_gen": list(range(1, n + 1)), "IK": ik, "LtS": [3] * n, "UND": [10] * n,
            "LoS": [2] * n, "LEN": [200.0] * n, "penalty": [0.0 if f else 100.0 for f in
                                                              feasible],
            "feasible": feasible}


def test_convergence_panels_floor_and_infeasible_shading():
    fig = plot_convergence(_fake_log([5.0, 2.0, 0.0, 0.5, 0.0, 0.0],
                                     [False, False, True, False, True, True]))
    ax = fig.axes[0]
    assert ax.get_yscale() == "log" and len(fig.axes) == 6
    (ik,) = [a for a in ax.get_lines() if a.get_gid() == "conv-IK"]
    np.testing.assert_array_equal(ik.get_ydata(), [5.0, 2.0, 1e-3, 0.5, 1e-3, 1e-3])
    (zero,) = [a for a in ax.get_lines() if a.get_gid() == "conv-IK-zero"]
    np.testing.assert_array_equal(zero.get_xdata(), [3, 5, 6])
    labels = [t.get_text() for t in ax.get_legend().get_texts()]
    assert any("IK = 0" in lab and "0.001 cm" in lab for lab in labels)
    assert "infeasible best" in labels
    for a in fig.axes:  # two runs of infeasible generations, 1-2 and 4, shaded everywhere
        spans = sorted((p.get_x(), p.get_x() + p.get_width()) for p in a.patches
                       if p.get_gid() == "infeasible")
        assert spans == [(0.5, 2.5), (3.5, 4.5)]
    gids = {a.get_gid() for a in fig.axes[1:] for a in a.get_lines()}
    assert gids == {f"conv-{k}" for k in ("LtS", "UND", "LoS", "LEN", "penalty")}


def test_convergence_floor_goes_below_tiny_positive_ik():
    fig = plot_convergence(_fake_log([2e-5, 0.0], [True, True]))
    (ik,) = [a for a in fig.axes[0].get_lines() if a.get_gid() == "conv-IK"]
    np.testing.assert_allclose(ik.get_ydata(), [2e-5, 2e-6])  # the positive value unchanged


def test_convergence_bad_logs(tmp_path, run):
    rows = list(csv.DictReader(run["csv"].open()))
    no_ik = tmp_path / "no_ik.csv"
    with no_ik.open("w", newline="") as fh:
        w = csv.DictWriter(fh, [k for k in rows[0] if k != "IK"], extrasaction="ignore")
        w.writeheader()
        w.writerows(rows)
    with pytest.raises(PlotError, match=r"missing field\(s\) IK"):
        plot_convergence(no_ik)
    bad_feas = tmp_path / "bad.jsonl"
    recs = [json.loads(line) for line in run["jsonl"].read_text().splitlines()]
    recs[2]["feasible"] = "maybe"
    bad_feas.write_text("\n".join(json.dumps(r) for r in recs) + "\n")
    with pytest.raises(PlotError, match="'feasible', generation row 3: expected true/false"):
        read_log(bad_feas)
    broken = tmp_path / "broken.jsonl"
    broken.write_text(run["jsonl"].read_text() + "{not json\n")
    with pytest.raises(PlotError, match="line 6: not JSON"):
        read_log(broken)
    with pytest.raises(PlotError, match="no such file"):
        read_log(tmp_path / "missing.csv")
    with pytest.raises(PlotError, match="no generations recorded"):
        read_log({k: [] for k in REQUIRED})
    with pytest.raises(PlotError, match="'LEN', generation row 1: expected a number"):
        read_log({**_fake_log([1.0], [True]), "LEN": ["long"]})
    with pytest.raises(PlotError, match="negative distance"):
        read_log(_fake_log([1.0, -2.0], [True, True]))
    with pytest.raises(PlotError, match="different lengths"):
        read_log({**_fake_log([1.0, 2.0], [True, True]), "LoS": [1]})
    with pytest.raises(PlotError, match="expected a ConvergenceCallback"):
        read_log(42)
    with pytest.raises(PlotError, match="ik_floor"):
        plot_convergence(run["mem"], ik_floor=0.0)


# --- the plotly view ----------------------------------------------------------------------

def test_html_view(run, tmp_path):
    pytest.importorskip("plotly")
    d = run["design"]
    fig = scene_plotly(d)
    configs = [t for t in fig.data if t.name.startswith("configuration ")]
    assert [t.name for t in configs] == [f"configuration {c.target + 1}"
                                         for c in d.configurations]
    for t, c in zip(configs, d.configurations, strict=True):
        pts = np.column_stack([t.x, t.y, t.z])
        np.testing.assert_allclose(pts, np.asarray(c.nodes)[: c.n_bar + 1])
    assert sum(t.type == "mesh3d" for t in fig.data) == len(d.task.obstacles)
    assert sum(t.type == "cone" for t in fig.data) == d.task.n_targets + 1  # + home base
    scene = fig.layout.scene
    assert scene.aspectmode == "data" and scene.zaxis.autorange == "reversed"
    assert scene.yaxis.autorange == "reversed"
    path = tmp_path / "sub" / "design.html"
    html = design_html(d, path)
    assert path.read_text(encoding="utf-8") == html
    assert "<html>" in html[:100]
    # offline by default: plotly.js is in the file, nothing is loaded from the internet
    assert not re.search(r"<script[^>]*\bsrc=", html) and len(html) > 1_000_000
    assert "cdn.plot.ly" in design_html(d, include_plotlyjs="cdn")
    for c in d.configurations:
        assert html.count(f'"name":"configuration {c.target + 1}"') == 1
    task_only = scene_plotly(paper_task(3))
    assert not [t for t in task_only.data if t.name.startswith("configuration")]
    assert sum(t.name.startswith("target ") for t in task_only.data) == 8
    with pytest.raises(PlotError, match="expected a pymoo_sgr Design or Task"):
        design_html("paper:1")


def test_html_without_plotly_says_how_to_install(run, monkeypatch):
    monkeypatch.setitem(sys.modules, "plotly", None)
    monkeypatch.setitem(sys.modules, "plotly.graph_objects", None)
    with pytest.raises(SGRError, match=r'pip install "pymoo-sgr\[html\]"'):
        design_html(run["design"])


# --- the example script ------------------------------------------------------------------

def test_example_plot_design(tmp_path, capsys):
    spec = importlib.util.spec_from_file_location("plot_design_example",
                                                  EXAMPLES / "plot_design.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    out = module.main(["--task", "1", "--pop", "10", "--gen", "2", "--seed", "2",
                       "--out", str(tmp_path)])
    for name in ("design", "task", "convergence"):
        assert out[name] == tmp_path / f"{name}.png"
        img = mpimg.imread(out[name])
        assert img.shape[0] > 200 and img.shape[1] > 200
    assert len(read_log(out["log"])["n_gen"]) == 2
    assert "Design for paper-task-1" in capsys.readouterr().out


def test_save_figure_replaces_the_file_whole_or_not_at_all(tmp_path):
    # a drawing that fails half-way leaves the old image as it was (and no temporary file)
    from pymoo_sgr.plot.save import save_figure

    out = tmp_path / "design.png"
    out.write_bytes(b"the old image")

    class Failing(Figure):
        def savefig(self, fname, *args, **kwargs):
            target = open(fname, "wb") if isinstance(fname, (str, Path)) else fname
            target.write(b"half an image")
            if target is not fname:
                target.close()
            raise RuntimeError("drawing failed")

    with pytest.raises(RuntimeError, match="drawing failed"):
        save_figure(Failing(), out)
    assert out.read_bytes() == b"the old image"
    assert [p.name for p in tmp_path.iterdir()] == ["design.png"]
    save_figure(Figure(), out)  # and a good one replaces it with a PNG
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_design_html_replaces_the_file_whole_or_not_at_all(tmp_path, rename_fails):
    pytest.importorskip("plotly")
    from pymoo_sgr.plot import design_html

    out = tmp_path / "design.html"
    out.write_text("the old page", encoding="utf-8")  # a plain write: not affected
    with pytest.raises(OSError, match="disk full"):
        design_html(paper_task(1), out, include_plotlyjs="cdn")
    assert out.read_text(encoding="utf-8") == "the old page"
    assert [p.name for p in tmp_path.iterdir()] == ["design.html"]


def test_task3_design_labels_do_not_overlap_at_the_default_size():
    """design.png of Task 3 (8 targets; in the front view all in line with the eye): no two
    tick labels of an axis, no two target labels and no target label and tick label of a
    view overlap (their text boxes, as drawn at the default size)."""
    import itertools

    from pymoo_sgr.plot.scene import _renderer, axes_texts, text_box

    problem = SGRProblem(paper_task(3))
    rng = np.random.default_rng(0)
    design = problem.decode(problem.xl + rng.random(problem.n_var) * (problem.xu - problem.xl))
    fig = plot_design(design, visit_order=True)
    renderer = _renderer(fig)
    n_labels = 0
    for ax in fig.axes:
        if not hasattr(ax, "zaxis"):
            continue
        ticks, labels = axes_texts(ax)
        n_labels += len(labels)
        for axis in (ax.xaxis, ax.yaxis, ax.zaxis):
            boxes = [text_box(t, renderer) for t in axis.get_ticklabels()
                     if t.get_visible() and t.get_text()]
            for a, b in itertools.combinations(boxes, 2):
                assert not a.overlaps(b), (ax.get_title(), "tick labels overlap")
        tick_boxes = [text_box(t, renderer) for t in ticks]
        label_boxes = [(t.get_text(), text_box(t, renderer)) for t in labels]
        for (ta, a), (tb, b) in itertools.combinations(label_boxes, 2):
            assert not a.overlaps(b), (ta, tb)
        for text, a in label_boxes:
            assert not any(a.overlaps(b) for b in tick_boxes), text
    assert n_labels == 3 * 8  # every target labelled in every view
