"""The cable's equations of motion with its ends tied: ``M a = f(q, v) + lambda``.

Drake-free: this is what both modes of :class:`tow_drake.cable.system.AncfCable` solve, the
continuous one at every derivative evaluation and the discrete one (through
:class:`tow_drake.cable.stepper.ImplicitStepper`) at every step. The element physics (mass
matrix, elastic, damping, weight, buoyancy and drag forces, their tangents) is
:class:`tow_drake.cable.model.AncfCableModel`; this module adds the ends.

Symbols (inside the quoted formulas only)
-----------------------------------------
==========  ==========================================================================
q, v, a     generalized coordinates, velocities, accelerations, shape (6 (n + 1),);
            node i holds [r_i (3), r_i' (3)] at q[6 i : 6 i + 6], node 0 at end A
M           consistent mass matrix (banded; with the normal added mass it depends on the
            tangents, M(q)), plus any lumped end body
f(q, v)     generalized force: elastic, internal damping, wet weight, drag
c           indices of prescribed coordinates (positions of the pinned ends)
lambda_c    constraint reaction on the cable at a pinned end, ``(M a - f)_c`` (N)
m_b         translational mass of a lumped end body, its added mass included (kg)
F_b         wet weight + drag + applied force on a lumped end body (N)
n           number of elements; N = 6 (n + 1) coordinates
==========  ==========================================================================

Ends and ties
-------------
Each end is one of:

``"pinned"`` (default)
    A kinematic constraint: the end node's position and velocity are those at the
    ``end_x_kinematics`` input (the gradient stays free: a pin, not a clamp). The force
    on the attached body is the constraint reaction, ``-lambda_c = f_c - (M a)_c``, read
    from the equations of motion at the tied coordinates (not from the strain of the end
    element). The prescribed end's acceleration is taken as zero in that reaction (the
    input carries no acceleration): the omitted term is the cable's consistent end mass
    ``(M_cc) a_end`` (about rho A l_e / 3 times the body's acceleration, 5.7 kg for 10 m
    elements), negligible beside the tension for towing.
``"free"``
    No tie: a streamer's tail. Its force output is zero.
``TowedBodyParams``
    A lumped end body (clump weight, depressor, or the translational proxy of a vehicle)
    solved *inside* the cable's equations: its mass and added mass are added to the end
    node, its wet weight and quadratic drag (on the velocity relative to the current at
    the end node's depth, :meth:`TiedCable.end_current`) to the end node's force, and the
    optional ``end_x_applied_force`` input (other forces on the body, N, world) too. The
    force output is the cable's force on that body, ``m_b a - F_b``. With a current
    profile the body's drag depends on its depth, and K carries that derivative.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from tow_drake.cable.banded import (
    BandedFactor,
    BandedRows,
    ConstrainedRows,
    SymmetricToGeneral,
    banded_multiply,
)
from tow_drake.cable.ends import (
    COORDINATES_PER_NODE,
    END_BODY,
    END_FREE,
    END_PINNED,
    LOWER_BANDWIDTH,
    fixed_coordinate_mask,
    node_position_indices,
)
from tow_drake.cable.kernels import profile_at
from tow_drake.cable.model import AncfCableModel
from tow_drake.params import TowedBodyParams

__all__ = ["CableDivergenceError", "Dynamics", "TiedCable", "TowPointMobility"]


class CableDivergenceError(RuntimeError):
    """The cable's state diverged (non-finite, over-stretched or runaway); says when and where."""


