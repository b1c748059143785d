"""The sampled-data loop, one compiled function.

Every sample ``k`` at ``t_k = k Te``:

    y = h(x) + noise_k, quantized        sensor
    z = estimator(t_k, y)                differentiator(s)
    s = sliding(t_k, z, r(t_k))          sigma and the derivatives the controller needs
    u = controller(t_k, s)               sampled control
    w = actuate(t_k, z, r, u)            actuator map
    x <- m fixed steps of RK4 (or Euler) of dt with w held (zero-order hold)

Because ``w`` only changes at sample instants, no integration step crosses a
discontinuity: no event detection is needed and runs are bit-for-bit repeatable.
The block functions are the first arguments of :func:`run_samples`, so numba
compiles one specialised loop per combination of blocks.
``run_samples.py_func`` with plain-Python block functions is the pure-Python
path; it computes the same arithmetic.

Numba's on-disk cache cannot key a function on dispatcher arguments (the cache
index misses in every new process), so :func:`compiled_loop` writes, once per
combination, a small module that imports the block functions as globals and
holds the loop of :func:`run_samples` (its source, taken at run time, minus the
block arguments) as a ``cache=True`` function of arrays and numbers only: its
cache hits in the next process.
"""

from __future__ import annotations

import ast
import functools
import inspect
import math
from collections.abc import Callable, Mapping, Sequence
from typing import Any

import numpy as np
from numba import njit, types
from numba.core import cgutils
from numba.extending import intrinsic

from slidingmode import codegen

RK4 = 0
EULER = 1

OK = 0
DIVERGED = 1

# The block functions, in the order run_samples takes them.
BLOCK_ARGS = ("plant_rhs", "plant_measure", "plant_project", "est_step", "ref_eval",
              "sliding", "actuate", "ctrl_step")

# Columns of the streaming statistics (one row per watched signal).
STAT_COUNT, STAT_MEAN, STAT_M2, STAT_SUM_ABS, STAT_SUM_SQ, STAT_MAX_ABS = range(6)
N_STATS = 6
# Entries of the convergence/chattering tracker.
WATCH_LAST_OUT, WATCH_TV, WATCH_U_PREV = range(3)
N_WATCH = 3


