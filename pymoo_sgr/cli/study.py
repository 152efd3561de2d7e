"""``pymoo-sgr study run | status | analyze``: the paper's experiment (or any grid of tasks ×
settings × runs) on dask.distributed, resumable, and its report."""

from __future__ import annotations

import argparse
import json
import re
import sys
from typing import TYPE_CHECKING

from pymoo_sgr.cli import EXIT_FAILURE, EXIT_OK
from pymoo_sgr.cli._types import bounded_int, non_negative_int, path_arg

if TYPE_CHECKING:
    from pymoo_sgr.study import StudySpec

_RANGE = re.compile(r"^(\d+)(?:-(\d+))?$")


def parse_settings(text: str, extra: tuple[int, ...] = ()) -> list[int]:
    """``"1,13,47"`` or ranges ``"1-12,40"`` → setting ids (in the order given); ``extra``:
    the ids of a settings file's settings, also accepted."""
    from pymoo_sgr.algorithms.settings import known_settings, paper_settings

    n_paper, n_known = len(paper_settings()), max(known_settings())
    ids: list[int] = []
    for part in text.split(","):
        m = _RANGE.match(part.strip())
        if not m:
            raise argparse.ArgumentTypeError(
                f"expected comma-separated setting ids or ranges like 1,13,40-57; got {text!r}")
        lo = int(m.group(1))
        hi = int(m.group(2)) if m.group(2) else lo
        if hi < lo:
            raise argparse.ArgumentTypeError(f"empty range {part.strip()!r} in {text!r}")
        if not extra and (lo < 1 or hi > n_known):  # checked before the range is made
            beyond = (f"{n_known}" if n_known == n_paper + 1
                      else f"{n_paper + 1}..{n_known}")
            raise argparse.ArgumentTypeError(
                f"the settings are 1..{n_known} (1..{n_paper} the paper's, {beyond} beyond "
                f"it), got {part.strip()!r}")
        top = max((n_known, *extra))
        new = range(lo, min(hi, top + 1) + 1)
        unknown = [i for i in new if not 1 <= i <= n_known and i not in extra]
        if unknown:
            raise argparse.ArgumentTypeError(
                f"setting {unknown[0]} is neither the package's (1..{n_known}) nor in the "
                f"settings file ({', '.join(map(str, extra))})")
        ids.extend(new)
    return ids


#: The options that define a study's grid: dest -> (option, default).
GRID_OPTIONS = {"tasks": ("--tasks", ["paper:1", "paper:2", "paper:3"]),
                "settings": ("--settings", None), "settings_file": ("--settings-file", None),
                "runs": ("--runs", 50),
                "pop": ("--pop", 500), "gen": ("--gen", 500), "seed": ("--seed", 0)}


def _spec(args: argparse.Namespace) -> StudySpec | None:
    """The StudySpec of the options (None for ``--resume``: the manifest's study)."""
    from pymoo_sgr.study import StudySpec, read_manifest

    given = [opt for dest, (opt, _) in GRID_OPTIONS.items() if getattr(args, dest) is not None]
    if args.resume:
        if given:
            args._parser.error(f"--resume cannot be combined with {', '.join(given)}: it runs "
                               "the study in DIR's manifest as it is")
        if args.max_attempts is None:
            return None
        return StudySpec.from_manifest(read_manifest(args.directory),
                                       max_attempts=args.max_attempts)
    value = {dest: default if getattr(args, dest) is None else getattr(args, dest)
             for dest, (_, default) in GRID_OPTIONS.items()}
    sf, settings = None, None
    if args.settings_file is not None:
        from pymoo_sgr.study.settings_file import read_settings_file

        sf = read_settings_file(args.settings_file, pop_size=value["pop"])
        settings = list(sf.settings)
    if value["settings"] is not None:
        extra = tuple(s.id for s in sf.settings) if sf is not None else ()
        try:
            ids = parse_settings(value["settings"], extra)
        except argparse.ArgumentTypeError as exc:
            args._parser.error(f"argument --settings: {exc}")
        mine = {} if sf is None else sf.by_id()
        settings = [mine.get(i, i) for i in ids]
    return StudySpec(tasks=value["tasks"], settings=settings, runs=value["runs"],
                     pop_size=value["pop"], n_gen=value["gen"], root_seed=value["seed"],
                     max_attempts=3 if args.max_attempts is None else args.max_attempts,
                     settings_file=sf)


