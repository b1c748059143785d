"""The UDP packet format: its bytes, its round trip and the datagrams it refuses."""

from __future__ import annotations

import struct

import numpy as np
import pytest

from slidingmode.realtime.packet import (
    HEADER,
    MAX_VALUES,
    Kind,
    PacketError,
    decode,
    encode,
    named,
)


def test_a_command_is_the_documented_little_endian_bytes() -> None:
    data = encode(Kind.COMMAND, 7, 0.07, 123.5, [-75.0])
    assert len(data) == 28 + 8 == HEADER.size + 8
    assert data[:4] == b"SMRT" and data[4] == 1 and data[5] == 4
    assert data[6:8] == (1).to_bytes(2, "little") and data[8:12] == (7).to_bytes(4, "little")
    assert struct.unpack("<ddd", data[12:]) == (0.07, 123.5, -75.0)


def test_a_packet_round_trips_to_the_bit() -> None:
    values = np.array([1.0 / 3.0, -0.0, np.inf, 5e-324])
    packet = decode(encode(Kind.MEASUREMENT, 2**32 - 1, 1e-3, -2.5, values))
    assert packet.kind is Kind.MEASUREMENT and packet.seq == 2**32 - 1
    assert (packet.t_sample, packet.t_sent) == (1e-3, -2.5)
    assert packet.values.tobytes() == values.tobytes()
    assert decode(encode(Kind.HELLO, 0, 0.0, 0.0)).values.size == 0


@pytest.mark.parametrize(("datagram", "message"), [
    (b"SMRT", "a packet has at least 28 bytes; got 4"),
    (b"XXXX" + encode(Kind.STOP, 0, 0.0, 0.0)[4:], "magic=b'XXXX' must be b'SMRT'"),
    (encode(Kind.STOP, 0, 0.0, 0.0)[:4] + b"\x02" + encode(Kind.STOP, 0, 0.0, 0.0)[5:],
     "version=2 must be 1"),
    (encode(Kind.STOP, 0, 0.0, 0.0)[:5] + b"\x09" + encode(Kind.STOP, 0, 0.0, 0.0)[6:],
     r"kind=9 must be one of 1 \(HELLO\)"),
    (encode(Kind.COMMAND, 0, 0.0, 0.0, [1.0, 2.0])[:-8],
     "a packet of 2 values has 44 bytes; got 36"),
])
def test_a_datagram_that_is_not_a_packet_says_why(datagram: bytes, message: str) -> None:
    with pytest.raises(PacketError, match=message):
        decode(datagram)


def test_settings_are_named_and_their_count_checked() -> None:
    ready = decode(encode(Kind.READY, 0, 0.0, 0.0, [0.01, 0.001, 2, 2, 1]))
    assert named(ready) == {"Te": 0.01, "dt": 0.001, "n_y": 2.0, "n_x": 2.0, "n_w": 1.0}
    with pytest.raises(PacketError, match=r"a READY packet has 5 values \(Te, dt, n_y, n_x, "
                                          r"n_w\); got 1"):
        named(decode(encode(Kind.READY, 0, 0.0, 0.0, [0.01])))
    with pytest.raises(PacketError, match=f"at most {MAX_VALUES} values; got {MAX_VALUES + 1}"):
        encode(Kind.COMMAND, 0, 0.0, 0.0, np.zeros(MAX_VALUES + 1))
