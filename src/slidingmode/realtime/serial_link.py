"""SerialIO: the lockstep exchange over a serial line (pyserial), packets framed on the stream.

The same packets and the same lockstep as :class:`~slidingmode.realtime.udp.UdpIO`
(:mod:`slidingmode.realtime.lockstep`), on a byte stream: a microcontroller
that answers each COMMAND with the next MEASUREMENT on its UART is a plant.
The packets are found on the stream by their magic and length
(:mod:`slidingmode.realtime.framing`). pyserial opens the port: a device
(``/dev/ttyUSB0``, ``COM3``) or any of its URLs (``socket://host:port``,
``rfc2217://...``); install it with ``pip install 'slidingmode[serial]'``.

A serial line adds its transfer time to the loop: at 115 200 baud a command
of one value (36 bytes) takes about 3 ms, and USB adapters may hold bytes for
their latency timer (1-16 ms on FTDI chips; lower it to 1 ms). Raise the
baud rate, or keep Te well above the round trip (docs/deployment.md).
"""

from __future__ import annotations

import time
from typing import Any

from slidingmode import validation
from slidingmode.errors import ParameterError
from slidingmode.realtime.framing import take_packet
from slidingmode.realtime.lockstep import LockstepIO
from slidingmode.realtime.packet import Packet


def open_port(url: str, baudrate: int) -> Any:
    """The pyserial port of ``url``, non-blocking; ParameterError if it cannot be opened."""
    try:
        import serial
    except ImportError:
        raise ParameterError("SerialIO needs pyserial: pip install 'slidingmode[serial]'") from None
    try:
        return serial.serial_for_url(url, baudrate=baudrate, timeout=0)
    except (serial.SerialException, ValueError) as exc:
        raise ParameterError(f"url={url!r} cannot be opened as a serial port: {exc}") from None


class SerialIO(LockstepIO):
    """The controller's end of a serial link to a plant, answering in lockstep.

    Parameters
    ----------
    url : str
        The port: a device path or a pyserial URL.
    n_outputs, Te, timeout
        As :class:`~slidingmode.realtime.lockstep.LockstepIO`.
    baudrate : int
        The line's speed (ignored by URLs that are not serial lines).
    """

    def __init__(self, url: str, *, n_outputs: int, Te: float, timeout: float = 1.0,
                 baudrate: int = 115_200) -> None:
        super().__init__(n_outputs=n_outputs, Te=Te, timeout=timeout)
        self.url = url
        self.port = open_port(url, validation.integer("baudrate", baudrate, minimum=1))
        self.buffer = bytearray()

    def transmit(self, packet: bytes) -> None:
        self.port.write(packet)
        self.port.flush()

    def next_packet(self, timeout: float) -> Packet | None:
        until = time.monotonic() + timeout
        while True:
            packet = take_packet(self.buffer)
            left = until - time.monotonic()
            if packet is not None or left <= 0.0:
                return packet
            self.port.timeout = left
            # one byte blocks until the line speaks; then whatever has arrived
            self.buffer += self.port.read(1)
            self.buffer += self.port.read(self.port.in_waiting)

    def where(self) -> str:
        return self.url

    def close(self) -> None:
        self.port.close()
