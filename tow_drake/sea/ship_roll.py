"""Roll, and heave-roll-pitch, models of the thesis's 153,000 m^3 LNG carrier as Drake systems.

The roll equation of the second source thesis (its Eq. 2.7) is

    (I + J) phi'' + N(phi') + C(phi) = F(t),

with, here,

- linear model:    N(phi') = N1 phi',                   C(phi) = m g GM phi;
- nonlinear model: N(phi') = N1 phi' + N2 |phi'| phi',  C(phi) = m g GZ(phi),
  GZ(phi) = GM phi (1 - (phi / phi_v)^2), a cubic restoring arm that equals GM phi at small
  angles, peaks at phi_v / sqrt(3) and vanishes at phi_v (it softens at large angles).

The wall-sided formula GZ = sin(phi) (GM + BM tan^2(phi) / 2) is *not* used: with this
hull's BM ~ 16 m it hardens (GZ grows faster than GM phi), so it cannot model the loss of
stiffness at large angles that the nonlinear variant is meant to show.

Symbols
-------
=========  ==========================================================  ==============
symbol     meaning                                                     unit
=========  ==========================================================  ==============
phi        roll angle, positive starboard down (SNAME, body x forward)  rad
I          dry roll inertia Ixx about the centre of gravity             kg m^2
J          added (hydrodynamic) roll inertia                            kg m^2
N1, N2     linear and quadratic roll damping                            N m s, N m s^2
m          displacement mass                                           kg
V          displaced volume m / rho                                    m^3
GM, GM_L   transverse and longitudinal metacentric heights             m
phi_v      angle of vanishing stability of the cubic GZ curve          rad
zeta       damping ratio N1 / (2 sqrt((I + J) m g GM))                 -
F          external (wave) roll moment about the body x axis           N m
Cb, Cwp    block and waterplane coefficients                           -
=========  ==========================================================  ==============

Choices and sources
-------------------
- Ship data: thesis Tables 3-4 and the CFX rigid-body set-up (Fig. 19): LBP 276.0 m,
  breadth 44.0 m, mean draft 9.321 m, displacement 84,901.3 t, KG 12.329 m, GM 9.400 m,
  Ixx = 1.395e10 kg m^2 (dry radius of gyration 12.82 m = 0.29 B).
- Added roll inertia J: from the IMO roll-period formula of the weather criterion
  (IMO 2008 Intact Stability Code, MSC.267(85), Part A, 2.3.4):
  T_phi = 2 C B / sqrt(GM), C = 0.373 + 0.023 B / d - 0.043 L_wl / 100 (L_wl taken as the
  LBP). That gives T_phi = 10.42 s, so I + J = m g GM (T_phi / 2 pi)^2 = 2.152e10 kg m^2,
  J = 7.57e9 kg m^2 = 0.54 Ixx (total radius of gyration 0.36 B, inside the 0.35-0.45 B
  usual for ships). Without J the period would be 8.39 s.
- Damping is an ASSUMPTION, not the result of an empirical method: an equivalent linear
  damping ratio zeta = 0.05 (N1 = 2 zeta sqrt((I+J) m g GM) = 1.298e9 N m s; Ikeda's
  non-dimensional B44 = N1 sqrt(B / 2g) / (rho V B^2) = 0.0118), and for the nonlinear
  variant N2 = 1.452e10 N m s^2, chosen so that, by the equivalent linearisation
  N_eq = N1 + (8 / 3 pi) omega_n phi_a N2 (Himeno 1981, "Prediction of ship roll damping -
  state of the art", Univ. Michigan NAME Report 239), the quadratic part equals the linear
  part at phi_a = 10 deg (equivalent ratio 0.10, B44 = 0.024 there). The empirical method
  one would use, the simplified Ikeda method (Kawahara, Maekawa & Ikeda 2011, the one the
  IMO second-generation intact stability criteria use), is not applied: this hull's
  B/d = 4.72 lies outside its range 2.5-4.5, and the thesis gives neither the midship
  coefficient nor bilge-keel dimensions. Of Ikeda's components, the skin-friction part
  (Kato's formula) alone is computable from the thesis data and is negligible at full
  scale (zeta ~ 1e-4 at 10 deg). Set ``roll_damping_ratio`` / ``quadratic_roll_damping``
  from a decay test or a full Ikeda calculation when one is available.
- Hull form for heave and pitch: Cb = V / (L B d) = 0.732 from the thesis data;
  Cwp = (1 + 2 Cb) / 3 = 0.821 (Schneekluth & Bertram 1998, U-shaped sections); waterplane
  area Awp = Cwp L B; its second moments I_T = Cwp^2 L B^3 / 12, I_L = Cwp^2 L^3 B / 12
  (exact for rectangular and diamond waterplanes, 5 % high for an elliptical one);
  KB = d (5/6 - Cb / (3 Cwp)) (Morrish). These give GM_T = KB + BM_T - KG = 8.62 m against
  the thesis's 9.40 m (the check of the hull-form approximations), and GM_L = 620 m.
- Heave and pitch added mass: a33 = rho pi B^2 / 8 per metre (half a circle of diameter B,
  the high-frequency 2-D value) over the waterplane length Cwp L; A55 = A33 (Cwp L)^2 / 12;
  pitch radius of gyration 0.25 LBP; heave and pitch damping ratios 0.2 (radiation-dominated).
  The three degrees of freedom are decoupled: the heave-pitch coupling rho g int x b(x) dx
  vanishes for the fore-aft symmetric waterplane assumed here.
"""

