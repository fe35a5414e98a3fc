"""Towed point bodies: a clump weight or a depressor at a cable's end."""

# Drake's yaml loader resolves dataclass field types at run time: no
# `from __future__ import annotations` in this module.

import math
from dataclasses import dataclass

import numpy as np

from tow_drake._validation import (
    Validated,
    in_range,
    non_negative,
    positive,
    require_non_negative,
)
from tow_drake.params.water import WaterParams


@dataclass
class TowedBodyParams(Validated):
    """A towed point body: a clump weight, or a depressor with a wing that pulls down.

    The body translates only; its orientation is quasi-static, its axis along the flow
    relative to it, so it has no orientation state. On the velocity relative to the water
    ``u = v - u_c`` (world NED, z down; ``s = |u|``, ``u_hat = u / s``) the force on it is

    * wet weight ``W = (m - rho V) g`` along ``+e_z``;
    * drag ``-0.5 rho (Cd A + C_Dw S) s u``: the body's own and the wing's;
    * lift ``0.5 rho C_L S s^2 n``, perpendicular to the flow and down: ``n`` is the unit
      vector of ``e_z - (e_z . u_hat) u_hat``, the down axis with its component along the
      flow removed, which lies in the vertical plane containing ``u``. With ``h^2 =
      u_x^2 + u_y^2`` it is ``n = (-u_z u_x, -u_z u_y, h^2) / (s h)``. The flow-vertical
      limit (``h -> 0``, no lift plane) is regularised: ``1 / h`` is replaced by
      ``sqrt(1 + eps^2) / sqrt(h^2 + eps^2 s^2)``, ``eps =``
      :attr:`VERTICAL_FLOW_EPSILON` = 0.01, so the lift is exact for a horizontal flow,
      within 0.5 % of the formula for a flow more than 6 degrees from the vertical, and
      fades smoothly to zero as the flow turns vertical. At zero flow the force is the wet
      weight alone and its velocity derivative is zero.

    Attributes
    ----------
    mass : float
        Dry mass m (kg). Default 500.
    added_mass : float
        Isotropic added mass m_a (kg). Default 100.
    displaced_volume : float
        Displaced volume V (m^3): buoyancy rho g V. Default 0.2 m^3, which with the
        defaults gives a wet weight of 2893.95 N in sea water.
    drag_area : float
        Reference area A of the body's drag (m^2). Default 0.3.
    drag_coefficient : float
        Drag coefficient Cd on ``drag_area`` (-); the body's drag is 0.5 rho Cd A |u| u
        on the velocity u relative to the water. Default 1.0.
    wing_area : float
        Planform area S of the depressor's wing (m^2), the reference area of
        ``lift_coefficient`` and ``wing_drag_coefficient``. Default 0: no wing.
    lift_coefficient : float
        Lift coefficient C_L of the wing at its trim angle of attack (-), in [0, 3]; the
        lift, 0.5 rho C_L S |u|^2, pulls down (a wing stalls well below C_L = 3). Default
        0: no lift.
    wing_drag_coefficient : float
        Drag coefficient C_Dw of the wing on ``wing_area`` (-), profile plus induced drag;
        it adds 0.5 rho C_Dw S |u| u to the drag. Default 0.

    The defaults are a clump weight close to case 5's end body;
    :meth:`reference_end_body` gives it exactly, :meth:`depressor` an illustrative
    depressor.
    """

    # Class constants, not fields (no annotation).
    VERTICAL_FLOW_EPSILON = 0.01
    """Regularisation eps of the lift as the flow turns vertical (-).

    The lift magnitude is scaled by ``sqrt(1 + eps^2) sin(theta) / sqrt(sin(theta)^2 +
    eps^2)``, ``theta`` the angle between the flow and the vertical: exactly 1 for a
    horizontal flow, 0.99995 at 45 degrees, 0.9955 at 6, 0.99 at 4, 0.87 at 1 degree,
    and 0 for a vertical flow.
    """
    SQUARED_SPEED_FLOOR = 1e-300
    """Added to |u|^2 under square roots (m^2/s^2) so that AutoDiff stays finite at zero
    flow; it changes no float result for a speed above 1e-142 m/s."""

    mass: float = positive(500.0, "kg")
    added_mass: float = non_negative(100.0, "kg")
    displaced_volume: float = non_negative(0.2, "m^3")
    drag_area: float = non_negative(0.3, "m^2")
    drag_coefficient: float = non_negative(1.0)
    wing_area: float = non_negative(0.0, "m^2")
    lift_coefficient: float = in_range(0.0, 0.0, 3.0)
    wing_drag_coefficient: float = non_negative(0.0)

    @classmethod
    def reference_end_body(cls, water: WaterParams | None = None) -> "TowedBodyParams":
        """Case 5's end body: wet weight 2894 N, drag 153.75 N at 1 m/s, 600 kg with added mass.

        Mass 500 kg plus 100 kg added mass, CdA = 0.3 m^2 (0.5 * 1025 * 0.3 * 1^2 =
        153.75 N), and the displaced volume chosen so that the wet weight in ``water``
        (default sea water) is exactly 2894 N.
        """
        water = WaterParams() if water is None else water
        mass = 500.0
        wet_weight = 2894.0  # (N), issue 3 case 5
        volume = (mass * water.gravity - wet_weight) / (water.density * water.gravity)
        return cls(
            mass=mass,
            added_mass=100.0,
            displaced_volume=volume,
            drag_area=0.3,
            drag_coefficient=1.0,
        )

    @classmethod
    def depressor(cls, **overrides: float) -> "TowedBodyParams":
        """An illustrative flat-wing depressor of 400 kg with 1 m^2 of wing, C_L = 1.

        The numbers are illustrative, not a product's data: they are sized like the
        commercial V-fin and flat-wing depressors that hold towed sonars and cable down
        (a few hundred kg, a wing of about 1 m^2 trimmed near C_L = 1). Mass 400 kg (steel
        wing and ballast), displaced volume 0.06 m^3 (wet weight 3320.7 N in sea water),
        added mass 150 kg, bluff parts (ballast, bridle, shackles) CdA = 0.2 m^2, wing
        S = 1 m^2 with C_L = 1.0 and C_Dw = 0.2 (profile drag about 0.02 plus the induced
        drag C_L^2 / (pi e AR) of a low-aspect-ratio wing, AR = 2, e = 0.9). At 2 m/s
        through sea water: lift 2050 N, drag 820 N (L/D = 2.5).

        Parameters
        ----------
        **overrides
            Fields to change (for example ``displaced_volume=0.1``).
        """
        values = {
            "mass": 400.0,
            "added_mass": 150.0,
            "displaced_volume": 0.06,
            "drag_area": 0.2,
            "drag_coefficient": 1.0,
            "wing_area": 1.0,
            "lift_coefficient": 1.0,
            "wing_drag_coefficient": 0.2,
        }
        values.update(overrides)
        return cls(**values)

    @property
    def total_mass(self) -> float:
        """Mass plus added mass, m + m_a (kg)."""
        return self.mass + self.added_mass

    def wet_weight(self, water: WaterParams) -> float:
        """Weight less buoyancy (m - rho V) g (N), positive when the body sinks."""
        return (self.mass - water.density * self.displaced_volume) * water.gravity

    def drag_factor(self, water: WaterParams) -> float:
        """The factor 0.5 rho (Cd A + C_Dw S) of the quadratic drag, wing included (kg/m)."""
        body = 0.5 * water.density * self.drag_coefficient * self.drag_area
        return body + 0.5 * water.density * self.wing_drag_coefficient * self.wing_area

    def lift_factor(self, water: WaterParams) -> float:
        """The factor 0.5 rho C_L S of the lift 0.5 rho C_L S |u|^2 (kg/m)."""
        return 0.5 * water.density * self.lift_coefficient * self.wing_area

    def hydrostatic_and_drag_force(
        self, velocity: np.ndarray, current: np.ndarray, water: WaterParams
    ) -> np.ndarray:
        """Wet weight plus drag plus lift, world NED (N), shape (3,).

        The force of the class docstring. Works on float arrays and on object arrays of
        Drake scalars (AutoDiffXd, Expression): it has no branch on the velocity.

        Parameters
        ----------
        velocity, current : ndarray, shape (3,)
            Body velocity and current velocity, world NED (m/s).
        water : WaterParams
            The water (density, gravity).

        Returns
        -------
        ndarray, shape (3,)
            The force (N), of the velocities' scalar type.
        """
        relative = np.asarray(velocity) - np.asarray(current)
        speed = np.sqrt(relative @ relative + self.SQUARED_SPEED_FLOOR)
        force = -self.drag_factor(water) * speed * relative
        lift_factor = self.lift_factor(water)
        if lift_factor != 0.0:
            eps2 = self.VERTICAL_FLOW_EPSILON**2
            horizontal2 = relative[0] * relative[0] + relative[1] * relative[1]
            denominator = np.sqrt(
                horizontal2 + eps2 * (relative @ relative) + self.SQUARED_SPEED_FLOOR
            )
            scale = lift_factor * math.sqrt(1.0 + eps2) * speed / denominator
            force = force + scale * np.array(
                [-relative[2] * relative[0], -relative[2] * relative[1], horizontal2]
            )
        force[2] = force[2] + self.wet_weight(water)
        return force

    def velocity_tangent(
        self, velocity: np.ndarray, current: np.ndarray, water: WaterParams
    ) -> np.ndarray:
        """Derivative of :meth:`hydrostatic_and_drag_force` by the body velocity (kg/s).

        With ``u = v - u_c``, ``s = |u|``, ``k = 0.5 rho (Cd A + C_Dw S)``,
        ``c = 0.5 rho C_L S sqrt(1 + eps^2)``, ``D = sqrt(u^T P u)``, ``P = diag(1 + eps^2,
        1 + eps^2, eps^2)`` and ``w = (-u_z u_x, -u_z u_y, u_x^2 + u_y^2)`` the force is
        ``W e_z - k s u + c (s / D) w``, so

        ``dF/dv = -k (s I + u u^T / s) + c [w (u / (s D) - s P u / D^3)^T + (s / D) dw/du]``

        with ``dw/du = [[-u_z, 0, -u_x], [0, -u_z, -u_y], [2 u_x, 2 u_y, 0]]``. The drag
        part is symmetric, the lift part is not. At zero flow the derivative is zero.
        Same parameters as :meth:`hydrostatic_and_drag_force`.

        Returns
        -------
        ndarray, shape (3, 3), float
            ``d force_i / d velocity_j`` (N s/m).
        """
        u = np.asarray(velocity, dtype=float) - np.asarray(current, dtype=float)
        speed = math.sqrt(u @ u)
        if speed == 0.0:
            return np.zeros((3, 3))
        tangent = -self.drag_factor(water) * (speed * np.eye(3) + np.outer(u, u) / speed)
        lift_factor = self.lift_factor(water)
        if lift_factor != 0.0:
            eps2 = self.VERTICAL_FLOW_EPSILON**2
            weights = np.array([1.0 + eps2, 1.0 + eps2, eps2])
            denominator = math.sqrt(u @ (weights * u))
            w = np.array([-u[2] * u[0], -u[2] * u[1], u[0] ** 2 + u[1] ** 2])
            dw = np.array([[-u[2], 0.0, -u[0]], [0.0, -u[2], -u[1]], [2.0 * u[0], 2.0 * u[1], 0.0]])
            ratio_gradient = u / (speed * denominator) - speed * weights * u / denominator**3
            c = lift_factor * math.sqrt(1.0 + eps2)
            tangent = tangent + c * (np.outer(w, ratio_gradient) + speed / denominator * dw)
        return tangent

    def steady_tow_angle(self, speed: float, water: WaterParams) -> float:
        """Angle below the horizontal of the cable at the body in steady level tow (rad).

        The body moves level at ``speed`` through the water; the cable holds it against
        its drag D and its wet weight plus lift W + L, so it pulls along
        ``(D, 0, -(W + L))``: the angle is ``atan2(W + L, D)`` (pi / 2 at zero speed for
        a sinking body; negative for a buoyant body without enough lift).

        Parameters
        ----------
        speed : float
            Tow speed through the water (m/s), non-negative.
        water : WaterParams
        """
        speed = require_non_negative("speed", speed, "m/s")
        force = self.hydrostatic_and_drag_force(np.array([speed, 0.0, 0.0]), np.zeros(3), water)
        return math.atan2(force[2], -force[0])
