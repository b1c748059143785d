"""Physics of sampled sliding modes: the real sliding order seen by the engine.

A controller sampled at Te gives |sigma| = O(Te) for first-order SMC and
|z1| = O(Te^2), |z2| = O(Te) for twisting (Definition 1.3.2, (3.39)-(3.41)).
The slope of log(steady-state max|.|) against log(Te) measures the order.
"""

from __future__ import annotations

import numpy as np

from slidingmode import simulate
from slidingmode.controllers.first_order import FirstOrderSMC
from slidingmode.controllers.switching_gain import Twisting
from slidingmode.plants.double_integrators import FirstOrderExample, PerturbedDoubleIntegrator
from slidingmode.schemes.base import LinearScheme


def slope(xs, ys) -> float:
    return float(np.polyfit(np.log(xs), np.log(ys), 1)[0])


def steady_max(res, column, t0) -> float:
    return float(np.max(np.abs(column[res.t >= t0])))


def test_first_order_smc_gives_sigma_of_order_te() -> None:
    # (1.21) with sigma = x2 + x1 (1.22), u = -K sign(sigma), K = 3 > a_M/b_m near 0 (1.25)
    Tes = [0.02, 0.01, 0.005, 0.0025]
    amp = []
    for Te in Tes:
        res = simulate(FirstOrderExample(alpha=1.0), FirstOrderSMC(Te=Te, K=3.0), Te=Te,
                       dt=Te / 10, t_final=8.0, x0=[1.0, 0.0],
                       scheme=LinearScheme(C=[[1.0, 1.0]]))
        amp.append(steady_max(res, res.s[:, 0], 6.0))
    assert 0.8 <= slope(Tes, amp) <= 1.2
    assert amp[-1] < 3.0 * 2 * Tes[-1]  # |sigma| <= (K b + |a|) Te: one sample of drift


def test_twisting_gives_z1_of_order_te_squared_and_z2_of_order_te() -> None:
    # Table 5.2's set-up: (5.1), z0 = [10, 10], K_m = 15, gamma = 5, window [70, 80] s
    Tes = [0.01, 0.02, 0.04, 0.08]
    z1, z2 = [], []
    for Te in Tes:
        res = simulate(PerturbedDoubleIntegrator(), Twisting(Te=Te, K_m=15.0, gamma=5.0),
                       Te=Te, dt=Te / 10, t_final=80.0, x0=[10.0, 10.0])
        z1.append(steady_max(res, res.x[:, 0], 70.0))
        z2.append(steady_max(res, res.x[:, 1], 70.0))
    assert 1.7 <= slope(Tes, z1) <= 2.3
    assert 0.8 <= slope(Tes, z2) <= 1.2


def test_smooth_switching_functions_keep_sigma_in_their_boundary_layer() -> None:
    # With sat/atan/tanh the input is continuous near sigma = 0: pseudo-sliding with
    # |sigma| of the order of delta, smaller chattering of u than with sign.
    chatter = {}
    for function in ("sign", "sat", "atan", "tanh"):
        res = simulate(FirstOrderExample(alpha=1.0),
                       FirstOrderSMC(Te=0.01, K=3.0, function=function, delta=0.05),
                       Te=0.01, dt=0.001, t_final=8.0, x0=[1.0, 0.0],
                       scheme=LinearScheme(C=[[1.0, 1.0]]))
        late = res.t >= 6.0
        assert np.max(np.abs(res.s[late, 0])) < 0.05
        chatter[function] = np.sum(np.abs(np.diff(res.u[late, 0])))
    assert all(chatter[f] < 0.1 * chatter["sign"] for f in ("sat", "atan", "tanh"))