import math
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np
from pydrake.systems.framework import InputPort, LeafSystem_, OutputPort
from pydrake.systems.scalar_conversion import TemplateSystem

from tow_drake._validation import (
    require_finite,
    require_in_range,
    require_non_negative,
    require_positive,
)
from tow_drake.params import WaterParams

__all__ = [
    "HeaveRollPitchCoefficients",
    "RollCoefficients",
    "ShipHeaveRollPitch",
    "ShipHeaveRollPitch_",
    "ShipParams",
    "ShipRoll",
    "ShipRoll_",
    "heave_roll_pitch_coefficients",
    "heave_roll_pitch_state_space",
    "imo_roll_period",
    "linear_state_space",
    "roll_coefficients",
    "roll_frequency_response",
]

ROLL_VARIANTS = ("linear", "nonlinear")


@dataclass
class ShipParams:
    """A ship for the roll and heave-roll-pitch models; defaults: the thesis LNG carrier.

    Attributes
    ----------
    length_overall : float
        LOA (m). Default 288.6 (thesis Table 3); used only for display.
    length : float
        Length between perpendiculars, LBP, also used as the waterline length (m).
        Default 276.0.
    breadth : float
        Moulded breadth B (m). Default 44.0.
    draft : float
        Mean draft d (m). Default 9.321 (Table 4, midship).
    displacement_mass : float
        Displacement m (kg). Default 84,901,300 (84,901.3 t, Table 4).
    vertical_center_of_gravity : float
        KG, height of the centre of gravity above the keel (m). Default 12.329.
    metacentric_height : float
        Transverse GM (m). Default 9.400.
    roll_inertia : float
        Dry roll inertia Ixx about the centre of gravity (kg m^2). Default 1.395e10 (Fig. 19).
    added_roll_inertia : float or None
        Added roll inertia J (kg m^2). ``None`` (default): from the IMO roll-period formula
        (see :func:`imo_roll_period`), J = 7.57e9 kg m^2 for the defaults.
    roll_damping_ratio : float
        Equivalent linear roll damping ratio zeta (-), in [0, 1). Default 0.05 (an
        assumption, not an empirical-method result: see the module docstring).
    quadratic_roll_damping : float or None
        N2 of the nonlinear model (N m s^2 / rad^2). ``None`` (default): the value at which
        the quadratic part equals the linear part at a 10 deg amplitude at resonance,
        N2 = N1 3 pi / (8 omega_n 10 deg).
    vanishing_angle : float
        Angle of vanishing stability phi_v of the cubic GZ curve (rad), in (0, pi/2].
        Default 60 deg (an assumption: the thesis gives no GZ curve).
    waterplane_coefficient : float or None
        Cwp (-). ``None`` (default): (1 + 2 Cb) / 3 from the block coefficient.
    pitch_radius_of_gyration_ratio : float
        Dry pitch radius of gyration over LBP (-). Default 0.25.
    heave_damping_ratio, pitch_damping_ratio : float
        Linear damping ratios of heave and pitch (-). Default 0.2 each.
    wave_slope_coefficient : float or None
        Effective wave-slope coefficient r of the beam-sea roll moment (-). ``None``
        (default): IMO weather criterion r = 0.73 + 0.6 OG / d, at most 1, with
        OG = KG - d; r = 0.924 for the defaults.
    """

    length_overall: float = 288.6
    length: float = 276.0
    breadth: float = 44.0
    draft: float = 9.321
    displacement_mass: float = 84_901_300.0
    vertical_center_of_gravity: float = 12.329
    metacentric_height: float = 9.400
    roll_inertia: float = 1.395e10
    added_roll_inertia: float | None = None
    roll_damping_ratio: float = 0.05
    quadratic_roll_damping: float | None = None
    vanishing_angle: float = math.radians(60.0)
    waterplane_coefficient: float | None = None
    pitch_radius_of_gyration_ratio: float = 0.25
    heave_damping_ratio: float = 0.2
    pitch_damping_ratio: float = 0.2
    wave_slope_coefficient: float | None = None

    def __post_init__(self) -> None:
        for name, unit in (
            ("length_overall", "m"),
            ("length", "m"),
            ("breadth", "m"),
            ("draft", "m"),
            ("displacement_mass", "kg"),
            ("vertical_center_of_gravity", "m"),
            ("metacentric_height", "m"),
            ("roll_inertia", "kg m^2"),
            ("pitch_radius_of_gyration_ratio", ""),
        ):
            setattr(self, name, require_positive(f"ShipParams.{name}", getattr(self, name), unit))
        if self.added_roll_inertia is not None:
            self.added_roll_inertia = require_non_negative(
                "ShipParams.added_roll_inertia", self.added_roll_inertia, "kg m^2"
            )
        if self.quadratic_roll_damping is not None:
            self.quadratic_roll_damping = require_non_negative(
                "ShipParams.quadratic_roll_damping", self.quadratic_roll_damping, "N m s^2/rad^2"
            )
        if self.waterplane_coefficient is not None:
            self.waterplane_coefficient = require_in_range(
                "ShipParams.waterplane_coefficient",
                self.waterplane_coefficient,
                0.0,
                1.0,
                closed=False,
            )
        if self.wave_slope_coefficient is not None:
            self.wave_slope_coefficient = require_in_range(
                "ShipParams.wave_slope_coefficient", self.wave_slope_coefficient, 0.0, 1.0
            )
        for name in ("roll_damping_ratio", "heave_damping_ratio", "pitch_damping_ratio"):
            value = require_finite(f"ShipParams.{name}", getattr(self, name), "-")
            # half-open [0, 1): an underdamped oscillator, as the identification assumes
            if not 0.0 <= value < 1.0:
                raise ValueError(f"ShipParams.{name} must be in [0, 1) (-), got {value!r}")
            setattr(self, name, value)
        self.vanishing_angle = require_in_range(
            "ShipParams.vanishing_angle", self.vanishing_angle, 0.0, math.pi / 2, "rad"
        )
        if self.vanishing_angle == 0.0:
            raise ValueError(
                f"ShipParams.vanishing_angle must be in (0, pi/2] rad, got {self.vanishing_angle}"
            )

    @classmethod
    def lng_carrier(cls) -> "ShipParams":
        """The thesis's 153,000 m^3 LNG carrier in its Table 4 loading condition."""
        return cls()

    def displaced_volume(self, water: WaterParams | None = None) -> float:
        """V = m / rho (m^3)."""
        water = WaterParams() if water is None else water
        return self.displacement_mass / require_positive(
            "WaterParams.density", water.density, "kg/m^3"
        )

    def block_coefficient(self, water: WaterParams | None = None) -> float:
        """Cb = V / (L B d) (-); 0.732 for the defaults."""
        return self.displaced_volume(water) / (self.length * self.breadth * self.draft)

    def waterplane_coefficient_value(self, water: WaterParams | None = None) -> float:
        """Cwp (-): the field if set, else (1 + 2 Cb) / 3 (Schneekluth & Bertram 1998)."""
        if self.waterplane_coefficient is not None:
            return self.waterplane_coefficient
        return (1.0 + 2.0 * self.block_coefficient(water)) / 3.0

    def waterplane_area(self, water: WaterParams | None = None) -> float:
        """Awp = Cwp L B (m^2)."""
        return self.waterplane_coefficient_value(water) * self.length * self.breadth

    def wave_slope_coefficient_value(self) -> float:
        """r (-): the field if set, else min(1, 0.73 + 0.6 (KG - d) / d) (IMO IS Code 2.3.4)."""
        if self.wave_slope_coefficient is not None:
            return self.wave_slope_coefficient
        og = self.vertical_center_of_gravity - self.draft
        return min(1.0, 0.73 + 0.6 * og / self.draft)

    def center_of_buoyancy_height(self, water: WaterParams | None = None) -> float:
        """KB by Morrish's formula d (5/6 - Cb / (3 Cwp)) (m)."""
        cb = self.block_coefficient(water)
        return self.draft * (5.0 / 6.0 - cb / (3.0 * self.waterplane_coefficient_value(water)))

    def transverse_metacentric_height_estimate(self, water: WaterParams | None = None) -> float:
        """GM_T from the hull-form approximations, KB + Cwp^2 L B^3 / (12 V) - KG (m).

        A check of the approximations used for pitch against the thesis's GM (8.62 m
        against 9.40 m for the defaults); the models use :attr:`metacentric_height`.
        """
        cwp = self.waterplane_coefficient_value(water)
        bm = cwp**2 * self.length * self.breadth**3 / 12.0 / self.displaced_volume(water)
        return self.center_of_buoyancy_height(water) + bm - self.vertical_center_of_gravity

    def longitudinal_metacentric_height(self, water: WaterParams | None = None) -> float:
        """GM_L = KB + Cwp^2 L^3 B / (12 V) - KG (m); 620 m for the defaults."""
        cwp = self.waterplane_coefficient_value(water)
        bm_l = cwp**2 * self.length**3 * self.breadth / 12.0 / self.displaced_volume(water)
        return self.center_of_buoyancy_height(water) + bm_l - self.vertical_center_of_gravity


