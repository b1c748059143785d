"""A long recording reduced for drawing: min/max envelopes in time, a phase-plane density.

A figure is a few thousand pixels wide, and Agg refuses a path of tens of
millions of vertices ("Exceeded cell block limit"). Over bins of consecutive
samples, the minimum and the maximum of a signal are what a line through every
sample would cover in each column of pixels, so :func:`envelope` keeps those;
:func:`density` counts the samples in the cells of a phase plane. Both read
the result block by block (:meth:`slidingmode.sim.result.SimResult.chunks`),
so a run streamed to disk is drawn in the memory of one block.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from slidingmode.sim.result import SimResult

#: time bins of an envelope: about two per pixel column of a figure
BINS = 2000


@dataclass
class Envelope:
    """Per bin of consecutive samples: its first time, each column's min and max.

    ``first`` holds each column's first sample (where a phase plane starts).
    """

    t: np.ndarray
    lo: dict[str, np.ndarray]
    hi: dict[str, np.ndarray]
    first: dict[str, float]

    def bounds(self, column: str) -> tuple[float, float]:
        """The smallest and largest value of ``column`` over the run."""
        return float(self.lo[column].min()), float(self.hi[column].max())


def envelope(result: SimResult, columns: Sequence[str], bins: int = BINS) -> Envelope:
    """The min/max envelope of ``columns`` (``"s.sigma"``, ...) over at most ``bins`` bins."""
    n = result.n_rows
    per_bin = -(-n // bins)
    n_bins = -(-n // per_bin)
    t = np.zeros(n_bins)
    lo = {c: np.full(n_bins, np.inf) for c in columns}
    hi = {c: np.full(n_bins, -np.inf) for c in columns}
    first: dict[str, float] = {}
    row = 0
    for chunk in result.chunks(["t", *columns]):
        m = chunk["t"].size
        if m == 0:
            continue
        # where each bin starts within this block (and the block's start, mid-bin or not)
        starts = np.flatnonzero((row + np.arange(m)) % per_bin == 0)
        cuts = starts if starts.size and starts[0] == 0 else np.r_[0, starts]
        index = (row + cuts) // per_bin
        t[(row + starts) // per_bin] = chunk["t"][starts]
        for c in columns:
            if row == 0:
                first[c] = float(chunk[c][0])
            lo[c][index] = np.minimum(lo[c][index], np.minimum.reduceat(chunk[c], cuts))
            hi[c][index] = np.maximum(hi[c][index], np.maximum.reduceat(chunk[c], cuts))
        row += m
    return Envelope(t, lo, hi, first)


def density(result: SimResult, x: str, y: str, x_range: tuple[float, float],
            y_range: tuple[float, float], bins: int = 256,
            ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Samples per cell of the ``(x, y)`` plane: ``(counts, x_edges, y_edges)``,
    ``counts[i, j]`` for ``x_edges[i] <= x < x_edges[i + 1]`` and the same in y."""
    x_edges = np.linspace(*_widened(x_range), bins + 1)
    y_edges = np.linspace(*_widened(y_range), bins + 1)
    counts = np.zeros((bins, bins))
    for chunk in result.chunks([x, y]):
        counts += np.histogram2d(chunk[x], chunk[y], bins=(x_edges, y_edges))[0]
    return counts, x_edges, y_edges


def _widened(span: tuple[float, float]) -> tuple[float, float]:
    """``span``, or a unit interval around it when it is a single value."""
    lo, hi = span
    return (lo - 0.5, hi + 0.5) if hi <= lo else (lo, hi)
