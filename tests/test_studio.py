"""The studio without a browser: the task form (the page's fields ↔ the task file's dict,
problems placed beside their field in the words of ``tasks validate``), the run requests,
the run manager (one run at a time, cancel) and the server's routes and assets."""

from __future__ import annotations

import math
import time
from pathlib import Path

import pytest
import yaml

from conftest import run_cli
from pymoo_sgr.core.errors import SGRError, TaskError
from pymoo_sgr.studio import form
from pymoo_sgr.task import paper_task, task_to_dict, wall


def _state(source: str = "paper:1") -> form.FormState:
    return form.form_from_dict(form.source_dict(source))


def _dict(s: form.FormState, **changes) -> tuple[dict, list[str]]:
    values = dict(numbers=s.numbers, first_joint_fixed=s.first_joint_fixed, name=s.name,
                  targets=s.targets, cylinders=s.cylinders, builders=s.builders, other=s.other)
    values.update(changes)
    return form.dict_from_form(**values)


@pytest.mark.parametrize("k", [1, 2, 3])
def test_a_paper_task_goes_through_the_form_unchanged(k):
    d, extra = _dict(_state(f"paper:{k}"))
    checked = form.check(d, extra)
    assert extra == [] and checked.problems == {}
    assert checked.task == paper_task(k)
    assert form.paper_id_of(checked.task) == k


def test_a_target_out_of_reach_is_reported_beside_the_targets_in_the_validators_words(
        tmp_path, capsys):
    s = _state()
    rows = [dict(r) for r in s.targets]
    rows[0]["x"] = 3000.0
    d, extra = _dict(s, targets=rows)
    checked = form.check(d, extra)
    assert checked.task is None
    shown = checked.problems["targets"]
    assert any(p.startswith("targets[0].position: ") and "farther than the robot can reach"
               in p for p in shown)
    assert form.problem_rows(shown, "targets") == {0}
    # the same lines as `pymoo-sgr tasks validate` prints for that task file
    f = tmp_path / "t.yaml"
    f.write_text(yaml.safe_dump(d), encoding="utf-8")
    code, out, _ = run_cli(capsys, "tasks", "validate", str(f))
    assert code == 1
    assert out.splitlines() == [f"{f}: {p}" for p in shown]


def test_moving_the_target_back_gives_the_paper_task_again():
    s = _state()
    rows = [dict(r) for r in s.targets]
    x0 = rows[0]["x"]
    rows[0]["x"] = 3000.0
    assert not form.check(*_dict(s, targets=rows)).ok
    rows[0]["x"] = x0
    assert form.check(*_dict(s, targets=rows)).task == paper_task(1)


@pytest.mark.parametrize("problem, slot", [
    ("n_links: expected an integer >= 1, got None", "n_links"),
    ("length_bounds: lmin must be < lmax, got [70, 25]", "length_bounds"),
    ("angle_bounds.x: θmin must be < θmax", "angle_bounds"),
    ("first_joint_angle: expected 2 finite numbers", "first_joint"),
    ("home_base.position: inside obstacles[0]", "home_base"),
    ("targets[3].orientation: expected 2 finite numbers", "targets"),
    ("obstacles[1] (wall, cylinder 2 of 5): ...", "obstacles"),
    ("obstacles[0].wall.start: expected 2 numbers", "obstacles"),
    ("z_limits: zmin must be < zmax", "z_limits"),
    ("n_linksx: unknown key", "general"),
    ("unknown key 'robust' (expected one of ...)", "general"),
])
def test_each_problem_goes_to_the_slot_of_its_field(problem, slot):
    assert form.slot_of(problem) == slot


def test_an_empty_field_is_none_and_the_schema_names_it():
    s = _state()
    numbers = {**s.numbers, "n_links": None, "lmax": None}
    checked = form.check(*_dict(s, numbers=numbers))
    assert not checked.ok
    assert [p.split(":")[0] for p in checked.problems["n_links"]] == ["n_links"]
    assert [p.split(":")[0] for p in checked.problems["length_bounds"]] == ["length_bounds"]


