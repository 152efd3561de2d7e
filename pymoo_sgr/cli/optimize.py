"""``pymoo-sgr optimize TASK``: the search (or one run of an algorithm) → the files of every
registered export (``pymoo_sgr.export.registry``: design.json, cutlist.csv,
build_sheet.csv, drawing.svg, drawing_a4.pdf, drawing_letter.pdf, design.png, log.csv,
and a plugin's) in an output folder, and the design summary and its visiting plan on
stdout."""

from __future__ import annotations

import argparse
import shlex
import shutil
import sys
import time
from dataclasses import replace
from pathlib import Path
from typing import Any

from pymoo_sgr.algorithms import ALGORITHM_REGISTRY
from pymoo_sgr.algorithms.bbbc import NOISES
from pymoo_sgr.cli._display import DISPLAYS, minimize_options
from pymoo_sgr.cli._reach import add_reach_options, tolerances, warn_missed
from pymoo_sgr.cli._staging import claim_default_dir, locked_out, ours, publish, staging
from pymoo_sgr.cli._types import (
    bounded_int,
    bounded_int_or_auto,
    non_negative_int,
    non_negative_magnitude,
    open_probability,
    path_arg,
    probability_or_dynamic,
)
from pymoo_sgr.core.errors import SGRError
from pymoo_sgr.core.memory import MemoryNeedError, check_memory, population_bytes
from pymoo_sgr.core.options import range_text
from pymoo_sgr.core.validation import escape, limit, limit_hint
from pymoo_sgr.export.registry import (
    EXPORT_REGISTRY,
    enabled_exports,
    missing_needs,
    write_exports,
)
from pymoo_sgr.model.objective_registry import OBJECTIVE_REGISTRY, extra_objective_names
from pymoo_sgr.search.budget import BUDGETS

#: The paper algorithms' own options (flag dests); which algorithm takes which is its
#: registration's ``options`` (``pymoo_sgr.algorithms.registry``).
_ALGO_FLAGS = ("alpha", "prob_mut", "w", "c1", "c2", "variant", "F", "CR", "centre", "noise",
               "elitist")


def _takes(option: str) -> tuple[str, ...]:
    """The registered algorithms that accept the flag ``option``."""
    return tuple(e.name for e in ALGORITHM_REGISTRY if option in e.options)


def _algorithm_name(text: str) -> str:
    """``--algorithm``'s value as registered (any case); else as given, for argparse's
    "invalid choice" message."""
    entry = ALGORITHM_REGISTRY.get(text)
    return text if entry is None else entry.name


def _algorithm_help() -> str:
    paper = [e.name for e in ALGORITHM_REGISTRY if e.paper]
    others = [e for e in ALGORITHM_REGISTRY if not e.paper]
    text = "run this algorithm once instead of the search: a paper algorithm (" + \
        ", ".join(paper) + ")"
    if others:
        text += " or a plugin's: " + "; ".join(
            e.name.lower() + (f" ({e.help})" if e.help else "") for e in others)
        text += " (a plugin's runs --pop × --gen evaluations; its result is the best " \
                "design it evaluated)"
    return text


def _objective_name(text: str) -> str:
    """An extra objective's registered name (case-insensitive), else a usage error that
    lists them."""
    o = OBJECTIVE_REGISTRY.get(text)
    if o is None or o.kernel:
        extras = ", ".join(extra_objective_names())
        raise argparse.ArgumentTypeError(
            f"{text!r} is " + ("one of the paper's five, always there" if o is not None
                               else "no registered objective") + f"; choose from {extras}")
    return o.name


def _objective_help(name: str) -> str:
    o = OBJECTIVE_REGISTRY[name]
    unit = f" ({o.unit})" if o.unit else ""
    return f"{o.name}{unit}: {o.help}" if o.help else f"{o.name}{unit}"


