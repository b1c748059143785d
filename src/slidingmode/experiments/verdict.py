"""The verdict that ends ``slidingmode reproduce``: is what the reader sees expected?

Chapters 1-8 simulate what the thesis simulated, so their values are compared:
N of M within 1.5x of the thesis, and each of the others either explained (the
paragraph of docs/reproduction.md that says why) or reported as unexplained.
Chapters 9-10 simulate bench experiments: their values are measurements that a
model cannot reproduce, so the verdict says which of the thesis's rankings of
the laws hold. What is explained and what is ranked is data,
``slidingmode/data/deviations.toml``.
"""

from __future__ import annotations

import tomllib
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from functools import cache
from importlib import resources
from typing import Any

from slidingmode.experiments.base import Outcome, Row, thesis_number

#: where the explained deviations are described
DOC = "docs/reproduction.md"
SECTION = "Values off by more than 1.5x, Chapters 1-8"
#: the last chapter whose values are compared (later ones: rankings)
LAST_SIMULATED_CHAPTER = 8


@cache
def deviations() -> dict[str, Any]:
    """``slidingmode/data/deviations.toml``, parsed once."""
    text = resources.files("slidingmode").joinpath("data/deviations.toml").read_text()
    return tomllib.loads(text)


def chapter(experiment: str) -> int:
    """The thesis chapter of an experiment id (``table_5_1`` -> 5)."""
    return int(experiment.split("_")[1])


def _are(n: int) -> str:
    return "is" if n == 1 else "are"


def _where(row: Row) -> str:
    return ", ".join(f"{k}={v:g}" if isinstance(v, float) else f"{k}={v}"
                     for k, v in row.where.items())


def describe(experiment: str, row: Row) -> str:
    """One compared value as the verdict lists it: where it is, ours against the thesis."""
    where = _where(row)
    against = (f"{row.ratio:.2f}x the thesis" if row.ratio is not None
               else f"{row.ours:.4g} against the thesis's {row.thesis}")
    return f"{experiment} {row.case} {row.metric}{f' ({where})' if where else ''}: {against}"


def explanation(experiment: str, row: Row) -> str | None:
    """The place in :data:`DOC` that explains this value's deviation, or None."""
    for entry in deviations()["explained"]:
        if (experiment in entry["experiments"]
                and row.case in entry.get("cases", [row.case])
                and row.metric in entry.get("metrics", [row.metric])
                and all(row.where.get(k) == v for k, v in entry.get("where", {}).items())):
            return str(entry["place"])
    return None


@dataclass(frozen=True)
class Ranking:
    """The law the thesis puts first on a metric (smallest value) and the one we do."""

    experiment: str
    where: str
    metric: str
    thesis_first: str
    ours_first: tuple[str, ...]

    @property
    def holds(self) -> bool:
        return self.thesis_first in self.ours_first

    def describe(self) -> str:
        verdict = ("holds" if self.holds
                   else f"does not hold (ours first: {', '.join(self.ours_first)})")
        return f"{self.thesis_first} first on {self.metric}: {verdict}"


def rankings(outcome: Outcome, metrics: Sequence[str]) -> list[Ranking]:
    """The thesis's first law on each of ``metrics``, per set-up, against ours."""
    groups: dict[tuple[str, str], dict[str, tuple[float, float]]] = {}
    for row in outcome.rows:
        thesis = thesis_number(row.thesis)
        if row.metric in metrics and thesis is not None and row.ours is not None:
            groups.setdefault((_where(row), row.metric), {})[row.case] = (thesis, row.ours)
    out = []
    for (where, metric), cases in groups.items():
        if len(cases) < 2:
            continue
        thesis_first = min(cases, key=lambda c: cases[c][0])
        best = min(ours for _, ours in cases.values())
        out.append(Ranking(outcome.id, where, metric, thesis_first,
                           tuple(c for c, (_, ours) in cases.items() if ours == best)))
    return out


@dataclass
class Verdict:
    """The numbers of the verdict: values compared, within 1.5x, off, and rankings."""

    compared: int
    within: int
    off: list[tuple[str, Row, str | None]]
    rankings: list[Ranking]

    @property
    def unexplained(self) -> list[tuple[str, Row, str | None]]:
        return [entry for entry in self.off if entry[2] is None]

    def lines(self) -> list[str]:
        """The verdict as printed, one statement a line."""
        out = []
        if self.compared:
            explained = len(self.off) - len(self.unexplained)
            head = (f"verdict, Chapters 1-{LAST_SIMULATED_CHAPTER}: {self.within} of "
                    f"{self.compared} values within 1.5x of the thesis")
            if not self.off:
                out.append(head)
            elif not self.unexplained:
                out.append(f"{head}; the other {len(self.off)} {_are(len(self.off))} explained "
                           f"in {DOC}, \"{SECTION}\":")
            else:
                out.append(f"{head}; of the other {len(self.off)}, {explained} {_are(explained)} "
                           f"explained in {DOC}, \"{SECTION}\", and {len(self.unexplained)} "
                           f"{_are(len(self.unexplained))} not:")
            places: dict[str, list[str]] = {}
            for experiment, row, place in self.off:
                if place is not None:
                    places.setdefault(place, []).append(describe(experiment, row))
            for place, rows in places.items():
                out.append(f"  \"{place}\"")
                out += [f"    {r}" for r in rows]
            if self.unexplained:
                out.append(f"  NOT explained in {DOC} ({len(self.unexplained)}):")
                out += [f"    {describe(e, r)}" for e, r, _ in self.unexplained]
        if self.rankings:
            out.append(f"verdict, Chapters {LAST_SIMULATED_CHAPTER + 1}-10 (simulated bench "
                       "experiments: the thesis's rankings, not its measured values): "
                       f"{sum(r.holds for r in self.rankings)} of {len(self.rankings)} hold")
            groups: dict[tuple[str, str], list[Ranking]] = {}
            for r in self.rankings:
                groups.setdefault((r.experiment, r.where), []).append(r)
            for (experiment, where), ranks in groups.items():
                label = f"{experiment} ({where})" if where else experiment
                out.append(f"  {label}: " + "; ".join(r.describe() for r in ranks))
        return out

    def as_dict(self) -> dict[str, Any]:
        return {"compared": self.compared, "within_1.5x": self.within,
                "off": [{"experiment": e, **r.as_dict(), "explained_in": p}
                        for e, r, p in self.off],
                "rankings": [{"experiment": r.experiment, "where": r.where,
                              "metric": r.metric, "thesis_first": r.thesis_first,
                              "ours_first": list(r.ours_first), "holds": r.holds}
                             for r in self.rankings]}


def verdict(outcomes: Sequence[Outcome]) -> Verdict:
    """The verdict on ``outcomes`` (any subset of the experiments)."""
    ranked: Mapping[str, Sequence[str]] = {r["experiment"]: r["metrics"]
                                           for r in deviations()["ranking"]}
    compared = within = 0
    off: list[tuple[str, Row, str | None]] = []
    ranks: list[Ranking] = []
    for outcome in outcomes:
        if chapter(outcome.id) > LAST_SIMULATED_CHAPTER:
            ranks += rankings(outcome, ranked.get(outcome.id, ()))
            continue
        for row in outcome.rows:
            if row.agrees is None:  # nothing to compare: a figure only, or no number
                continue
            compared += 1
            if row.agrees:
                within += 1
            else:
                off.append((outcome.id, row, explanation(outcome.id, row)))
    return Verdict(compared, within, off, ranks)
