"""The reference an export is checked against: the compiled Python cores on the same inputs.

:func:`replay` steps the numba cores of a plan from Python in the order of
:mod:`slidingmode.export.plan` over the episodes the C driver replays;
:func:`mismatches` compares the two bit for bit (a NaN equals any NaN: the C
standard leaves which NaN an operation returns open). :func:`random_measurements`
draws inputs that reach the corners of a core: zeros, repeated values, sign
changes at every scale. :func:`against_simulation` replays a run's recorded
measurements through the C and compares with the run's own records.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import numpy as np

from slidingmode.export import toolchain
from slidingmode.export.c_module import CSources
from slidingmode.export.harness import OUTPUT_SIGNALS, Episode, episode
from slidingmode.export.plan import DigitalPlan
from slidingmode.sim.result import SimResult


def replay(plans: list[DigitalPlan], episodes: list[Episode]) -> list[dict[str, np.ndarray]]:
    """The outputs of each plan's :class:`~slidingmode.digital.DigitalController` (the
    compiled cores, called from Python) on its episode, laid out as the C driver's."""
    out = []
    for plan, ep in zip(plans, episodes, strict=True):
        digital = plan.digital
        digital.reset()
        n = ep.t.size
        rec = {s: np.empty((n, plan.size(s))) for s in OUTPUT_SIGNALS}
        signals = digital.signals()
        for k in range(n):
            digital.step(ep.t[k], ep.y[k])
            for s in OUTPUT_SIGNALS:
                rec[s][k] = signals[s]
        out.append(rec)
    return out


def mismatches(got: list[dict[str, np.ndarray]], want: list[dict[str, np.ndarray]],
               limit: int = 5) -> list[str]:
    """The first differing entries (at most ``limit``), each as one line with both
    values and their bits; empty when equal bit for bit."""
    lines: list[str] = []
    for e, (g_ep, w_ep) in enumerate(zip(got, want, strict=True)):
        for key in w_ep:
            g = np.asarray(g_ep[key], dtype=np.float64)
            w = np.asarray(w_ep[key], dtype=np.float64)
            if g.shape != w.shape:
                lines.append(f"episode {e} {key}: shape {g.shape} against {w.shape}")
                continue
            same = (g.view(np.int64) == w.view(np.int64)) | (np.isnan(g) & np.isnan(w))
            for index in np.argwhere(~same)[: max(0, limit - len(lines))]:
                i = tuple(int(v) for v in index)
                a, b = float(g[i]), float(w[i])
                lines.append(f"episode {e} {key}{list(i)}: C {a!r} ({a.hex()}), "
                             f"Python {b!r} ({b.hex()})")
            if len(lines) >= limit:
                return lines
    return lines


def random_measurements(rng: np.random.Generator, n: int, centre: Sequence[float],
                        scale: Sequence[float], nan_rate: float = 0.0) -> np.ndarray:
    """``n`` rows of measurements around ``centre``: at each sample each channel is a
    Gaussian draw at a log-uniform scale (1e-6 to 10 times ``scale``), held from the
    previous sample (a run of equal values), exactly ``centre``, or a slow sine wave
    (smooth stretches and sign changes at one scale), and with ``nan_rate`` a NaN (a
    sensor dropout)."""
    centre = np.asarray(centre, dtype=np.float64)
    scale = np.asarray(scale, dtype=np.float64)
    m = centre.size
    kind = rng.choice(4, size=(n, m), p=[0.4, 0.25, 0.05, 0.3])
    spread = scale * 10.0 ** rng.uniform(-6.0, 1.0, size=(n, m))
    noisy = centre + spread * rng.standard_normal((n, m))
    k = np.arange(n)[:, None]
    wave = centre + scale * np.sin(2 * np.pi * k / rng.uniform(20.0, 2000.0, size=m))
    y = np.where(kind == 0, noisy, np.where(kind == 2, centre, wave))
    # kind 1 holds the previous sample: each row takes the last row that is not held
    source = np.maximum.accumulate(np.where(kind == 1, 0, np.arange(n)[:, None]), axis=0)
    y = y[source, np.arange(m)]
    if nan_rate > 0.0:
        y[rng.random((n, m)) < nan_rate] = np.nan
    return y


def recorded(result: SimResult) -> dict[str, np.ndarray]:
    """A result's signals, laid out as the C driver's outputs."""
    out = {"w": result.w, "u": result.u, "s": result.s, "z": result.z, "r": result.r}
    if result.info:
        out["info"] = np.column_stack(list(result.info.values()))
    return out


def against_simulation(sources: CSources, plan: DigitalPlan, result: SimResult,
                       folder: Path) -> list[str]:
    """Build the C with the replay driver in ``folder``, feed it the measurements that
    ``result`` recorded, and list where its signals differ from the result's
    (:func:`mismatches`)."""
    exe = toolchain.build_driver(sources, folder)
    got, _ = toolchain.run_driver(exe, plan, [episode(plan, result.t, result.y)], folder)
    return mismatches(got, [recorded(result)])