def _run(args: argparse.Namespace) -> int:
    from pymoo_sgr.study import run_study

    spec = _spec(args)
    summary = run_study(args.directory, spec, workers=args.workers, scheduler=args.scheduler,
                        serial=args.serial, progress=not args.no_progress)
    print(f"study {args.directory}: {summary.done}/{summary.total} runs done "
          f"({summary.completed} in this session, {summary.elapsed:.1f} s)")
    if summary.failed:
        n = len(summary.failed)
        print(f"pymoo-sgr study run: {n} run(s) failed every attempt "
              f"({', '.join(summary.failed[:5])}{', ...' if n > 5 else ''}); see their "
              f".failed.json; run the same command again to retry them", file=sys.stderr)
    return EXIT_OK if summary.ok else EXIT_FAILURE


def _status(args: argparse.Namespace) -> int:
    from pymoo_sgr.study import format_status, study_status

    status = study_status(args.directory)
    print(json.dumps(status, indent=1) if args.json else format_status(status))
    return EXIT_OK


def _analyze(args: argparse.Namespace) -> int:
    from pymoo_sgr.study import analyze

    try:
        path = analyze(args.directory, args.out, overwrite=args.overwrite,
                       verify=args.verify)
    except ImportError as exc:
        print(f"pymoo-sgr study analyze: the analysis is not available ({exc})",
              file=sys.stderr)
        return EXIT_FAILURE
    print(path)
    return EXIT_OK


def _compare(args: argparse.Namespace) -> int:
    import warnings

    from pymoo_sgr.study.compare import ComparisonWarning, compare

    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", ComparisonWarning)
        result = compare(args.directory, args.out, overwrite=args.overwrite,
                         verify=args.verify)
    for w in caught:
        print(f"pymoo-sgr study compare: warning: {w.message}", file=sys.stderr)
    print(result.report)
    return EXIT_OK


#: What --verify / --no-verify of analyze and compare do.
_VERIFY_HELP = ("evaluate every run's x again and refuse a record whose stored numbers its "
                "x does not give (the default); --no-verify skips that: the stored "
                "objectives and penalties are then ranked as they are, even if edited")