def ship_and_water(
    params: ShipParams | None, water: WaterParams | None
) -> tuple[ShipParams, WaterParams]:
    """The ship and the water given, or the defaults: the thesis LNG carrier, sea water."""
    return (
        ShipParams() if params is None else params,
        WaterParams() if water is None else water,
    )


def imo_roll_period(params: ShipParams) -> float:
    """Roll natural period of the IMO weather criterion, T = 2 C B / sqrt(GM) (s).

    C = 0.373 + 0.023 B / d - 0.043 L / 100 (IMO 2008 IS Code, Part A, 2.3.4; the formula
    is dimensional: B, d, L in m, GM in m, T in s). 10.42 s for the thesis carrier.
    """
    c = 0.373 + 0.023 * params.breadth / params.draft - 0.043 * params.length / 100.0
    return 2.0 * c * params.breadth / math.sqrt(params.metacentric_height)


@dataclass(frozen=True)
class RollCoefficients:
    """The coefficients of the roll equation, derived from :class:`ShipParams`.

    Attributes
    ----------
    dry_inertia, added_inertia, total_inertia : float
        I, J and I + J (kg m^2).
    restoring : float
        C = m g GM (N m / rad).
    linear_damping : float
        N1 (N m s / rad).
    quadratic_damping : float
        N2 (N m s^2 / rad^2).
    damping_ratio : float
        zeta = N1 / (2 sqrt((I + J) C)) (-).
    natural_frequency : float
        Undamped omega_n = sqrt(C / (I + J)) (rad/s).
    natural_period : float
        2 pi / omega_n (s).
    vanishing_angle : float
        phi_v (rad).
    """

    dry_inertia: float
    added_inertia: float
    total_inertia: float
    restoring: float
    linear_damping: float
    quadratic_damping: float
    damping_ratio: float
    natural_frequency: float
    natural_period: float
    vanishing_angle: float


