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
from types import MappingProxyType
from typing import ClassVar

import numpy as np
from numpy.typing import ArrayLike

from slidingmode.block import Block, as_params
from slidingmode.compiled import compiled
from slidingmode.errors import BlockError


@compiled
def measure_full_state(t, x, p, y):
    """y = x: every state is measured."""
    for i in range(y.size):
        y[i] = x[i]


@compiled
def no_projection(t, x, p):
    """The state space has no hard boundary."""
    return


def _names(cls: type, attr: str, value: object, empty_ok: bool) -> None:
    """Refuse names that are not a tuple of distinct strings (or an empty one where needed)."""
    if (not isinstance(value, tuple) or not all(isinstance(n, str) and n for n in value)
            or len(set(value)) != len(value)):
        raise BlockError(f"{cls.__qualname__}.{attr}={value!r} must be a tuple of distinct "
                         "non-empty strings")
    if not value and not empty_ok:
        raise BlockError(f"{cls.__qualname__}.{attr} is empty: a plant needs at least one; "
                         "their number gives the dimension")


class Plant(Block, abstract=True):
    """Base class of plants; subclasses declare parameters, names and the compiled functions.

    Class variables
    ---------------
    state_names, input_names, output_names : tuple of str
        Names of x, w and y; their lengths give the dimensions. No
        ``output_names`` (the default) means every state is measured. A name
        may be a :class:`~slidingmode.params.Signal`, which adds its meaning
        and unit to :meth:`signals`.
    """

    state_names: ClassVar[tuple[str, ...]] = ()
    input_names: ClassVar[tuple[str, ...]] = ("u",)
    output_names: ClassVar[tuple[str, ...]] = ()
    rhs_core: ClassVar[Callable[..., None]]
    measure_core: ClassVar[Callable[..., None]] = staticmethod(measure_full_state)
    project_core: ClassVar[Callable[..., None]] = staticmethod(no_projection)
    cores = MappingProxyType({"rhs_core": 5, "measure_core": 4, "project_core": 3})
    signal_groups = ("state_names", "input_names", "output_names")
    core_arguments = MappingProxyType({"rhs_core": "(t, x, w, p, dx)",
                                       "measure_core": "(t, x, p, y)",
                                       "project_core": "(t, x, p)"})

    @classmethod
    def check_class(cls) -> None:
        super().check_class()
        _names(cls, "state_names", cls.state_names, empty_ok=False)
        _names(cls, "input_names", cls.input_names, empty_ok=False)
        _names(cls, "output_names", cls.output_names, empty_ok=True)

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
