"""The constructs where C and numba could part compute the same bits (tests/export/probe_blocks.py).

The probe controller's core exercises Python's ``//`` and ``%``, ``min``/``max``
with NaN, the powers LLVM rewrites, every ``math`` function the translator
maps to the C library (libm on both sides), negative indices, clamped slices,
tuples, loops and truncations; fed 1e5 samples with zeros of both signs,
infinities, NaN and values at every scale, the C's info entries equal numba's.
"""

from __future__ import annotations

import numpy as np

from slidingmode.digital import DigitalController
from slidingmode.export import harness, toolchain, verify
from slidingmode.export.c_module import export_plan
from slidingmode.export.plan import plan_of
from slidingmode.plants.double_integrators import PerturbedDoubleIntegrator
from tests.export.conftest import needs_cc
from tests.export.probe_blocks import Probe

SPECIAL = np.array([0.0, -0.0, np.inf, -np.inf, np.nan, 1.0, -1.0, 3.0, 2.5, -2.5, 1e308,
                    -1e-310, 0.5])


@needs_cc
def test_every_probe_of_the_subset_is_numbas_bit_for_bit(tmp_path) -> None:
    plan = plan_of(DigitalController.for_plant(PerturbedDoubleIntegrator(), Probe(Te=0.01)),
                   "probe")
    rng = np.random.default_rng(5)
    n = 100_000
    y = verify.random_measurements(rng, n, [0.0, 0.0], [3.0, 3.0])
    special = rng.random(y.shape) < 0.05
    y[special] = rng.choice(SPECIAL, size=int(special.sum()))
    episodes = [harness.episode(plan, np.arange(n) * 0.01, y)]
    exe = toolchain.build_driver(export_plan(plan, "probe"), tmp_path)
    got, _ = toolchain.run_driver(exe, plan, episodes, tmp_path)
    want = verify.replay([plan], episodes)
    assert verify.mismatches(got, want, limit=20) == []
    finite = np.isfinite(want[0]["info"]).mean(axis=0)
    assert finite.min() > 0.5, "a probe is non-finite too often to test anything"
