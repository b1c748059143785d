"""The controller's side of hardware-in-the-loop on loopback: a run file against a PlantServer.

:func:`control` composes the run file's :class:`~slidingmode.digital.DigitalController`,
runs it in real time (:func:`slidingmode.realtime.run`) against the plant
server at ``address`` over UDP, records every sample as ``simulate`` records
it, and simulates the same run for comparison.
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from typing import Any

import numpy as np

from slidingmode import metrics
from slidingmode.config import Run, build
from slidingmode.digital import DigitalController
from slidingmode.errors import ConfigError
from slidingmode.realtime.runner import run as run_realtime
from slidingmode.realtime.runner import sample_count
from slidingmode.realtime.timing import Timing
from slidingmode.realtime.udp import UdpIO
from slidingmode.sim.result import SimResult

#: seconds between asking the plant to start and its sample 0
LEAD = 0.1


class Recorder:
    """Every signal of every sample of a real-time run, as a SimResult holds them."""

    def __init__(self, dc: DigitalController, io: UdpIO, n: int, n_x: int) -> None:
        self.dc, self.io = dc, io
        self.n = n
        widths = {g: len(dc.names[g]) for g in ("y", "z", "s", "u", "w", "r")}
        self.rows = {g: np.full((n, k), np.nan) for g, k in widths.items()}
        self.rows["info"] = np.full((n, len(dc.names["info"])), np.nan)
        self.rows["x"] = np.full((n, n_x), np.nan)

    def __call__(self, k: int, y: Any, w: Any) -> None:
        signals = self.dc.signals()
        for group in ("y", "z", "s", "u", "w", "r"):
            self.rows[group][k] = signals[group]
        self.rows["info"][k] = signals["info"][: self.rows["info"].shape[1]]
        if self.io.state.size == self.rows["x"].shape[1]:
            self.rows["x"][k] = self.io.state

    def result(self, reference: SimResult, x_final: np.ndarray) -> SimResult:
        """The run as a SimResult named and recorded as ``reference`` (simulate's run)."""
        rows = self.rows
        return SimResult(
            t=np.arange(self.n) * reference.Te, x=rows["x"], y=rows["y"], z=rows["z"],
            s=rows["s"], u=rows["u"], w=rows["w"], r=rows["r"],
            info={name: rows["info"][:, i] for i, name in enumerate(self.dc.names["info"])},
            names=dict(reference.names), Te=reference.Te, dt=reference.dt,
            t_end=self.n * reference.Te, x_final=x_final, seed=reference.seed,
            config=dict(reference.config), path="hil", code=dict(reference.code))


@dataclass
class HilRun:
    """What :func:`control` returns: the HIL run, simulate's run of the same file, the
    controller's timing and the plant's report."""

    result: SimResult
    reference: SimResult
    timing: Timing
    plant: dict[str, float]

    @property
    def identical(self) -> bool:
        """Whether the HIL run's states and commands are simulate()'s to the bit."""
        return bool(np.array_equal(self.result.x, self.reference.x)
                    and np.array_equal(self.result.w, self.reference.w))

    def comparison(self, window: tuple[float, float] | None = None) -> dict[str, Any]:
        """mean|.| of every state, sliding variable and control over ``window`` (default
        the last 10 % of the run), in HIL and in simulate(), and their ratio."""
        hil = metrics.summarize(self.result, window)
        sim = metrics.summarize(self.reference, window)
        rows = {name: {"hil": stats["mean_abs"], "simulate": sim["signals"][name]["mean_abs"],
                       "ratio": stats["mean_abs"] / sim["signals"][name]["mean_abs"]
                       if sim["signals"][name]["mean_abs"] else float("nan")}
                for name, stats in hil["signals"].items() if not name.startswith("info.")}
        return {"window": hil["window"], "mean_abs": rows, "identical": self.identical}


def check_plant(ready: dict[str, float], run: Run, address: str) -> None:
    """Refuse a plant server that runs another loop than ``run``'s."""
    cfg = run.config
    ours = {"Te": cfg.Te, "dt": cfg.dt, "n_y": run.plant.n_outputs,
            "n_x": run.plant.n_states, "n_w": run.plant.n_inputs}
    differ = [f"{k}={ready[k]:g} (this run file: {v:g})" for k, v in ours.items()
              if ready[k] != v]
    if differ:
        raise ConfigError(f"the plant at {address} runs another loop: {', '.join(differ)}")


def control(run: Run, address: tuple[str, int], duration: float, *, spin: float = 0.0,
            priority: int | None = None, timeout: float = 1.0,
            connect_timeout: float = 10.0) -> HilRun:
    """Run ``run``'s digital controller against the plant server at ``address``.

    Parameters
    ----------
    run : Run
        The run file's blocks; the plant server must run the same file.
    address : (host, port)
        The plant server's address.
    duration : float
        Seconds of samples.
    spin, priority : float, int or None
        See :func:`slidingmode.realtime.run`.
    timeout, connect_timeout : float
        Seconds to wait for a measurement, and for the server to answer at all.
    """
    cfg = run.config
    n = sample_count(duration, cfg.Te)
    dc = DigitalController.from_run(run)
    # compile (or load) the cores now, outside the real-time loop
    dc.step(0.0, np.zeros(len(dc.names["y"])))
    reference = build(cfg.model_copy(update={"t_final": n * cfg.Te})).simulate()
    where = f"udp://{address[0]}:{address[1]}"
    with UdpIO(address, n_outputs=len(dc.names["y"]), Te=cfg.Te, timeout=timeout) as io:
        check_plant(io.handshake(connect_timeout), run, where)
        recorder = Recorder(dc, io, n, run.plant.n_states)
        origin = time.monotonic() + LEAD
        io.start(origin)
        timing = run_realtime(dc, io, n * cfg.Te, start=origin, spin=spin, priority=priority,
                              on_sample=recorder)
        io.read()  # the answer to the last command: the state at the end
        x_final = io.state.copy() if io.state.size == run.plant.n_states else np.full(
            run.plant.n_states, np.nan)
        plant = io.stop()
    return HilRun(result=recorder.result(reference, x_final), reference=reference,
                  timing=timing, plant=plant)
