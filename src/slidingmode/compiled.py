"""``@compiled``: the one decorator of every compiled function of the loop's blocks.

It is numba's ``njit`` with three options, each measured on the bench loops
(numba 0.68, ``slidingmode bench``):

* ``cache=True``: compiled once, loaded from disk by later processes;
* reference counting off (``_nrt=False``): the blocks only read and write
  arrays that their caller owns, so counting references buys nothing, and with
  it on every call of a block that is not inlined pays an atomic increment and
  decrement per array argument: 62 ns per call of the twisting controller
  against 2 ns of arithmetic; loop (c) went from 225 to 112 ms;
* ``error_model="numpy"``: a float division by zero gives inf or nan (then the
  loop's divergence check stops the run with the state and time) instead of a
  test and a raised ZeroDivisionError at every division; loop (c), whose valve
  model divides often, went from 112 to 85 ms.

A function decorated with ``@compiled`` cannot allocate arrays (``np.empty``
and the like fail to compile): keep those on plain ``njit``. User-written
blocks work with plain ``@njit(cache=True)`` too; ``@compiled`` makes them
faster.

Numba's cache index does not record these options: after changing
:data:`OPTIONS`, delete the ``__pycache__`` folders of the package (or point
``NUMBA_CACHE_DIR`` at a new folder). The generated loop modules
(:mod:`slidingmode.codegen`) digest this file, so they are rebuilt by themselves.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any, TypeVar

from numba import njit

F = TypeVar("F", bound=Callable[..., Any])

#: numba options of :func:`compiled` (``_nrt`` is numba's switch of its runtime's
#: reference counting, a target option of ``njit``)
OPTIONS: dict[str, Any] = {"cache": True, "_nrt": False, "error_model": "numpy"}


def compiled(fn: F) -> F:
    """Compile ``fn`` with numba: cached on disk, no reference counting, numpy's
    error model (see the module's docstring)."""
    return njit(**OPTIONS)(fn)  # type: ignore[no-any-return]
