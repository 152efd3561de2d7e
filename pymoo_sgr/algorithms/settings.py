"""The paper's 58 algorithm settings as buildable :class:`Setting` objects."""

from __future__ import annotations

import importlib
import inspect
import os
import sys
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from itertools import product
from typing import Any

from pymoo_sgr.algorithms.registry import ALGORITHM_REGISTRY
from pymoo_sgr.core.errors import SGRError

#: The paper's algorithms by name, in the paper's order: their classes, as registered in
#: ``ALGORITHM_REGISTRY`` (which also holds plugins' algorithms).
ALGORITHMS: dict[str, type] = {e.name: e.build for e in ALGORITHM_REGISTRY.builtins()
                               if e.paper}

#: The paper's population size (N = 500); override with ``build(pop_size=...)``.
PAPER_POP_SIZE = 500

GA_ALPHAS = (0.500, 0.419, 0.381)
GA_PROB_MUTS: tuple[float | str, ...] = (0.2, 0.4, 0.6, "dynamic")
PSO_WS = (0.6, 0.8, 1.0)
PSO_C1S = (0.5, 2.5, 5.0)
PSO_C2S = (0.5, 2.5, 5.0)
DE_VARIANT_ORDER = (
    "rand/1", "best/1", "rand/2", "best/2", "current-to-best/1", "current-to-rand/1",
)
DE_FS = (0.50, 0.75, 1.00)


@dataclass(frozen=True)
class Setting:
    """One algorithm setting: ``id`` (1-based, the paper's order), ``algorithm`` ("GA",
    "PSO", "DE", "BBBC"; for a factory setting any label), ``name``, ``params``
    (constructor keywords).

    A setting beyond the package's (from a settings file) names a ``factory``
    ("module:callable", imported from ``folder`` when the module is there) that returns a
    pymoo Algorithm from ``params`` (and ``pop_size`` when it takes one), and the
    ``problem`` options of the SGRProblem it runs on (``rank_key``, ``constraints``).
    """

    id: int
    algorithm: str
    name: str
    params: dict[str, Any] = field(default_factory=dict, hash=False)
    factory: str | None = None
    folder: str | None = None
    problem: dict[str, Any] = field(default_factory=dict, hash=False)

    def build(self, **overrides: Any) -> Any:
        """A fresh pymoo algorithm: pop_size = 500, then ``params``, then ``overrides``.

        A factory setting calls its factory with ``params`` and ``overrides`` (its
        ``pop_size`` only if the factory takes one) and raises SettingError unless the
        factory returns a pymoo Algorithm."""
        if self.factory is None:
            cls = ALGORITHMS[self.algorithm]  # the package's settings are the paper's
            return cls(**{"pop_size": PAPER_POP_SIZE, **self.params, **overrides})
        from pymoo.core.algorithm import Algorithm

        fn = load_factory(self.factory, self.folder)
        kwargs = {**self.params, **overrides}
        if "pop_size" in overrides and "pop_size" not in self.params and not takes(
                fn, "pop_size"):
            kwargs.pop("pop_size")
        algorithm = fn(**kwargs)
        if not isinstance(algorithm, Algorithm):
            raise SettingError(f"factory: {self.factory} returned {type(algorithm).__name__}, "
                               "not a pymoo Algorithm")
        return algorithm

    def termination(self, pop_size: int, n_gen: int) -> tuple[str, int]:
        """The run's termination at a study's N and G: the paper's settings run G
        generations (N·G evaluations); a factory setting gets those N·G evaluations
        (``("n_evals", N·G)``), whatever its population."""
        return ("n_gen", n_gen) if self.factory is None else ("n_evals", pop_size * n_gen)

    def to_dict(self) -> dict[str, Any]:
        """The manifest entry (the factory's fields only for a factory setting)."""
        out = {"id": self.id, "algorithm": self.algorithm, "name": self.name,
               "params": dict(self.params)}
        if self.factory is not None:
            out.update(factory=self.factory, folder=self.folder, problem=dict(self.problem))
        return out

    @classmethod
    def from_dict(cls, d: Mapping[str, Any]) -> Setting:
        """Back from :meth:`to_dict`'s form."""
        return cls(int(d["id"]), str(d["algorithm"]), str(d["name"]),
                   dict(d.get("params") or {}), d.get("factory"), d.get("folder"),
                   dict(d.get("problem") or {}))


class SettingError(SGRError, ValueError):
    """A factory setting that cannot be loaded or built (the message names the field)."""


def takes(fn: Callable[..., Any], name: str) -> bool:
    """Does ``fn`` accept the keyword ``name`` (by name or through ``**kwargs``)?"""
    try:
        params = inspect.signature(fn).parameters.values()
    except (TypeError, ValueError):
        return True
    return any(p.name == name or p.kind is p.VAR_KEYWORD for p in params)


