"""Run configurations: a TOML file that describes a whole run, validated by pydantic.

Example (``slidingmode simulate run.toml``)::

    Te = 0.01
    dt = 0.001
    t_final = 80.0
    x0 = [10.0, 10.0]
    seed = 1

    [plant]
    id = "perturbed-double-integrator"
    A = 5.0

    [controller]
    id = "twisting"
    K_m = 15.0
    gamma = 5.0

    [noise]                       # optional
    kind = "uniform"
    amplitude = 1e-5

Optional tables: ``[estimator]``, ``[scheme]``, ``[reference]`` (each an ``id``
and its parameters), ``[noise]``, ``[limits]`` (state name -> bound on |x| that
stops a diverging run), ``[bounds]`` (uncertainty bounds a_M, b_m, b_M, C,
dphi_M, noise_M, read by ``slidingmode check``) and ``[metrics]`` (``window``, ``band``).
Every error names the field, the value and what was expected.

A block's ``id`` is a registered id, the name an installed package gives it
(entry points ``slidingmode.blocks``), or ``"package.module:ClassName"`` for a
block of your own, e.g. ``[plant] id = "mypkg.plants:Duffing"``. That module is
imported from ``sys.path`` as Python's ``import`` would: a run file that names
one runs that module's code, as a Python file importing it would.

The sidecar of every result holds the run in this format
(:func:`slidingmode.sim.provenance.run_record`); :func:`rebuild_run` and
:func:`slidingmode.load_run` turn it back into a :class:`Run`.
"""

from __future__ import annotations

import inspect
import math
import re
import tomllib
import warnings
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Annotated, Any, Literal

from pydantic import (
    BaseModel,
    BeforeValidator,
    ConfigDict,
    Field,
    Strict,
    ValidationError,
    model_validator,
)

from slidingmode import registry
from slidingmode._version import __version__
from slidingmode.controllers.base import Controller
from slidingmode.controllers.tuning import Bounds
from slidingmode.differentiators.base import Estimator
from slidingmode.errors import ConfigError, ParameterError, SimulationDiverged, UnknownBlockError
from slidingmode.plants.base import Plant
from slidingmode.references import Reference
from slidingmode.schemes.base import Scheme
from slidingmode.sim import provenance
from slidingmode.sim.engine import Progress, initial_state, prepare, simulate
from slidingmode.sim.noise import Noise
from slidingmode.sim.result import SimResult


def _not_a_boolean(value: Any) -> Any:
    # TOML's true is not a number: pydantic would read it as 1
    if isinstance(value, bool):
        raise ValueError("must be a number, not a boolean")
    return value


#: a number of the file: an integer or a float, never a boolean nor a numeric string
Real = Annotated[float, Strict(), BeforeValidator(_not_a_boolean)]
PositiveReal = Annotated[Real, Field(gt=0)]
NonNegativeReal = Annotated[Real, Field(ge=0)]
#: a whole number of the file, never a boolean nor a float
Whole = Annotated[int, Strict(), BeforeValidator(_not_a_boolean)]
PositiveWhole = Annotated[Whole, Field(gt=0)]
NonNegativeWhole = Annotated[Whole, Field(ge=0)]

#: the most integration steps a run can count exactly (the loop's times are k * dt)
MAX_STEPS = 2**53


def read_toml(path: Path, what: str) -> dict[str, Any]:
    """The table of the TOML file ``path``; a :class:`ConfigError` naming the file and
    ``what`` it should hold when it cannot be read, is not UTF-8 or is not TOML."""
    try:
        return tomllib.loads(path.read_text(encoding="utf-8"))
    except OSError as exc:
        raise ConfigError(f"{path}: cannot read the {what} ({exc.strerror})") from None
    except UnicodeDecodeError as exc:
        raise ConfigError(f"{path}: the {what} is not UTF-8 text (byte "
                          f"0x{exc.object[exc.start]:02x} at offset {exc.start})") from None
    except tomllib.TOMLDecodeError as exc:
        raise ConfigError(f"{path}: malformed TOML: {exc}") from None


