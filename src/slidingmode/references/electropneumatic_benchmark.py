"""The position reference (9.5) of the electropneumatic benchmark (Section 9.3)."""

from __future__ import annotations

import math

from slidingmode import validation
from slidingmode.compiled import compiled
from slidingmode.errors import ParameterError
from slidingmode.references.base import Reference
from slidingmode.registry import register


@compiled
def benchmark_reference_core(t, p, r):
    """(9.5): A cos(omega_1 t) up to t_1, 0 until t_2, A cos(omega_2 t) after.

    params: ``(A, omega_1, omega_2, t_1, t_2)``; derivatives exact between the jumps.
    """
    A = p[0]
    if t <= p[3]:
        omega = p[1]
    elif t < p[4]:
        r[0] = 0.0
        r[1] = 0.0
        r[2] = 0.0
        r[3] = 0.0
        return
    else:
        omega = p[2]
    c = math.cos(omega * t)
    s = math.sin(omega * t)
    r[0] = A * c
    r[1] = -A * omega * s
    r[2] = -A * omega * omega * c
    r[3] = A * omega * omega * omega * s


@register("reference", "electropneumatic-benchmark")
class ElectropneumaticBenchmark(Reference):
    """Position reference (9.5): 0.04 cos(0.2 pi t), then 0 on (20, 30) s, then 0.04 cos(0.4 pi t).

    Parameters
    ----------
    amplitude : float
        A in m (0.04).
    omega_1, omega_2 : float
        Pulsations of the slow and fast waves, rad/s (0.2 pi and 0.4 pi).
    t_1, t_2 : float
        End of the slow wave and start of the fast one, s (20 and 30).

    Notes
    -----
    (9.5) is printed with reversed inequalities ("0 >= t >= 20 s"); the
    reading ``0 <= t <= 20``, ``30 <= t <= 50`` is the only one that defines a
    signal, and it matches Figure 9.3. After 50 s the fast wave continues.
    """

    core = staticmethod(benchmark_reference_core)

    def __init__(self, *, amplitude: float = 0.04, omega_1: float = 0.2 * math.pi,
                 omega_2: float = 0.4 * math.pi, t_1: float = 20.0, t_2: float = 30.0) -> None:
        amplitude = validation.real("amplitude", amplitude)
        omega_1 = validation.positive("omega_1", omega_1)
        omega_2 = validation.positive("omega_2", omega_2)
        t_1 = validation.nonnegative("t_1", t_1)
        t_2 = validation.real("t_2", t_2)
        if t_2 < t_1:
            raise ParameterError(f"t_2={t_2!r} must be >= t_1={t_1!r}")
        super().__init__(params=(amplitude, omega_1, omega_2, t_1, t_2), amplitude=amplitude,
                         omega_1=omega_1, omega_2=omega_2, t_1=t_1, t_2=t_2)
