"""UdpIO: the controller's end of a UDP link to a plant, in the packets of packet.py.

The exchange is lockstep, one datagram each way per sample::

    controller                         plant
    HELLO                 ->                             (repeated until answered)
                          <-  READY (Te, dt, n_y, n_x, n_w)
    START (origin)        ->
                          <-  MEASUREMENT seq 0          (at the origin)
    COMMAND seq k (w_k)   ->
                          <-  MEASUREMENT seq k + 1      (at (k + 1) Te)
    ...
    STOP                  ->
                          <-  STOPPED (the plant's timing)

:meth:`UdpIO.read` returns the measurement of the current sample and
:meth:`UdpIO.write` sends its command, so a :class:`UdpIO` is the ``io`` of
:func:`slidingmode.realtime.run`. A rig that answers as the plant above (a
microcontroller sampling its sensors at each command) needs nothing else.
"""

from __future__ import annotations

import socket
import time

import numpy as np
from numpy.typing import ArrayLike

from slidingmode import validation
from slidingmode.errors import ParameterError
from slidingmode.realtime.packet import Kind, Packet, PacketError, decode, encode, named

#: the largest datagram a plant sends (a header and packet.MAX_VALUES values)
BUFFER = 1 << 14
#: seconds between two HELLOs while the plant does not answer
HELLO_EVERY = 0.1


def parse_address(name: str, text: str, *, any_port: bool = False) -> tuple[str, int]:
    """``"HOST:PORT"`` or ``"udp://HOST:PORT"`` as ``(host, port)``; port 0 (any free
    port) only when ``any_port``. Raises ParameterError naming ``name``."""
    rule = f"must be HOST:PORT or udp://HOST:PORT with a port in {0 if any_port else 1}..65535"
    address = text.removeprefix("udp://")
    host, sep, port = address.rpartition(":")
    if not sep or not host or "://" in address or not port.isdigit():
        raise ParameterError(f"{name}={text!r} {rule}")
    number = int(port)
    if not (0 if any_port else 1) <= number <= 65535:
        raise ParameterError(f"{name}={text!r} {rule}")
    return host, number


class LinkTimeout(TimeoutError):
    """The plant did not answer in time."""


class UdpIO:
    """A connected UDP socket to a plant, answering in lockstep.

    Parameters
    ----------
    address : (host, port)
        The plant's address.
    n_outputs : int
        The measured channels: the first values of a measurement (a simulated
        plant sends its state after them, kept as :attr:`state`).
    Te : float
        The sampling period; the command of sample ``k`` says ``t_sample = k Te``.
    timeout : float
        Seconds to wait for any answer before :class:`LinkTimeout`.
    """

    def __init__(self, address: tuple[str, int], *, n_outputs: int, Te: float,
                 timeout: float = 1.0) -> None:
        self.address = address
        self.n_outputs = validation.integer("n_outputs", n_outputs, minimum=1)
        self.Te = validation.positive("Te", Te)
        self.timeout = validation.positive("timeout", timeout)
        self.sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.sock.connect(address)
        self.seq = 0
        #: the values after the measurement in the last one read (a simulated plant's state)
        self.state = np.zeros(0)
        #: the plant's time of the last measurement read
        self.t_measured = 0.0

    def _send(self, kind: Kind, values: ArrayLike = ()) -> None:
        self.sock.send(encode(kind, self.seq, self.seq * self.Te, time.monotonic(), values))

    def _receive(self, kind: Kind, seq: int | None, timeout: float) -> Packet:
        """The next packet of ``kind`` (and ``seq``), dropping any other; LinkTimeout after
        ``timeout`` seconds."""
        until = time.monotonic() + timeout
        while True:
            left = until - time.monotonic()
            if left <= 0.0:
                raise LinkTimeout(f"no {kind.name} packet" + ("" if seq is None else
                                  f" of sample {seq}") + f" from {self._where()} within "
                                  f"{timeout:g} s")
            self.sock.settimeout(left)
            try:
                packet = decode(self.sock.recv(BUFFER))
            except (TimeoutError, ConnectionRefusedError, PacketError):
                continue  # a plant not (yet) listening, or a stray datagram
            if packet.kind == kind and (seq is None or packet.seq == seq):
                return packet

    def _where(self) -> str:
        return f"udp://{self.address[0]}:{self.address[1]}"

    def handshake(self, timeout: float = 10.0) -> dict[str, float]:
        """HELLO until the plant answers; returns its READY values (``Te, dt, n_y, n_x, n_w``)."""
        until = time.monotonic() + timeout
        while True:
            self._send(Kind.HELLO)
            try:
                return named(self._receive(Kind.READY, None, min(HELLO_EVERY, timeout)))
            except LinkTimeout:
                if time.monotonic() > until:
                    raise LinkTimeout(f"no plant answers at {self._where()} within "
                                      f"{timeout:g} s") from None

    def start(self, origin: float) -> None:
        """Ask the plant to start its run with sample 0 at ``origin`` (the monotonic clock)."""
        self.seq = 0
        self._send(Kind.START, (origin,))

    def read(self) -> np.ndarray:
        """The measurement of the current sample (blocks until it arrives)."""
        packet = self._receive(Kind.MEASUREMENT, self.seq, self.timeout)
        values = packet.values
        if values.size < self.n_outputs:
            raise PacketError(f"a measurement of {self._where()} has {values.size} values; "
                              f"the loop measures {self.n_outputs}")
        self.state = values[self.n_outputs:]
        self.t_measured = packet.t_sample
        return values[: self.n_outputs]

    def write(self, w: ArrayLike) -> None:
        """Send the command of the current sample; the next :meth:`read` is the next sample's."""
        self._send(Kind.COMMAND, w)
        self.seq += 1

    def stop(self, timeout: float = 1.0) -> dict[str, float]:
        """End the plant's run; returns the timing it reports (empty if it does not answer)."""
        for _ in range(3):  # a datagram may be lost: ask again
            self._send(Kind.STOP)
            try:
                return named(self._receive(Kind.STOPPED, None, timeout / 3))
            except LinkTimeout:
                continue
        return {}

    def close(self) -> None:
        self.sock.close()

    def __enter__(self) -> UdpIO:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

