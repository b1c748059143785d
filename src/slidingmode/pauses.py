"""Pauses at named phases of a command, so that a test can interrupt it at a known moment.

``SLIDINGMODE_PAUSE="phase:seconds,..."`` makes :func:`pause` print ``paused at
<phase>`` to stderr and sleep at each phase it names; a test waits for that
line, then sends SIGINT (the sleep is where the KeyboardInterrupt lands).
Unset, as everywhere but in such tests, :func:`pause` only reads the
environment.
"""

from __future__ import annotations

import os
import sys
import time


def pause(phase: str) -> None:
    """Sleep at ``phase`` if ``SLIDINGMODE_PAUSE`` names it (seconds after a colon, default 5)."""
    for item in os.environ.get("SLIDINGMODE_PAUSE", "").split(","):
        name, _, seconds = item.partition(":")
        if name == phase:
            print(f"paused at {phase}", file=sys.stderr, flush=True)
            time.sleep(float(seconds or 5.0))
