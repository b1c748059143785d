"""Academic double integrators of Chapters 1 and 5: (1.21) and (5.1)."""

from __future__ import annotations

import math
from typing import ClassVar

from slidingmode.compiled import compiled
from slidingmode.params import Param, Signal, positive
from slidingmode.plants.base import Plant
from slidingmode.registry import register


@compiled
def first_order_example_rhs(t, x, w, p, dx):
    """(1.21): x1' = x2, x2' = u + alpha sin(x1)."""
    dx[0] = x[1]
    dx[1] = w[0] + p[0] * math.sin(x[0])


@register("plant", "first-order-example")
class FirstOrderExample(Plant):
    """Double integrator with matched perturbation alpha sin(y), (1.21) (Laghrouche 2004).

    ``x1' = x2``, ``x2' = u + alpha sin(x1)``, ``y = x1``; all states measured.
    With ``sigma = x2 + c1 x1`` (1.22) it has relative degree 1.
    """

    state_names: ClassVar[tuple[str, ...]] = (Signal("x1", "output y of (1.21)"),
                                              Signal("x2", "derivative of x1"))
    rhs_core = staticmethod(first_order_example_rhs)

    alpha = Param("amplitude alpha of the matched perturbation", default=1.0)


@compiled
def perturbed_double_integrator_rhs(t, x, w, p, dx):
    """(5.1): z1' = z2, z2' = b u + A sin(omega t)."""
    dx[0] = x[1]
    dx[1] = p[2] * w[0] + p[0] * math.sin(p[1] * t)


@register("plant", "perturbed-double-integrator")
class PerturbedDoubleIntegrator(Plant):
    """Double integrator z1' = z2, z2' = b u + A sin(omega t), (5.1) with b = 1.

    Parameters
    ----------
    A : float
        Perturbation amplitude (5 in Section 5.1).
    omega : float
        Perturbation pulsation in rad/s (0.2 pi in Section 5.1).
    b : float
        Constant control gain, > 0 (1 in (5.1)).
    """

    state_names: ClassVar[tuple[str, ...]] = (Signal("z1", "sliding variable sigma of (5.1)"),
                                              Signal("z2", "its derivative sigma'"))
    rhs_core = staticmethod(perturbed_double_integrator_rhs)

    A = Param("perturbation amplitude (5 in Section 5.1)", default=5.0)
    omega = Param("perturbation pulsation (0.2 pi in Section 5.1)", default=0.2 * math.pi,
                  unit="rad/s")
    b = Param("constant control gain (1 in (5.1))", default=1.0, check=positive)
