"""Line-Of-Sight (LOS) path following over waypoints, plain or integral.

On the active segment k, from waypoint p_k to p_{k+1} (north, east; m), with the vehicle
at p = (x, y) (Fossen 2021, Ch. 12):

    pi_p = atan2(y_{k+1} - y_k, x_{k+1} - x_k)            path-tangential angle
    s    =  cos(pi_p) (x - x_k) + sin(pi_p) (y - y_k)      along-track distance
    e    = -sin(pi_p) (x - x_k) + cos(pi_p) (y - y_k)      cross-track error
    psi_d = pi_p - atan((e + kappa e_i) / Delta)           LOS heading
    e_i' = Delta e / (Delta^2 + (e + kappa e_i)^2)          integral LOS (Borhaug et al. 2008)

Sign convention: e > 0 when the vehicle is to starboard of the path (to the right of the
direction of travel; e.g. east of a path heading north), and psi_d then turns it to port.
Delta is the lookahead distance. kappa = 0 is plain LOS (e_i stays 0); kappa > 0 removes
the steady cross-track offset a cross current leaves: a vehicle crabbing into a current
v_c across the path at speed U needs psi - pi_p = -asin(v_c / U), which plain LOS gives
only at e = Delta tan(asin(v_c / U)) = Delta v_c / sqrt(U^2 - v_c^2).

Switching. The segment index k is discrete state, advanced by a per-step unrestricted
update (``DeclarePerStepUnrestrictedUpdateEvent``): at the start of every simulator step
the index moves on while the switching condition holds, and e_i is reset to zero on a new
segment. The condition, for k below the last segment, is either

* ``"circle"``: |p - p_{k+1}| <= R (acceptance circle), or
* ``"along_track"``: s >= L_k - R, L_k the segment's length (past the end, less R).

The switch thus takes effect at the first step boundary after the condition holds: exact
for Drake's simulator in that no crossing goes unseen and no period aliasing enters, with a
lag of at most one integrator step (bound it by the integrator's maximum step size). On
the last segment the line is followed past its end.

Heading continuity. The output heading is psi + wrap(psi_d - psi), with psi the vehicle's
(possibly unwrapped) heading: an autopilot sees its heading error in (-pi, pi] without a
2 pi jump however many turns the vehicle has made. The command jumps only where the
segment changes, by less than the corner's angle.

Linearisation. On a segment the law is smooth, and the system supports AutoDiffXd. A
Diagram holding both continuous and discrete state cannot be linearised by Drake
(``Linearize`` / ``FirstOrderTaylorApproximation`` abort the process on it): build the
linearisation copy with ``fixed_segment=k``, which has no discrete state and no switching
event, only the law on segment k.

Ports: inputs ``vehicle_state`` (12) and ``reference`` (3: depth, heading (ignored),
speed); outputs ``reference`` (3: depth, LOS heading, speed), ``cross_track_error`` (1,
m) and ``active_segment`` (1, the index k).
"""

import math
from dataclasses import dataclass, field

import numpy as np
from pydrake.autodiffutils import AutoDiffXd
from pydrake.math import atan
from pydrake.systems.framework import BasicVector_, EventStatus, LeafSystem_
from pydrake.systems.scalar_conversion import TemplateSystem

from tow_drake._validation import Validated, non_negative, positive, require_instance
from tow_drake.ports import declare_state_and_reference_inputs
from tow_drake.signals import VehicleState

__all__ = ["SWITCHING_MODES", "LosGuidance", "LosGuidance_", "LosParams"]

SWITCHING_MODES = ("circle", "along_track")

_MIN_SEGMENT_LENGTH = 1e-6  # m: closer consecutive waypoints count as repeated

# the entries of vehicle_state the law reads (VehicleState layout)
_NORTH, _EAST, _HEADING = (VehicleState.get_fields().index(name) for name in ("x", "y", "psi"))