class BlockSpec(BaseModel):
    """A block table: its registered ``id`` and its parameters."""

    model_config = ConfigDict(extra="allow")
    id: str = Field(min_length=1)

    @property
    def params(self) -> dict[str, Any]:
        return dict(self.model_extra or {})


class NoiseSpec(BaseModel):
    """The ``[noise]`` table; see :class:`slidingmode.sim.noise.Noise`."""

    model_config = ConfigDict(extra="forbid")
    kind: Literal["none", "uniform", "gaussian"] = "none"
    amplitude: Real | list[Real] = 0.0
    quantization: Real | list[Real] = 0.0


class BoundsSpec(BaseModel):
    """The ``[bounds]`` table: uncertainty bounds for the theorem checks.

    ``noise_M`` bounds the measurement noise (Proposition 8.5.2).
    """

    model_config = ConfigDict(extra="forbid")
    a_M: NonNegativeReal | None = None
    b_m: PositiveReal | None = None
    b_M: PositiveReal | None = None
    C: NonNegativeReal | None = None
    dphi_M: NonNegativeReal | None = None
    noise_M: NonNegativeReal | None = None

    @model_validator(mode="after")
    def _ordered(self) -> BoundsSpec:
        if self.b_m is not None and self.b_M is not None and self.b_M < self.b_m:
            raise ValueError(f"b_M={self.b_M} must be >= b_m={self.b_m}")
        return self


class MetricsSpec(BaseModel):
    """The ``[metrics]`` table: steady-state window and convergence band."""

    model_config = ConfigDict(extra="forbid")
    window: tuple[NonNegativeReal, NonNegativeReal] | None = None
    band: PositiveReal | None = None

    @model_validator(mode="after")
    def _ordered(self) -> MetricsSpec:
        if self.window is not None and not self.window[1] >= self.window[0]:
            raise ValueError(f"metrics.window={list(self.window)} must have window[0] <= "
                             "window[1]")
        return self


class RunConfig(BaseModel):
    """A whole run: blocks, sampling, duration, initial state and seed."""

    model_config = ConfigDict(extra="forbid")
    plant: BlockSpec
    controller: BlockSpec
    estimator: BlockSpec | None = None
    scheme: BlockSpec | None = None
    reference: BlockSpec | None = None
    noise: NoiseSpec = NoiseSpec()
    Te: PositiveReal
    dt: PositiveReal
    t_final: PositiveReal
    x0: list[Real] = Field(min_length=1)
    seed: NonNegativeWhole | None = 0
    method: Literal["rk4", "euler"] = "rk4"
    decimate: PositiveWhole = 1
    record_steps: NonNegativeWhole = 0
    limits: dict[str, PositiveReal] | None = None
    bounds: BoundsSpec = BoundsSpec()
    metrics: MetricsSpec = MetricsSpec()

    @model_validator(mode="after")
    def _runnable(self) -> RunConfig:
        # what the loop would find only once it runs (or after it, for the window)
        steps = self.t_final / self.dt
        if not steps <= MAX_STEPS:
            name, value = ("dt", self.dt) if steps < float("inf") else ("t_final", self.t_final)
            raise ValueError(f"{name}={value!r}: t_final/dt = {steps:.3g} integration steps; "
                             f"a run counts at most 2**53 = {MAX_STEPS:.3g} exactly")
        window = self.metrics.window
        if window is not None and window[1] > self.t_final:
            raise ValueError(f"metrics.window={list(window)} must lie within [0, t_final] = "
                             f"[0, {self.t_final!r}]")
        if window is not None:
            # the recorded samples are at k Te decimate, k Te < t_final (the engine's rule)
            period = self.Te * self.decimate
            recorded = math.ceil(math.floor(self.t_final / self.Te + 1e-9) / self.decimate)
            first = max(0, math.ceil((window[0] - 1e-12) / period - 1e-9))
            if first >= recorded or first * period > window[1] + 1e-12:
                raise ValueError(f"metrics.window={list(window)} holds no recorded sample (one "
                                 f"every Te*decimate = {period:g} s from 0 to "
                                 f"{(recorded - 1) * period:g} s)")
        return self


