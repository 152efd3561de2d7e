"""Signals and interruptions of ``pymoo-sgr optimize``: nothing left behind, nothing lost.

SIGTERM ends the run like Ctrl-C (its staging folder removed, exit 143); after a SIGKILL
the staging folder stays until the next run for the same --out removes it; the old design
is replaced file by file by renames, so it is intact until the new one is complete; a
Ctrl-C while the command loads prints one line, never a traceback.
"""

from __future__ import annotations

import hashlib
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from pymoo_sgr.cli import main

pytestmark = pytest.mark.skipif(sys.platform == "win32", reason="POSIX signals")

LONG_RUN = ["optimize", "paper:1", "-a", "ga", "--gen", "100000", "--pop", "20", "--no-plot",
            "--display", "none", "--threads", "1"]


def stages(out: Path) -> list[Path]:
    return sorted(out.parent.glob(f".{out.name}.*.partial"))


def snapshot(folder: Path) -> dict[str, str]:
    return {p.name: hashlib.sha256(p.read_bytes()).hexdigest() for p in folder.iterdir()}


@pytest.fixture
def old_design(tmp_path) -> Path:
    """An output folder holding the results of an earlier (tiny) run, and a file of the
    user's."""
    out = tmp_path / "out"
    assert main(["optimize", "paper:1", "-a", "ga", "--gen", "1", "--pop", "4", "--no-plot",
                 "--display", "none", "--out", str(out)]) == 0
    (out / "notes.txt").write_text("mine")
    return out


def start(out: Path) -> subprocess.Popen:
    proc = subprocess.Popen([sys.executable, "-m", "pymoo_sgr.cli", *LONG_RUN, "--out",
                             str(out), "--overwrite"], stdout=subprocess.DEVNULL,
                            stderr=subprocess.PIPE, text=True)
    deadline = time.monotonic() + 120
    while not stages(out):  # the run has started: its staging folder is there
        assert proc.poll() is None, proc.communicate()[1]
        assert time.monotonic() < deadline, "the run did not start"
        time.sleep(0.05)
    time.sleep(0.5)  # well inside minimize()
    return proc


def test_sigterm_removes_the_staging_folder_and_keeps_the_old_design(old_design):
    before = snapshot(old_design)
    proc = start(old_design)
    proc.send_signal(signal.SIGTERM)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 143 and "optimize: terminated" in err, err
    assert "Traceback" not in err
    assert stages(old_design) == []
    assert snapshot(old_design) == before


def test_a_sigkilled_runs_staging_folder_is_removed_by_the_next_run(old_design, capsys):
    before = snapshot(old_design)
    proc = start(old_design)
    proc.kill()
    proc.communicate(timeout=60)
    left = stages(old_design)
    assert len(left) == 1 and (left[0] / ".lock").exists()  # what SIGKILL leaves
    assert snapshot(old_design) == before  # the old design is intact
    assert main(["optimize", "paper:1", "-a", "ga", "--gen", "1", "--pop", "4", "--no-plot",
                 "--display", "none", "--out", str(old_design), "--overwrite"]) == 0
    assert stages(old_design) == []
    after = snapshot(old_design)
    assert after["notes.txt"] == before["notes.txt"] and set(after) == set(before)


def test_a_live_runs_staging_folder_is_left_alone(tmp_path):
    from pymoo_sgr.cli._staging import _remove_stale_stages, staging

    out = tmp_path / "out"
    with staging(out) as stage:
        _remove_stale_stages(out)
        assert stage.is_dir()  # its lock is held
        fresh = tmp_path / ".out.abc.partial"
        fresh.mkdir()  # no lock yet: a run setting up right now
        _remove_stale_stages(out)
        assert fresh.is_dir()
        old = time.time() - 7200
        os.utime(fresh, (old, old))
        _remove_stale_stages(out)
        assert not fresh.exists() and stage.is_dir()
    assert not stage.exists()


def test_publishing_replaces_each_file_by_a_rename(tmp_path, monkeypatch):
    """The old design file is never removed before the new one takes its place."""
    from pymoo_sgr.cli import _staging

    out, stage = tmp_path / "out", tmp_path / "stage"
    out.mkdir()
    stage.mkdir()
    for name in ("design.json", "cutlist.csv", "design.png", "design.html"):
        (out / name).write_text("old " + name)
    for name in ("design.json", "cutlist.csv", "log.csv"):
        (stage / name).write_text("new " + name)
    seen = []
    real_replace = os.replace

    def replace(src, dst):
        seen.append((Path(dst).name, (out / "design.json").read_text()))
        real_replace(src, dst)

    monkeypatch.setattr(_staging.os, "replace", replace)
    written = _staging.publish(stage, out)
    assert [p.name for p in written] == ["design.json", "cutlist.csv", "log.csv"]
    assert seen[-1] == ("design.json", "old design.json")  # the design file goes last
    assert all(text == "old design.json" for _, text in seen)  # never a missing design
    assert {p.name for p in out.iterdir()} == {"design.json", "cutlist.csv", "log.csv"}
    assert (out / "design.json").read_text() == "new design.json"


@pytest.mark.parametrize("delay", [0.3, 0.8])
def test_ctrl_c_while_the_command_starts_prints_one_line(delay, tmp_path):
    # the child gets Ctrl-C's default action even when the suite itself runs with SIGINT
    # ignored (started in the background by a non-interactive shell, `cmd &` or nohup:
    # a child then inherits the ignore and Python never turns SIGINT into an interrupt)
    proc = subprocess.Popen([sys.executable, "-m", "pymoo_sgr.cli", *LONG_RUN, "--out",
                             str(tmp_path / "out")], stdout=subprocess.DEVNULL,
                            stderr=subprocess.PIPE, text=True,
                            preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    time.sleep(delay)
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=60)
    assert "Traceback" not in err, err
    # 130, or -2 (ended by SIGINT: how CPython's `-m` runner may report an interrupt
    # that a library saw first; a shell shows 130 for both)
    assert proc.returncode in (130, -signal.SIGINT), (proc.returncode, err)
    assert err.strip().endswith("interrupted"), err
    assert not (tmp_path / "out").exists() and stages(tmp_path / "out") == []


def test_the_command_line_starts_without_the_heavy_imports():
    """Before main() runs (and can catch a Ctrl-C) only light modules are loaded."""
    code = ("import sys, pymoo_sgr.cli\n"
            "print(sorted(m for m in ('numpy', 'numba', 'pymoo', 'matplotlib', 'yaml', "
            "'scipy', 'ctypes') if m in sys.modules))")
    res = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         timeout=60, check=True)
    assert res.stdout.strip() == "[]"


def test_an_interrupt_anywhere_in_main_is_one_line(monkeypatch, capsys):
    import pymoo_sgr.cli as cli

    def interrupted():
        raise KeyboardInterrupt

    monkeypatch.setattr(cli, "build_parser", interrupted)
    assert cli.main(["tasks", "list"]) == 130
    assert capsys.readouterr().err == "pymoo-sgr: interrupted\n"