@dataclass
class LosParams(Validated):
    """Parameters of :class:`LosGuidance`.

    Attributes
    ----------
    waypoints : list of [north, east]
        At least two waypoints (m), no two consecutive ones equal.
    lookahead : float
        Delta, the lookahead distance (m), in (0, inf). Default 50.
    acceptance_radius : float
        R (m), in [0, inf): the acceptance circle (``"circle"``) or the distance short of
        the segment's end at which to switch (``"along_track"``). Default 10.
    integral_gain : float
        kappa (-), in [0, inf); 0 (default) is plain LOS.
    switching : {"circle", "along_track"}
        How the next segment is chosen; see the module docstring. Default ``"circle"``.
    """

    waypoints: list[list[float]] = field(default_factory=lambda: [[0.0, 0.0], [1000.0, 0.0]])
    lookahead: float = positive(50.0, "m")
    acceptance_radius: float = non_negative(10.0, "m")
    integral_gain: float = non_negative(0.0)
    switching: str = "circle"

    def __post_init__(self) -> None:
        super().__post_init__()
        points = np.asarray(self.waypoints, dtype=float)
        if points.ndim != 2 or points.shape[1] != 2 or points.shape[0] < 2:
            raise ValueError(
                "LosParams.waypoints must be at least 2 [north, east] pairs (m), got "
                f"{self.waypoints!r}"
            )
        if not np.all(np.isfinite(points)):
            raise ValueError(f"LosParams.waypoints must be finite (m), got {self.waypoints!r}")
        lengths = np.linalg.norm(np.diff(points, axis=0), axis=1)
        repeated = np.flatnonzero(lengths < _MIN_SEGMENT_LENGTH)
        if repeated.size:
            k = int(repeated[0])
            raise ValueError(
                f"LosParams.waypoints {k} and {k + 1} repeat {points[k].tolist()} (m): "
                "consecutive waypoints must differ"
            )
        if self.switching not in SWITCHING_MODES:
            raise ValueError(
                f"LosParams.switching must be one of {SWITCHING_MODES}, got {self.switching!r}"
            )
        self.waypoints = points.tolist()

    @classmethod
    def thesis(cls, waypoints, **overrides) -> "LosParams":
        """The thesis's sway gains (Table 2, mother ship) as LOS parameters.

        Its cross-track gains K_p = 0.015 rad/m and K_i = 0.00002 rad/(m s) are, for small
        errors, LOS's 1 / Delta and kappa / Delta^2: Delta = 66.7 m, kappa = 0.0889.
        """
        proportional, integral = 0.015, 0.00002
        lookahead = 1.0 / proportional
        values = {"lookahead": lookahead, "integral_gain": integral * lookahead**2}
        values.update(overrides)
        return cls(waypoints=[list(p) for p in waypoints], **values)

    @property
    def num_segments(self) -> int:
        """Number of path segments (waypoints less one)."""
        return len(self.waypoints) - 1


def _wrap(angle):
    """``angle`` wrapped to (-pi, pi] (rad); for AutoDiffXd the derivatives pass unchanged."""
    value = angle if isinstance(angle, float | np.floating) else angle.value()
    return angle - 2.0 * math.pi * math.floor((value + math.pi) / (2.0 * math.pi))