def test_an_empty_task_asks_for_a_target():
    checked = form.check(form.source_dict(form.EMPTY_SOURCE))
    assert checked.problems == {"targets": ["targets: at least one target is required"]}


@pytest.mark.parametrize("rx, ry", [(0.0, 0.0), (-15.0, 65.0), (30.0, -20.0), (90.0, 10.0),
                                    (-120.0, 45.0)])
def test_the_approach_direction_and_its_angles_agree(rx, ry):
    from pymoo_sgr.task.model import approach_direction

    row = form.target_row({"position": [0, 0, 100], "orientation": [rx, ry]})
    u = approach_direction((rx, ry))
    assert [row["ux"], row["uy"], row["uz"]] == pytest.approx(list(u), abs=1e-6)
    back = form.angles_of(list(u))
    assert back == pytest.approx((rx, ry), abs=1e-9)


def test_editing_the_direction_turns_the_angles_and_the_angles_turn_the_direction():
    row = form.target_row({"position": [10, 0, 100], "orientation": [0.0, 0.0]})
    edited = {**row, "ux": 0.0, "uy": -1.0, "uz": 1.0}  # not unit length: normalised
    (new,) = form.with_directions([edited], [row])
    assert (new["rx"], new["ry"]) == pytest.approx((45.0, 0.0))
    assert (new["ux"], new["uy"], new["uz"]) == pytest.approx((0.0, -math.sqrt(0.5),
                                                               math.sqrt(0.5)))
    turned = {**new, "ry": 30.0}
    (again,) = form.with_directions([turned], [new])
    assert again["rx"] == pytest.approx(45.0) and again["ry"] == 30.0
    assert again["ux"] == pytest.approx(0.5)
    assert form.angles_of([0.0, 0.0, 0.0]) is None


def test_a_builder_row_builds_what_the_builder_builds():
    s = _state()
    params = "{start: [0, 60], end: [60, 60], radius: 3, height: 100, count: 4}"
    d, extra = _dict(s, builders=[{"kind": "wall", "parameters": params}])
    checked = form.check(d, extra)
    assert checked.ok, checked.problems
    expected = wall((0, 60), (60, 60), radius=3, height=100, count=4)
    assert checked.task.obstacles[len(s.cylinders):] == tuple(expected)
    # and a task file with a builder entry loads into a builder row
    again = form.form_from_dict(d)
    assert [b["kind"] for b in again.builders] == ["wall"]
    assert form.check(*_dict(again)).task == checked.task


def test_a_bad_builder_is_reported_at_its_obstacle_index():
    s = _state()
    rows = [{"kind": "wall", "parameters": "{start: [0, 60], end: [60, 60], radius: -3, "
             "height: 100}"}, {"kind": "box", "parameters": "{half_size: [oops"}]
    checked = form.check(*_dict(s, builders=rows))
    lines = checked.problems["obstacles"]
    n = len(s.cylinders)
    assert any(p.startswith(f"obstacles[{n}].wall.radius: ") for p in lines), lines
    assert any(p.startswith(f"obstacles[{n + 1}].box: parameters are not YAML") for p in lines)


def test_other_keys_are_kept_and_checked_by_the_schema():
    s = _state()
    assert "description" in s.other
    checked = form.check(*_dict(s, other=s.other + "colour: red\n"))
    (line,) = checked.problems["general"]
    assert "colour" in line
    bad = form.check(*_dict(s, other="description: [unclosed"))
    assert bad.problems["general"][0].startswith("other keys: not YAML")
    twice = form.check(*_dict(s, other="n_links: 5\n"))
    assert twice.problems["general"] == ["other keys: 'n_links' is edited in its own field"]


