"""``slidingmode bench-export``: the export of a loop is checked, timed and sized."""

from __future__ import annotations

from slidingmode.bench import export
from slidingmode.cli import main
from tests.export.conftest import needs_cc


@needs_cc
def test_a_quick_bench_of_loop_a_checks_times_and_sizes_it(capsys) -> None:
    report = export.run_export_bench(["a"], quick=True)
    a = report["loops"]["a"]
    assert a["bit_for_bit"] and a["differences"] == []
    assert a["steps_timed"] == 100_000 and 0.0 < a["ns_per_step"] < a["python_ns_per_step"]
    assert a["sizes"]["x86-64"]["text"] > 0
    assert "(a)" in export.format_report(report)


def test_an_unknown_loop_exits_2_naming_the_option(capsys) -> None:
    assert main(["bench-export", "--loops", "a,z"]) == 2
    assert "--loops='a,z' must name loops among a, b, c, d" in capsys.readouterr().err
