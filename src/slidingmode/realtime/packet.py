"""The packet format of the UDP transport: a fixed little-endian header and float64 values.

Every datagram is one packet::

    offset  size  type      field
    0       4     bytes     magic, b"SMRT"
    4       1     uint8     version, 1
    5       1     uint8     kind (:class:`Kind`)
    6       2     uint16    n, the number of values
    8       4     uint32    seq, the sample number k the packet belongs to
    12      8     float64   t_sample, the time of the sample (k Te, or the plant's time)
    20      8     float64   t_sent, the sender's clock when it sent the packet (s)
    28      8 n   float64   the values

All little-endian (``struct`` format ``<4sBBHIdd``, then ``<f8`` each): 28
bytes and 8 per value, 44 bytes for a command of one input. A controller and
a plant exchange them in lockstep (:mod:`slidingmode.realtime.udp`): the plant
answers ``START`` with the measurement of sample 0 and each ``COMMAND`` of
sample k with the measurement of sample k + 1, taken at ``(k + 1) Te``.
"""

from __future__ import annotations

import struct
from enum import IntEnum
from typing import NamedTuple

import numpy as np
from numpy.typing import ArrayLike

MAGIC = b"SMRT"
VERSION = 1
HEADER = struct.Struct("<4sBBHIdd")
#: the most values a packet carries (a datagram stays below 9 kB)
MAX_VALUES = 1024
VALUE = np.dtype("<f8")


class Kind(IntEnum):
    """What a packet says, and its values."""

    #: controller -> plant: are you there? (no values)
    HELLO = 1
    #: plant -> controller: ``(Te, dt, n_y, n_x, n_w)`` of the plant's run (:data:`FIELDS`)
    READY = 2
    #: controller -> plant: ``(origin,)``, the controller's monotonic time of sample 0
    START = 3
    #: controller -> plant: the command ``w`` of sample ``seq``
    COMMAND = 4
    #: plant -> controller: the measurement ``y`` of sample ``seq``, then (from a
    #: simulated plant) its true state ``x``
    MEASUREMENT = 5
    #: controller -> plant: end of the run (no values)
    STOP = 6
    #: plant -> controller: the plant's timing of the run (:data:`FIELDS`)
    STOPPED = 7


#: the names of the values of the packets that carry settings rather than signals
FIELDS: dict[Kind, tuple[str, ...]] = {
    Kind.READY: ("Te", "dt", "n_y", "n_x", "n_w"),
    Kind.START: ("origin",),
    # commands received, those that reached the plant after the first integration
    # step of their sample, and when the commands reached it after their sample's time
    Kind.STOPPED: ("commands", "late_commands", "arrival_p50_us", "arrival_p99_us",
                   "arrival_max_us"),
}


class PacketError(ValueError):
    """A datagram that is not a packet of this format."""


class Packet(NamedTuple):
    """One decoded packet."""

    kind: Kind
    seq: int
    t_sample: float
    t_sent: float
    values: np.ndarray


def encode(kind: Kind, seq: int, t_sample: float, t_sent: float,
           values: ArrayLike = ()) -> bytes:
    """The datagram of one packet."""
    data = np.ascontiguousarray(values, dtype=VALUE).ravel()
    if data.size > MAX_VALUES:
        raise PacketError(f"a packet carries at most {MAX_VALUES} values; got {data.size}")
    return HEADER.pack(MAGIC, VERSION, int(kind), data.size, seq, t_sample, t_sent) + \
        data.tobytes()


def decode(datagram: bytes) -> Packet:
    """The packet in ``datagram``; :class:`PacketError` says what is wrong with one that is not."""
    if len(datagram) < HEADER.size:
        raise PacketError(f"a packet has at least {HEADER.size} bytes; got {len(datagram)}")
    magic, version, kind, n, seq, t_sample, t_sent = HEADER.unpack_from(datagram)
    if magic != MAGIC:
        raise PacketError(f"magic={magic!r} must be {MAGIC!r}")
    if version != VERSION:
        raise PacketError(f"version={version} must be {VERSION}")
    if kind not in Kind._value2member_map_:
        raise PacketError(f"kind={kind} must be one of "
                          f"{', '.join(f'{k.value} ({k.name})' for k in Kind)}")
    expected = HEADER.size + n * VALUE.itemsize
    if len(datagram) != expected:
        raise PacketError(f"a packet of {n} values has {expected} bytes; got {len(datagram)}")
    values = np.frombuffer(datagram, dtype=VALUE, count=n, offset=HEADER.size)
    return Packet(Kind(kind), seq, t_sample, t_sent, values.astype(np.float64))


def named(packet: Packet) -> dict[str, float]:
    """The values of a READY, START or STOPPED packet by their :data:`FIELDS` names."""
    names = FIELDS[packet.kind]
    if packet.values.size != len(names):
        raise PacketError(f"a {packet.kind.name} packet has {len(names)} values "
                          f"({', '.join(names)}); got {packet.values.size}")
    return dict(zip(names, map(float, packet.values), strict=True))
