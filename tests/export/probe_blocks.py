"""A controller whose core exercises the translated subset, for the C export's tests.

``probe_core`` writes into ``info`` the results of the constructs where C and
numba could part: Python's ``//`` and ``%``, ``min``/``max`` with NaN, the
powers LLVM rewrites, every ``math`` function the translator maps to the C
library, negative indices, clamped slices, tuple results, loops with ``break``
and ``continue`` and a negative step, chained comparisons, boolean arithmetic
and truncation towards zero.
"""

from __future__ import annotations

import math

from slidingmode.compiled import compiled
from slidingmode.controllers.base import Controller
from slidingmode.params import Param, positive

HALF = 0.5  # a module constant: a literal for numba and for the translation


@compiled
def divmod_pair(a, b):
    """Python's float ``//`` and ``%``, as a tuple."""
    return a // b, a % b


@compiled
def count_down(n, st):
    """A loop with a negative step, ``continue`` and ``break``; writes st[2:]."""
    total = 0
    for i in range(n, -3, -2):
        if i == 3:
            continue
        total += i
        if total > 40:
            break
    k = 0
    while True:
        k += 1
        if k * k > total or k > 50:
            break
    view = st[2:1000]  # clamped to the array
    view[-1] = total
    return k


@compiled
def probe_core(t, s, p, st, info, u):
    """Every probe into info; u = a bounded combination so the loop could run."""
    a = s[0]
    b = s[1]
    q, r = divmod_pair(a, b)
    info[0] = q
    info[1] = r
    info[2] = max(a, b)
    info[3] = min(a, b)
    info[4] = max(b, a, 0.5)
    info[5] = abs(a) ** 0.5
    info[6] = a ** 2.0
    info[7] = a ** -1.0
    info[8] = 2.0 ** (a / 64.0)
    info[9] = abs(a) ** HALF
    info[10] = a ** 3 + a ** 4 - (abs(b) + 0.5) ** -2  # numba raises for 0.0 ** -2
    info[11] = abs(a) ** b
    info[12] = math.sqrt(abs(a)) + math.exp(b / 50.0) + math.log(abs(a) + 1e-300)
    info[13] = math.sin(a) + math.cos(b) + math.tan(a / 7.0)
    info[14] = math.atan(a) + math.tanh(b) + math.atan2(a, b)
    info[15] = math.asin(a / 1e3) + math.acos(b / 1e3) + math.hypot(a, b)
    info[16] = math.sinh(b / 50.0) + math.cosh(a / 50.0) + math.asinh(a)
    info[17] = math.acosh(abs(b) + 1.0) + math.atanh(a / 1e3) + math.expm1(b / 50.0)
    info[18] = math.log10(abs(a) + 1e-300) + math.log2(abs(b) + 1e-300) + math.log1p(abs(a))
    info[19] = math.erf(a) + math.erfc(b) + math.lgamma(abs(a) + 0.5)
    info[20] = math.copysign(1.5, b) + math.fabs(a) + math.exp2(b / 64.0)
    bounded = abs(a) < 1e15 and abs(b) < 1e15
    n = int(a) if bounded else 0  # truncation towards zero
    m = math.floor(a) if bounded else 0
    info[21] = n + 2 * m + (math.ceil(b) if bounded else 0) - (math.trunc(b) if bounded else 0)
    info[22] = (n // 3) * 1000 + n % 3 + (n // -4) * 10 + n % -4
    info[23] = 1.0 * math.isfinite(a) + 2.0 * math.isnan(b) + 4.0 * math.isinf(a)
    info[24] = math.radians(a) + math.degrees(b)
    info[25] = (True + (a > b)) * 1.5 - (not a < b)
    info[26] = 1.0 if 0.0 < a <= b < 10.0 else (-1.0 if a == b else 0.0)
    info[27] = s[-1] + s[-2] * 0.25
    st[0] += 1.0
    st[1] = st[0] % 7.0
    st[0] //= 1.0
    st[1] **= 2
    info[28] = count_down(abs(n) % 20 if bounded else 5, st)
    info[29] = st[st.size - 1] + st[1]
    info[30] = -a if a < 0 else +b
    u[0] = math.tanh(a) * p[0]


class Probe(Controller):
    """Runs :func:`probe_core`: the C export's semantic tests, not a control law."""

    needs = 2
    info_names = tuple(f"probe{i}" for i in range(31))
    core = staticmethod(probe_core)

    K = Param("output scale", default=1.0, check=positive)

    def pack(self) -> tuple[float]:
        return (self.K,)

    def initial_state(self) -> tuple[float, ...]:
        return (0.0,) * 6