# a union's branch in an error's location (``amplitude.list[float].0``), not a field
_BRANCH = re.compile(r"^(float|int|str|bool|none|list\[.*\]|tuple\[.*\]|dict\[.*\]"
                     r"|function-.*|constrained-.*)$")


def format_validation(source: str, err: ValidationError) -> str:
    """One line per faulty field, ``source: field=value: what is wrong``, first the
    first field in file order: the first line alone names the field and its value."""
    lines: dict[str, str] = {}
    for e in err.errors():
        loc = ""
        for part in e["loc"]:
            if isinstance(part, int):
                loc += f"[{part}]"
            elif not _BRANCH.match(part):
                loc += f".{part}" if loc else part
        msg = e["msg"].removeprefix("Value error, ")
        if loc in lines:  # another branch of a union: the first says it
            continue
        if not loc or msg.startswith(loc):  # a check across fields: its message names them
            lines[loc] = f"{source}: {msg}"
        elif e["type"] == "missing":
            lines[loc] = f"{source}: {loc}: missing; expected {loc} to be given"
        elif e["type"] == "extra_forbidden":
            lines[loc] = f"{source}: {loc}={e.get('input')!r}: unknown field"
        else:
            lines[loc] = f"{source}: {loc}={e.get('input')!r}: {msg}"
    return "\n".join(lines.values())


def parse_config(data: dict[str, Any], source: str = "config") -> RunConfig:
    """Validate a configuration mapping, raising :class:`ConfigError` with every problem."""
    try:
        return RunConfig.model_validate(data)
    except ValidationError as err:
        raise ConfigError(format_validation(source, err)) from None


def load_config(path: str | Path) -> RunConfig:
    """Read and validate a TOML run configuration.

    The modules that its ``"module:Class"`` ids name are found beside the file
    first (:func:`slidingmode.registry.search_folder`), as a script's are.
    """
    path = Path(path)
    data = read_toml(path, "run configuration")
    registry.search_folder(path.parent)
    return parse_config(data, str(path))


def build_block(kind: str, spec: BlockSpec, **injected: Any) -> Any:
    """Construct the ``kind`` block named by ``spec``, checking its parameter names.

    ``injected`` parameters (the loop's ``Te``) are passed when the block takes them.
    """
    try:
        cls = registry.get(kind, spec.id)
    except UnknownBlockError as exc:  # its message names the id too: say it once
        reason = str(exc).removeprefix(f"{kind} id {spec.id!r}: ")
        raise ConfigError(f"{kind}.id={spec.id!r}: {reason}") from None
    sig = inspect.signature(cls)
    accepted = [n for n, p in sig.parameters.items()
                if p.kind in (p.KEYWORD_ONLY, p.POSITIONAL_OR_KEYWORD)]
    params = spec.params
    unknown = sorted(set(params) - set(accepted))
    if unknown:
        raise ConfigError(f"{kind} {spec.id!r} has no parameter {', '.join(map(repr, unknown))}; "
                          f"it accepts {', '.join(accepted) or 'none'}")
    for name, value in injected.items():
        if name in accepted and name not in params:
            params[name] = value
    missing = [n for n in accepted if sig.parameters[n].default is inspect.Parameter.empty
               and n not in params]
    if missing:
        raise ConfigError(f"{kind} {spec.id!r} needs parameter(s) {', '.join(missing)}")
    try:
        return cls(**params)
    except ParameterError as exc:
        raise ParameterError(f"{kind} {spec.id!r}: {exc}") from None