@dataclass(frozen=True)
class TowPointMobility:
    """A vehicle's tow point as the cable's step sees it: ``a_T = a_free + W F``.

    The tow point's acceleration is linear in the force F (world, N) the cable applies
    there, for the vehicle's state at the start of the step: W (m/(s^2 N)) is the 3x3
    inverse effective mass ``R J M^-1 J^T R^T`` and a_free (m/s^2) the acceleration with
    no cable force. In the step the end node carries the effective mass ``W^-1`` and the
    force ``W^-1 a_free``: a lumped body whose equation is the vehicle's, seen at its tow
    point.

    Attributes
    ----------
    mass : ndarray, shape (3, 3)
        Effective mass W^-1 at the tow point (kg), symmetric positive definite.
    free_acceleration : ndarray, shape (3,)
        a_free, world NED (m/s^2).
    """

    mass: np.ndarray
    free_acceleration: np.ndarray

    @classmethod
    def from_vector(cls, value: np.ndarray, name: str, time: float) -> TowPointMobility:
        """From a vehicle's ``tow_point_mobility`` output: W (9, row-major), a_free (3).

        Raises
        ------
        ValueError
            If the values are not finite or W is not symmetric positive definite (the
            port ``name`` and the time ``time`` (s) are named).
        """
        value = np.asarray(value, dtype=float)
        if value.shape != (12,) or not np.isfinite(value.sum()):
            raise ValueError(
                f"AncfCable input '{name}' must be 12 finite values (W row-major [m/(s^2 N)], "
                f"free acceleration [m/s^2]), got {value} at t = {time:.6g} s"
            )
        # symmetrised W as Python floats; Sylvester's criterion (leading minors positive)
        # and the adjugate inverse: exact for 3x3, a tenth of a general factorisation's cost
        w00, w01, w02, w10, w11, w12, w20, w21, w22 = value[:9].tolist()
        a, b, c = w00, 0.5 * (w01 + w10), 0.5 * (w02 + w20)
        d, e, f = w11, 0.5 * (w12 + w21), w22
        c00, c01, c02 = d * f - e * e, c * e - b * f, b * e - c * d
        c11, c12, c22 = a * f - c * c, b * c - a * e, a * d - b * b
        determinant = a * c00 + b * c01 + c * c02
        if not (a > 0.0 and c22 > 0.0 and determinant > 0.0):
            raise ValueError(
                f"AncfCable input '{name}': W must be symmetric positive definite, got "
                f"{value[:9].reshape(3, 3).tolist()} at t = {time:.6g} s"
            )
        mass = np.array([[c00, c01, c02], [c01, c11, c12], [c02, c12, c22]]) / determinant
        return cls(mass=mass, free_acceleration=value[9:].copy())

    def force(self) -> np.ndarray:
        """The force that drives the tow point with no cable, ``W^-1 a_free`` (N)."""
        return self.mass @ self.free_acceleration


PLACEHOLDER_MOBILITY = TowPointMobility(mass=np.eye(3), free_acceleration=np.zeros(3))
"""Stands for a vehicle end until a step gives its mobility."""


def body_mass_matrix(body) -> np.ndarray:
    """A lumped end body's 3x3 mass (kg): isotropic for TowedBodyParams."""
    if isinstance(body, TowPointMobility):
        return body.mass
    return body.total_mass * np.eye(3)


def body_velocity_tangent(body, velocity, current, water) -> np.ndarray:
    """d(force on the body)/d(its velocity), shape (3, 3) (N s/m): zero for a tow point."""
    if isinstance(body, TowPointMobility):
        return np.zeros((3, 3))
    if hasattr(body, "velocity_tangent"):
        return body.velocity_tangent(velocity, current, water)
    relative = np.asarray(velocity) - current
    speed = np.sqrt(relative @ relative)
    return -body.drag_factor(water) * (
        speed * np.eye(3) + (np.outer(relative, relative) / speed if speed > 0.0 else 0.0)
    )


EndBodies = Sequence[TowedBodyParams | TowPointMobility | None] | None
"""One entry per end: a lumped body, a tow point's mobility (a step's), or nothing; None
means the constructor's :attr:`TiedCable.end_bodies`."""

AppliedForces = tuple[np.ndarray | None, np.ndarray | None]
"""A force (N, world NED) applied to each end's body, or None."""


@dataclass
class Dynamics:
    """What one solution of ``M a = f`` at a state yields (cached per context when continuous).

    Attributes
    ----------
    q, v : ndarray, shape (N,)
        The state, pinned ends at their inputs (m, m/s).
    a : ndarray, shape (N,)
        Accelerations, zero on the prescribed coordinates (m/s^2).
    force : ndarray, shape (N,)
        ``f(q, v)`` with the lumped end bodies' loads (N).
    end_forces : ndarray, shape (2, 3)
        Forces of the cable on the attached bodies, world NED (N).
    """

    q: np.ndarray
    v: np.ndarray
    a: np.ndarray
    force: np.ndarray
    end_forces: np.ndarray


