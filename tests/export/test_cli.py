"""``slidingmode export-c``: the two files, a verified replay, and clear refusals (exit 2)."""

from __future__ import annotations

import subprocess
from importlib.resources import files

from slidingmode.bench.c_loops import compiler
from slidingmode.cli import main
from slidingmode.export import toolchain
from tests.export.conftest import needs_cc

EXAMPLE = files("slidingmode") / "examples" / "table_5_1_twisting.toml"

USER_BLOCK = '''
from slidingmode.compiled import compiled
from slidingmode.controllers.base import Controller


@compiled
def gains_in_a_list(t, s, p, st, info, u):
    gains = [1.0, 2.0]
    u[0] = -gains[0] * s[0]


class ListGains(Controller):
    core = staticmethod(gains_in_a_list)
'''

RUN = '''
Te = 0.01
dt = 0.001
t_final = 1.0
x0 = [1.0, 0.0]
[plant]
id = "perturbed-double-integrator"
[controller]
id = "list_gains:ListGains"
'''


@needs_cc
def test_export_writes_a_header_and_a_source_that_compile_and_verify(tmp_path, capsys) -> None:
    out = tmp_path / "c"
    assert main(["export-c", str(EXAMPLE), "-o", str(out), "--verify"]) == 0
    text = capsys.readouterr().out
    assert "verified: fed the run's 8000 recorded measurements" in text
    header = (out / "sm_table_5_1_twisting.h").read_text()
    source = (out / "sm_table_5_1_twisting.c").read_text()
    for name in ("sm_table_5_1_twisting_params", "sm_table_5_1_twisting_state",
                 "void sm_table_5_1_twisting_init(", "void sm_table_5_1_twisting_reset(",
                 "void sm_table_5_1_twisting_step("):
        assert name in header
    assert [line for line in source.splitlines() if line.startswith("#include")] == [
        "#include <math.h>", '#include "sm_table_5_1_twisting.h"']
    assert "malloc" not in source
    # a program of the user's own: init, reset and one step of the exported controller
    main_c = tmp_path / "main.c"
    main_c.write_text('#include "sm_table_5_1_twisting.h"\n'
                      "int main(void) {\n"
                      "    sm_table_5_1_twisting_params p; sm_table_5_1_twisting_state s;\n"
                      "    double y[2] = {10.0, 10.0}, w[1];\n"
                      "    sm_table_5_1_twisting_init(&p); sm_table_5_1_twisting_reset(&s, &p);\n"
                      "    sm_table_5_1_twisting_step(&s, &p, 0.0, y, w);\n"
                      "    return w[0] == -75.0 ? 0 : 1;\n}\n")
    exe = tmp_path / "main"
    subprocess.run([compiler(), *toolchain.STRICT, *toolchain.EXACT, "-I", str(out),
                    str(main_c), str(out / "sm_table_5_1_twisting.c"), "-o", str(exe), "-lm"],
                   check=True)
    assert subprocess.run([str(exe)], check=False).returncode == 0  # K = gamma K_m: -75


def test_a_core_outside_the_subset_exits_2_naming_the_construct_and_line(tmp_path, capsys) -> None:
    (tmp_path / "list_gains.py").write_text(USER_BLOCK)
    run = tmp_path / "run.toml"
    run.write_text(RUN)
    assert main(["export-c", str(run), "-o", str(tmp_path / "c")]) == 2
    err = capsys.readouterr().err
    assert "list_gains.py:8: a list in list_gains.gains_in_a_list is outside the subset" in err
    assert "Traceback" not in err
    assert not (tmp_path / "c").exists()


def test_bad_input_exits_2_naming_it(tmp_path, capsys) -> None:
    assert main(["export-c", str(EXAMPLE), "-o", str(tmp_path), "--name", "9lives"]) == 2
    assert "--name='9lives' must be a C identifier" in capsys.readouterr().err
    assert main(["export-c", str(tmp_path / "none.toml"), "-o", str(tmp_path)]) == 2
    assert "cannot read the run configuration" in capsys.readouterr().err
