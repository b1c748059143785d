"""The large-gain samples of twisting-like control from their definition, (3.6), (4.5)-(4.8).

Shared by the TWLC and adaptive TWLC tests: the controllers are run on a sign
pattern and every interval between detected sign changes is checked against the
thesis's recursion, computed here from the bounds (never from the package's code).
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
import pytest

from slidingmode.controllers.base import Controller
from slidingmode.controllers.tuning import Bounds

#: b_M = 3 b_m, so that reading one for the other shows, and b_m != 1, so that a lost
#: factor b_m shows
WIDE_BOUNDS = Bounds(a_M=5.0, b_m=0.5, b_M=1.5)
#: sign changes after long and short intervals: several large-gain samples planned, a large
#: gain cut short by the next sign change, and intervals of fewer samples than beta = 3.1
SIGNS = [1.0] * 400 + [-1.0] * 100 + [1.0] * 3 + [-1.0] * 3 + [1.0] * 60 + [-1.0] * 300 + [
    1.0] * 2 + [-1.0] * 40


def planned_samples(n_large: float, n_small: float, K_m: float, gamma: float,
                    bounds: Bounds) -> int:
    """``tau_i / Te`` of (4.5)-(4.7) after an interval of ``n_large`` large-gain and
    ``n_small`` small-gain samples, with the gain extremes of (3.6)."""
    a_M, b_m, b_M = bounds.a_M, bounds.b_m, bounds.b_M
    K_min = b_m * K_m - a_M
    K_M_max = gamma * b_M * K_m + a_M
    K_M_min = gamma * b_m * K_m - a_M
    alpha = math.sqrt(K_min) / (math.sqrt(K_M_max) + math.sqrt(K_min))  # (4.7)
    return max(math.floor(2 * alpha * (n_large * K_M_min + n_small * K_min) / K_M_max - 1), 1)


def assert_large_gain_follows_4_5_to_4_8(ctrl: Controller, signs: Sequence[float],
                                         bounds: Bounds) -> list[int]:
    """Step ``ctrl`` on the sliding variable ``signs`` and check each interval
    ``[T_s^i, T_s^(i+1))``: its first ``min(tau_i/Te, length)`` samples, and those only,
    have the large gain ``gamma K_m``, and ``info["tau"]`` is ``tau_i`` (a duration, in s).

    ``tau_i`` is planned from the large and small samples applied in the previous
    interval (``tau_0 = 0``, ``T_s^0 = 0``, (4.8)) and the small gain in force at
    ``T_s^i`` (``K_m^i`` of (7.25) for the adaptive law). Returns the planned
    ``tau_i/Te`` of every interval, for the caller to check that the pattern
    exercised the recursion.
    """
    info = []
    for k, s in enumerate(signs):
        ctrl.step(k * ctrl.Te, [s])
        info.append(dict(ctrl.info))
    large = np.array([row["large"] for row in info])
    changes = [k for k in range(1, len(signs)) if np.sign(signs[k]) != np.sign(signs[k - 1])]
    starts = [0, *changes]
    planned = []
    for i, (start, stop) in enumerate(zip(changes, [*changes[1:], len(signs)], strict=True)):
        previous = large[starts[i]:start]
        K_m = info[start]["K_m"] if "K_m" in info[start] else ctrl.K_m  # K_m^i if adapted
        n = planned_samples(previous.sum(), previous.size - previous.sum(), K_m, ctrl.gamma,
                            bounds)
        applied = min(n, stop - start)
        np.testing.assert_array_equal(large[start:stop], [1.0] * applied + [0.0] * (
            stop - start - applied), err_msg=f"interval {i + 1} from sample {start}")
        assert [info[k]["tau"] for k in range(start, stop)] == pytest.approx(
            [n * ctrl.Te] * (stop - start), rel=1e-12)
        assert info[start]["K"] == pytest.approx(ctrl.gamma * K_m, rel=1e-12)
        planned.append(n)
    return planned
