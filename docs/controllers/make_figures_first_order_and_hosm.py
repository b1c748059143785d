"""Figures of the first-order, adaptive first-order, super-twisting and quasi-continuous pages.

Run ``python docs/controllers/make_figures_first_order_and_hosm.py``; writes
docs/controllers/figures/{first-order,adaptive-first-order,super-twisting,quasi-continuous}.png.
"""

from __future__ import annotations

from pathlib import Path

import matplotlib
import matplotlib.ticker

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

import slidingmode as sm
from slidingmode.registry import get
from slidingmode.schemes.base import LinearScheme

OUT = Path(__file__).parent / "figures"
TES = (0.02, 0.01, 0.005, 0.0025)
TES_FINE = tuple(0.02 * 2.0 ** (-k / 2) for k in range(7))  # as in test_quasi_continuous.py
SURFACE = LinearScheme(C=[[1.0, 1.0]])  # sigma = x2 + x1 (1.22)


def save(fig, name: str) -> None:
    fig.tight_layout()
    fig.savefig(OUT / name, dpi=110)
    plt.close(fig)


def steady_max(r: sm.SimResult, signal: np.ndarray, t0: float) -> float:
    return float(np.max(np.abs(signal[r.t >= t0])))


def order_panel(ax, tes, series: dict[str, list[float]], title: str) -> None:
    """log-log of steady-state amplitudes against Te, with the fitted slopes."""
    for label, amp in series.items():
        slope = np.polyfit(np.log(tes), np.log(amp), 1)[0]
        ax.loglog(tes, amp, "o-", label=f"{label}: slope {slope:.2f}")
    ax.set(xlabel="Te (s)", ylabel="steady-state max |.|", title=title)
    ax.set_xticks(TES, [f"{Te:g}" for Te in TES], minor=False)
    ax.xaxis.set_minor_locator(matplotlib.ticker.NullLocator())
    ax.legend(fontsize=7)


def first_order() -> None:
    """(1.21) from x0 = (1, 0): phase plane (Figure 1.1) and u for sign vs sat (1.26)."""
    plant = get("plant", "first-order-example")(alpha=1.0)
    fig, axes = plt.subplots(1, 2, figsize=(9, 3.4))
    for function in ("sign", "sat"):
        ctrl = get("controller", "first-order")(Te=0.01, K=3.0, function=function, delta=0.05)
        r = sm.simulate(plant, ctrl, Te=0.01, dt=0.001, t_final=6.0, x0=[1.0, 0.0],
                        scheme=SURFACE)
        axes[0].plot(r.x[:, 0], r.x[:, 1], lw=0.8, label=function)
        axes[1].plot(r.t, r.u[:, 0], lw=0.6, label=function)
    x1 = np.linspace(-0.1, 1.0, 2)
    axes[0].plot(x1, -x1, "r:", label="sigma = x2 + x1 = 0")
    axes[0].set(xlabel="x1", ylabel="x2", title="(1.21), K = 3, Te = 0.01")
    axes[0].legend(fontsize=7)
    axes[1].set(xlabel="t (s)", ylabel="u", xlim=(0, 3), title="sign chatters, sat does not")
    axes[1].legend(fontsize=7)
    save(fig, "first-order.png")


def adaptive_first_order() -> None:
    """(7.29)'s perturbation doubled at t = 10 s: the gain falls in sliding, then rises."""
    plant = get("plant", "uncertain-double-integrator")(scale_after=2.0, t_change=10.0)
    ctrl = get("controller", "adaptive-first-order")(Te=0.001, K0=20.0, Gamma=2000.0,
                                                     epsilon=0.05, mu=0.01)
    r = sm.simulate(plant, ctrl, Te=0.001, dt=0.001, t_final=20.0, x0=[1.0, 0.0],
                    scheme=SURFACE, method="euler")
    fig, axes = plt.subplots(2, 1, figsize=(7, 4.2), sharex=True)
    axes[0].plot(r.t, r.sigma, lw=0.5)
    axes[0].axhspan(-0.05, 0.05, color="tab:green", alpha=0.2, label="|sigma| < epsilon (1.48)")
    axes[0].set(ylabel="sigma", ylim=(-0.3, 0.3))
    axes[0].legend(fontsize=7, loc="upper right")
    axes[1].plot(r.t, r.info["K"], lw=0.7, label="K(t) (1.49)")
    a_M = np.where(r.t < 10.0, 6.5, 13.0)
    axes[1].plot(r.t, a_M / 0.9, "k--", lw=0.7, label="a_M / b_m")
    axes[1].set(xlabel="t (s)", ylabel="gain")
    axes[1].legend(fontsize=7)
    save(fig, "adaptive-first-order.png")


def super_twisting() -> None:
    """(5.1) with sigma = z2 + z1: orders 2 and 1, and the continuous input."""
    plant = get("plant", "perturbed-double-integrator")(A=2.0, omega=1.0)
    sigma, sigma_dot = [], []
    for Te in TES:
        ctrl = get("controller", "super-twisting")(Te=Te, lam=8.0, alpha=8.0)
        r = sm.simulate(plant, ctrl, Te=Te, dt=Te / 4, t_final=10.0, x0=[1.0, 0.0],
                        scheme=SURFACE)
        sigma.append(steady_max(r, r.sigma, 5.0))
        sigma_dot.append(steady_max(r, r.w[:, 0] + 2.0 * np.sin(r.t) + r.x[:, 1], 5.0))
    fig, axes = plt.subplots(1, 2, figsize=(9, 3.4))
    order_panel(axes[0], TES, {"|sigma|": sigma, "|sigma'|": sigma_dot}, "real 2-sliding")
    axes[1].plot(r.t, r.u[:, 0], lw=0.7, label="u")
    axes[1].plot(r.t, r.info["u1"], lw=0.7, label="u1")
    axes[1].set(xlabel="t (s)", ylabel="input", title=f"lambda = alpha = 8, Te = {TES[-1]}")
    axes[1].legend(fontsize=7)
    save(fig, "super-twisting.png")


def quasi_continuous() -> None:
    """Orders of sigma and its derivatives for r = 2 on (5.1) and r = 3 on (8.53)'s plant."""
    fig, axes = plt.subplots(1, 2, figsize=(9, 3.4))
    cases = ((2, get("plant", "perturbed-double-integrator")(A=2.0, omega=1.0), [1.0, 0.0]),
             (3, get("plant", "triple-integrator")(b0=2.0, b1=1.0, A=2.0, omega=1.0),
              [1.0, 0.0, 0.0]))
    names = ("|sigma|", "|sigma'|", "|sigma''|")
    for ax, (r_order, plant, x0) in zip(axes, cases, strict=True):
        amp: dict[str, list[float]] = {names[i]: [] for i in range(r_order)}
        for Te in TES_FINE:
            ctrl = get("controller", "quasi-continuous")(Te=Te, alpha=10.0, r=r_order)
            r = sm.simulate(plant, ctrl, Te=Te, dt=Te / 4, t_final=10.0, x0=x0)
            for i in range(r_order):
                amp[names[i]].append(steady_max(r, r.s[:, i], 5.0))
        order_panel(ax, TES_FINE, amp, f"r = {r_order}, alpha = 10")
    save(fig, "quasi-continuous.png")


if __name__ == "__main__":
    OUT.mkdir(exist_ok=True)
    for make in (first_order, adaptive_first_order, super_twisting, quasi_continuous):
        make()
