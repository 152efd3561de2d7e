"""The studio's runs: one at a time, each a ``pymoo-sgr optimize`` process writing into
its own folder under the studio's output folder — so a run's files are exactly the files
the command writes for the same task and seed. Its progress is read from the command's
own lines (the search's share of work, or a paper algorithm's generations), its log goes
to the studio's terminal, and cancelling ends it and everything it started.
"""

from __future__ import annotations

import os
import re
import shutil
import signal
import subprocess
import sys
import threading
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

from pymoo_sgr.core.names import slug
from pymoo_sgr.core.validation import escape
from pymoo_sgr.export.registry import enabled_exports
from pymoo_sgr.search import BUDGETS, SEARCH_NAME

#: The files a finished run offers for download: what ``pymoo-sgr optimize`` writes without
#: ``--export`` (the exports written by default, plugins' included: the one list of a
#: run's files, ``pymoo_sgr.export.registry``).
RUN_FILES = tuple(f for e in enabled_exports() for f in e.files)
#: How long a cancelled run may take to clean up after SIGTERM before it is killed.
CANCEL_GRACE_S = 5.0

_SEARCH_LINE = re.compile(r"^search:\s+(\d+) %")
_TABLE_ROW = re.compile(r"^\s*(\d+)\s*\|")


@dataclass(frozen=True)
class RunSpec:
    """What to run: the task (``paper:K`` or a task file), the seed, and either the
    search with a budget, or a paper setting by id, or a paper algorithm with its default
    parameters, each with a population and generations."""

    task: str
    task_name: str
    seed: int = 1
    budget: str = "default"
    setting: int | None = None
    algorithm_name: str | None = None
    pop: int | None = None
    gen: int | None = None
    workers: int | None = None

    @property
    def paper(self) -> bool:
        """Whether this is a run of a paper algorithm (by setting or by name)."""
        return self.setting is not None or self.algorithm_name is not None

    @property
    def algorithm(self) -> str:
        if self.setting is not None:
            return f"setting{self.setting}"
        return SEARCH_NAME if self.algorithm_name is None else self.algorithm_name.lower()

    def argv(self, out: Path) -> list[str]:
        """The ``pymoo-sgr`` arguments of this run writing into ``out``."""
        args = ["optimize", self.task, "--out", str(out), "--seed", str(self.seed),
                "--display", "table"]
        if not self.paper:
            return [*args, "--budget", self.budget,
                    *([] if self.workers is None else ["--workers", str(self.workers)])]
        args += (["--setting", str(self.setting)] if self.setting is not None
                 else ["--algorithm", self.algorithm_name.lower()])  # type: ignore[union-attr]
        args += [] if self.pop is None else ["--pop", str(self.pop)]
        return args + ([] if self.gen is None else ["--gen", str(self.gen)])

    @property
    def n_gen(self) -> int:
        return 500 if self.gen is None else self.gen


@dataclass
class Run:
    """A run's state, as the page shows it."""

    number: int
    spec: RunSpec
    folder: Path
    state: str = "starting"  # starting, running, done, failed, cancelled
    fraction: float = 0.0
    message: str = ""
    errors: list[str] = field(default_factory=list)
    started: float = field(default_factory=time.monotonic)
    ended: float | None = None

    @property
    def active(self) -> bool:
        return self.state in ("starting", "running", "cancelling")

    @property
    def elapsed(self) -> float:
        return (self.ended or time.monotonic()) - self.started


