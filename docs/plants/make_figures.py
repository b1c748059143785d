"""Figures of the plant pages: the electropneumatic benchmark (as Figures 9.6-9.13), the
helicopter's turned 8 (as Figures 10.4-10.5) and the pendulum (as Figures 5.5-5.7).

Run ``python docs/plants/make_figures.py``; writes docs/plants/figures/*.png and prints
the numbers quoted on the pages.
"""

from __future__ import annotations

import warnings
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

import slidingmode as sm
from slidingmode.plants.helicopter import Helicopter3DOF
from slidingmode.plants.pendulum import Pendulum
from slidingmode.registry import get
from slidingmode.schemes import electropneumatic_benchmark as bench
from slidingmode.schemes import helicopter, pendulum

OUT = Path(__file__).parent / "figures"
PNEUMATIC = {"twisting": "9_6", "2smofc": "9_7", "twisting-like": "9_8",
             "adaptive-2smofc": "9_9", "adaptive-twisting-like": "9_10",
             "adaptive-3smc": "9_11", "quasi-continuous": "9_13"}


def save(fig, name: str) -> None:
    fig.tight_layout()
    fig.savefig(OUT / name, dpi=100)
    plt.close(fig)


def window_mean(t, values, t0, t1):
    return float(np.mean(np.abs(values[(t >= t0) & (t < t1)])))


def electropneumatic() -> None:
    """Position, error, command and p_P (or the adaptive gain), 50 s of (9.5) at 500 N."""
    for controller_id, figure in PNEUMATIC.items():
        res = sm.simulate(**bench.benchmark_loop(controller_id), t_final=50.0, decimate=10)
        t, y, y_ref = res.t, res.x[:, 3], res.r[:, 0]
        fig, ax = plt.subplots(4, 1, figsize=(7, 8), sharex=True)
        ax[0].plot(t, y_ref, "r:", t, y, "k-", lw=0.8)
        ax[0].set_ylabel("y (m)")
        ax[1].plot(t, y - y_ref, "k-", lw=0.6)
        ax[1].set_ylabel("y - y_ref (m)")
        ax[1].set_ylim(-0.02, 0.02)
        ax[2].plot(t, res.w[:, 0].clip(-10, 10), "k-", lw=0.4)
        ax[2].set_ylabel("w (V)")
        if "K_m" in res.info:
            ax[3].plot(t, res.info["K_m"], "k-", lw=0.8)
            ax[3].set_ylabel("K_m")
        else:
            ax[3].plot(t, res.x[:, 0] / 1e5, "k-", lw=0.8)
            ax[3].set_ylabel("p_P (bar)")
        ax[3].set_xlabel("t (s)")
        ax[0].set_title(f"{controller_id} on the electropneumatic benchmark (cf. Figure "
                        f"{figure.replace('_', '.')})")
        save(fig, f"electropneumatic_{controller_id}.png")
        e = y - y_ref
        print(f"{controller_id:24s} mean|e| [10,20] {window_mean(t, e, 10, 20):.2e} "
              f"[35,50] {window_mean(t, e, 35, 50):.2e} m; mean|w| "
              f"{window_mean(t, res.w[:, 0].clip(-10, 10), 0, 50):.2f} V")


def helicopter_figures() -> None:
    """Elevation, pitch, travel against their references, and the voltages, 200 s."""
    Te = 0.01
    for controller_id, figure in (("integral-twisting-like", "10.4"), ("super-twisting", "10.5")):
        scheme = helicopter.HelicopterScheme()
        res = sm.simulate(Helicopter3DOF(), helicopter.attitude_loops(controller_id, Te),
                          Te=Te, dt=Te / 2, t_final=200.0, x0=helicopter.REST_STATE,
                          scheme=scheme)
        t = res.t
        psi_d, eps_d = np.degrees(np.array([scheme.desired(ti) for ti in t]).T)
        x = np.degrees(res.x)
        fig, ax = plt.subplots(4, 1, figsize=(7, 8), sharex=True)
        for a, actual, desired, name in ((ax[0], x[:, 0], eps_d, "epsilon"),
                                         (ax[1], x[:, 2], np.degrees(res.s[:, 3]), "theta"),
                                         (ax[2], x[:, 4], psi_d, "psi")):
            a.plot(t, actual, "k-", t, desired, "r--", lw=0.8)
            a.set_ylabel(f"{name} (deg)")
        ax[3].plot(t, res.w[:, 0], "r-", t, res.w[:, 1], "b-", lw=0.6)
        ax[3].set_ylabel("V_f, V_b (V)")
        ax[3].set_xlabel("t (s)")
        ax[0].set_title(f"{controller_id}: turned 8 with a gust at 100-110 s (cf. Figure "
                        f"{figure})")
        save(fig, f"helicopter_{controller_id}.png")
        w = t >= 80.0
        errors = [x[w, 0] - eps_d[w], x[w, 2] - np.degrees(res.s[w, 3]), x[w, 4] - psi_d[w]]
        print(f"{controller_id:24s} mean|e| eps {np.mean(np.abs(errors[0])):.4f} theta "
              f"{np.mean(np.abs(errors[1])):.3f} psi {np.mean(np.abs(errors[2])):.4f} deg; "
              f"mean|V_f| {np.mean(np.abs(res.w[w, 0])):.2f} V")


def pendulum_figures() -> None:
    """sigma and u of TWC, 2SMOFC and TWLC on (5.6), 10 s, noise 1e-5 on x1."""
    Te = pendulum.TE
    fig, ax = plt.subplots(3, 2, figsize=(8, 7), sharex=True)
    laws = (("twisting", {"K_m": 100.0, "gamma": 5.0}),
            ("2smofc", {"K_m": 100.0, "gamma": 5.0}),
            ("twisting-like", {"K_m": 100.0, "gamma": 5.0, "a_M": 13.898, "b_m": 0.950,
                               "b_M": 1.0541}))
    for row, (controller_id, gains) in enumerate(laws):
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", sm.TheoremConditionWarning)
            ctrl = get("controller", controller_id)(Te=Te, **gains)
        estimator = get("differentiator", "levant")(Te=Te, L=500.0, order=1) if (
            controller_id == "twisting") else None
        res = sm.simulate(Pendulum(), ctrl, Te=Te, dt=pendulum.DT, t_final=10.0,
                          x0=pendulum.INITIAL_STATE, scheme=pendulum.PendulumScheme(),
                          reference=pendulum.pendulum_reference(), estimator=estimator,
                          noise=sm.Noise("uniform", [1e-5, 0.0]), seed=1)
        ax[row, 0].plot(res.t, res.sigma, "k-", lw=0.6)
        ax[row, 0].set_ylabel(f"{controller_id}\nsigma (rad)")
        ax[row, 1].plot(res.t, res.u[:, 0], "k-", lw=0.3)
        ax[row, 1].set_ylabel("u (N m)")
        last = res.t >= 5.0
        print(f"{controller_id:24s} mean|sigma| {np.mean(np.abs(res.sigma[last])):.3g} "
              f"mean|u| {np.mean(np.abs(res.u[last, 0])):.1f} (last 5 s)")
    ax[2, 0].set_xlabel("t (s)")
    ax[2, 1].set_xlabel("t (s)")
    save(fig, "pendulum.png")


def main() -> None:
    OUT.mkdir(parents=True, exist_ok=True)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", sm.TheoremConditionWarning)
        electropneumatic()
    helicopter_figures()
    pendulum_figures()


if __name__ == "__main__":
    main()
