"""The same C on 32-bit ARM: it cross-compiles for a Cortex-M4 and, under qemu-user, matches.

Both tests skip when their tools are missing (Debian: ``apt-get install
gcc-arm-none-eabi`` for the Cortex-M4; ``apt-get install qemu-user
gcc-arm-linux-gnueabihf`` for the emulated runs).

On ARM the C library is another build of glibc (armhf), whose transcendental
functions (sin, cos, tan, exp, log, pow, atan, tanh, erf, ...) differ from the
x86-64 build's in the last bit now and then (x86-64 glibc picks variants that
use fused multiply-adds). The emulated test therefore checks bit for bit the
loops whose samples call none of them, and of the probe every entry that calls
none of them.
"""

from __future__ import annotations

import shutil
import warnings

import numpy as np
import pytest

from slidingmode.digital import DigitalController
from slidingmode.errors import TheoremConditionWarning
from slidingmode.export import harness, toolchain, verify
from slidingmode.export.c_module import export_plan
from slidingmode.export.plan import plan_of
from slidingmode.plants.double_integrators import PerturbedDoubleIntegrator
from tests.export.probe_blocks import Probe
from tests.export.test_bit_exact import EXTRA, random_episode
from tests.export.test_semantics import SPECIAL
from tests.test_digital import LOOPS, digital

ARM_LINUX_GCC = "arm-linux-gnueabihf-gcc"
#: loops whose samples call no transcendental function (sign, sqrt, floor, arithmetic)
LIBM_FREE = ("twisting", "2smofc", "adaptive-2smofc", "first-order", "adaptive-first-order",
             "super-twisting", "integral-twisting-like", "first-order+euler-order-3")
#: the probe's entries that call a transcendental function of the C library
TRANSCENDENTAL = {11, 12, 13, 14, 16, 17, 18, 19}
N_ARM = 20_000


def quiet_digital(name: str) -> DigitalController:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", TheoremConditionWarning)
        return digital({**LOOPS, **EXTRA}[name]())


@pytest.mark.skipif(toolchain.cross_compiler() is None,
                    reason="no arm-none-eabi-gcc (Debian: apt-get install gcc-arm-none-eabi)")
def test_every_export_compiles_for_a_cortex_m4(tmp_path) -> None:
    plans = [plan_of(quiet_digital(name), f"m4_{i}") for i, name in enumerate([*LOOPS, *EXTRA])]
    plans.append(plan_of(DigitalController.for_plant(PerturbedDoubleIntegrator(),
                                                     Probe(Te=0.01)), "m4_probe"))
    for plan in plans:
        obj = toolchain.compile_object(export_plan(plan, "cross"), tmp_path,
                                       compiler=toolchain.cross_compiler(),
                                       flags=(*toolchain.EXACT, *toolchain.CORTEX_M4))
        assert toolchain.section_sizes(obj)["text"] > 0


needs_qemu = pytest.mark.skipif(
    shutil.which("qemu-arm") is None or shutil.which(ARM_LINUX_GCC) is None,
    reason="no qemu-arm with arm-linux-gnueabihf-gcc (Debian: apt-get install qemu-user "
           "gcc-arm-linux-gnueabihf)")
ARM = {"compiler": ARM_LINUX_GCC, "flags": (*toolchain.EXACT, "-static")}


@needs_qemu
@pytest.mark.parametrize("name", LIBM_FREE)
def test_on_arm_a_loop_without_transcendental_functions_is_bit_for_bit(name, tmp_path) -> None:
    plan = plan_of(quiet_digital(name), "arm")
    episodes = [random_episode(plan, np.zeros(plan.size("y")), np.ones(plan.size("y")), N_ARM,
                               seed=11)]
    exe = toolchain.build_driver(export_plan(plan, name), tmp_path, **ARM)
    got, _ = toolchain.run_driver(exe, plan, episodes, tmp_path, runner=("qemu-arm",))
    assert verify.mismatches(got, verify.replay([plan], episodes)) == []


@needs_qemu
def test_on_arm_the_probe_differs_only_where_the_c_library_does(tmp_path) -> None:
    plan = plan_of(DigitalController.for_plant(PerturbedDoubleIntegrator(), Probe(Te=0.01)),
                   "probe")
    rng = np.random.default_rng(5)
    y = verify.random_measurements(rng, N_ARM, [0.0, 0.0], [3.0, 3.0])
    special = rng.random(y.shape) < 0.05
    y[special] = rng.choice(SPECIAL, size=int(special.sum()))
    episodes = [harness.episode(plan, np.arange(N_ARM) * 0.01, y)]
    exe = toolchain.build_driver(export_plan(plan, "probe"), tmp_path, **ARM)
    got, _ = toolchain.run_driver(exe, plan, episodes, tmp_path, runner=("qemu-arm",))
    want = verify.replay([plan], episodes)
    exact = [i for i in range(plan.size("info")) if i not in TRANSCENDENTAL]
    # u and w are tanh(s[0]): transcendental too
    keep = [{"s": ep["s"], "z": ep["z"], "r": ep["r"], "info": ep["info"][:, exact]}
            for ep in (got[0], want[0])]
    assert verify.mismatches([keep[0]], [keep[1]]) == []
