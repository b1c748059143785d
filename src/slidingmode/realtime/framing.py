"""Packets on a byte stream: each found by its magic and its length, resynchronised.

A datagram carries one packet, a serial line a stream of bytes. On the stream
a packet is the same bytes as in a datagram (:mod:`slidingmode.realtime.packet`):
it starts with the magic ``b"SMRT"`` and its header says how many values
follow, hence its length. :func:`take_packet` takes the first whole packet
from a receive buffer; bytes before a magic, or a header that cannot be a
packet's (a wrong version or kind, too many values: line noise, a partly
lost packet), are dropped up to the next magic, so the link resynchronises
by itself.
"""

from __future__ import annotations

from slidingmode.realtime.packet import (
    HEADER,
    MAGIC,
    MAX_VALUES,
    VALUE,
    Packet,
    PacketError,
    decode,
)


def take_packet(buffer: bytearray) -> Packet | None:
    """Remove and return the first whole packet of ``buffer``; None until one is complete.

    Garbage before it is removed too; an incomplete packet stays for the next call.
    """
    while True:
        start = buffer.find(MAGIC)
        if start < 0:
            # keep a tail that may be the start of a magic cut by the read
            del buffer[: max(0, len(buffer) - len(MAGIC) + 1)]
            return None
        del buffer[:start]
        if len(buffer) < HEADER.size:
            return None
        n = HEADER.unpack_from(buffer)[3]
        size = HEADER.size + n * VALUE.itemsize
        if n > MAX_VALUES:
            del buffer[:1]  # not a packet's header: look for the next magic
            continue
        if len(buffer) < size:
            return None
        frame = bytes(buffer[:size])
        try:
            packet = decode(frame)
        except PacketError:
            del buffer[:1]
            continue
        del buffer[:size]
        return packet
