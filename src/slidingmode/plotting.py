"""Figures drawn as the thesis draws them: time series, phase planes, gains."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

import matplotlib

matplotlib.use("Agg")  # files only: the CLI and CI have no screen
import matplotlib.pyplot as plt
import numpy as np
from matplotlib.colors import LogNorm

from slidingmode.atomic import atomic_path
from slidingmode.envelope import Envelope, density, envelope

if TYPE_CHECKING:
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

    from slidingmode.sim.result import SimResult

#: the most samples drawn as lines; longer runs are drawn from their envelope
FULL_ROWS = 20_000


def save_figure(fig: Figure, path: str | Path) -> Path:
    """Save ``fig`` atomically as PNG and close it."""
    with atomic_path(path) as tmp:
        fig.savefig(tmp, format="png", dpi=120, bbox_inches="tight")
    plt.close(fig)
    return Path(path)


def _series(ax: Axes, result: SimResult, group: str, env: Envelope | None,
            lw: float) -> None:
    """Every signal of ``group`` against time: as lines, or as their min/max envelope."""
    for j, name in enumerate(result.names[group]):
        if env is None:
            ax.plot(result.t, getattr(result, group)[:, j], lw=lw, label=name)
        else:
            col = f"{group}.{name}"
            ax.fill_between(env.t, env.lo[col], env.hi[col], lw=0.0, alpha=0.7, label=name)


def _phase_plane(ax: Axes, result: SimResult, columns: tuple[str, str],
                 env: Envelope | None) -> None:
    """The trajectory in the plane of two signals: a line, or its density of samples."""
    px, py = columns
    if env is None:
        cols = result.columns()
        ax.plot(cols[px], cols[py], lw=0.7)
        start = (cols[px][0], cols[py][0])
    else:
        counts, xe, ye = density(result, px, py, env.bounds(px), env.bounds(py))
        # empty cells blank, the rest on a log scale: one sample of a transient shows
        ax.pcolormesh(xe, ye, np.ma.masked_equal(counts.T, 0.0), norm=LogNorm(),
                      cmap="viridis", shading="flat")
        start = (env.first[px], env.first[py])
    ax.plot(*start, "o", color="tab:red", label="start")


def run_figure(result: SimResult, title: str = "") -> Figure:
    """Time series of sigma, the control and the states, beside the phase plane.

    The phase plane is (sigma, sigma') when the controller reads sigma', else the
    first two states, as in Figures 1.1, 5.2 and 7.1. A run of more than
    :data:`FULL_ROWS` samples is drawn from its min/max envelope over
    :data:`slidingmode.envelope.BINS` time bins and the density of its phase
    plane, read block by block (a line through millions of samples exceeds
    Agg's limits, and a streamed run would have to be loaded whole).
    """
    if result.names["s"][1:]:
        plane = (f"s.{result.names['s'][0]}", f"s.{result.names['s'][1]}")
        labels = result.names["s"][:2]
    else:
        xs = result.names["x"]
        plane = (f"x.{xs[0]}", f"x.{xs[min(1, len(xs) - 1)]}")
        labels = xs[:2]
    env = None
    if result.n_rows > FULL_ROWS:
        env = envelope(result, [f"{g}.{n}" for g in ("s", "u", "x") for n in result.names[g]])
    fig = plt.figure(figsize=(11, 6.5))
    grid = fig.add_gridspec(3, 2, width_ratios=(1.6, 1.0))
    ax_s = fig.add_subplot(grid[0, 0])
    _series(ax_s, result, "s", env, 0.8)
    ax_s.set_ylabel("sliding variable(s)")
    ax_s.legend(loc="upper right", fontsize=8)
    ax_u = fig.add_subplot(grid[1, 0], sharex=ax_s)
    _series(ax_u, result, "u", env, 0.6)
    ax_u.set_ylabel("control u")
    ax_x = fig.add_subplot(grid[2, 0], sharex=ax_s)
    _series(ax_x, result, "x", env, 0.8)
    ax_x.set_ylabel("states")
    ax_x.set_xlabel("time (s)" if env is None else "time (s); min/max over each bin")
    ax_x.legend(loc="upper right", fontsize=8)
    ax_p = fig.add_subplot(grid[:, 1])
    _phase_plane(ax_p, result, plane, env)
    ax_p.set_xlabel(labels[0])
    ax_p.set_ylabel(labels[-1])
    ax_p.set_title("phase plane" if env is None else "phase plane (samples per cell)")
    # "best" would search the density image for a free corner, slowly
    ax_p.legend(fontsize=8, loc="best" if env is None else "upper right")
    for ax in (ax_s, ax_u, ax_x, ax_p):
        ax.grid(alpha=0.3)
    if title:
        fig.suptitle(title)
    return fig
