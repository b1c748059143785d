"""The one interface of every controller.

A controller is a discrete-time block with its state inside. The same object
runs in the simulator and in a real-time loop on hardware::

    ctrl = Twisting(Te=0.01, K_m=15, gamma=5)
    ctrl.reset()
    u = ctrl.step(t, [sigma, sigma_dot])   # held until t + Te
    ctrl.info                               # {"K": 75.0, "large": 1.0}

Its mathematics is one compiled function, ``core``, with the signature
``core(t, s, params, state, info, u) -> None``: it reads the sliding variable
and its derivatives ``s``, updates ``state`` in place, writes the internal
signals named by ``info_names`` into ``info`` and the control into ``u``.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from types import MappingProxyType
from typing import Any, ClassVar

import numpy as np
from numpy.typing import ArrayLike

from slidingmode.block import Block, as_params
from slidingmode.controllers.tuning import Bounds, Condition
from slidingmode.errors import BlockError
from slidingmode.params import Param, positive


class Controller(Block, abstract=True):
    """Base class of controllers; subclasses declare their parameters and ``core``.

    Class variables
    ---------------
    order : int
        Sliding order r: in real sliding, ``|sigma| = O(Te^r)``.
    needs : int
        How many of ``(sigma, sigma', ...)`` ``step`` reads: ``core`` may read
        ``s[0] .. s[needs - 1]`` only.
    info_names : tuple of str
        Names of the internal signals written to ``info`` (adaptive gain, layer, ...);
        ``core`` writes ``info[0] .. info[len(info_names) - 1]``. A name may be a
        :class:`~slidingmode.params.Signal` with its meaning and unit.
    n_controls : int
        Number of control channels written to ``u`` (1 for every SISO law).

    Every controller has the parameter ``Te``, its sampling period; a subclass
    gives its initial ``state`` by :meth:`initial_state`.
    """

    order: ClassVar[int] = 1
    needs: ClassVar[int] = 1
    info_names: ClassVar[tuple[str, ...]] = ()
    n_controls: ClassVar[int] = 1
    core: ClassVar[Callable[..., None]]
    cores = MappingProxyType({"core": 6})
    signal_groups = ("info_names",)
    core_arguments = MappingProxyType({"core": "(t, s, p, st, info, u)"})

    Te = Param("sampling period Te of the controller (Assumption 2.2.2)", unit="s",
               check=positive)

    @classmethod
    def check_class(cls) -> None:
        super().check_class()
        for name in ("order", "needs", "n_controls"):
            value = getattr(cls, name)
            if isinstance(value, bool) or not isinstance(value, int) or value < 1:
                raise BlockError(f"{cls.__qualname__}.{name}={value!r} must be a whole "
                                 "number >= 1")
        names = cls.info_names
        if not isinstance(names, tuple) or not all(isinstance(n, str) for n in names):
            raise BlockError(f"{cls.__qualname__}.info_names={names!r} must be a tuple of "
                             "strings")

    def __init__(self, **values: Any) -> None:
        super().__init__(**values)
        state0 = as_params(self.initial_state())
        self._state0 = state0 if state0.size else np.zeros(1)
        self.state = self._state0.copy()
        self._info = np.zeros(max(1, len(self.info_names)))
        self._u = np.zeros(self.n_controls)
        self._s = np.zeros(max(1, self.needs))

    def initial_state(self) -> ArrayLike:
        """The internal state before the first sample (empty: a law without memory)."""
        return ()

    def reset(self) -> None:
        """Restore the initial internal state; the next ``step`` behaves as the first."""
        self.state[:] = self._state0
        self._info[:] = 0.0

    def step(self, t: float, s: ArrayLike) -> float | np.ndarray:
        """Compute ``u_k`` from ``s = (sigma, sigma', ...)`` sampled at ``t = k Te``.

        Returns a float for a single control channel, an array otherwise.
        """
        s_arr = np.atleast_1d(np.asarray(s, dtype=np.float64))
        if s_arr.size < self.needs:
            raise ValueError(f"s has {s_arr.size} entries; {type(self).__name__} needs "
                             f"{self.needs} (sigma and {self.needs - 1} derivative(s))")
        self._s[:] = s_arr[: self.needs]
        type(self).core(float(t), self._s, self.params, self.state, self._info, self._u)
        return float(self._u[0]) if self.n_controls == 1 else self._u.copy()

    @property
    def info(self) -> Mapping[str, float]:
        """The internal signals after the last ``step``, by name."""
        return {name: float(v) for name, v in zip(self.info_names, self._info, strict=False)}

    def control_bound(self, samples: int, s_max: float) -> float:
        """A bound on ``|u|`` (every channel) over the first ``samples`` samples after
        :meth:`reset` when every input has ``|s_i| <= s_max``, from the law and the
        parameters; inf when the law declares none. ``slidingmode fuzz`` checks it."""
        return math.inf

    def conditions(self, bounds: Bounds) -> list[Condition]:
        """Every sufficient condition of this controller's theorem under ``bounds``."""
        return []

    def final_domain(self, bounds: Bounds) -> dict[str, float] | None:
        """Predicted final convergence domain (e.g. ``{"z1": ..., "z2": ...}``), or None."""
        return None
