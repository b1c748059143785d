"""Sums of sine waves with an offset, derivatives exact."""

from __future__ import annotations

import math

from slidingmode.compiled import compiled
from slidingmode.errors import ParameterError
from slidingmode.params import Param, reals
from slidingmode.references.base import Reference
from slidingmode.registry import register


@compiled
def sines_core(t, p, r):
    """r = offset + sum_k A_k sin(omega_k t + phi_k), derivatives exact.

    params: ``(offset, A_1, omega_1, phi_1, A_2, ...)``.
    """
    r[0] = p[0]
    r[1] = 0.0
    r[2] = 0.0
    r[3] = 0.0
    for k in range((p.size - 1) // 3):
        a = p[1 + 3 * k]
        w = p[2 + 3 * k]
        arg = w * t + p[3 + 3 * k]
        sn = math.sin(arg)
        cs = math.cos(arg)
        r[0] += a * sn
        r[1] += a * w * cs
        r[2] -= a * w * w * sn
        r[3] -= a * w * w * w * cs


@register("reference", "sines")
class Sines(Reference):
    """Sum of sine waves with an offset: r = c + sum A_k sin(omega_k t + phi_k).

    Parameters
    ----------
    offset : float
        Constant part ``c``.
    amplitudes, omegas, phases : sequence of float
        ``A_k``, ``omega_k`` (rad/s) and ``phi_k`` (rad) of each wave; phases
        default to 0. The zero reference is ``Sines()``. The pendulum reference
        of Section 5.2.2, ``0.5 sin(0.5 t) + 0.5 cos(t)``, is
        ``Sines(amplitudes=[0.5, 0.5], omegas=[0.5, 1], phases=[0, pi/2])``.
    """

    core = staticmethod(sines_core)

    offset = Param("constant part c", default=0.0)
    amplitudes = Param("amplitude A_k of each wave", default=(), check=reals)
    omegas = Param("pulsation omega_k of each wave", default=(), unit="rad/s", check=reals)
    phases = Param("phase phi_k of each wave; None: all 0", default=None, unit="rad",
                   check=reals)

    def setup(self) -> None:
        phases = (0.0,) * len(self.amplitudes) if self.phases is None else self.phases
        if not len(self.amplitudes) == len(self.omegas) == len(phases):
            raise ParameterError(
                f"amplitudes, omegas and phases must have equal lengths, got "
                f"{len(self.amplitudes)}, {len(self.omegas)} and {len(phases)}")
        self.settle(phases=phases)

    def pack(self) -> list[float]:
        out = [self.offset]
        for a, w, ph in zip(self.amplitudes, self.omegas, self.phases, strict=True):
            out += [a, w, ph]
        return out
