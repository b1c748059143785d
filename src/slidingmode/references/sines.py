"""Sums of sine waves with an offset, derivatives exact."""

from __future__ import annotations

import math
from collections.abc import Sequence

from slidingmode import validation
from slidingmode.compiled import compiled
from slidingmode.errors import ParameterError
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

    def __init__(self, *, offset: float = 0.0, amplitudes: Sequence[float] = (),
                 omegas: Sequence[float] = (), phases: Sequence[float] | None = None) -> None:
        amplitudes = [validation.real(f"amplitudes[{i}]", a) for i, a in enumerate(amplitudes)]
        omegas = [validation.real(f"omegas[{i}]", w) for i, w in enumerate(omegas)]
        phases = [0.0] * len(amplitudes) if phases is None else [
            validation.real(f"phases[{i}]", ph) for i, ph in enumerate(phases)]
        if not len(amplitudes) == len(omegas) == len(phases):
            raise ParameterError(
                f"amplitudes, omegas and phases must have equal lengths, got "
                f"{len(amplitudes)}, {len(omegas)} and {len(phases)}")
        params = [validation.real("offset", offset)]
        for a, w, ph in zip(amplitudes, omegas, phases, strict=True):
            params += [a, w, ph]
        super().__init__(params=params, offset=offset, amplitudes=amplitudes, omegas=omegas,
                         phases=phases)