def roll_coefficients(
    params: ShipParams | None = None, water: WaterParams | None = None
) -> RollCoefficients:
    """Derive the roll-equation coefficients (see the module docstring for the sources).

    Parameters
    ----------
    params : ShipParams, optional
        Default: the thesis LNG carrier.
    water : WaterParams, optional
        Only ``gravity`` is used (C = m g GM). Default sea water, g = 9.81 m/s^2.
    """
    params, water = ship_and_water(params, water)
    gravity = require_positive("WaterParams.gravity", water.gravity, "m/s^2")
    restoring = params.displacement_mass * gravity * params.metacentric_height
    if params.added_roll_inertia is None:
        period = imo_roll_period(params)
        total = restoring * (period / (2.0 * math.pi)) ** 2
        added = total - params.roll_inertia
        if added < 0.0:
            raise ValueError(
                "ShipParams.roll_inertia exceeds the total roll inertia of the IMO period "
                f"formula ({params.roll_inertia} > {total} kg m^2): give added_roll_inertia"
            )
    else:
        added = params.added_roll_inertia
        total = params.roll_inertia + added
    omega_n = math.sqrt(restoring / total)
    linear = 2.0 * params.roll_damping_ratio * math.sqrt(total * restoring)
    if params.quadratic_roll_damping is None:
        reference_amplitude = math.radians(10.0)
        quadratic = linear * 3.0 * math.pi / (8.0 * omega_n * reference_amplitude)
    else:
        quadratic = params.quadratic_roll_damping
    return RollCoefficients(
        dry_inertia=params.roll_inertia,
        added_inertia=added,
        total_inertia=total,
        restoring=restoring,
        linear_damping=linear,
        quadratic_damping=quadratic,
        damping_ratio=params.roll_damping_ratio,
        natural_frequency=omega_n,
        natural_period=2.0 * math.pi / omega_n,
        vanishing_angle=params.vanishing_angle,
    )


