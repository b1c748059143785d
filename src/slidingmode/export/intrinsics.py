"""The functions of the language that a core may call, as the translator types them.

numba lowers each ``math`` function of :data:`FLOAT_FUNCTIONS` to a call of the C
library's function of the same name (through an LLVM intrinsic for ``sin``,
``cos``, ``exp``, ``log``, ``log10``, ``log2``, ``fabs``; as an external call for
the others), on float64 arguments (an integer argument is converted first).
``floor``, ``ceil`` and ``trunc`` return int64 in numba, as in Python 3.
``abs``, ``min`` and ``max`` are numba's builtins: ``max(a, b)`` is ``b if b > a
else a``, Python's order, so ``max(nan, 1.0)`` is nan and ``max(1.0, nan)`` is 1.0.
"""

from __future__ import annotations

import builtins
import math

#: math functions of one float64 returning float64, by their C name
FLOAT_FUNCTIONS: dict[object, str] = {
    getattr(math, name): name for name in (
        "sqrt", "exp", "exp2", "expm1", "log", "log10", "log2", "log1p", "sin", "cos",
        "tan", "asin", "acos", "atan", "sinh", "cosh", "tanh", "asinh", "acosh", "atanh",
        "fabs", "erf", "erfc", "lgamma")
}

#: math functions of two float64 returning float64
BINARY_FUNCTIONS: dict[object, str] = {math.atan2: "atan2", math.copysign: "copysign",
                                       math.hypot: "hypot"}

#: math functions returning int64: the C function, then a conversion to int64
TO_INT_FUNCTIONS: dict[object, str] = {math.floor: "floor", math.ceil: "ceil",
                                       math.trunc: "trunc"}

#: math predicates of one float64
PREDICATES: dict[object, str] = {math.isfinite: "isfinite", math.isnan: "isnan",
                                 math.isinf: "isinf"}

#: math functions numba computes as a multiplication by a constant
SCALINGS: dict[object, float] = {math.radians: math.pi / 180, math.degrees: 180 / math.pi}

#: the power functions, which follow the ``**`` operator in numba
POWERS = (math.pow, builtins.pow)

#: builtins with their own typing rule in the translator
BUILTINS = {builtins.abs: "abs", builtins.min: "min", builtins.max: "max",
            builtins.int: "int", builtins.float: "float", builtins.bool: "bool",
            builtins.len: "len", builtins.range: "range"}


def describe(obj: object) -> str:
    """``module.name`` of a callable, for messages."""
    module = getattr(obj, "__module__", None) or ""
    name = getattr(obj, "__qualname__", None) or getattr(obj, "__name__", None) or repr(obj)
    return f"{module}.{name}" if module and module != "builtins" else str(name)