def register(sub: argparse._SubParsersAction) -> None:
    """Add the ``optimize`` sub-command."""
    files = ", ".join(f for e in enabled_exports() for f in e.files)
    p = sub.add_parser(
        "optimize", help=f"design a robot for a task (writes {files})",
        description="Optimise a robot design for TASK (a task file or paper:1|2|3). With no "
        "options: the package's search (independent runs on every core, each searching the "
        "link lengths with the paper's GA and refining its best design; see the docs' page "
        "'The search'), one to four times as long as one paper GA run on two cores. "
        "--algorithm or --setting runs one paper algorithm instead, exactly as in the "
        f"paper's study (or a plugin's algorithm). Writes {files} into --out (and "
        "--export's files). Lengths in cm, angles in degrees.",
    )
    p.add_argument("task", metavar="TASK", help="task file (.yaml/.json) or paper:1|2|3")
    names = ALGORITHM_REGISTRY.names()  # the paper's and plugins' (imported here)
    p.add_argument("--algorithm", "-a", type=_algorithm_name, default=None,
                   choices=names, metavar="{" + ",".join(names).lower() + "}",
                   help=_algorithm_help())
    p.add_argument("--setting", type=int, metavar="ID",
                   help="use setting ID of the paper's study (1-58, see `pymoo-sgr study`) or "
                   "59 (BBBC with the original code's big bang); overrides --algorithm and "
                   "its parameters")
    p.add_argument("--settings-file", default=None, metavar="FILE", dest="settings_file",
                   help="settings beyond the package's (the file of `pymoo-sgr study run "
                   "--settings-file`); --setting ID then picks one of them")
    p.add_argument("--pop", type=bounded_int("pop_size"), default=None, metavar="N",
                   help="population size of a paper algorithm (default 500)")
    p.add_argument("--gen", type=bounded_int("n_gen"), default=None, metavar="G",
                   help="generations of a paper algorithm (default 500)")
    p.add_argument("--seed", type=non_negative_int, default=1,
                   help="random seed, an integer >= 0 (default 1)")
    p.add_argument("--out", type=path_arg, metavar="DIR",
                   help="output folder (default: a new folder designs/<task>-<alg>-seed<S>)")
    p.add_argument("--overwrite", action="store_true",
                   help="replace the results already in --out")
    p.add_argument("--threads", type=bounded_int_or_auto("threads"), default="auto", metavar="K",
                   help="numba threads for a paper algorithm's evaluation: an integer or "
                   "'auto' (one per core, the default); results do not depend on it")
    p.add_argument("--display", choices=DISPLAYS, default="auto",
                   help="what to show while running: 'progress' (pymoo's progress bar), "
                   "'lines' (the best design every G/10 generations of a paper algorithm, "
                   "every tenth of the search's work), 'table' (pymoo's table, every "
                   "generation; the search prints its lines on stdout) or 'none'; 'auto' "
                   "(the default) is progress on a terminal, else lines")
    p.add_argument("--html", action="store_true",
                   help="also write design.html, an interactive 3D view (needs plotly; "
                   "plotly.js is embedded, so the file, about 5 MB, works offline); the "
                   "same as --export html")
    p.add_argument("--no-plot", action="store_true", help="do not draw design.png")
    optional = [e for e in EXPORT_REGISTRY if not e.default]
    p.add_argument("--export", action="append", default=[], metavar="NAME",
                   choices=tuple(e.name for e in optional),
                   help="also write an optional export (repeatable): " + "; ".join(
                       f"{e.name}: {', '.join(e.files)}" + (f" ({e.help})" if e.help else "")
                       for e in optional))
    add_reach_options(p)
    p.add_argument("--travel", action="store_true",
                   help="add a sixth objective TRAVEL (cm): the visiting plan's total retract "
                   "+ grow length, ranked after LEN (off by default: the paper's five; with "
                   "a paper algorithm); the same as --objective TRAVEL")
    extras = extra_objective_names()
    p.add_argument("--objective", action="append", type=_objective_name, default=None,
                   metavar="{" + ",".join(extras) + "}", dest="objective",
                   help="add an extra objective after LEN, ranked after it (repeat the "
                   "option for more, in order; with a paper algorithm): "
                   + "; ".join(_objective_help(n) for n in extras)
                   + " (a plugin's objectives too: see the docs' page 'Extending "
                   "pymoo-sgr')")
    g = p.add_argument_group("the search (the default)")
    g.add_argument("--budget", choices=tuple(BUDGETS), default="default",
                   help="the search's fixed amount of work: default, or tiny (a quick trial)")
    g.add_argument("--workers", type=bounded_int_or_auto("workers"), default="auto", metavar="K",
                   help="processes for the search's runs: an integer or 'auto' (one per "
                   "core, the default); the design does not depend on it")
    g.add_argument("--robust", action="store_true",
                   help="a design that keeps clear of the obstacles when built with cutting "
                   "and steering errors: P(no collision) >= --p-no-collision, the best such "
                   "design by Rank Partitioning (or the most robust one found, with its P); "
                   "one to four searches with growing safety margins")
    g.add_argument("--sigma-length", type=non_negative_magnitude("length"), metavar="CM",
                   help="with --robust: standard deviation of each link's cut length in cm "
                   "(default: the task's fabrication.sigma_length, else 0.5)")
    g.add_argument("--sigma-angle", type=non_negative_magnitude("angle"), metavar="DEG",
                   help="with --robust: standard deviation of each steered joint angle in "
                   "degrees, per axis (default: the task's fabrication.sigma_angle, else 1)")
    g.add_argument("--p-no-collision", type=open_probability, metavar="P",
                   help="with --robust: the probability of no collision to reach "
                   "(default 0.99), estimated from 10000 built copies")
    g = p.add_argument_group("GA")
    g.add_argument("--alpha", type=float,
                   help=f"BLX-α, in {range_text('alpha')} (default 0.5)")
    g.add_argument("--prob-mut", type=probability_or_dynamic, dest="prob_mut",
                   help="mutation probability per individual or 'dynamic' (default dynamic)")
    g = p.add_argument_group("PSO")
    g.add_argument("--w", type=float, help=f"inertia ω, in {range_text('w')} (default 0.8)")
    g.add_argument("--c1", type=float,
                   help=f"cognitive coefficient, in {range_text('c1')} (default 2.5)")
    g.add_argument("--c2", type=float,
                   help=f"social coefficient, in {range_text('c2')} (default 2.5)")
    g = p.add_argument_group("DE")
    g.add_argument("--variant", help="rand/1, best/1, rand/2, best/2, current-to-best/1, "
                   "current-to-rand/1 (default rand/1)")
    g.add_argument("--F", type=float, dest="F",
                   help=f"scaling factor F, in {range_text('F')} (default 0.5)")
    g.add_argument("--CR", type=float, dest="CR",
                   help=f"crossover rate, in {range_text('CR')} (default 1.0)")
    g = p.add_argument_group("BBBC")
    g.add_argument("--centre", choices=("best", "mass"),
                   help="big-crunch centre (default best)")
    g.add_argument("--noise", choices=NOISES,
                   help="big-bang scatter: textbook (the paper's, default) or original (the "
                        "original code's: 180° and lmax, ignoring the joint bounds)")
    g = p.add_argument_group("PSO, DE, BBBC")
    g.add_argument("--elitist", action=argparse.BooleanOptionalAction, default=None,
                   help="μ+λ survival instead of replacement (default: off, as in the paper)")
    p.set_defaults(func=run, _parser=p)