def test_a_task_files_text_loads_even_with_problems_and_malformed_text_is_the_packages_error():
    d = task_to_dict(paper_task(1))
    d["n_links"] = 0
    loaded = form.parse_task_text(yaml.safe_dump(d), "yaml", "mine.yaml")
    assert form.form_from_dict(loaded).numbers["n_links"] == 0
    with pytest.raises(TaskError, match="malformed YAML"):
        form.parse_task_text("targets: [unclosed", "yaml", "mine.yaml")
    with pytest.raises(TaskError, match="malformed JSON"):
        form.parse_task_text("{", "json", "mine.json")
    with pytest.raises(TaskError, match="a mapping at the top level"):
        form.parse_task_text("- 1\n- 2\n", "yaml", "mine.yaml")


# ---------------------------------------------------------------- run requests

def _valid(paper: int | None = 1) -> dict:
    return {"text": form.task_text(paper_task(1)), "name": "paper-task-1", "paper": paper}


def test_a_run_request_names_the_field_at_fault():
    from pymoo_sgr.studio.app import run_spec

    with pytest.raises(SGRError, match="the task has problems"):
        run_spec(None, "search", "tiny", None, None, None, 1)
    with pytest.raises(SGRError, match="seed: expected an integer >= 0, got -1"):
        run_spec(_valid(), "search", "tiny", None, None, None, -1)
    with pytest.raises(SGRError, match="population: applies to a paper setting only"):
        run_spec(_valid(), "search", "tiny", None, 20, None, 1)
    with pytest.raises(SGRError, match=r"setting id: expected an id in 1\.\.59, got 99"):
        run_spec(_valid(), "setting", "tiny", 99, None, None, 1)
    with pytest.raises(SGRError, match="generations: expected an integer >= 1, got 0"):
        run_spec(_valid(), "setting", "tiny", 4, None, 0, 1)


def test_a_run_request_runs_a_paper_task_as_itself_and_an_edited_task_from_its_file(tmp_path):
    from pymoo_sgr.studio.app import run_spec

    spec, text = run_spec(_valid(), "search", "tiny", None, None, None, 3)
    assert text is None
    assert spec.argv(tmp_path) == ["optimize", "paper:1", "--out", str(tmp_path), "--seed",
                                   "3", "--display", "table", "--budget", "tiny"]
    spec, text = run_spec(_valid(None), "setting", "tiny", 4, 20, 3, 0)
    assert text == _valid()["text"]
    assert spec.argv(tmp_path)[-6:] == ["--setting", "4", "--pop", "20", "--gen", "3"]
    spec, _ = run_spec(_valid(), "PSO", "tiny", None, None, 7, 0)
    assert spec.argv(tmp_path)[-4:] == ["--algorithm", "pso", "--gen", "7"]
    assert spec.algorithm == "pso" and spec.n_gen == 7
    spec, _ = run_spec(_valid(), "search", "tiny", None, None, None, 1, 1)
    assert spec.argv(tmp_path)[-4:] == ["--budget", "tiny", "--workers", "1"]
    with pytest.raises(SGRError, match="workers: expected an integer >= 1"):
        run_spec(_valid(), "search", "tiny", None, None, None, 1, 0)
    with pytest.raises(SGRError, match="workers: applies to the search only"):
        run_spec(_valid(), "GA", "tiny", None, None, None, 1, 2)
    with pytest.raises(SGRError, match="setting id: applies to 'a paper setting' only"):
        run_spec(_valid(), "GA", "tiny", 3, None, None, 0)


# ---------------------------------------------------------------- the run manager

LONG = dict(task="paper:1", task_name="paper-task-1", setting=4, pop=4, gen=100000)


def _wait(pred, timeout: float = 120.0) -> None:
    deadline = time.monotonic() + timeout
    while not pred():
        assert time.monotonic() < deadline, "timed out"
        time.sleep(0.05)


