"""UdpIO: the controller's end of a UDP link to a plant, in the packets of packet.py.

One datagram carries one packet, each way per sample, in the lockstep exchange
drawn in :mod:`slidingmode.realtime.lockstep`.

:meth:`UdpIO.read` returns the measurement of the current sample and
:meth:`UdpIO.write` sends its command, so a :class:`UdpIO` is the ``io`` of
:func:`slidingmode.realtime.run`. A rig that answers as the plant above (a
microcontroller sampling its sensors at each command) needs nothing else.
"""

from __future__ import annotations

import socket

from slidingmode.errors import ParameterError
from slidingmode.realtime.lockstep import LockstepIO
from slidingmode.realtime.packet import Packet, decode

#: the largest datagram a plant sends (a header and packet.MAX_VALUES values)
BUFFER = 1 << 14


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


class UdpIO(LockstepIO):
    """A connected UDP socket to a plant, answering in lockstep (one packet a datagram).

    Parameters
    ----------
    address : (host, port)
        The plant's address.
    n_outputs, Te, timeout
        As :class:`~slidingmode.realtime.lockstep.LockstepIO`.
    """

    def __init__(self, address: tuple[str, int], *, n_outputs: int, Te: float,
                 timeout: float = 1.0) -> None:
        super().__init__(n_outputs=n_outputs, Te=Te, timeout=timeout)
        self.address = address
        self.sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.sock.connect(address)

    def transmit(self, packet: bytes) -> None:
        self.sock.send(packet)

    def next_packet(self, timeout: float) -> Packet | None:
        self.sock.settimeout(timeout)
        try:
            return decode(self.sock.recv(BUFFER))
        except TimeoutError:
            return None

    def where(self) -> str:
        return f"udp://{self.address[0]}:{self.address[1]}"

    def close(self) -> None:
        self.sock.close()
