"""The corpus of bad inputs (tests/data/bad_inputs/index.json) through the command line.

Every case must end in exactly one clear error that names the field or option, with exit
code 1 (bad input) or 2 (usage): no traceback, no hang (each command runs under a
deadline), no raw control character on the terminal, and nothing written or lost. The
commands run in-process (``pymoo_sgr.cli.main``); no case starts an optimisation.
"""

from __future__ import annotations

import contextlib
import copy
import hashlib
import json
import os
import signal
import sys
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from pymoo_sgr.cli import main

pytestmark = pytest.mark.skipif(sys.platform == "win32", reason="POSIX FIFOs and SIGALRM")

DATA = Path(__file__).parent / "data" / "bad_inputs"
INDEX = json.loads((DATA / "index.json").read_text(encoding="utf-8"))
#: Seconds any one bad input may take (they are all refused before any work).
DEADLINE = 20.0


class Hang(BaseException):
    """Raised by the deadline: the command did not return in time (not an SGRError, so
    the command line cannot swallow it)."""


@contextlib.contextmanager
def deadline(seconds: float = DEADLINE) -> Iterator[None]:
    def alarm(signum: int, frame: Any) -> None:
        raise Hang(f"no answer within {seconds} s")

    old = signal.signal(signal.SIGALRM, alarm)
    signal.setitimer(signal.ITIMER_REAL, seconds)
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, old)


def cli(capsys: pytest.CaptureFixture[str], *argv: str) -> tuple[int, str, str]:
    capsys.readouterr()
    with deadline():
        try:
            code = main(list(argv))
        except SystemExit as exc:  # argparse's usage errors (exit 2)
            code = int(exc.code or 0)
    out, err = capsys.readouterr()
    return code, out, err


def assert_one_error(code: int, out: str, err: str, expect: str, exit_code: int = 1) -> str:
    """Exactly one ``error:`` line (its message may continue on indented lines), naming
    ``expect``; the exit code; no traceback and no raw escape character."""
    text = out + err
    assert "Traceback" not in text, text
    assert "\x1b" not in text and "\x07" not in text, repr(text)
    assert code == exit_code, (code, text)
    errors = [line for line in err.splitlines() if ": error: " in line]
    assert len(errors) == 1, err
    assert expect in err, (expect, err)
    return err


def snapshot(folder: Path) -> dict[str, str]:
    """Every file under ``folder`` (hidden ones too) with the hash of its content."""
    return {str(p.relative_to(folder)): hashlib.sha256(p.read_bytes()).hexdigest()
            for p in sorted(folder.rglob("*")) if p.is_file()}


def edit(obj: Any, case: dict[str, Any]) -> Any:
    """A deep copy of ``obj`` with the case's ``set`` ([path, value]), ``sets`` (a list of
    them) or ``delete``."""
    obj = copy.deepcopy(obj)
    for path, value in ([case["set"]] if "set" in case else []) + case.get("sets", []):
        target = obj
        for k in path[:-1]:
            target = target[k]
        target[path[-1]] = value
    if "delete" in case:
        target = obj
        for k in case["delete"][:-1]:
            target = target[k]
        del target[case["delete"][-1]]
    return obj


def write_case(path: Path, base: Any, case: dict[str, Any]) -> None:
    """The case's file: raw text, raw bytes (hex), a deep nesting, or an edit of base."""
    if case.get("raw") == "DEEP":
        path.write_text("[" * 5000 + "]" * 5000)
    elif "raw" in case:
        path.write_text(case["raw"])
    elif "raw_bytes" in case:
        path.write_bytes(bytes.fromhex(case["raw_bytes"]))
    else:
        path.write_text(json.dumps(edit(base, case), ensure_ascii=False))


# ----------------------------------------------------------------------------- tasks

TASK_CASES = sorted(INDEX["tasks"].items())


def test_the_corpus_covers_every_file():
    assert {p.name for p in (DATA / "tasks").iterdir()} == set(INDEX["tasks"])
    assert {p.name for p in (DATA / "logs").iterdir()} == set(INDEX["logs"])


