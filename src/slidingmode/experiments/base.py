"""The shape of a reproduced thesis study: rows of thesis-vs-ours values and figures.

An :class:`Experiment` is registered under the id of the table or figure it
reproduces (``table_5_1``, ``fig_1_5``, ...). Running it simulates the thesis's
set-up, computes the thesis's metrics over the thesis's windows and draws the
figures the thesis shows. Blocks are looked up in the registry by id, so an
experiment whose controller or plant has not been written reports the missing
block instead of a number.
"""

from __future__ import annotations

import math
import re
import time
import tomllib
import warnings
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from functools import cache
from importlib import resources
from pathlib import Path
from typing import Any, ClassVar

from slidingmode import registry
from slidingmode.errors import TheoremConditionWarning, UnknownBlockError
from slidingmode.plotting import save_figure
from slidingmode.sim.engine import simulate
from slidingmode.sim.result import SimResult

#: Largest ratio ours/thesis (or its inverse) that counts as reproduced.
TOLERANCE = 1.5

_BOUND = re.compile(r"^\s*([<>~])\s*([0-9.eE+-]+)\s*s?\s*$")


@cache
def thesis_results() -> dict[str, Any]:
    """The thesis's numbers, ``slidingmode/data/thesis_results.toml``, parsed once."""
    text = resources.files("slidingmode").joinpath("data/thesis_results.toml").read_text()
    return tomllib.loads(text)


def thesis_value(study: str, case: str, metric: str, index: int | None = None) -> Any:
    """The thesis's value of ``metric`` for ``case`` in ``study`` (an entry of a list
    when ``index`` is given); ``case=""`` reads a metric stored at the study's top level."""
    entry = thesis_results()[study]
    value = entry[case][metric] if case else entry[metric]
    return value if index is None else value[index]


def thesis_number(thesis: float | str | None) -> float | None:
    """A thesis value as a number to rank by: itself, the bound of its text ("<5s": 5),
    or None where the thesis shows only a figure."""
    if isinstance(thesis, str):
        match = _BOUND.match(thesis)
        return None if match is None else float(match.group(2))
    return None if thesis is None else float(thesis)


@dataclass(frozen=True)
class Row:
    """One compared value: the thesis's beside ours.

    ``case`` and ``metric`` are the keys of ``thesis_results.toml``; ``where``
    holds the sweep coordinates of a swept table (``{"Te": 0.02}``). ``thesis``
    is a number, the thesis's text for an inequality ("<5s"), or None where the
    thesis shows only a figure. ``ours`` is None when a block is missing.
    """

    case: str
    metric: str
    thesis: float | str | None
    ours: float | None
    where: Mapping[str, float | str] = field(default_factory=dict)

    @property
    def ratio(self) -> float | None:
        """ours / thesis for numbers, else None."""
        if isinstance(self.thesis, int | float) and self.ours is not None and self.thesis != 0:
            return float(self.ours) / float(self.thesis)
        return None

    @property
    def agrees(self) -> bool | None:
        """Within a factor TOLERANCE (also of an "about" text, "~2s"), or on the right side
        of the thesis's inequality ("<5s")."""
        if self.ours is None or self.thesis is None:
            return None
        if isinstance(self.thesis, str):
            match = _BOUND.match(self.thesis)
            if match is None:
                return None
            bound, relation = float(match.group(2)), match.group(1)
            if relation == "~":  # the thesis's "about": the same tolerance as a number
                return 1.0 / TOLERANCE <= self.ours / bound <= TOLERANCE
            return self.ours < bound if relation == "<" else self.ours > bound
        ratio = self.ratio
        if ratio is None or not math.isfinite(ratio):
            return None
        return 1.0 / TOLERANCE <= ratio <= TOLERANCE

    def as_dict(self) -> dict[str, Any]:
        out: dict[str, Any] = {"case": self.case, "metric": self.metric}
        out.update(self.where)
        ours = self.ours
        out.update({"thesis": self.thesis,
                    "ours": None if ours is None or not math.isfinite(ours) else ours})
        if ours is not None and not math.isfinite(ours):
            out["ours_text"] = "never" if ours > 0 else str(ours)
        return out


@dataclass
class Outcome:
    """What running an experiment produced."""

    id: str
    title: str
    rows: list[Row]
    figures: list[Path]
    missing: list[str]
    notes: list[str]
    seconds: float
    error: str | None = None

    def as_dict(self) -> dict[str, Any]:
        out: dict[str, Any] = {"title": self.title, "rows": [r.as_dict() for r in self.rows],
                               "figures": [str(p) for p in self.figures],
                               "seconds": round(self.seconds, 3)}
        if self.missing:
            out["missing_blocks"] = self.missing
        if self.notes:
            out["notes"] = self.notes
        if self.error is not None:
            out["error"] = self.error
        return out


