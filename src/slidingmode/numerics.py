"""Scalar helpers shared by the compiled cores.

Cores use these and :mod:`math` (not numpy ufuncs) on scalars, so that the
compiled path and the pure-Python path (``.py_func``) compute the same bits.
"""

from __future__ import annotations

import math

from slidingmode.compiled import compiled


@compiled
def sign(x: float) -> float:
    """sign(x) with sign(0) = 0, as in the thesis."""
    if x > 0.0:
        return 1.0
    if x < 0.0:
        return -1.0
    return 0.0


@compiled
def spow(x: float, p: float) -> float:
    """Signed power ``|x|^p sign(x)`` (written ``⌈x⌋^p`` in the HOSM literature).

    ``p = 1/2`` goes through ``math.sqrt``: compiled, LLVM rewrites ``pow(a, 0.5)``
    with a constant exponent as ``sqrt(a)``, which can differ from C's ``pow`` in
    the last bit; taking the square root on both paths keeps them bit-identical.
    """
    a = abs(x)
    m = math.sqrt(a) if p == 0.5 else a**p
    if x > 0.0:
        return m
    if x < 0.0:
        return -m
    return 0.0


@compiled
def sat(x: float, delta: float) -> float:
    """Saturation (1.26): sign(x) if |x| > delta, x/delta otherwise."""
    if x > delta:
        return 1.0
    if x < -delta:
        return -1.0
    return x / delta


@compiled
def switching(kind: int, x: float, delta: float) -> float:
    """Switching function of first-order SMC: 0 sign, 1 sat (1.26), 2 atan (1.27), 3 tanh (1.28)."""
    if kind == 0:
        return sign(x)
    if kind == 1:
        return sat(x, delta)
    if kind == 2:
        return 2.0 / math.pi * math.atan(x / delta)
    return math.tanh(x / delta)
