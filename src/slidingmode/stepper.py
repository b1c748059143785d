"""PlantStepper: the plant side of the sampled-data loop, one held input at a time.

Between two samples the simulator's kernel (:mod:`slidingmode.sim.kernel`)
holds ``w`` and takes ``m`` fixed steps of ``dt`` from ``t_k``::

    for j in range(m):
        integrator_step(rhs, t_k + j dt, dt, x, w, p, work)
        project(t_k + j dt + dt, x, p)

and its sensor gives ``y = h(x) + noise_k``, quantized. :class:`PlantStepper`
runs the same steps with the same integrator step functions
(:mod:`slidingmode.sim.integrators`) and the plant's ``project_core``, in a
compiled function generated per plant and integrator (cached on disk like
the kernel's loop, :mod:`slidingmode.codegen`), and draws the noise from the
same stream, so that a loop of its own (a stepper and a
:class:`~slidingmode.digital.DigitalController`) repeats ``simulate()`` bit
for bit.
"""

from __future__ import annotations

import functools
from collections.abc import Callable
from typing import Any

import numpy as np
from numba import njit
from numpy.typing import ArrayLike

from slidingmode import codegen, validation
from slidingmode.block import as_params, core_of, is_compiled, python_version
from slidingmode.errors import ParameterError
from slidingmode.plants.base import Plant
from slidingmode.sim import kernel
from slidingmode.sim.engine import initial_state
from slidingmode.sim.integrators import INTEGRATORS, Integrator
from slidingmode.sim.noise import Noise, quantize

TEMPLATE = '''\
"""The zero-order-hold interval of one plant, filled in from
slidingmode.stepper.TEMPLATE; safe to delete."""
{imports}


def advance(x, t, dt, m, w, p):
    """m steps of dt from t with w held, x updated in place (the kernel's inner loop)."""
    work = ({work},)
    for j in range(m):
        tj = t + j * dt
        integrator_step(plant_rhs, tj, dt, x, w, p, work)
        plant_project(tj + dt, x, p)
'''

#: the globals the template's function calls
NAMES = ("plant_rhs", "plant_project", "integrator_step")


def _source(n_x: int, integrator: Integrator, imports: str = "") -> str:
    return TEMPLATE.format(imports=imports,
                           work=", ".join([f"stack_array({n_x})"] * integrator.stages))


@functools.cache
def advance_function(rhs: Callable[..., Any], project: Callable[..., Any], n_x: int,
                     integrator: Integrator) -> Callable[..., None]:
    """``advance(x, t, dt, m, w, p)`` of the template for these cores and state size.

    Compiled and cached on disk when the cores are importable compiled
    functions; compiled once per process when they are compiled but have no
    module to import them from; the plain-Python function (heap work arrays)
    when a core is plain Python.
    """
    fns = (rhs, project, integrator.step)
    if not all(is_compiled(fn) for fn in fns[:2]):
        namespace: dict[str, Any] = dict(zip(NAMES, map(python_version, fns), strict=True))
        namespace["stack_array"] = np.empty
        exec(compile(_source(n_x, integrator), "<slidingmode.stepper.TEMPLATE>", "exec"),
             namespace)
        return namespace["advance"]  # type: ignore[no-any-return]
    paths = [codegen.import_path(fn) for fn in fns]
    if all(paths):
        lines = ["from slidingmode.sim.kernel import stack_array"]
        lines += [f"from {mod} import {name} as {alias}"
                  for (mod, name), alias in zip(paths, NAMES, strict=True)]  # type: ignore[misc]
        module = codegen.generated_module(
            f"{codegen.PREFIX}stepper", repr((paths, n_x)), fns,
            lambda: _source(n_x, integrator, "\n".join(lines)))
        if module is not None:
            return njit(cache=True, **kernel.LOOP_OPTIONS)(module.advance)  # type: ignore[no-any-return]
    namespace = {**dict(zip(NAMES, fns, strict=True)), "stack_array": kernel.stack_array}
    exec(compile(_source(n_x, integrator), "<slidingmode.stepper.TEMPLATE>", "exec"), namespace)
    return njit(**kernel.LOOP_OPTIONS)(namespace["advance"])  # type: ignore[no-any-return]


