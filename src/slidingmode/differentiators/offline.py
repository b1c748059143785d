"""``differentiate``: run a differentiator over a recorded signal, causally.

The same compiled core as in the loop is stepped once per sample, so an
offline estimate at sample ``k`` uses only ``y[0..k]`` (with the a-priori
convention of each core) and equals what the block gives in real time.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numba import njit
from numpy.typing import ArrayLike

from slidingmode import registry, validation
from slidingmode.block import is_compiled
from slidingmode.differentiators.single_channel import Differentiator
from slidingmode.errors import ParameterError


# Not cached: numba cannot reliably pickle a cache index whose signatures hold
# function types (ReferenceError when a second core is added); compiling one
# loop per core takes a fraction of a second per process.
@njit
def run_differentiator(core, p, st, y, Te, out):
    """``out[k] = core(k Te, y[k])`` for every sample ``k``; ``y`` is ``(samples, channels)``."""
    for k in range(y.shape[0]):
        core(k * Te, y[k], p, st, out[k])


def differentiate(y: ArrayLike, Te: float, method: str = "levant", *,
                  path: str = "compiled", **options: Any) -> np.ndarray:
    """Causal estimates of a sampled signal and its derivatives.

    Parameters
    ----------
    y : array_like, shape (samples,)
        The signal sampled at ``t_k = k Te``. Non-finite samples are treated as
        dropouts (the differentiators then predict without correcting).
    Te : float
        Sampling period (s).
    method : str
        A registered differentiator id: ``"levant"``, ``"euler"``, ``"twisting-like"``.
    path : {"compiled", "python"}
        Run the compiled core or its pure-Python version (same numbers, slower).
    **options
        The differentiator's parameters (``order``, ``L``, ``discretization``, ...).

    Returns
    -------
    numpy.ndarray, shape (samples, order + 1)
        Column ``i`` estimates ``y^(i)(t_k)``.

    Examples
    --------
    >>> import numpy as np
    >>> t = np.arange(0.0, 10.0, 1e-3)
    >>> z = differentiate(5 * np.sin(t), 1e-3, "levant", order=2, L=5.0)
    >>> bool(abs(z[-1, 1] - 5 * np.cos(t[-1])) < 1e-2)
    True
    """
    signal = np.ascontiguousarray(np.asarray(y, dtype=np.float64))
    if signal.ndim != 1:
        raise ParameterError(f"y has shape {signal.shape}; differentiate takes a 1-D signal")
    if signal.size == 0:
        raise ParameterError("y is empty; differentiate needs at least one sample")
    Te = validation.positive("Te", Te)
    path = validation.choice("path", path, ("compiled", "python"))
    cls = registry.get("estimator", method)
    if "channel" in options:
        raise ParameterError(f"channel={options['channel']!r}: differentiate takes one signal, "
                             "so there is no channel to choose")
    block = cls(Te=Te, **options)
    if not isinstance(block, Differentiator):
        raise ParameterError(f"method={method!r} is not a differentiator of one signal")
    samples = signal.reshape(-1, 1)
    out = np.zeros((signal.size, len(block.output_names)))
    block.reset(samples[0])
    core = type(block).core
    if path == "compiled" and is_compiled(core):
        run_differentiator(core, block.params, block.state, samples, Te, out)
    else:
        run_differentiator.py_func(getattr(core, "py_func", core), block.params,
                                   block.state, samples, Te, out)
    return out[:, : block.order + 1]  # the estimates; the signal itself follows them in z

