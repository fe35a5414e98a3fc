"""The 6-DOF vehicles: hull hydrodynamic coefficients, actuators, mass properties."""

# Drake's yaml loader resolves dataclass field types at run time: no
# `from __future__ import annotations` in this module.

import dataclasses
from dataclasses import dataclass, field

from tow_drake._validation import (
    Validated,
    checked,
    finite,
    in_range,
    non_negative,
    positive,
    require_positive,
    require_vector,
)


@dataclass
class HullCoefficients(Validated):
    """Hydrodynamic data of a reference hull, scaled to each vehicle by the prime system.

    The defaults are the REMUS 100 AUV of Prestero (2001, MIT MS thesis, Tables 2.1, 4.x)
    as revised by Hall & Anstee (2011, DSTO-TR-2576): a Myring hull of length 1.3327 m
    and diameter 0.191 m in water of 1030 kg/m^3. A coefficient with units kg m^k is scaled
    to a vehicle of length L in water of density rho by (rho / rho_ref) (L / L_ref)^(3 + k)
    (Fossen 2021, Section 6.5: prime system, forces / (rho L^2 U^2 / 2)). In prime units
    the thesis vehicles have nearly the mass of REMUS 100 (m' = m / (rho L^3 / 2) = 0.025
    towing vehicle, 0.023 towfish, 0.025 REMUS), which is what makes the scaling defensible.

    Only coefficients that come from the flow around the hull are given here; what can be
    derived (crossflow drag integrals, Coriolis and Munk moments of the added mass, fin and
    body lift) is computed from the geometry in :mod:`tow_drake.vehicles.hull`, so it is not counted
    twice. Recorded choices where the REMUS sources disagree:

    - Prestero's table gives Y_v|v| = -1310 kg/m but Z_w|w| = -131 kg/m on an
      axisymmetric hull. Here both come from the crossflow integral
      -rho Cdc ∫ R(x) dx with Cdc = 1.1, which gives -131 kg/m: the 1310 is a slip.
    - Roll: Prestero gives K_pdot = -0.0141 kg m^2 and K_p|p| = -0.00130 kg m^2;
      Hall & Anstee revise them to -0.0704 and -0.130. The revised pair is used.
    - The Munk moments are kept: they arise from the added-mass Coriolis matrix C_A(nu_r)
      (Fossen 2021, eq. 6.43) and are not zeroed as in Fossen's Python REMUS model.

    Attributes
    ----------
    reference_length : float
        Hull length of the reference vehicle (m). 1.3327.
    reference_density : float
        Water density of the reference data (kg/m^3). 1030.
    nose_length, mid_length, tail_length : float
        Myring profile lengths a, b, c (m): 0.191, 0.654, 0.541.
    nose_offset, tail_offset : float
        Truncations of the nose and tail, a_offset and c_offset (m): 0.0165, 0.0368.
    nose_shape_exponent : float
        Myring n (-): 2.
    tail_half_angle : float
        Myring theta (rad): 0.436.
    diameter : float
        Maximum hull diameter d (m): 0.191.
    surge_drag_coefficient : float
        Axial drag coefficient on the frontal area (-): 0.2, X_u|u| = -rho c_du A_f / 2.
    crossflow_drag_coefficient : float
        Cdc of a cylinder in crossflow (-): 1.1 (Hoerner).
    body_lift_coefficient : float
        C_ydbeta, body lift slope on d^2 (-): 1.2.
    body_lift_center : float
        x_cp, centre of pressure of body lift, forward of the centre of buoyancy (m): 0.321.
    fin_lift_slope : float
        c_L_alpha of one fin (1/rad): 3.12.
    fin_area : float
        Planform area S_fin of one fin (m^2): 0.00665.
    fin_position : float
        x_fin, fin post position forward of the centre of buoyancy (m): -0.6827.
    rudder_effectiveness : float
        Factor on rudder lift (-): 1.0 (Hall & Anstee reduce it to 1/3.5 for the REMUS
        rudder; the thesis vehicles' fins are not documented).
    X_udot, Y_vdot, Y_rdot, Z_wdot, Z_qdot, K_pdot, M_wdot, M_qdot, N_vdot, N_rdot : float
        Added-mass derivatives about the centre of buoyancy (kg, kg m, kg m^2).
    K_pp : float
        Roll drag K_p|p| (kg m^2).
    """

    reference_length: float = positive(1.3327, "m")
    reference_density: float = positive(1030.0, "kg/m^3")
    nose_length: float = positive(0.191, "m")
    mid_length: float = positive(0.654, "m")
    tail_length: float = positive(0.541, "m")
    nose_offset: float = non_negative(0.0165, "m")
    tail_offset: float = non_negative(0.0368, "m")
    nose_shape_exponent: float = positive(2.0)
    tail_half_angle: float = in_range(0.436, 0.0, 1.5, "rad")
    diameter: float = positive(0.191, "m")
    surge_drag_coefficient: float = non_negative(0.2)
    crossflow_drag_coefficient: float = non_negative(1.1)
    body_lift_coefficient: float = non_negative(1.2)
    body_lift_center: float = finite(0.321, "m")
    fin_lift_slope: float = positive(3.12)
    fin_area: float = non_negative(0.00665, "m^2")
    fin_position: float = finite(-0.6827, "m")
    rudder_effectiveness: float = non_negative(1.0)
    X_udot: float = checked(-0.93, "non_positive", "kg")
    Y_vdot: float = checked(-35.5, "non_positive", "kg")
    Y_rdot: float = finite(1.93, "kg m")
    Z_wdot: float = checked(-35.5, "non_positive", "kg")
    Z_qdot: float = finite(-1.93, "kg m")
    K_pdot: float = checked(-0.0704, "non_positive", "kg m^2")  # Hall & Anstee 2011
    M_wdot: float = finite(-1.93, "kg m")
    M_qdot: float = checked(-4.88, "non_positive", "kg m^2")
    N_vdot: float = finite(1.93, "kg m")
    N_rdot: float = checked(-4.88, "non_positive", "kg m^2")
    K_pp: float = checked(-0.130, "non_positive", "kg m^2")  # Hall & Anstee 2011

    HYDRODYNAMIC_FIELDS = (
        "surge_drag_coefficient",
        "crossflow_drag_coefficient",
        "body_lift_coefficient",
        "fin_lift_slope",
        "X_udot",
        "Y_vdot",
        "Y_rdot",
        "Z_wdot",
        "Z_qdot",
        "K_pdot",
        "M_wdot",
        "M_qdot",
        "N_vdot",
        "N_rdot",
        "K_pp",
    )
    """The coefficients a towing tank or a CFD study would measure (drag, lift, added mass)."""

    def scaled(self, factor: float) -> "HullCoefficients":
        """A copy with every hydrodynamic coefficient times ``factor`` (geometry kept).

        For a plant whose hydrodynamics differ from the model its controller is given:
        ``factor`` 1.25 makes drag, lift and added mass 25 % larger.
        """
        factor = require_positive("HullCoefficients.scaled factor", factor)
        changes = {name: factor * getattr(self, name) for name in self.HYDRODYNAMIC_FIELDS}
        return dataclasses.replace(self, **changes)


