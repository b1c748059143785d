"""Theorem conditions and predicted convergence domains, reported with their numbers.

Each controller class answers two questions for given uncertainty bounds:

``conditions(bounds) -> list[Condition]``
    every sufficient condition of its theorem, met or not, with both sides;
``final_domain(bounds) -> dict[str, float] | None``
    the predicted final convergence domain (bounds on |z1|, |z2|, ...), where the
    thesis gives one.

:func:`check` gathers both for the ``slidingmode check`` command.
"""

from __future__ import annotations

import math
import numbers
import warnings
from dataclasses import asdict, dataclass
from typing import TYPE_CHECKING, Any

from slidingmode import registry
from slidingmode.errors import ParameterError, TheoremConditionWarning

if TYPE_CHECKING:
    from slidingmode.controllers.base import Controller


@dataclass(frozen=True)
class Bounds:
    """Uncertainty bounds of the sliding dynamics sigma^(r) = a + b u (2.5), (1.37).

    ``a_M`` bounds |a|; ``b_m <= b <= b_M``; ``C`` bounds |a'| + U_M |b'| for
    super-twisting (1.37); ``dphi_M`` bounds the derivative of the perturbation
    of the integral twisting-like control (Theorem 10.1); ``noise_M`` bounds the
    measurement noise of sigma (Proposition 8.5.2).
    """

    a_M: float | None = None
    b_m: float | None = None
    b_M: float | None = None
    C: float | None = None
    dphi_M: float | None = None
    noise_M: float | None = None

    def __post_init__(self) -> None:
        for name in ("a_M", "b_m", "b_M", "C", "dphi_M", "noise_M"):
            value = getattr(self, name)
            if value is None:
                continue
            if (isinstance(value, bool) or not isinstance(value, numbers.Real)
                    or not math.isfinite(value)):
                raise ParameterError(f"bounds.{name}={value!r} must be a finite number")
            if name in ("b_m", "b_M") and value <= 0.0:
                raise ParameterError(f"bounds.{name}={value!r} must be > 0 (1.9)")
            if value < 0.0:
                raise ParameterError(f"bounds.{name}={value!r} must be >= 0 (it bounds a "
                                     "magnitude)")
        if self.b_m is not None and self.b_M is not None and self.b_M < self.b_m:
            raise ParameterError(f"bounds.b_M={self.b_M!r} must be >= b_m={self.b_m!r} (1.9)")

    def require(self, *names: str) -> tuple[float, ...]:
        """The named bounds, or a :class:`ParameterError` naming the missing ones."""
        missing = [n for n in names if getattr(self, n) is None]
        if missing:
            raise ParameterError(f"bounds {', '.join(missing)} are needed for this check")
        return tuple(float(getattr(self, n)) for n in names)


@dataclass(frozen=True)
class Condition:
    """One sufficient condition ``lhs <op> rhs`` of a theorem, and whether it holds."""

    name: str
    statement: str
    lhs: float
    op: str
    rhs: float
    met: bool
    source: str

    def describe(self) -> str:
        verdict = "met" if self.met else "NOT met"
        return (f"{self.statement}: {self.lhs:.6g} {self.op} {self.rhs:.6g} -- {verdict}, "
                f"{self.source}")


def condition(name: str, statement: str, lhs: float, op: str, rhs: float,
              source: str) -> Condition:
    """Build a :class:`Condition`, evaluating ``lhs op rhs`` for op in >, >=, <, <=, !=."""
    ops = {">": lhs > rhs, ">=": lhs >= rhs, "<": lhs < rhs, "<=": lhs <= rhs, "!=": lhs != rhs}
    return Condition(name, statement, float(lhs), op, float(rhs), bool(ops[op]), source)


def warn_unmet(conditions: list[Condition], stacklevel: int = 3) -> None:
    """Warn once per sufficient condition that is not met."""
    for c in conditions:
        if not c.met:
            warnings.warn(f"{c.describe()}: convergence is not guaranteed",
                          TheoremConditionWarning, stacklevel=stacklevel)


#: ``stacklevel`` of a ``warnings.warn`` called in a block's ``setup`` that points at
#: the constructor call (setup <- Block.__init__ <- kind's __init__ <- caller); add
#: one for each helper function between ``setup`` and ``warnings.warn``
SETUP_STACKLEVEL = 4


def given_bounds(**values: float | None) -> dict[str, float]:
    """The bounds actually passed to a constructor (those not None), for its config."""
    return {name: value for name, value in values.items() if value is not None}


def warn_unmet_given(controller: Controller, given: dict[str, float]) -> None:
    """Warn for each unmet condition of ``controller`` under the bounds given to it.

    Controllers that accept bounds as optional parameters call this from
    ``setup``; with no bound given nothing is checked. The warning points at the
    line that built the controller (``setup`` runs five frames below it).
    """
    if given:
        warn_unmet(controller.conditions(Bounds(**given)), stacklevel=SETUP_STACKLEVEL + 2)


def check(controller: Controller, bounds: Bounds) -> dict[str, Any]:
    """Every sufficient condition of ``controller``'s theorem and its predicted domain.

    Returns a JSON-ready mapping: ``controller`` (id), ``Te``, ``bounds`` (those
    given), ``conditions`` (each :class:`Condition` as a mapping), ``all_met`` and
    ``final_domain`` (bounds on |sigma|, |sigma'|, ... or None where the thesis
    gives none).
    """
    conds = controller.conditions(bounds)
    return {
        "controller": registry.id_of("controller", type(controller)),
        "Te": controller.Te,
        "bounds": {k: v for k, v in asdict(bounds).items() if v is not None},
        "conditions": [asdict(c) for c in conds],
        "all_met": all(c.met for c in conds),
        "final_domain": controller.final_domain(bounds),
    }


def format_report(report: dict[str, Any]) -> str:
    """The text that ``slidingmode check`` prints for a :func:`check` report."""
    given = ", ".join(f"{k} = {v:g}" for k, v in report["bounds"].items()) or "none"
    lines = [f"controller {report['controller']} (Te = {report['Te']:g} s); bounds: {given}"]
    if not report["conditions"]:
        lines.append("  no sufficient condition is stated for this controller")
    for c in report["conditions"]:
        lines.append(f"  {Condition(**c).describe()}")
    verdict = "all conditions met" if report["all_met"] else "some conditions are NOT met"
    lines.append(f"verdict: {verdict}")
    domain = report["final_domain"]
    if domain is None:
        lines.append("predicted final domain: none stated")
    else:
        parts = ", ".join(f"|{k}| <= {v:.6g}" for k, v in domain.items())
        lines.append(f"predicted final domain: {parts}")
    return "\n".join(lines)