def test_one_run_at_a_time_and_cancel_ends_it_and_removes_its_folder(tmp_path):
    import os

    from pymoo_sgr.studio.runs import RunManager, RunSpec

    lines: list[str] = []
    manager = RunManager(tmp_path / "out", log=lines.append)
    run, why = manager.start(RunSpec(**LONG))
    assert why == "" and run.folder.is_dir() and run.folder.parent == tmp_path / "out"
    second, why = manager.start(RunSpec(**LONG))
    assert second is None
    assert why.startswith("run 1 is still going") and "cancel it" in why
    _wait(lambda: run.state == "running")  # generations are coming
    assert 0.0 < run.fraction < 1.0 and run.message.startswith("generation ")
    pid = manager._proc.pid
    assert manager.cancel() == "run 1 cancelled"
    assert run.state == "cancelled" and not run.active
    assert list((tmp_path / "out").iterdir()) == []  # the folder and any staging: gone
    with pytest.raises(ProcessLookupError):
        os.killpg(pid, 0)  # the command's whole process group has ended
    assert manager.cancel() == "no run is going"
    assert any("run 1: pymoo-sgr optimize paper:1" in line for line in lines)


def test_a_failed_run_shows_the_commands_message(tmp_path):
    from pymoo_sgr.studio.runs import RunManager, RunSpec

    manager = RunManager(tmp_path / "out", log=lambda line: None)
    run, _ = manager.start(RunSpec(**{**LONG, "pop": 10**9}))
    _wait(lambda: not run.active)
    assert run.state == "failed"
    assert "--pop" in run.message and "expected at most" in run.message
    assert manager.finished == {}


# ---------------------------------------------------------------- the server

@pytest.fixture(scope="module")
def studio(tmp_path_factory):
    from pymoo_sgr.studio.app import Studio

    return Studio(tmp_path_factory.mktemp("studio") / "out")


def test_the_page_and_its_scripts_are_served_by_the_studio_itself(studio):
    import re

    client = studio.app.server.test_client()
    page = client.get("/")
    assert page.status_code == 200
    html = page.get_data(as_text=True)
    sources = re.findall(r'(?:src|href)="([^"]+)"', html)
    assert sources and all(s.startswith("/") for s in sources), sources
    assert client.get("/assets/studio.css").status_code == 200


def test_only_a_finished_runs_own_files_are_served(studio, tmp_path):
    client = studio.app.server.test_client()
    assert client.get("/run-files/1/design.json").status_code == 404
    folder = tmp_path / "run"
    folder.mkdir()
    (folder / "build_sheet.csv").write_text("a,b\n")
    (folder / "secret.txt").write_text("no")
    studio.runs.finished[7] = folder
    got = client.get("/run-files/7/build_sheet.csv")
    assert got.status_code == 200 and got.data == b"a,b\n"
    assert "attachment" in got.headers["Content-Disposition"]
    assert client.get("/run-files/7/secret.txt").status_code == 404
    for sneaky in ("/run-files/7/..%2Fsecret.txt", "/run-files/7/%2E%2E/secret.txt"):
        assert client.get(sneaky).data != b"no"  # the page's own 404 or its index page


def test_a_bad_input_in_a_callback_is_a_message_not_an_error(capsys):
    from pymoo_sgr.studio.app import guarded

    @guarded(2, 1)
    def bad(x):
        raise SGRError("seed: expected an integer >= 0, got -1")

    @guarded(1, 0)
    def broken(x):
        raise KeyError("surprise")

    first, second = bad(1)
    assert first is not None and second[0].children == "seed: expected an integer >= 0, got -1"
    (shown,) = broken(1)
    assert "unexpected error (KeyError" in shown.children
    assert "Traceback" in capsys.readouterr().err  # on the terminal, not on the page


def test_studio_help_and_a_bad_port(capsys):
    code, out, _ = run_cli(capsys, "studio", "--help")
    assert code == 0 and "--no-browser" in out
    code, _, err = run_cli(capsys, "studio", "--port", "70000")
    assert code == 2 and "expected a port in 0..65535" in err


def _form_inputs(source: str = "paper:1") -> list:
    s = _state(source)
    return [s.name, *(s.numbers[f] for f in form.NUMBER_FIELDS),
            ["on"] if s.first_joint_fixed else [], s.targets, s.cylinders, s.builders, s.other,
            "iso"]


