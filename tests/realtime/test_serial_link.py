"""The serial transport: packets framed on a byte stream, the lockstep over a pseudo-terminal.

A pseudo-terminal pair is a real tty: pyserial opens its slave end as it
opens ``/dev/ttyUSB0``, and a thread plays a plant on the master end,
answering each packet as a microcontroller would.
"""

from __future__ import annotations

import os
import select
import threading
import time

import numpy as np
import pytest

from slidingmode.errors import ParameterError
from slidingmode.realtime import run
from slidingmode.realtime.framing import take_packet
from slidingmode.realtime.lockstep import LinkTimeout
from slidingmode.realtime.packet import Kind, decode, encode, named
from slidingmode.realtime.serial_link import SerialIO

pytest.importorskip("serial")

TE = 0.01


def test_packets_are_found_on_a_stream_in_pieces_and_after_noise() -> None:
    first = encode(Kind.COMMAND, 3, 0.03, 1.0, [1.5, -2.0])
    second = encode(Kind.STOP, 4, 0.04, 2.0)
    stream = b"\x00noise SMR" + first + b"SMRT\x09garbage" + second
    buffer = bytearray()
    found = []
    for i in range(0, len(stream), 7):  # as a UART delivers it, a few bytes at a time
        buffer += stream[i:i + 7]
        while (packet := take_packet(buffer)) is not None:
            found.append(packet)
    assert [(p.kind, p.seq) for p in found] == [(Kind.COMMAND, 3), (Kind.STOP, 4)]
    assert found[0].values.tolist() == [1.5, -2.0]
    assert buffer == bytearray()


def test_an_incomplete_packet_waits_for_its_end() -> None:
    packet = encode(Kind.MEASUREMENT, 1, 0.01, 0.0, [0.25])
    buffer = bytearray(packet[:-3])
    assert take_packet(buffer) is None and bytes(buffer) == packet[:-3]
    buffer += packet[-3:]
    assert decode(packet) == take_packet(buffer)


class FakePlant(threading.Thread):
    """A plant on the master end of a pty: y_{k+1} = y_k + Te w_k, in lockstep."""

    def __init__(self, fd: int) -> None:
        super().__init__(daemon=True)
        self.fd = fd
        self.y = 1.0
        self.commands: list[float] = []
        self.stopped = threading.Event()

    def send(self, kind: Kind, seq: int, values: list[float]) -> None:
        os.write(self.fd, encode(kind, seq, seq * TE, 0.0, values))

    def run(self) -> None:
        buffer = bytearray()
        while not self.stopped.is_set():
            if not select.select([self.fd], [], [], 5.0)[0]:
                return  # the test is over, or broken: end by itself
            buffer += os.read(self.fd, 4096)
            while (packet := take_packet(buffer)) is not None:
                if packet.kind == Kind.HELLO:
                    self.send(Kind.READY, 0, [TE, TE, 1, 0, 1])
                elif packet.kind == Kind.START:
                    self.send(Kind.MEASUREMENT, 0, [self.y])
                elif packet.kind == Kind.COMMAND:
                    self.commands.append(float(packet.values[0]))
                    self.y += TE * float(packet.values[0])
                    self.send(Kind.MEASUREMENT, packet.seq + 1, [self.y])
                elif packet.kind == Kind.STOP:
                    self.send(Kind.STOPPED, packet.seq, [len(self.commands), 0, 0, 0, 0])
                    self.stopped.set()


@pytest.fixture
def plant_tty():
    master, slave = os.openpty()
    plant = FakePlant(master)
    plant.start()
    try:
        yield os.ttyname(slave), plant
    finally:
        plant.stopped.set()
        plant.join(timeout=10)
        os.close(master)
        os.close(slave)


class Proportional:
    """w = -2 y: the controller of the real-time runner's interface."""

    Te = TE

    def reset(self) -> None:
        pass

    def step(self, t: float, y: np.ndarray) -> np.ndarray:
        return -2.0 * y


def test_the_lockstep_runs_over_a_serial_line(plant_tty) -> None:
    device, plant = plant_tty
    with SerialIO(device, n_outputs=1, Te=TE, timeout=2.0) as io:
        assert io.handshake(timeout=5.0) == {"Te": TE, "dt": TE, "n_y": 1.0, "n_x": 0.0,
                                             "n_w": 1.0}
        io.start(0.0)
        assert io.read().tolist() == [1.0]
        io.write([-2.0])
        assert io.read().tolist() == [1.0 - 2.0 * TE]
        assert io.seq == 1
        assert io.stop() == {"commands": 1.0, "late_commands": 0.0, "arrival_p50_us": 0.0,
                             "arrival_p99_us": 0.0, "arrival_max_us": 0.0}
    assert plant.commands == [-2.0]


def test_the_real_time_runner_drives_a_plant_on_a_serial_line(plant_tty) -> None:
    device, plant = plant_tty
    with SerialIO(device, n_outputs=1, Te=TE, timeout=2.0) as io:
        io.handshake(timeout=5.0)
        origin = time.monotonic() + 0.05
        io.start(origin)
        timing = run(Proportional(), io, 0.2, start=origin)
        io.stop()
    expected, y = [], 1.0
    for _ in range(len(timing.wake)):  # the plant's arithmetic, sample by sample
        expected.append(-2.0 * y)
        y += TE * expected[-1]
    assert len(timing.wake) == 20
    assert plant.commands == expected


def test_a_silent_port_times_out_and_a_bad_url_is_named() -> None:
    master, slave = os.openpty()
    try:
        with SerialIO(os.ttyname(slave), n_outputs=1, Te=TE, timeout=0.2) as io, \
                pytest.raises(LinkTimeout, match=r"no plant answers at /dev/pts/\d+ within 0.3 s"):
            io.handshake(timeout=0.3)
    finally:
        os.close(master)
        os.close(slave)
    with pytest.raises(ParameterError, match=r"url='/nonexistent/tty' cannot be opened as a "
                                             r"serial port"):
        SerialIO("/nonexistent/tty", n_outputs=1, Te=TE)


def test_the_ready_values_are_named() -> None:
    assert named(decode(encode(Kind.READY, 0, 0.0, 0.0, [TE, TE, 1, 0, 1])))["n_w"] == 1.0