class RunManager:
    """One run at a time: :meth:`start` refuses a second one while one is active."""

    def __init__(self, out: Path, log: Callable[[str], None] | None = None) -> None:
        self.out = Path(out)
        self.log = log or (lambda line: print(line, file=sys.stderr, flush=True))
        self._lock = threading.Lock()
        self._proc: subprocess.Popen[str] | None = None
        self.current: Run | None = None
        #: finished runs: number -> folder (their files are served for download)
        self.finished: dict[int, Path] = {}
        self._count = 0

    # ------------------------------------------------------------------ control
    def start(self, spec: RunSpec, task_text: str | None = None) -> tuple[Run | None, str]:
        """Start ``spec`` (``task_text``: the task file to run it on, saved in the run's
        folder as task.yaml); (the run, "") or (None, why it was refused)."""
        with self._lock:
            if self.current is not None and self.current.active:
                c = self.current
                return None, (f"run {c.number} is still going ({100 * c.fraction:.0f} %): "
                              "wait for it to finish or cancel it; the studio runs one "
                              "design at a time")
            if not spec.paper and spec.budget not in BUDGETS:
                return None, (f"budget: expected one of {', '.join(BUDGETS)}, got "
                              f"{spec.budget!r}")
            self._count += 1
            folder = self._claim(spec)
            if task_text is not None:
                (folder / "task.yaml").write_text(task_text, encoding="utf-8")
                spec = RunSpec(**{**spec.__dict__, "task": str(folder / "task.yaml")})
            run = Run(number=self._count, spec=spec, folder=folder)
            cmd = [sys.executable, "-m", "pymoo_sgr.cli", *spec.argv(folder)]
            env = {**os.environ, "PYTHONUNBUFFERED": "1",
                   "PYTHONPATH": os.pathsep.join(filter(None, (
                       str(Path(__file__).resolve().parents[2]),
                       os.environ.get("PYTHONPATH"))))}
            self.log(f"studio: run {run.number}: pymoo-sgr {' '.join(spec.argv(folder))}")
            self._proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                                          text=True, env=env, start_new_session=True)
            self.current = run
            for stream, handler in ((self._proc.stdout, self._on_stdout),
                                    (self._proc.stderr, self._on_stderr)):
                threading.Thread(target=self._read, args=(stream, run, handler),
                                 daemon=True).start()
            threading.Thread(target=self._wait, args=(self._proc, run), daemon=True).start()
            return run, ""

    def cancel(self) -> str:
        """End the active run (SIGTERM to it and its workers, SIGKILL after
        :data:`CANCEL_GRACE_S`); a message for the page."""
        with self._lock:
            run, proc = self.current, self._proc
            if run is None or not run.active or proc is None:
                return "no run is going"
            run.state = "cancelling"
        _end_group(proc)
        deadline = time.monotonic() + CANCEL_GRACE_S + 2.0
        while run.state == "cancelling" and time.monotonic() < deadline:
            time.sleep(0.05)
        return f"run {run.number} cancelled"

    def shutdown(self) -> None:
        """Cancel the active run (the studio is closing)."""
        if self.current is not None and self.current.active:
            self.cancel()

    # ------------------------------------------------------------------ internals
    def _claim(self, spec: RunSpec) -> Path:
        """A new folder ``<out>/<NNN>-<task>-<algorithm>-seed<S>`` for the run."""
        self.out.mkdir(parents=True, exist_ok=True)
        while True:
            folder = self.out / (f"{self._count:03d}-{slug(spec.task_name, lower=True)}-"
                                 f"{spec.algorithm}-seed{spec.seed}")
            try:
                folder.mkdir()
                return folder
            except FileExistsError:  # a folder of an earlier studio in the same --out
                self._count += 1

    def _read(self, stream: object, run: Run, handler: Callable[[Run, str], None]) -> None:
        for line in stream:  # type: ignore[attr-defined]
            line = line.rstrip("\n")
            self.log(f"  run {run.number}: {escape(line)}")
            handler(run, line)

    def _on_stdout(self, run: Run, line: str) -> None:
        m = _SEARCH_LINE.match(line)
        if m:
            run.fraction = max(run.fraction, int(m.group(1)) / 100.0)
            run.message = line.strip()
        elif run.spec.paper and (m := _TABLE_ROW.match(line)):
            run.fraction = max(run.fraction, min(1.0, int(m.group(1)) / run.spec.n_gen))
            run.message = f"generation {m.group(1)} of {run.spec.n_gen}"
        if run.state == "starting" and m:
            run.state = "running"

    def _on_stderr(self, run: Run, line: str) -> None:
        if "compiling the kernels" in line:
            run.message = "compiling the kernels (first run only, about 10-30 s) ..."
        elif line.strip():
            run.errors.append(line.strip())

    def _wait(self, proc: subprocess.Popen[str], run: Run) -> None:
        code = proc.wait()
        with self._lock:
            run.ended = time.monotonic()
            if run.state == "cancelling":
                _remove_run_folder(self.out, run.folder)
                run.state, run.message = "cancelled", "cancelled"
            elif code == 0 and (run.folder / "design.json").exists():
                run.state, run.fraction = "done", 1.0
                self.finished[run.number] = run.folder
                run.message = f"done in {run.elapsed:.1f} s"
            else:
                run.state = "failed"
                run.message = "; ".join(e for e in run.errors if "error" in e) or (
                    f"the run ended with exit code {code}")
            self.log(f"studio: run {run.number} {run.state}")


def _end_group(proc: subprocess.Popen[str]) -> None:
    """SIGTERM to the run's process group (the command and its search workers), then
    SIGKILL if it is still there after :data:`CANCEL_GRACE_S`."""
    try:
        os.killpg(proc.pid, signal.SIGTERM)
    except ProcessLookupError:
        return
    try:
        proc.wait(timeout=CANCEL_GRACE_S)
    except subprocess.TimeoutExpired:
        pass
    try:
        os.killpg(proc.pid, signal.SIGKILL)  # workers that outlived the command, if any
    except ProcessLookupError:
        pass


def _remove_run_folder(out: Path, folder: Path) -> None:
    """Remove a cancelled run's folder and any staging folder the command left beside it."""
    shutil.rmtree(folder, ignore_errors=True)
    for stage in out.glob(f".{folder.name}.*.partial"):
        shutil.rmtree(stage, ignore_errors=True)
