"""Gains of Levant's differentiator: the published sets and the two forms.

Recursive form (1.50), for order ``n``, ``v_{-1} = f``::

    z_i' = v_i = -lambda_{n-i} L^(1/(n-i+1)) |z_i - v_{i-1}|^((n-i)/(n-i+1)) sign(.) + z_{i+1}
    z_n' = -lambda_0 L sign(z_n - v_{n-1})

Non-recursive form (1.51), with ``e = z_0 - f``::

    z_i' = -kappa_i L^((i+1)/(n+1)) |e|^((n-i)/(n+1)) sign(e) + z_{i+1}
    z_n' = -kappa_n L sign(e)

The thesis writes ``kappa_i`` as ``lambda_{k-i}`` in (1.51); here the
non-recursive coefficients are indexed by the equation they multiply, and the
recursive ones ``lambda_j`` as in (1.50) and the literature (``lambda_0`` in the
last equation). Substituting ``v_{i-1}`` gives, exactly,

    kappa_0 = lambda_n,   kappa_i = lambda_{n-i} kappa_{i-1}^((n-i)/(n-i+1)).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from slidingmode import validation
from slidingmode.errors import ParameterError

# Recursive lambda_0, lambda_1, ... (lambda_0 in the last equation).
GAIN_SETS: dict[str, tuple[float, ...]] = {
    # Levant (2003), valid for n <= 5; Remark 1.5.1 quotes its first five.
    "levant2003": (1.1, 1.5, 2.0, 3.0, 5.0, 8.0),
    # Levant's later set, valid for every n <= 12 (the same sequence for all orders).
    "levant2018": (1.1, 1.5, 2.0, 3.0, 5.0, 7.0, 10.0, 12.0, 14.0, 17.0, 20.0, 26.0, 32.0),
}
DEFAULT_GAIN_SET = "levant2018"


def recursive_to_nonrecursive(lambdas: Sequence[float]) -> np.ndarray:
    """``kappa_0..kappa_n`` of (1.51) from the recursive ``lambda_0..lambda_n`` of (1.50).

    Parameters
    ----------
    lambdas : sequence of float
        ``n + 1`` positive recursive gains, ``lambda_0`` first.

    Returns
    -------
    numpy.ndarray
        ``kappa_i``, the coefficient of equation ``i`` of the non-recursive form.
    """
    lam = _positive_gains("lambdas", lambdas)
    n = lam.size - 1
    kappa = np.empty(n + 1)
    kappa[0] = lam[n]
    for i in range(1, n + 1):
        kappa[i] = lam[n - i] * kappa[i - 1] ** ((n - i) / (n - i + 1))
    return kappa


def nonrecursive_to_recursive(kappas: Sequence[float]) -> np.ndarray:
    """The recursive ``lambda_0..lambda_n`` of (1.50) from ``kappa_0..kappa_n`` of (1.51).

    The inverse of :func:`recursive_to_nonrecursive`.
    """
    kap = _positive_gains("kappas", kappas)
    n = kap.size - 1
    lam = np.empty(n + 1)
    lam[n] = kap[0]
    for i in range(1, n + 1):
        lam[n - i] = kap[i] / kap[i - 1] ** ((n - i) / (n - i + 1))
    return lam


def recursive_gains(order: int, gains: str | Sequence[float] = DEFAULT_GAIN_SET) -> np.ndarray:
    """The recursive ``lambda_0..lambda_order`` for a differentiator of order ``order``.

    Parameters
    ----------
    order : int
        Differentiator order ``n >= 1``.
    gains : str or sequence of float
        A name of :data:`GAIN_SETS`, whose first ``n + 1`` values are taken, or
        ``n + 1`` recursive gains given explicitly.
    """
    order = validation.integer("order", order, minimum=1)
    if isinstance(gains, str):
        name = validation.choice("gains", gains, tuple(GAIN_SETS))
        values = GAIN_SETS[name]
        if order + 1 > len(values):
            raise ParameterError(
                f"order={order} must be <= {len(values) - 1} for gains={name!r}; give "
                f"gains='levant2018' (order <= 12) or {order + 1} recursive gains")
        return np.array(values[: order + 1])
    lam = _positive_gains("gains", gains)
    if lam.size != order + 1:
        raise ParameterError(
            f"gains has {lam.size} values; order={order} needs {order + 1} "
            "(lambda_0 ... lambda_n of (1.50))")
    return lam


def _positive_gains(name: str, values: Sequence[float]) -> np.ndarray:
    try:
        arr = np.atleast_1d(np.asarray(values, dtype=np.float64))
    except (TypeError, ValueError):  # a mapping, a ragged list, text
        raise ParameterError(f"{name}={values!r} must be a list of gains or the name of a "
                             f"published set ({', '.join(map(repr, GAIN_SETS))})") from None
    if arr.ndim != 1 or arr.size < 2:
        raise ParameterError(f"{name}={list(np.ravel(arr))!r} must hold at least 2 gains")
    for i, v in enumerate(arr):
        validation.positive(f"{name}[{i}]", v)
    return arr
