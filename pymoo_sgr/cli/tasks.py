"""``pymoo-sgr tasks list|show|validate|plot|random``: the paper tasks, any task file,
and random test tasks."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Any

from pymoo_sgr.cli._types import path_arg
from pymoo_sgr.core.errors import TaskError
from pymoo_sgr.core.validation import escape


def register(sub: argparse._SubParsersAction) -> None:
    """Add the ``tasks`` sub-command and its own sub-commands."""
    p = sub.add_parser("tasks", help="list, show, validate, plot or draw random tasks",
                       description="The paper's tasks and task files (cm, degrees).")
    tsub = p.add_subparsers(dest="tasks_command", metavar="ACTION", required=True)

    q = tsub.add_parser("list", help="the paper's tasks", description="List the paper's "
                        "tasks (use them as paper:1, paper:2, paper:3).")
    q.set_defaults(func=_list)

    q = tsub.add_parser("show", help="print a task as a task file",
                        description="Print TASK (paper:K or a file) in the task-file schema "
                        "with a one-line summary on stderr.")
    q.add_argument("task", metavar="TASK")
    q.add_argument("--format", choices=("yaml", "json"), default="yaml")
    q.set_defaults(func=_show)

    q = tsub.add_parser("validate", help="check task files",
                        description="Check task files; prints one line per problem (and per "
                        "warning: a valid but doubtful setting, such as z-limits that let the "
                        "body rise above its home base) and exits with 1 if any file is "
                        "invalid.")
    q.add_argument("files", metavar="FILE", nargs="+")
    q.set_defaults(func=_validate)

    q = tsub.add_parser("plot", help="draw a task (isometric and top views)",
                        description="Draw TASK (paper:K or a file) to an image "
                        "(PNG, SVG or PDF by the suffix of --out).")
    q.add_argument("task", metavar="TASK")
    q.add_argument("--out", "-o", type=path_arg, help="image file (default <task name>.png)")
    q.set_defaults(func=_plot, _parser=q)

    q = tsub.add_parser("random", help="a random test task",
                        description="Draw a random task (1-6 targets, 4-17 links, random "
                        "bounds, home-base tilt, cylinders and z-limits; some without any "
                        "feasible design) from the seed S and print it as a task file, or write "
                        "it to --out. The same seed always gives the same task.")
    q.add_argument("--seed", type=int, default=1, metavar="S",
                   help="an integer >= 0 (default 1)")
    q.add_argument("--targets", type=int, metavar="N", help="exactly N targets (1-20)")
    q.add_argument("--links", type=int, metavar="N", help="exactly N links (3-40)")
    q.add_argument("--out", "-o", type=Path, metavar="FILE",
                   help="task file to write (.yaml, .yml or .json)")
    q.add_argument("--format", choices=("yaml", "json"), default="yaml",
                   help="format printed without --out (default yaml)")
    q.set_defaults(func=_random, _parser=q)


def describe(task: Any) -> str:
    """One line: name, targets, obstacles, link budget, bounds and (when given) the body
    radius, pressure and masses (cm, degrees, kPa, g)."""
    lo, hi = task.length_bounds
    return (f"{escape(task.name)}: {task.n_targets} targets, {len(task.obstacles)} cylinders, "
            f"{task.n_links} links of {lo:g}–{hi:g} cm, joints θx {task.angle_bounds_x[0]:g}"
            f"..{task.angle_bounds_x[1]:g}°, θy {task.angle_bounds_y[0]:g}.."
            f"{task.angle_bounds_y[1]:g}°"
            + (f", body radius {task.body_radius:g} cm (material lost in bends)"
               if task.body_radius else "")
            + (f", pressure {task.pressure:g} kPa (must hold its weight)"
               if task.pressure is not None else "")
            + (f", body {task.body_mass:g} g/cm" if task.body_mass else "")
            + (f", tip {task.tip_mass:g} g" if task.tip_mass else ""))


def _list(args: argparse.Namespace) -> int:
    from pymoo_sgr.task import PAPER_TASK_IDS, paper_task

    for k in PAPER_TASK_IDS:
        task = paper_task(k)
        print(f"paper:{k}  {describe(task)}")
        if task.description:
            print(f"          {escape(task.description.strip().splitlines()[0])}")
    return 0


def _show(args: argparse.Namespace) -> int:
    from pymoo_sgr.task import dumps_task, resolve_task

    task = resolve_task(args.task)
    print(describe(task), file=sys.stderr)
    sys.stdout.write(dumps_task(task, args.format))
    return 0


def _validate(args: argparse.Namespace) -> int:
    from pymoo_sgr.task import load_task
    from pymoo_sgr.task.sanity import task_warnings

    bad = 0
    for f in args.files:
        try:
            task = load_task(f)
        except TaskError as exc:
            bad += 1
            for problem in exc.problems:
                print(escape(f"{f}: {problem}"))
        else:
            print(f"{escape(f)}: ok ({describe(task)})")
            for warning in task_warnings(task):
                print(escape(f"{f}: warning: {warning}"))
    if bad:
        print(f"{bad} of {len(args.files)} task file(s) invalid", file=sys.stderr)
    return 1 if bad else 0


def _random(args: argparse.Namespace) -> int:
    from pymoo_sgr.task import dumps_task, save_task, task_format
    from pymoo_sgr.task.random import random_task

    parser: argparse.ArgumentParser = args._parser
    if args.out is not None:
        try:
            task_format(args.out)
        except TaskError as exc:
            parser.error(f"--out {escape(str(args.out))}: {exc.problems[0]}")
    try:
        task = random_task(args.seed, targets=args.targets, links=args.links)
    except TaskError as exc:
        flags = {"seed": "--seed", "targets": "--targets", "links": "--links"}
        name, _, rest = exc.problems[0].partition(": ")
        parser.error(f"{flags.get(name, name)}: {rest}")
    print(describe(task), file=sys.stderr)
    if args.out is None:
        sys.stdout.write(dumps_task(task, args.format))
    else:
        save_task(task, args.out)
        print(f"wrote {escape(str(args.out))}")
    return 0


def _plot(args: argparse.Namespace) -> int:
    import matplotlib

    matplotlib.use("Agg")

    from pymoo_sgr.cli._types import image_path
    from pymoo_sgr.core.names import slug
    from pymoo_sgr.plot import plot_task
    from pymoo_sgr.plot.save import save_figure
    from pymoo_sgr.task import resolve_task

    if args.out is not None:
        image_path(args._parser, args.out, "--out")
    task = resolve_task(args.task)
    out = image_path(args._parser, args.out or Path(f"{slug(task.name, lower=True)}.png"), "--out")
    save_figure(plot_task(task), out)
    print(f"wrote {escape(str(out))}")
    return 0
