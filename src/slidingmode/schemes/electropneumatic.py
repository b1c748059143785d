"""Position control schemes of the electropneumatic actuator: (9.7)-(9.12) and (9.15)-(9.19).

Both schemes cancel the nominal part of the sliding dynamics with an equivalent
control computed from a *nominal* plant model (its own parameters and its own
servodistributor model), so that the sliding variable obeys

    sigma^(rho) = a + b u,   a = Delta Psi - Delta Phi Phi_Nom^-1 Psi_Nom,
                             b = 1 + Delta Phi Phi_Nom^-1                  (9.12), (9.20)

with ``rho = 2`` for sigma = (v - v_ref) + lambda (y - y_ref) (9.7) and
``rho = 3`` for sigma = y - y_ref (9.15). One compiled function gives Psi and
Phi for any lambda: (9.17) is (9.9) with lambda = 0.
"""

from __future__ import annotations

from typing import ClassVar

from slidingmode.block import as_params
from slidingmode.compiled import compiled
from slidingmode.errors import ParameterError
from slidingmode.params import Param, anything, one_of, positive
from slidingmode.plants.electropneumatic import (
    AREA,
    FLOW,
    FRICTION,
    GAS_CONSTANT,
    HALF_VOLUME,
    MASS,
    POLYTROPIC,
    STROKE,
    TEMPERATURE,
    Electropneumatic,
    external_force,
    external_force_rate,
)
from slidingmode.plants.end_stops import stop_acceleration
from slidingmode.plants.pneumatic_flow import flow_alpha, flow_beta
from slidingmode.registry import register
from slidingmode.schemes.base import Scheme, nominal_plant

# scheme params header; the nominal plant's params follow at NOMINAL
LAMBDA, ORDER, I_PP, I_PN, I_V, I_Y, I_A, PHI_MIN = range(8)
NOMINAL = 8

VELOCITY_NAMES = ("v", "y_d1")
ACCELERATION_NAMES = ("v_dot", "y_d2")


@compiled
def nominal_acceleration(t, p_P, p_N, v, p, i0):
    """v' of the nominal model (9.1): (S (p_P - p_N) - b_v v - F_ext) / M."""
    return (p[i0 + AREA] * (p_P - p_N) - p[i0 + FRICTION] * v
            - external_force(t, p[i0:])) / p[i0 + MASS]


@compiled
def model_acceleration(t, p_P, p_N, v, y, p, i0):
    """v' of the nominal model with the end cap's reaction: 0 while resting on a stop
    and pushed outwards, else :func:`nominal_acceleration`."""
    stroke = p[i0 + STROKE]
    return stop_acceleration(y, v, nominal_acceleration(t, p_P, p_N, v, p, i0), -stroke, stroke)


@compiled
def psi_phi(t, p_P, p_N, v, y, lam, r, p, i0):
    """Psi_Nom and Phi_Nom of (9.9) (lambda > 0) or (9.17) (lambda = 0) at the estimates.

    ``r`` holds y_ref and its first three derivatives; the model is ``p[i0:]`` (the
    layout of :class:`Electropneumatic`). Returns ``(Psi, Phi_plus, Phi_minus)``:
    Phi for ``w > 0`` and for ``w < 0``, since beta in (9.3) depends on sign(w).

    The term ``(M lambda - b_v)/M v'`` takes ``v'`` with the end cap's reaction
    (:func:`model_acceleration`): on a cap that pushes back, ``v' = 0`` and
    ``Psi + Phi w`` is the rate of the push ``(S (p_P - p_N) - F_ext)/M`` on it (minus
    the reference terms), not a friction jerk of a motion the cap prevents.
    """
    M = p[i0 + MASS]
    S = p[i0 + AREA]
    k = p[i0 + POLYTROPIC]
    b_v = p[i0 + FRICTION]
    krTS_M = k * p[i0 + GAS_CONSTANT] * p[i0 + TEMPERATURE] * S / M
    V_P = p[i0 + HALF_VOLUME] + S * y
    V_N = p[i0 + HALF_VOLUME] - S * y
    fl = i0 + FLOW
    psi = (krTS_M * (flow_alpha(p_P, p, fl) / V_P - flow_alpha(p_N, p, fl) / V_N)
           - k * S * S / M * (p_P / V_P + p_N / V_N) * v
           + (M * lam - b_v) / M * model_acceleration(t, p_P, p_N, v, y, p, i0)
           - external_force_rate(t, p[i0:]) / M - r[3] - lam * r[2])
    # chamber N is driven by -w: its supply side opens when w < 0
    phi_plus = krTS_M * (flow_beta(p_P, 1.0, p, fl) / V_P + flow_beta(p_N, -1.0, p, fl) / V_N)
    phi_minus = krTS_M * (flow_beta(p_P, -1.0, p, fl) / V_P + flow_beta(p_N, 1.0, p, fl) / V_N)
    return psi, phi_plus, phi_minus