def load_factory(spec: str, folder: str | None = None) -> Callable[..., Any]:
    """The callable ``"module:name"`` names; the module is imported from ``folder`` first
    (a settings file's folder), else from the installed packages.

    Raises:
        SettingError: ``factory: ...`` naming what is wrong (form, module, callable).
    """
    if not isinstance(spec, str) or spec.count(":") != 1 or not all(spec.split(":")):
        raise SettingError(f"factory: expected 'module:callable', got {spec!r}")
    module_name, attr = spec.split(":")
    try:
        module = _import(module_name, folder)
    except ModuleNotFoundError as exc:
        where = f" (looked in {folder} and the installed packages)" if folder else ""
        raise SettingError(f"factory: no module {exc.name or module_name!r}{where}") from None
    except Exception as exc:  # noqa: BLE001 - any error while importing the user's module
        raise SettingError(f"factory: importing {module_name!r} failed: "
                           f"{type(exc).__name__}: {exc}") from None
    fn = module
    for part in attr.split("."):
        fn = getattr(fn, part, None)
        if fn is None:
            raise SettingError(f"factory: module {module_name!r} has no {attr!r}")
    if not callable(fn):
        raise SettingError(f"factory: {spec} is a {type(fn).__name__}, not a callable")
    return fn


def _import(module_name: str, folder: str | None) -> Any:
    if folder is None:
        return importlib.import_module(module_name)
    top = module_name.split(".")[0]
    here = os.path.join(folder, top)
    if not (os.path.isfile(here + ".py") or os.path.isfile(os.path.join(here, "__init__.py"))):
        return importlib.import_module(module_name)
    old = sys.modules.get(top)
    if old is not None and not os.path.abspath(getattr(old, "__file__", None) or "").startswith(
            os.path.abspath(here)):  # a module of that name from elsewhere: this folder's
        for name in [m for m in sys.modules if m == top or m.startswith(top + ".")]:
            del sys.modules[name]
    sys.path.insert(0, folder)
    try:
        return importlib.import_module(module_name)
    finally:
        sys.path.remove(folder)


def paper_settings() -> list[Setting]:
    """The 58 settings in the paper's order: GA 1–12, PSO 13–39, DE 40–57, BBBC 58.

    Loops nest with the first-listed parameter outermost: GA α (0.500, 0.419, 0.381) ×
    p_m (0.2, 0.4, 0.6, dynamic); PSO ω × c1 × c2 (each over its values ascending); DE
    variant (rand/1, best/1, rand/2, best/2, current-to-best/1, current-to-rand/1) × F
    (0.50, 0.75, 1.00); BBBC (best centre). Other options are the defaults (all
    non-elitist except GA; DE CR = 1).
    """
    rows: list[tuple[str, str, dict[str, Any]]] = []
    for a, pm in product(GA_ALPHAS, GA_PROB_MUTS):
        rows.append(("GA", f"GA α={a:.3f} pm={pm}", {"alpha": a, "prob_mut": pm}))
    for w, c1, c2 in product(PSO_WS, PSO_C1S, PSO_C2S):
        rows.append(("PSO", f"PSO ω={w:.1f} c1={c1:.1f} c2={c2:.1f}",
                     {"w": w, "c1": c1, "c2": c2}))
    for v, f in product(DE_VARIANT_ORDER, DE_FS):
        rows.append(("DE", f"DE {v} F={f:.2f}", {"variant": v, "F": f}))
    rows.append(("BBBC", "BBBC", {}))
    return [Setting(i, alg, name, params) for i, (alg, name, params) in enumerate(rows, 1)]


def extra_settings() -> list[Setting]:
    """Settings beyond the paper's 58 that a study can run by id (from 59 on).

    59: BBBC with the big bang of the original's code (``noise="original"``: angles
    scatter by 180° regardless of the joint bounds, lengths by lmax), the BBBC that
    produced the original's stored runs; setting 58 is the textbook BBBC the paper
    describes.
    """
    return [Setting(59, "BBBC", "BBBC original noise", {"noise": "original"})]


def known_settings() -> dict[int, Setting]:
    """Every setting a study or ``optimize --setting`` accepts by id: the paper's 1–58
    (:func:`paper_settings`) and :func:`extra_settings`."""
    return {s.id: s for s in (*paper_settings(), *extra_settings())}


def algorithm_label(algorithm: str, params: Mapping[str, Any]) -> str:
    """The name under which a setting's runs are grouped when algorithms are compared:
    ``algorithm``, or "BBBC (original noise)" for BBBC with the original's big bang
    (setting 59) — the two BBBC scatters are different algorithms."""
    if algorithm == "BBBC" and params.get("noise") == "original":
        return ORIGINAL_BBBC_LABEL
    return algorithm


#: The label of BBBC with the original's big bang (setting 59) in study reports.
ORIGINAL_BBBC_LABEL = "BBBC (original noise)"


def algorithm_family(label: str) -> str:
    """The algorithm a label of :func:`algorithm_label` belongs to ("BBBC (original
    noise)" → "BBBC")."""
    return "BBBC" if label == ORIGINAL_BBBC_LABEL else label
