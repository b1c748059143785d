"""Each mistake a new user makes in a block of their own gives one clear error.

The messages name the block, the core, the array and the index (issue 11's
list): reads past ``needs``, writes past ``info_names``, a derivative
returned instead of written, a parameter assigned after construction, ``**``
that differs between the compiled and Python paths, a class passed for an
instance, an allocation in a compiled core, a missing core or one of the
wrong arity.
"""

from __future__ import annotations

import pytest

from slidingmode import BlockError, ParameterError, simulate
from tests.blocks.user_module import user_module
from tests.user_blocks import Duffing

#: a law for the plants under test: u = -sigma
LAW = """
@compiled
def law(t, s, p, st, info, u):
    u[0] = -s[0]


class Law(Controller):
    core = staticmethod(law)
"""

LOOP = {"Te": 0.01, "dt": 1e-3, "t_final": 0.5, "x0": [1.3, 0.1]}


def controller_module(tmp_path, core_body: str, class_lines: str = ""):
    """A module with Duffing and a controller ``UserLaw`` whose core is ``core_body``;
    its ``p`` is ``(Te, K)``: a controller's parameters pack after the inherited Te."""
    return user_module(tmp_path, f"""

@compiled
def user_core(t, s, p, st, info, u):
{core_body}


class UserLaw(Controller):
    K = Param("gain", check=positive)
    core = staticmethod(user_core)
{class_lines}
""")


def test_a_read_beyond_needs_names_the_array_and_index(tmp_path) -> None:
    mod = controller_module(tmp_path, "    u[0] = -p[1] * (s[0] + s[1])")
    with pytest.raises(BlockError, match=r"UserLaw\.core reads s\[1\]: s has 1 entry "
                                         r"\(the controller declares needs = 1\)"):
        simulate(Duffing(), mod.UserLaw(Te=0.01, K=2.0), **LOOP)


def test_a_write_beyond_info_names_is_caught_before_it_corrupts_memory(tmp_path) -> None:
    mod = controller_module(tmp_path, "    u[0] = -p[1] * s[0]\n    info[3] = 1.0",
                            '    info_names = ("K",)')
    with pytest.raises(BlockError, match=r"UserLaw\.core writes info\[3\]: info has 1 entry "
                                         r"\(the controller declares info_names = \('K',\)\)"):
        simulate(Duffing(), mod.UserLaw(Te=0.01, K=2.0), **LOOP)


def test_a_derivative_returned_instead_of_written_is_refused(tmp_path) -> None:
    mod = user_module(tmp_path, LAW + """

def returning_rhs(t, x, w, p, dx):
    return np.array([x[1], w[0]])


class Returning(Plant):
    state_names = ("q", "v")
    rhs_core = staticmethod(returning_rhs)
""")
    with pytest.raises(BlockError, match=r"Returning\.rhs_core returns ndarray .*writes its "
                                         r"results into its output array"):
        simulate(mod.Returning(), mod.Law(Te=0.01), **LOOP)


def test_an_output_left_unwritten_is_named(tmp_path) -> None:
    mod = user_module(tmp_path, LAW + """

@compiled
def half_rhs(t, x, w, p, dx):
    dx[0] = x[1]


class Half(Plant):
    state_names = ("q", "v")
    rhs_core = staticmethod(half_rhs)
""")
    with pytest.raises(BlockError, match=r"Half\.rhs_core never writes dx\[1\]"):
        simulate(mod.Half(), mod.Law(Te=0.01), **LOOP)


def test_a_parameter_has_one_home_assignment_is_refused_and_replace_repacks(tmp_path) -> None:
    mod = controller_module(tmp_path, "    u[0] = -p[1] * s[0]")
    ctrl = mod.UserLaw(Te=0.01, K=2.0)
    with pytest.raises(AttributeError, match=r"UserLaw\.K cannot be assigned.*replace\(K=1\)"):
        ctrl.K = 1
    changed = ctrl.replace(K=5.0)
    assert (ctrl.K, changed.K) == (2.0, 5.0)
    assert ctrl.step(0.0, [1.0]) == -2.0
    assert changed.step(0.0, [1.0]) == -5.0
    assert repr(changed) == "UserLaw(Te=0.01, K=5.0)"
    assert changed.config == {"Te": 0.01, "K": 5.0}