@compiled
def _acceleration(t, z, p):
    """v' from its estimate when the estimator gives one, else from the nominal model
    (with the end cap's reaction: no acceleration while pushed against a stop)."""
    i_a = int(p[I_A])
    if i_a >= 0:
        return z[i_a]
    return model_acceleration(t, z[int(p[I_PP])], z[int(p[I_PN])], z[int(p[I_V])],
                              z[int(p[I_Y])], p, NOMINAL)


@compiled
def pneumatic_sliding(t, z, r, p, st, s):
    """(9.7) and its derivative for order 2; (9.15) and two derivatives for order 3."""
    e = z[int(p[I_Y])] - r[0]
    e_dot = z[int(p[I_V])] - r[1]
    if p[ORDER] == 2.0:
        lam = p[LAMBDA]
        s[0] = e_dot + lam * e
        if s.size > 1:
            s[1] = _acceleration(t, z, p) - r[2] + lam * e_dot
        return
    s[0] = e
    if s.size > 1:
        s[1] = e_dot
    if s.size > 2:
        s[2] = _acceleration(t, z, p) - r[2]


@compiled
def pneumatic_equivalent_control(t, z, r, u, p, st, w):
    """w = Phi_Nom^-1 (-Psi_Nom + u), (9.11) and (9.19); sign(w) = sign(u - Psi_Nom)."""
    psi, phi_plus, phi_minus = psi_phi(
        t, z[int(p[I_PP])], z[int(p[I_PN])], z[int(p[I_V])], z[int(p[I_Y])],
        p[LAMBDA], r, p, NOMINAL)
    demand = u[0] - psi
    # Phi vanishes only with both chambers at their bounds; the floor keeps w finite there
    phi = phi_plus if demand >= 0.0 else phi_minus
    w[0] = demand / max(phi, p[PHI_MIN])


def _channel(estimates: tuple[str, ...], candidates: tuple[str, ...], what: str) -> int:
    for name in candidates:
        if name in estimates:
            return estimates.index(name)
    raise ParameterError(f"the scheme needs the {what} among the estimates; got "
                         f"{', '.join(estimates)} (expected one of {', '.join(candidates)})")


