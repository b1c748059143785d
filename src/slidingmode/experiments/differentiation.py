"""Differentiating a sampled noisy signal: Figures 1.5-1.6 (HOSM (1.52) vs Euler) and
Figure 4.2 (twisting-like differentiator (4.37)-(4.39)).

The differentiators run open loop on ``f(t_k) = f0(t_k) + n_k``, sampled at Te,
with ``n_k`` uniform white noise of the stated amplitude (the package's reading of
"white noise with amplitude a": |n_k| <= a, see :class:`slidingmode.sim.noise.Noise`).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from functools import cache
from typing import Any, ClassVar

import matplotlib.pyplot as plt
import numpy as np

from slidingmode.experiments.base import Blocks, Experiment, Figures, Row, Study, thesis_value
from slidingmode.registry import register
from slidingmode.sim.noise import Noise

SEED = 0

#: Figures 1.5-1.6: f0 = 5 sin t, Te = 0.01 s, L = 5, statistics over [5, 10] s.
FIG_1_5 = {"Te": 0.01, "t_final": 10.0, "window": (5.0, 10.0), "L": 5.0, "noise": 1e-2}
#: Noise amplitudes run for Figure 1.5: the stated one, one consistent with the thesis's
#: Euler error, and none (see docs/reproduction.md).
FIG_1_5_NOISES = (1e-2, 1e-4, 0.0)


def sampled(f0: Callable[[np.ndarray], np.ndarray], Te: float, t_final: float,
            amplitude: float) -> tuple[np.ndarray, np.ndarray]:
    """Sample times and ``f0(t_k) + n_k``, ``n_k ~ U(-amplitude, amplitude)`` (seeded)."""
    t = np.arange(round(t_final / Te) + 1) * Te
    noise = Noise("uniform" if amplitude > 0 else "none", amplitude)
    return t, f0(t) + noise.draw(np.random.default_rng(SEED), t.size, 1)[:, 0]


def differentiate(estimator: Any, t: np.ndarray, f: np.ndarray) -> np.ndarray:
    """Feed the samples to ``estimator`` one by one; rows are its estimates z_k."""
    estimator.bind(("f",))
    estimator.reset(f[:1])
    return np.array([estimator.step(tk, [fk]) for tk, fk in zip(t, f, strict=True)])


def hosm_vs_euler(blocks: Blocks, amplitude: float) -> dict[str, Any] | None:
    """(1.52) with L = 5 and Euler differences on 5 sin t + noise of ``amplitude``."""
    Te = FIG_1_5["Te"]
    hosm = blocks.make("estimator", "levant", Te=Te, L=FIG_1_5["L"], order=2)
    euler = blocks.make("estimator", "euler", Te=Te, order=2)
    if hosm is None or euler is None:
        return None
    t, f = sampled(lambda s: 5.0 * np.sin(s), Te, FIG_1_5["t_final"], amplitude)
    return {"t": t, "f": f, "hosm": differentiate(hosm, t, f),
            "euler": differentiate(euler, t, f),
            "exact": np.stack([5.0 * np.sin(t), 5.0 * np.cos(t), -5.0 * np.sin(t)], axis=1)}


def error_std(run: dict[str, Any], method: str, order: int) -> float:
    """std of the estimation error of the ``order``-th derivative over [5, 10] s."""
    t = run["t"]
    mask = (t >= FIG_1_5["window"][0] - 1e-12) & (t <= FIG_1_5["window"][1] + 1e-12)
    return float(np.std(run[method][mask, order] - run["exact"][mask, order]))


@cache
def section_1_5(quick: bool = False) -> Study:
    """Both differentiators at each noise amplitude of FIG_1_5_NOISES."""
    blocks = Blocks()
    runs = {a: hosm_vs_euler(blocks, a) for a in FIG_1_5_NOISES}
    return blocks.study(runs=runs)


def derivative_figure(order: int, number: str) -> Callable[[Study], Any]:
    """Figure 1.5 (order 1) or 1.6 (order 2): f, then Euler and HOSM against the exact."""
    def draw(st: Study) -> Any:
        run = st.data["runs"][FIG_1_5["noise"]]
        if run is None:
            return None
        fig, axes = plt.subplots(3, 1, figsize=(7, 7), sharex=True)
        axes[0].plot(run["t"], run["f"], lw=0.7, color="k")
        axes[0].set_ylabel("f(t)")
        for ax, method in zip(axes[1:], ("euler", "hosm"), strict=True):
            ax.plot(run["t"], run[method][:, order], lw=0.7, color="k", label=method)
            ax.plot(run["t"], run["exact"][:, order], ":", color="tab:red", label="exact")
            ax.set_ylabel(f"d^{order}f/dt^{order} ({method})")
            ax.legend(fontsize=8, loc="upper right")
            ax.grid(alpha=0.3)
        if order == 2:  # Euler's second difference of the noise hides the signal
            axes[1].set_ylim(-20, 20)
        axes[-1].set_xlabel("time (s)")
        fig.suptitle(f"Figure {number}: derivative {order} of 5 sin t + noise "
                     f"{FIG_1_5['noise']:g}, Te = {FIG_1_5['Te']:g} s")
        return fig
    return draw


def noise_rows(study: Study, order: int, metric: str,
               thesis: Callable[[str], float | None]) -> list[Row]:
    """Error std of the ``order``-th derivative, both methods, every noise amplitude run."""
    out = []
    for amplitude, run in study.data["runs"].items():
        for method in ("hosm", "euler"):
            out.append(Row(method, metric, thesis(method),
                           None if run is None else error_std(run, method, order),
                           {"noise_amplitude": amplitude}))
    return out


@register("experiment", "fig_1_5")
class Figure15(Experiment):
    """Figure 1.5: first derivative of 5 sin t + noise by HOSM (1.52) and by Euler."""

    title = "Figure 1.5: HOSM differentiator (1.52) vs Euler, first derivative"
    drawings: ClassVar[Figures] = {"fig_1_5": derivative_figure(1, "1.5")}

    source = staticmethod(section_1_5)

    def rows(self, study: Study) -> list[Row]:
        metric = "std_error_first_derivative"
        return noise_rows(study, 1, metric, lambda m: thesis_value("fig_1_5", metric, m))


@register("experiment", "fig_1_6")
class Figure16(Experiment):
    """Figure 1.6: second derivative of 5 sin t + noise by HOSM (1.52) and by Euler."""

    title = "Figure 1.6: HOSM differentiator (1.52) vs Euler, second derivative"
    drawings: ClassVar[Figures] = {"fig_1_6": derivative_figure(2, "1.6")}

    source = staticmethod(section_1_5)

    def rows(self, study: Study) -> list[Row]:
        return noise_rows(study, 2, "std_error_derivative_2", lambda m: None)


#: Figure 4.2: F = 20 sin t + 5 cos 2t, noise 5e-3, Te = 1e-3 s, L = a_M = 40, K_m = 120,
#: gamma = 6; the error is measured after the differentiator has converged, on [5, 10] s.
FIG_4_2 = {"Te": 1e-3, "t_final": 10.0, "window": (5.0, 10.0), "noise": 5e-3}


@cache
def section_4_3(quick: bool = False) -> Study:
    """The twisting-like differentiator of Section 4.3.2."""
    blocks = Blocks()
    twld = blocks.make("estimator", "twisting-like", Te=FIG_4_2["Te"], L=40.0, K_m=120.0,
                       gamma=6.0)
    run = None
    if twld is not None:
        t, f = sampled(lambda s: 20.0 * np.sin(s) + 5.0 * np.cos(2.0 * s), FIG_4_2["Te"],
                       FIG_4_2["t_final"], FIG_4_2["noise"])
        run = {"t": t, "f": f, "z": differentiate(twld, t, f),
               "exact": np.stack([20.0 * np.sin(t) + 5.0 * np.cos(2.0 * t),
                                  20.0 * np.cos(t) - 10.0 * np.sin(2.0 * t)], axis=1)}
    return blocks.study(run=run)


def draw_4_2(st: Study) -> Any:
    run = st.data["run"]
    if run is None:
        return None
    fig, axes = plt.subplots(2, 1, figsize=(7, 5.5), sharex=True)
    for k, (ax, label) in enumerate(zip(axes, ("F, xi_1", "dF/dt, xi_2"), strict=True)):
        ax.plot(run["t"], run["z"][:, k], lw=0.7, color="k", label="TWLD")
        ax.plot(run["t"], run["exact"][:, k], ":", color="tab:red", label="exact")
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8, loc="upper right")
    axes[-1].set_xlabel("time (s)")
    fig.suptitle("Figure 4.2: twisting-like differentiator on 20 sin t + 5 cos 2t")
    return fig


@register("experiment", "fig_4_2")
class Figure42(Experiment):
    """Figure 4.2: the twisting-like differentiator (TWLD) on 20 sin t + 5 cos 2t."""

    title = "Figure 4.2: twisting-like differentiator, Te = 1e-3 s, noise 5e-3"
    drawings: ClassVar[Figures] = {"fig_4_2": draw_4_2}

    source = staticmethod(section_4_3)

    def rows(self, study: Study) -> list[Row]:
        """Error of xi_2 after convergence (Theorem 4.2: O(Te)); the thesis shows a figure."""
        run = study.data["run"]
        if run is None:
            return [Row("TWLD", m, None, None) for m in ("std_error_derivative_1",
                                                        "max_abs_error_derivative_1")]
        t = run["t"]
        mask = (t >= FIG_4_2["window"][0]) & (t <= FIG_4_2["window"][1])
        err = run["z"][mask, 1] - run["exact"][mask, 1]
        return [Row("TWLD", "std_error_derivative_1", None, float(np.std(err))),
                Row("TWLD", "max_abs_error_derivative_1", None,
                    float(np.max(np.abs(err))) if err.size else math.nan)]