class PlantStepper:
    """A plant integrated as the simulator integrates it, held input by held input.

    Parameters
    ----------
    plant : Plant
        The continuous plant.
    dt : float
        The integration step; every duration given to :meth:`advance` must be a
        whole multiple of it.
    method : {"rk4", "euler"}
        The integrator (:data:`slidingmode.sim.integrators.INTEGRATORS`).
    noise : Noise, optional
        The sensor's noise and quantization; none by default.
    seed : int or None
        Seed of the noise stream: the measurements of :meth:`reset` and of each
        :meth:`advance` draw the noise of samples 0, 1, 2, ... of a run of
        ``simulate(..., seed=seed)``.

    Notes
    -----
    Durations are timed as the kernel times samples: a sequence of
    :meth:`advance` calls of one duration ``D`` starts its ``n``-th interval at
    ``t_0 + n D`` (``t_0`` the time when that sequence began), not at a sum of
    ``D``'s, so ``advance(w, Te)`` from :meth:`reset` integrates from
    ``t_k = k Te`` as ``simulate`` does. The state is not checked against
    divergence limits.
    """

    def __init__(self, plant: Plant, dt: float, *, method: str = "rk4",
                 noise: Noise | None = None, seed: int | None = 0) -> None:
        if not isinstance(plant, Plant):
            raise ParameterError(f"plant={plant!r} must be a Plant instance")
        self.plant = plant
        self.dt = validation.positive("dt", dt)
        method = validation.choice("method", method, tuple(INTEGRATORS))
        self.noise = noise or Noise()
        self.seed = seed
        n_y = plant.n_outputs
        self._quant = self.noise.steps(n_y)
        self._amp = self.noise.amplitudes(n_y)
        self._advance = advance_function(core_of(type(plant), "rhs_core"),
                                         core_of(type(plant), "project_core"),
                                         plant.n_states, INTEGRATORS[method])
        self._w = np.zeros(plant.n_inputs)
        self.reset(np.zeros(plant.n_states))

    def reset(self, x0: ArrayLike) -> np.ndarray:
        """Start again at ``t = 0`` from ``x0``, the noise stream from its seed.

        Returns
        -------
        numpy.ndarray
            The measurement of sample 0 (noise and quantization applied).
        """
        self.x = initial_state(self.plant, np.asarray(x0, dtype=np.float64))
        self._rng = np.random.default_rng(self.seed)
        self._origin, self._run_duration, self._count, self._m = 0.0, 0.0, 0, 0
        return self.measure()

    @property
    def t(self) -> float:
        """The plant's time: the end of the last interval."""
        return self._origin + self._count * self._run_duration

    def measure(self) -> np.ndarray:
        """The sensor's reading at :attr:`t`, drawing the next sample of the noise stream."""
        noise = self.noise.draw(self._rng, 1, self._quant.size)[0]
        return quantize(self.plant.measure(self.t, self.x) + noise, self._quant)

    def integrate(self, w: ArrayLike, duration: float) -> None:
        """Hold ``w`` over ``[t, t + duration)``: ``duration / dt`` steps, no measurement."""
        values = as_params(w)
        if values.size != self._w.size:
            raise ParameterError(f"w has {values.size} values; the plant has "
                                 f"{self._w.size} input(s) ({', '.join(self.plant.input_names)})")
        if duration != self._run_duration:  # a new run of intervals: check it once
            self._m = steps_in(duration, self.dt)
            self._origin, self._run_duration, self._count = self.t, float(duration), 0
        self._w[:] = values
        self._advance(self.x, self.t, self.dt, self._m, self._w, self.plant.params)
        self._count += 1

    def advance(self, w: ArrayLike, duration: float) -> np.ndarray:
        """Hold ``w`` for ``duration``, then measure: the plant's half of one sample.

        Returns
        -------
        numpy.ndarray
            The measurement at the end of the interval (:meth:`measure`).
        """
        self.integrate(w, duration)
        return self.measure()


def steps_in(duration: float, dt: float) -> int:
    """The number of steps of ``dt`` in ``duration``, which must be a whole multiple."""
    duration = validation.positive("duration", duration)
    m = round(duration / dt)
    if m < 1 or abs(m * dt - duration) > 1e-9 * duration:
        raise ParameterError(f"duration={duration!r} must be a whole multiple of dt={dt!r} "
                             f"(duration/dt = {duration / dt:.6g})")
    return m

