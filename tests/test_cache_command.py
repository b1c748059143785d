"""``slidingmode cache``: the generated loop modules on disk, listed and cleared."""

from __future__ import annotations

import json

from numba.core import config as numba_config

from slidingmode import codegen
from slidingmode.cli import main
from slidingmode.numerics import sign

SOURCE = '''"""A generated module of the test."""
from numba import njit

from slidingmode.numerics import sign


@njit(cache=True)
def twice_sign(x):
    return 2.0 * sign(x)
'''


def test_the_command_lists_the_generated_modules_and_clears_them(tmp_path, monkeypatch,
                                                                 capsys) -> None:
    monkeypatch.setenv("SLIDINGMODE_CACHE_DIR", str(tmp_path))
    # numba's compiled cache beside the module, in __pycache__, whatever the caller's
    # NUMBA_CACHE_DIR: numba reads it into its config at import and again at each compile
    monkeypatch.delenv("NUMBA_CACHE_DIR", raising=False)
    monkeypatch.setattr(numba_config, "CACHE_DIR", "")
    module = codegen.generated_module(f"{codegen.PREFIX}cachetest", str(tmp_path), (sign,),
                                      lambda: SOURCE)
    assert module is not None and module.twice_sign(-3.0) == -2.0  # compiled: cache written
    files = codegen.cache_files()
    assert {f.suffix for f in files} >= {".py", ".nbi", ".nbc"}
    (tmp_path / "unrelated.txt").write_text("kept")

    assert main(["cache", "--json"]) == 0
    report = json.loads(capsys.readouterr().out)
    assert report["modules"] == 1 and report["files"] == len(files) and report["bytes"] > 0

    assert main(["cache", "--clear"]) == 0
    assert "removed" in capsys.readouterr().out
    assert codegen.cache_files() == [] and (tmp_path / "unrelated.txt").exists()
    assert main(["cache", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["modules"] == 0
