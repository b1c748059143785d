"""Checked calls of one core: every index it reads or writes, its outputs, its two versions.

A compiled core does not check its indices: a read past the end of an array
gives garbage and a write past it corrupts memory. :func:`checked_call` runs
the core's plain-Python version on :class:`Probe` arrays, which refuse any
index outside the array and any write to an input, and record which output
entries were written; then it runs the compiled version on plain copies of
the same inputs and compares the two bit for bit. Every failure is a
:class:`~slidingmode.errors.BlockError` whose first line names the block, the
core, the array and the index. :mod:`slidingmode.shakedown` and
:func:`slidingmode.check_block` are built on it.
"""

from __future__ import annotations

import functools
import inspect
import re
import traceback
import types
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numba.core.errors import NumbaError

from slidingmode.block import is_compiled, python_version
from slidingmode.errors import BlockError

#: roles of a core's array arguments
INPUT, PARAMS, STATE, OUTPUT = "input", "params", "state", "output"


@dataclass
class Arg:
    """One array argument of a core call.

    ``hint`` completes a message about it ("the controller declares needs = 1").
    """

    name: str
    role: str
    values: np.ndarray
    hint: str = ""


class Probe(np.ndarray):
    """A float64 array that checks every index used on it (the Python path only)."""

    where: str
    arg: Arg
    written: np.ndarray

    def _indices(self, key: Any, verb: str) -> range | None:
        size = self.shape[0]
        if isinstance(key, slice):
            return range(*key.indices(size))
        if isinstance(key, int | np.integer) and not isinstance(key, bool):
            i = int(key)
            if not 0 <= i < size:
                hint = f" ({self.arg.hint})" if self.arg.hint else ""
                entries = "entry" if size == 1 else "entries"
                raise BlockError(f"{self.where} {verb} {self.arg.name}[{i}]: {self.arg.name} "
                                 f"has {size} {entries}{hint}")
            return range(i, i + 1)
        return None  # numpy handles other keys (and raises for the wrong ones)

    def __getitem__(self, key: Any) -> Any:
        indices = self._indices(key, "reads")
        if isinstance(key, slice):
            # a slice is a view that keeps checking and marks the parent's entries
            assert indices is not None
            part = np.ndarray.__getitem__(self, key)
            part.where = self.where
            part.arg = Arg(f"{self.arg.name}[{indices.start}:{indices.stop}]", self.arg.role,
                           part.view(np.ndarray), self.arg.hint)
            part.written = self.written[key]
            return part
        return np.ndarray.__getitem__(self.view(np.ndarray), key)

    def __setitem__(self, key: Any, value: Any) -> None:
        indices = self._indices(key, "writes")
        if self.arg.role in (INPUT, PARAMS):
            first = indices[0] if indices else key
            raise BlockError(f"{self.where} writes {self.arg.name}[{first}], an input: a core "
                             "writes only its state and its outputs")
        np.ndarray.__setitem__(self.view(np.ndarray), key, value)
        if indices is not None:
            self.written[indices.start:indices.stop:indices.step] = True


def _probe(where: str, arg: Arg) -> Probe:
    probe = np.array(arg.values, dtype=np.float64).view(Probe)
    probe.where = where
    probe.arg = arg
    probe.written = np.zeros(probe.shape[0], dtype=bool)
    return probe


_ANSI = re.compile(r"\x1b\[[0-9;]*m")


def compile_message(where: str, fn: Callable[..., Any], exc: Exception) -> str:
    """One readable message for a numba compile error in ``fn``, at the user's file and line."""
    text = _ANSI.sub("", str(exc))
    try:
        file = inspect.getsourcefile(python_version(fn)) or ""
    except TypeError:
        file = ""
    base = re.escape(file.rsplit("/", 1)[-1]) if file else r"[^\s\"]+\.py"
    lines = [int(m) for m in re.findall(rf"{base}\"?,? (?:line )?\(?(\d+)\)?", text)]
    at = f" at {file}:{lines[-1]}" if lines else ""
    body = [ln.strip() for ln in text.splitlines() if ln.strip()]
    reason = next((ln for ln in body if not ln.startswith("Failed in")), body[0] if body else "")
    if "zeros" in text or "empty" in text or "returning of array" in text or "NRT" in text:
        reason = ("it allocates an array; a compiled core may not allocate (no np.zeros, "
                  "np.empty or array literals): keep work arrays in the block's state")
    return f"{where} does not compile{at}: {reason}"