def test_the_check_callback_fills_the_slots_and_marks_the_row(studio):
    from pymoo_sgr.studio.layout import SLOTS

    check = studio.callbacks["check"]
    out = check(*_form_inputs())
    valid, status, fig = out[-3:]
    assert valid["paper"] == 1 and valid["text"] == form.task_text(paper_task(1))
    assert "exactly paper:1" in status.children
    assert len(fig.data) > 5  # the scene: obstacles, floor, home, targets...
    inputs = _form_inputs()
    rows = [dict(r) for r in inputs[-5]]
    rows[1]["z"] = None
    inputs[-5] = rows
    out = check(*inputs)
    slots = dict(zip(SLOTS, out[:len(SLOTS)], strict=True))
    assert [d.children.split(":")[0] for d in slots["targets"]] == ["targets[1].position"]
    assert out[len(SLOTS)] == [{"if": {"row_index": 1}, "backgroundColor": "#fde2e2"}]
    assert out[-3] is None and "cannot run yet" in out[-2].children


DESIGN_FILE = Path(__file__).resolve().parents[1] / "docs" / "data" / "paper-task-1" / \
    "design.json"


def test_an_opened_design_is_shown_with_its_plan_and_tolerance(studio):
    cb = studio.callbacks
    key, msg = cb["open_design"](1, str(DESIGN_FILE))
    assert msg == "" and key == {"path": str(DESIGN_FILE.resolve())}
    out = cb["show_design"](key, "top")
    title, violations, objectives, per_target, fig, png = out[:6]
    design = studio.design(key)
    assert title.children.startswith(f"{design.task.name}: feasible")
    assert objectives[0]["LtS"] == int(design.objectives["LtS"])
    assert [r["target"] for r in per_target] == [1, 2]
    assert fig.layout.scene.camera.eye.z == pytest.approx(-2.2)  # seen from the top
    assert any(str(t.name).startswith("joints ") for t in fig.data)  # numbered joints
    assert png.startswith("data:image/png;base64,")
    plan_fig, lines = cb["plan"](2, "iso", key)
    plan = design.visiting_plan()
    assert plan_fig.layout.title.text == f"step 2 of 2: target {plan.order[1] + 1}"
    assert lines[1].children == plan.summary().splitlines()[2].strip()
    src, text = cb["tolerance"](1, key)
    assert src.startswith("data:image/png;base64,") and "P(no collision)" in \
        text[0].children


def test_a_bad_design_file_is_a_message(studio, tmp_path):
    bad = tmp_path / "design.json"
    bad.write_text("{not json")
    key, msg = studio.callbacks["open_design"](1, str(bad))
    assert key is not None  # unchanged (no_update)
    assert "not valid JSON" in msg[0].children
    _, msg = studio.callbacks["open_design"](1, "")
    assert msg[0].children == "design path: type the path of a design.json"


@pytest.fixture
def fired(monkeypatch):
    """``fired(name)``: the callbacks run as if the element ``name`` had fired them."""
    import pymoo_sgr.studio.app as app_module

    def fire(name):
        monkeypatch.setattr(app_module, "_trigger", lambda: name)
    return fire


def test_loading_a_task_file_by_path_or_upload_and_its_problems(studio, fired, tmp_path):
    import base64

    load = studio.callbacks["load"]
    d = task_to_dict(paper_task(2))
    d["n_links"] = 0
    f = tmp_path / "mine.yaml"
    f.write_text(yaml.safe_dump(d), encoding="utf-8")
    fired("open-path")
    out = load(None, 1, None, "paper:1", str(f), None)
    assert out[0] == d["name"] and out[1] == 0  # name, n_links: as in the file
    notes = [c.children for c in out[-1]]
    assert notes[0] == f"loaded {f}" and any(n.startswith("n_links: ") for n in notes[2:])
    fired("upload")
    text = base64.b64encode(form.task_text(paper_task(3)).encode()).decode()
    out = load(None, None, "data:application/x-yaml;base64," + text, "paper:1", None, "t.yaml")
    assert len(out[-5]) == paper_task(3).n_targets  # the targets table
    assert [c.children for c in out[-1]] == ["loaded t.yaml"]
    for contents, name, words in (
            ("data:;base64," + base64.b64encode(b"\xff\xfe").decode(), "t.yaml", "not a text"),
            ("data:;base64," + text, "t.txt", "unsupported file suffix")):
        out = load(None, None, contents, "paper:1", None, name)
        assert words in out[-1][0].children
        assert out[0] is not None and out[1:-1] == tuple([out[1]] * (len(out) - 2))
    fired("open-path")
    out = load(None, 1, None, "paper:1", str(tmp_path / "absent.yaml"), None)
    assert "cannot read the file" in out[-1][0].children
    fired("load-source")
    out = load(1, None, None, "empty", None, None)
    assert out[-5] == [] and out[0] == "my task"


