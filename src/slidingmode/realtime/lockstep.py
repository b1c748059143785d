"""LockstepIO: the controller's end of the lockstep exchange, over any carrier of packets.

The exchange of :mod:`slidingmode.realtime.packet`, one packet each way per sample::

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

:meth:`LockstepIO.read` returns the measurement of the current sample and
:meth:`LockstepIO.write` sends its command, so a transport built on it is the
``io`` of :func:`slidingmode.realtime.run`. A transport says how one packet
goes out and how the next one comes in: datagrams for
:class:`~slidingmode.realtime.udp.UdpIO`, a framed byte stream for
:class:`~slidingmode.realtime.serial_link.SerialIO`.
"""

from __future__ import annotations

import time

import numpy as np
from numpy.typing import ArrayLike

from slidingmode import validation
from slidingmode.realtime.packet import Kind, Packet, PacketError, encode, named

#: seconds between two HELLOs while the plant does not answer
HELLO_EVERY = 0.1


class LinkTimeout(TimeoutError):
    """The plant did not answer in time."""


class LockstepIO:
    """The lockstep protocol; subclasses carry the packets.

    Parameters
    ----------
    n_outputs : int
        The measured channels: the first values of a measurement (a simulated
        plant sends its state after them, kept as :attr:`state`).
    Te : float
        The sampling period; the command of sample ``k`` says ``t_sample = k Te``.
    timeout : float
        Seconds to wait for any answer before :class:`LinkTimeout`.
    """

    def __init__(self, *, n_outputs: int, Te: float, timeout: float = 1.0) -> None:
        self.n_outputs = validation.integer("n_outputs", n_outputs, minimum=1)
        self.Te = validation.positive("Te", Te)
        self.timeout = validation.positive("timeout", timeout)
        self.seq = 0
        #: the values after the measurement in the last one read (a simulated plant's state)
        self.state = np.zeros(0)
        #: the plant's time of the last measurement read
        self.t_measured = 0.0

    # what a transport provides
    def transmit(self, packet: bytes) -> None:
        """Send one encoded packet."""
        raise NotImplementedError

    def next_packet(self, timeout: float) -> Packet | None:
        """The next packet that arrives within ``timeout`` seconds, or None; raises
        :class:`~slidingmode.realtime.packet.PacketError` for bytes that are not one."""
        raise NotImplementedError

    def where(self) -> str:
        """The plant's address, for messages."""
        raise NotImplementedError

    def close(self) -> None:
        """Release the link."""

    # the protocol
    def _send(self, kind: Kind, values: ArrayLike = ()) -> None:
        self.transmit(encode(kind, self.seq, self.seq * self.Te, time.monotonic(), values))

    def _receive(self, kind: Kind, seq: int | None, timeout: float) -> Packet:
        """The next packet of ``kind`` (and ``seq``), dropping any other; LinkTimeout after
        ``timeout`` seconds."""
        until = time.monotonic() + timeout
        while True:
            left = until - time.monotonic()
            if left <= 0.0:
                raise LinkTimeout(f"no {kind.name} packet" + ("" if seq is None else
                                  f" of sample {seq}") + f" from {self.where()} within "
                                  f"{timeout:g} s")
            try:
                packet = self.next_packet(left)
            except (ConnectionRefusedError, PacketError):
                continue  # a plant not (yet) listening, or stray bytes
            if packet is not None and packet.kind == kind and (seq is None or packet.seq == seq):
                return packet

    def handshake(self, timeout: float = 10.0) -> dict[str, float]:
        """HELLO until the plant answers; returns its READY values (``Te, dt, n_y, n_x, n_w``)."""
        until = time.monotonic() + timeout
        while True:
            self._send(Kind.HELLO)
            try:
                return named(self._receive(Kind.READY, None, min(HELLO_EVERY, timeout)))
            except LinkTimeout:
                if time.monotonic() > until:
                    raise LinkTimeout(f"no plant answers at {self.where()} within "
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
            raise PacketError(f"a measurement of {self.where()} has {values.size} values; "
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
        for _ in range(3):  # a packet may be lost: ask again
            self._send(Kind.STOP)
            try:
                return named(self._receive(Kind.STOPPED, None, timeout / 3))
            except LinkTimeout:
                continue
        return {}

    def __enter__(self) -> LockstepIO:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()
