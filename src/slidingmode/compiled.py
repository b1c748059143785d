"""``@compiled``: the one decorator of every compiled function of the loop's blocks.

It is numba's ``njit`` with the disk cache on and numba's reference counting
off. The blocks only read and write arrays that the caller owns, so counting
references to them buys nothing; with counting on, every call of a block that
is not inlined pays an atomic increment and decrement per array argument, which
cost the twisting controller 62 ns per call where its arithmetic costs 2 ns
(measured in isolation, numba 0.68). A function decorated with ``@compiled``
cannot allocate arrays (``np.empty`` and the like fail to compile): keep those
on plain ``njit``.

User-written blocks run with plain ``@njit(cache=True)`` too; ``@compiled``
only makes them faster.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any, TypeVar

from numba import njit

F = TypeVar("F", bound=Callable[..., Any])

#: numba options of :func:`compiled` (``_nrt`` is numba's switch for its runtime's
#: reference counting, a target option since numba 0.30)
OPTIONS: dict[str, Any] = {"cache": True, "_nrt": False}


def compiled(fn: F) -> F:
    """Compile ``fn`` with numba, cached on disk, without reference counting."""
    return njit(**OPTIONS)(fn)  # type: ignore[no-any-return]
