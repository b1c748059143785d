"""The fixed-step integrators of the plant, one compiled step function each.

A step advances ``x`` in place by one step ``dt`` from ``t`` with the input
``w`` held: ``step(rhs, t, dt, x, w, p, work)``, where ``rhs(t, x, w, p, dx)``
is the plant's right-hand side and ``work`` a tuple of ``stages`` scratch
arrays of one value per state (the loop keeps them on its stack; their size
is a constant there, so the loops over states unroll).

The loop takes the step function as a global, like the blocks, and numba
inlines it into the loop (``inline="always"``): choosing it costs nothing per
step (a step compiled on its own and called slowed the bench's loop (c)), and
its specialisation to the plant is cached with the loop. Add an integrator by
writing its step and its :class:`Integrator` in :data:`INTEGRATORS`.
"""

from __future__ import annotations

from dataclasses import dataclass

from numba import njit
from numba.core.registry import CPUDispatcher

# inlined into the loop (no disk cache of its own: the loop's cache holds it);
# the loop's error model, so that a division by zero gives inf as in the blocks
step_function = njit(inline="always", error_model="numpy")


@step_function
def rk4_step(rhs, t, dt, x, w, p, work):
    """The classical fourth-order Runge-Kutta step."""
    k1, k2, k3, k4, xt = work
    n = k1.size
    rhs(t, x, w, p, k1)
    for i in range(n):
        xt[i] = x[i] + 0.5 * dt * k1[i]
    rhs(t + 0.5 * dt, xt, w, p, k2)
    for i in range(n):
        xt[i] = x[i] + 0.5 * dt * k2[i]
    rhs(t + 0.5 * dt, xt, w, p, k3)
    for i in range(n):
        xt[i] = x[i] + dt * k3[i]
    rhs(t + dt, xt, w, p, k4)
    for i in range(n):
        x[i] = x[i] + dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i])


@step_function
def euler_step(rhs, t, dt, x, w, p, work):
    """The explicit Euler step."""
    k1 = work[0]
    n = k1.size
    rhs(t, x, w, p, k1)
    for i in range(n):
        x[i] = x[i] + dt * k1[i]


@dataclass(frozen=True)
class Integrator:
    """A fixed-step integrator the loop can use.

    Attributes
    ----------
    name : str
        Its ``method=`` name in :func:`slidingmode.simulate`.
    order : int
        The order of its global error: halving ``dt`` divides the error by ``2**order``.
    stages : int
        Scratch arrays its step needs in ``work``.
    step : CPUDispatcher
        ``step(rhs, t, dt, x, w, p, work)``, compiled with :data:`step_function`.
    """

    name: str
    order: int
    stages: int
    step: CPUDispatcher


#: every integrator, by its ``method=`` name
INTEGRATORS: dict[str, Integrator] = {i.name: i for i in (
    Integrator("rk4", order=4, stages=5, step=rk4_step),
    Integrator("euler", order=1, stages=1, step=euler_step),
)}