# no disk cache: its key holds per-process dispatcher types; the error model of
# the blocks (slidingmode.compiled), so that every compiled path divides alike
@njit(nogil=True, error_model="numpy")
def run_samples(
    plant_rhs, plant_measure, plant_project, est_step, ref_eval, sliding, actuate, ctrl_step,
    pp, ep, est_state, rp, sp, sst, cp, cst,
    x, k_start, k_stop, Te, dt, m_sub, method,
    noise, quant, limit,
    y, z, r, s, u, w, info,
    rec_every, rec_t, rec_x, rec_y, rec_z, rec_s, rec_u, rec_w, rec_r, rec_info,
    step_every, st_t, st_x,
    stat_from, stat_to, band, stats, watch,
):
    """Advance the loop over samples ``k_start <= k < k_stop``; ``x`` is updated in place.

    ``noise[k - k_start]`` is added to the measurement of sample ``k``. The run
    stops with ``DIVERGED`` at the first step with ``not |x_i| <= limit_i``; the
    limits are finite, so an infinite or NaN state stops it too. Samples with
    ``k % rec_every == 0`` are written at row ``k // rec_every`` of the ``rec_*``
    arrays; when ``step_every > 0``, the state after global integration step ``g``
    is written at row ``g // step_every`` when ``g % step_every == 0``.

    Streaming metrics: for ``stat_from <= k < stat_to``, each of the signals
    ``(s..., x..., u..., info...)`` (row ``i`` of ``stats``) gets its count,
    running mean and sum of squared deviations (Welford), sum of ``|.|``, sum of
    squares and max ``|.|``; ``watch`` keeps the last sample with
    ``|s_0| > band`` and the total variation of ``u_0`` over the window.

    Returns
    -------
    status, k, i, t, value
        ``status`` is ``OK`` or ``DIVERGED``; for a divergence, the sample ``k``,
        the state index ``i``, the time ``t`` of the step and the offending value.
    """
    n = x.size
    k1 = np.empty(n)
    k2 = np.empty(n)
    k3 = np.empty(n)
    k4 = np.empty(n)
    xt = np.empty(n)
    n_info = stats.shape[0] - s.size - n - u.size
    # the next recorded sample and its row: a counter, not a division per sample
    row = (k_start + rec_every - 1) // rec_every
    next_rec = row * rec_every
    for k in range(k_start, k_stop):
        t = k * Te
        # sensor
        plant_measure(t, x, pp, y)
        for i in range(y.size):
            yi = y[i] + noise[k - k_start, i]
            if quant[i] > 0.0:
                yi = quant[i] * math.floor(yi / quant[i] + 0.5)
            y[i] = yi
        est_step(t, y, ep, est_state, z)
        ref_eval(t, rp, r)
        sliding(t, z, r, sp, sst, s)
        ctrl_step(t, s, cp, cst, info, u)
        actuate(t, z, r, u, sp, sst, w)
        if k == next_rec:
            rec_t[row] = t
            for i in range(n):
                rec_x[row, i] = x[i]
            for i in range(y.size):
                rec_y[row, i] = y[i]
            for i in range(z.size):
                rec_z[row, i] = z[i]
            for i in range(s.size):
                rec_s[row, i] = s[i]
            for i in range(u.size):
                rec_u[row, i] = u[i]
            for i in range(w.size):
                rec_w[row, i] = w[i]
            for i in range(r.size):
                rec_r[row, i] = r[i]
            for i in range(rec_info.shape[1]):
                rec_info[row, i] = info[i]
            row += 1
            next_rec += rec_every
        if abs(s[0]) > band:
            watch[WATCH_LAST_OUT] = k
        if stat_from <= k < stat_to:
            for i in range(stats.shape[0]):
                if i < s.size:
                    v = s[i]
                elif i < s.size + n:
                    v = x[i - s.size]
                elif i < s.size + n + u.size:
                    v = u[i - s.size - n]
                else:
                    v = info[i - stats.shape[0] + n_info]
                c = stats[i, STAT_COUNT] + 1.0
                delta = v - stats[i, STAT_MEAN]
                stats[i, STAT_COUNT] = c
                stats[i, STAT_MEAN] += delta / c
                stats[i, STAT_M2] += delta * (v - stats[i, STAT_MEAN])
                stats[i, STAT_SUM_ABS] += abs(v)
                stats[i, STAT_SUM_SQ] += v * v
                if abs(v) > stats[i, STAT_MAX_ABS]:
                    stats[i, STAT_MAX_ABS] = abs(v)
            if k > stat_from:
                watch[WATCH_TV] += abs(u[0] - watch[WATCH_U_PREV])
            watch[WATCH_U_PREV] = u[0]
        # zero-order hold of w over [t_k, t_k + Te)
        for j in range(m_sub):
            tj = t + j * dt
            if method == RK4:
                plant_rhs(tj, x, w, pp, k1)
                for i in range(n):
                    xt[i] = x[i] + 0.5 * dt * k1[i]
                plant_rhs(tj + 0.5 * dt, xt, w, pp, k2)
                for i in range(n):
                    xt[i] = x[i] + 0.5 * dt * k2[i]
                plant_rhs(tj + 0.5 * dt, xt, w, pp, k3)
                for i in range(n):
                    xt[i] = x[i] + dt * k3[i]
                plant_rhs(tj + dt, xt, w, pp, k4)
                for i in range(n):
                    x[i] = x[i] + dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i])
            else:
                plant_rhs(tj, x, w, pp, k1)
                for i in range(n):
                    x[i] = x[i] + dt * k1[i]
            plant_project(tj + dt, x, pp)
            for i in range(n):
                if not (abs(x[i]) <= limit[i]):  # limit is finite: also fails for inf, NaN
                    return DIVERGED, k, i, tj + dt, x[i]
            if step_every > 0:
                g = k * m_sub + j + 1
                if g % step_every == 0:
                    st_row = g // step_every
                    st_t[st_row] = tj + dt
                    for i in range(n):
                        st_x[st_row, i] = x[i]
    return OK, k_stop, -1, k_stop * Te, 0.0


@intrinsic
def stack_empty(typingctx, size):
    """Pointer to ``size`` float64 on the stack of the calling compiled function.

    ``size`` must be a literal. Used by the generated entries (with
    ``numba.carray``) for the integrator's work arrays: on the stack, LLVM keeps
    them in registers, which heap arrays that might alias ``x`` prevent.
    """
    if not isinstance(size, types.IntegerLiteral):
        return None
    n = size.literal_value

    def codegen(context, builder, sig, args):
        return cgutils.alloca_once(builder, context.get_value_type(types.float64), size=n)

    return types.CPointer(types.float64)(size), codegen


