"""real_time_thread(): how the thread of a real-time loop is scheduled while it runs.

Two settings of Linux, measured with a 1 kHz sleep loop on the 2-core machine
under a load average of about 5:

* the timer slack: by default the kernel may wake a sleeper up to 50 us late
  to batch wake-ups; at 1 ns the median lateness went from 100 to 46 us;
* SCHED_FIFO: a real-time thread runs before every normal one; p99 lateness
  went from 1.7 ms to 114 us and the max from 7.7 to 0.65 ms. It needs the
  privilege (root, CAP_SYS_NICE, or ``ulimit -r`` at least the priority),
  and a real-time thread that polls (``spin``) holds its core meanwhile.
"""

from __future__ import annotations

import contextlib
import ctypes
import os
import sys
from collections.abc import Iterator

from slidingmode import validation
from slidingmode.errors import ParameterError

# prctl(2) options
PR_SET_TIMERSLACK, PR_GET_TIMERSLACK = 29, 30


@contextlib.contextmanager
def _timer_slack() -> Iterator[None]:
    """The calling thread's timer slack at 1 ns, restored on leaving (Linux only)."""
    if not sys.platform.startswith("linux"):
        yield
        return
    prctl = ctypes.CDLL(None, use_errno=True).prctl
    previous = prctl(PR_GET_TIMERSLACK, 0, 0, 0, 0)
    prctl(PR_SET_TIMERSLACK, 1, 0, 0, 0)
    try:
        yield
    finally:
        if previous > 0:
            prctl(PR_SET_TIMERSLACK, previous, 0, 0, 0)


@contextlib.contextmanager
def _fifo(priority: int | None) -> Iterator[None]:
    """The calling thread under SCHED_FIFO at ``priority``, its policy restored on leaving."""
    if priority is None:
        yield
        return
    if not hasattr(os, "sched_setscheduler"):
        raise ParameterError(f"priority={priority!r} needs SCHED_FIFO, which this system "
                             "does not offer")
    top = os.sched_get_priority_max(os.SCHED_FIFO)
    priority = validation.integer("priority", priority, minimum=1)
    if priority > top:
        raise ParameterError(f"priority={priority} must be <= {top}")
    policy, param = os.sched_getscheduler(0), os.sched_getparam(0)
    try:
        os.sched_setscheduler(0, os.SCHED_FIFO, os.sched_param(priority))
    except PermissionError:
        raise ParameterError(
            f"priority={priority}: this process may not use SCHED_FIFO; it needs root, "
            f"CAP_SYS_NICE or `ulimit -r` >= {priority}") from None
    try:
        yield
    finally:
        os.sched_setscheduler(0, policy, param)


@contextlib.contextmanager
def real_time_thread(priority: int | None = None) -> Iterator[None]:
    """Schedule the calling thread for a real-time loop while inside.

    Parameters
    ----------
    priority : int, optional
        SCHED_FIFO priority (1-99) to run at; None keeps the thread's policy.
        The timer slack is 1 ns either way (on Linux).
    """
    with _fifo(priority), _timer_slack():
        yield
