"""The continuous mode of the ANCF tow cable (``time_step == 0``): state ``[q, v]``.

:class:`ContinuousAncfCable` is what ``AncfCable(..., time_step=0.0)`` builds. Its
continuous state ``[q, v]`` (second order) is advanced by Drake's integrators; at each
derivative evaluation ``M a = f`` is solved on the free coordinates by a banded LU factor
(once if M is constant, at every call for M(q)), cached per context together with the end
reactions, which the force outputs report (direct feedthrough of the kinematics inputs).
The state is checked for divergence after every accepted step (a per-step publish event).

Measured agreement with the discrete mode (tests/test_cable_dynamics.py): node positions
within 2 mm after a 2 s towing transient (discrete 5 and 20 ms against RK3 at 1e-5),
end-force means over 2-4 s of that transient within 1 %, identical statics. The
pendulum's energy (case 4, 8 s) stays within the 0.02 % of m g L / 2 bar (RK3 at 1e-3,
tested with 10 elements).

Linearisation: :meth:`ContinuousAncfCable.linearize`, a first-order Taylor model from the
analytic tangents (Drake's ``Linearize`` needs AutoDiffXd, which the compiled kernel has
not), and :meth:`ContinuousAncfCable.linearize_end_forces`, the same with the output
matrices of the end forces (used by :mod:`tow_drake.linearization` for whole Diagrams).
"""

from __future__ import annotations

import numpy as np
from pydrake.common.value import Value
from pydrake.systems.framework import BasicVector, EventStatus, ValueProducer

from tow_drake.cable.banded import banded_to_dense
from tow_drake.cable.ends import END_BODY, END_PINNED, LOWER_BANDWIDTH
from tow_drake.cable.system import AncfCable, ModeOptions
from tow_drake.cable.tied import body_mass_matrix, body_velocity_tangent

__all__ = ["ContinuousAncfCable"]


