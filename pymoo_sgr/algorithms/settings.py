"""The paper's 58 algorithm settings as buildable :class:`Setting` objects."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from itertools import product
from typing import Any

from pymoo_sgr.algorithms.bbbc import BBBC
from pymoo_sgr.algorithms.de import DE
from pymoo_sgr.algorithms.ga import GA
from pymoo_sgr.algorithms.pso import PSO
from pymoo_sgr.names import ALGORITHM_NAMES

#: The algorithms by name, in the paper's order (names from ``names.ALGORITHM_NAMES``).
ALGORITHMS: dict[str, type] = dict(zip(ALGORITHM_NAMES, (GA, PSO, DE, BBBC), strict=True))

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
    "PSO", "DE", "BBBC"), ``name``, ``params`` (constructor keywords)."""

    id: int
    algorithm: str
    name: str
    params: dict[str, Any] = field(default_factory=dict, hash=False)

    def build(self, **overrides: Any) -> Any:
        """A fresh pymoo algorithm: pop_size = 500, then ``params``, then ``overrides``."""
        cls = ALGORITHMS[self.algorithm]
        return cls(**{"pop_size": PAPER_POP_SIZE, **self.params, **overrides})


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
