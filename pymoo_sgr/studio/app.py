"""The studio's Dash app: the page (:mod:`.layout`) and its callbacks.

The callbacks are thin: the task goes through :mod:`.form` (the package's task schema),
runs through :mod:`.runs` (``pymoo-sgr optimize`` processes), designs through the
package's design file reader, plots and tolerance analysis. Every callback turns a bad
input into a message on the page (never a traceback page); anything unexpected is also
logged with its traceback on the studio's terminal.
"""

from __future__ import annotations

import base64
import functools
import sys
import threading
import traceback
from collections.abc import Callable
from pathlib import Path
from typing import Any

from dash import Dash, Input, Output, State, ctx, dcc, html, no_update
from flask import abort, send_file

from pymoo_sgr.core.errors import SGRError
from pymoo_sgr.core.readers import InputError, read_text
from pymoo_sgr.core.validation import escape
from pymoo_sgr.studio import figures, form
from pymoo_sgr.studio.layout import BUILDER_TEMPLATES, SLOTS, page
from pymoo_sgr.studio.runs import RUN_FILES, RunManager, RunSpec

ASSETS = Path(__file__).parent / "assets"


def _trigger() -> Any:
    """The id of the element that fired the running callback (Dash's ``ctx``)."""
    return ctx.triggered_id


def _problem_list(lines: list[str]) -> list[Any]:
    return [html.Div(escape(line), className="problem") for line in lines]


def guarded(n_out: int, slot: int) -> Callable[[Callable[..., Any]], Callable[..., Any]]:
    """A callback whose bad inputs (the package's errors) become a message in its output
    ``slot`` (the others unchanged), and whose unexpected errors too, after the traceback
    is logged on the terminal."""
    def deco(fn: Callable[..., Any]) -> Callable[..., Any]:
        @functools.wraps(fn)
        def wrapper(*args: Any) -> Any:
            try:
                return fn(*args)
            except (SGRError, OSError, ValueError) as exc:
                text = "\n".join(getattr(exc, "problems", None) or [str(exc)])
            except Exception as exc:  # noqa: BLE001 - shown, not raised: no error page
                traceback.print_exc(file=sys.stderr)
                text = f"unexpected error ({type(exc).__name__}: {exc}); see the terminal"
            out = [no_update] * n_out
            out[slot] = _problem_list(text.splitlines())
            return out[0] if n_out == 1 else tuple(out)
        return wrapper
    return deco