def _algorithm(args: argparse.Namespace) -> tuple[Any, dict[str, Any]]:
    """(pymoo algorithm, provenance dict); usage errors exit with code 2."""
    from pymoo_sgr.algorithms import known_settings

    parser: argparse.ArgumentParser = args._parser
    given = {k: getattr(args, k) for k in _ALGO_FLAGS if getattr(args, k) is not None}
    if args.settings_file is not None and args.setting is None:
        parser.error("--settings-file needs --setting ID (one of the file's settings)")
    if args.setting is None and args.algorithm is None:
        return _search_mode(args, given)
    _paper_mode(args)
    if args.setting is not None:
        settings = known_settings()
        if args.settings_file is not None:
            from pymoo_sgr.study.settings_file import read_settings_file

            settings = {**settings, **read_settings_file(args.settings_file,
                                                         args.pop).by_id()}
        if args.setting not in settings:
            parser.error(f"--setting: expected an id in {min(settings)}..{max(settings)}, "
                         f"got {args.setting}")
        if given:
            parser.error("--setting fixes the algorithm's parameters; drop "
                         + ", ".join(f"--{k.replace('_', '-')}" for k in given))
        s = settings[args.setting]
        try:
            algorithm = s.build(pop_size=args.pop)
        except ValueError as exc:
            parser.error(f"--setting {s.id} ({s.name}): {exc}")
        info = {"algorithm": s.algorithm, "setting_id": s.id, "setting_name": s.name,
                "params": effective_params(type(algorithm), s.params) if s.factory is None
                else dict(s.params)}
        if s.factory is not None:
            info.update(factory=s.factory, problem=dict(s.problem))
        args.setting_object = s
        return algorithm, info
    entry = ALGORITHM_REGISTRY[args.algorithm]
    wrong = [k for k in given if k not in entry.options]
    if wrong:
        parser.error(", ".join(f"--{k.replace('_', '-')}" for k in wrong)
                     + f" does not apply to {entry.name}")
    try:
        algorithm = entry.build(pop_size=args.pop, **given)
    except ValueError as exc:
        name = str(exc).split(":", 1)[0]
        flag = "--pop" if name == "pop_size" else f"--{name.replace('_', '-')}"
        parser.error(f"{entry.name}: {exc}"
                     + (f" ({flag})" if name in given or name == "pop_size" else ""))
    if not entry.paper:
        _check_is_algorithm(entry, algorithm)
    info = {"algorithm": entry.name, "params": effective_params(entry.build, given),
            "given": sorted(given)}
    if not entry.paper:
        info.update(plugin=entry.module, problem=dict(entry.problem))
    args.entry = entry
    return algorithm, info


