"""The plant interface: continuous dynamics only, never an integrator inside.

A plant supplies three compiled functions over its parameter array ``p``:

``rhs_core(t, x, w, p, dx)``
    writes ``dx = f(t, x, w)``, the time derivative of the state under the
    plant input ``w`` (held constant by the zero-order hold).
``measure_core(t, x, p, y)``
    writes the noise-free measured outputs ``y = h(x)``.
``project_core(t, x, p)``
    maps the state back into the physical domain after each integration step
    (an end-of-stroke stop, say). Most plants have none.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any, ClassVar

import numpy as np
from numpy.typing import ArrayLike

from slidingmode.block import Block, as_params
from slidingmode.compiled import compiled


@compiled
def measure_full_state(t, x, p, y):
    """y = x: every state is measured."""
    for i in range(y.size):
        y[i] = x[i]


@compiled
def no_projection(t, x, p):
    """The state space has no hard boundary."""
    return


class Plant(Block):
    """Base class of plants; subclasses set the names and the compiled functions.

    Class variables
    ---------------
    state_names, input_names, output_names : tuple of str
        Names of x, w and y; their lengths give the dimensions.
    """

    state_names: ClassVar[tuple[str, ...]] = ()
    input_names: ClassVar[tuple[str, ...]] = ("u",)
    output_names: ClassVar[tuple[str, ...]] = ()
    rhs_core: ClassVar[Callable[..., None]]
    measure_core: ClassVar[Callable[..., None]] = staticmethod(measure_full_state)
    project_core: ClassVar[Callable[..., None]] = staticmethod(no_projection)

    def __init__(self, *, params: ArrayLike, **config: Any) -> None:
        super().__init__(**config)
        self.params = as_params(params)

    @property
    def n_states(self) -> int:
        return len(self.state_names)

    @property
    def n_inputs(self) -> int:
        return len(self.input_names)

    @property
    def n_outputs(self) -> int:
        return len(self.output_names or self.state_names)

    def rhs(self, t: float, x: ArrayLike, w: ArrayLike) -> np.ndarray:
        """dx/dt at ``(t, x)`` under the plant input ``w``."""
        dx = np.zeros(self.n_states)
        type(self).rhs_core(float(t), as_params(x), as_params(w), self.params, dx)
        return dx

    def measure(self, t: float, x: ArrayLike) -> np.ndarray:
        """The noise-free measurement ``h(x)``."""
        y = np.zeros(self.n_outputs)
        type(self).measure_core(float(t), as_params(x), self.params, y)
        return y