class Studio:
    """The app and its state: the run manager and the designs it has shown."""

    def __init__(self, out: Path) -> None:
        self.out = Path(out).resolve()
        self.runs = RunManager(self.out)
        self._designs: dict[tuple[str, int | None], Any] = {}
        self._lock = threading.Lock()
        self.app = Dash(__name__, title="pymoo-sgr studio", assets_folder=str(ASSETS),
                        serve_locally=True, update_title=None)
        self.app.layout = page(str(self.out))
        self._routes()
        self._callbacks()

    # ------------------------------------------------------------------ designs
    def design(self, key: dict[str, Any] | None) -> Any:
        """The design a ``shown-design`` store names (a finished run or an opened file)."""
        from pymoo_sgr.export import load_design

        if not key:
            return None
        path = self.design_path(key)
        try:
            stamp = (str(path), path.stat().st_mtime_ns)  # a file saved again is read again
        except OSError:
            stamp = (str(path), None)
        with self._lock:
            if stamp not in self._designs:
                self._designs[stamp] = load_design(path)
            return self._designs[stamp]

    def design_path(self, key: dict[str, Any]) -> Path:
        if key.get("run") is not None:
            folder = self.runs.finished.get(int(key["run"]))
            if folder is None:
                raise SGRError(f"run {key['run']}: no such finished run")
            return folder / "design.json"
        return Path(key["path"])

    # ------------------------------------------------------------------ routes
    def _routes(self) -> None:
        server = self.app.server

        @server.route("/run-files/<int:number>/<name>")
        def run_file(number: int, name: str) -> Any:
            if name not in (*RUN_FILES, "task.yaml"):
                abort(404)
            folder = self.runs.finished.get(number)
            if folder is None or not (folder / name).is_file():
                abort(404)
            return send_file(folder / name, as_attachment=True, download_name=name)

    # ------------------------------------------------------------------ callbacks
    def _callbacks(self) -> None:  # noqa: C901 - one place for the page's wiring
        app = self.app
        number_ids = [f"f-{f}" for f in form.NUMBER_FIELDS]
        load_outputs = [Output("f-name", "value"), *(Output(i, "value") for i in number_ids),
                        Output("f-fjf", "value"), Output("targets", "data"),
                        Output("cylinders", "data"), Output("builders", "data"),
                        Output("f-other", "value"), Output("load-msg", "children")]

        @app.callback(*load_outputs, Input("load-source", "n_clicks"),
                      Input("open-path", "n_clicks"), Input("upload", "contents"),
                      State("source", "value"), State("path", "value"),
                      State("upload", "filename"))
        @guarded(len(load_outputs), len(load_outputs) - 1)
        def load(_a: Any, _b: Any, contents: str | None, source: str, path: str | None,
                 filename: str | None) -> tuple[Any, ...]:
            trigger = _trigger()
            if trigger == "open-path":
                if not path:
                    raise SGRError("path: type the path of a task file (.yaml, .yml or .json)")
                from pymoo_sgr.task import task_format

                fmt = task_format(path)
                try:
                    text = read_text(path)
                except InputError as exc:
                    raise SGRError(f"{path}: cannot read the file: {exc}") from None
                d, where = form.parse_task_text(text, fmt, path), path
            elif trigger == "upload" and contents:
                from pymoo_sgr.task import task_format

                fmt = task_format(filename or "task.yaml")
                raw = base64.b64decode(contents.split(",", 1)[1])
                try:
                    text = raw.decode("utf-8")
                except UnicodeDecodeError:
                    raise SGRError(f"{filename}: not a text file (UTF-8)") from None
                d, where = form.parse_task_text(text, fmt, filename or "upload"), filename
            else:
                d, where = form.source_dict(source or "paper:1"), source or "paper:1"
            s = form.form_from_dict(d)
            first = form.check(d)
            note = [html.Div(f"loaded {escape(str(where))}", className="note")]
            if not first.ok:  # the file's own problems, also those no field can hold
                note.append(html.Div("as loaded, it has these problems:", className="note"))
                note += _problem_list([p for lines in first.problems.values() for p in lines])
            return (s.name, *(s.numbers[f] for f in form.NUMBER_FIELDS),
                    ["on"] if s.first_joint_fixed else [], s.targets, s.cylinders,
                    s.builders, s.other, note)

        @app.callback(Output("targets", "data", allow_duplicate=True),
                      Input("targets", "data"), Input("add-target", "n_clicks"),
                      State("targets", "data_previous"), prevent_initial_call=True)
        def targets_edited(rows: list[dict[str, Any]] | None, _add: Any,
                           previous: list[dict[str, Any]] | None) -> Any:
            rows = list(rows or [])
            if _trigger() == "add-target":
                last = rows[-1] if rows else {}
                rows.append(form.target_row({
                    "position": [last.get(k, 0.0) for k in ("x", "y", "z")],
                    "orientation": [0.0, 0.0]}))
                return rows
            fixed = form.with_directions(rows, previous)
            return no_update if fixed == rows else fixed

        @app.callback(Output("cylinders", "data", allow_duplicate=True),
                      Input("add-cylinder", "n_clicks"), State("cylinders", "data"),
                      prevent_initial_call=True)
        def add_cylinder(_n: Any, rows: list[dict[str, Any]] | None) -> Any:
            return [*(rows or []), {"x": 0.0, "y": 60.0, "z_base": 150.0, "radius": 10.0,
                                    "height": 100.0}]

        @app.callback(Output("builders", "data", allow_duplicate=True),
                      Input("add-builder", "n_clicks"), State("builder-kind", "value"),
                      State("builders", "data"), prevent_initial_call=True)
        def add_builder(_n: Any, kind: str, rows: list[dict[str, Any]] | None) -> Any:
            return [*(rows or []), {"kind": kind, "parameters": BUILDER_TEMPLATES[kind]}]

        check_outputs = [*(Output(f"msg-{s}", "children") for s in SLOTS),
                         Output("targets", "style_data_conditional"),
                         Output("cylinders", "style_data_conditional"),
                         Output("valid-task", "data"), Output("task-status", "children"),
                         Output("scene", "figure")]

        @app.callback(*check_outputs, Input("f-name", "value"),
                      *(Input(i, "value") for i in number_ids), Input("f-fjf", "value"),
                      Input("targets", "data"), Input("cylinders", "data"),
                      Input("builders", "data"), Input("f-other", "value"),
                      Input("scene-view", "value"))
        @guarded(len(check_outputs), len(SLOTS) - 1)
        def check(name: Any, *rest: Any) -> tuple[Any, ...]:
            numbers = dict(zip(form.NUMBER_FIELDS, rest[:len(number_ids)], strict=True))
            fjf, targets, cylinders, builders, other, view = rest[len(number_ids):]
            d, extra = form.dict_from_form(numbers, bool(fjf), name or "", targets or [],
                                           cylinders or [], builders or [], other or "")
            checked = form.check(d, extra)
            slots = [_problem_list(checked.problems.get(s, [])) for s in SLOTS]
            bad = checked.problems.get("targets", [])
            styles = [[{"if": {"row_index": i}, "backgroundColor": "#fde2e2"}
                       for i in sorted(form.problem_rows(lines, table))]
                      for lines, table in ((bad, "targets"),
                                           (checked.problems.get("obstacles", []),
                                            "obstacles"))]
            if checked.task is None:
                n = sum(len(v) for v in checked.problems.values())
                status = html.Span(f"{n} problem{'s' if n != 1 else ''}: the task cannot "
                                   "run yet", className="bad")
                return (*slots, *styles, None, status, figures.scene(None))
            task = checked.task
            paper = form.paper_id_of(task)
            valid = {"text": form.task_text(task), "name": task.name, "paper": paper}
            status = html.Span(
                f"ok: {task.n_targets} targets, {len(task.obstacles)} cylinders, "
                f"{task.n_links} links" + (f" (exactly paper:{paper})" if paper else ""),
                className="good")
            return (*slots, *styles, valid, status, figures.scene(task, view or "iso"))

        @app.callback(Output("dl-task", "data"), Output("save-msg", "children"),
                      Input("download-task", "n_clicks"), Input("save-task", "n_clicks"),
                      State("valid-task", "data"), prevent_initial_call=True)
        @guarded(2, 1)
        def task_file(_d: Any, _s: Any, valid: dict[str, Any] | None) -> tuple[Any, Any]:
            from pymoo_sgr.core.names import slug

            if not valid:
                raise SGRError("the task has problems: fix them first (see the messages)")
            name = f"{slug(valid['name'], lower=True)}.yaml"
            if _trigger() == "download-task":
                return dcc.send_string(valid["text"], name), ""
            from pymoo_sgr.core._atomic import write_text_atomic

            folder = self.out / "tasks"
            folder.mkdir(parents=True, exist_ok=True)
            path = write_text_atomic(folder / name, valid["text"])
            return no_update, f"saved {path}"

        @app.callback(Output("run-msg", "children"), Input("run", "n_clicks"),
                      Input("cancel", "n_clicks"), State("valid-task", "data"),
                      State("mode", "value"), State("budget", "value"),
                      State("f-setting", "value"), State("f-pop", "value"),
                      State("f-gen", "value"), State("f-seed", "value"),
                      State("f-workers", "value"), prevent_initial_call=True)
        @guarded(1, 0)
        def run_or_cancel(_r: Any, _c: Any, valid: dict[str, Any] | None, mode: str,
                          budget: str, setting: Any, pop: Any, gen: Any, seed: Any,
                          workers: Any) -> Any:
            if _trigger() == "cancel":
                return html.Div(self.runs.cancel(), className="note")
            spec, text = run_spec(valid, mode, budget, setting, pop, gen, seed, workers)
            run, refused = self.runs.start(spec, text)
            if run is None:
                return _problem_list([refused])
            return html.Div(f"run {run.number} started: {run.folder}", className="note")

        @app.callback(Output("progress-fill", "style"), Output("progress-text", "children"),
                      Output("shown-design", "data"), Input("poll", "n_intervals"),
                      State("shown-design", "data"))
        def poll(_n: Any, shown: dict[str, Any] | None) -> tuple[Any, Any, Any]:
            run = self.runs.current
            if run is None:
                return {"width": "0%"}, "no run yet", no_update
            pct = f"{100 * run.fraction:.0f} %"
            text = f"run {run.number}: {run.state}, {pct}, {run.elapsed:.0f} s"
            if run.message:
                text += f" — {run.message}"
            new = no_update
            if run.state == "done" and (shown or {}).get("run") != run.number:
                new = {"run": run.number}
            return {"width": f"{100 * run.fraction:.1f}%"}, escape(text), new

        design_outputs = [Output("design-title", "children"),
                          Output("design-violations", "children"),
                          Output("objectives", "data"), Output("per-target", "data"),
                          Output("design-graph", "figure"), Output("design-png", "src"),
                          *(Output(f"dl-{n.replace('.', '-')}", "href") for n in RUN_FILES),
                          *(Output(f"dl-{n.replace('.', '-')}", "className") for n in RUN_FILES),
                          Output("plan-step", "max"), Output("plan-step", "value"),
                          Output("plan-step", "marks"), Output("design-body", "style"),
                          Output("design-none", "style"), Output("design-msg", "children")]

        @app.callback(*design_outputs, Input("shown-design", "data"),
                      Input("design-view", "value"), prevent_initial_call=True)
        @guarded(len(design_outputs), len(design_outputs) - 1)
        def show_design(key: dict[str, Any] | None, view: str) -> tuple[Any, ...]:
            design = self.design(key)
            if design is None:
                return tuple([no_update] * len(design_outputs))
            assert key is not None
            state = ("feasible" if design.feasible else
                     "INFEASIBLE — do not build it as is")
            where = (f"run {key['run']}" if key.get("run") is not None
                     else f"opened {key['path']}")
            title = html.Span(escape(f"{design.task.name}: {state} ({where})"),
                              className="good" if design.feasible else "bad", id="design-state")
            unreached = [f"target {c.target + 1}: not reached (IK {c.ik:.3f} cm)"
                         for c in design.configurations if not c.reached]
            violations = _problem_list([*design.violations, *unreached])
            run = key.get("run")
            hrefs = [f"/run-files/{run}/{n}" if run is not None else None for n in RUN_FILES]
            classes = ["download" if run is not None else "download disabled"] * len(RUN_FILES)
            png = (f"/run-files/{run}/design.png" if run is not None
                   and (self.design_path(key).parent / "design.png").exists()
                   else figures.figure_png(_plot_design(design)))
            steps = len(design.configurations)
            marks = {k: str(k) for k in range(1, steps + 1)}
            return (title, violations, figures.objective_rows(design),
                    figures.target_rows(design), figures.scene(design, view or "iso"), png,
                    *hrefs, *classes, steps, 1, marks, {"display": "block"},
                    {"display": "none"}, "")

        @app.callback(Output("plan-graph", "figure"), Output("plan-text", "children"),
                      Input("plan-step", "value"), Input("design-view", "value"),
                      State("shown-design", "data"), prevent_initial_call=True)
        @guarded(2, 1)
        def plan(step: int | None, view: str, key: dict[str, Any] | None) -> tuple[Any, Any]:
            design = self.design(key)
            if design is None:
                return no_update, no_update
            lines = figures.plan_step_text(design, int(step or 1))
            return (figures.plan_scene(design, int(step or 1), view or "iso"),
                    [html.Div(escape(line)) for line in lines])

        @app.callback(Output("plan-timer", "disabled"), Output("plan-play", "children"),
                      Input("plan-play", "n_clicks"), State("plan-timer", "disabled"),
                      prevent_initial_call=True)
        def play(_n: Any, stopped: bool) -> tuple[bool, str]:
            return (not stopped, "Play" if not stopped else "Pause")

        @app.callback(Output("plan-step", "value", allow_duplicate=True),
                      Input("plan-timer", "n_intervals"), State("plan-step", "value"),
                      State("plan-step", "max"), prevent_initial_call=True)
        def advance(_n: Any, step: int | None, last: int | None) -> int:
            return int(step or 0) % int(last or 1) + 1

        @app.callback(Output("tolerance-png", "src"), Output("tolerance-msg", "children"),
                      Input("tolerance", "n_clicks"), State("shown-design", "data"),
                      prevent_initial_call=True)
        @guarded(2, 1)
        def tolerance(_n: Any, key: dict[str, Any] | None) -> tuple[Any, Any]:
            from pymoo_sgr.plot import plot_tolerance
            from pymoo_sgr.robustness import tolerance as analyse

            design = self.design(key)
            if design is None:
                raise SGRError("no design yet: run one or open a design.json")
            result = analyse(design)
            return (figures.figure_png(plot_tolerance(result)),
                    [html.Pre(escape(result.summary()))])

        @app.callback(Output("shown-design", "data", allow_duplicate=True),
                      Output("design-msg", "children", allow_duplicate=True),
                      Input("open-design", "n_clicks"), State("design-path", "value"),
                      prevent_initial_call=True)
        @guarded(2, 1)
        def open_design(_n: Any, path: str | None) -> tuple[Any, Any]:
            if not path:
                raise SGRError("design path: type the path of a design.json")
            key = {"path": str(Path(path).expanduser().resolve())}
            self.design(key)  # read and checked now: a bad file is a message here
            return key, ""

        #: the callbacks by name (each as the page calls it), for tests
        self.callbacks: dict[str, Callable[..., Any]] = {f.__name__: f for f in (
            load, targets_edited, add_cylinder, add_builder, check, task_file, run_or_cancel,
            poll, show_design, plan, play, advance, tolerance, open_design)}