def _check_is_algorithm(entry: Any, algorithm: Any) -> None:
    from pymoo.core.algorithm import Algorithm

    if not isinstance(algorithm, Algorithm):
        raise SGRError(f"algorithm {entry.name!r} (from {entry.module}): its build returned "
                       f"{type(algorithm).__name__}, not a pymoo Algorithm")


def _search_mode(args: argparse.Namespace, given: dict[str, Any]) -> tuple[None, dict[str, Any]]:
    """(None, provenance) for the search; options of the paper algorithms are usage errors."""
    from pymoo_sgr.search import SEARCH_NAME

    wrong = [f"--{k.replace('_', '-')}" for k in given]
    wrong += [f"--{k}" for k in ("pop", "gen") if getattr(args, k) is not None]
    wrong += ["--threads"] if args.threads != "auto" else []
    wrong += ["--travel"] if args.travel else []
    wrong += ["--objective"] if args.objective else []
    given_robust = [f"--{k.replace('_', '-')}" for k in _ROBUST_OPTIONS
                    if getattr(args, k) is not None]
    if given_robust and not args.robust:
        args._parser.error(", ".join(given_robust) + " need" + ("" if len(given_robust) > 1
                           else "s") + " --robust")
    if wrong:
        args._parser.error(", ".join(wrong) + (" apply" if len(wrong) > 1 else " applies")
                           + " to a paper algorithm (--algorithm or --setting); the search's "
                           "work is set by --budget")
    return None, {"algorithm": SEARCH_NAME}


#: The robust search's options besides --robust (dest names).
_ROBUST_OPTIONS = ("sigma_length", "sigma_angle", "p_no_collision")


def _paper_mode(args: argparse.Namespace) -> None:
    """Defaults of a paper algorithm run; the search's options are usage errors."""
    wrong = [f"--{k}" for k, default in (("budget", "default"), ("workers", "auto"))
             if getattr(args, k) != default]
    wrong += ["--robust"] if args.robust else []
    wrong += [f"--{k.replace('_', '-')}" for k in _ROBUST_OPTIONS if getattr(args, k) is not None]
    if wrong:
        args._parser.error(", ".join(wrong) + (" apply" if len(wrong) > 1 else " applies")
                           + " to the search only, not with --algorithm or --setting")
    args.algorithm = args.algorithm or "GA"
    args.pop = 500 if args.pop is None else args.pop
    args.gen = 500 if args.gen is None else args.gen


