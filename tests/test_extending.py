"""The recipes of docs/extending.md, run as a user runs them: the page's plugin modules are
written to a folder outside the package, named in PYMOO_SGR_PLUGINS, and used through the
command line — a toy algorithm and a toy export, without editing the package."""

from __future__ import annotations

import json
import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

from conftest import run_cli
from pymoo_sgr.algorithms.registry import ALGORITHM_REGISTRY
from pymoo_sgr.core import registry as reg
from pymoo_sgr.export.registry import EXPORT_REGISTRY

ROOT = Path(__file__).resolve().parents[1]
PAGE = ROOT / "docs" / "extending.md"
#: A quick paper-algorithm run (plus --out, -a).
QUICK = ["paper:1", "--pop", "10", "--gen", "2", "--seed", "3", "--no-plot", "--display",
         "none", "--threads", "1"]


def page_plugins() -> dict[str, str]:
    """The page's plugin modules: file name -> the ```python block after its marker."""
    text = PAGE.read_text(encoding="utf-8")
    found = re.findall(r"<!-- plugin: (\w+\.py) -->\n<!-- skip: next -->\n```python\n(.*?)```",
                       text, flags=re.S)
    return dict(found)


@pytest.fixture
def plugins(tmp_path, monkeypatch):
    """``use(name=source, ...)``: write plugin modules into a folder outside the package
    and name them in PYMOO_SGR_PLUGINS; every plugin's registration is undone afterwards."""
    folder = tmp_path / "plugins"
    folder.mkdir()
    monkeypatch.syspath_prepend(str(folder))
    monkeypatch.setattr(reg, "_LOADED", [])
    monkeypatch.chdir(tmp_path)
    names: list[str] = []

    def use(**modules: str) -> Path:
        for name, source in modules.items():
            (folder / f"{name}.py").write_text(source, encoding="utf-8")
            names.append(name)
        monkeypatch.setenv(reg.PLUGINS_ENV, ",".join(names))
        return folder

    yield use
    for r in (ALGORITHM_REGISTRY, EXPORT_REGISTRY):
        for name in [n for n in r._entries if n not in r._builtin]:
            r.unregister(name)
    for name in names:
        sys.modules.pop(name, None)


def test_the_page_holds_both_recipes():
    assert set(page_plugins()) == {"toy_algorithm.py", "toy_export.py"}


def test_a_toy_algorithm_from_a_plugin_runs_like_ga(plugins, capsys, tmp_path):
    plugins(toy_algorithm=page_plugins()["toy_algorithm.py"])
    code, out, _ = run_cli(capsys, "optimize", "--help")
    assert code == 0
    assert "{ga,pso,de,bbbc,toy}" in out and "pymoo's GA on Rank Partitioning" in out
    code, out, err = run_cli(capsys, "optimize", *QUICK, "-a", "TOY", "--out", "toy")
    assert code == 0, err
    meta = json.loads((tmp_path / "toy" / "design.json").read_text())["meta"]
    assert meta["algorithm"] == "toy" and meta["plugin"] == "toy_algorithm"
    assert meta["problem"] == {"rank_key": True, "constraints": False}
    assert meta["n_eval"] == 20  # --pop × --gen evaluations
    code, _, err = run_cli(capsys, "optimize", *QUICK, "-a", "ga", "--out", "ga")
    assert code == 0, err
    assert sorted(p.name for p in (tmp_path / "toy").iterdir()) == sorted(
        p.name for p in (tmp_path / "ga").iterdir())
    code, _, err = run_cli(capsys, "optimize", *QUICK, "-a", "toy", "--alpha", "0.4",
                           "--out", "x")
    assert code == 2 and "--alpha does not apply to toy" in err


def test_a_plugin_algorithm_in_a_settings_file_studio_and_plots(plugins, tmp_path):
    from pymoo_sgr.plot.study import algorithm_color
    from pymoo_sgr.studio.app import run_spec
    from pymoo_sgr.study.checks import setting_problem
    from pymoo_sgr.study.settings_file import SettingsFileError, read_settings_file

    plugins(toy_algorithm=page_plugins()["toy_algorithm.py"])
    f = tmp_path / "settings.yaml"
    f.write_text("settings:\n  - {id: 101, name: toy GA, algorithm: toy}\n")
    (s,) = read_settings_file(f, pop_size=10).settings
    assert (s.algorithm, s.factory) == ("toy", "toy_algorithm:toy")
    assert s.problem == {"rank_key": True, "constraints": False}
    assert s.termination(10, 5) == ("n_evals", 50) and setting_problem(s, 10) is None
    f.write_text("settings:\n  - {id: 101, name: x, algorithm: nope}\n")
    with pytest.raises(SettingsFileError, match=r"settings\[0\] \(id 101\)\.factory: missing "
                       r"required key \(algorithm 'nope' is no algorithm a plugin "
                       r"registered: toy;"):
        read_settings_file(f, pop_size=10)
    assert algorithm_color("toy", ["GA", "toy"]) == algorithm_color("toy", ["toy"])
    spec, _ = run_spec({"paper": 1, "name": "Task 1"}, "toy", "default", None, 10, 2, 1)
    assert spec.argv(Path("o"))[-6:] == ["--algorithm", "toy", "--pop", "10", "--gen", "2"]


