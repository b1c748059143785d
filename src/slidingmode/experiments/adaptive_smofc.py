"""Section 7.2.3: standard vs adaptive 2SMOFC, Tables 7.2-7.3 and Figures 7.1-7.2.

Plant (7.2) with a(t) = 6 sin(10t) + 0.5 sign(sin(10t)), b(t) = 1 + 0.1 sin(40t),
z(0) = (1, 0). Standard 2SMOFC: gamma = 10, K_m = 17; adaptive (7.9): gamma = 10,
K_m(0) = 100, Gamma = 100, beta = 3.1 (Table 7.1).

The thesis gives neither the duration, the integration step nor the window of
the statistics. We take 10 s (the length over which mean(K_m) = 17.14 is
consistent with a gain starting at 100 and falling at Gamma = 100 /s), an
integration step Te/10 as in Chapter 5, the statistics of Table 7.2 over the
whole run (its std(z1) = 0.171 for a run starting at z1 = 1 needs the transient)
and "steady state" for Table 7.3 as [5, 10] s.
"""

from __future__ import annotations

import math
from functools import cache
from typing import Any, ClassVar

import numpy as np

from slidingmode import metrics
from slidingmode.errors import SimulationDiverged
from slidingmode.experiments import figures
from slidingmode.experiments.base import Blocks, Experiment, Figures, Row, Study, thesis_value
from slidingmode.experiments.sign_changes import first_short_interval
from slidingmode.registry import register
from slidingmode.sim.result import SimResult

T_FINAL = 10.0
STEADY = (5.0, 10.0)
PLANT = ("uncertain-double-integrator", {})
STANDARD = ("2smofc", {"gamma": 10.0, "K_m": 17.0})
BETA = 3.1
BETAS = (1.1, 2.1, 3.1)
FIGURE_BETAS = (0.9, 1.1, 2.1, 3.1)
SAMPLING_PERIODS = (0.01, 0.001)


def adaptive(beta: float) -> tuple[str, dict[str, Any]]:
    """The adaptive 2SMOFC of Table 7.1 with detection threshold ``beta``."""
    return ("adaptive-2smofc", {"gamma": 10.0, "K_m0": 100.0, "Gamma": 100.0, "beta": beta})


def run(blocks: Blocks, controller: tuple[str, dict[str, Any]], Te: float) -> SimResult | None:
    """One run of Section 7.2.3 (bounded, so that beta < 1 stops when it diverges)."""
    try:
        return blocks.simulate(PLANT, controller, Te=Te, dt=Te / 10.0, t_final=T_FINAL,
                               x0=(1.0, 0.0), limits={"z1": 1e3, "z2": 1e4})
    except SimulationDiverged as exc:
        blocks.notes.append(f"{controller[0]} beta={controller[1].get('beta')} Te={Te}: {exc}")
        return exc.result


def gain(result: SimResult) -> np.ndarray:
    """K_m(t): the adapted gain, or the constant one of the standard law."""
    if "K_m" in result.info:
        return result.info["K_m"]
    return np.full(result.t.size, STANDARD[1]["K_m"])


def table_7_2_metrics(result: SimResult) -> dict[str, float]:
    """Convergence time (first T_s^(i+1) - T_s^i < 2 ceil(beta) Te) and whole-run stats."""
    z1, z2 = result.x[:, 0], result.x[:, 1]
    K = gain(result)
    return {"convergence_time": first_short_interval(
                result.t, z1, 2 * math.ceil(BETA) * result.Te),
            "mean_abs_z1": float(np.mean(np.abs(z1))), "std_z1": float(np.std(z1)),
            "mean_abs_z2": float(np.mean(np.abs(z2))), "std_z2": float(np.std(z2)),
            "mean_K_m": float(np.mean(K))}


@cache
def section_7_2(quick: bool = False) -> Study:
    """Table 7.2's two runs, Figure 7.2's beta sweep and Table 7.3's (Te, beta) grid."""
    blocks = Blocks()
    runs: dict[Any, SimResult | None] = {
        "standard": run(blocks, STANDARD, 0.01), "adaptive": run(blocks, adaptive(BETA), 0.01)}
    for Te in SAMPLING_PERIODS:
        for beta in FIGURE_BETAS if Te == 0.01 else BETAS:
            runs[Te, beta] = run(blocks, adaptive(beta), Te)
    return blocks.study(runs=runs)