@dataclass
class ActuatorParams(Validated):
    """Propeller and control fins of a vehicle, in physical units.

    The fin pairs (a rudder pair for yaw, a stern-plane or elevator pair for pitch) sit
    at the hull's fin position; their lift grows with the square of the surge speed (see
    :mod:`tow_drake.vehicles.hull`). Each deflection follows its command through a first-order
    servo with saturated angle and rate; the thrust through a first-order lag with
    saturated magnitude.

    Attributes
    ----------
    has_propeller : bool
        A towfish has none: its command port then has no thrust entry. Default True.
    max_thrust : float
        Largest forward thrust (N). Default 20e3, sized to tow the 200 m cable and
        towfish at 2-3 m/s (the thesis gives no propeller data).
    max_reverse_thrust : float
        Largest astern thrust, as a positive number (N). Default 10e3.
    thrust_time_constant : float
        Time constant of the thrust response (s). Default 1.0.
    max_fin_angle : float
        Deflection limit of rudder and planes (rad). Default 0.4363 (25 deg).
    max_fin_rate : float
        Deflection rate limit (rad/s). Default 0.3491 (20 deg/s).
    fin_time_constant : float
        Servo time constant (s). Default 0.1.
    """

    has_propeller: bool = True
    max_thrust: float = non_negative(20.0e3, "N")
    max_reverse_thrust: float = non_negative(10.0e3, "N")
    thrust_time_constant: float = positive(1.0, "s")
    max_fin_angle: float = in_range(0.4363, 0.0, 1.0, "rad")
    max_fin_rate: float = positive(0.3491, "rad/s")
    fin_time_constant: float = positive(0.1, "s")