class TiedCable:
    """The cable's equations with its two ends pinned, free or tied to lumped bodies.

    Parameters
    ----------
    model : AncfCableModel
        The discretised cable.
    end_a, end_b : "pinned", "free" or TowedBodyParams
        How each end is held (module docstring).
    max_strain : float
        Axial strain above which :meth:`check_state` declares divergence (-).
    max_node_speed : float
        Node speed above which :meth:`check_state` declares divergence (m/s).

    Attributes
    ----------
    end_kinds : list of str
        ``"pinned"``, ``"free"`` or ``"body"`` for end A and end B.
    end_bodies : list of TowedBodyParams or None
    end_position_indices : list of ndarray, shape (3,)
        Indices of each end node's position in q.
    prescribed : ndarray of int
        Coordinates fixed by the pinned ends (sorted).
    free_mask : ndarray of bool, shape (N,)
        True on the coordinates that are not prescribed.
    constant_mass : bool
        Whether M is constant (no normal added mass).
    rest_mass : ndarray, shape (23, N)
        M of the straight cable at rest, with the lumped end bodies (kg); M when constant.
    rest_mass_factor : BandedFactor
        LU of ``rest_mass`` with the prescribed rows and columns replaced by the identity.
    """

    def __init__(
        self,
        model: AncfCableModel,
        end_a: str | TowedBodyParams,
        end_b: str | TowedBodyParams,
        *,
        max_strain: float,
        max_node_speed: float,
    ) -> None:
        self.model = model
        self.water = model.water
        self.num_elements = model.num_elements
        self.num_nodes = model.num_nodes
        self.num_coordinates = size = model.num_coordinates
        self.element_length = model.element_length
        self.max_strain = max_strain
        self.max_node_speed = max_node_speed
        self.constant_mass = (
            model.added_mass_model != "normal" or model.added_mass_per_length == 0.0
        )
        self.end_kinds: list[str] = []
        self.end_bodies: list[TowedBodyParams | None] = []
        for name, end in (("end_a", end_a), ("end_b", end_b)):
            if isinstance(end, (TowedBodyParams, TowPointMobility)):
                self.end_kinds.append(END_BODY)
                self.end_bodies.append(end)
            elif end in (END_PINNED, END_FREE):
                self.end_kinds.append(end)
                self.end_bodies.append(None)
            else:
                raise ValueError(
                    f"{name} must be 'pinned', 'free', a TowedBodyParams or a "
                    f"TowPointMobility, got {end!r}"
                )
        self.end_nodes = (0, self.num_elements)
        self.end_position_indices = [node_position_indices(node) for node in self.end_nodes]
        kernel_kinds = [END_PINNED if kind == END_PINNED else END_FREE for kind in self.end_kinds]
        fixed = fixed_coordinate_mask(self.num_elements, *kernel_kinds)
        self.prescribed = np.flatnonzero(fixed)
        self.free_mask = ~fixed
        self.both_pinned = self.end_kinds == [END_PINNED, END_PINNED]

        self._to_general = SymmetricToGeneral(size)
        self._constraints = ConstrainedRows(size, self.prescribed)
        self._lumped_masses = np.zeros(size)
        self.mobile_ends = [isinstance(body, TowPointMobility) for body in self.end_bodies]
        # where a 3x3 block on an end node's position sits in the banded layout
        offsets = np.arange(3)
        self._block_slots = [
            (
                (LOWER_BANDWIDTH + offsets[:, None] - offsets[None, :]).ravel(),
                np.broadcast_to(indices[None, :], (3, 3)).ravel(),
            )
            for indices in (node_position_indices(node) for node in (0, self.num_elements))
        ]
        for end in range(2):
            body = self.end_bodies[end]
            if isinstance(body, TowedBodyParams):
                self._lumped_masses[self.end_position_indices[end]] = body.total_mass
        self._mass_factor_work = BandedFactor(LOWER_BANDWIDTH, LOWER_BANDWIDTH)  # scratch
        # Rows of M a needed for the reactions: the end nodes' positions.
        self._end_rows = BandedRows(size, np.concatenate(self.end_position_indices))

        straight = model.straight_configuration(np.zeros(3), np.array([model.length, 0.0, 0.0]))
        self.rest_mass = self.mass_general(straight)
        self.rest_mass_factor = self.constrained_mass_factor(
            self.rest_mass, BandedFactor(LOWER_BANDWIDTH, LOWER_BANDWIDTH)
        )

    # ------------------------------------------------------------------ mass
    def _bodies(self, bodies: EndBodies) -> Sequence:
        return self.end_bodies if bodies is None else bodies

    def _add_mobile_masses(self, mass: np.ndarray, bodies: Sequence) -> np.ndarray:
        """Add the tow points' 3x3 effective masses to the end nodes' blocks (in place)."""
        for end in range(2):
            if self.mobile_ends[end]:
                rows, cols = self._block_slots[end]
                mass[rows, cols] += bodies[end].mass.ravel()
        return mass

    def mass_general(self, q: np.ndarray | None, bodies: EndBodies = None) -> np.ndarray:
        """Mass matrix M(q) with lumped end bodies, (23, N) solve_banded layout (kg).

        ``bodies`` (one per end, default the constructor's) gives the tow points' masses
        of a step.
        """
        mass = self._to_general(self.model.mass_matrix_banded(q))
        mass[LOWER_BANDWIDTH] += self._lumped_masses
        return self._add_mobile_masses(mass, self._bodies(bodies))

    def mass_at(self, q: np.ndarray, bodies: EndBodies = None) -> np.ndarray:
        """M for the state ``q``: :attr:`rest_mass` (with the tow points' masses) when
        constant, else M(q) (kg)."""
        if not self.constant_mass:
            return self.mass_general(q, bodies)
        if not any(self.mobile_ends):
            return self.rest_mass
        return self._add_mobile_masses(self.rest_mass.copy(), self._bodies(bodies))

    def constrained_mass_factor(
        self, mass: np.ndarray, factor: BandedFactor | None = None
    ) -> BandedFactor:
        """LU of M with prescribed rows and columns replaced by the identity.

        Into ``factor`` (default: a work factor reused across calls).
        """
        factor = self._mass_factor_work if factor is None else factor
        factor.factor(self._constraints.apply(mass.copy()))
        return factor

    def accelerations(self, q: np.ndarray, force: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Solve ``M a = f`` on the free coordinates (a = 0 on the prescribed).

        Returns a and ``M a`` on the end nodes' position rows (zero elsewhere: only the
        reactions use it).
        """
        rhs = force.copy()
        rhs[~self.free_mask] = 0.0
        if self.constant_mass:
            mass, factor = self.rest_mass, self.rest_mass_factor
        else:
            mass = self.mass_general(q)
            factor = self.constrained_mass_factor(mass)
        a = factor.solve(rhs)
        inertia = np.zeros(self.num_coordinates)
        inertia[self._end_rows.rows] = self._end_rows.multiply(mass, a)
        return a, inertia

    # ------------------------------------------------------------------ forces
    def end_current(
        self, end: int, q: np.ndarray | None, current: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray]:
        """The current at end ``end``'s node and its derivative in the node's depth.

        Parameters
        ----------
        end : int
            0 (end A) or 1 (end B).
        q : ndarray, shape (N,) or None
            Coordinates (m); None, or a model without a current profile, gives the
            uniform ``current``.
        current : ndarray, shape (3,)
            The uniform current (m/s), to which the profile is added.

        Returns
        -------
        value : ndarray, shape (3,)
            ``current + p(z)`` at the node's depth z (m/s).
        slope : ndarray, shape (3,)
            ``dp/dz`` there (1/s); zero without a profile.
        """
        profile = self.model.current_profile
        if q is None or profile.shape[0] == 0:
            return current, np.zeros(3)
        depth = float(q[self.end_position_indices[end][2]])
        north, east, rate_north, rate_east = profile_at(profile, depth)
        value = np.asarray(current, dtype=float) + np.array([north, east, 0.0])
        return value, np.array([rate_north, rate_east, 0.0])

    def body_force(
        self,
        end: int,
        v: np.ndarray,
        current: np.ndarray,
        applied: np.ndarray | None,
        bodies: EndBodies = None,
        q: np.ndarray | None = None,
    ) -> np.ndarray:
        """Wet weight + drag (+ applied force) on a lumped end body, or the force that
        drives a tow point, ``W^-1 a_free`` (N).

        The drag is on the velocity relative to the current at the body's depth when
        ``q`` is given (:meth:`end_current`), else relative to ``current``.
        """
        body = self._bodies(bodies)[end]
        if isinstance(body, TowPointMobility):
            force = body.force()
        else:
            velocity = v[self.end_position_indices[end]]
            local, _ = self.end_current(end, q, current)
            force = body.hydrostatic_and_drag_force(velocity, local, self.water)
        if applied is not None:
            force = force + applied
        return force

    def total_force(
        self,
        q: np.ndarray,
        v: np.ndarray,
        current: np.ndarray,
        applied: AppliedForces = (None, None),
        bodies: EndBodies = None,
    ) -> np.ndarray:
        """Generalized force f(q, v) with lumped end-body loads, shape (N,) (N)."""
        force = self.model.generalized_force(q, v, current)
        for end in range(2):
            if self.end_kinds[end] == END_BODY:
                force[self.end_position_indices[end]] += self.body_force(
                    end, v, current, applied[end], bodies, q
                )
        return force

    def total_tangents(
        self, q: np.ndarray, v: np.ndarray, current: np.ndarray, bodies: EndBodies = None
    ) -> tuple[np.ndarray, np.ndarray]:
        """``K = -df/dq`` and ``C = -df/dv`` with the end bodies' drag, (23, N) banded.

        With a current profile a lumped body's drag depends on its depth through the
        current: ``-dF_b/dz = (dF_b/dv) du/dz`` enters K's column of the end's z.
        """
        stiffness, damping = self.model.tangents(q, v, current)
        bodies = self._bodies(bodies)
        lumped = zip(bodies, self.mobile_ends, strict=True)
        if any(body is not None and not mobile for body, mobile in lumped):
            damping = np.array(damping, copy=True)
        for end in range(2):
            body = bodies[end]
            if body is None or self.mobile_ends[end]:
                continue
            indices = self.end_position_indices[end]
            local, slope = self.end_current(end, q, current)
            tangent = body_velocity_tangent(body, v[indices], local, self.water)
            block = -tangent
            for row in range(3):
                for col in range(3):
                    damping[LOWER_BANDWIDTH + row - col, indices[col]] += block[row, col]
            if slope.any():
                stiffness = np.array(stiffness, copy=True)
                shear = tangent @ slope  # -dF_b/dz
                for row in range(3):
                    stiffness[LOWER_BANDWIDTH + row - 2, indices[2]] += shear[row]
        return stiffness, damping

    def end_forces_from_balance(
        self,
        inertia: np.ndarray,
        force: np.ndarray,
        acceleration: np.ndarray,
        v: np.ndarray,
        current: np.ndarray,
        applied: AppliedForces,
        bodies: EndBodies = None,
        q: np.ndarray | None = None,
    ) -> np.ndarray:
        """Forces on the attached bodies, shape (2, 3) (N), from ``M a``, ``f`` and ``a``.

        ``q`` places a lumped body in the current profile (:meth:`body_force`).
        """
        end_forces = np.zeros((2, 3))
        bodies = self._bodies(bodies)
        for end in range(2):
            indices = self.end_position_indices[end]
            if self.end_kinds[end] == END_PINNED:
                end_forces[end] = force[indices] - inertia[indices]
            elif self.end_kinds[end] == END_BODY:
                # The body's own balance: m_b a_end = F_b + (force of the cable on it).
                end_forces[end] = body_mass_matrix(bodies[end]) @ acceleration[
                    indices
                ] - self.body_force(end, v, current, applied[end], bodies, q)
        return end_forces

    def dynamics(
        self,
        q: np.ndarray,
        v: np.ndarray,
        current: np.ndarray,
        applied: AppliedForces,
        time: float,
    ) -> Dynamics:
        """Solve ``M a = f`` at (q, v) (pinned ends already imposed); the end reactions.

        Raises
        ------
        CableDivergenceError
            If the accelerations are not finite (``time`` (s) names when).
        """
        force = self.total_force(q, v, current, applied)
        a, inertia = self.accelerations(q, force)
        if not np.isfinite(a.sum()):  # NaN or inf anywhere
            self.raise_divergence(time, q, v, a)
        end_forces = self.end_forces_from_balance(inertia, force, a, v, current, applied, q=q)
        return Dynamics(q=q, v=v, a=a, force=force, end_forces=end_forces)

    # ------------------------------------------------------------------ energy
    def mechanical_energy(self, q: np.ndarray, v: np.ndarray) -> dict[str, float]:
        """Kinetic, gravitational (wet weight) and elastic energy at (q, v) (J)."""
        mass = self.mass_at(q)
        kinetic = 0.5 * float(v @ banded_multiply(mass, v))
        cable_gravity = -float(self.model.gravity_force @ q)
        elastic = float(self.model.potential_energy(q)) - cable_gravity
        gravity = cable_gravity
        for end in range(2):
            body = self.end_bodies[end]
            if isinstance(body, TowedBodyParams):
                gravity -= body.wet_weight(self.water) * q[self.end_position_indices[end][2]]
        return {
            "kinetic": kinetic,
            "gravity": gravity,
            "elastic": elastic,
            "total": kinetic + gravity + elastic,
        }

    # ------------------------------------------------------------------ checks
    def check_state(self, time: float, q: np.ndarray, v: np.ndarray) -> None:
        """Raise :class:`CableDivergenceError` if the state is non-finite or runaway."""
        nodes_q = q.reshape(self.num_nodes, COORDINATES_PER_NODE)
        nodes_v = v.reshape(self.num_nodes, COORDINATES_PER_NODE)
        chord = nodes_q[1:, :3] - nodes_q[:-1, :3]
        chord_squared = np.einsum("ij,ij->i", chord, chord)
        speed_squared = np.einsum("ij,ij->i", nodes_v[:, :3], nodes_v[:, :3])
        stretch_limit = ((1.0 + self.max_strain) * self.element_length) ** 2
        # NaN fails every comparison: test the negations so that it is caught here.
        if (
            chord_squared.max() <= stretch_limit
            and speed_squared.max() <= self.max_node_speed**2
            and np.isfinite(q.sum() + v.sum())
        ):
            return
        if not np.isfinite(q.sum() + v.sum()):
            self.raise_divergence(time, q, v, None)
        worst = int(np.argmax(chord_squared))
        if chord_squared[worst] > stretch_limit:
            stretch = np.sqrt(chord_squared[worst]) / self.element_length - 1.0
            raise CableDivergenceError(
                f"AncfCable diverged at t = {time:.6g} s: element {worst} (nodes {worst}-"
                f"{worst + 1}, arc length {worst * self.element_length:.4g}-"
                f"{(worst + 1) * self.element_length:.4g} m) is stretched by "
                f"{stretch:.3g}, above max_strain {self.max_strain:g}"
            )
        fastest = int(np.argmax(speed_squared))
        raise CableDivergenceError(
            f"AncfCable diverged at t = {time:.6g} s: node {fastest} (arc length "
            f"{fastest * self.element_length:.4g} m) moves at "
            f"{np.sqrt(speed_squared[fastest]):.4g} m/s, above max_node_speed "
            f"{self.max_node_speed:g} m/s"
        )

    def raise_divergence(self, time, q, v, a) -> None:
        """Raise :class:`CableDivergenceError` at the first non-finite value, if any."""
        for name, values in (("position", q), ("velocity", v), ("acceleration", a)):
            if values is None:
                continue
            bad = np.flatnonzero(~np.isfinite(values))
            if bad.size:
                node = int(bad[0]) // COORDINATES_PER_NODE
                raise CableDivergenceError(
                    f"AncfCable diverged at t = {time:.6g} s: non-finite {name} at node "
                    f"{node} (arc length {node * self.element_length:.4g} m)"
                )