class _FixedSizes(ast.NodeTransformer):
    """Specialise the loop's source to one loop's array sizes.

    ``NAME.size`` becomes the literal size of that array (the small loops over
    states and signals then unroll) and ``np.empty(n)`` a stack array of the
    ``n`` states.
    """

    def __init__(self, sizes: Mapping[str, int]) -> None:
        self.sizes = dict(sizes)

    def visit_Attribute(self, node: ast.Attribute) -> ast.AST:
        if isinstance(node.value, ast.Name) and node.value.id in self.sizes and node.attr == "size":
            return ast.Constant(self.sizes[node.value.id])
        return self.generic_visit(node)

    def visit_Call(self, node: ast.Call) -> ast.AST:
        if ast.unparse(node) == "np.empty(n)":
            n = self.sizes["x"]
            return ast.parse(f"carray(stack_empty({n}), {n})", mode="eval").body
        return self.generic_visit(node)


def python_loop(blocks: Sequence[Callable[..., Any]]) -> Callable[..., Any]:
    """The pure-Python loop over plain-Python ``blocks`` (ordered as :data:`BLOCK_ARGS`)."""
    return functools.partial(run_samples.py_func, *blocks)


def _entry_source(imports: Sequence[tuple[str, str]], sizes: Mapping[str, int]) -> str:
    """A module with the blocks imported under the names of :data:`BLOCK_ARGS`, and
    :func:`run_samples` without those arguments (numba then calls them as globals),
    specialised to the array ``sizes`` (see :class:`_FixedSizes`)."""
    tree = _FixedSizes(sizes).visit(ast.parse(inspect.getsource(run_samples.py_func)))
    fn = tree.body[0]
    assert isinstance(fn, ast.FunctionDef)
    fn.name = "run"
    fn.args.args = fn.args.args[len(BLOCK_ARGS):]
    fn.decorator_list = [ast.parse("njit(cache=True, nogil=True, error_model='numpy')",
                                   mode="eval").body]
    constants = sorted(n for n, v in globals().items() if n.isupper() and isinstance(v, int))
    lines = ['"""Generated by slidingmode.sim.kernel for one combination of blocks; '
             'safe to delete."""',
             "import math", "", "import numpy as np", "from numba import carray, njit", "",
             f"from slidingmode.sim.kernel import {', '.join(constants)}, stack_empty"]
    lines += [f"from {mod} import {name} as {alias}"
              for (mod, name), alias in zip(imports, BLOCK_ARGS, strict=True)]
    return "\n".join([*lines, "", "", ast.unparse(fn), ""])


@functools.cache
def _entry(blocks: tuple[Any, ...], imports: tuple[tuple[str, str], ...],
           sizes: tuple[tuple[str, int], ...]) -> Callable[..., Any] | None:
    module = codegen.generated_module(
        f"{codegen.PREFIX}loop", repr((imports, sizes)), (run_samples, *blocks),
        lambda: _entry_source(imports, dict(sizes)))
    return None if module is None else module.run


def compiled_loop(blocks: Sequence[Callable[..., Any]],
                  sizes: Mapping[str, int]) -> Callable[..., Any]:
    """The compiled loop for ``blocks`` (numba dispatchers, ordered as :data:`BLOCK_ARGS`)
    over signal arrays of ``sizes`` (``{"x": n_states, "y": ..., "z", "s", "u", "w", "r"}``).

    Returns a function of the data arguments of :func:`run_samples` (everything
    after the block functions) that releases the GIL. When every block function
    is importable as a module global, this is the cached entry of a generated
    module (compiled once per combination, loaded from disk afterwards);
    otherwise (or when a function it calls has no source file to key the cache
    on) it is :func:`run_samples` itself with the blocks bound (compiled once
    per process).
    """
    imports = [codegen.import_path(fn) for fn in blocks]
    if all(imports):
        entry = _entry(tuple(blocks), tuple(imports),  # type: ignore[arg-type]
                       tuple(sorted(sizes.items())))
        if entry is not None:
            return entry
    return functools.partial(run_samples, *blocks)
