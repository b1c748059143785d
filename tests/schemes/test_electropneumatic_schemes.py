"""Electropneumatic schemes: Psi and Phi of (9.9)/(9.17) against the plant, (9.11)/(9.19)."""

import math

import numpy as np
import pytest

from slidingmode.differentiators.twisting_like import TwistingLike
from slidingmode.errors import ParameterError
from slidingmode.plants.electropneumatic import Electropneumatic
from slidingmode.references import ElectropneumaticBenchmark
from slidingmode.schemes.electropneumatic import (
    NOMINAL,
    ElectropneumaticRD2,
    ElectropneumaticRD3,
    psi_phi,
)

REFERENCE = ElectropneumaticBenchmark()
STATES = [np.array(x) for x in ([4e5, 3e5, 0.1, 0.01], [2e5, 6e5, -0.4, -0.05],
                                [6.5e5, 1.2e5, 0.8, 0.06], [1.1e5, 1.1e5, 0.0, 0.0])]


def sigma_rates(plant, lam, t, x, w, h=1e-6):
    """(sigma^(rho-1), sigma^(rho)) by differentiating (9.1) numerically along x' = f(x, w)."""

    def inner(t, x):  # sigma^(rho - 1): v' - y_ref'' + lam (v - y_ref'), lam = 0 for rho = 3
        r = REFERENCE(t)
        return plant.rhs(t, x, [w])[2] - r[2] + lam * (x[2] - r[1])

    f = plant.rhs(t, x, [w])
    rate = (inner(t + h, x) - inner(t - h, x)) / (2 * h)
    for i in range(4):
        step = h * max(1.0, abs(x[i]))
        xp, xm = x.copy(), x.copy()
        xp[i] += step
        xm[i] -= step
        rate += (inner(t, xp) - inner(t, xm)) / (2 * step) * f[i]
    return inner(t, x), rate


@pytest.mark.parametrize("lam", [40.0, 0.0])
@pytest.mark.parametrize("x", STATES, ids=range(len(STATES)))
@pytest.mark.parametrize("w", [2.0, -1.5])
def test_psi_phi_are_the_sliding_dynamics_of_the_plant(lam, x, w):
    """sigma'' = Psi + Phi w (9.8)-(9.9) (lam > 0) and sigma''' = Psi' + Phi' w (9.16)-(9.17)."""
    plant = Electropneumatic()
    scheme = ElectropneumaticRD2(lam=lam) if lam else ElectropneumaticRD3()
    t = 3.0 if lam else 37.0
    psi, phi_plus, phi_minus = psi_phi(t, x[0], x[1], x[2], x[3], lam, REFERENCE(t),
                                       scheme.params, NOMINAL)
    _, rate = sigma_rates(plant, lam, t, x, w)
    expected = psi + (phi_plus if w > 0 else phi_minus) * w
    assert rate == pytest.approx(expected, rel=1e-6, abs=1e-3)


# resting on an end cap and pushed outwards: both, with N at the supply pressure, and P
@pytest.mark.parametrize("x", [[1.0e5, 7.0e5, 0.0, -0.072], [6.0e5, 1.5e5, 0.0, 0.072]],
                         ids=["N-pushes-onto-the-lower-cap", "P-pushes-onto-the-upper-cap"])
@pytest.mark.parametrize("lam", [40.0, 0.0])
def test_psi_phi_on_an_end_cap_carry_no_friction_jerk_of_a_cancelled_acceleration(lam, x):
    """On a cap the stop's reaction cancels v' (the plant's rhs gives 0), so the term
    (M lambda - b_v)/M v' of (9.9)/(9.17) vanishes: Psi + Phi w is then the rate of the
    push S (p_P - p_N) - F_ext on the cap, over M, the quantity whose sign must change
    for the piston to leave it (minus the reference terms)."""
    plant = Electropneumatic()
    scheme = ElectropneumaticRD2(lam=lam) if lam else ElectropneumaticRD3()
    t = 20.3
    assert plant.rhs(t, x, [0.0])[2] == 0.0  # pinned
    r = REFERENCE(t)
    psi, phi_plus, phi_minus = psi_phi(t, x[0], x[1], x[2], x[3], lam, r, scheme.params,
                                       NOMINAL)
    M, S = plant.config["M"], plant.config["S"]
    for w in (-3.0, 0.0, 4.0):
        dp = plant.rhs(t, x, [w])
        force_rate = (plant.external_force(t + 1e-6) - plant.external_force(t - 1e-6)) / 2e-6
        push_rate = (S * (dp[0] - dp[1]) - force_rate) / M - r[3] - lam * r[2]
        phi = phi_plus if w > 0 else phi_minus
        assert psi + phi * w == pytest.approx(push_rate, rel=1e-6, abs=1e-3)