#: Constructor arguments that are objects or the budget, not settings to record.
_NOT_SETTINGS = {"self", "pop_size", "sampling", "selection", "crossover", "mutation",
                 "survival", "output", "eliminate_duplicates", "n_offsprings", "kwargs"}


def effective_params(cls: Any, given: dict[str, Any]) -> dict[str, Any]:
    """Every simple setting of ``cls`` (a class, or a function that builds an algorithm)
    as used: its defaults, then ``given``."""
    import inspect

    out: dict[str, Any] = {}
    target = cls.__init__ if isinstance(cls, type) else cls
    for name, par in inspect.signature(target).parameters.items():
        if name in _NOT_SETTINGS or par.kind in (par.VAR_POSITIONAL, par.VAR_KEYWORD):
            continue
        if par.default is not par.empty and (par.default is None or isinstance(
                par.default, bool | int | float | str)):
            out[name] = par.default
    out.update(given)
    return out


def _exports(args: argparse.Namespace) -> list[Any]:
    """The exports this run writes (the registered default ones, --export's, --html's,
    not design.png with --no-plot); a missing extra package is a usage error."""
    asked = [*args.export, *(["html"] if args.html else [])]
    exports = enabled_exports(asked, ["plot"] if args.no_plot else [])
    need = missing_needs(exports)
    if need:
        args._parser.error("; ".join(f"the export {n}" for n in need))
    return exports


def _check_out(args: argparse.Namespace) -> None:
    """Usage errors about --out before any work is done."""
    out = args.out
    if out is None:
        return
    if out.exists() and not out.is_dir():
        args._parser.error(f"--out {out}: exists and is not a folder")
    taken = ours(out)
    if taken and not args.overwrite:
        args._parser.error(f"--out {out}: already holds {', '.join(taken)}; "
                           "choose another folder or pass --overwrite")


