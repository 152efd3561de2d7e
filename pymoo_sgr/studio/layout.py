"""The studio's page: the task editor (left), the scene, the run and the design (right).

Every element the callbacks or the browser tests address has an ``id``; every group of
fields has a message slot (``msg-<slot>``, :data:`pymoo_sgr.studio.form.MESSAGE_SLOTS`)
where the task's problems about it appear.
"""

from __future__ import annotations

from typing import Any

from dash import dash_table, dcc, html

from pymoo_sgr.algorithms import ALGORITHM_REGISTRY
from pymoo_sgr.robustness import DEFAULT_SAMPLES, DEFAULT_SIGMA_ANGLE, DEFAULT_SIGMA_LENGTH
from pymoo_sgr.search import BUDGETS
from pymoo_sgr.studio.figures import TARGET_TABLE_COLUMNS, VIEW_NAMES
from pymoo_sgr.studio.form import (
    BUILDER_KINDS,
    CYLINDER_COLUMNS,
    GENERAL_SLOT,
    MESSAGE_SLOTS,
    source_options,
)
from pymoo_sgr.studio.runs import RUN_FILES

#: Column headers of the targets table (cm, degrees; u: the approach direction).
TARGET_HEADERS = {"x": "x", "y": "y", "z": "z", "rx": "rx (deg)", "ry": "ry (deg)",
                  "ux": "ux", "uy": "uy", "uz": "uz", "sx": "segment end x",
                  "sy": "segment end y", "sz": "segment end z"}
#: A builder's starting parameters (cm), edited in its row.
BUILDER_TEMPLATES = {
    "wall": "{start: [0.0, 60.0], end: [60.0, 60.0], radius: 3.0, height: 100.0}",
    "wall_with_hole": "{start: [0.0, 60.0], end: [60.0, 60.0], radius: 3.0, height: 100.0, "
                      "hole_center: [30.0, 60.0], hole_width: 20.0}",
    "box": "{target: 0, half_size: 30.0, radius: 3.0, height: 100.0}",
}
SLOTS = (*MESSAGE_SLOTS, GENERAL_SLOT)

_TABLE_STYLE = {"style_table": {"overflowX": "auto"},
                "style_cell": {"minWidth": "52px", "fontSize": "13px", "padding": "2px 4px"},
                "style_header": {"fontWeight": "bold"}}


def msg(slot: str) -> html.Div:
    """The message slot of a group of fields."""
    return html.Div(id=f"msg-{slot}", className="problems")


def number(fid: str, label: str, step: str = "any", value: Any = None) -> html.Label:
    """A number field ``f-<fid>`` with its label (empty = missing; the schema says so)."""
    return html.Label([label, dcc.Input(id=f"f-{fid}", type="number", step=step, value=value,
                                        debounce=True, className="num")], className="field")


def _table(tid: str, columns: list[dict[str, Any]], **kw: Any) -> dash_table.DataTable:
    return dash_table.DataTable(id=tid, columns=columns, data=[], editable=True,
                                row_deletable=True, **_TABLE_STYLE, **kw)


def _num_col(cid: str, name: str, editable: bool = True) -> dict[str, Any]:
    return {"id": cid, "name": name, "type": "numeric", "editable": editable,
            "on_change": {"action": "coerce", "failure": "accept"}}


