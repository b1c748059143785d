"""Square waves (the reference of Table 7.5)."""

from __future__ import annotations

import math

from slidingmode.compiled import compiled
from slidingmode.numerics import sign
from slidingmode.params import Param, positive
from slidingmode.references.base import Reference
from slidingmode.registry import register


@compiled
def square_core(t, p, r):
    """r = A sign(sin(omega t + phi)); derivatives 0 between the jumps."""
    r[0] = p[0] * sign(math.sin(p[1] * t + p[2]))
    r[1] = 0.0
    r[2] = 0.0
    r[3] = 0.0


@register("reference", "square")
class Square(Reference):
    """Square wave r = A sign(sin(omega t + phi)), as the reference of Table 7.5.

    Parameters
    ----------
    amplitude : float
        ``A`` (-5 in Table 7.5).
    omega : float
        Pulsation in rad/s (0.2 pi in Table 7.5), > 0.
    phase : float
        ``phi`` in rad.
    """

    core = staticmethod(square_core)

    amplitude = Param("amplitude A (-5 in Table 7.5)")
    omega = Param("pulsation (0.2 pi in Table 7.5)", unit="rad/s", check=positive)
    phase = Param("phase phi", default=0.0, unit="rad")