def test_equivalent_control_leaves_sigma_ddot_equal_to_u_on_the_nominal_plant():
    """With the nominal model exact, (9.12) has a = 0 and b = 1."""
    plant = Electropneumatic()
    scheme = ElectropneumaticRD2()
    scheme.bind(("y", "v", "p_P", "p_N"), 1, 1, ("w",))
    checked = 0
    for x in STATES:
        z = np.array([x[3], x[2], x[0], x[1]])
        for u in (-2000.0, 500.0, 3000.0):
            w = np.zeros(1)
            scheme.actuate_core(3.0, z, REFERENCE(3.0), np.array([u]), scheme.params,
                                scheme.state, w)
            if abs(w[0]) >= 10.0:  # beyond the spool travel the valve saturates
                continue
            checked += 1
            assert sigma_rates(plant, 40.0, 3.0, x, w[0])[1] == pytest.approx(u, abs=1e-3 * 3000)
    assert checked >= 8


def test_uncertain_plant_gives_b_near_one_as_9_14():
    """A 10 % heavier load and a 5 % larger valve: Phi scales as C / M, so
    b = 1 + Delta Phi / Phi_Nom = 1.05 / 1.1 exactly (9.12)."""
    plant = Electropneumatic(M=3.74, flow={"C": 1.575e-8})
    scheme = ElectropneumaticRD2()
    for x in STATES:
        r = REFERENCE(3.0)
        _, phi_plus, phi_minus = psi_phi(3.0, x[0], x[1], x[2], x[3], 40.0, r, scheme.params,
                                         NOMINAL)
        for w1, w2, phi_nom in ((1.0, 2.0, phi_plus), (-2.0, -1.0, phi_minus)):
            phi_true = (sigma_rates(plant, 40.0, 3.0, x, w2)[1]
                        - sigma_rates(plant, 40.0, 3.0, x, w1)[1]) / (w2 - w1)
            assert phi_true / phi_nom == pytest.approx(1.05 / 1.1, rel=1e-6)


def test_sliding_variable_9_7_and_its_derivative():
    # a differentiator's layout: estimates of y, y', y'', then the measurements
    names = ("y_d0", "y_d1", "y_d2", "y", "p_P", "p_N")
    r = REFERENCE(1.0)
    z = np.array([0.0301, 0.2, 1.5, 0.03, 4e5, 3e5])
    for acceleration in ("estimate", "model"):
        scheme = ElectropneumaticRD2(lam=40.0, acceleration=acceleration)
        scheme.bind(names, 2, 1, ("w",))
        s = np.zeros(2)
        scheme.sliding_core(1.0, z, r, scheme.params, scheme.state, s)
        assert s[0] == pytest.approx((0.2 - r[1]) + 40.0 * (0.03 - r[0]))
        plant = scheme.nominal_model
        a = (1.5 if acceleration == "estimate" else
             plant.rhs(1.0, [4e5, 3e5, 0.2, 0.03], [0.0])[2])  # v' of the nominal model
        assert s[1] == pytest.approx(a - r[2] + 40.0 * (0.2 - r[1]))


def test_twisting_like_differentiator_output_binds():
    """The scheme finds y, its derivative y_d1 and the pressures in the TWLD's output."""
    plant = Electropneumatic()
    names = TwistingLike(Te=1e-3, L=20.0, K_m=40.0).bind(plant.output_names)
    assert ElectropneumaticRD3().bind(names, 2, 1, ("w",)) == ("sigma", "sigma_dot")


def test_missing_velocity_is_a_clear_error():
    with pytest.raises(ParameterError, match="velocity estimate"):
        ElectropneumaticRD2().bind(("y", "p_P", "p_N"), 1, 1, ("w",))
    with pytest.raises(ParameterError, match="relative degree 2"):
        ElectropneumaticRD2().bind(("y", "v", "p_P", "p_N"), 3, 1, ("w",))


def test_benchmark_reference_9_5():
    assert REFERENCE(0.0)[0] == pytest.approx(0.04)
    assert REFERENCE(5.0)[0] == pytest.approx(0.04 * math.cos(math.pi))
    assert list(REFERENCE(25.0)) == [0.0, 0.0, 0.0, 0.0]
    r = REFERENCE(37.0)
    assert r[0] == pytest.approx(0.04 * math.cos(0.4 * math.pi * 37.0))
    h = 1e-5
    for k in range(3):  # exact derivatives
        fd = (REFERENCE(37.0 + h)[k] - REFERENCE(37.0 - h)[k]) / (2 * h)
        assert r[k + 1] == pytest.approx(fd, rel=1e-6, abs=1e-9)
    with pytest.raises(ParameterError, match="t_2"):
        ElectropneumaticBenchmark(t_1=30.0, t_2=20.0)


def test_schemes_rebuild_from_their_config():
    for scheme in (ElectropneumaticRD2(lam=30.0, nominal=Electropneumatic(M=4.0)),
                   ElectropneumaticRD3(acceleration="estimate")):
        again = type(scheme)(**scheme.config)
        assert np.array_equal(again.params, scheme.params)
