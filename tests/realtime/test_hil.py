"""HIL on loopback: a plant server process and the digital controller against it, Te = 10 ms.

Timing bounds are loose (a loaded 2-core machine wakes late); the bench
(``slidingmode bench-hil``) reports them precisely. A command that reaches
the plant after the first plant step of its sample (late) changes the loop:
the plant holds the previous command for the steps before it, a delay that
raises the chattering (in a PlantStepper loop from the origin, mean|z1| over
[0.5, 2.5] s grows by 6 % for 1 ms at every sample, 16 % for 2 ms, 2.5 times
for 5 ms). So the test asks for the bits of simulate() when every command is
on time, and otherwise only for the order of the accuracy (a factor of 2 when
no deadline is missed), as a loaded 2-core machine delays commands by
milliseconds; the 10 % of Table 5.1 over its ten seconds is the bench's.
"""

from __future__ import annotations

import json
import socket
import threading
import time

import numpy as np
import pandas as pd
import pytest

from slidingmode.cli import main
from slidingmode.config import build, load_config
from slidingmode.realtime import bench
from slidingmode.realtime.packet import Kind, encode
from slidingmode.realtime.plant_process import plant_process
from slidingmode.realtime.plant_server import PlantServer
from slidingmode.realtime.udp import UdpIO

#: Table 5.1's TWLC on (5.1) (the bench's run file), from the origin: the steady
#: chattering from the start, with sensor noise
EXTRA = """
[noise]
kind = "uniform"
amplitude = 1e-4

[metrics]
window = [0.5, 2.5]
"""


def hil_run_file(Te: float) -> str:
    return bench.run_file(Te, 80.0).replace("x0 = [10.0, 10.0]", "x0 = [0.0, 0.0]") + EXTRA


@pytest.fixture
def run_file(tmp_path):
    path = tmp_path / "twlc.toml"
    path.write_text(hil_run_file(0.01))
    return path


def test_the_controller_against_the_plant_process_writes_simulates_outputs(
        run_file, tmp_path, capsys) -> None:
    other = tmp_path / "other.toml"
    other.write_text(hil_run_file(0.02))
    out = tmp_path / "out"
    # a long idle timeout: the controller compiles and simulates before its first packet
    with plant_process(run_file, idle_timeout=120.0) as plant:
        where = f"udp://127.0.0.1:{plant.address[1]}"
        # another run file's loop is refused before it starts the plant
        assert main(["hil", "control", str(other), "--plant", where, "--duration", "1"]) == 2
        assert "runs another loop: Te=0.01 (this run file: 0.02)" in capsys.readouterr().err
        assert main(["hil", "control", str(run_file), "--plant", where, "--duration", "2.5",
                     "--out", str(out), "--json"]) == 0
    assert plant.returncode == 0, plant.output
    assert "stopped (stop packet): 250 commands" in "".join(plant.output)
    report = json.loads(capsys.readouterr().out)
    for name in ("trajectory.parquet", "trajectory.json", "metrics.json", "figure.png",
                 "timing.json", "timing.png"):
        assert (out / name).stat().st_size > 0, name
    timing, comparison = report["timing"], report["comparison"]
    assert timing["samples"] == 250 and report["plant"]["commands"] == 250
    assert timing["latency_us"]["p50"] < 10_000  # loose: half the samples within Te
    df = pd.read_parquet(out / "trajectory.parquet")
    assert len(df) == 250 and np.all(np.isfinite(df["x.z1"]))
    reference = build(load_config(run_file).model_copy(update={"t_final": 2.5})).simulate()
    assert np.array_equal(df["y.z1"].to_numpy()[:1], reference.y[:1, 0])  # sample 0: same noise
    assert comparison["window"] == [0.5, 2.5]
    if timing["deadline_misses"] == 0:
        ratio = comparison["mean_abs"]["x.z1"]["ratio"]
        assert 0.5 <= ratio <= 2.0, comparison
    if report["plant"]["late_commands"] == 0:
        assert comparison["identical"]
        assert np.array_equal(df["x.z1"].to_numpy(), reference.x[:, 0])


def test_the_plant_server_ends_by_itself_when_idle(run_file) -> None:
    server = PlantServer(build(load_config(run_file)), ("127.0.0.1", 0), idle_timeout=0.3)
    started = time.monotonic()
    try:
        assert server.serve() == "idle"
    finally:
        server.close()
    assert 0.3 <= time.monotonic() - started < 5.0
    assert server.report()["commands"] == 0


@pytest.mark.parametrize(("args", "message"), [
    (["plant", "{run}", "--listen", "10.1.2.3:5000"],
     "--listen host='10.1.2.3' must be a loopback address"),
    (["plant", "{run}", "--listen", "127.0.0.1"], "--listen='127.0.0.1' must be HOST:PORT"),
    (["plant", "{run}", "--listen", "127.0.0.1:0", "--idle-timeout", "0"],
     "--idle-timeout=0.0 must be > 0"),
    (["control", "{run}", "--plant", "tcp://127.0.0.1:5000", "--duration", "1"],
     "--plant='tcp://127.0.0.1:5000' must be HOST:PORT or udp://HOST:PORT"),
    (["control", "{run}", "--plant", "udp://127.0.0.1:0", "--duration", "1"],
     "with a port in 1..65535"),
    (["control", "{run}", "--plant", "udp://127.0.0.1:5000", "--duration", "-1"],
     "--duration=-1.0 must be > 0"),
])
def test_bad_options_exit_2_naming_the_option(run_file, capsys, args, message) -> None:
    argv = [a.format(run=run_file) for a in args]
    assert main(["hil", *argv]) == 2
    err = capsys.readouterr().err
    assert message in err and "Traceback" not in err


def test_no_plant_is_an_error_after_the_connect_timeout(run_file, capsys) -> None:
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        s.bind(("127.0.0.1", 0))  # a port nobody answers on
        port = s.getsockname()[1]
        assert main(["hil", "control", str(run_file), "--plant", f"127.0.0.1:{port}",
                     "--duration", "1", "--connect-timeout", "0.3"]) == 1
    assert f"no plant answers at udp://127.0.0.1:{port} within 0.3 s" in capsys.readouterr().err


def test_a_late_command_acts_from_the_plant_step_of_its_arrival(run_file) -> None:
    server = PlantServer(build(load_config(run_file)), ("127.0.0.1", 0), idle_timeout=5.0)
    thread = threading.Thread(target=server.serve, daemon=True)
    thread.start()
    try:
        with UdpIO(server.address, n_outputs=2, Te=0.01, timeout=2.0) as io:
            assert io.handshake(5.0) == {"Te": 0.01, "dt": 0.001, "n_y": 2.0, "n_x": 2.0,
                                         "n_w": 1.0}
            io.start(time.monotonic() - 0.5)  # sample 0 was half a second ago
            y0 = io.read()
            assert np.array_equal(io.state, [0.0, 0.0]) and np.all(np.abs(y0) <= 1e-4)
            io.write([1.0])
            io.read()
            # the plant held w = 0 for the 500-odd steps before the command arrived
            assert io.t_measured >= 0.5 and np.isfinite(io.state).all()
            io.sock.send(encode(Kind.COMMAND, 0, 0.0, 0.0, [99.0]))  # a repeat: ignored
            report = io.stop()
    finally:
        thread.join(5.0)
        server.close()
    assert not thread.is_alive()
    assert report["commands"] == 1 and report["late_commands"] == 1
    assert report["arrival_p50_us"] >= 0.5e6