def test_the_task_file_downloads_and_saves_under_the_output_folder(studio, fired):
    valid = {"text": form.task_text(paper_task(1)), "name": "paper-task-1", "paper": 1}
    fired("download-task")
    sent, _ = studio.callbacks["task_file"](1, None, valid)
    assert sent["filename"] == "paper-task-1.yaml" and sent["content"] == valid["text"]
    fired("save-task")
    _, msg = studio.callbacks["task_file"](None, 1, valid)
    saved = studio.out / "tasks" / "paper-task-1.yaml"
    assert msg == f"saved {saved}" and saved.read_text() == valid["text"]
    _, msg = studio.callbacks["task_file"](None, 1, None)
    assert "the task has problems" in msg[0].children


def test_the_plan_plays_round_and_round(studio):
    assert studio.callbacks["advance"](1, 1, 2) == 2
    assert studio.callbacks["advance"](2, 2, 2) == 1
    assert studio.callbacks["play"](1, True) == (False, "Pause")
    assert studio.callbacks["play"](2, False) == (True, "Play")


def test_deleting_a_target_row_leaves_the_other_rows_angles_exactly_as_they_were():
    rows = _state("paper:3").targets
    kept = rows[1:]
    assert form.with_directions(kept, rows) == kept  # no angle recomputed from a rounded u
    turned = [dict(kept[0], rx=10.0), *kept[1:]]
    (first, *_) = form.with_directions(turned, kept)
    assert first["rx"] == 10.0 and first["uy"] != kept[0]["uy"]  # ux = sin ry: unchanged


def test_the_studio_offers_every_file_the_command_writes():
    # the studio cannot import the command line (it sits below it): the two lists agree
    from pymoo_sgr.cli._staging import OUTPUTS
    from pymoo_sgr.studio.runs import RUN_FILES

    assert RUN_FILES == tuple(n for n in OUTPUTS if n != "design.html")  # no --html run


def test_a_port_in_use_is_one_clear_error(capsys, tmp_path):
    import socket

    with socket.socket() as taken:
        taken.bind(("127.0.0.1", 0))
        taken.listen()
        port = taken.getsockname()[1]
        code, out, err = run_cli(capsys, "studio", "--port", str(port), "--no-browser",
                                 "--out", str(tmp_path / "out"))
    assert code == 1 and out == ""
    assert err.strip() == (f"pymoo-sgr studio: error: cannot serve on 127.0.0.1 port {port}: "
                           "Address already in use (choose another with --port; 0 takes any "
                           "free one)")


def test_the_command_serves_the_page_on_a_free_port_and_stops_on_ctrl_c(tmp_path):
    import os
    import re
    import signal
    import subprocess
    import sys
    import urllib.request

    root = Path(__file__).resolve().parents[1]
    env = {**os.environ, "PYTHONPATH": os.pathsep.join(
        filter(None, (str(root), os.environ.get("PYTHONPATH"))))}
    proc = subprocess.Popen([sys.executable, "-m", "pymoo_sgr.cli", "studio", "--port", "0",
                             "--no-browser", "--out", str(tmp_path / "out")], env=env,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            cwd=tmp_path)
    try:
        line = proc.stdout.readline()
        m = re.match(r"pymoo-sgr studio: (http://127\.0\.0\.1:(\d+)/) ", line)
        assert m and int(m.group(2)) > 0, line
        with urllib.request.urlopen(m.group(1), timeout=60) as page:
            assert page.status == 200 and b"<title>pymoo-sgr studio</title>" in page.read()
    finally:
        proc.send_signal(signal.SIGINT)
        _, err = proc.communicate(timeout=60)
    assert proc.returncode == 0  # Ctrl-C is how a server stops
    assert '"GET / HTTP/1.1" 200' in err  # the request log, on the terminal
    assert err.strip().endswith("pymoo-sgr studio: stopped")
    assert not (tmp_path / "out").exists()  # nothing written until there is something to


