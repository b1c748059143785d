"""Backward-difference (Euler) differentiator of any order, as compared in Section 1.5.

    z_0(k) = f(k),   z_i(k) = (z_{i-1}(k) - z_{i-1}(k-1)) / Te,   i = 1..n

``z_i`` is the ``i``-th backward difference over ``Te^i``: exact on polynomials
of degree ``i`` for ``f^(i)``, delayed by ``i Te / 2`` otherwise, and it
amplifies a noise ``eps`` to ``~ 2^i eps / Te^i``.
"""

from __future__ import annotations

import math

from slidingmode.compiled import compiled
from slidingmode.differentiators.single_channel import Differentiator, copy_measurements
from slidingmode.registry import register

P_ORDER, P_TE = 1, 2


@compiled
def euler_core(t, y, p, st, z):
    """One sample of repeated backward differences; ``st`` holds the previous ``z_i``.

    A non-finite sample repeats the previous estimates (a sensor dropout).
    """
    channel = int(p[0])
    n = int(p[P_ORDER])
    Te = p[P_TE]
    f = y[channel]
    if math.isfinite(f):
        current = f
        for i in range(n + 1):
            previous = st[i]
            st[i] = current
            current = (current - previous) / Te
    for i in range(n + 1):
        z[i] = st[i]
    copy_measurements(y, z, n + 1)


@compiled
def euler_reset(y0, p, st):
    """A signal at rest before the first sample: ``z = (f(0), 0, ..., 0)``."""
    f0 = y0[int(p[0])]
    for i in range(st.size):
        st[i] = 0.0
    st[0] = f0 if math.isfinite(f0) else 0.0


@register("estimator", "euler")
class Euler(Differentiator):
    """Backward-difference differentiator of any order (Section 1.5, Figure 1.5).

    Parameters
    ----------
    Te : float
        Sampling period (s), > 0.
    order : int
        Number of derivatives ``n >= 1``; ``z_i`` is the ``i``-th backward difference.
    channel : int
        The measured channel that is differentiated (default 0).
    """

    core = staticmethod(euler_core)
    reset_core = staticmethod(euler_reset)

    def pack(self) -> tuple[float, ...]:
        return (self.channel, self.order, self.Te)

    def state_size(self) -> int:
        return self.order + 1
