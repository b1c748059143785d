"""The twisting-like differentiator (TWLD), Section 4.3, and its cascade (Section 9.4).

A copy of the double integrator (4.37), ``xi_1' = xi_2``, ``xi_2' = u``, started
at ``xi_1(0) = F(0)``, ``xi_2(0) = 0``, is driven by the twisting-like control
(4.1)-(4.8) of the sliding variable ``sigma = xi_1 - F`` (4.38). The TWLC only
reads the sign of ``sigma``; it establishes a real second-order sliding mode,
so ``|xi_2 - F'| <= mu Te`` after a finite time (Theorem 4.2, (4.39)), with
``a_M = L >= |F''|`` and ``b_m = b_M = 1``.

Between samples ``u`` is held, so the copy is integrated exactly:
``xi_1 += Te xi_2 + Te^2 u / 2``, ``xi_2 += Te u``.

Higher derivatives come from a cascade (Remark 9.4.1, Figure 9.4): stage ``s``
differentiates the velocity estimate ``xi_2`` of stage ``s - 1``, so a cascade
of ``n`` stages estimates ``F, F', ..., F^(n)``.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from slidingmode import validation
from slidingmode.compiled import compiled
from slidingmode.controllers.switching_gain import SG_STATE, TWISTING_LIKE, sign_triggered_step
from slidingmode.differentiators.single_channel import Differentiator, copy_measurements
from slidingmode.errors import ParameterError
from slidingmode.params import Check, Param, reals
from slidingmode.registry import register

P_STAGES, P_TE = 1, 2
HEADER = 3
STAGE_PARAMS = 3  # K_m, gamma, L of each stage
# state of one stage: the switching-gain bookkeeping, xi_1, xi_2, info (2), u
XI1 = SG_STATE
XI2 = SG_STATE + 1
INFO = SG_STATE + 2
U = SG_STATE + 4
STAGE_STATE = SG_STATE + 5


@compiled
def twisting_like_core(t, y, p, st, z):
    """One sample of the TWLD cascade (4.37)-(4.39).

    Writes the a-priori estimates ``z = (xi_1, xi_2, xi_2 of each further stage)``,
    then advances every stage by one sample. A non-finite sample keeps ``u`` at
    zero for that sample (the copy coasts).
    """
    channel = int(p[0])
    stages = int(p[P_STAGES])
    Te = p[P_TE]
    z[0] = st[XI1]
    for s in range(stages):
        z[s + 1] = st[s * STAGE_STATE + XI2]
    copy_measurements(y, z, stages + 1)
    measured = y[channel]
    for s in range(stages):
        o = s * STAGE_STATE
        q = HEADER + s * STAGE_PARAMS
        K_m = p[q]
        gamma = p[q + 1]
        L = p[q + 2]
        stage = st[o:o + STAGE_STATE]
        if math.isfinite(measured):
            sigma = stage[XI1] - measured  # (4.38)
            sign_triggered_step(TWISTING_LIKE, K_m, gamma, L, 1.0, 1.0, sigma, stage,
                                stage[INFO:INFO + 2], stage[U:U + 1])
        else:
            stage[U] = 0.0
        measured = z[s + 1]  # the next stage differentiates this velocity estimate
        u = stage[U]
        stage[XI1] += Te * stage[XI2] + 0.5 * Te * Te * u  # exact under the ZOH
        stage[XI2] += Te * u


@compiled
def twisting_like_reset(y0, p, st):
    """(4.37): ``xi_1(0) = F(0)``, ``xi_2(0) = 0``; later stages start at rest."""
    for i in range(st.size):
        st[i] = 0.0
    f0 = y0[int(p[0])]
    st[XI1] = f0 if math.isfinite(f0) else 0.0


def _one_or_per_stage(name: str, value: Any) -> float | tuple[float, ...]:
    """One number for every stage, or a list of numbers, one per stage."""
    return validation.real(name, value) if np.ndim(value) == 0 else reals(name, value)


#: one number for every cascaded stage, or one per stage (checked against order in setup)
PER_STAGE = Check(_one_or_per_stage, "one number, or a list of one per cascaded stage")


@register("estimator", "twisting-like")
class TwistingLike(Differentiator):
    """Twisting-like differentiator (TWLD) (4.37)-(4.39), cascaded for higher orders.

    Parameters
    ----------
    Te : float
        Sampling period (s), > 0.
    L : float or sequence of float
        Bound on the second derivative of the stage's input (``a_M = L`` of
        Theorem 4.2): ``|F''|`` for the first stage, ``|F'''|`` for the second.
        Required, > 0.
    K_m, gamma : float or sequence of float
        Small gain and ratio of the TWLC of each stage; Theorem 4.2 asks
        ``K_m > L`` and ``gamma > 3`` (a warning otherwise). Figure 4.2 uses
        ``L = 40``, ``K_m = 120``, ``gamma = 6``.
    order : int
        Number of cascaded stages = number of derivatives (1: velocity; 2: then
        acceleration from it, as Figure 9.4).
    channel : int
        The measured channel that is differentiated (default 0).

    Notes
    -----
    The large gain is held on ``tau_i / Te`` samples from each detected sign
    change ((4.3) read half-open), with ``tau_i`` of (4.5)-(4.8), by the same
    compiled code as the twisting-like controller.
    """

    core = staticmethod(twisting_like_core)
    reset_core = staticmethod(twisting_like_reset)

    L = Param("bound on the second derivative of each stage's input (a_M of Theorem 4.2): "
              "|F''| for the first stage, |F'''| for the second", check=PER_STAGE)
    K_m = Param("small gain of each stage's TWLC; Theorem 4.2 asks K_m > L", check=PER_STAGE)
    gamma = Param("ratio of the large to the small gain of each stage's TWLC; Theorem 4.2 "
                  "asks gamma > 3", default=6.0, check=PER_STAGE)

    def setup(self) -> None:
        Ls = [validation.positive(f"L[{s}]", v) for s, v in enumerate(self._per_stage("L"))]
        Ks = [validation.positive(f"K_m[{s}]", v)
              for s, v in enumerate(self._per_stage("K_m"))]
        gs = [validation.greater(f"gamma[{s}]", v, 1.0, "the large gain must exceed the small")
              for s, v in enumerate(self._per_stage("gamma"))]
        for s in range(self.order):
            validation.sufficient(Ks[s] > Ls[s], f"K_m[{s}]={Ks[s]:g} should exceed "
                                  f"L[{s}]={Ls[s]:g} (Theorem 4.2)")
            validation.sufficient(gs[s] > 3.0, f"gamma[{s}]={gs[s]:g} should exceed 3 "
                                  "(Theorem 4.2, gamma > 2 + b_M/b_m)")
        self._stages = list(zip(Ks, gs, Ls, strict=True))

    def _per_stage(self, name: str) -> list[float]:
        """The value of ``name`` for each cascaded stage (one value serves every stage)."""
        value = getattr(self, name)
        values = list(value) if isinstance(value, tuple) else [value]
        if len(values) == 1:
            values *= self.order
        if len(values) != self.order:
            raise ParameterError(f"{name} has {len(values)} values; order={self.order} needs "
                                 f"1 or {self.order} (one per cascaded stage)")
        return values

    def pack(self) -> list[float]:
        return [self.channel, self.order, self.Te,
                *(value for stage in self._stages for value in stage)]

    def state_size(self) -> int:
        return self.order * STAGE_STATE
