"""realtime.run: absolute deadlines (no drift), misses and the timing report, on two clocks."""

from __future__ import annotations

import math
import sys
import time

import numpy as np
import pytest

from slidingmode.errors import ParameterError
from slidingmode.realtime import Timing, run, wait_until
from slidingmode.realtime.scheduling import PR_GET_TIMERSLACK, real_time_thread


class FakeClock:
    """A clock that moves only when slept on (late by ``overshoot``) or when a step costs."""

    def __init__(self, start: float = 1000.0, overshoot: float = 0.0) -> None:
        self.now = start
        self.overshoot = overshoot

    def __call__(self) -> float:
        return self.now

    def sleep(self, seconds: float) -> None:
        self.now += seconds + self.overshoot


class Counter:
    """A controller whose step costs ``cost(k)`` seconds of the fake clock."""

    def __init__(self, clock: FakeClock, Te: float, cost=lambda k: 0.0) -> None:
        self.clock, self.Te, self.cost = clock, Te, cost
        self.times: list[float] = []
        self.resets = 0

    def reset(self) -> None:
        self.resets += 1

    def step(self, t: float, y: float) -> float:
        self.clock.now += self.cost(len(self.times))
        self.times.append(t)
        return -y


class Loopback:
    def __init__(self) -> None:
        self.written: list[float] = []

    def read(self) -> float:
        return float(len(self.written))

    def write(self, w: float) -> None:
        self.written.append(w)


def test_deadlines_are_absolute_so_a_late_wake_up_does_not_accumulate() -> None:
    clock = FakeClock(overshoot=3e-4)
    ctrl, io = Counter(clock, 0.01), Loopback()
    timing = run(ctrl, io, 1.0, clock=clock, sleep=clock.sleep)
    assert ctrl.resets == 1 and ctrl.times == [k * 0.01 for k in range(100)]
    assert io.written == [-float(k) for k in range(100)]
    # every wake-up 0.3 ms late, the 100th as the 1st: the schedule does not drift
    assert np.allclose(timing.jitter[1:], 3e-4, rtol=0, atol=1e-9)
    assert timing.misses == 0 and timing.start == 1000.0


def test_an_overrun_counts_as_misses_and_the_loop_catches_up_on_the_same_schedule() -> None:
    clock = FakeClock()
    ctrl = Counter(clock, 0.01, cost=lambda k: 0.025 if k == 3 else 0.0)
    timing = run(ctrl, Loopback(), 0.1, start=1000.5, clock=clock, sleep=clock.sleep)
    assert ctrl.times == [k * 0.01 for k in range(10)]  # no sample skipped
    # sample 3's command went out after sample 4's deadline, and sample 4's after 5's
    assert timing.misses == 2
    late = timing.jitter * 1e3
    assert np.allclose(late[[4, 5]], [15.0, 5.0]) and np.allclose(late[6:], 0.0)
    assert timing.summary()["deadline_misses"] == 2


def test_on_sample_sees_every_sample_outside_the_latency() -> None:
    clock = FakeClock()
    seen: list[tuple[int, float, float]] = []

    def record(k: int, y: float, w: float) -> None:
        seen.append((k, y, w))
        clock.now += 1e-3  # its time is not the sample's latency

    timing = run(Counter(clock, 0.01), Loopback(), 0.05, on_sample=record, clock=clock,
                 sleep=clock.sleep)
    assert seen == [(k, float(k), -float(k)) for k in range(5)]
    assert np.all(timing.latency == 0.0)


def test_bad_settings_name_the_parameter() -> None:
    clock = FakeClock()
    with pytest.raises(ParameterError, match=r"duration=0.005 must be at least one sample "
                                             "period Te=0.01"):
        run(Counter(clock, 0.01), Loopback(), 0.005, clock=clock, sleep=clock.sleep)
    with pytest.raises(ParameterError, match=r"spin=-1 must be >= 0"):
        run(Counter(clock, 0.01), Loopback(), 1.0, spin=-1, clock=clock, sleep=clock.sleep)
    with pytest.raises(ParameterError, match=r"controller.Te=0 must be > 0"):
        run(Counter(clock, 0), Loopback(), 1.0, clock=clock, sleep=clock.sleep)


def test_on_the_real_clock_the_run_keeps_its_schedule() -> None:
    Te, n = 0.005, 60
    start = time.monotonic() + 0.01
    ctrl = Counter(FakeClock(), Te)
    timing = run(ctrl, Loopback(), n * Te, start=start, spin=2e-4)
    assert isinstance(timing, Timing) and timing.jitter.size == n
    # loose bounds: a loaded 2-core machine wakes late, but never early
    assert np.all(timing.wake >= 0.0) and np.all(np.diff(timing.written) > -Te)
    assert time.monotonic() - start < n * Te + 1.0
    summary = timing.summary()
    assert set(summary) == {"Te", "samples", "deadline_misses", "jitter_us", "latency_us",
                            "read_us", "compute_us"}
    assert summary["jitter_us"]["p50"] <= summary["jitter_us"]["p99"] <= \
        summary["jitter_us"]["max"]
    assert all(math.isfinite(v) for v in summary["latency_us"].values())


def test_wait_until_returns_at_the_deadline_not_before() -> None:
    for spin in (0.0, 1e-3):
        deadline = time.monotonic() + 0.02
        wait_until(deadline, spin)
        assert time.monotonic() >= deadline


def test_the_timing_figure_draws(tmp_path) -> None:
    from slidingmode.plotting import save_figure

    clock = FakeClock(overshoot=1e-4)
    timing = run(Counter(clock, 0.01, cost=lambda k: 2e-4), Loopback(), 0.5, clock=clock,
                 sleep=clock.sleep)
    path = save_figure(timing.figure("test"), tmp_path / "timing.png")
    assert path.stat().st_size > 10_000


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="prctl is Linux's")
def test_the_timer_slack_is_fine_during_a_run_and_restored_after() -> None:
    import ctypes

    prctl = ctypes.CDLL(None).prctl
    before = prctl(PR_GET_TIMERSLACK, 0, 0, 0, 0)
    with real_time_thread():
        assert prctl(PR_GET_TIMERSLACK, 0, 0, 0, 0) == 1
    assert prctl(PR_GET_TIMERSLACK, 0, 0, 0, 0) == before


def test_a_priority_runs_under_sched_fifo_or_says_what_it_needs() -> None:
    import os

    policy = os.sched_getscheduler(0)
    try:
        with real_time_thread(5):
            assert os.sched_getscheduler(0) == os.SCHED_FIFO
            assert os.sched_getparam(0).sched_priority == 5
    except ParameterError as err:  # an unprivileged process
        assert "may not use SCHED_FIFO; it needs root, CAP_SYS_NICE" in str(err)
    assert os.sched_getscheduler(0) == policy
    with pytest.raises(ParameterError, match=r"priority=0 must be >= 1"):
        with real_time_thread(0):
            pass