def linear_state_space(
    params: ShipParams | None = None, water: WaterParams | None = None
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Continuous (A, B, C, D) of the linear roll model, moment [N m] to roll angle [rad].

    State x = [phi (rad), phi' (rad/s)], input u = F (N m), output y = phi (rad):
    A = [[0, 1], [-C / (I + J), -N1 / (I + J)]], B = [[0], [1 / (I + J)]], C = [[1, 0]],
    D = [[0]].

    Returns
    -------
    A : ndarray, shape (2, 2)
    B : ndarray, shape (2, 1)
    C : ndarray, shape (1, 2)
    D : ndarray, shape (1, 1)
    """
    coefficients = roll_coefficients(params, water)
    return _diagonal_second_order_state_space(
        [coefficients.total_inertia], [coefficients.linear_damping], [coefficients.restoring]
    )


def roll_frequency_response(
    frequency, params: ShipParams | None = None, water: WaterParams | None = None
) -> np.ndarray:
    """H(i omega) = C (i omega I - A)^-1 B + D of the linear roll model (rad / N m).

    Parameters
    ----------
    frequency : float or array_like, shape (K,)
        omega (rad/s).
    params, water : optional
        As :func:`linear_state_space`.

    Returns
    -------
    ndarray, shape (K,), complex
    """
    A, B, C, D = linear_state_space(params, water)
    return np.array(
        [
            (C @ np.linalg.solve(1j * w * np.eye(2) - A, B) + D)[0, 0]
            for w in np.atleast_1d(frequency)
        ]
    )


def _diagonal_second_order_state_space(
    mass, damping, stiffness
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """(A, B, C, D) of diag(mass) q'' + diag(damping) q' + diag(stiffness) q = u, y = q."""
    mass, damping, stiffness = (np.asarray(v, dtype=float) for v in (mass, damping, stiffness))
    n = mass.size
    a = np.block(
        [
            [np.zeros((n, n)), np.eye(n)],
            [np.diag(-stiffness / mass), np.diag(-damping / mass)],
        ]
    )
    b = np.vstack([np.zeros((n, n)), np.diag(1.0 / mass)])
    c = np.hstack([np.eye(n), np.zeros((n, n))])
    return a, b, c, np.zeros((n, n))


def _check_variant(variant: str) -> str:
    if variant not in ROLL_VARIANTS:
        raise ValueError(f"variant must be one of {ROLL_VARIANTS}, got {variant!r}")
    return variant


class _SecondOrderPorts(NamedTuple):
    """Port handles of a second-order system: generalised-force input and state outputs."""

    load: InputPort
    position: OutputPort
    velocity: OutputPort
    state: OutputPort


def _declare_second_order_ports(
    system, num_dof: int, input_name: str, position_name: str, velocity_name: str
) -> _SecondOrderPorts:
    """Declare the generalised-force input, [q, v] continuous state and state-only outputs.

    Returns the ports: input ``input_name`` (num_dof), outputs ``position_name`` (q),
    ``velocity_name`` (v) and ``state`` ([q, v]); no output depends on the input (no direct
    feedthrough).
    """
    input_port = system.DeclareVectorInputPort(input_name, num_dof)
    system.DeclareContinuousState(num_dof, num_dof, 0)
    state_only = {system.xc_ticket()}

    def state_slice(start: int, stop: int):
        def calc(context, output) -> None:
            output.SetFromVector(context.get_continuous_state_vector().CopyToVector()[start:stop])

        return calc

    outputs = [
        system.DeclareVectorOutputPort(
            name, stop - start, state_slice(start, stop), prerequisites_of_calc=state_only
        )
        for name, start, stop in (
            (position_name, 0, num_dof),
            (velocity_name, num_dof, 2 * num_dof),
            ("state", 0, 2 * num_dof),
        )
    ]
    return _SecondOrderPorts(input_port, *outputs)


@TemplateSystem.define("ShipRoll_")
def ShipRoll_(T):
    """Template of :class:`ShipRoll` over the scalar type T (float, AutoDiffXd, Expression)."""

    class Impl(LeafSystem_[T]):
        """Roll of a ship at zero speed: (I + J) phi'' + N(phi') + m g GZ(phi) = F.

        N = N1 phi' (linear) or N1 phi' + N2 |phi'| phi' (nonlinear);
        GZ = GM phi (linear) or GM phi (1 - (phi / phi_v)^2) (nonlinear).

        .. pydrake_system::

            name: ShipRoll
            input_ports:
            - roll_moment
            output_ports:
            - roll_angle
            - roll_rate
            - state

        Ports: ``roll_moment`` (1, N m, about body x, positive starboard down);
        ``roll_angle`` (1, rad), ``roll_rate`` (1, rad/s), ``state`` (2: [phi, phi']).
        No output depends directly on the input. The continuous state has second-order
        structure (one position, one velocity).

        Parameters
        ----------
        params : ShipParams, optional
            Default: the thesis LNG carrier.
        variant : {"linear", "nonlinear"}
            Default "linear".
        water : WaterParams, optional
            Only gravity is used. Default sea water.
        """

        def _construct(
            self,
            params: ShipParams | None = None,
            variant: str = "linear",
            water: WaterParams | None = None,
            converter=None,
        ) -> None:
            LeafSystem_[T].__init__(self, converter)
            self.params, self.water = ship_and_water(params, water)
            self.variant = _check_variant(variant)
            self.coefficients = roll_coefficients(self.params, self.water)
            self._ports = _declare_second_order_ports(
                self, 1, "roll_moment", "roll_angle", "roll_rate"
            )

        def _construct_copy(self, other, converter=None) -> None:
            Impl._construct(self, other.params, other.variant, other.water, converter=converter)

        def restoring_moment(self, roll_angle):
            """m g GZ(phi) (N m) for a scalar or array ``roll_angle`` (rad)."""
            restoring = self.coefficients.restoring
            if self.variant == "linear":
                return restoring * roll_angle
            ratio = roll_angle / self.coefficients.vanishing_angle
            return restoring * roll_angle * (1.0 - ratio * ratio)

        def damping_moment(self, roll_rate):
            """N1 phi' [+ N2 |phi'| phi'] (N m) for a scalar ``roll_rate`` (rad/s)."""
            moment = self.coefficients.linear_damping * roll_rate
            if self.variant == "nonlinear":
                moment = moment + self.coefficients.quadratic_damping * abs(roll_rate) * roll_rate
            return moment

        def set_initial_state(self, context, roll_angle: float, roll_rate: float = 0.0) -> None:
            """Set [phi (rad), phi' (rad/s)] in ``context``."""
            context.SetContinuousState([roll_angle, roll_rate])

        def DoCalcTimeDerivatives(self, context, derivatives) -> None:
            state = context.get_continuous_state_vector().CopyToVector()
            roll_angle, roll_rate = state[0], state[1]
            moment = self._ports.load.Eval(context)[0]
            acceleration = (
                moment - self.damping_moment(roll_rate) - self.restoring_moment(roll_angle)
            ) / self.coefficients.total_inertia
            derivatives.get_mutable_vector().SetFromVector(np.array([roll_rate, acceleration]))

    return Impl


ShipRoll = ShipRoll_[None]
"""Roll of the thesis LNG carrier as a Drake system (float); see :func:`ShipRoll_`."""


@dataclass(frozen=True, eq=False)
class HeaveRollPitchCoefficients:
    """Diagonal mass, damping and stiffness of the decoupled heave-roll-pitch model.

    Attributes
    ----------
    mass : ndarray, shape (3,)
        [m + A33 (kg), I + J (kg m^2), I55 + A55 (kg m^2)].
    damping : ndarray, shape (3,)
        [N s/m, N m s/rad, N m s/rad].
    stiffness : ndarray, shape (3,)
        [rho g Awp (N/m), m g GM (N m/rad), m g GM_L (N m/rad)].
    natural_periods : ndarray, shape (3,)
        Undamped periods of heave, roll, pitch (s).
    """

    mass: np.ndarray
    damping: np.ndarray
    stiffness: np.ndarray
    natural_periods: np.ndarray


def heave_roll_pitch_coefficients(
    params: ShipParams | None = None, water: WaterParams | None = None
) -> HeaveRollPitchCoefficients:
    """Derive the heave-roll-pitch coefficients (sources in the module docstring)."""
    params, water = ship_and_water(params, water)
    roll = roll_coefficients(params, water)
    rho = require_positive("WaterParams.density", water.density, "kg/m^3")
    gravity = require_positive("WaterParams.gravity", water.gravity, "m/s^2")
    cwp = params.waterplane_coefficient_value(water)
    waterplane_length = cwp * params.length
    heave_added_mass = rho * math.pi * params.breadth**2 / 8.0 * waterplane_length
    pitch_inertia = (
        params.displacement_mass * (params.pitch_radius_of_gyration_ratio * params.length) ** 2
    )
    pitch_added_inertia = heave_added_mass * waterplane_length**2 / 12.0
    mass = np.array(
        [
            params.displacement_mass + heave_added_mass,
            roll.total_inertia,
            pitch_inertia + pitch_added_inertia,
        ]
    )
    stiffness = np.array(
        [
            rho * gravity * params.waterplane_area(water),
            roll.restoring,
            params.displacement_mass * gravity * params.longitudinal_metacentric_height(water),
        ]
    )
    ratios = np.array(
        [params.heave_damping_ratio, params.roll_damping_ratio, params.pitch_damping_ratio]
    )
    damping = 2.0 * ratios * np.sqrt(mass * stiffness)
    return HeaveRollPitchCoefficients(
        mass=mass,
        damping=damping,
        stiffness=stiffness,
        natural_periods=2.0 * math.pi * np.sqrt(mass / stiffness),
    )


def heave_roll_pitch_state_space(
    params: ShipParams | None = None, water: WaterParams | None = None
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Continuous (A, B, C, D) of the heave-roll-pitch model.

    State x = [z (m), phi (rad), theta (rad), w (m/s), p (rad/s), q (rad/s)], input
    u = [heave force (N, +down), roll moment (N m), pitch moment (N m, +bow up)], output
    y = [z, phi, theta]; returns (A, B, C, D), shapes (6, 6), (6, 3), (3, 6), (3, 3).
    """
    coefficients = heave_roll_pitch_coefficients(params, water)
    return _diagonal_second_order_state_space(
        coefficients.mass, coefficients.damping, coefficients.stiffness
    )


@TemplateSystem.define("ShipHeaveRollPitch_")
def ShipHeaveRollPitch_(T):
    """Template of :class:`ShipHeaveRollPitch` over the scalar type T."""

    class Impl(LeafSystem_[T]):
        """Heave-roll-pitch of a ship at zero speed: M eta'' + D eta' + K eta = tau.

        eta = [z, phi, theta], tau = wave_loads; M, D, K diagonal (linear, decoupled), from
        :func:`heave_roll_pitch_coefficients`.

        .. pydrake_system::

            name: ShipHeaveRollPitch
            input_ports:
            - wave_loads
            output_ports:
            - motion
            - velocity
            - state

        Ports: ``wave_loads`` (3: heave force N (+down), roll moment N m, pitch moment
        N m (+bow up)); ``motion`` (3: z m (+down), phi rad, theta rad); ``velocity`` (3:
        w m/s, p rad/s, q rad/s); ``state`` (6: motion then velocity). No direct
        feedthrough. The derivative is x' = A x + B tau with the (A, B) of
        :func:`heave_roll_pitch_state_space`.
        """

        def _construct(
            self,
            params: ShipParams | None = None,
            water: WaterParams | None = None,
            converter=None,
        ) -> None:
            LeafSystem_[T].__init__(self, converter)
            self.params, self.water = ship_and_water(params, water)
            self.coefficients = heave_roll_pitch_coefficients(self.params, self.water)
            c = self.coefficients
            self._state_matrix, self._input_matrix, _, _ = _diagonal_second_order_state_space(
                c.mass, c.damping, c.stiffness
            )
            self._ports = _declare_second_order_ports(self, 3, "wave_loads", "motion", "velocity")

        def _construct_copy(self, other, converter=None) -> None:
            Impl._construct(self, other.params, other.water, converter=converter)

        def DoCalcTimeDerivatives(self, context, derivatives) -> None:
            state = context.get_continuous_state_vector().CopyToVector()
            loads = self._ports.load.Eval(context)
            derivatives.get_mutable_vector().SetFromVector(
                self._state_matrix @ state + self._input_matrix @ loads
            )

    return Impl


ShipHeaveRollPitch = ShipHeaveRollPitch_[None]
"""Heave-roll-pitch of the thesis LNG carrier as a Drake system (float)."""