def test_a_study_runs_checks_and_analyses_a_plugin_algorithm_by_name(plugins, capsys,
                                                                     tmp_path):
    plugins(toy_algorithm=page_plugins()["toy_algorithm.py"])
    f = tmp_path / "settings.yaml"
    f.write_text("settings:\n  - {id: 101, name: toy GA, algorithm: toy}\n")
    d = tmp_path / "study"
    code, out, err = run_cli(capsys, "study", "run", str(d), "--settings-file", str(f),
                             "--settings", "4,101", "--tasks", "paper:1", "--runs", "2",
                             "--pop", "8", "--gen", "2", "--serial", "--no-progress")
    assert code == 0, err
    assert "4/4 runs done" in out
    recs = [json.loads(p.read_text()) for p in (d / "runs").rglob("r*.json")]
    toy = [r for r in recs if r["setting_id"] == 101]
    assert len(toy) == 2 and all(r["status"] == "ok" and r["algorithm"] == "toy" for r in toy)
    assert all(16 <= r["n_eval"] < 24 for r in toy)  # N·G evaluations, as a paper setting
    code, out, err = run_cli(capsys, "study", "status", str(d))
    assert code == 0 and out.rstrip().endswith("complete"), out
    assert re.search(r"toy \(1\) +2/2 +0 +0 +0 ", out), out  # done, none failed or corrupt
    code, out, err = run_cli(capsys, "study", "analyze", str(d))
    assert code == 0, err
    assert "toy" in (d / "report" / "report.md").read_text()
    assert (d / "report" / "rank_by_algorithm_paper-1.png").stat().st_size > 0
    from pymoo_sgr.plot.study import algorithm_color

    assert algorithm_color("toy") == "tab:olive"  # the registration's colour
    code, out, err = run_cli(capsys, "optimize", "paper:1", "--settings-file", str(f),
                             "--setting", "101", "--pop", "8", "--gen", "2", "--out", "o",
                             "--no-plot", "--display", "none")
    assert code == 0, err
    meta = json.loads((tmp_path / "o" / "design.json").read_text())["meta"]
    assert (meta["algorithm"], meta["factory"]) == ("toy", "toy_algorithm:toy")


def test_a_toy_export_is_written_published_and_cleaned_up_later(plugins, capsys, tmp_path):
    plugins(toy_export=page_plugins()["toy_export.py"])
    code, out, _ = run_cli(capsys, "optimize", "--help")
    assert "lengths.txt" in out
    code, out, err = run_cli(capsys, "optimize", *QUICK, "-a", "ga", "--out", "o")
    assert code == 0, err
    o = tmp_path / "o"
    lines = (o / "lengths.txt").read_text().splitlines()
    design = json.loads((o / "design.json").read_text())
    assert len(lines) == len(design["link_lengths"])
    assert lines[0] == f"link 1: {design['link_lengths'][0]:.2f} cm"
    assert "lengths.txt" in design["meta"]["outputs"] and "lengths.txt" in out.splitlines()[-1]
    (o / "notes.txt").write_text("mine")
    # a later run without the plugin: the earlier design's lengths.txt goes, notes stay
    os.environ.pop(reg.PLUGINS_ENV)
    EXPORT_REGISTRY.unregister("lengths")
    code, out, err = run_cli(capsys, "optimize", *QUICK, "-a", "ga", "--out", "o")
    assert code == 2 and "already holds" in err and "lengths.txt" in err
    code, out, err = run_cli(capsys, "optimize", *QUICK, "-a", "ga", "--out", "o",
                             "--overwrite")
    assert code == 0, err
    assert not (o / "lengths.txt").exists() and (o / "notes.txt").read_text() == "mine"
    assert "lengths.txt" not in json.loads((o / "design.json").read_text())["meta"]["outputs"]


BAD_EXPORT = '''
from pymoo_sgr.export.registry import register_export


def write(design, folder, **tolerances):
    (folder / "a.txt").write_text("a")
    (folder / "b.txt").write_text("b")


register_export("sloppy", "a.txt", write)
'''

OPTIONAL_EXPORT = '''
from pymoo_sgr.export.registry import register_export


def write(design, folder, **tolerances):
    (folder / "n.txt").write_text(str(len(design.link_lengths)))


register_export("count", ("n.txt",), write, default=False, help="the number of links")
'''