def run(args: argparse.Namespace) -> int:
    """Run the optimisation and write the results; returns the exit code.

    The files are written into a hidden staging folder beside the output and moved in
    at the end, so an interrupted or failed run leaves the output folder as it was.
    """
    from pymoo.optimize import minimize

    from pymoo_sgr.callbacks import ConvergenceCallback
    from pymoo_sgr.problem import SGRProblem
    from pymoo_sgr.study.tracking import BestEvaluated
    from pymoo_sgr.task import resolve_task
    from pymoo_sgr.versions import versions

    _check_out(args)
    exports = _exports(args)
    task = resolve_task(args.task)
    algorithm, info = _algorithm(args)
    if algorithm is None:  # the search: its own problems, one thread each, in its workers
        problem = SGRProblem(task)
    else:
        s = getattr(args, "setting_object", None)
        entry = getattr(args, "entry", None)
        plugin = entry is not None and not entry.paper  # a plugin's: N·G evaluations
        best = BestEvaluated() if plugin or (s is not None and s.factory is not None) else None
        extra = {} if best is None else {"callback": best,
                                         **(entry.problem if plugin else s.problem)}
        try:
            problem = SGRProblem(task, threads=args.threads, travel=args.travel,
                                 objectives=tuple(args.objective or ()), **extra)
        except SGRError as exc:
            if args.objective and str(exc).startswith("objectives"):
                args._parser.error(f"--objective: {exc}")
            raise
        if args.pop * problem.n_var > limit("pop_genes"):
            args._parser.error(f"--pop {args.pop}: a population of {args.pop} × "
                               f"{problem.n_var} genes is more than {limit('pop_genes')} "
                               f"({limit_hint('pop_genes')})")
        try:
            check_memory(f"--pop {args.pop}: a run with a population of {args.pop}",
                         population_bytes(args.pop, problem.n_var, task.n_targets))
        except MemoryNeedError as exc:
            args._parser.error(str(exc))
    _say_if_compiling(problem.threads)
    claimed = args.out is None
    out = args.out or claim_default_dir(task.name, info["algorithm"], args.seed)
    written: list[Path] = []
    argv = getattr(args, "argv", None)
    command = "pymoo-sgr " + shlex.join(argv) if argv else None
    try:
        with locked_out(out), staging(out) as stage:
            _check_out(args)  # again, under the lock: a run that just ended wrote there
            if algorithm is None:
                design, wall, done = _search(args, task, stage / "log.csv")
                design = replace(design, meta={**design.meta, "task_spec": str(args.task),
                                               "versions": versions(), "command": command})
            else:
                log = ConvergenceCallback(stage / "log.csv", fmt="csv")
                t0 = time.perf_counter()
                termination = ("n_gen", args.gen) if best is None else (
                    "n_evals", args.pop * args.gen)  # a settings file's, a plugin's
                res = minimize(problem, algorithm, termination, seed=args.seed,
                               callback=log,
                               **minimize_options(args.display, algorithm, args.gen))
                wall = time.perf_counter() - t0
                design = replace(problem.decode(res.X if best is None else best.x), meta={
                    **info, "task_spec": str(args.task), "pop_size": args.pop,
                    "n_gen": args.gen, "seed": args.seed,
                    "n_eval": int(res.algorithm.evaluator.n_eval),
                    "wall_time_s": round(wall, 3), "versions": versions(), "command": command,
                })
                done = f"{args.gen} generations of {args.pop}, {info['algorithm']}"
            tol = tolerances(args)
            summary, plan = design.summary(**tol), design.visiting_plan()  # before publishing
            design = replace(design, meta={**design.meta, "outputs": [
                f for e in exports for f in e.files]})  # what the next run may clean up
            write_exports(design, stage, exports, **tol)
            written = publish(stage, out)
    finally:
        if claimed and not written:
            shutil.rmtree(out, ignore_errors=True)  # the folder this run made, still empty
    print(summary)
    print(plan)
    print(f"({done}, seed {args.seed}, {wall:.1f} s)")
    print(escape("wrote " + ", ".join(str(p) for p in written)))
    if not design.feasible:
        print("pymoo-sgr optimize: warning: the design is INFEASIBLE (do not build it as is): "
              + "; ".join(design.violations), file=sys.stderr)
    warn_missed(design, args, "optimize")
    return 0


def _search(args: argparse.Namespace, task: Any, log_path: Path) -> tuple[Any, float, str]:
    """Run the search; (design with provenance, wall time, what was done in words)."""
    from pymoo_sgr.search import ProgressPrinter, design_robot, write_log

    progress = (None if args.display == "none" else
                ProgressPrinter(stream=sys.stdout, bar=False) if args.display == "table" else
                ProgressPrinter(bar={"progress": True, "lines": False}.get(args.display)))
    robust = None
    if args.robust:
        robust = {k: v for k, v in (("sigma_length", args.sigma_length),
                                    ("sigma_angle", args.sigma_angle),
                                    ("p_no_collision", args.p_no_collision)) if v is not None}
    result = design_robot(task, seed=args.seed, workers=args.workers, budget=args.budget,
                          progress=progress, robust=robust)
    write_log(result.log, log_path)
    p = result.provenance
    done = (f"the search: {len(p['runs'])} runs on {p['workers']} worker"
            f"{'s' if p['workers'] != 1 else ''}, best run {p['best_run']}")
    if "robust" in p:
        tries = p["robust"]["tries"]
        done = (f"the robust search: {len(tries)} margin scale{'s' if len(tries) != 1 else ''}"
                f" tried, each {done[len('the search: '):]}")
    return result.design, p["wall_time_s"], done


def _say_if_compiling(threads: int) -> None:
    """Tell the user what a long silence is: numba compiling the kernels (first run)."""
    from pymoo_sgr.model.evaluate import kernels_ready

    if not kernels_ready(threads):
        print("pymoo-sgr optimize: compiling the kernels (first run only, about 10-30 s) ...",
              file=sys.stderr, flush=True)
