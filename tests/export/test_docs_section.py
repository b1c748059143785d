"""The C program of docs/deployment.md's "C99 export" section compiles against a fresh export."""

from __future__ import annotations

import re
import subprocess
from importlib.resources import files
from pathlib import Path

from slidingmode.bench.c_loops import compiler
from slidingmode.cli import main
from slidingmode.export import toolchain
from tests.export.conftest import needs_cc

PAGE = Path(__file__).resolve().parents[2] / "docs" / "deployment.md"
EXAMPLE = files("slidingmode") / "examples" / "table_5_1_twisting.toml"


@needs_cc
def test_the_page_s_c_program_compiles(tmp_path) -> None:
    section = PAGE.read_text(encoding="utf-8").split("\n## C99 export\n")[1]
    programs = [code for code in re.findall(r"```c\n(.*?)```", section, re.S)
                if '#include "sm_table_5_1_twisting.h"' in code]
    assert len(programs) == 1
    assert main(["export-c", str(EXAMPLE), "-o", str(tmp_path)]) == 0
    (tmp_path / "program.c").write_text(programs[0])
    subprocess.run([compiler(), *toolchain.STRICT, *toolchain.EXACT, "-I", str(tmp_path), "-c",
                    str(tmp_path / "program.c"), "-o", str(tmp_path / "program.o")], check=True)
