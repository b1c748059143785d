"""Every code block of docs/extending.md runs, in the order of the page.

A block after ``<!-- file: NAME -->`` is written to ``NAME`` in a fresh
folder; every other ``python`` block runs in one namespace shared by the
page (each from a file of its own, so that numba's disk cache can locate its
functions); a ``bash`` block runs line by line in that folder with this
environment's ``slidingmode`` on the path. The example ``pyproject.toml``
must name entry points that resolve to block classes.
"""

from __future__ import annotations

import os
import re
import shlex
import subprocess
import sys
import tomllib
from pathlib import Path

import pytest

from slidingmode import registry

PAGE = Path(__file__).resolve().parents[2] / "docs" / "extending.md"
FENCE = re.compile(r"(?:<!-- file: (?P<file>\S+) -->\n)?```(?P<lang>\w+)\n(?P<code>.*?)```",
                   re.S)


def blocks() -> list[tuple[str | None, str, str]]:
    return [(m["file"], m["lang"], m["code"]) for m in FENCE.finditer(PAGE.read_text())]


def test_the_page_has_the_promised_examples() -> None:
    files = [f for f, _, _ in blocks() if f]
    langs = [lang for f, lang, _ in blocks() if not f]
    assert {"duffing_blocks.py", "duffing.toml", "dirty_derivative.py",
            "pyproject-example.toml"} <= set(files)
    assert langs.count("python") >= 4 and "bash" in langs


@pytest.mark.slow
def test_every_code_block_runs(tmp_path, monkeypatch) -> None:
    monkeypatch.chdir(tmp_path)
    monkeypatch.syspath_prepend(str(tmp_path))
    # the command finds the page's modules beside the run file, with no PYTHONPATH
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    env["PATH"] = f"{Path(sys.executable).parent}{os.pathsep}{os.environ['PATH']}"
    namespace: dict[str, object] = {"__name__": "extending_page"}
    for i, (file, lang, code) in enumerate(blocks()):
        if file:
            (tmp_path / file).write_text(code)
        elif lang == "python":
            source = tmp_path / f"page_block_{i}.py"
            source.write_text(code)
            exec(compile(code, str(source), "exec"), namespace)
        elif lang == "bash":
            for line in filter(None, (ln.split("#")[0].strip() for ln in code.splitlines())):
                done = subprocess.run(shlex.split(line), cwd=tmp_path, env=env,
                                      capture_output=True, text=True, timeout=300)
                assert done.returncode == 0, f"{line}: {done.stderr}"
        else:
            pytest.fail(f"block {i} of {PAGE.name} ({lang}) is neither a file nor runnable")
    assert (tmp_path / "duffing-run" / "trajectory.json").is_file()
    example = tomllib.loads((tmp_path / "pyproject-example.toml").read_text())
    kinds = {"duffing": "plant", "integral-smc": "controller"}
    for name, target in example["project"]["entry-points"][registry.ENTRY_POINT_GROUP].items():
        cls = registry.import_class(kinds[name], target)
        assert cls.__qualname__ == target.split(":")[1]