def test_a_power_that_differs_between_the_paths_is_reported_with_the_remedy(tmp_path) -> None:
    mod = controller_module(tmp_path, "    u[0] = -p[1] * s[0] ** 3")
    with pytest.raises(BlockError, match=r"UserLaw\.core: compiled and Python versions differ "
                                         r"in u\[0\].*x\*x\*x rather than x\*\*3"):
        simulate(Duffing(), mod.UserLaw(Te=0.01, K=2.0), **LOOP)


def test_a_class_passed_for_an_instance_is_named(tmp_path) -> None:
    mod = controller_module(tmp_path, "    u[0] = -p[1] * s[0]")
    with pytest.raises(ParameterError, match=r"plant=Duffing is a class; pass an instance"):
        simulate(Duffing, mod.UserLaw(Te=0.01, K=2.0), **LOOP)
    with pytest.raises(ParameterError, match=r"controller=UserLaw is a class"):
        simulate(Duffing(), mod.UserLaw, **LOOP)


def test_an_allocation_in_a_compiled_core_is_one_message_at_the_users_line(tmp_path) -> None:
    mod = controller_module(tmp_path, "    work = np.zeros(3)\n    u[0] = work[0] - p[1] * s[0]")
    with pytest.raises(BlockError) as err:
        simulate(Duffing(), mod.UserLaw(Te=0.01, K=2.0), **LOOP)
    message = str(err.value)
    assert "\n" not in message
    assert f"does not compile at {mod.__file__}:" in message
    line = int(message.split(f"{mod.__file__}:")[1].split(":")[0])
    assert "np.zeros(3)" in open(mod.__file__).read().splitlines()[line - 1]
    assert "may not allocate" in message


def test_an_error_in_a_core_is_one_message_at_the_users_line(tmp_path) -> None:
    mod = controller_module(tmp_path, '    u[0] = s[0] + "one"')
    with pytest.raises(BlockError) as err:
        simulate(Duffing(), mod.UserLaw(Te=0.01, K=2.0), **LOOP)
    message = str(err.value)
    assert "\n" not in message
    assert f"UserLaw.core raises UFuncTypeError at {mod.__file__}:" in message
    line = int(message.split(f"{mod.__file__}:")[1].split(":")[0])
    assert '"one"' in open(mod.__file__).read().splitlines()[line - 1]


def test_a_missing_core_or_a_wrong_arity_is_refused_at_class_creation(tmp_path) -> None:
    with pytest.raises(BlockError, match=r"NoCore has no core: a controller needs core with 6 "
                                         r"arguments"):
        user_module(tmp_path, "class NoCore(Controller):\n    pass\n")
    with pytest.raises(BlockError, match=r"Short.rhs_core takes 4 arguments; a plant's rhs_core "
                                         r"takes 5: rhs_core\(t, x, w, p, dx\)"):
        user_module(tmp_path, """
def rhs(t, x, p, dx):
    dx[0] = 0.0


class Short(Plant):
    state_names = ("q",)
    rhs_core = staticmethod(rhs)
""")
    with pytest.raises(BlockError, match=r"NoStates.state_names is empty"):
        user_module(tmp_path, """
def rhs(t, x, w, p, dx):
    dx[0] = 0.0


class NoStates(Plant):
    rhs_core = staticmethod(rhs)
""")


def test_a_parameter_named_like_a_block_attribute_is_refused(tmp_path) -> None:
    with pytest.raises(BlockError, match=r"Shadow.params: a parameter cannot be named "
                                         r"'params'"):
        user_module(tmp_path, """
from tests.user_blocks import Duffing


class Shadow(Duffing):
    params = Param("shadows the packed array")
""")


def test_the_shakedown_passes_a_correct_block_and_the_paths_agree(tmp_path) -> None:
    mod = controller_module(tmp_path, "    u[0] = -p[1] * s[0] * s[0] * s[0]")
    runs = [simulate(Duffing(), mod.UserLaw(Te=0.01, K=2.0), path=path, **LOOP)
            for path in ("compiled", "python")]
    assert runs[0].path == "compiled" and runs[1].path == "python"
    assert runs[0].x.tobytes() == runs[1].x.tobytes()
