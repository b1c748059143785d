"""A core outside the translated subset is refused, naming the construct, file and line."""

from __future__ import annotations

import inspect

import pytest

from slidingmode.digital import DigitalController
from slidingmode.errors import BlockError
from slidingmode.export.c_module import export_plan
from slidingmode.export.ir import ARRAY, FLOAT
from slidingmode.export.plan import plan_of
from slidingmode.export.translate import Translator, UnsupportedCore
from slidingmode.plants.double_integrators import PerturbedDoubleIntegrator
from tests.export import bad_cores
from tests.export.probe_blocks import Probe

CONTROLLER = (FLOAT, ARRAY, ARRAY, ARRAY, ARRAY, ARRAY)


def line_of(fn: object, text: str) -> int:
    """The file line of the first source line of ``fn`` that holds ``text``."""
    lines, start = inspect.getsourcelines(fn.py_func)  # type: ignore[attr-defined]
    return start + next(i for i, line in enumerate(lines) if text in line)


@pytest.mark.parametrize(("core", "text", "construct"), [
    (bad_cores.numpy_call, "np.sqrt", "the call of np.sqrt (numpy.sqrt)"),
    (bad_cores.list_literal, "[1.0, 2.0]", "a list"),
    (bad_cores.calls_plain_python, "plain_helper(s[0])",
     "the call of plain_helper, a plain Python function"),
    (bad_cores.writing_call_inside_an_expression, "bump(st)",
     "the call of bump, which writes an array, inside a larger expression"),
    (bad_cores.float_and, "s[0] and s[1]", "`s[0] and s[1]` on the float `s[0]`"),
    (bad_cores.integer_power_of_an_integer, "n ** 2", "an integer power of an integer"),
    (bad_cores.array_arithmetic, "(s + p)", "`s + p` on an array and an array"),
])
def test_the_message_names_the_construct_and_its_file_and_line(core, text, construct) -> None:
    with pytest.raises(UnsupportedCore) as err:
        Translator().entry("controller", core, CONTROLLER)
    message = str(err.value)
    where = f"tests/export/bad_cores.py:{line_of(core, text)}: "
    assert message.startswith(where), message
    assert construct in message, message
    assert "outside the subset the C export translates" in message
    assert isinstance(err.value, BlockError)  # the CLI's bad input: exit 2


def test_a_helper_that_may_return_none_is_refused_at_its_definition() -> None:
    with pytest.raises(UnsupportedCore, match=r"bad_cores.py:\d+: a function that returns a "
                                              r"value on one path and None on another"):
        Translator().entry("controller", bad_cores.calls_returns_on_one_path, CONTROLLER)


def test_a_plain_python_core_is_refused() -> None:
    with pytest.raises(UnsupportedCore, match="plain_helper is not a compiled function"):
        Translator().entry("controller", bad_cores.plain_helper, (FLOAT,))


def test_a_fastmath_core_is_refused() -> None:
    with pytest.raises(UnsupportedCore, match="fast_core is compiled with fastmath"):
        Translator().entry("controller", bad_cores.fast_core, CONTROLLER)


def test_a_core_that_writes_its_parameters_is_refused() -> None:
    class WritesP(Probe):
        core = staticmethod(bad_cores.writes_its_parameters)

    plan = plan_of(DigitalController.for_plant(PerturbedDoubleIntegrator(), WritesP(Te=0.1)),
                   "w")
    with pytest.raises(BlockError, match=r"the controller's core \(.*bad_cores.py:\d+ "
                                         r".*writes_its_parameters\) writes its argument\(s\) p"):
        export_plan(plan, "test")


def test_a_parameter_assigned_another_type_is_refused_naming_it() -> None:
    with pytest.raises(UnsupportedCore, match=r"bad_cores.py:\d+: the int parameter n assigned "
                                              r"a float in tests.export.bad_cores.widens_an_int"):
        Translator().entry("controller", bad_cores.calls_widens_an_int, CONTROLLER)
