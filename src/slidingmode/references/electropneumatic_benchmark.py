"""The position reference (9.5) of the electropneumatic benchmark (Section 9.3)."""

from __future__ import annotations

import math

from slidingmode.compiled import compiled
from slidingmode.errors import ParameterError
from slidingmode.params import Param, nonnegative, positive
from slidingmode.references.base import Reference
from slidingmode.registry import register


@compiled
def benchmark_reference_core(t, p, r):
    """(9.5): A cos(omega_1 t) up to t_1, 0 until t_2, A cos(omega_2 t) after.

    params: ``(A, omega_1, omega_2, t_1, t_2)``, the declaration order (Block.pack);
    derivatives exact between the jumps.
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

    amplitude = Param("amplitude A of (9.5)", default=0.04, unit="m")
    omega_1 = Param("pulsation of the slow wave of (9.5)", default=0.2 * math.pi,
                    unit="rad/s", check=positive)
    omega_2 = Param("pulsation of the fast wave of (9.5)", default=0.4 * math.pi,
                    unit="rad/s", check=positive)
    t_1 = Param("end of the slow wave (9.5)", default=20.0, unit="s", check=nonnegative)
    t_2 = Param("start of the fast wave (9.5), >= t_1", default=30.0, unit="s")

    def setup(self) -> None:
        if self.t_2 < self.t_1:
            raise ParameterError(f"t_2={self.t_2!r} must be >= t_1={self.t_1!r}")
