"""run(): a sampled controller against a clock, on absolute deadlines.

Sample ``k`` is due at ``start + k Te`` on the monotonic clock; each deadline
is computed from ``k``, never from the previous wake-up, so lateness does not
accumulate (no drift). At each deadline the loop reads the measurement, steps
the controller at its sample time ``k Te`` and writes the command::

    wait until start + k Te     ->  y = io.read()  ->  w = controller.step(k Te, y)  ->  io.write(w)

A sample that is due while the previous one still runs starts at once: no
sample is skipped, so the controller sees every ``k`` (a sequence number to
its plant) and the loop catches up with the schedule afterwards.
"""

from __future__ import annotations

import gc
import math
import time
from collections.abc import Callable
from typing import Any, Protocol

import numpy as np

from slidingmode import validation
from slidingmode.errors import ParameterError
from slidingmode.realtime.scheduling import real_time_thread
from slidingmode.realtime.timing import Timing

Clock = Callable[[], float]
Sleep = Callable[[float], None]


class SampledController(Protocol):
    """What :func:`run` steps (a :class:`~slidingmode.digital.DigitalController`)."""

    Te: float

    def reset(self) -> None: ...

    def step(self, t: float, y: Any) -> Any: ...


class IO(Protocol):
    """The rig's side of the loop: the measurement in, the command out."""

    def read(self) -> Any: ...

    def write(self, w: Any) -> None: ...


def wait_until(deadline: float, spin: float = 0.0, clock: Clock = time.monotonic,
               sleep: Sleep = time.sleep) -> None:
    """Return at ``deadline`` of ``clock`` or just after.

    Sleeps until ``spin`` seconds before it, then polls the clock: the
    operating system wakes a sleeper late by tens to hundreds of microseconds,
    and polling trades that lateness for a busy core.
    """
    remaining = deadline - clock() - spin
    if remaining > 0.0:
        sleep(remaining)
    while clock() < deadline:
        pass


def sample_count(duration: float, Te: float) -> int:
    """The samples ``k Te < duration``; at least one."""
    duration = validation.positive("duration", duration)
    n = math.floor(duration / Te + 1e-9)
    if n < 1:
        raise ParameterError(f"duration={duration!r} must be at least one sample period "
                             f"Te={Te!r}")
    return n


def run(controller: SampledController, io: IO, duration: float, *, start: float | None = None,
        spin: float = 0.0, priority: int | None = None,
        on_sample: Callable[[int, Any, Any], None] | None = None,
        clock: Clock = time.monotonic, sleep: Sleep = time.sleep) -> Timing:
    """Run ``controller`` against ``io`` for ``duration`` seconds of samples, in real time.

    Parameters
    ----------
    controller : DigitalController or any object with ``Te``, ``reset()`` and ``step(t, y)``
        Reset, then stepped at ``t = k Te`` for ``k Te < duration``.
    io : object with ``read() -> y`` and ``write(w)``
        The transport to the plant (:class:`~slidingmode.realtime.udp.UdpIO`, ...).
    duration : float
        Seconds of samples to run.
    start : float, optional
        The ``clock`` time of sample 0; by default when the call starts.
    spin : float
        Seconds before each deadline from which to poll the clock instead of
        sleeping (:func:`wait_until`); 0 sleeps all the way.
    priority : int, optional
        Run under Linux's SCHED_FIFO at this priority (1-99) for the run
        (:func:`~slidingmode.realtime.scheduling.real_time_thread`); by
        default the thread keeps its scheduling.
    on_sample : callable, optional
        ``on_sample(k, y, w)`` after each write, outside the measured latency
        (recording, say); its time counts towards the next deadline.
    clock, sleep : callable
        The monotonic clock in seconds and the sleep it is waited with.

    Returns
    -------
    Timing
        Per sample, when the loop woke, had the measurement, had the command
        and had written it, in seconds after its deadline; the deadline misses.

    Notes
    -----
    The garbage collector is off during the run (a collection pauses the
    loop for milliseconds at unpredictable samples) and, on Linux, the
    thread's timer slack is 1 ns (:func:`~slidingmode.realtime.scheduling.real_time_thread`).
    """
    Te = validation.positive("controller.Te", controller.Te)
    n = sample_count(duration, Te)
    spin = validation.nonnegative("spin", spin)
    marks = np.empty((4, n))
    controller.reset()
    origin = clock() if start is None else validation.real("start", start)
    collecting = gc.isenabled()
    gc.disable()
    try:
        with real_time_thread(priority):
            for k in range(n):
                deadline = origin + k * Te
                wait_until(deadline, spin, clock, sleep)
                marks[0, k] = clock()
                y = io.read()
                marks[1, k] = clock()
                w = controller.step(k * Te, y)
                marks[2, k] = clock()
                io.write(w)
                marks[3, k] = clock()
                if on_sample is not None:
                    on_sample(k, y, w)
    finally:
        if collecting:
            gc.enable()
    deadlines = origin + np.arange(n) * Te
    return Timing(Te=Te, start=origin, wake=marks[0] - deadlines, read=marks[1] - deadlines,
                  stepped=marks[2] - deadlines, written=marks[3] - deadlines)