class Blocks:
    """Registry look-ups that remember which blocks are missing instead of raising,
    and which theorem conditions the thesis's own tuning leaves unmet (as notes)."""

    def __init__(self) -> None:
        self.missing: list[str] = []
        self.notes: list[str] = []

    def make(self, kind: str, id: str, **kwargs: Any) -> Any:
        """``registry.get(kind, id)(**kwargs)``, or None (recorded) if ``id`` is unknown."""
        try:
            cls = registry.get(kind, id)
        except UnknownBlockError:
            label = f"{kind} {id!r}"
            if label not in self.missing:
                self.missing.append(label)
            return None
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always", TheoremConditionWarning)
            block = cls(**kwargs)
        for w in caught:
            if not issubclass(w.category, TheoremConditionWarning):
                warnings.warn(w.message, w.category, stacklevel=2)
                continue
            # the thesis itself tunes some runs outside a theorem's sufficient condition
            note = f"{id}: {w.message}"
            if note not in self.notes:
                self.notes.append(note)
        return block

    def study(self, **data: Any) -> Study:
        """The study's data with the missing blocks and notes gathered so far."""
        return Study(data, self.missing, self.notes)

    def simulate(self, plant: tuple[str, dict[str, Any]], controller: tuple[str, dict[str, Any]],
                 estimator: tuple[str, dict[str, Any]] | None = None,
                 **options: Any) -> SimResult | None:
        """One closed-loop run of registered blocks, or None if one of them is missing.

        ``plant``, ``controller`` and ``estimator`` are ``(id, keyword arguments)``;
        ``options`` go to :func:`slidingmode.sim.engine.simulate` (the controller
        gets its ``Te``).
        """
        ctrl = self.make("controller", controller[0], Te=options["Te"], **controller[1])
        plnt = self.make("plant", plant[0], **plant[1])
        est = None if estimator is None else self.make("estimator", estimator[0],
                                                        **estimator[1])
        if ctrl is None or plnt is None or (estimator is not None and est is None):
            return None
        return simulate(plnt, ctrl, estimator=est, **options)


@dataclass
class Study:
    """The simulated data of a study, shared by its table and figure experiments."""

    data: dict[str, Any]
    missing: list[str]
    notes: list[str] = field(default_factory=list)


Figures = dict[str, Callable[[Study], Any]]


class Experiment:
    """Base class of the registered experiments.

    Subclasses set ``title``, ``source`` (the function running the study's
    simulations, cached per process so that a table and its figures share them),
    ``drawings`` (file stem -> function drawing it from the study) and implement
    ``rows``.
    """

    id: ClassVar[str] = ""
    title: ClassVar[str] = ""
    drawings: ClassVar[Figures] = {}
    source: ClassVar[Callable[[bool], Study]]

    def study(self, quick: bool) -> Study:
        """Run the thesis's set-up (shortened when ``quick``)."""
        return type(self).source(quick)

    def rows(self, study: Study) -> list[Row]:
        """The thesis-vs-ours rows of this experiment."""
        return []

    def run(self, out: str | Path | None = None, quick: bool = False) -> Outcome:
        """Simulate, compare and, when ``out`` is given, write the figures there."""
        start = time.perf_counter()
        study = self.study(quick)
        rows = self.rows(study)
        written: list[Path] = []
        if out is not None:
            for stem, draw in self.drawings.items():
                fig = draw(study)
                if fig is not None:
                    written.append(save_figure(fig, Path(out) / f"{stem}.png"))
        return Outcome(self.id, self.title, rows, written, list(study.missing),
                       list(study.notes), time.perf_counter() - start)


def rows_from(study_id: str, values: Mapping[str, Mapping[str, float | None]],
              metrics: Sequence[str], index: int | None = None,
              where: Mapping[str, float | str] | None = None) -> list[Row]:
    """Rows ``(case, metric)`` for every case of ``values`` (case -> metric -> ours),
    thesis values read from ``study_id``; a case that could not run gives None."""
    out = []
    for case, ours in values.items():
        for metric in metrics:
            value = None if ours is None else ours.get(metric)
            out.append(Row(case, metric, thesis_value(study_id, case, metric, index),
                           None if value is None else float(value), dict(where or {})))
    return out
