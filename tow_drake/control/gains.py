"""The gains the vehicle controllers share: the depth loop's pitch command and the speed loop.

:class:`~tow_drake.control.PdAutopilot`, :class:`~tow_drake.control.PdController` and
:class:`~tow_drake.control.NnAdaptiveController` have the same two outer loops around
their own attitude laws. The depth loop turns the depth error z_d - z (m, NED: z down)
into a pitch command with a proportional and an integral gain, limited to +-theta_max:

    theta_c = sat(-k_z (z_d - z) - k_zi ∫ (z_d - z) dt + ..., theta_max),

and with a propeller the speed loop sets the thrust by a PI law on the surge-speed error
about a feedforward T_ff (the hull's drag, or the trim thrust scaled by the speed):

    T = T_ff(u_d) + k_u (u_d - u) + k_ui ∫ (u_d - u) dt.

Both integrators stop while their command is saturated in the direction the error drives
it (conditional integration). Each controller's module docstring gives its full law.
"""

# Drake's yaml loader resolves dataclass field types at run time: no
# `from __future__ import annotations` in this module.

from dataclasses import dataclass
from typing import TypeVar

from tow_drake._validation import Validated, in_range, non_negative, require_instance

__all__ = ["DepthAndSpeedGains", "gains_for_vehicle"]

GainsType = TypeVar("GainsType", bound="DepthAndSpeedGains")


@dataclass
class DepthAndSpeedGains(Validated):
    """Gains of the depth loop and the speed loop of a vehicle controller (SI; angles in rad).

    See the module docstring for the two laws. A controller's gains derive from this class
    and add those of its attitude law; they may change the defaults.

    Attributes
    ----------
    depth : float
        k_z, pitch command per metre of depth error (rad/m). Default 0.08.
    depth_integral : float
        k_zi, pitch command per metre second of integrated depth error (rad/(m s)).
        Default 0.004.
    max_pitch_command : float
        theta_max, the limit of the pitch command (rad). Default 0.26 (15 deg).
    speed : float
        k_u, thrust per m/s of surge-speed error (N s/m). Default 2000.
    speed_integral : float
        k_ui, thrust per metre of integrated surge-speed error (N/m). Default 200.
    """

    depth: float = non_negative(0.08, "rad/m")
    depth_integral: float = non_negative(0.004, "rad/(m s)")
    max_pitch_command: float = in_range(0.26, 0.0, 1.2, "rad")
    speed: float = non_negative(2000.0, "N s/m")
    speed_integral: float = non_negative(200.0, "N/m")


def gains_for_vehicle(
    gains: GainsType | None, gains_type: type[GainsType], has_propeller: bool
) -> GainsType:
    """A controller's gains: ``gains`` checked, or the thesis gains of the vehicle kind.

    Parameters
    ----------
    gains : gains_type or None
        The gains given to the controller. None picks
        ``gains_type.thesis_towing_vehicle()`` for a vehicle with a propeller (the towing
        vehicle), else ``gains_type.thesis_towfish()``.
    gains_type : type
        The controller's gains class, with those two class methods.
    has_propeller : bool
        Whether the controlled vehicle has a propeller.

    Returns
    -------
    gains_type
        The gains.

    Raises
    ------
    ValueError
        If ``gains`` is neither None nor a ``gains_type``.
    """
    if gains is None:
        return gains_type.thesis_towing_vehicle() if has_propeller else gains_type.thesis_towfish()
    return require_instance("gains", gains, gains_type)
