"""Parameter checks with messages that name the parameter, its value and the rule.

Hard constraints raise :class:`~slidingmode.errors.ParameterError`; a theorem's
sufficient condition that is not met only warns with
:class:`~slidingmode.errors.TheoremConditionWarning`.
"""

from __future__ import annotations

import math
import warnings

from slidingmode.errors import ParameterError, TheoremConditionWarning


def shown(value: object) -> str:
    """``repr`` of a value as the user wrote it (numpy scalars shown as plain numbers)."""
    item = getattr(value, "item", None)
    return repr(item() if callable(item) and getattr(value, "ndim", 1) == 0 else value)


def _finite(name: str, value: float) -> float:
    # float(True) is 1.0: a boolean where a number belongs is a mistake, not a 1
    if isinstance(value, bool) or isinstance(value, str):
        raise ParameterError(f"{name}={shown(value)} must be a real number")
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise ParameterError(f"{name}={shown(value)} must be a real number") from None
    if not math.isfinite(v):
        raise ParameterError(f"{name}={shown(value)} must be finite")
    return v


def real(name: str, value: float) -> float:
    """Return ``value`` as a finite float, or raise naming ``name``."""
    return _finite(name, value)


def positive(name: str, value: float) -> float:
    """Return ``value`` if it is finite and > 0, else raise naming ``name``."""
    v = _finite(name, value)
    if v <= 0.0:
        raise ParameterError(f"{name}={shown(value)} must be > 0")
    return v


def nonnegative(name: str, value: float) -> float:
    """Return ``value`` if it is finite and >= 0, else raise naming ``name``."""
    v = _finite(name, value)
    if v < 0.0:
        raise ParameterError(f"{name}={shown(value)} must be >= 0")
    return v


def greater(name: str, value: float, bound: float, why: str = "") -> float:
    """Return ``value`` if it is finite and > ``bound``, else raise."""
    v = _finite(name, value)
    if not v > bound:
        suffix = f" ({why})" if why else ""
        raise ParameterError(f"{name}={shown(value)} must be > {bound:g}{suffix}")
    return v


def integer(name: str, value: object, minimum: int | None = None) -> int:
    """Return ``value`` as an int (rejecting 2.5, True, ...), at least ``minimum``."""
    # int() of nan or inf raises ValueError or OverflowError: refuse them first
    if (isinstance(value, bool) or not isinstance(value, int | float)
            or (isinstance(value, float) and not math.isfinite(value)) or int(value) != value):
        raise ParameterError(f"{name}={shown(value)} must be a whole number")
    v = int(value)
    if minimum is not None and v < minimum:
        raise ParameterError(f"{name}={shown(value)} must be >= {minimum}")
    return v


def choice(name: str, value: object, options: tuple[str, ...]) -> str:
    """Return ``value`` if it is one of ``options``, else raise listing them."""
    if value not in options:
        allowed = ", ".join(map(repr, options))
        raise ParameterError(f"{name}={shown(value)} must be one of {allowed}")
    return str(value)


def sufficient(condition: bool, message: str, stacklevel: int = 3) -> bool:
    """Warn with ``message`` when a theorem's sufficient ``condition`` fails.

    Returns the condition so that callers can record it.
    """
    if not condition:
        warnings.warn(message, TheoremConditionWarning, stacklevel=stacklevel)
    return bool(condition)