@pytest.mark.parametrize(("name", "expect"), TASK_CASES, ids=[c[0] for c in TASK_CASES])
def test_bad_task_file(name, expect, capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    path = DATA / "tasks" / name
    code, out, err = cli(capsys, "tasks", "validate", str(path))
    problems = [line for line in out.splitlines() if line.startswith(str(path))]
    assert code == 1 and len(problems) == 1 and expect in problems[0], out + err
    assert "Traceback" not in out + err and "\x1b" not in out + err
    # the same one error from optimize, before any work, and nothing written
    code, out, err = cli(capsys, "optimize", str(path), "--out", str(tmp_path / "out"),
                         "--gen", "1", "--pop", "4", "--no-plot", "--display", "none")
    assert_one_error(code, out, err, expect)
    assert list(tmp_path.iterdir()) == []


def test_a_fifo_as_task_file_does_not_block(capsys, tmp_path):
    fifo = tmp_path / "task.yaml"
    os.mkfifo(fifo)
    code, out, err = cli(capsys, "tasks", "validate", str(fifo))
    assert code == 1 and "not a regular file" in out
    code, out, err = cli(capsys, "tasks", "show", str(fifo))
    assert_one_error(code, out, err, "not a regular file")


# ----------------------------------------------------------------------------- designs

@pytest.fixture(scope="module")
def design_dict() -> dict[str, Any]:
    from pymoo_sgr import SGRProblem, paper_task
    from pymoo_sgr.export import design_to_dict

    problem = SGRProblem(paper_task(1))
    x = np.random.default_rng(3).uniform(problem.xl, problem.xu)
    return json.loads(json.dumps(design_to_dict(problem.decode(x))))


@pytest.mark.parametrize("case", INDEX["designs"], ids=[c["name"] for c in INDEX["designs"]])
def test_bad_design_file(case, design_dict, capsys, tmp_path):
    path = tmp_path / "design.json"
    write_case(path, design_dict, case)
    before = snapshot(tmp_path)
    code, out, err = cli(capsys, "plot", str(path), "--out", str(tmp_path / "img" / "d.png"))
    assert_one_error(code, out, err, case["expect"])
    assert snapshot(tmp_path) == before  # no picture, no folder
    # every reader of design files applies the same checks (the stored numbers verified)
    code, out, err = cli(capsys, "tolerance", str(path), "--samples", "10")
    assert_one_error(code, out, err, case["expect"])
    assert snapshot(tmp_path) == before


def test_an_edited_design_is_used_as_stored_with_no_verify(design_dict, capsys, tmp_path):
    path = tmp_path / "design.json"
    write_case(path, design_dict, {"set": [["configurations", 0, "ik"], 9.99]})
    code, out, err = cli(capsys, "tolerance", str(path), "--samples", "10", "--no-verify")
    assert code == 0 and "9.99" in out, err  # the stored IK, as asked
    code, out, err = cli(capsys, "plot", str(path), "--no-verify")
    assert code == 0 and (tmp_path / "design.png").exists(), err


@pytest.fixture(scope="module")
def good_design(design_dict, tmp_path_factory) -> Path:
    path = tmp_path_factory.mktemp("design") / "design.json"
    path.write_text(json.dumps(design_dict))
    return path


LOG_CASES = sorted(INDEX["logs"].items())


@pytest.mark.parametrize(("name", "expect"), LOG_CASES, ids=[c[0] for c in LOG_CASES])
def test_bad_log_file(name, expect, good_design, capsys, tmp_path):
    code, out, err = cli(capsys, "plot", str(good_design), "--log", str(DATA / "logs" / name),
                         "--out", str(tmp_path / "d.png"))
    assert_one_error(code, out, err, expect)
    assert list(tmp_path.iterdir()) == []  # the log is read before anything is drawn


# ----------------------------------------------------------------------------- options

def _fill(arg: str, tmp: Path) -> str:
    return arg.replace("{tmp}", str(tmp)).replace("{fifo}", str(tmp / "fifo.yaml"))


@pytest.mark.parametrize("case", INDEX["options"], ids=[" ".join(c["argv"]) for c in
                                                        INDEX["options"]])
def test_bad_option(case, capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    argv = [_fill(a, tmp_path) for a in case["argv"]]
    for a in argv:
        if str(tmp_path / "fifo.yaml") in a:
            os.mkfifo(a)
    before = snapshot(tmp_path)
    code, out, err = cli(capsys, *argv)
    assert_one_error(code, out, err, case["expect"], case["exit"])
    assert snapshot(tmp_path) == before and not (tmp_path / "designs").exists()
    assert not (tmp_path / "s").exists()


# ----------------------------------------------------------------------------- studies

@pytest.fixture(scope="module")
def base_study(tmp_path_factory) -> Path:
    """A real, complete mini study: paper:1 × settings 1, 13 × 2 runs, N = 10, G = 2."""
    from pymoo_sgr.study import StudySpec, run_study

    d = tmp_path_factory.mktemp("study") / "study"
    spec = StudySpec(tasks=["paper:1"], settings=[1, 13], runs=2, pop_size=10, n_gen=2)
    assert run_study(d, spec, serial=True, progress=False).ok
    return d


def _copy_study(src: Path, dst: Path) -> Path:
    import shutil

    shutil.copytree(src, dst)
    return dst


def test_the_base_study_is_fine(base_study, capsys, tmp_path):
    d = _copy_study(base_study, tmp_path / "s")
    code, out, _ = cli(capsys, "study", "status", str(d))
    assert code == 0 and "complete" in out and "4/4" in out


@pytest.mark.parametrize("case", INDEX["studies"]["manifest"],
                         ids=[c["name"] for c in INDEX["studies"]["manifest"]])
def test_bad_manifest(case, base_study, capsys, tmp_path):
    d = _copy_study(base_study, tmp_path / "s")
    manifest = json.loads((d / "manifest.json").read_text())
    write_case(d / "manifest.json", manifest, case)
    before = snapshot(d)
    for command in ("status", "analyze"):
        code, out, err = cli(capsys, "study", command, str(d))
        assert_one_error(code, out, err, case["expect"])
        assert str(d / "manifest.json") in err
    code, out, err = cli(capsys, "study", "run", str(d), "--resume", "--serial",
                         "--no-progress")
    assert_one_error(code, out, err, case["expect"])
    assert snapshot(d) == before  # no report, no run, nothing lost


@pytest.mark.parametrize("case", INDEX["studies"]["record"],
                         ids=[c["name"] for c in INDEX["studies"]["record"]])
def test_bad_record(case, base_study, capsys, tmp_path):
    d = _copy_study(base_study, tmp_path / "s")
    rec = d / "runs" / "paper-1" / "s001" / "r001.json"
    write_case(rec, json.loads(rec.read_text()), case)
    before = snapshot(d)
    code, out, err = cli(capsys, "study", "status", str(d))
    assert code == 0 and "complete" not in out and "3/4" in out, out
    assert f"{rec}: {case['expect']}" in out or (case["expect"] in out and str(rec) in out)
    code, out, err = cli(capsys, "study", "analyze", str(d))
    msg = assert_one_error(code, out, err, case["expect"])
    assert "paper-1/s001/r001" in msg and "runs it again" in msg
    assert snapshot(d) == before


def test_resume_after_a_hand_edit_of_the_manifest_is_refused(base_study, capsys, tmp_path):
    """A valid edit (pop_size 10 -> 12) would make every record misfit and be run again."""
    d = _copy_study(base_study, tmp_path / "s")
    manifest = json.loads((d / "manifest.json").read_text())
    write_case(d / "manifest.json", manifest, {"set": [["pop_size"], 12]})
    before = snapshot(d)
    code, out, err = cli(capsys, "study", "run", str(d), "--resume", "--serial",
                         "--no-progress")
    msg = assert_one_error(code, out, err, "manifest.json: was edited after the study started")
    assert "start over" in msg and "move" in msg
    assert snapshot(d) == before  # no record replaced


# ----------------------------------------------------------------------------- writers

def test_two_optimize_runs_on_one_folder(capsys, tmp_path):
    """While one run writes into --out (it holds the folder's lock), a second is refused
    at once and writes nothing."""
    from pymoo_sgr.cli._staging import locked_out

    out = tmp_path / "out"
    with locked_out(out):
        code, o, e = cli(capsys, "optimize", "paper:1", "-a", "ga", "--gen", "1", "--pop", "4",
                         "--out", str(out), "--no-plot", "--display", "none")
        assert_one_error(code, o, e, f"--out {out}: another `pymoo-sgr optimize` is writing")
        assert list(out.iterdir()) == []
    assert list(tmp_path.iterdir()) == []  # the folder the lock made, gone with it


def test_analyze_does_not_replace_the_users_files(base_study, capsys, tmp_path):
    d = _copy_study(base_study, tmp_path / "s")
    mine = tmp_path / "mine"
    mine.mkdir()
    (mine / "report.md").write_text("my notes\n")
    code, out, err = cli(capsys, "study", "analyze", str(d), "--out", str(mine))
    assert_one_error(code, out, err, f"--out {mine}: would replace report.md")
    assert (mine / "report.md").read_text() == "my notes\n" and len(list(mine.iterdir())) == 1
    assert cli(capsys, "study", "analyze", str(d), "--out", str(mine), "--overwrite")[0] == 0
    assert (mine / "report.md").read_text() != "my notes\n"
    assert cli(capsys, "study", "analyze", str(d), "--out", str(mine))[0] == 0  # its own files
    (mine / "ranks.csv").write_text("edited\n")
    code, out, err = cli(capsys, "study", "analyze", str(d), "--out", str(mine))
    assert_one_error(code, out, err, "would replace ranks.csv")
    # the study's own report folder of an older version (no index) is the package's
    assert cli(capsys, "study", "analyze", str(d))[0] == 0
    (d / "report" / ".pymoo-sgr-written.json").unlink()
    assert cli(capsys, "study", "analyze", str(d))[0] == 0


def test_tolerance_does_not_replace_the_designs_picture(good_design, capsys, tmp_path):
    import shutil

    design = tmp_path / "design.json"
    shutil.copy(good_design, design)
    (tmp_path / "design.png").write_bytes(b"the design's own picture")
    code, out, err = cli(capsys, "tolerance", str(design), "--samples", "10",
                         "--out", str(tmp_path / "design.png"))
    assert_one_error(code, out, err, "design.png: exists and is not a tolerance picture", 2)
    assert (tmp_path / "design.png").read_bytes() == b"the design's own picture"
    for _ in range(2):  # its own picture, again and again
        assert cli(capsys, "tolerance", str(design), "--samples", "10")[0] == 0
    assert (tmp_path / "design_tolerance.png").exists()
    assert cli(capsys, "tolerance", str(design), "--samples", "10", "--out",
               str(tmp_path / "design.png"), "--overwrite")[0] == 0


# ----------------------------------------------------------------------------- raised limits

@pytest.fixture
def small_machine(monkeypatch):
    """A machine with 1 GiB of memory, whatever this one has."""
    import pymoo_sgr.core.memory

    monkeypatch.setattr(pymoo_sgr.core.memory, "machine_memory", lambda: 2**30)


def test_tolerance_estimates_its_memory(good_design, small_machine, monkeypatch, capsys,
                                        tmp_path):
    monkeypatch.setenv("PYMOO_SGR_LIMITS", "samples=1e11")
    code, out, err = cli(capsys, "tolerance", str(good_design), "--samples", "10000000000",
                         "--out", str(tmp_path / "t.png"))
    assert_one_error(code, out, err, "samples: 10000000000 robots needs 3.2 TiB; this machine "
                                     "has 1.0 GiB")
    assert list(tmp_path.iterdir()) == []


def test_a_huge_population_is_refused_before_it_is_made(small_machine, monkeypatch, capsys,
                                                        tmp_path):
    monkeypatch.setenv("PYMOO_SGR_LIMITS", "pop_size=1e8,pop_genes=1e12")
    code, out, err = cli(capsys, "optimize", "paper:1", "-a", "ga", "--pop", "10000000",
                         "--out", str(tmp_path / "o"))
    assert_one_error(code, out, err, "--pop 10000000: a run with a population of 10000000 "
                                     "needs", 2)
    assert "this machine has 1.0 GiB" in err and list(tmp_path.iterdir()) == []


def test_a_picture_of_huge_coordinates_is_refused(monkeypatch, capsys, tmp_path):
    monkeypatch.setenv("PYMOO_SGR_LIMITS", "coordinate=1e300,length=1e300")
    (tmp_path / "t.yaml").write_text("version: 1\ntargets: [{position: [100, 0, 100]}]\n"
                                     "obstacles: [{x: 1e200, y: 0, z_base: 150, radius: 5, "
                                     "height: 50}]\n")
    code, out, err = cli(capsys, "tasks", "plot", str(tmp_path / "t.yaml"), "--out",
                         str(tmp_path / "t.png"))
    assert_one_error(code, out, err, "the scene reaches 1e+200 cm from the origin; a picture "
                                     "can show at most 1e+15 cm")
    assert not (tmp_path / "t.png").exists()


@pytest.mark.parametrize("case", INDEX["studies"]["forged"],
                         ids=[c["name"] for c in INDEX["studies"]["forged"]])
def test_forged_record(case, base_study, capsys, tmp_path):
    """Numbers forged consistently (F, objectives, penalty, feasible; x untouched) pass the
    record's own checks, but not the analysis, which evaluates every record's x again."""
    d = _copy_study(base_study, tmp_path / "s")
    rec = d / "runs" / "paper-1" / "s001" / "r001.json"
    write_case(rec, json.loads(rec.read_text()), case)
    before = snapshot(d)
    for command in ("analyze", "compare"):
        code, out, err = cli(capsys, "study", command, str(d))
        msg = assert_one_error(code, out, err, case["expect"])
        assert "record paper-1/s001/r001" in msg and "runs it again" in msg
    assert snapshot(d) == before
    code, out, err = cli(capsys, "study", "analyze", str(d), "--no-verify")  # as stored
    assert code == 0, err
