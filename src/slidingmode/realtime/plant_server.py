"""PlantServer: the plant of a run file in real time behind a UDP socket, for HIL on one host.

The server integrates the plant at ``dt`` with a
:class:`~slidingmode.stepper.PlantStepper` (the simulator's integrator and
noise stream) on the controller's clock: ``START`` gives the monotonic time
of sample 0, and the plant's step ``j`` spans ``[origin + j dt, origin +
(j + 1) dt)`` of wall time. The two processes read the same
``time.monotonic`` only on one host, hence loopback.

The plant answers ``START`` with the measurement of sample 0 at the origin,
and the ``COMMAND`` of sample ``k`` with the measurement of sample ``k + 1``,
sent when the clock reaches ``(k + 1) Te`` (computed as soon as the command
is in: it is held until the next one, which comes after the answer). A command takes effect from the
plant step in which it arrives: one that arrives within ``dt`` of its
sample's time acts from ``k Te`` exactly as in ``simulate()``, so a loop
whose every command arrives so is ``simulate()``'s loop to the bit; a later
command leaves the previous one on the plant until the step of its arrival
(counted as late). Each measurement draws the next sample of the run's noise.
"""

from __future__ import annotations

import ipaddress
import math
import socket
import time

import numpy as np

from slidingmode.config import Run
from slidingmode.errors import ParameterError
from slidingmode.realtime.packet import FIELDS, Kind, Packet, PacketError, decode, encode
from slidingmode.realtime.runner import wait_until
from slidingmode.realtime.scheduling import real_time_thread
from slidingmode.realtime.timing import spread
from slidingmode.realtime.udp import BUFFER
from slidingmode.sim.engine import substeps
from slidingmode.stepper import PlantStepper


def require_loopback(name: str, host: str) -> str:
    """``host`` if it is a loopback address, else a ParameterError naming ``name``."""
    try:
        loopback = host == "localhost" or ipaddress.ip_address(host).is_loopback
    except ValueError:
        loopback = False
    if not loopback:
        raise ParameterError(f"{name} host={host!r} must be a loopback address (127.0.0.1): "
                             "the plant and the controller share this host's monotonic clock")
    return host


