"""Bad input, as a new user gives it: exit 2 before the first step, one line on stderr
that names the field and its value, no traceback, nothing written.

Each case is a run file (a change of the base run), a sweep file or a command line.
"""

from __future__ import annotations

import pytest

from slidingmode.cli import main
from tests.test_cli import RUN

BASE = RUN.format(K_m=15.0).replace("x0 = [10.0, 10.0]\n", "x0 = [10.0, 10.0]\nseed = 0\n")


def changed(old: str, new: str) -> str:
    assert old in BASE, old
    return BASE.replace(old, new)


def added(text: str) -> str:
    return BASE + text


RUN_FILES = {
    # the loop's numbers
    "Te negative": (changed("Te = 0.01", "Te = -1.0"), "Te=-1.0: Input should be greater than 0"),
    "Te zero": (changed("Te = 0.01", "Te = 0"), "Te=0: Input should be greater than 0"),
    "Te a string": (changed("Te = 0.01", 'Te = "0.01"'), "Te='0.01': Input should be a valid"),
    "Te not a multiple of dt": (changed("dt = 0.001", "dt = 0.003"),
                                "Te=0.01 must be a whole multiple of dt=0.003"),
    "dt a boolean": (changed("dt = 0.001", "dt = true"), "dt=True: must be a number, not a"),
    "Te = dt = 1e-300": (changed("Te = 0.01\ndt = 0.001", "Te = 1e-300\ndt = 1e-300"),
                         "dt=1e-300: t_final/dt = 3e+300 integration steps"),
    "t_final a word": (changed("t_final = 3.0", 't_final = "long"'), "t_final='long'"),
    "t_final a boolean": (changed("t_final = 3.0", "t_final = true"), "t_final=True: must be a"),
    "t_final infinite": (changed("t_final = 3.0", "t_final = inf"),
                         "t_final=inf: t_final/dt = inf integration steps"),
    "t_final below Te": (changed("t_final = 3.0", "t_final = 0.001"),
                         "t_final=0.001 must be at least one sample period"),
    "x0 empty": (changed("x0 = [10.0, 10.0]", "x0 = []"), "x0=[]"),
    "x0 too short": (changed("x0 = [10.0, 10.0]", "x0 = [1.0]"), "x0 has 1 values; the plant"),
    "x0 a boolean": (changed("x0 = [10.0, 10.0]", "x0 = [1.0, true]"), "x0[1]=True: must be a"),
    "x0 not finite": (changed("x0 = [10.0, 10.0]", "x0 = [nan, 0.0]"), "x0=[nan, 0.0] must be"),
    "seed negative": (changed("seed = 0", "seed = -1"),
                      "seed=-1: Input should be greater than or equal to 0"),
    "seed a float": (changed("seed = 0", "seed = 1.5"), "seed=1.5: Input should be a valid "),
    "seed a boolean": (changed("seed = 0", "seed = true"), "seed=True: must be a number"),
    "method unknown": (changed("seed = 0", 'seed = 0\nmethod = "rk45"'), "method='rk45'"),
    "decimate zero": (changed("seed = 0", "seed = 0\ndecimate = 0"), "decimate=0: Input should"),
    "record_steps negative": (changed("seed = 0", "seed = 0\nrecord_steps = -1"),
                              "record_steps=-1"),
    "unknown field": (changed("seed = 0", 'seed = 0\ncolour = "red"'),
                      "colour='red': unknown field"),
    "no plant": (changed('[plant]\nid = "perturbed-double-integrator"\n', ""),
                 "plant: missing; expected plant to be given"),
    # blocks
    "controller id misspelt": (changed('"twisting"', '"twistng"'),
                               "controller.id='twistng': unknown controller 'twistng'"),
    "controller id empty": (changed('"twisting"', '""'), "controller.id='': String should"),
    "controller id a number": (changed('id = "twisting"', "id = 3"),
                               "controller.id=3: Input should be a valid string"),
    "controller parameter unknown": (changed("gamma = 5.0", "gamma = 5.0\nKx = 1.0"),
                                     "controller 'twisting' has no parameter 'Kx'"),
    "K_m negative": (changed("K_m = 15.0", "K_m = -15.0"), "K_m=-15.0 must be > 0"),
    "K_m a boolean": (changed("K_m = 15.0", "K_m = true"), "K_m=True must be a real number"),
    "K_m a word": (changed("K_m = 15.0", 'K_m = "big"'), "K_m='big' must be a real number"),
    "gamma too small": (changed("gamma = 5.0", "gamma = 0.5"), "gamma=0.5 must be > 1"),
    "plant parameter unknown": (changed('"perturbed-double-integrator"\n',
                                        '"perturbed-double-integrator"\nmass = 2.0\n'),
                                "plant 'perturbed-double-integrator' has no parameter 'mass'"),
    "estimator unknown": (added('[estimator]\nid = "nope"\n'),
                          "estimator.id='nope': unknown estimator 'nope'"),
    "scheme unknown": (added('[scheme]\nid = "nope"\n'), "scheme.id='nope': unknown scheme"),
    "reference parameter unknown": (added('[reference]\nid = "sines"\nfoo = 1\n'),
                                    "reference 'sines' has no parameter 'foo'"),
    "user module missing": (changed('"twisting"', '"nosuch_pkg.laws:Law"'),
                            "controller.id='nosuch_pkg.laws:Law': cannot import module"),
    "user class of another kind": (changed('"twisting"', '"tests.user_blocks:Duffing"'),
                                   "Duffing is a plant, not a controller"),
    # noise, bounds, limits, metrics
    "noise kind unknown": (added('[noise]\nkind = "pink"\n'), "noise.kind='pink'"),
    "noise amplitude negative": (added('[noise]\nkind = "uniform"\namplitude = -1.0\n'),
                                 "noise.amplitude=-1.0 must be >= 0"),
    "noise amplitude a boolean": (added('[noise]\nkind = "uniform"\namplitude = true\n'),
                                  "noise.amplitude=True: must be a number, not a boolean"),
    "noise field unknown": (added('[noise]\ncolour = "white"\n'),
                            "noise.colour='white': unknown field"),
    "bounds b_M below b_m": (added("[bounds]\nb_m = 2.0\nb_M = 1.0\n"),
                             "b_M=1.0 must be >= b_m=2.0"),
    "bound negative": (added("[bounds]\na_M = -1.0\n"), "bounds.a_M=-1.0"),
    "bound unknown": (added("[bounds]\nx_M = 1.0\n"), "bounds.x_M=1.0: unknown field"),
    "limit of no state": (added("[limits]\nz9 = 1.0\n"), "limits names state 'z9'"),
    "limit negative": (added("[limits]\nz1 = -1.0\n"), "limits.z1=-1.0"),
    "window reversed": (added("[metrics]\nwindow = [2.0, 1.0]\n"),
                        "metrics.window=[2.0, 1.0] must have window[0] <= window[1]"),
    "window past t_final": (added("[metrics]\nwindow = [2.0, 5.0]\n"),
                            "metrics.window=[2.0, 5.0] must lie within [0, t_final]"),
    "window negative": (added("[metrics]\nwindow = [-1.0, 2.0]\n"), "metrics.window[0]=-1.0"),
    "window between samples": (added("[metrics]\nwindow = [2.995, 3.0]\n"),
                               "metrics.window=[2.995, 3.0] holds no recorded sample"),
    "band zero": (added("[metrics]\nband = 0\n"), "metrics.band=0: Input should be greater"),
    "metrics field unknown": (added("[metrics]\nstart = 1.0\n"), "metrics.start=1.0: unknown"),
    # the file itself
    "malformed TOML": ("Te = [oops\n", "malformed TOML"),
}