@dataclass
class Run:
    """The blocks and settings of a validated configuration, ready to simulate."""

    config: RunConfig
    plant: Plant
    controller: Controller
    estimator: Estimator | None
    scheme: Scheme | None
    reference: Reference | None
    noise: Noise

    @property
    def bounds(self) -> Bounds:
        return Bounds(**self.config.bounds.model_dump())

    def check(self) -> None:
        """Everything the loop checks before its first step, without running it: Te a
        whole multiple of dt, the blocks' sizes, x0 and the limits against the plant
        (:func:`~slidingmode.sim.engine.prepare`, which also picks, and the first time
        compiles, the loop that :meth:`simulate` will run)."""
        cfg = self.config
        prepare(self.plant, self.controller, Te=cfg.Te, dt=cfg.dt, t_final=cfg.t_final,
                estimator=self.estimator, scheme=self.scheme, reference=self.reference,
                noise=self.noise, method=cfg.method, limits=cfg.limits)
        initial_state(self.plant, cfg.x0)

    def simulate(self, progress: Progress | None = None) -> SimResult:
        """Run the configured loop.

        The result's ``config`` is the record :func:`~slidingmode.sim.simulate`
        keeps of every run, with this file's ``bounds`` and ``metrics`` tables
        (which the loop does not read) added; so is a divergence's partial result.
        """
        cfg = self.config
        tables = {"bounds": cfg.bounds.model_dump(mode="json"),
                  "metrics": cfg.metrics.model_dump(mode="json")}
        try:
            result = simulate(
                self.plant, self.controller, Te=cfg.Te, dt=cfg.dt, t_final=cfg.t_final,
                x0=cfg.x0, estimator=self.estimator, scheme=self.scheme,
                reference=self.reference, noise=self.noise, seed=cfg.seed, method=cfg.method,
                limits=cfg.limits, decimate=cfg.decimate, record_steps=cfg.record_steps,
                progress=progress)
        except SimulationDiverged as exc:
            exc.result.config |= tables
            raise
        result.config |= tables
        return result


def build(cfg: RunConfig) -> Run:
    """Construct every block of ``cfg``; errors name the table and the parameter."""
    def optional(kind: str, spec: BlockSpec | None) -> Any:
        return None if spec is None else build_block(kind, spec, Te=cfg.Te)

    noise = Noise(cfg.noise.kind, cfg.noise.amplitude, cfg.noise.quantization)
    return Run(
        config=cfg,
        plant=build_block("plant", cfg.plant),
        controller=build_block("controller", cfg.controller, Te=cfg.Te),
        estimator=optional("estimator", cfg.estimator),
        scheme=optional("scheme", cfg.scheme),
        reference=optional("reference", cfg.reference),
        noise=noise,
    )


def rebuild_run(meta: Mapping[str, Any], source: str) -> Run:
    """The run that a result's metadata (its sidecar) records, its blocks rebuilt.

    Warns with :class:`~slidingmode.sim.provenance.ReproducibilityWarning` when the
    result was made with another version of slidingmode, when the source of one
    of its user blocks has changed since or when its noise had no seed: the
    rebuilt run may then differ.
    Raises :class:`ConfigError` naming ``source`` when there is no configuration.
    """
    data = meta.get("config")
    if not data:
        raise ConfigError(f"{source}: config={data!r} holds no run configuration (earlier "
                          "versions of slidingmode wrote none for a run from Python)")
    version = meta.get("slidingmode_version")
    if version != __version__:
        warnings.warn(f"{source}: the run was made with slidingmode {version}; this is "
                      f"{__version__}: the rebuilt run may not reproduce the saved one",
                      provenance.ReproducibilityWarning, stacklevel=3)
    provenance.warn_changed_code(meta.get("code") or {}, source)
    cfg = parse_config(provenance.decode_nonfinite(data), source)
    if cfg.seed is None and cfg.noise.kind != "none":
        warnings.warn(f"{source}: seed=None: the run drew its noise from fresh entropy; the "
                      "rebuilt run draws other noise", provenance.ReproducibilityWarning,
                      stacklevel=3)
    return build(cfg)