@dataclass
class VehicleParams:
    """A 6-DOF marine vehicle (rigid body) in Fossen's form.

    Attributes
    ----------
    length : float
        Overall length L (m); also the reference length of the hydrodynamic scaling.
    mass : float
        Mass m (kg).
    inertia : list of float, length 3
        Principal moments of inertia (Ixx, Iyy, Izz) about the centre of mass, in body axes
        (kg m^2). Must be positive and satisfy the triangle inequality.
    center_of_mass : list of float, length 3
        Centre of mass r_g in the body frame (forward, starboard, down) measured from the
        body origin (m).
    displaced_volume : float or None
        Volume of the hull when fully submerged (m^3). ``None`` means the volume of the
        scaled reference hull (see :class:`HullCoefficients`). The buoyancy acts at the
        hull's centre of buoyancy, on the hull axis (body z = 0) directly above the centre
        of mass, so the vehicle trims level.
    tow_point : list of float, length 3
        Where the tow cable is attached, in the body frame from the body origin (m).
    hull : HullCoefficients
        The reference hull data scaled to this vehicle.
    actuators : ActuatorParams
        Propeller and fins.
    allow_inertia_triangle_violation : bool
        Accept principal moments that violate the triangle inequality (no rigid body has
        them). Default False. Only :meth:`towing_vehicle` sets it, to keep the thesis
        data verbatim: there Iyy = 3969.8 > Ixx + Izz = 3466.1 kg m^2.

    The defaults are the thesis towfish (Table 1).
    """

    length: float = 3.3
    mass: float = 416.0
    inertia: list[float] = field(default_factory=lambda: [28.64, 286.35, 301.47])
    center_of_mass: list[float] = field(default_factory=lambda: [1.0, 0.0, 0.12])
    displaced_volume: float | None = 0.3856
    tow_point: list[float] = field(default_factory=lambda: [1.33, 0.0, -0.24])
    hull: HullCoefficients = field(default_factory=HullCoefficients)
    actuators: ActuatorParams = field(default_factory=lambda: ActuatorParams(has_propeller=False))
    allow_inertia_triangle_violation: bool = False

    def __post_init__(self) -> None:
        self.length = require_positive("VehicleParams.length", self.length, "m")
        self.mass = require_positive("VehicleParams.mass", self.mass, "kg")
        inertia = require_vector("VehicleParams.inertia", self.inertia, 3, "kg m^2")
        for axis, value in zip(("Ixx", "Iyy", "Izz"), inertia, strict=True):
            require_positive(f"VehicleParams.inertia {axis}", value, "kg m^2")
        for i in range(3 if not self.allow_inertia_triangle_violation else 0):
            others = inertia.sum() - inertia[i]
            if inertia[i] > others * (1.0 + 1e-12):
                raise ValueError(
                    "VehicleParams.inertia must satisfy the triangle inequality "
                    f"(each moment <= sum of the other two), got {inertia.tolist()} kg m^2"
                )
        self.inertia = [float(v) for v in inertia]
        self.center_of_mass = [
            float(v)
            for v in require_vector("VehicleParams.center_of_mass", self.center_of_mass, 3, "m")
        ]
        if self.displaced_volume is not None:
            self.displaced_volume = require_positive(
                "VehicleParams.displaced_volume", self.displaced_volume, "m^3"
            )
        self.tow_point = [
            float(v) for v in require_vector("VehicleParams.tow_point", self.tow_point, 3, "m")
        ]
        if not isinstance(self.hull, HullCoefficients):
            raise ValueError(f"VehicleParams.hull must be HullCoefficients, got {self.hull!r}")
        if not isinstance(self.actuators, ActuatorParams):
            raise ValueError(
                f"VehicleParams.actuators must be ActuatorParams, got {self.actuators!r}"
            )

    @classmethod
    def towing_vehicle(cls) -> "VehicleParams":
        """The thesis's semi-submersible towing vehicle ("mother ship"), Table 1.

        The thesis inertia is kept verbatim although it is not that of a rigid body:
        Iyy = 3969.8 kg m^2 exceeds Ixx + Izz = 3466.1 kg m^2, and both Iyy and Izz look
        low for an 8.2 m hull (radius of gyration 0.09 L, where a slender hull has about
        0.25 L, as the towfish does). Pass your own ``inertia`` for a consistent body.
        """
        return cls(
            length=8.2,
            mass=6950.0,
            inertia=[397.04, 3969.8, 3069.1],
            center_of_mass=[0.0, 0.0, 0.2],
            # 1 % reserve buoyancy in sea water (6950 kg x 1.01 / 1025 kg/m^3): the
            # vehicle floats awash when stopped and is held at depth by its stern planes
            displaced_volume=6.848,
            # under the hull, 3.3 m aft of the centre of mass
            tow_point=[-3.3, 0.0, 0.55],
            actuators=ActuatorParams(has_propeller=True),
            allow_inertia_triangle_violation=True,
        )

    @classmethod
    def towfish(cls) -> "VehicleParams":
        """The thesis's towfish, Table 1.

        The thesis gives no displacement: 0.3856 m^3 makes it 5 % heavy in sea water
        (wet weight 204 N), so that it sinks when the cable slackens. The tow point is on
        the back, 0.33 m ahead of the centre of mass, so the cable pull is stabilising.
        These are the class's defaults.
        """
        return cls()