def register(sub: argparse._SubParsersAction) -> None:
    """Add ``study`` with its sub-commands ``run``, ``status``, ``analyze`` and
    ``compare``."""
    p = sub.add_parser(
        "study", help="run, inspect and analyse a study (tasks × settings × runs)",
        description="A study: every task × every algorithm setting × runs, each run one "
                    "minimize() with its own seed, one JSON record per run under DIR/runs. "
                    "The defaults are the paper's experiment (3 tasks, 58 settings, 50 runs, "
                    "N = 500, G = 500).")
    ssub = p.add_subparsers(dest="study_command", metavar="SUBCOMMAND", required=True)

    r = ssub.add_parser(
        "run", help="run or resume a study in DIR",
        description="Run the study in DIR, or resume it: finished runs are skipped; "
                    "failed, half-written and missing runs are (re)run. A resume needs the "
                    "same grid as the first call (in any order; task files by content), or "
                    "--resume alone. Runs on a local dask cluster (one single-threaded worker "
                    "per core) unless --scheduler or --serial.")
    r.add_argument("directory", metavar="DIR", help="the study directory (created if needed)")
    r.add_argument("--resume", action="store_true",
                   help="resume the study in DIR's manifest as it is (no grid options)")
    r.add_argument("--tasks", nargs="+", default=None,
                   metavar="TASK", help="'paper:1'..'paper:3' or task files (.yaml/.json); "
                                        "default: the three paper tasks")
    r.add_argument("--settings", default=None, metavar="IDS",
                   help="setting ids, e.g. 1,13,47 or 1-12 (default: the paper's 58: GA "
                        "1-12, PSO 13-39, DE 40-57, BBBC 58; also 59: BBBC with the "
                        "original code's big bang; with --settings-file, also the file's "
                        "ids; default then: the file's settings)")
    r.add_argument("--settings-file", default=None, metavar="FILE", dest="settings_file",
                   help="settings beyond the package's (YAML or JSON): each names an id "
                        "(>= 60), a name and a factory 'module:callable' returning a pymoo "
                        "Algorithm (imported from FILE's folder, or e.g. "
                        "pymoo_sgr.study.factories:de), with optional params; every "
                        "setting gets the same N·G evaluations (see the docs' page 'Third-"
                        "party algorithms')")
    r.add_argument("--runs", type=bounded_int("runs"), default=None,
                   help="runs per task and setting (default: 50)")
    r.add_argument("--pop", type=bounded_int("pop_size"), default=None, metavar="N",
                   help="population size N (default: 500)")
    r.add_argument("--gen", type=bounded_int("n_gen"), default=None, metavar="G",
                   help="generations G (default: 500)")
    r.add_argument("--seed", type=non_negative_int, default=None,
                   help="root seed of every run's seed (default: 0)")
    r.add_argument("--workers", type=bounded_int("workers"), default=None, metavar="K",
                   help="workers of the local cluster (default: one per core)")
    r.add_argument("--scheduler", default=None, metavar="ADDRESS",
                   help="use the existing dask cluster at ADDRESS (tcp://HOST:PORT)")
    r.add_argument("--serial", action="store_true", help="run in this process, without dask")
    r.add_argument("--max-attempts", type=bounded_int("attempts"), default=None,
                   dest="max_attempts",
                   help="attempts per run before it is recorded as failed (default: 3)")
    r.add_argument("--no-progress", action="store_true", dest="no_progress",
                   help="do not print the progress line (notes, warnings and failed runs "
                        "are still printed on stderr)")
    r.set_defaults(func=_run, _parser=r)

    s = ssub.add_parser("status", help="what DIR holds: done / expected runs, failures",
                        description="Per task × algorithm: done / expected runs, failed, "
                                    "corrupt and missing runs, mean wall time.")
    s.add_argument("directory", metavar="DIR")
    s.add_argument("--json", action="store_true", help="print the status as JSON")
    s.set_defaults(func=_status)

    a = ssub.add_parser("analyze", help="write the report (ranks, tables, tests, figures)",
                        description="Analyse the runs in DIR (works on a partial study) into "
                                    "DIR/report and print the report's path.")
    a.add_argument("directory", metavar="DIR")
    a.add_argument("--out", type=path_arg, default=None, metavar="FOLDER",
                   help="where to write the report (default: DIR/report)")
    a.add_argument("--overwrite", action="store_true",
                   help="replace report files in FOLDER that this package did not write "
                        "there (or that were edited since); without it the analysis refuses")
    a.add_argument("--verify", action=argparse.BooleanOptionalAction, default=True,
                   help=_VERIFY_HELP)
    a.set_defaults(func=_analyze)

    c = ssub.add_parser(
        "compare", help="pool the study's runs with the original's stored runs and rank them",
        description="For every paper task of the study, pool the best design of each run "
                    "with the original implementation's 1 400 stored runs of that task "
                    "(N = 500, G = 350; shipped with the package), rank the pool by Rank "
                    "Partitioning and write original_comparison.csv (task, algorithm, side, "
                    "runs, median_percentile, feasible_share, top15_share; percentile 0 = "
                    "best of the pool), original_comparison.md and original_comparison.png "
                    "into DIR/report. Warns when the study's N or G differ from 500 / 350. "
                    "The stored runs' algorithm labels are certain for GA only.")
    c.add_argument("directory", metavar="DIR")
    c.add_argument("--out", type=path_arg, default=None, metavar="FOLDER",
                   help="where to write the files (default: DIR/report)")
    c.add_argument("--overwrite", action="store_true",
                   help="replace files in FOLDER that this package did not write there (or "
                        "that were edited since); without it the comparison refuses")
    c.add_argument("--verify", action=argparse.BooleanOptionalAction, default=True,
                   help=_VERIFY_HELP)
    c.set_defaults(func=_compare)
