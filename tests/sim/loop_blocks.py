"""Blocks used only by the engine tests: inputs and plants with known solutions."""

from __future__ import annotations

from typing import ClassVar

from numba import njit

from slidingmode.compiled import compiled
from slidingmode.controllers.base import Controller
from slidingmode.params import Param
from slidingmode.plants.base import Plant


@njit(cache=True)
def constant_core(t, s, p, st, info, u):
    u[0] = p[0]


class ConstantInput(Controller):
    """u = c."""

    needs: ClassVar[int] = 1
    core = staticmethod(constant_core)

    c = Param("the constant input")

    def pack(self) -> tuple[float]:
        return (self.c,)


@njit(cache=True)
def sample_time_core(t, s, p, st, info, u):
    """u_k = t_k, and a counter of calls in the state."""
    st[0] += 1.0
    info[0] = st[0]
    u[0] = t


class SampleTimeInput(Controller):
    """u_k = t_k: a staircase that shows what the zero-order hold holds."""

    needs: ClassVar[int] = 1
    info_names: ClassVar[tuple[str, ...]] = ("calls",)
    core = staticmethod(sample_time_core)

    def initial_state(self) -> tuple[float]:
        return (0.0,)


@compiled
def reciprocal_core(t, s, p, st, info, u):
    """u = 1 / sigma: infinite at sigma = 0 (numpy's error model: no exception)."""
    u[0] = 1.0 / s[0]


class ReciprocalInput(Controller):
    """u = 1 / sigma, a block that divides by zero when sigma = 0."""

    needs: ClassVar[int] = 1
    core = staticmethod(reciprocal_core)


@njit(cache=True)
def blow_up_rhs(t, x, w, p, dx):
    """x' = x^2: x(t) = x0 / (1 - x0 t) escapes at t = 1/x0."""
    dx[0] = x[0] * x[0]


class BlowUp(Plant):
    """x' = x^2."""

    state_names: ClassVar[tuple[str, ...]] = ("x",)
    rhs_core = staticmethod(blow_up_rhs)


def plain_pdi_rhs(t, x, w, p, dx):
    """(5.1) written as plain Python (no numba): runs on the pure-Python path."""
    import math

    dx[0] = x[1]
    dx[1] = p[2] * w[0] + p[0] * math.sin(p[1] * t)


class PlainPythonDoubleIntegrator(Plant):
    """The perturbed double integrator (5.1) with a plain-Python right-hand side."""

    state_names: ClassVar[tuple[str, ...]] = ("z1", "z2")
    rhs_core = staticmethod(plain_pdi_rhs)

    A = Param("perturbation amplitude", default=5.0)
    omega = Param("perturbation pulsation", default=0.6283185307179586, unit="rad/s")

    def pack(self) -> tuple[float, float, float]:
        return (self.A, self.omega, 1.0)
