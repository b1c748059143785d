"""The same closed loop, integrated by scipy or python-control once per sample.

This is how the loop is usually written with those libraries: a Python loop over
the samples that calls the controller (our compiled blocks, called from Python)
and then an ODE solver over ``[t_k, t_k + Te]`` with the input held.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np

from slidingmode import SimResult

Integrate = Callable[[float, float, np.ndarray, np.ndarray], np.ndarray]
TOLERANCES = {"rtol": 1e-8, "atol": 1e-10}


def per_sample(kw: dict[str, Any], run: SimResult, integrate: Integrate) -> np.ndarray:
    """The samples of ``run`` again, with ``integrate(t0, t1, x, w) -> x``; the final state.

    ``run`` is :func:`slidingmode.simulate` of the loop ``kw``: it bound the
    blocks to each other (the scheme to the estimates, ...) and sized every signal.
    """
    plant, est, sch, ref, ctrl = (kw[slot] for slot in
                                  ("plant", "estimator", "scheme", "reference", "controller"))
    x = np.array(kw["x0"], dtype=np.float64)
    y, z, s, u, w, r = (np.zeros(getattr(run, g).shape[1]) for g in "yzsuwr")
    info = np.zeros(max(1, len(run.info)))
    ctrl.reset()
    sch.reset()
    est.reset(plant.measure(0.0, x))
    core = type(ctrl).core
    Te = kw["Te"]
    for k in range(run.t.size):
        t = k * Te
        plant.measure_core(t, x, plant.params, y)
        est.core(t, y, est.params, est.state, z)
        ref.core(t, ref.params, r)
        sch.sliding_core(t, z, r, sch.params, sch.state, s)
        core(t, s, ctrl.params, ctrl.state, info, u)
        sch.actuate_core(t, z, r, u, sch.params, sch.state, w)
        x = integrate(t, t + Te, x, w.copy())
        plant.project_core(t + Te, x, plant.params)
    return x


def scipy_integrator(kw: dict[str, Any]) -> Integrate:
    """``solve_ivp`` (RK45, rtol 1e-8, atol 1e-10) over one sample period."""
    from scipy.integrate import solve_ivp

    plant = kw["plant"]

    def integrate(t0: float, t1: float, x: np.ndarray, w: np.ndarray) -> np.ndarray:
        sol = solve_ivp(lambda t, xx: plant.rhs(t, xx, w), (t0, t1), x, **TOLERANCES)
        return sol.y[:, -1].copy()

    return integrate


def control_integrator(kw: dict[str, Any]) -> Integrate:
    """python-control ``input_output_response`` of an ``nlsys`` over one sample period."""
    import control

    plant = kw["plant"]
    system = control.nlsys(lambda t, x, u, params: plant.rhs(t, x, u), None,
                           inputs=plant.n_inputs, states=plant.n_states,
                           outputs=plant.n_states)

    def integrate(t0: float, t1: float, x: np.ndarray, w: np.ndarray) -> np.ndarray:
        resp = control.input_output_response(system, [t0, t1], np.tile(w[:, None], 2), x,
                                             solve_ivp_kwargs=TOLERANCES)
        return np.asarray(resp.states)[:, -1].copy()

    return integrate