def one_error_line(err: str, expected: str) -> None:
    lines = err.splitlines()
    assert len(lines) == 1, err
    assert lines[0].startswith("error: ") and expected in lines[0], (lines[0], expected)
    assert "Traceback" not in err


@pytest.mark.parametrize("case", RUN_FILES)
def test_a_bad_run_file_is_one_line_exit_2_and_nothing_written(case, tmp_path, capsys) -> None:
    text, expected = RUN_FILES[case]
    run = tmp_path / "run.toml"
    run.write_text(text)
    assert main(["simulate", str(run), "--out", str(tmp_path / "out"), "--quiet"]) == 2
    one_error_line(capsys.readouterr().err, expected)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["run.toml"]


def test_a_run_file_that_is_not_utf8_or_not_a_file(tmp_path, capsys) -> None:
    run = tmp_path / "run.toml"
    run.write_bytes(b"Te = 0.01 # caf\xe9\n")
    assert main(["simulate", str(run), "--out", str(tmp_path / "out")]) == 2
    one_error_line(capsys.readouterr().err, "run.toml: the run configuration is not UTF-8 text "
                                            "(byte 0xe9 at offset 15)")
    for path in (tmp_path / "missing.toml", tmp_path):
        assert main(["simulate", str(path), "--out", str(tmp_path / "out")]) == 2
        one_error_line(capsys.readouterr().err, "cannot read the run configuration")
    assert not (tmp_path / "out").exists()