class ElectropneumaticScheme(Scheme, abstract=True):
    """Shared part of the two position schemes: the nominal model and the channel lookup.

    Attributes
    ----------
    nominal_model : Electropneumatic
        The model built from ``nominal`` (``config`` holds its keyword arguments).
    """

    order: ClassVar[int] = 2
    lam: float  # lambda of (9.7): a parameter of the RD2 scheme, 0 in the RD3 one
    sliding_core = staticmethod(pneumatic_sliding)
    actuate_core = staticmethod(pneumatic_equivalent_control)

    nominal = Param("model of the equivalent control (Psi_Nom, Phi_Nom of (9.10))",
                    default=None, check=anything("an Electropneumatic or its keyword "
                                                 "arguments; None: its defaults"))
    acceleration = Param("source of v' in sigma': the nominal model, or an estimate channel",
                         default="model", check=one_of("model", "estimate"))
    phi_min = Param("floor on Phi_Nom, reached only with both chambers at their pressure "
                    "bounds", default=10.0, unit="1/(s^2 V)", check=positive)

    def setup(self) -> None:
        self.nominal_model = nominal_plant(Electropneumatic, self.nominal)
        self.settle(nominal=dict(self.nominal_model.config))

    def pack(self) -> list[float]:
        # the channels in z are known only once bound to the loop (bind)
        return self._params((0, 1, 2, 3, -1))

    def _params(self, channels: tuple[int, ...]) -> list[float]:
        return [self.lam, float(self.order), *channels, self.phi_min,
                *self.nominal_model.params]

    def bind(self, estimates: tuple[str, ...], needs: int, n_controls: int,
             plant_inputs: tuple[str, ...]) -> tuple[str, ...]:
        if needs > self.order:
            raise ParameterError(f"the controller needs {needs} sliding variables; sigma has "
                                 f"relative degree {self.order} in this scheme")
        if n_controls != 1 or len(plant_inputs) != 1:
            raise ParameterError(f"the scheme drives one servodistributor command; the "
                                 f"controller has {n_controls} output(s) and the plant "
                                 f"{len(plant_inputs)} input(s)")
        i_a = -1
        if needs == self.order and self.acceleration == "estimate":
            i_a = _channel(estimates, ACCELERATION_NAMES, "acceleration estimate")
        channels = (_channel(estimates, ("p_P",), "pressure p_P"),
                    _channel(estimates, ("p_N",), "pressure p_N"),
                    _channel(estimates, VELOCITY_NAMES, "velocity estimate"),
                    _channel(estimates, ("y",), "position y"), i_a)
        self.params = as_params(self._params(channels))
        self.sliding_names = ("sigma", "sigma_dot", "sigma_ddot")[:needs]
        return self.sliding_names


@register("scheme", "electropneumatic-rd2")
class ElectropneumaticRD2(ElectropneumaticScheme):
    """Electropneumatic position scheme of relative degree 2, (9.7)-(9.12).

    sigma = (v - y_ref') + lambda (y - y_ref) (9.7) and, for the twisting
    control, sigma' = (v' - y_ref'') + lambda (v - y_ref'). The plant input is
    the equivalent control w = Phi_Nom^-1 (-Psi_Nom + u) (9.11).

    Parameters
    ----------
    lam : float
        lambda > 0 of (9.7); 40 in Tables 9.2 and 9.4.
    nominal : Electropneumatic or dict, optional
        The model the equivalent control is computed from (Psi_Nom, Phi_Nom of
        (9.10)); by default Table 9.1, the default valve and the benchmark force
        of Section 9.3, taken as known (measured on the perturbation actuator;
        see the plant's docs page for why). ``Electropneumatic(F_amplitude=0)``
        makes F_ext unknown, part of Delta Psi.
    acceleration : {"model", "estimate"}
        Source of v' in sigma' (only the twisting control reads it): the
        nominal model from the measured pressures, or an estimate channel of
        the estimator (the second differentiator of Figure 9.4).
    phi_min : float
        Floor on Phi_Nom (1/(s^2 V)), reached only with both chambers at their
        pressure bounds (Phi_Nom is about 1000 mid-range).
    """

    order: ClassVar[int] = 2

    lam = Param("lambda of (9.7); 40 in Tables 9.2 and 9.4", default=40.0, unit="1/s",
                check=positive)


@register("scheme", "electropneumatic-rd3")
class ElectropneumaticRD3(ElectropneumaticScheme):
    """Electropneumatic position scheme of relative degree 3, (9.15)-(9.19).

    sigma = y - y_ref (9.15), sigma' = v - y_ref', sigma'' = v' - y_ref''; the
    plant input is w = Phi'_Nom^-1 (-Psi'_Nom + u) (9.19). The 3SMC reads
    (sigma, sigma'); the quasi-continuous HOSM controller also sigma''.

    Parameters
    ----------
    nominal, acceleration, phi_min
        As for :class:`ElectropneumaticRD2`.
    """

    order: ClassVar[int] = 3
    lam: ClassVar[float] = 0.0  # (9.17) is (9.9) with lambda = 0
