"""Performance metrics of a run: accuracy over a window, convergence time, effort.

The thesis reports mean(|.|), std(.) and rms(.) over a final window (Tables
5.1-10.4), convergence times, and the "energy" of each large-gain application
(5.5). These functions compute them from recorded samples.

:func:`summarize` reads a result block by block (:meth:`SimResult.chunks`),
so a run streamed to disk is summarized in the memory of one block; the
accumulators (:class:`SignalStats`, :class:`ConvergenceTracker`) give the
same bits as the one-array functions when there is one block, as for a result
held in memory, and agree to rounding otherwise.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

import numpy as np

if TYPE_CHECKING:
    from slidingmode.sim.result import SimResult


def window_mask(t: np.ndarray, window: Sequence[float]) -> np.ndarray:
    """Boolean mask of the samples with ``window[0] <= t <= window[1]``."""
    t0, t1 = float(window[0]), float(window[1])
    if not t1 >= t0:
        raise ValueError(f"window={list(window)!r} must have window[1] >= window[0]")
    mask = (t >= t0 - 1e-12) & (t <= t1 + 1e-12)
    if not mask.any():
        raise ValueError(f"window={list(window)!r} holds no sample (t spans "
                         f"[{t[0]:g}, {t[-1]:g}])")
    return mask


class SignalStats:
    """``mean_abs``, ``std``, ``rms``, ``max_abs`` and the total variation of a signal
    given in consecutive blocks (blocks combined as Chan et al. combine variances).

    With one block the numbers are those numpy computes over the array, bit for bit.
    """

    def __init__(self) -> None:
        self.n = 0
        self.mean = 0.0
        self.m2 = 0.0
        self.sum_abs = 0.0
        self.sum_sq = 0.0
        self.max_abs = 0.0
        self.variation = 0.0
        self.last: float | None = None

    def add(self, x: np.ndarray) -> None:
        """Take the next block of samples."""
        x = np.asarray(x, dtype=np.float64)
        n = x.size
        if n == 0:
            return
        mean = float(np.sum(x)) / n
        d = x - mean
        m2 = float(np.sum(d * d))
        a = np.abs(x)
        if self.n == 0:
            self.mean, self.m2 = mean, m2
            self.max_abs = float(np.max(a))
        else:
            total = self.n + n
            delta = mean - self.mean
            self.mean += delta * n / total
            self.m2 += m2 + delta * delta * self.n * n / total
            self.max_abs = max(self.max_abs, float(np.max(a)))
            self.variation += abs(float(x[0]) - self.last)  # type: ignore[operator]
        self.n += n
        self.sum_abs += float(np.sum(a))
        self.sum_sq += float(np.sum(x * x))
        self.variation += float(np.sum(np.abs(np.diff(x))))
        self.last = float(x[-1])

    def result(self) -> dict[str, float]:
        """``mean_abs``, ``std``, ``rms`` and ``max_abs`` (as :func:`signal_stats`)."""
        n = self.n
        return {"mean_abs": self.sum_abs / n, "std": math.sqrt(self.m2 / n),
                "rms": math.sqrt(self.sum_sq / n), "max_abs": self.max_abs}


def signal_stats(x: np.ndarray) -> dict[str, float]:
    """``mean_abs``, ``std``, ``rms`` and ``max_abs`` of a signal."""
    stats = SignalStats()
    stats.add(x)
    return stats.result()


class ConvergenceTracker:
    """The convergence time of a signal given in consecutive blocks (see
    :func:`convergence_time`)."""

    def __init__(self, band: float) -> None:
        self.band = band
        self.time: float | None = None  # the sample after the last one outside
        self.pending = False  # the last sample outside ended the previous block

    def add(self, t: np.ndarray, x: np.ndarray) -> None:
        """Take the next block of sample times and values."""
        if t.size == 0:
            return
        if self.time is None or self.pending:
            self.time, self.pending = float(t[0]), False
        outside = np.flatnonzero(np.abs(np.asarray(x)) > self.band)
        if outside.size:
            last = outside[-1]
            self.pending = last + 1 == t.size
            if not self.pending:
                self.time = float(t[last + 1])

    def result(self) -> float:
        return math.inf if self.pending or self.time is None else self.time


def convergence_time(t: np.ndarray, x: np.ndarray, band: float) -> float:
    """First time after which ``|x| <= band`` at every later sample (inf if never).

    Returns ``t[0]`` when the signal starts and stays in the band.
    """
    tracker = ConvergenceTracker(band)
    tracker.add(np.asarray(t), x)
    return tracker.result()


def total_variation(u: np.ndarray) -> float:
    """Chattering measure: sum of |u_{k+1} - u_k| over the samples."""
    stats = SignalStats()
    stats.add(u)
    return stats.variation


def large_gain_energy(t: np.ndarray, u: np.ndarray, large: np.ndarray,
                      Te: float) -> tuple[np.ndarray, np.ndarray]:
    """The "energy" ``E_i = integral of |u_H| dt`` of each large-gain application (5.5).

    Parameters
    ----------
    t, u : arrays
        Sample times and the (held) control ``u_k``.
    large : array
        1 at the samples in T_H (the large gain applied), 0 elsewhere.
    Te : float
        Sampling period: the held input lasts Te per sample.

    Returns
    -------
    starts, energies : arrays
        ``T_s^i``, the first sample of each run of large gain, and ``E_i``.
    """
    on = np.asarray(large) > 0.5
    edges = np.diff(np.concatenate(([0], on.astype(np.int8), [0])))
    first = np.flatnonzero(edges == 1)
    stop = np.flatnonzero(edges == -1)
    energies = np.array([np.sum(np.abs(u[a:b])) * Te for a, b in zip(first, stop, strict=True)])
    return np.asarray(t)[first], energies


def summarize(result: SimResult, window: Sequence[float] | None = None,
              band: float | None = None) -> dict[str, Any]:
    """Metrics of a run, as written to ``metrics.json``.

    Parameters
    ----------
    result : SimResult
        The run; read block by block (:meth:`SimResult.chunks`), so a run
        streamed to disk needs the memory of one block.
    window : (t0, t1), optional
        Window of the steady-state statistics; default the last 10 % of the run.
    band : float, optional
        Band of the convergence time of the first sliding variable; default twice
        its largest steady-state value, so the time is when sigma enters and stays
        in its steady chattering band.
    """
    first, last = result.time_span()
    if window is None:  # the last sample at least (0.9 t_end rounds past it in a short run)
        window = (min(first + 0.9 * (result.t_end - first), last), last)
    t0, t1 = float(window[0]), float(window[1])
    if not t1 >= t0:
        raise ValueError(f"window={list(window)!r} must have window[1] >= window[0]")
    names = [f"{g}.{n}" for g in ("s", "x", "u") for n in result.names[g]]
    names += [f"info.{n}" for n in result.info_names]
    sigma, u = f"s.{result.names['s'][0]}", f"u.{result.names['u'][0]}"
    stats = {name: SignalStats() for name in names}
    samples = 0
    for chunk in result.chunks(["t", *names]):
        mask = (chunk["t"] >= t0 - 1e-12) & (chunk["t"] <= t1 + 1e-12)
        samples += int(mask.sum())
        for name in names:
            stats[name].add(chunk[name][mask])
    if samples == 0:
        raise ValueError(f"window={list(window)!r} holds no sample (t spans "
                         f"[{first:g}, {last:g}])")
    steady = stats[sigma].max_abs
    band = 2.0 * steady if band is None else float(band)
    tracker = ConvergenceTracker(band)
    for chunk in result.chunks(["t", sigma]):
        tracker.add(chunk["t"], chunk[sigma])
    return {"window": [t0, t1], "samples": samples, "Te": result.Te, "dt": result.dt,
            "t_end": result.t_end, "signals": {n: stats[n].result() for n in names},
            "convergence": {"signal": sigma, "band": band, "time": tracker.result()},
            "chattering_total_variation_u": stats[u].variation}
