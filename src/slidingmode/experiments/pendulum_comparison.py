"""Section 5.2: TWC vs 2SMOFC vs TWLC on the variable-length pendulum (5.6),
Table 5.3 and Figures 5.5-5.8.

sigma = x1 - x_c, x_c = 0.5 sin(0.5t) + 0.5 cos(t), sigma(0) = -0.5; K_m = 100,
gamma = 5, a_M = 13.898, b_m = 0.950, b_M = 1.0541; Te = 1e-3 s (and 1e-4 s),
integration step 1e-5 s; x1 measured with white noise of amplitude 1e-5.
2SMOFC and TWLC read the noisy sigma; TWC reads sigma' from a first-order
Levant differentiator of x1.

Not stated by the thesis: the run lengths (10 s at Te = 1e-3, 40 s at 1e-4 so
that the ">30 s" of 2SMOFC is visible), the differentiator's L (we take 550, a
bound of |x1''| <= a_M + b_M gamma K_m = 541) and the convergence-time band
(as Table 5.1: twice the largest |sigma| of the final 5 s).
"""

from __future__ import annotations

from functools import cache
from typing import Any, ClassVar

import numpy as np

from slidingmode import metrics
from slidingmode.experiments import figures
from slidingmode.experiments.base import Blocks, Experiment, Figures, Row, Study, rows_from
from slidingmode.registry import register
from slidingmode.schemes.pendulum import INITIAL_STATE, pendulum_reference
from slidingmode.sim.noise import Noise
from slidingmode.sim.result import SimResult

DT = 1e-5
BOUNDS = {"a_M": 13.898, "b_m": 0.950, "b_M": 1.0541}
GAINS = {"K_m": 100.0, "gamma": 5.0}
LEVANT_L = 550.0
NOISE = Noise("uniform", [1e-5, 0.0])  # x1 only; x2 is not measured by the loop
#: sampling period -> (run length, run length when quick, recording decimation)
RUNS = {1e-3: (10.0, 10.0, 1), 1e-4: (40.0, 12.0, 10)}
CONTROLLERS: dict[str, tuple[str, dict[str, Any], bool]] = {
    "TWC": ("twisting", GAINS, True),
    "2SMOFC": ("2smofc", GAINS, False),
    "TWLC": ("twisting-like", {**GAINS, **BOUNDS}, False),
}


def pendulum_run(blocks: Blocks, case: str, Te: float, quick: bool) -> SimResult | None:
    """One law of Table 5.3 at sampling period ``Te``."""
    ctrl_id, params, differentiated = CONTROLLERS[case]
    t_full, t_quick, decimate = RUNS[Te]
    estimator = ("levant", {"Te": Te, "L": LEVANT_L, "order": 1}) if differentiated else None
    return blocks.simulate(("pendulum", {}), (ctrl_id, params), estimator, Te=Te, dt=DT,
                           t_final=t_quick if quick else t_full, x0=INITIAL_STATE,
                           scheme=blocks.make("scheme", "pendulum"),
                           reference=pendulum_reference(), noise=NOISE, seed=0,
                           decimate=decimate)


def pendulum_metrics(result: SimResult) -> dict[str, float]:
    """Statistics of the last 5 s and the convergence time of sigma = x1 - x_c."""
    sigma = result.x[:, 0] - result.r[:, 0]
    sigma_dot = result.x[:, 1] - result.r[:, 1]
    mask = metrics.window_mask(result.t, (result.t_end - 5.0, result.t_end))
    band = 2.0 * float(np.max(np.abs(sigma[mask])))
    return {"mean_abs_sigma": float(np.mean(np.abs(sigma[mask]))),
            "std_sigma": float(np.std(sigma[mask])),
            "mean_abs_sigma_dot": float(np.mean(np.abs(sigma_dot[mask]))),
            "mean_abs_u": float(np.mean(np.abs(result.u[mask, 0]))),
            "convergence_time": metrics.convergence_time(result.t, sigma, band)}


@cache
def section_5_2(quick: bool = False) -> Study:
    """The three laws at Te = 1e-3 s and 1e-4 s."""
    blocks = Blocks()
    runs = {(case, Te): pendulum_run(blocks, case, Te, quick)
            for Te in RUNS for case in CONTROLLERS}
    values = {key: None if run is None else pendulum_metrics(run) for key, run in runs.items()}
    return blocks.study(runs=runs, values=values)


def sliding_error(result: SimResult) -> np.ndarray:
    """sigma = x1 - x_c from the true state (the plotted sliding variable)."""
    return result.x[:, 0] - result.r[:, 0]


def _law_figure(case: str, number: str) -> Any:
    panels = [("x1, x_c", figures.signal("x", "x1")), ("x2", figures.signal("x", "x2")),
              ("sigma", sliding_error), ("u", figures.signal("u", "u"))]
    return lambda st: figures.stacked({case: st.data["runs"][case, 1e-3]}, panels,
                                      f"Figure {number}: {case} on the pendulum (5.8), "
                                      "Te = 1e-3 s", reference=figures.signal("r", "r"))


@register("experiment", "table_5_3")
class Table53(Experiment):
    """Table 5.3 and Figures 5.5-5.8: TWC vs 2SMOFC vs TWLC on the pendulum (5.6)."""

    title = "Table 5.3: TWC vs 2SMOFC vs TWLC on the variable-length pendulum (5.6)"
    drawings: ClassVar[Figures] = {
        "fig_5_5": _law_figure("TWC", "5.5"), "fig_5_6": _law_figure("2SMOFC", "5.6"),
        "fig_5_7": _law_figure("TWLC", "5.7"),
        "fig_5_8": lambda st: figures.stacked(
            {case: st.data["runs"][case, 1e-4] for case in CONTROLLERS},
            [("sigma", sliding_error)], "Figure 5.8: sigma, Te = 1e-4 s", separate=True)}

    source = staticmethod(section_5_2)

    def rows(self, study: Study) -> list[Row]:
        vals = study.data["values"]
        out = rows_from("table_5_3", {case: vals[case, 1e-3] for case in CONTROLLERS},
                        ("mean_abs_sigma", "std_sigma", "mean_abs_sigma_dot", "mean_abs_u",
                         "convergence_time"))
        fine = {case: None if vals[case, 1e-4] is None else
                {"mean_abs_sigma_Te_1e-4": vals[case, 1e-4]["mean_abs_sigma"],
                 "convergence_time_Te_1e-4": vals[case, 1e-4]["convergence_time"]}
                for case in CONTROLLERS}
        return out + rows_from("table_5_3", fine, ("mean_abs_sigma_Te_1e-4",
                                                   "convergence_time_Te_1e-4"))
