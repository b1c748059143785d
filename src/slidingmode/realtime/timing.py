"""Timing: what a real-time run measured at each sample, its summary and its figure.

Every time is in seconds after the sample's deadline ``start + k Te``:

* jitter, ``wake``: when the loop woke for the sample;
* ``read``: when it had the measurement;
* ``stepped``: when the controller had computed the command;
* latency, ``written``: when the command was written.

A deadline miss is a sample whose command was written after the next
sample's deadline (``written > Te``).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

if TYPE_CHECKING:
    from matplotlib.figure import Figure

PERCENTILES = {"p50": 50.0, "p99": 99.0}


def spread(seconds: np.ndarray) -> dict[str, float]:
    """p50, p99 and max of ``seconds``, in microseconds."""
    us = np.asarray(seconds, dtype=np.float64) * 1e6
    out = {name: float(np.percentile(us, q)) for name, q in PERCENTILES.items()}
    out["max"] = float(us.max())
    return out


@dataclass
class Timing:
    """The per-sample times of a run of :func:`slidingmode.realtime.run`."""

    Te: float
    start: float
    wake: np.ndarray
    read: np.ndarray
    stepped: np.ndarray
    written: np.ndarray

    @property
    def jitter(self) -> np.ndarray:
        """How late the loop woke for each sample (s)."""
        return self.wake

    @property
    def latency(self) -> np.ndarray:
        """From each deadline to its command written (s)."""
        return self.written

    @property
    def compute(self) -> np.ndarray:
        """The controller's step of each sample (s)."""
        return self.stepped - self.read

    @property
    def misses(self) -> int:
        """Samples whose command went out after the next sample's deadline."""
        return int(np.count_nonzero(self.written > self.Te))

    def summary(self) -> dict[str, Any]:
        """The run's numbers as JSON: jitter, latency, read wait and step time
        (p50, p99, max, in microseconds) and the deadline misses."""
        return {"Te": self.Te, "samples": int(self.wake.size), "deadline_misses": self.misses,
                "jitter_us": spread(self.jitter), "latency_us": spread(self.latency),
                "read_us": spread(self.read - self.wake), "compute_us": spread(self.compute)}

    def figure(self, title: str = "") -> Figure:
        """Jitter and latency of every sample against time, and their distributions."""
        from slidingmode.plotting import plt  # pyplot on the files-only backend

        fig, (ax_t, ax_h) = plt.subplots(1, 2, figsize=(11, 4),
                                         gridspec_kw={"width_ratios": (1.6, 1.0)})
        t = np.arange(self.wake.size) * self.Te
        top = max(float(self.latency.max()), self.Te) * 1e6
        bins = np.linspace(0.0, top, 80)
        for values, label in ((self.latency, "latency (deadline to command)"),
                              (self.jitter, "jitter (deadline to wake-up)")):
            ax_t.plot(t, values * 1e6, ".", ms=1.5, label=label)
            ax_h.hist(values * 1e6, bins=bins, histtype="step", label=label)
        ax_t.axhline(self.Te * 1e6, color="tab:red", lw=0.8, label="Te (deadline miss above)")
        ax_t.set_xlabel("sample time (s)")
        ax_t.set_ylabel("after the deadline (us)")
        ax_t.legend(fontsize=8, loc="upper right")
        ax_h.axvline(self.Te * 1e6, color="tab:red", lw=0.8)
        ax_h.set_yscale("log")
        ax_h.set_xlabel("after the deadline (us)")
        ax_h.set_ylabel("samples")
        summary = self.summary()
        ax_h.set_title(f"p99 jitter {summary['jitter_us']['p99']:.0f} us, p99 latency "
                       f"{summary['latency_us']['p99']:.0f} us, {self.misses} miss(es)",
                       fontsize=9)
        for ax in (ax_t, ax_h):
            ax.grid(alpha=0.3)
        if title:
            fig.suptitle(title)
        return fig