ROBOT_KEYS = {"clearance": 1.5, "fabrication": {"sigma_length": 0.2, "sigma_angle": 0.5},
              "pressure": 20.0, "body_mass": 0.8, "tip_mass": 30.0}


def test_the_robots_optional_keys_have_their_fields_and_round_trip():
    d = {**task_to_dict(paper_task(1)), "body_radius": 2.0, **ROBOT_KEYS}
    s = form.form_from_dict(d)
    assert {f: s.numbers[f] for f in form.OPTIONAL_FIELDS} == {
        "clearance": 1.5, "sigma_length": 0.2, "sigma_angle": 0.5, "pressure": 20.0,
        "body_mass": 0.8, "tip_mass": 30.0}
    assert not any(k in s.other for k in ROBOT_KEYS)  # not in the other keys' text
    back, extra = _dict(s)
    assert extra == [] and {k: back[k] for k in ROBOT_KEYS} == ROBOT_KEYS
    assert back["body_radius"] == 2.0 and set(back) == set(d)
    assert form.check(back).task == form.check(d).task
    checked = form.check(back)
    assert checked.ok and checked.task.clearance == 1.5 and checked.task.pressure == 20.0
    assert checked.task.fabrication.sigma_angle == 0.5
    # empty fields: the keys absent (their defaults), a lone σ: only that key
    empty = {**s.numbers, **dict.fromkeys(form.OPTIONAL_FIELDS), "sigma_length": 0.3}
    back, _ = _dict(s, numbers=empty)
    assert set(back) == set(d) - set(ROBOT_KEYS) | {"fabrication"}
    assert back["fabrication"] == {"sigma_length": 0.3}
    # a paper task has none of them: every field empty, the task unchanged
    assert all(_state().numbers[f] is None for f in form.OPTIONAL_FIELDS)


@pytest.mark.parametrize("changes, slot, path, words", [
    ({"pressure": -1.0, "body_radius": 2.0}, "pressure", "pressure", "got -1"),
    ({"pressure": 20.0}, "pressure", "pressure", "give body_radius > 0"),  # no body radius
    ({"clearance": -0.5}, "clearance", "clearance", "got -0.5"),
    ({"sigma_angle": -1.0}, "fabrication", "fabrication.sigma_angle", "(deg), got -1"),
    ({"body_mass": -2.0}, "body_mass", "body_mass", "(g per cm), got -2"),
    ({"tip_mass": -3.0}, "tip_mass", "tip_mass", "(g), got -3"),
])
def test_a_bad_robot_key_is_shown_beside_its_field(changes, slot, path, words):
    s = _state()
    checked = form.check(*_dict(s, numbers={**s.numbers, **changes}))
    assert list(checked.problems) == [slot]
    (line,) = checked.problems[slot]
    assert line.split(": ", 1)[0] == path and words in line, line


def test_a_fabrication_the_fields_cannot_hold_stays_in_the_other_keys():
    d = {**task_to_dict(paper_task(1)), "fabrication": {"sigma_len": 1.0}}
    s = form.form_from_dict(d)
    assert s.numbers["sigma_length"] is None and "sigma_len" in s.other
    back, extra = _dict(s)
    assert extra == [] and back["fabrication"] == d["fabrication"]
    (line,) = form.check(back).problems["fabrication"]
    assert "sigma_len" in line
    # with a σ in its field too, the other keys' fabrication is one too many
    twice = form.check(*_dict(s, numbers={**s.numbers, "sigma_length": 0.2}))
    assert twice.problems["general"] == ["other keys: 'fabrication' is edited in its own field"]