def test_an_export_writing_an_undeclared_file_is_an_error_and_out_stays(plugins, capsys,
                                                                        tmp_path):
    plugins(sloppy=BAD_EXPORT)
    out = tmp_path / "o"
    out.mkdir()
    (out / "design.json").write_text("old")
    code, _, err = run_cli(capsys, "optimize", *QUICK, "-a", "ga", "--out", "o",
                           "--overwrite")
    assert code == 1
    assert "export 'sloppy' (sloppy) wrote b.txt, which it does not declare" in err
    assert sorted(p.name for p in out.iterdir()) == ["design.json"]
    assert (out / "design.json").read_text() == "old"


def test_an_optional_export_is_written_on_request(plugins, capsys, tmp_path):
    plugins(count=OPTIONAL_EXPORT)
    code, out, _ = run_cli(capsys, "optimize", "--help")
    assert "count: n.txt (the number of links)" in " ".join(out.split())
    code, _, err = run_cli(capsys, "optimize", *QUICK, "-a", "ga", "--out", "a")
    assert code == 0, err
    assert not (tmp_path / "a" / "n.txt").exists()
    code, _, err = run_cli(capsys, "optimize", *QUICK, "-a", "ga", "--out", "b",
                           "--export", "count")
    assert code == 0, err
    n = len(json.loads((tmp_path / "b" / "design.json").read_text())["link_lengths"])
    assert (tmp_path / "b" / "n.txt").read_text() == str(n)


def test_publish_refuses_an_undeclared_file_before_replacing_anything(tmp_path):
    from pymoo_sgr.cli._staging import UndeclaredOutputError, publish

    stage, out = tmp_path / "stage", tmp_path / "out"
    stage.mkdir()
    out.mkdir()
    (stage / "design.json").write_text("new")
    (stage / "extra.txt").write_text("?")
    (out / "design.json").write_text("old")
    with pytest.raises(UndeclaredOutputError, match="extra.txt"):
        publish(stage, out)
    assert (out / "design.json").read_text() == "old"


def test_publish_removes_only_our_stale_files(tmp_path):
    from pymoo_sgr.cli._staging import publish

    stage, out = tmp_path / "stage", tmp_path / "out"
    stage.mkdir()
    out.mkdir()
    (stage / "design.json").write_text(json.dumps({"meta": {"outputs": ["design.json"]}}))
    (out / "design.json").write_text(json.dumps(
        {"meta": {"outputs": ["design.json", "old_plugin.txt", "../escape.txt", ".hidden"]}}))
    for name in ("design.png", "old_plugin.txt", "notes.txt", ".hidden"):
        (out / name).write_text("x")
    (tmp_path / "escape.txt").write_text("x")
    assert [p.name for p in publish(stage, out)] == ["design.json"]
    assert sorted(p.name for p in out.iterdir()) == [".hidden", "design.json", "notes.txt"]
    assert (tmp_path / "escape.txt").exists()


@pytest.mark.parametrize("source, message", [
    (None, "plugin 'no_such_plugin' (named in the environment variable PYMOO_SGR_PLUGINS) "
           "cannot be imported: ModuleNotFoundError"),
    ("from pymoo_sgr.algorithms.registry import register_algorithm\n"
     "register_algorithm('ga', print)\n", "algorithm 'ga' is registered already"),
    ("from pymoo_sgr.export.registry import register_export\n"
     "register_export('mine', 'design.json', print)\n",
     "files: design.json is written by the export 'design' already"),
])
def test_a_bad_plugin_is_one_error_before_anything_runs(tmp_path, source, message):
    if source is not None:
        (tmp_path / "no_such_plugin.py").write_text(source)
    env = {**os.environ, reg.PLUGINS_ENV: "no_such_plugin",
           "PYTHONPATH": os.pathsep.join([str(ROOT), str(tmp_path)])}
    proc = subprocess.run([sys.executable, "-m", "pymoo_sgr.cli", "optimize", "paper:1",
                           "--out", str(tmp_path / "o")], capture_output=True, text=True,
                          env=env, cwd=tmp_path, timeout=120)
    assert proc.returncode == 1, proc.stderr
    assert proc.stderr.startswith("pymoo-sgr: error: plugin 'no_such_plugin'"), proc.stderr
    assert message in proc.stderr and len(proc.stderr.strip().splitlines()) == 1
    assert not (tmp_path / "o").exists()


NEEDY_EXPORT = '''
from pymoo_sgr.export.registry import register_export

register_export("needy", "needy.txt", print, needs=("no_such_package_for_sgr",),
                install="pip install no-such-package")
'''


def test_an_export_needing_a_missing_package_stops_before_any_work(plugins, capsys, tmp_path):
    plugins(needy=NEEDY_EXPORT)
    code, _, err = run_cli(capsys, "optimize", *QUICK, "-a", "ga", "--out", "o")
    assert code == 2
    assert ("the export needy needs no_such_package_for_sgr (pip install no-such-package)"
            in err)
    assert not (tmp_path / "o").exists()
