"""plant_process(): ``slidingmode hil plant`` in a child process, for the bench and the tests.

The child listens on a free loopback port and says which in a line of its
output; the context manager waits for that line, yields the address and,
on leaving, waits for the child to end by itself (it ends on the STOP packet
or its idle timeout) and ends it only if it has not within ``timeout``.
"""

from __future__ import annotations

import contextlib
import os
import selectors
import subprocess
import sys
import time
from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path

from slidingmode.realtime.udp import parse_address

#: the first line the plant prints: this prefix, then its address
LISTENING = "listening on "


@dataclass
class PlantProcess:
    """A running plant server: its address, then (once ended) its output and exit code."""

    address: tuple[str, int]
    process: subprocess.Popen[str]
    output: list[str] = field(default_factory=list)

    @property
    def returncode(self) -> int | None:
        return self.process.returncode


def _wait_listening(plant: PlantProcess, timeout: float) -> str:
    """The child's line that says where it listens; the lines before it (warnings) join
    ``plant.output``. RuntimeError after ``timeout`` seconds or at the end of its output."""
    stdout = plant.process.stdout
    assert stdout is not None
    until = time.monotonic() + timeout
    with selectors.DefaultSelector() as selector:
        selector.register(stdout, selectors.EVENT_READ)
        while True:
            if not selector.select(max(0.0, until - time.monotonic())):
                raise RuntimeError(f"the plant server did not listen within {timeout:g} s: "
                                   f"{''.join(plant.output)}")
            line = stdout.readline()
            if line.startswith(LISTENING) or not line:
                return line
            plant.output.append(line)


@contextlib.contextmanager
def plant_process(run_file: str | Path, *, idle_timeout: float = 10.0, spin: float = 0.0,
                  priority: int | None = None, start_timeout: float = 120.0,
                  timeout: float = 10.0) -> Iterator[PlantProcess]:
    """``slidingmode hil plant RUN_FILE --listen 127.0.0.1:0`` in a child process.

    Parameters
    ----------
    run_file : path
        The run file the plant runs.
    idle_timeout, spin, priority : float, float, int or None
        The child's ``--idle-timeout``, ``--spin`` and ``--priority``.
    start_timeout : float
        Seconds to wait for it to listen (it imports and compiles the plant first: a
        few seconds, a minute on a machine short of memory).
    timeout : float
        Seconds to wait, on leaving, for it to end by itself before killing it.
    """
    command = [sys.executable, "-m", "slidingmode", "hil", "plant", str(run_file),
               "--listen", "127.0.0.1:0", "--idle-timeout", str(idle_timeout), "--spin", str(spin),
               *([] if priority is None else ["--priority", str(priority)])]
    env = {**os.environ, "PYTHONUNBUFFERED": "1"}
    process = subprocess.Popen(command, stdin=subprocess.DEVNULL, stdout=subprocess.PIPE,
                               stderr=subprocess.STDOUT, text=True, env=env)
    plant = PlantProcess(("", 0), process)
    try:
        line = _wait_listening(plant, start_timeout)
        if not line:
            raise RuntimeError(f"the plant server did not start: {''.join(plant.output)}")
        plant.output.append(line)
        plant.address = parse_address("plant", line[len(LISTENING):].strip())
        yield plant
    finally:
        if process.returncode is None:
            try:
                rest = process.communicate(timeout=timeout)[0]
            except subprocess.TimeoutExpired:
                process.kill()
                rest = process.communicate()[0]
            plant.output += rest.splitlines(keepends=True)
