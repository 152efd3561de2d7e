"""The package imports one way: no import cycle among its modules, counting the imports
inside functions too (they are deferred, not gone); imports for type annotations only
(``if TYPE_CHECKING:``) are never executed and do not count."""

from __future__ import annotations

import ast
from pathlib import Path

PACKAGE = Path(__file__).resolve().parents[1] / "pymoo_sgr"
ROOT = "pymoo_sgr"


def _modules() -> dict[str, Path]:
    out = {}
    for path in PACKAGE.rglob("*.py"):
        parts = list(path.relative_to(PACKAGE.parent).with_suffix("").parts)
        if parts[-1] == "__init__":
            parts = parts[:-1]
        out[".".join(parts)] = path
    return out


def _imported(name: str, path: Path, modules: dict[str, Path]) -> set[str]:
    """The package modules that importing ``name`` (and calling its functions) runs:
    each imported module and the packages above it — except the packages that contain
    ``name`` itself, which Python has necessarily started to import before it."""
    is_pkg = path.name == "__init__.py"
    base = name.split(".") if is_pkg else name.split(".")[:-1]
    ancestors = {".".join(name.split(".")[:k]) for k in range(1, name.count(".") + 1)}
    targets: set[str] = set()
    tree = ast.parse(path.read_text(encoding="utf-8"))
    typing_only = {id(n) for block in ast.walk(tree) if isinstance(block, ast.If)
                   and ast.unparse(block.test) in ("TYPE_CHECKING", "typing.TYPE_CHECKING")
                   for n in ast.walk(block)}
    for node in ast.walk(tree):
        if id(node) in typing_only:  # annotations only: never executed
            continue
        if isinstance(node, ast.Import):
            names = [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                mod = ".".join(base[: len(base) - node.level + 1] + ([node.module] if
                                                                      node.module else []))
            else:
                mod = node.module or ""
            names = [mod] + [f"{mod}.{a.name}" for a in node.names]
        else:
            continue
        for n in names:
            if not n.startswith(ROOT + ".") and n != ROOT:
                continue
            parts = n.split(".")
            for k in range(2, len(parts) + 1):  # every package on the way, and the module
                cand = ".".join(parts[:k])
                if cand in modules and cand != name and cand not in ancestors:
                    targets.add(cand)
    return targets


def _cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """One cycle per strongly connected component with more than one module (Tarjan)."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on: set[str] = set()
    out: list[list[str]] = []

    def visit(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        on.add(v)
        for w in graph[v]:
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                out.append(sorted(comp))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return out


def import_graph() -> dict[str, set[str]]:
    modules = _modules()
    return {m: _imported(m, p, modules) for m, p in modules.items() if m != ROOT}


def test_no_import_cycles():
    graph = import_graph()
    assert len(graph) > 40  # the walk found the package
    assert _cycles(graph) == []


def test_the_cycle_finder_finds_cycles():
    assert _cycles({"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}) == [["a", "b", "c"]]
    assert _cycles({"a": {"b"}, "b": set()}) == []


#: The package's rooms, bottom to top (docs/architecture.md): a module may import its own
#: room and the rooms below it, never one above. A room is a top-level module or
#: subpackage; the model (``model/``) has two floors, named by module, with the task
#: model between them (kinematics and material loss know no task; geometry does).
LAYERS: tuple[tuple[str, ...], ...] = (
    ("core", "versions"),
    ("model", "model.kinematics", "model.material_loss", "model.bending", "model.objectives",
     "model.ordering"),
    ("task",),
    ("model.geometry", "model.constraints", "model.phenotype", "model.evaluate",
     "model.plan", "model.objective_registry"),
    ("survival",),
    ("design", "problem", "robustness", "weight", "advice", "collision_floor"),
    ("operators", "output", "callbacks"),
    ("algorithms",),
    ("search",),
    ("export", "plot"),
    ("study",),
    ("studio",),
    ("cli", "_notebook"),
)


def _layer(module: str) -> int:
    parts = module.split(".")
    for room in (".".join(parts[1:3]), parts[1]):  # a floor of a subpackage, or a room
        for k, rooms in enumerate(LAYERS):
            if room in rooms:
                return k
    raise AssertionError(f"{module} is in no layer of LAYERS (add its room)")


#: at most this many modules directly under pymoo_sgr/ (the rest live in the rooms)
MAX_ROOT_MODULES = 12


def test_the_package_root_shows_the_rooms():
    root = sorted(p.name for p in PACKAGE.glob("*.py"))
    assert len(root) <= MAX_ROOT_MODULES, root


def test_the_old_module_paths_still_import_the_same_modules():
    import importlib

    from pymoo_sgr.core._moved import MOVED

    for old, new in MOVED.items():
        if (PACKAGE / (new.replace(".", "/") + ".py")).exists():
            a = importlib.import_module(f"{ROOT}.{old}")
            assert a is importlib.import_module(f"{ROOT}.{new}"), old
            assert a.__name__ == f"{ROOT}.{new}"


def test_every_import_goes_down_the_layers():
    upward = sorted(f"{a} -> {b}" for a, bs in import_graph().items() for b in bs
                    if _layer(b) > _layer(a))
    assert upward == []
