"""``pymoo-sgr tasks list|show|validate|plot``: the paper tasks and any task file."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Any

from pymoo_sgr.cli._types import path_arg
from pymoo_sgr.errors import TaskError
from pymoo_sgr.validation import escape


def register(sub: argparse._SubParsersAction) -> None:
    """Add the ``tasks`` sub-command and its own sub-commands."""
    p = sub.add_parser("tasks", help="list, show, validate or plot tasks",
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


def _plot(args: argparse.Namespace) -> int:
    import matplotlib

    matplotlib.use("Agg")

    from pymoo_sgr.cli._types import image_path
    from pymoo_sgr.names import slug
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