@functools.cache
def pure_python(fn: Callable[..., Any]) -> Callable[..., Any]:
    """The plain-Python version of ``fn`` whose compiled callees are plain Python too.

    ``fn.py_func`` alone still calls compiled helpers (which neither check their
    indices nor mark what they write); this rebuilds it over a copy of its
    globals in which every compiled function it names is replaced, recursively.
    """
    py = python_version(fn)
    names = dict(py.__globals__)
    for name in py.__code__.co_names:
        if is_compiled(names.get(name)):
            names[name] = pure_python(names[name])
    return types.FunctionType(py.__code__, names, py.__name__, py.__defaults__, py.__closure__)


def raised_message(where: str, exc: Exception) -> str:
    """One line for an exception raised by a core's Python version, at its innermost line."""
    frame = traceback.extract_tb(exc.__traceback__)[-1]
    first = str(exc).strip().splitlines()[0] if str(exc).strip() else ""
    return f"{where} raises {type(exc).__name__} at {frame.filename}:{frame.lineno}: {first}"


def _same_bits(a: np.ndarray, b: np.ndarray) -> int:
    """Index of the first entry where ``a`` and ``b`` differ in their bits, or -1."""
    diff = np.flatnonzero(a.view(np.int64) != b.view(np.int64))
    return int(diff[0]) if diff.size else -1


def checked_call(where: str, fn: Callable[..., Any], t: float | None, args: Sequence[Arg],
                 *, compare: bool = True, probe: bool = True) -> dict[str, np.ndarray]:
    """Run the core ``fn`` on ``(t, *args)`` (no ``t`` when None), checked.

    The Python version runs on probes: a read or write outside an array, a write
    to an input, a returned value, an output entry left unwritten, or a NaN
    produced from finite inputs raises :class:`BlockError`. Then, if ``fn`` is
    compiled and ``compare`` is set, the compiled version runs on plain copies
    and must give the same bits in every state and output.

    Without ``probe`` the Python version runs on plain copies too, about twenty
    times faster: it still fails on a returned value, a NaN from finite inputs,
    a Python error (numpy refuses an index past the end) and a compiled/Python
    difference, but not on a negative index, a write to an input or an output
    entry left unwritten.

    Returns the arrays after the Python call, by name (states and outputs).
    """
    probes = ([_probe(where, a) for a in args] if probe
              else [np.array(a.values, dtype=np.float64) for a in args])
    # params may hold NaN on purpose (an optional parameter not given)
    finite_inputs = all(np.isfinite(a.values).all() for a in args if a.role in (INPUT, STATE))
    lead = () if t is None else (t,)
    try:
        # the compiled cores divide by zero silently (numpy's error model): so does this
        with np.errstate(all="ignore"):
            result = pure_python(fn)(*lead, *probes)
    except BlockError:
        raise
    except Exception as exc:
        raise BlockError(raised_message(where, exc)) from exc
    if result is not None:
        raise BlockError(f"{where} returns {type(result).__name__} {result!r:.60}: a core "
                         "writes its results into its output array and returns nothing")
    after: dict[str, np.ndarray] = {}
    for checked, a in zip(probes, args, strict=True):
        values = checked.view(np.ndarray)
        if probe and a.role == OUTPUT and not checked.written.all():
            i = int(np.flatnonzero(~checked.written)[0])
            raise BlockError(f"{where} never writes {a.name}[{i}]: a core must write every "
                             f"entry of {a.name} ({checked.shape[0]}) at every call")
        if a.role in (OUTPUT, STATE):
            bad = np.flatnonzero(np.isnan(values))
            if bad.size and finite_inputs:
                raise BlockError(f"{where} writes NaN into {a.name}[{int(bad[0])}] from finite "
                                 "inputs")
            after[a.name] = values.copy()
    if compare and is_compiled(fn):
        plain = [np.array(a.values, dtype=np.float64) for a in args]
        try:
            fn(*lead, *plain)
        except NumbaError as exc:
            raise BlockError(compile_message(where, fn, exc)) from None
        for arr, a in zip(plain, args, strict=True):
            if a.role in (OUTPUT, STATE):
                i = _same_bits(arr, after[a.name])
                if i >= 0:
                    raise BlockError(
                        f"{where}: compiled and Python versions differ in {a.name}[{i}] "
                        f"(compiled {float(arr[i])!r}, Python {float(after[a.name][i])!r}); both "
                        "must compute the "
                        "same bits: write x*x*x rather than x**3, use math.* rather than "
                        "numpy functions, and no fastmath")
    return after