class PlantServer:
    """The plant of ``run`` answering a controller over UDP in real time.

    Parameters
    ----------
    run : Run
        The run file's blocks and settings: plant, noise, seed, ``Te``, ``dt``,
        ``x0``, integrator.
    address : (host, port)
        Where to listen; a loopback host, port 0 for any free port (:attr:`address`).
    idle_timeout : float
        Seconds without a packet after which :meth:`serve` returns.
    spin : float
        Seconds before each answer's time from which to poll the clock
        (:func:`slidingmode.realtime.runner.wait_until`).
    priority : int, optional
        SCHED_FIFO priority while serving
        (:func:`slidingmode.realtime.scheduling.real_time_thread`).
    """

    def __init__(self, run: Run, address: tuple[str, int], *, idle_timeout: float = 10.0,
                 spin: float = 0.0, priority: int | None = None) -> None:
        cfg = run.config
        require_loopback("address", address[0])
        self.Te, self.dt = cfg.Te, cfg.dt
        self.m = substeps(cfg.Te, cfg.dt)
        self.x0 = np.array(cfg.x0, dtype=np.float64)
        self.idle_timeout, self.spin, self.priority = idle_timeout, spin, priority
        self.plant = PlantStepper(run.plant, cfg.dt, method=cfg.method, noise=run.noise,
                                  seed=cfg.seed)
        self.n_w = run.plant.n_inputs
        # compile the plant's interval now, not at the first command
        self.plant.reset(self.x0)
        self.plant.advance(np.zeros(self.n_w), self.Te)
        self.sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.sock.bind(address)
        self.origin = math.nan
        self._reset_run()

    @property
    def address(self) -> tuple[str, int]:
        """The address it listens on."""
        host, port = self.sock.getsockname()[:2]
        return host, port

    def _reset_run(self) -> None:
        self.w = np.zeros(self.n_w)
        self.step = 0  # the plant steps integrated since the origin
        self.next_seq = 0
        self.arrivals: list[float] = []
        self.late = 0

    def _answer(self, peer: tuple[str, int], seq: int, y: np.ndarray) -> None:
        """Send the measurement ``y`` of sample ``seq`` and the true state to ``peer``."""
        self.sock.sendto(encode(Kind.MEASUREMENT, seq, self.plant.t, time.monotonic(),
                                np.concatenate((y, self.plant.x))), peer)

    def _hold(self, w: np.ndarray, steps: int) -> None:
        """Integrate ``steps`` plant steps with ``w`` held (a whole sample as Te: the
        stepper then times it as the kernel does)."""
        if steps > 0:
            self.plant.integrate(w, self.Te if steps == self.m else steps * self.dt)
            self.step += steps

    def _start(self, packet: Packet, peer: tuple[str, int]) -> None:
        self.origin = float(packet.values[0]) if packet.values.size else time.monotonic()
        self._reset_run()
        y0 = self.plant.reset(self.x0)
        wait_until(self.origin, self.spin)
        self._answer(peer, 0, y0)

    def _command(self, packet: Packet, peer: tuple[str, int]) -> None:
        k = packet.seq
        if math.isnan(self.origin) or k < self.next_seq or packet.values.size != self.n_w:
            return  # before START, a command already applied, or not one of this plant's
        arrival = time.monotonic() - self.origin
        self.arrivals.append(arrival - k * self.Te)
        in_progress = math.floor(arrival / self.dt)
        if in_progress > k * self.m:
            self.late += 1
        # until the step of its arrival, the plant ran with the previous command
        self._hold(self.w, in_progress - self.step)
        self.w = packet.values.copy()
        # the rest of the sample, computed now (the command is held until the next one,
        # which comes after this answer): only the answer waits for the clock
        self._hold(self.w, (k + 1) * self.m - self.step)
        y = self.plant.measure()
        wait_until(self.origin + (k + 1) * self.Te, self.spin)
        self.next_seq = k + 1
        self._answer(peer, k + 1, y)

    def report(self) -> dict[str, float]:
        """The run's commands, late commands and arrival times after their sample's time."""
        arrivals = spread(np.array(self.arrivals)) if self.arrivals else {
            "p50": math.nan, "p99": math.nan, "max": math.nan}
        return {"commands": len(self.arrivals), "late_commands": self.late,
                "arrival_p50_us": arrivals["p50"], "arrival_p99_us": arrivals["p99"],
                "arrival_max_us": arrivals["max"]}

    def _handle(self, packet: Packet, peer: tuple[str, int]) -> bool:
        """Answer one packet; True for STOP."""
        if packet.kind == Kind.HELLO:
            ready = (self.Te, self.dt, self.plant.plant.n_outputs, self.x0.size, self.n_w)
            self.sock.sendto(encode(Kind.READY, 0, 0.0, time.monotonic(), ready), peer)
        elif packet.kind == Kind.START:
            self._start(packet, peer)
        elif packet.kind == Kind.COMMAND:
            self._command(packet, peer)
        elif packet.kind == Kind.STOP:
            report = self.report()
            self.sock.sendto(encode(Kind.STOPPED, self.next_seq, 0.0, time.monotonic(),
                                    [report[n] for n in FIELDS[Kind.STOPPED]]), peer)
            return True
        return False

    def serve(self) -> str:
        """Answer packets until STOP (returns ``"stop"``) or ``idle_timeout`` seconds
        without one (returns ``"idle"``)."""
        self.sock.settimeout(self.idle_timeout)
        with real_time_thread(self.priority):
            while True:
                try:
                    datagram, peer = self.sock.recvfrom(BUFFER)
                except TimeoutError:
                    return "idle"
                try:
                    packet = decode(datagram)
                except PacketError:
                    continue  # not ours
                if self._handle(packet, peer):
                    return "stop"

    def close(self) -> None:
        self.sock.close()
