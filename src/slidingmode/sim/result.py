"""SimResult: what a run records, as arrays, a DataFrame, Parquet or CSV."""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from slidingmode._version import __version__
from slidingmode.atomic import write_json, write_with
from slidingmode.errors import ConfigError
from slidingmode.sim import provenance

if TYPE_CHECKING:
    import pandas as pd

    from slidingmode.config import Run

GROUPS = ("x", "y", "z", "s", "u", "w", "r")


@dataclass
class SimResult:
    """The trajectory of one run of the sampled-data loop.

    Rows are control samples ``t_k = k Te`` (every ``decimate``-th one). Each
    group is a 2-D array with one column per name in ``names[group]``:

    ``x`` plant state at ``t_k``; ``y`` noisy measurement; ``z`` estimates;
    ``s`` sliding variable(s); ``u`` controller output; ``w`` plant input;
    ``r`` reference and its derivatives. ``info`` holds the controller's
    internal signals (adaptive gain, large-gain flag, layer, ...).

    ``step_t``/``step_x`` hold the state at integration steps when recording of
    steps was asked for. ``x_final`` is the state at ``t_end``.

    ``config`` is the run in the format of a run file (every block's id and
    full config, noise, seed, Te, dt, t_final, x0, method, limits) and ``code``
    the sha256 of the source file of each module of a user block
    (:mod:`slidingmode.sim.provenance`); :meth:`run_config` rebuilds the run.
    """

    t: np.ndarray
    x: np.ndarray
    y: np.ndarray
    z: np.ndarray
    s: np.ndarray
    u: np.ndarray
    w: np.ndarray
    r: np.ndarray
    info: dict[str, np.ndarray]
    names: dict[str, tuple[str, ...]]
    Te: float
    dt: float
    t_end: float
    x_final: np.ndarray
    seed: int | None
    config: dict[str, Any] = field(default_factory=dict)
    step_t: np.ndarray | None = None
    step_x: np.ndarray | None = None
    diverged: bool = False
    path: str = "compiled"
    code: dict[str, dict[str, str | None]] = field(default_factory=dict)

    def column(self, group: str, name: str) -> np.ndarray:
        """One recorded signal, e.g. ``column("s", "sigma")`` or ``column("info", "K")``."""
        if group == "info":
            return self.info[name]
        return getattr(self, group)[:, self.names[group].index(name)]

    @property
    def sigma(self) -> np.ndarray:
        """The (first) sliding variable at the samples."""
        return self.s[:, 0]

    def to_dataframe(self) -> pd.DataFrame:
        """One row per recorded sample; columns ``t`` and ``group.name``."""
        import pandas as pd

        cols: dict[str, np.ndarray] = {"t": self.t}
        for group in GROUPS:
            data = getattr(self, group)
            for j, name in enumerate(self.names[group]):
                cols[f"{group}.{name}"] = data[:, j]
        for name, values in self.info.items():
            cols[f"info.{name}"] = values
        return pd.DataFrame(cols)

    def steps_dataframe(self) -> pd.DataFrame:
        """The state at every recorded integration step (empty if none was recorded)."""
        import pandas as pd

        if self.step_t is None or self.step_x is None:
            return pd.DataFrame({"t": np.empty(0)})
        cols: dict[str, np.ndarray] = {"t": self.step_t}
        for j, name in enumerate(self.names["x"]):
            cols[f"x.{name}"] = self.step_x[:, j]
        return pd.DataFrame(cols)

    def metadata(self) -> dict[str, Any]:
        """What the JSON sidecar holds: configuration, code digests, package version, seed, grid.

        Non-finite numbers of the configuration are written as the strings
        ``"inf"``, ``"-inf"`` and ``"nan"`` (JSON has no such numbers).
        """
        return {
            "slidingmode_version": __version__,
            "seed": self.seed,
            "Te": self.Te,
            "dt": self.dt,
            "t_end": self.t_end,
            "diverged": self.diverged,
            "path": self.path,
            "names": {k: list(v) for k, v in self.names.items()},
            "config": provenance.encode_nonfinite(self.config),
            "code": self.code,
        }

    def run_config(self) -> Run:
        """The run that made this result, its blocks rebuilt from ``config``.

        ``run_config().simulate()`` repeats the run bit for bit. Rebuilding
        imports the modules of user blocks and warns with
        :class:`~slidingmode.sim.provenance.ReproducibilityWarning` when one of
        their source files has changed since, the package version differs or
        the run had noise but no seed (see :func:`slidingmode.config.rebuild_run`).
        """
        from slidingmode.config import rebuild_run

        return rebuild_run(self.metadata(), "this result")

    def save(self, path: str | Path, format: str | None = None) -> Path:
        """Write the samples to Parquet or CSV, and ``<path>.json`` beside it.

        Both files are written atomically: a crash leaves no half-written file.
        The format follows the suffix (``.parquet`` or ``.csv``) unless given.
        """
        path = Path(path)
        fmt = (format or path.suffix.lstrip(".") or "parquet").lower()
        if fmt not in ("parquet", "csv"):
            raise ValueError(f"format={fmt!r} must be 'parquet' or 'csv'")
        df = self.to_dataframe()
        if fmt == "parquet":
            write_with(path, lambda tmp: df.to_parquet(tmp, index=False))
        else:
            write_with(path, lambda tmp: df.to_csv(tmp, index=False))
        write_json(sidecar_path(path), self.metadata())
        return path


def sidecar_path(path: str | Path) -> Path:
    """``trajectory.parquet`` -> ``trajectory.json``."""
    return Path(path).with_suffix(".json")


def read_metadata(path: str | Path) -> dict[str, Any]:
    """The sidecar of the trajectory saved at ``path``.

    Raises :class:`~slidingmode.errors.ConfigError` naming the sidecar when it
    cannot be read or is not JSON.
    """
    sidecar = sidecar_path(path)
    try:
        return json.loads(sidecar.read_text(encoding="utf-8"))
    except OSError as exc:
        raise ConfigError(f"{sidecar}: cannot read the sidecar of {path} ({exc.strerror})"
                          ) from None
    except json.JSONDecodeError as exc:
        raise ConfigError(f"{sidecar}: malformed JSON: {exc}") from None


def load(path: str | Path) -> tuple[pd.DataFrame, dict[str, Any]]:
    """Read a saved trajectory and its sidecar: ``(DataFrame, metadata)``."""
    import pandas as pd

    path = Path(path)
    df = pd.read_parquet(path) if path.suffix == ".parquet" else pd.read_csv(path)
    return df, read_metadata(path)


def load_run(path: str | Path) -> Run:
    """The run that wrote the trajectory saved at ``path``, from its sidecar.

    ``load_run(path).simulate()`` repeats the saved run bit for bit; see
    :meth:`SimResult.run_config`. Raises
    :class:`~slidingmode.errors.ConfigError` naming the sidecar when it cannot
    be read or holds no run configuration.
    """
    from slidingmode.config import rebuild_run

    return rebuild_run(read_metadata(path), str(sidecar_path(path)))