def task_panel() -> html.Div:
    return html.Div(className="panel", children=[
        html.H2("Task"),
        html.Div(className="row", children=[
            dcc.Dropdown(id="source", options=source_options(), value="paper:1",
                         clearable=False, className="grow"),
            html.Button("Load", id="load-source")]),
        html.Div(className="row", children=[
            dcc.Input(id="path", type="text", placeholder="a task file (.yaml, .yml or .json): "
                      "its path", className="grow", debounce=False),
            html.Button("Open task", id="open-path")]),
        dcc.Upload(id="upload", className="upload",
                   children=html.Div(["drop a task file here or ", html.A("choose one")])),
        html.Div(id="load-msg", className="problems"),
        html.Label(["name ", dcc.Input(id="f-name", type="text", debounce=True)],
                   className="field"),
        html.H3("Robot"),
        html.Div(className="fields", children=[
            number("n_links", "links n", "1"), msg("n_links"),
            number("lmin", "link length min (cm)"), number("lmax", "max (cm)"),
            msg("length_bounds"),
            number("axmin", "joint θx min (deg)"), number("axmax", "θx max"),
            number("aymin", "joint θy min (deg)"), number("aymax", "θy max"),
            msg("angle_bounds"),
            dcc.Checklist(id="f-fjf", options=[{"label": " first joint fixed", "value": "on"}],
                          value=["on"]),
            number("fja_x", "first joint θx (deg)"), number("fja_y", "θy (deg)"),
            msg("first_joint"),
            number("body_radius", "body radius (cm; 0: no material lost in bends)"),
            msg("body_radius"),
            number("clearance", "clearance (cm; empty: 0, a margin on top of the body radius "
                   "in every collision check)"),
            msg("clearance"),
            number("sigma_length", "building precision σ length (cm; empty: "
                   f"{DEFAULT_SIGMA_LENGTH:g})"),
            number("sigma_angle", f"σ angle (deg; empty: {DEFAULT_SIGMA_ANGLE:g})"),
            msg("fabrication"),
            number("pressure", "pressure (kPa; empty: no wrinkling check)"),
            msg("pressure"),
            number("body_mass", "body mass (g per cm; empty: 0)"), msg("body_mass"),
            number("tip_mass", "tip mass (g; empty: 0)"), msg("tip_mass"),
        ]),
        html.H3("Home base and scene"),
        html.Div(className="fields", children=[
            number("home_x", "home x (cm)"), number("home_y", "y"), number("home_z", "z"),
            number("home_rx", "orientation rx (deg)"), number("home_ry", "ry"),
            msg("home_base"),
            number("zmin", "z limits min (cm)"), number("zmax", "max (floor)"), msg("z_limits"),
        ]),
        html.H3("Targets"),
        html.P("Position in cm; the approach as angles (rx, ry) or as a direction "
               "(ux, uy, uz: edit either, the other follows); the segment end is optional "
               "(empty: computed from the task).", className="hint"),
        _table("targets", [_num_col(k, v) for k, v in TARGET_HEADERS.items()]),
        html.Button("Add a target", id="add-target"),
        msg("targets"),
        html.H3("Obstacles"),
        html.P("Vertical cylinders (cm): axis (x, y), z_base the floor-side end.",
               className="hint"),
        _table("cylinders", [_num_col(k, k) for k in CYLINDER_COLUMNS]),
        html.Button("Add a cylinder", id="add-cylinder"),
        html.P("Builders: a wall, a wall with a hole, a box around a point or a target "
               "(parameters as in a task file).", className="hint"),
        _table("builders", [{"id": "kind", "name": "builder", "editable": False},
                            {"id": "parameters", "name": "parameters (cm)"}],
               style_cell_conditional=[{"if": {"column_id": "parameters"},
                                        "textAlign": "left", "minWidth": "300px"}]),
        html.Div(className="row", children=[
            dcc.Dropdown(id="builder-kind", options=list(BUILDER_KINDS), value="wall",
                         clearable=False, className="grow"),
            html.Button("Add a builder", id="add-builder")]),
        msg("obstacles"),
        html.H3("Other keys"),
        dcc.Textarea(id="f-other", className="other", placeholder="further keys of the task "
                     "file, as YAML (key: value)"),
        msg(GENERAL_SLOT),
        html.Div(id="task-status", className="status"),
        html.Div(className="row", children=[
            html.Button("Download the task file", id="download-task"),
            html.Button("Save it under the output folder", id="save-task")]),
        html.Div(id="save-msg", className="note"),
        dcc.Download(id="dl-task"),
    ])


def run_panel() -> html.Div:
    return html.Div(className="panel", id="run-panel", children=[
        html.H2("Run"),
        dcc.RadioItems(id="mode", value="search", inline=True, options=[
            {"label": " the search ", "value": "search"},
            {"label": " a paper setting ", "value": "setting"},
            *({"label": f" {name} ", "value": name} for name in ALGORITHM_REGISTRY.names())]),
        html.P("The search's work is set by its budget (its design does not depend on the "
               "number of workers); a paper setting (by id) or a paper "
               "algorithm (its default parameters) runs a population for a number of "
               "generations.", className="hint"),
        html.Div(className="fields", children=[
            html.Label(["budget ", dcc.Dropdown(id="budget", options=list(BUDGETS),
                                                value="default", clearable=False)],
                       className="field"),
            number("workers", "workers (default: one per core)", "1"),
            number("setting", "setting id (1-59)", "1"),
            number("pop", "population (default 500)", "1"),
            number("gen", "generations (default 500)", "1"),
            number("seed", "seed", "1", value=1),
        ]),
        html.Div(className="row", children=[
            html.Button("Run", id="run", className="primary"),
            html.Button("Cancel", id="cancel")]),
        html.Div(className="bar", children=html.Div(id="progress-fill", className="fill")),
        html.Div(id="progress-text", className="status"),
        html.Div(id="run-msg", className="problems"),
        dcc.Interval(id="poll", interval=500),
    ])