@pytest.mark.parametrize(("options", "expected"), [
    (["--format", "xls"], "--format='xls' must be 'parquet' or 'csv'"),
    (["--out", "{tmp}/a.txt"], "is not a folder this user can write to (a file is in the way)"),
    (["--out", "{tmp}/a.txt/sub"], "is not a folder this user can write to (a file is in the"),
])
def test_bad_simulate_options_are_refused_before_the_run(options, expected, tmp_path,
                                                         capsys) -> None:
    (tmp_path / "run.toml").write_text(BASE)
    (tmp_path / "a.txt").write_text("mine")
    args = [o.format(tmp=tmp_path) for o in options]
    assert main(["simulate", str(tmp_path / "run.toml"), *args]) == 2
    one_error_line(capsys.readouterr().err, expected)
    assert (tmp_path / "a.txt").read_text() == "mine"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.txt", "run.toml"]


SWEEP = """\
base = "run.toml"
chunk_size = 2
[grid]
"controller.K_m" = [10.0, 20.0]
[random]
samples = 2
seed = 1
[random.parameters]
"plant.A" = { uniform = [2.0, 6.0] }
"""

SWEEP_FILES = {
    "chunk_size zero": (SWEEP.replace("chunk_size = 2", "chunk_size = 0"), "chunk_size=0"),
    "chunk_size a boolean": (SWEEP.replace("chunk_size = 2", "chunk_size = true"),
                             "chunk_size=True: must be a number"),
    "nothing varies": ('base = "run.toml"\n', "a sweep needs a [grid] or a [random] table"),
    "grid empty": (SWEEP.replace("[10.0, 20.0]", "[]"), "grid.controller.K_m is empty"),
    "grid value bad": (SWEEP.replace("[10.0, 20.0]", "[10.0, -1.0]"),
                       "sweep point 2 (controller.K_m=-1.0, plant.A="),
    "key names no parameter": (SWEEP.replace('"controller.K_m"', '"controller.K_mm"'),
                               "has no parameter 'K_mm'"),
    "key through a number": (SWEEP.replace('"controller.K_m"', '"x0.first"'),
                             "sweep key 'x0.first': 'x0' is not a table of the run"),
    "high below low": (SWEEP.replace("[2.0, 6.0]", "[6.0, 2.0]"),
                       "uniform=[6.0, 2.0] must have high >= low"),
    "two distributions": (SWEEP.replace("uniform = [2.0, 6.0]",
                                        "uniform = [2.0, 6.0], choice = [1.0]"),
                          "give exactly one of uniform, loguniform, integers, choice"),
    "loguniform from zero": (SWEEP.replace("uniform = [2.0, 6.0]", "loguniform = [0.0, 6.0]"),
                             "loguniform=[0.0, 6.0] must have low > 0"),
    "random seed negative": (SWEEP.replace("seed = 1", "seed = -1"),
                             "random.seed=-1: Input should be greater than or equal to 0"),
    "no samples": (SWEEP.replace("samples = 2", "samples = 0"), "random.samples=0"),
    "base missing": (SWEEP.replace('"run.toml"', '"missing.toml"'),
                     "cannot read the base run configuration"),
    "unknown table": (SWEEP + "[extra]\nx = 1\n", "extra={'x': 1}: unknown field"),
}


@pytest.mark.parametrize("case", SWEEP_FILES)
def test_a_bad_sweep_file_is_one_line_exit_2_and_nothing_written(case, tmp_path,
                                                                  capsys) -> None:
    text, expected = SWEEP_FILES[case]
    (tmp_path / "run.toml").write_text(BASE)
    (tmp_path / "sweep.toml").write_text(text)
    assert main(["sweep", str(tmp_path / "sweep.toml"), "--quiet"]) == 2
    one_error_line(capsys.readouterr().err, expected)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["run.toml", "sweep.toml"]


@pytest.mark.parametrize(("out", "expected"), [
    ("sweep.toml", "--out='{tmp}/sweep.toml' exists and is not a slidingmode sweep table; it "
                   "is left as it is"),
    ("run.toml", "--out='{tmp}/run.toml' exists and is not a slidingmode sweep table"),
    ("notes.txt", "--out='{tmp}/notes.txt' exists and is not a slidingmode sweep table"),
    ("folder", "--out='{tmp}/folder' is a folder; give the path of the Parquet table"),
    ("notes.txt/t.parquet", "'{tmp}/notes.txt' is not a folder this user can write to"),
])
def test_sweep_never_replaces_a_file_that_is_not_its_table(out, expected, tmp_path,
                                                           capsys) -> None:
    (tmp_path / "run.toml").write_text(BASE)
    (tmp_path / "sweep.toml").write_text(SWEEP)
    (tmp_path / "notes.txt").write_text("my notes")
    (tmp_path / "folder").mkdir()
    before = {p.name: p.read_bytes() for p in tmp_path.iterdir() if p.is_file()}
    assert main(["sweep", str(tmp_path / "sweep.toml"), "--quiet", "--out",
                 str(tmp_path / out)]) == 2
    one_error_line(capsys.readouterr().err, expected.format(tmp=tmp_path))
    assert {p.name: p.read_bytes() for p in tmp_path.iterdir() if p.is_file()} == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["folder", "notes.txt", "run.toml",
                                                          "sweep.toml"]