class ContinuousAncfCable(AncfCable):
    """The cable with continuous state ``[q, v]``; see :class:`AncfCable` for the interface.

    Built by ``AncfCable(..., time_step=0.0)`` (the parameters are those of
    :class:`AncfCable`; ``spectral_radius`` and ``newton_tolerance`` do not apply, and a
    ``"vehicle"`` end is pinned to its tow point: in continuous time the pinned tie is
    exact, the end force being the instantaneous reaction).
    """

    def _declare_mode_state(self, straight: np.ndarray, options: ModeOptions) -> set:
        if self.time_step != 0.0:
            raise ValueError(
                f"ContinuousAncfCable needs time_step = 0, got {self.time_step} s "
                "(build AncfCable for a discrete cable)"
            )
        n = self.num_coordinates
        self.DeclareContinuousState(BasicVector(np.concatenate([straight, np.zeros(n)])), n, n, 0)
        self._dynamics_cache = self.DeclareCacheEntry(
            description="cable dynamics",
            value_producer=ValueProducer(
                allocate=Value[object]().Clone, calc=self._calc_dynamics_cache
            ),
            prerequisites_of_calc={self.all_sources_ticket()},
        )
        self.DeclarePerStepPublishEvent(self._check_continuous_state)
        return {self._dynamics_cache.ticket()}

    # ------------------------------------------------------------------ state and outputs
    def _state_q_v(self, context) -> tuple[np.ndarray, np.ndarray]:
        n = self.num_coordinates
        state = context.get_continuous_state_vector().CopyToVector()
        return state[:n].copy(), state[n : 2 * n].copy()

    def _output_q_v(self, context) -> tuple[np.ndarray, np.ndarray]:
        dynamics = self._dynamics_cache.Eval(context)
        return dynamics.q, dynamics.v

    def _output_end_force(self, context, end: int) -> np.ndarray:
        return self._dynamics_cache.Eval(context).end_forces[end]

    def _write_state(self, context, q: np.ndarray, v: np.ndarray) -> None:
        context.SetContinuousState(np.concatenate([q, v]))

    # ------------------------------------------------------------------ dynamics
    def _calc_dynamics_cache(self, context, abstract_value) -> None:
        abstract_value.set_value(self._instantaneous_dynamics(context))

    def DoCalcTimeDerivatives(self, context, derivatives) -> None:
        dynamics = self._dynamics_cache.Eval(context)
        velocity = np.where(self._ties.free_mask, dynamics.v, 0.0)
        derivatives.get_mutable_vector().SetFromVector(np.concatenate([velocity, dynamics.a]))

    def _check_continuous_state(self, context) -> EventStatus:
        q, v = self._state_q_v(context)
        self._impose_pinned_ends(context, q, v)
        self._ties.check_state(context.get_time(), q, v)
        return EventStatus.Succeeded()

    # ------------------------------------------------------------------ linearisation
    def linearize(self, context) -> tuple[np.ndarray, np.ndarray]:
        """First-order Taylor model of the continuous mode from the analytic tangents.

        ``d(dx)/dt = A dx + B du`` about the state and inputs in ``context``, with the state
        ``x = [q, v]`` of the continuous mode (its prescribed coordinates, overridden by the
        inputs, have zero rows and columns) and ``u = [end_a_kinematics (6),
        end_b_kinematics (6)]`` (columns of an end that is not pinned are zero):

            A = [[0, P], [-M_ff^-1 K_f, -M_ff^-1 D_f]],  B = [[0], [-M_ff^-1 [K_fc, D_fc]]],

        with ``P`` the projector on the free coordinates and ``K = -df/dq``, ``D = -df/dv``
        (elastic, internal damping, drag, lumped end bodies). The derivative of the
        configuration-dependent added mass times the acceleration is dropped: exact at a
        static state (a = 0), which is where one linearises.

        Drake's ``Linearize`` / ``FirstOrderTaylorApproximation`` do not apply to this
        system: they need an AutoDiffXd instantiation, and the kernel's compiled (numba)
        force path is float only. Use this method (or finite differences of
        ``EvalTimeDerivatives``) instead; for a whole Diagram, splice these blocks in.

        Parameters
        ----------
        context : Context
            This system's context (continuous mode; pinned ends' inputs fixed or connected).

        Returns
        -------
        A : ndarray, shape (2 N, 2 N)
            (1/s, 1/s^2 on the velocity rows' position columns).
        B : ndarray, shape (2 N, 12)
        """
        a_matrix, b_matrix, _, _ = self._linear_model(context, with_end_forces=False)
        return a_matrix, b_matrix

    def linearize_end_forces(
        self, context
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """:meth:`linearize` with the output matrices of the end forces.

        ``A, B`` are those of :meth:`linearize` (same state ``x = [q, v]`` and inputs
        ``u = [end_a_kinematics (6), end_b_kinematics (6)]``); ``C, D`` give the first-order
        change of ``y = [end_a_force (3), end_b_force (3)]`` (N, world NED, the force the
        cable applies to the attached body), ``dy = C dx + D du``, from the same analytic
        tangents:

        - a pinned end c (the reaction ``f_c - M_cf a_f``, the end's own acceleration taken
          as zero as in the output): ``dy = df_c - M_cf M_ff^-1 df_f`` with
          ``df = -K dq - D dv`` over all coordinates (the pinned ones from the inputs);
          ``D`` is nonzero: the force output feeds through from the kinematics inputs;
        - a lumped end body (``m_b a_end - F_b``): ``m_b da_end - (dF_b / dv_end) dv_end``;
        - a free end: zero rows.

        As in :meth:`linearize`, ``dM/dq a`` is dropped (exact at a static state, a = 0).
        Same parameter ``context`` as :meth:`linearize`.

        Returns
        -------
        A, B : ndarray
            Those of :meth:`linearize`.
        C : ndarray, shape (6, 2 N)
            (N/m on positions, N s/m on velocities).
        D : ndarray, shape (6, 12)
            (N/m on the input positions, N s/m on the input velocities).
        """
        return self._linear_model(context, with_end_forces=True)

    def _linear_model(self, context, *, with_end_forces: bool):
        """(A, B, C, D) from the analytic tangents; C, D None unless ``with_end_forces``."""
        n = self.num_coordinates
        b = LOWER_BANDWIDTH
        q, v = self._state_q_v(context)
        self._impose_pinned_ends(context, q, v)
        current = np.array(self._current(context), dtype=float)
        stiffness_banded, damping_banded = self.total_tangents(q, v, current)
        stiffness = banded_to_dense(stiffness_banded, b, b)
        damping = banded_to_dense(damping_banded, b, b)
        mass = banded_to_dense(self._ties.mass_general(q), b, b)
        free = np.flatnonzero(self._ties.free_mask)
        mass_free = mass[np.ix_(free, free)]
        # df/d(x, u) on every coordinate: x = [q, v] (free columns), u = the pinned ends
        force_jacobian = np.zeros((n, 2 * n + 12))
        force_jacobian[:, free] = -stiffness[:, free]
        force_jacobian[:, n + free] = -damping[:, free]
        for end in range(2):
            if self._ties.end_kinds[end] != END_PINNED:
                continue
            tied = self._end_position_indices[end]
            force_jacobian[:, 2 * n + 6 * end : 2 * n + 6 * end + 3] = -stiffness[:, tied]
            force_jacobian[:, 2 * n + 6 * end + 3 : 2 * n + 6 * end + 6] = -damping[:, tied]
        # da_f/d(x, u) = M_ff^-1 df_f/d(x, u)
        acceleration = np.linalg.solve(mass_free, force_jacobian[free])
        a_matrix = np.zeros((2 * n, 2 * n))
        a_matrix[free, n + free] = 1.0
        rows = n + free
        a_matrix[rows] = acceleration[:, : 2 * n]
        b_matrix = np.zeros((2 * n, 12))
        b_matrix[rows] = acceleration[:, 2 * n :]
        if not with_end_forces:
            return a_matrix, b_matrix, None, None
        outputs = np.zeros((6, 2 * n + 12))
        row_of = np.full(n, -1)
        row_of[free] = np.arange(free.size)
        for end in range(2):
            tied = self._end_position_indices[end]
            kind = self._ties.end_kinds[end]
            if kind == END_PINNED:
                outputs[3 * end : 3 * end + 3] = (
                    force_jacobian[tied] - mass[np.ix_(tied, free)] @ acceleration
                )
            elif kind == END_BODY:
                body = self._ties.end_bodies[end]
                tangent = body_velocity_tangent(body, v[tied], current, self.water)
                outputs[3 * end : 3 * end + 3] = body_mass_matrix(body) @ acceleration[row_of[tied]]
                outputs[3 * end : 3 * end + 3, n + tied] -= tangent
        return a_matrix, b_matrix, outputs[:, : 2 * n], outputs[:, 2 * n :]
