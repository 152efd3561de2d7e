"""The algorithms, each declared once: :data:`ALGORITHM_REGISTRY` holds an
:class:`AlgorithmEntry` per algorithm — the paper's GA, PSO, DE and BBBC first, in the
paper's order, then those of plugins — and every place that lists algorithms reads it:
``pymoo-sgr optimize --algorithm`` (its choices and help), the studio's run choices,
:class:`~pymoo_sgr.algorithms.Setting` (``algorithm: NAME`` in a settings file), the
study's record checks and the study plots' colours.

A plugin (a module named in ``PYMOO_SGR_PLUGINS`` or in the ``pymoo_sgr.plugins`` entry
point group, see :mod:`pymoo_sgr.core.registry`) adds one with::

    from pymoo_sgr.algorithms.registry import register_algorithm

    register_algorithm("toy", build_toy, help="random search with Rank Partitioning")

where ``build_toy(pop_size=N, **params)`` returns a pymoo Algorithm.
"""

from __future__ import annotations

import inspect
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import Any

from pymoo_sgr.algorithms.bbbc import BBBC
from pymoo_sgr.algorithms.de import DE
from pymoo_sgr.algorithms.ga import GA
from pymoo_sgr.algorithms.pso import PSO
from pymoo_sgr.core.names import ALGORITHM_NAMES
from pymoo_sgr.core.registry import Registry, RegistryError

__all__ = ["ALGORITHM_REGISTRY", "AlgorithmEntry", "register_algorithm"]


@dataclass(frozen=True)
class AlgorithmEntry:
    """One algorithm.

    * ``name``: what ``--algorithm`` and a settings file's ``algorithm:`` call it (matched
      without regard to case) and the label its runs are grouped under in a study;
    * ``build``: ``build(pop_size=N, **params)`` returns a fresh pymoo Algorithm (a class
      or a function);
    * ``help``: one line for ``pymoo-sgr optimize --help``;
    * ``problem``: the options of the SGRProblem it runs on (e.g. ``{"rank_key": True}``
      for one of pymoo's single-objective algorithms; default: the paper's five objectives
      ranked by Rank Partitioning);
    * ``options``: the ``optimize`` flags (their names without ``--``, with ``_``) that
      apply to it — the paper's algorithms' parameters; a plugin's has none;
    * ``colour``: its colour in the study plots (a matplotlib colour; default: the next
      free one);
    * ``paper``: one of the paper's four (it runs G generations; any other gets the N·G
      evaluations of a paper run, and its result is the best design it evaluated).
    """

    name: str
    build: Callable[..., Any]
    help: str = ""
    problem: Mapping[str, Any] = field(default_factory=dict)
    options: tuple[str, ...] = ()
    colour: str | None = None
    paper: bool = False

    def __post_init__(self) -> None:
        object.__setattr__(self, "problem", MappingProxyType(dict(self.problem)))
        object.__setattr__(self, "options", tuple(self.options))

    @property
    def module(self) -> str:
        """The module the algorithm comes from (its provenance in design.json)."""
        return str(getattr(self.build, "__module__", "") or "")

    def signature_target(self) -> Callable[..., Any]:
        """What to read the parameters' defaults from (the class's ``__init__``)."""
        return self.build.__init__ if isinstance(self.build, type) else self.build


def _check(entry: AlgorithmEntry) -> None:
    if not isinstance(entry, AlgorithmEntry):
        raise RegistryError(f"an algorithm is registered as an AlgorithmEntry, got "
                            f"{type(entry).__name__}")
    if not entry.name.replace("-", "").replace("_", "").isalnum():
        raise RegistryError(f"algorithm {entry.name!r}: a name has letters, digits, '-' "
                            "and '_' only (it is a command-line choice and a folder name)")
    if entry.name.lower() in ("search", "setting"):
        raise RegistryError(f"algorithm {entry.name!r}: the name is taken by the package")
    if not callable(entry.build):
        raise RegistryError(f"algorithm {entry.name!r}: build must be a callable "
                            f"(pop_size=..., **params) returning a pymoo Algorithm, got "
                            f"{type(entry.build).__name__}")
    if not isinstance(entry.help, str):
        raise RegistryError(f"algorithm {entry.name!r}: help must be a string")
    from pymoo_sgr.problem import SGRProblem

    known = [n for n, p in inspect.signature(SGRProblem.__init__).parameters.items()
             if n not in ("self", "task") and p.kind is not p.VAR_KEYWORD]
    for k in entry.problem:
        if k not in known:
            raise RegistryError(f"algorithm {entry.name!r}: problem: {k!r} is no SGRProblem "
                                f"option (one of {', '.join(known)})")


#: Every algorithm: the paper's four (``core.names.ALGORITHM_NAMES``), then plugins'.
ALGORITHM_REGISTRY: Registry[AlgorithmEntry] = Registry("algorithm", check=_check)


def register_algorithm(name: str, build: Callable[..., Any], *, help: str = "",  # noqa: A002
                       problem: Mapping[str, Any] | None = None, colour: str | None = None,
                       ) -> AlgorithmEntry:
    """Register a plugin's algorithm (see :class:`AlgorithmEntry`); returns its entry.
    A name already taken (case aside) is a RegistryError."""
    return ALGORITHM_REGISTRY.register(AlgorithmEntry(name, build, help, problem or {},
                                                      colour=colour))


_PAPER = {
    "GA": (GA, "the paper's genetic algorithm (BLX-α, random mutation)",
           ("alpha", "prob_mut"), "tab:blue"),
    "PSO": (PSO, "the paper's particle swarm", ("w", "c1", "c2", "elitist"), "tab:orange"),
    "DE": (DE, "the paper's differential evolution", ("variant", "F", "CR", "elitist"),
           "tab:green"),
    "BBBC": (BBBC, "big bang - big crunch", ("centre", "noise", "elitist"), "tab:red"),
}
for _name in ALGORITHM_NAMES:  # the paper's order
    _cls, _help, _options, _colour = _PAPER[_name]
    ALGORITHM_REGISTRY.register(AlgorithmEntry(_name, _cls, _help, {}, _options, _colour,
                                               paper=True))
ALGORITHM_REGISTRY.seal()
