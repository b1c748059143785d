"""Pendulum scheme of Section 5.2.2: bounds (5.9) and tracking under TWC, 2SMOFC, TWLC."""

import math

import numpy as np
import pytest

from slidingmode.controllers.switching_gain import (
    SecondOrderOutputFeedback,
    Twisting,
    TwistingLike,
)
from slidingmode.differentiators.levant import Levant
from slidingmode.errors import ParameterError
from slidingmode.plants.pendulum import Pendulum
from slidingmode.schemes.pendulum import (
    DT,
    INITIAL_STATE,
    TE,
    PendulumScheme,
    pendulum_reference,
    sliding_bounds,
)
from slidingmode.sim.engine import simulate
from slidingmode.sim.noise import Noise


def test_sliding_bounds_reproduce_section_5_2_2():
    b = sliding_bounds()
    assert b.a_M == pytest.approx(13.898, abs=2e-3)
    assert b.b_m == pytest.approx(0.950, abs=5e-4)
    assert b.b_M == pytest.approx(1.0541, abs=1e-4)
    # K_m > a_M / b_m = 14.63, the condition quoted in Section 5.2.2
    assert b.a_M / b.b_m == pytest.approx(14.63, abs=5e-3)


def test_reference_and_initial_sliding_variable():
    r = pendulum_reference()
    t = 1.3
    assert r(t)[0] == pytest.approx(0.5 * math.sin(0.5 * t) + 0.5 * math.cos(t))
    assert INITIAL_STATE[0] - r(0.0)[0] == pytest.approx(-0.5)  # sigma(0) = -0.5


def run(controller, estimator=None):
    return simulate(Pendulum(), controller, Te=TE, dt=DT, t_final=10.0, x0=INITIAL_STATE,
                    scheme=PendulumScheme(), reference=pendulum_reference(),
                    estimator=estimator, noise=Noise("uniform", [1e-5, 0.0]), seed=1)


@pytest.mark.parametrize(("controller", "limit"), [
    (TwistingLike(Te=TE, K_m=100.0, gamma=5.0, a_M=13.898, b_m=0.950, b_M=1.0541), 2.5e-4),
    (SecondOrderOutputFeedback(Te=TE, K_m=100.0, gamma=5.0), 2.5e-4)])
def test_output_feedback_laws_track_x_c(controller, limit):
    """Table 5.3: mean |sigma| 1.88e-4 and 1.87e-4, mean |u| 252.6 and 253.0 on the last 5 s
    for 2SMOFC and TWLC (measured here: 1.84e-4 and 1.85e-4, |u| 254.7 and 253.9)."""
    res = run(controller)
    last = res.t >= 5.0
    assert np.mean(np.abs(res.sigma[last])) < limit
    assert np.mean(np.abs(res.u[last, 0])) == pytest.approx(253.0, rel=0.03)
    assert res.sigma[0] == pytest.approx(-0.5, abs=1e-4)


def test_twisting_with_a_differentiated_angle_tracks_x_c():
    """TWC reads sigma' from a Levant differentiator of the noisy angle (Table 5.3: 0.031)."""
    res = run(Twisting(Te=TE, K_m=100.0, gamma=5.0), Levant(Te=TE, L=500.0, order=1))
    # at least the thesis's accuracy (measured here: 0.011); the old bound 0.05 let a loop
    # half again worse than the thesis's pass
    assert np.mean(np.abs(res.sigma[res.t >= 5.0])) < 0.031


def test_scheme_needs_the_angle_first():
    with pytest.raises(ParameterError, match="angle x1"):
        PendulumScheme().bind(("x2", "x1"), 1, 1, ("u",))


def test_scheme_refuses_what_relative_degree_2_cannot_give():
    # sigma'' = a + b u (5.7): sigma and sigma' are available, sigma'' is not
    with pytest.raises(ParameterError, match="relative degree 2; the controller asks for 3"):
        PendulumScheme().bind(("x1", "x2"), 3, 1, ("u",))
    with pytest.raises(ParameterError, match="reads sigma' but the estimator gives no velocity"):
        PendulumScheme().bind(("x1",), 2, 1, ("u",))
    # a 2SMOFC reads sigma = x1 - x_c alone, so the angle is enough
    assert PendulumScheme().bind(("x1",), 1, 1, ("u",)) == ("sigma",)
