"""Performance metrics of a run: accuracy over a window, convergence time, effort.

The thesis reports mean(|.|), std(.) and rms(.) over a final window (Tables
5.1-10.4), convergence times, and the "energy" of each large-gain application
(5.5). These functions compute them from recorded samples.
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


def signal_stats(x: np.ndarray) -> dict[str, float]:
    """``mean_abs``, ``std``, ``rms`` and ``max_abs`` of a signal."""
    x = np.asarray(x, dtype=np.float64)
    return {"mean_abs": float(np.mean(np.abs(x))), "std": float(np.std(x)),
            "rms": float(np.sqrt(np.mean(x * x))), "max_abs": float(np.max(np.abs(x)))}


def convergence_time(t: np.ndarray, x: np.ndarray, band: float) -> float:
    """First time after which ``|x| <= band`` at every later sample (inf if never).

    Returns ``t[0]`` when the signal starts and stays in the band.
    """
    outside = np.flatnonzero(np.abs(np.asarray(x)) > band)
    if outside.size == 0:
        return float(t[0])
    last = outside[-1]
    return float(t[last + 1]) if last + 1 < len(t) else math.inf


def total_variation(u: np.ndarray) -> float:
    """Chattering measure: sum of |u_{k+1} - u_k| over the samples."""
    return float(np.sum(np.abs(np.diff(np.asarray(u, dtype=np.float64)))))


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
        The run.
    window : (t0, t1), optional
        Window of the steady-state statistics; default the last 10 % of the run.
    band : float, optional
        Band of the convergence time of the first sliding variable; default twice
        its largest steady-state value, so the time is when sigma enters and stays
        in its steady chattering band.
    """
    t = result.t
    if window is None:  # the last sample at least (0.9 t_end rounds past it in a short run)
        window = (min(t[0] + 0.9 * (result.t_end - t[0]), t[-1]), t[-1])
    mask = window_mask(t, window)
    out: dict[str, Any] = {"window": [float(window[0]), float(window[1])],
                           "samples": int(mask.sum()), "Te": result.Te, "dt": result.dt,
                           "t_end": result.t_end, "signals": {}}
    for group in ("s", "x", "u"):
        for j, name in enumerate(result.names[group]):
            out["signals"][f"{group}.{name}"] = signal_stats(getattr(result, group)[mask, j])
    for name, values in result.info.items():
        out["signals"][f"info.{name}"] = signal_stats(values[mask])
    sigma = result.s[:, 0]
    steady = float(np.max(np.abs(sigma[mask])))
    band = 2.0 * steady if band is None else float(band)
    out["convergence"] = {"signal": f"s.{result.names['s'][0]}", "band": band,
                          "time": convergence_time(t, sigma, band)}
    out["chattering_total_variation_u"] = total_variation(result.u[mask, 0])
    return out