def design_panel() -> html.Div:
    return html.Div(className="panel", id="design-panel", children=[
        html.H2("Design"),
        html.Div(className="row", children=[
            dcc.Input(id="design-path", type="text", placeholder="open a saved design.json: "
                      "its path", className="grow"),
            html.Button("Open design", id="open-design")]),
        html.Div(id="design-msg", className="problems"),
        html.Div(id="design-none", className="hint", children="No design yet: run one, or "
                 "open a saved design.json."),
        html.Div(id="design-body", style={"display": "none"}, children=design_body())])


def design_body() -> list[Any]:
    return [
        html.Div(id="design-title", className="status"),
        html.Div(id="design-violations", className="problems"),
        dash_table.DataTable(id="objectives", columns=[
            {"id": k, "name": n} for k, n in (("IK", "IK (cm)"), ("LtS", "LtS"),
                                               ("UND", "UND (%)"), ("LoS", "LoS"),
                                               ("LEN", "LEN (cm)"), ("feasible", "feasible"))],
            data=[], **_TABLE_STYLE),
        dash_table.DataTable(id="per-target", columns=[{"id": k, "name": k}
                                                       for k in TARGET_TABLE_COLUMNS],
                             data=[], **_TABLE_STYLE, style_data_conditional=[
                                 {"if": {"filter_query": "{reached} = NO"},
                                  "backgroundColor": "#fde2e2"},
                                 {"if": {"filter_query": "{constraints} != ok"},
                                  "color": "#b00020"}]),
        html.Div(id="downloads", className="downloads", children=[
            html.A(name, id=f"dl-{name.replace('.', '-')}", className="download disabled")
            for name in RUN_FILES]),
        dcc.RadioItems(id="design-view", value="iso", inline=True,
                       options=[{"label": f" {v} ", "value": k} for k, v in VIEW_NAMES.items()]),
        dcc.Graph(id="design-graph", config={"displaylogo": False}),
        html.Img(id="design-png", className="picture", alt="the design: isometric, top and "
                 "side views"),
        html.H3("Visiting plan"),
        html.P("The targets in the plan's order: what to retract, re-steer and grow to reach "
               "each one from the last.", className="hint"),
        html.Div(className="row", children=[
            html.Button("Play", id="plan-play"),
            html.Div(className="grow", children=dcc.Slider(id="plan-step", min=1, max=1,
                                                           step=1, value=1))]),
        dcc.Interval(id="plan-timer", interval=1500, disabled=True),
        html.Div(id="plan-text", className="status"),
        dcc.Graph(id="plan-graph", config={"displaylogo": False}),
        html.H3("Tolerance"),
        html.P(f"How the design fares when cut and steered imprecisely: {DEFAULT_SAMPLES} "
               f"robots with link lengths ± {DEFAULT_SIGMA_LENGTH:g} cm and joint angles ± "
               f"{DEFAULT_SIGMA_ANGLE:g} deg (1 σ), as `pymoo-sgr tolerance` draws them.",
               className="hint"),
        html.Button("Compute the tolerance", id="tolerance"),
        html.Div(id="tolerance-msg", className="status"),
        html.Img(id="tolerance-png", className="picture"),
    ]


def page(out: str) -> html.Div:
    """The whole page; ``out``: the folder the studio writes into (shown in the header)."""
    return html.Div(className="page", children=[
        html.Header([html.H1("pymoo-sgr studio"),
                     html.Span(f"writes into {out}", className="hint")]),
        dcc.Store(id="valid-task"), dcc.Store(id="shown-design"),
        html.Div(className="columns", children=[
            html.Div(className="left", children=[task_panel()]),
            html.Div(className="right", children=[
                html.Div(className="panel", children=[
                    html.H2("Scene"),
                    dcc.RadioItems(id="scene-view", value="iso", inline=True, options=[
                        {"label": f" {v} ", "value": k} for k, v in VIEW_NAMES.items()]),
                    dcc.Graph(id="scene", config={"displaylogo": False})]),
                run_panel(), design_panel()])]),
    ])
