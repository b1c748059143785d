"""Electropneumatic actuator (9.1)-(9.3): energy, pressure bounds, end-of-stroke stop."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from slidingmode.controllers.first_order import FirstOrderSMC
from slidingmode.differentiators.base import PassThrough
from slidingmode.errors import ParameterError
from slidingmode.plants.electropneumatic import Electropneumatic
from slidingmode.references import Sines
from slidingmode.schemes.electropneumatic import ElectropneumaticRD2
from slidingmode.sim.engine import simulate

relaxed = settings(deadline=None, max_examples=60)  # the first call compiles
P_E, P_S = 1.0e5, 7.0e5


def energy_rate(plant, x):
    """dE/dt along (9.1) for E = M v^2 / 2 + (p_P V_P + p_N V_N) / (k - 1), the kinetic
    energy plus the gas energy that polytropic chambers exchange with the piston."""
    M, S, V0, k = plant.params[0], plant.params[1], plant.params[2], plant.params[5]
    p_P, p_N, v, y = x
    dp_P, dp_N, dv, _ = plant.rhs(0.0, x, [0.0])
    V_P, V_N = V0 + S * y, V0 - S * y
    return M * v * dv + (dp_P * V_P + p_P * S * v + dp_N * V_N - p_N * S * v) / (k - 1.0)


@relaxed
@given(st.floats(P_E, P_S), st.floats(P_E, P_S), st.floats(-1.0, 1.0), st.floats(-0.07, 0.07),
       st.floats(0.0, 100.0))
def test_closed_valves_dissipate_energy_only_by_friction(p_P, p_N, v, y, b_v):
    plant = Electropneumatic(b_v=b_v, F_amplitude=0.0, flow={"leakage": 0.0})
    x = [p_P, p_N, v, y]
    scale = 0.0045 * abs(v) * 6e5 + b_v * v * v  # W, the size of the exchanged powers
    assert energy_rate(plant, x) == pytest.approx(-b_v * v * v, abs=1e-9 * scale + 1e-12)


@relaxed
@given(st.floats(-10.0, 10.0), st.floats(P_E, P_S), st.floats(-0.07, 0.07))
def test_pressures_cannot_leave_the_supply_exhaust_box_at_rest(w, p_other, y):
    """With v = 0, dp/dt points inwards on the faces p = p_e and p = p_s (leak included)."""
    plant = Electropneumatic(F_amplitude=0.0)
    assert plant.rhs(0.0, [P_S, p_other, 0.0, y], [w])[0] <= 0.0
    assert plant.rhs(0.0, [P_E, p_other, 0.0, y], [w])[0] >= 0.0
    assert plant.rhs(0.0, [p_other, P_S, 0.0, y], [w])[1] <= 0.0
    assert plant.rhs(0.0, [p_other, P_E, 0.0, y], [w])[1] >= 0.0


def test_equal_pressures_with_closed_leak_free_valves_are_an_equilibrium():
    plant = Electropneumatic(F_amplitude=0.0, flow={"leakage": 0.0})
    assert np.all(plant.rhs(0.0, [4e5, 4e5, 0.0, 0.01], [0.0]) == 0.0)


def test_piston_stops_at_its_end_of_stroke_and_does_not_pass_through():
    """Drive the piston at full flow towards y_ref = 0.1 m beyond the 72 mm stop."""
    plant = Electropneumatic(outputs="full-state")
    res = simulate(plant, FirstOrderSMC(Te=1e-3, K=3000.0), Te=1e-3, dt=1e-4, t_final=1.5,
                   x0=(1e5, 1e5, 0.0, 0.0), estimator=PassThrough(), scheme=ElectropneumaticRD2(),
                   reference=Sines(offset=0.1), record_steps=1)
    y, v = res.step_x[:, 3], res.step_x[:, 2]
    assert y.max() == plant.stroke  # reached, and never beyond, at any integration step
    on_stop = y == plant.stroke
    assert on_stop[-1] and np.all(v[on_stop] <= 0.0)
    # after the impact transient (the compressed N chamber may push it back briefly),
    # it rests on the stop while pushed: the last 0.5 s
    assert np.all(on_stop[res.step_t >= 1.0])
    assert res.x_final[0] <= P_S * 1.001  # the P chamber fills up to the supply pressure


def test_measured_outputs_are_position_and_pressures():
    plant = Electropneumatic()
    assert plant.output_names == ("y", "p_P", "p_N")
    assert list(plant.measure(0.0, [2e5, 3e5, 0.1, 0.02])) == [0.02, 2e5, 3e5]


def test_external_force_is_the_benchmark_sine():
    plant = Electropneumatic()
    assert plant.external_force(2.5) == pytest.approx(500.0)  # quarter period of 0.1 Hz


@pytest.mark.parametrize(("kwargs", "name"), [({"M": 0.0}, "M="), ({"stroke": 0.08}, "stroke="),
                                              ({"outputs": "all"}, "outputs="),
                                              ({"flow": 3}, "flow=")])
def test_bad_parameters_are_named(kwargs, name):
    with pytest.raises(ParameterError, match=name):
        Electropneumatic(**kwargs)
