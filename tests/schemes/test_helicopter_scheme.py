"""Helicopter scheme: decoupling (10.5)-(10.13) and the turned 8 under integral TWLC and STWC."""

import math

import numpy as np
import pytest

from slidingmode.errors import ParameterError
from slidingmode.plants.helicopter import Helicopter3DOF
from slidingmode.schemes.helicopter import (
    REST_STATE,
    THETA_F,
    THETA_RAW,
    HelicopterScheme,
    attitude_loops,
    turned_eight,
)
from slidingmode.sim.engine import simulate

TE = 0.01
STATES = ("epsilon", "epsilon_dot", "theta", "theta_dot", "psi", "psi_dot")
CALM = {"friction": (0.0, 0.0, 0.0), "gust_torque": (0.0, 0.0, 0.0)}


def test_decoupling_turns_the_helicopter_into_three_integrators():
    """With theta on theta_d, (10.2) under (10.33)-(10.4) gives sigma_dot = (w1*, w2*, w2)."""
    plant = Helicopter3DOF(**CALM)
    scheme = HelicopterScheme()
    scheme.bind(STATES, 3, 3, ("V_f", "V_b"))
    rng = np.random.default_rng(3)
    checked = 0
    for _ in range(20):
        t = rng.uniform(0.0, 40.0)
        x = rng.uniform([-0.3, -0.05, -0.3, -0.2, -1.0, -0.05], [0.3, 0.05, 0.3, 0.2, 1.0, 0.05])
        u = rng.uniform(-0.05, 0.05, 3)
        s = np.zeros(4)
        scheme.sliding_core(t, x, np.zeros(4), scheme.params, scheme.state, s)
        w = np.zeros(2)
        scheme.actuate_core(t, x, np.zeros(4), u, scheme.params, scheme.state, w)
        if np.abs(w).max() >= 24.0 or abs(scheme.state[THETA_RAW]) >= math.radians(45.0):
            continue  # saturated motors or pitch reference: no exact decoupling
        checked += 1
        x[2] = scheme.state[THETA_RAW]  # the body on the pitch reference (10.13)
        scheme.state[THETA_F] = x[2]
        dx = plant.rhs(t, x, w)
        _, psi_d1, psi_d2, _, eps_d1, eps_d2 = turned_eight(t, scheme.params)
        # sigma' = e'' + lambda e' for the travel and elevation loops (10.32)
        assert dx[5] - psi_d2 + 2.0 * (x[5] - psi_d1) == pytest.approx(u[0], abs=1e-12)
        assert dx[1] - eps_d2 + 3.0 * (x[1] - eps_d1) == pytest.approx(u[1], abs=1e-12)
    assert checked >= 10


def test_turned_eight_respects_the_angle_ranges_and_period_ratio():
    scheme = HelicopterScheme()
    h = 1e-5
    d = turned_eight(7.0, scheme.params)
    for k in (0, 3):  # exact derivatives of both waves
        fd = (turned_eight(7.0 + h, scheme.params)[k] - turned_eight(7.0 - h, scheme.params)[k])
        assert d[k + 1] == pytest.approx(fd / (2 * h), rel=1e-7)
    t = np.linspace(0.0, 40.0, 4001)
    psi_d, eps_d = np.array([scheme.desired(ti) for ti in t]).T
    assert np.degrees(np.abs(eps_d).max()) == pytest.approx(10.0, abs=1e-3)
    assert np.degrees(np.abs(psi_d).max()) == pytest.approx(30.0, abs=1e-3)
    # elevation period twice the travel period: one travel cycle is half an elevation cycle
    assert scheme.desired(20.0)[0] == pytest.approx(0.0, abs=1e-12)
    assert scheme.desired(20.0)[1] == pytest.approx(math.radians(10.0) * math.sin(math.pi))
    with pytest.raises(ParameterError, match="elevation range"):
        HelicopterScheme(elevation_amplitude=30.0)


_RUNS = {}


def run(kind):
    if kind not in _RUNS:
        scheme = HelicopterScheme()
        res = simulate(Helicopter3DOF(), attitude_loops(kind, TE), Te=TE, dt=0.005,
                       t_final=120.0, x0=REST_STATE, scheme=scheme)
        desired = np.array([scheme.desired(t) for t in res.t])
        errors = np.degrees(np.column_stack([res.x[:, 0] - desired[:, 1],
                                             res.x[:, 2] - res.s[:, 3],
                                             res.x[:, 4] - desired[:, 0]]))
        _RUNS[kind] = (res, errors)
    return _RUNS[kind]


@pytest.mark.parametrize("kind", ["integral-twisting-like", "super-twisting"])
def test_turned_eight_is_tracked_through_the_gust(kind):
    """Table 10.4 window starts at 80 s; the gust blows around 100-110 s."""
    res, e = run(kind)
    window = res.t >= 80.0
    mean_eps, mean_theta, mean_psi = np.abs(e[window]).mean(axis=0)
    assert mean_eps < 0.01 and mean_theta < 1.5 and mean_psi < 0.2  # degrees
    assert np.abs(e[res.t >= 25.0, 0]).max() < 0.1  # elevation converged within 25 s
    assert np.abs(res.w[window]).max() < 24.0  # no saturation once tracking


def test_gust_is_felt_by_travel_and_rejected():
    res, e = run("super-twisting")
    before = np.abs(e[(res.t >= 85.0) & (res.t < 100.0), 2]).max()
    during = np.abs(e[(res.t >= 100.0) & (res.t < 110.0), 2]).max()
    after = np.abs(e[res.t >= 115.0, 2]).max()
    assert during > before and after < during


def test_scheme_needs_three_relative_degree_one_loops():
    scheme = HelicopterScheme()
    with pytest.raises(ParameterError, match="three-loop"):
        scheme.bind(STATES, 2, 2, ("V_f", "V_b"))
    with pytest.raises(ParameterError, match="missing psi_dot"):
        scheme.bind(STATES[:5], 3, 3, ("V_f", "V_b"))


def test_a_second_run_of_the_same_scheme_repeats_the_first():
    """The theta_d filter is the scheme's state: simulate resets it before every run."""
    scheme = HelicopterScheme()
    runs = [simulate(Helicopter3DOF(), attitude_loops("super-twisting", TE), Te=TE, dt=0.005,
                     t_final=5.0, x0=REST_STATE, scheme=scheme) for _ in range(2)]
    assert np.array_equal(runs[0].x, runs[1].x)
    assert np.array_equal(runs[0].s, runs[1].s)


def test_scheme_rebuilds_from_its_config():
    scheme = HelicopterScheme(travel_amplitude=20.0, nominal=Helicopter3DOF(J_psi=1.1))
    again = HelicopterScheme(**scheme.config)
    assert np.array_equal(again.params, scheme.params)