def _table_7_2(st: Study) -> dict[str, SimResult | None]:
    return {"standard 2SMOFC": st.data["runs"]["standard"],
            "adaptive 2SMOFC": st.data["runs"]["adaptive"]}


@register("experiment", "table_7_2")
class Table72(Experiment):
    """Table 7.2 and Figure 7.1: standard vs adaptive 2SMOFC on (7.2)."""

    title = "Table 7.2: standard vs adaptive 2SMOFC, z2' = a(t) + b(t) u"
    drawings: ClassVar[Figures] = {
        "fig_7_1": lambda st: figures.stacked(
            _table_7_2(st), [("z1", figures.signal("x", "z1")), ("z2", figures.signal("x", "z2")),
                             ("u", figures.signal("u", "u")), ("K_m", gain)],
            "Figure 7.1: standard vs adaptive 2SMOFC", separate=True)}

    source = staticmethod(section_7_2)

    def rows(self, study: Study) -> list[Row]:
        out = []
        for case in ("standard", "adaptive"):
            result = study.data["runs"][case]
            values = None if result is None else table_7_2_metrics(result)
            for metric in ("convergence_time", "mean_abs_z1", "std_z1", "mean_abs_z2",
                           "std_z2", "mean_K_m"):
                out.append(Row(case, metric, thesis_value("table_7_2", case, metric),
                               None if values is None else values[metric]))
        return out


def steady_rms(result: SimResult | None) -> dict[str, float] | None:
    """rms(z1) and rms(K_m) over the steady window [5, 10] s (None if it diverged)."""
    if result is None or result.diverged:
        return None
    mask = metrics.window_mask(result.t, STEADY)
    return {"rms_z1": float(np.sqrt(np.mean(result.x[mask, 0] ** 2))),
            "rms_K_m": float(np.sqrt(np.mean(gain(result)[mask] ** 2)))}


@register("experiment", "table_7_3")
class Table73(Experiment):
    """Table 7.3: adaptive 2SMOFC, steady rms(z1) and rms(K_m) against Te and beta."""

    title = "Table 7.3: adaptive 2SMOFC, steady-state rms(z1), rms(K_m) vs Te and beta"

    source = staticmethod(section_7_2)

    def rows(self, study: Study) -> list[Row]:
        out = []
        for Te, case in ((0.01, "Te_0_01"), (0.001, "Te_0_001")):
            for i, beta in enumerate(BETAS):
                values = steady_rms(study.data["runs"][Te, beta])
                for metric in ("rms_z1", "rms_K_m"):
                    out.append(Row(case, metric, thesis_value("table_7_3", case, metric, i),
                                   None if values is None else values[metric],
                                   {"Te": Te, "beta": beta}))
        return out


@register("experiment", "fig_7_2")
class Figure72(Experiment):
    """Figure 7.2: adaptive 2SMOFC, z1 and K_m for beta = 0.9, 1.1, 2.1, 3.1 (Te = 0.01 s)."""

    title = "Figure 7.2: adaptive 2SMOFC for beta = 0.9, 1.1, 2.1, 3.1"
    drawings: ClassVar[Figures] = {
        "fig_7_2": lambda st: figures.stacked(
            {f"beta = {b}": st.data["runs"][0.01, b] for b in FIGURE_BETAS},
            [("z1", figures.signal("x", "z1")), ("K_m", gain)],
            "Figure 7.2: z1 and K_m against beta (beta = 0.9 diverges)")}

    source = staticmethod(section_7_2)

    def rows(self, study: Study) -> list[Row]:
        """Final K_m per beta: the thesis shows it rising without bound for beta = 0.9."""
        out = []
        for beta in FIGURE_BETAS:
            result = study.data["runs"][0.01, beta]
            out.append(Row(f"beta_{beta}", "final_K_m", None,
                           None if result is None else float(gain(result)[-1])))
        return out