def run_spec(valid: dict[str, Any] | None, mode: str, budget: str, setting: Any, pop: Any,
             gen: Any, seed: Any, workers: Any = None) -> tuple[RunSpec, str | None]:
    """The run the page asks for (``mode``: "search", "setting" or a paper algorithm's
    name), and the task file text to run it on (None: a paper task as it is, run as
    ``paper:K``). Raises SGRError naming the field at fault."""
    from pymoo_sgr.algorithms import ALGORITHM_REGISTRY, known_settings

    if not valid:
        raise SGRError("the task has problems: fix them first (see the messages)")
    setting, pop, gen, seed, workers = (None if v == "" else v  # an emptied field
                                        for v in (setting, pop, gen, seed, workers))
    seed = 1 if seed is None else seed
    if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
        raise SGRError(f"seed: expected an integer >= 0, got {seed!r}")
    paper = valid.get("paper")
    task, text = (f"paper:{paper}", None) if paper else ("task.yaml", valid["text"])
    if mode == "search":
        for name, v in (("population", pop), ("generations", gen), ("setting id", setting)):
            if v is not None:
                raise SGRError(f"{name}: applies to a paper setting only (the search's work "
                               "is set by its budget); clear it or choose 'a paper setting'")
        if workers is not None and (isinstance(workers, bool) or not isinstance(workers, int)
                                    or workers < 1):
            raise SGRError(f"workers: expected an integer >= 1 (empty: one per core), got "
                           f"{workers!r}")
        return RunSpec(task=task, task_name=valid["name"], seed=seed, budget=budget,
                       workers=workers), text
    if workers is not None:
        raise SGRError("workers: applies to the search only; clear it")
    for name, v in (("population", pop), ("generations", gen)):
        if v is not None and (isinstance(v, bool) or not isinstance(v, int) or v < 1):
            raise SGRError(f"{name}: expected an integer >= 1, got {v!r}")
    if mode == "setting":
        settings = known_settings()
        if setting not in settings:
            raise SGRError(f"setting id: expected an id in {min(settings)}..{max(settings)}, "
                           f"got {setting!r}")
        return RunSpec(task=task, task_name=valid["name"], seed=seed, setting=setting,
                       pop=pop, gen=gen), text
    if mode not in ALGORITHM_REGISTRY:
        raise SGRError(f"run: expected the search, a paper setting or one of "
                       f"{', '.join(ALGORITHM_REGISTRY.names())}, got {mode!r}")
    if setting is not None:
        raise SGRError("setting id: applies to 'a paper setting' only; clear it")
    return RunSpec(task=task, task_name=valid["name"], seed=seed, algorithm_name=mode,
                   pop=pop, gen=gen), text


def _plot_design(design: Any) -> Any:
    from pymoo_sgr.plot import plot_design

    return plot_design(design, visit_order=True)
