"""Blocks as a user writes them, outside slidingmode: run files name them
``"tests.user_blocks:Duffing"`` and ``"tests.user_blocks:SaturatedPD"``."""

from __future__ import annotations

from slidingmode.compiled import compiled
from slidingmode.controllers.base import Controller
from slidingmode.params import Param, nonnegative, positive
from slidingmode.plants.base import Plant


@compiled
def duffing_rhs(t, x, w, p, dx):
    """q'' + delta q' + alpha q + beta q^3 = u."""
    dx[0] = x[1]
    dx[1] = -p[0] * x[0] - p[1] * x[0] * x[0] * x[0] - p[2] * x[1] + w[0]


class Duffing(Plant):
    """Duffing oscillator q'' + delta q' + alpha q + beta q^3 = u."""

    state_names = ("q", "v")
    rhs_core = staticmethod(duffing_rhs)
    alpha = Param("linear stiffness", default=1.0)
    beta = Param("cubic stiffness", default=1.0)
    delta = Param("damping", default=0.2, check=nonnegative)


@compiled
def saturated_pd_core(t, s, p, st, info, u):
    """u = sat(-(kp sigma + kd sigma'), U); p = (Te, kp, kd, U)."""
    v = -(p[1] * s[0] + p[2] * s[1])
    u[0] = max(-p[3], min(p[3], v))


class SaturatedPD(Controller):
    """Saturated PD law on (sigma, sigma')."""

    needs = 2
    core = staticmethod(saturated_pd_core)
    kp = Param("proportional gain", default=4.0, check=positive)
    kd = Param("derivative gain", default=2.0, check=positive)
    U = Param("saturation of |u|", default=10.0, check=positive)