@TemplateSystem.define("LosGuidance_", T_list=[float, AutoDiffXd])
def LosGuidance_(T):
    """Scalar-type template of :class:`LosGuidance`."""

    # float: the math module on Python floats; AutoDiffXd: Drake's overloads
    arctan = math.atan if T is float else atan

    class Impl(LeafSystem_[T]):
        """LOS path following over waypoints; see the module docstring.

        .. pydrake_system::

            name: LosGuidance
            input_ports:
            - vehicle_state
            - reference
            output_ports:
            - reference
            - cross_track_error
            - active_segment

        Ports
        -----
        vehicle_state : input, size 12
            [eta, nu] of the steered vehicle (``MarineVehicle`` ``state``).
        reference : input, size 3
            [depth (m), heading (rad, ignored), speed (m/s)].
        reference : output, size 3
            [depth, LOS heading psi_d (rad, within pi of the vehicle's heading), speed],
            for a controller's ``reference``.
        cross_track_error : output, size 1
            e (m), positive to starboard of the path.
        active_segment : output, size 1
            k, the segment from waypoint k to k + 1.

        State: continuous e_i (m) when ``integral_gain`` > 0; discrete k unless
        ``fixed_segment`` is given.

        Parameters
        ----------
        params : LosParams
        fixed_segment : int, optional
            Follow segment k only: no discrete state, no switching (for linearisation).
        """

        def _construct(
            self,
            params: LosParams | None = None,
            fixed_segment: int | None = None,
            converter=None,
        ):
            LeafSystem_[T].__init__(self, converter)
            self.params = require_instance("params", params, LosParams, default=True)
            count = self.params.num_segments
            if fixed_segment is not None and (
                int(fixed_segment) != fixed_segment or not 0 <= fixed_segment < count
            ):
                raise ValueError(
                    f"fixed_segment must be an integer in [0, {count - 1}], got {fixed_segment!r}"
                )
            self.fixed_segment = None if fixed_segment is None else int(fixed_segment)
            points = np.asarray(self.params.waypoints, dtype=float)
            delta = np.diff(points, axis=0)
            self._ends = points[1:]
            self._lengths = np.linalg.norm(delta, axis=1)
            angles = np.arctan2(delta[:, 1], delta[:, 0]).tolist()
            # per segment, as Python floats: (x_k, y_k, pi_p, cos pi_p, sin pi_p)
            self._segment_frames = [
                (start_north, start_east, angle, math.cos(angle), math.sin(angle))
                for (start_north, start_east), angle in zip(
                    points[:-1].tolist(), angles, strict=True
                )
            ]
            self.has_integral = self.params.integral_gain > 0.0

            self._state_input, self._reference_input = declare_state_and_reference_inputs(self)
            if self.has_integral:
                self.DeclareContinuousState(1)
            if self.fixed_segment is None:
                self._segment_index = self.DeclareDiscreteState(1)
                self.DeclarePerStepUnrestrictedUpdateEvent(self._switch)
            self.DeclareVectorOutputPort("reference", 3, self._calc_reference)
            self.DeclareVectorOutputPort("cross_track_error", 1, self._calc_cross_track)
            self.DeclareVectorOutputPort("active_segment", 1, self._calc_segment)

        def _construct_copy(self, other, converter=None):
            Impl._construct(self, other.params, other.fixed_segment, converter=converter)

        # ---- geometry -------------------------------------------------------------
        def segment(self, context) -> int:
            """The active segment k in ``context``."""
            if self.fixed_segment is not None:
                return self.fixed_segment
            value = context.get_discrete_state(self._segment_index).GetAtIndex(0)
            return round(value if T is float else value.value())

        def set_segment(self, context, k: int) -> None:
            """Make segment ``k`` active (and reset e_i) in ``context``."""
            if self.fixed_segment is not None:
                raise ValueError("a LosGuidance with fixed_segment has no segment state")
            if int(k) != k or not 0 <= k < self.params.num_segments:
                raise ValueError(f"k must be in [0, {self.params.num_segments - 1}], got {k!r}")
            context.SetDiscreteState(self._segment_index, [float(k)])
            if self.has_integral:
                context.SetContinuousState([0.0])

        def _track(self, k: int, north, east):
            """(along-track s, cross-track e) of the position (north, east) on segment k (m)."""
            start_north, start_east, _, c, s = self._segment_frames[k]
            dx = north - start_north
            dy = east - start_east
            return c * dx + s * dy, -s * dx + c * dy

        def _integral(self, context):
            if not self.has_integral:
                return 0.0
            return context.get_continuous_state_vector().GetAtIndex(0)

        def _position_and_heading(self, context) -> tuple:
            """(north (m), east (m), psi (rad)) of ``vehicle_state``, scalars of T."""
            state = self._state_input.Eval(context).tolist()
            return state[_NORTH], state[_EAST], state[_HEADING]

        def _switch_now(self, k: int, north, east) -> bool:
            if k >= self.params.num_segments - 1:
                return False
            radius = self.params.acceptance_radius
            if self.params.switching == "circle":
                end_north, end_east = self._ends[k]
                distance_sq = (north - end_north) ** 2 + (east - end_east) ** 2
                return distance_sq <= radius**2
            along, _ = self._track(k, north, east)
            return along >= self._lengths[k] - radius

        def _switch(self, context, state):
            north, east, _ = self._position_and_heading(context)
            k = start = self.segment(context)
            while self._switch_now(k, north, east):
                k += 1
            if k != start:
                state.get_mutable_discrete_state(self._segment_index).SetFromVector([float(k)])
                if self.has_integral:
                    state.get_mutable_continuous_state().get_mutable_vector().SetFromVector([0.0])
            return EventStatus.Succeeded()

        def _los(self, context):
            """(psi_d wrapped to the vehicle's heading, e, e + kappa e_i)."""
            north, east, psi = self._position_and_heading(context)
            k = self.segment(context)
            _, error = self._track(k, north, east)
            lookahead = self.params.lookahead
            shifted = error + self.params.integral_gain * self._integral(context)
            heading = self._segment_frames[k][2] - arctan(shifted / lookahead)
            return psi + _wrap(heading - psi), error, shifted

        # ---- Drake callbacks ------------------------------------------------------
        def _calc_reference(self, context, output: BasicVector_[T]):
            depth, _, speed = self._reference_input.Eval(context).tolist()
            heading, _, _ = self._los(context)
            output.SetFromVector([depth, heading, speed])

        def _calc_cross_track(self, context, output: BasicVector_[T]):
            output.SetFromVector([self._los(context)[1]])

        def _calc_segment(self, context, output: BasicVector_[T]):
            output.SetFromVector([float(self.segment(context))])

        def DoCalcTimeDerivatives(self, context, derivatives):
            if not self.has_integral:
                return
            _, error, shifted = self._los(context)
            lookahead = self.params.lookahead
            rate = lookahead * error / (lookahead**2 + shifted**2)
            derivatives.get_mutable_vector().SetFromVector([rate])

    return Impl


LosGuidance = LosGuidance_[None]
"""The float instantiation."""