def test_a_chunk_folder_that_is_not_a_sweeps_is_left_alone(tmp_path, capsys) -> None:
    (tmp_path / "run.toml").write_text(BASE)
    (tmp_path / "sweep.toml").write_text(SWEEP)
    (tmp_path / "sweep.parquet.chunks").mkdir()
    (tmp_path / "sweep.parquet.chunks" / "mine.txt").write_text("mine")
    for restart in ([], ["--restart"]):
        assert main(["sweep", str(tmp_path / "sweep.toml"), "--quiet", *restart]) == 2
        one_error_line(capsys.readouterr().err, "sweep.parquet.chunks exists and holds no "
                                                "sweep's chunks (no sweep.json)")
    assert (tmp_path / "sweep.parquet.chunks" / "mine.txt").read_text() == "mine"
    assert not (tmp_path / "sweep.parquet").exists()


@pytest.mark.parametrize(("address", "expected"), [
    ("foo://127.0.0.1:8786", "--scheduler='foo://127.0.0.1:8786': scheme 'foo' is not one of "
                             "tcp, tls, ws, wss, ucx"),
    ("http://127.0.0.1:8786", "scheme 'http' is not one of"),
    ("tcp://127.0.0.1", "--scheduler='tcp://127.0.0.1': it is not [scheme://]host:port"),
    ("tcp://127.0.0.1:99999", "--scheduler='tcp://127.0.0.1:99999': port 99999 is not in"),
    ("127.0.0.1:notaport", "it is not [scheme://]host:port"),
    ("", "--scheduler='': it is not [scheme://]host:port"),
])
def test_a_bad_scheduler_address_is_named_before_the_sweep(address, expected, tmp_path,
                                                           capsys) -> None:
    (tmp_path / "run.toml").write_text(BASE)
    (tmp_path / "sweep.toml").write_text(SWEEP)
    assert main(["sweep", str(tmp_path / "sweep.toml"), "--quiet", "--scheduler",
                 address]) == 2
    one_error_line(capsys.readouterr().err, expected)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["run.toml", "sweep.toml"]


def test_an_unreachable_scheduler_is_bad_input(tmp_path, capsys, monkeypatch) -> None:
    import socket

    from slidingmode import sweep

    pytest.importorskip("distributed")
    monkeypatch.setattr(sweep, "CONNECT_TIMEOUT", 1.0)
    with socket.socket() as s:  # a free port that nothing listens on
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    (tmp_path / "run.toml").write_text(BASE)
    (tmp_path / "sweep.toml").write_text(SWEEP)
    assert main(["sweep", str(tmp_path / "sweep.toml"), "--quiet", "--scheduler",
                 f"tcp://127.0.0.1:{port}"]) == 2
    one_error_line(capsys.readouterr().err,
                   f"--scheduler='tcp://127.0.0.1:{port}': cannot reach the scheduler")


def test_other_commands_name_their_bad_input(tmp_path, capsys) -> None:
    (tmp_path / "run.toml").write_text(BASE)
    assert main(["check", str(tmp_path / "run.toml")]) == 2  # no [bounds] to check against
    one_error_line(capsys.readouterr().err, "give them in the bounds table of the run file")
    assert main(["check", str(tmp_path / "missing.toml")]) == 2
    one_error_line(capsys.readouterr().err, "cannot read the run configuration")
    assert main(["reproduce", "table_99_1", "--out", str(tmp_path / "r")]) == 2
    one_error_line(capsys.readouterr().err, "table_99_1")
    (tmp_path / "r.txt").write_text("mine")
    assert main(["reproduce", "fig_1_4", "--out", str(tmp_path / "r.txt")]) == 2
    one_error_line(capsys.readouterr().err, "is not a folder this user can write to")
    assert main(["list", "--params", "nope"]) == 2
    one_error_line(capsys.readouterr().err, "--params='nope' names no block")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["r.txt", "run.toml"]


@pytest.mark.parametrize("argv", [["nope"], ["list", "--nope"], ["simulate"],
                                  ["sweep", "--scheduler"]])
def test_usage_errors_exit_2_without_a_traceback(argv, capsys) -> None:
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert "Error" in err and "Traceback" not in err
