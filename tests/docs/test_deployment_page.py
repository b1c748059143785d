"""The Python blocks of docs/deployment.md run, in the order of the page.

The C99 export section is another command's (its own test); its blocks are
not run here. The ``c`` and ``console`` blocks are shown, not run: the
commands they show are tested in tests/realtime.
"""

from __future__ import annotations

import re
from pathlib import Path

PAGE = Path(__file__).resolve().parents[2] / "docs" / "deployment.md"
FENCE = re.compile(r"```(?P<lang>\w+)\n(?P<code>.*?)```", re.S)


def python_blocks() -> list[str]:
    text = PAGE.read_text(encoding="utf-8").split("\n## C99 export")[0]
    return [m["code"] for m in FENCE.finditer(text) if m["lang"] == "python"]


def test_the_python_blocks_run(tmp_path, monkeypatch) -> None:
    monkeypatch.chdir(tmp_path)
    blocks = python_blocks()
    assert len(blocks) >= 3
    namespace: dict[str, object] = {"__name__": "deployment_page"}
    for i, code in enumerate(blocks):
        exec(compile(code, f"{PAGE.name}:python block {i}", "exec"), namespace)
    assert namespace["report"]["samples"] == 50  # type: ignore[index]


def test_the_page_keeps_a_c99_export_section() -> None:
    assert "\n## C99 export\n" in PAGE.read_text(encoding="utf-8")
