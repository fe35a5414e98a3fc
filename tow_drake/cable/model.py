r"""The discretised ANCF cable: constant matrices, generalized forces, tangents, geometry.

:class:`AncfCableModel` holds what depends only on the cable, the mesh and the water: the
structural mass matrix, the wet-weight force, the damping coefficients and the quadrature
tables, and wraps the compiled element kernels of :mod:`tow_drake.cable.kernels` (whose
docstring states the physics: strain measures, assumed strain, damping, drag and added
mass) with the cable's geometry (node positions, arc lengths, tension, energies).

Mass matrix, by ``added_mass`` (``ADDED_MASS_MODELS``):

    M(q) = M_s + m_a int S^T (I - t t^T) S dx          ("normal", default),
    M    = M_s (mu + m_a) / mu                         ("isotropic"),
    M    = M_s                                         ("none"),

with ``M_s = mu int S^T S dx`` the structural mass (exact 4-point quadrature), ``mu`` the
mass and ``m_a`` the normal added mass per unit length (kg/m), ``S`` the Hermite shape
functions and ``t`` the unit tangent. Matrices are banded (:mod:`tow_drake.cable.banded`):
symmetric ones in the lower form (12, N), general ones in the ``solve_banded`` form
(23, N), N = 6 (n + 1) coordinates.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
import scipy.linalg
from numpy.lib.stride_tricks import as_strided

from tow_drake._validation import require_finite, require_vector
from tow_drake.cable.banded import (
    assemble_general_banded,
    banded_to_dense,
    symmetric_to_general_banded,
)
from tow_drake.cable.ends import COORDINATES_PER_NODE, LOWER_BANDWIDTH, require_count
from tow_drake.cable.kernels import (
    MASS_GAUSS_POINTS,
    added_mass_kernel,
    assumed_strain_operator,
    force_kernel,
    gauss_legendre,
    generic_force_kernel,
    hermite_shapes,
    is_float_vector,
    is_generic,
    tangent_kernel,
)
from tow_drake.params import CableParams, WaterParams

__all__ = ["ADDED_MASS_MODELS", "AncfCableModel"]

ADDED_MASS_MODELS = ("normal", "isotropic", "none")  # see the module docstring


class AncfCableModel:
    """The ANCF cable: constant matrices, generalized forces and their tangents.

    Parameters
    ----------
    params : CableParams
        The cable.
    num_elements : int
        Number of elements n (>= 1).
    water : WaterParams, optional
        Density, gravity, default current and current profile (default sea water,
        still). ``WaterParams.air()`` removes buoyancy, drag and added mass.
    axial_gauss_points : int
        Gauss points per element for the axial strain energy and the distributed loads.
    bending_gauss_points : int
        Gauss points per element for the curvature energy.
    added_mass : {"normal", "isotropic", "none"}
        How the normal added mass enters the mass matrix (module docstring).

    Attributes
    ----------
    num_elements, num_nodes, num_coordinates : int
        n, n + 1 and 6 (n + 1).
    element_length : float
        l = L / n (m).
    axial_stiffness, bending_stiffness : float
        EA (N), EI (N m^2).
    mass_per_length, added_mass_per_length, wet_weight_per_length : float
        mu (kg/m), m_a (kg/m), w (N/m).
    axial_damping, bending_damping : float
        c_a (N s) and c_b (N m^2 s) of the Kelvin-Voigt damping.
    structural_mass_banded : ndarray, shape (12, N)
        Constant structural mass matrix, lower banded form.
    gravity_force : ndarray, shape (N,)
        Generalized force of weight less buoyancy (N).
    current : ndarray, shape (3,)
        The default uniform current, ``water.current`` (m/s).
    current_profile : ndarray, shape (m, 3)
        ``water.current_profile`` as rows [depth (m), north (m/s), east (m/s)]; (0, 3)
        without one.

    Notes
    -----
    The force, the tangents and the added-mass matrix are compiled loops (numba) over
    elements and Gauss points; measured per call with 20 elements (one core, load
    average 3-4 on 2 cores): force 15-23 us, both tangents 70-120 us, M(q) 19 us
    (``analysis/bench_cable_kernel.py``). An instance keeps work arrays and is not
    thread-safe. Returned arrays are fresh unless an ``out`` is passed.

    Current: the drag at each load point uses the current at that point's depth z,
    ``current + p(z)`` with ``p`` the profile (:class:`~tow_drake.params.WaterParams`).
    The ``current`` argument of the force and tangent methods replaces the uniform part
    only (default ``water.current``); the profile is always added to it. So a caller
    passing the relative current ``water.current - U`` (statics of a tow at velocity U)
    keeps the profile, shifted by -U; the continuation of
    :func:`~tow_drake.cable.statics.solve_static` scales the uniform part only (the
    profile acts in full from its first step). To drop the profile, build the model with
    a water without one.
    """

    def __init__(
        self,
        params: CableParams,
        num_elements: int,
        water: WaterParams | None = None,
        *,
        axial_gauss_points: int = 3,
        axial_stabilization: float = 1e-4,
        bending_gauss_points: int = 3,
        load_gauss_points: int = 3,
        added_mass: str = "normal",
    ) -> None:
        if not isinstance(params, CableParams):
            raise ValueError(f"params must be a CableParams, got {type(params).__name__}")
        n = require_count("num_elements", num_elements)
        self.params = params
        self.water = WaterParams() if water is None else water
        if added_mass not in ADDED_MASS_MODELS:
            raise ValueError(f"added_mass must be one of {ADDED_MASS_MODELS}, got {added_mass!r}")
        self.added_mass_model = added_mass
        n_axial = require_count("axial_gauss_points", axial_gauss_points)
        n_bending = require_count("bending_gauss_points", bending_gauss_points)
        n_load = require_count("load_gauss_points", load_gauss_points)
        axial_stabilization = require_finite("axial_stabilization", axial_stabilization, "-")
        if not 0.0 <= axial_stabilization <= 1.0:
            raise ValueError(
                f"axial_stabilization must be in [0, 1] [-], got {axial_stabilization!r}"
            )

        self.num_elements = n
        self.num_nodes = n + 1
        self.num_coordinates = COORDINATES_PER_NODE * (n + 1)
        self.length = params.length
        self.element_length = l = params.length / n
        self.axial_stiffness = params.axial_stiffness
        self.bending_stiffness = params.bending_stiffness_value
        self.mass_per_length = params.mass_per_length
        self.added_mass_per_length = params.added_mass_per_length(self.water)
        self.wet_weight_per_length = params.wet_weight_per_length(self.water)
        rho = self.water.density
        d = params.diameter
        self._normal_drag = 0.5 * rho * d * params.normal_drag_coefficient  # (kg/m^2)
        self._tangential_drag = 0.5 * rho * math.pi * d * params.tangential_drag_coefficient
        self.current = np.array(self.water.current, dtype=float)
        self.current_profile = np.ascontiguousarray(self.water.current_profile_array)

        mu = self.mass_per_length
        omega_axial = math.pi / l * math.sqrt(self.axial_stiffness / mu)
        self.axial_damping = 2.0 * params.axial_damping_ratio * self.axial_stiffness / omega_axial
        if self.bending_stiffness > 0.0:
            omega_bending = (math.pi / l) ** 2 * math.sqrt(self.bending_stiffness / mu)
            self.bending_damping = (
                2.0 * params.bending_damping_ratio * self.bending_stiffness / omega_bending
            )
        else:
            self.bending_damping = 0.0

        # Quadrature sets: axial "a", bending "b", distributed loads "l"; weights include l.
        xi_a, w_a = gauss_legendre(n_axial)
        # N at the axial points = EA (A eps) (+ c_a A eps_dot); see assumed_strain_operator.
        self._strain_operator_T = assumed_strain_operator(xi_a, w_a, axial_stabilization).T.copy()
        self._axial_xi = xi_a
        # Linear least-squares fit of point values, evaluated at xi = 0 and 1: (g, 2).
        basis = np.vander(2.0 * xi_a - 1.0, 2, increasing=True)
        fit = np.linalg.solve((basis.T * w_a) @ basis, basis.T * w_a)  # (2, g)
        self._axial_end_extrapolation = (np.array([[1.0, -1.0], [1.0, 1.0]]) @ fit).T.copy()
        xi_b, w_b = gauss_legendre(n_bending)
        xi_l, w_l = gauss_legendre(n_load)
        _, ds_a, _ = hermite_shapes(xi_a, l)
        _, ds_b, dds_b = hermite_shapes(xi_b, l)
        s_l, ds_l, _ = hermite_shapes(xi_l, l)
        self._num_axial_points = ga = len(xi_a)
        self._num_bending_points = gb = n_bending
        self._num_load_points = gl = n_load
        self._load_xi = xi_l
        self._weights_a = w_a * l  # (ga,)
        self._weights_b = w_b * l  # (gb,)
        self._weights_l = w_l * l  # (gl,)
        # Interpolation of q (energies, tension): rows [r' at a, r' at b, r'' at b, r' at l].
        self._interp_q = np.vstack([ds_a, ds_b, dds_b, ds_l])  # (ga + 2 gb + gl, 4)
        self._slice_load = slice(ga + 2 * gb, ga + 2 * gb + gl)

        # Work arrays.
        self._q_buffer = np.zeros(self.num_coordinates)
        self._q_elements = self._element_view(self._q_buffer)  # (n, 4, 3) view
        self._q_points = np.zeros((n, ga + 2 * gb + gl, 3))
        self._pending_tangent: tuple | None = None  # see _one_tangent

        # Constant matrices.
        xi_m, w_m = gauss_legendre(MASS_GAUSS_POINTS)
        s_m, _, _ = hermite_shapes(xi_m, l)
        mass_scalar = mu * np.einsum("g,gk,gl->kl", w_m * l, s_m, s_m)  # (4, 4)
        eye = np.eye(3)
        mass_element = np.kron(mass_scalar, eye)  # (12, 12) in (k, c) order
        self.structural_mass_banded = self._assemble_symmetric(
            np.broadcast_to(mass_element, (n, 12, 12))
        )
        self._mass_scalar_dense = self._assemble_scalar(mass_scalar)  # (2 (n + 1),) ** 2
        bending_scalar = self.bending_damping * np.einsum(
            "g,gk,gl->kl", self._weights_b, dds_b, dds_b
        )
        self._bending_damping_element = np.kron(bending_scalar, eye)
        self._bending_damping_scalar = self._assemble_scalar(bending_scalar)
        self._bending_damping_banded = self._assemble_general(
            np.broadcast_to(self._bending_damping_element, (n, 12, 12))
        )
        # Exact for the cubic shape functions.
        gravity_element = self.wet_weight_per_length * np.einsum("g,gk->k", w_m * l, s_m)
        gravity = np.zeros((n, 4, 3))
        gravity[:, :, 2] = gravity_element
        self.gravity_force = self._scatter(gravity)
        self._with_drag = self.water.density != 0.0
        self._kernel_tables = (
            np.ascontiguousarray(ds_a),
            self._strain_operator_T,
            self._weights_a,
            np.ascontiguousarray(ds_b),
            np.ascontiguousarray(dds_b),
            self._weights_b,
            np.ascontiguousarray(s_l),
            np.ascontiguousarray(ds_l),
            self._weights_l,
        )
        self._kernel_coefficients = np.array(
            [
                self.axial_stiffness,
                self.axial_damping,
                self.bending_stiffness,
                self._normal_drag,
                self._tangential_drag,
            ]
        )
        if added_mass == "isotropic" or (
            added_mass == "normal" and self.added_mass_per_length == 0
        ):
            iso = self.added_mass_per_length if added_mass == "isotropic" else 0.0
            self._constant_mass_scalar = self._mass_scalar_dense * ((mu + iso) / mu)
        elif added_mass == "none":
            self._constant_mass_scalar = self._mass_scalar_dense.copy()
        else:
            self._constant_mass_scalar = None
        if self._constant_mass_scalar is not None:
            self._constant_mass_scalar_inverse = np.linalg.inv(self._constant_mass_scalar)
        self.structural_mass_cholesky = scipy.linalg.cholesky_banded(
            self.structural_mass_banded, lower=True
        )

    # ------------------------------------------------------------------ layout helpers
    def _element_view(self, buffer: np.ndarray) -> np.ndarray:
        """A (n, 4, 3) view of a coordinate vector: the 12 coordinates of each element."""
        step = buffer.strides[0]
        return as_strided(
            buffer,
            shape=(self.num_elements, 4, 3),
            strides=(6 * step, 3 * step, step),
            writeable=False,
        )

    def _scatter(self, element_vectors: np.ndarray, out: np.ndarray | None = None) -> np.ndarray:
        """Sum element vectors (n, 4, 3) into a global vector (N,)."""
        if out is None:
            out = np.empty(self.num_coordinates)
        nodes = out.reshape(self.num_nodes, 2, 3)
        nodes[:-1] = element_vectors[:, :2]
        nodes[-1] = 0.0
        nodes[1:] += element_vectors[:, 2:]
        return out

    def _assemble_scalar(self, element_scalar: np.ndarray) -> np.ndarray:
        """Assemble a (4, 4) per-element matrix over the scalar (2 (n + 1)) layout."""
        size = 2 * self.num_nodes
        dense = np.zeros((size, size))
        for e in range(self.num_elements):
            dense[2 * e : 2 * e + 4, 2 * e : 2 * e + 4] += element_scalar
        return dense

    def _assemble_general(self, element_matrices: np.ndarray) -> np.ndarray:
        """Assemble (n, 12, 12) element matrices into general banded form (23, N)."""
        return assemble_general_banded(element_matrices, self.num_nodes)

    def _assemble_symmetric(self, element_matrices: np.ndarray) -> np.ndarray:
        """Assemble symmetric element matrices into lower banded form (12, N)."""
        return self._assemble_general(element_matrices)[LOWER_BANDWIDTH:].copy()

    # ------------------------------------------------------------------ forces
    def _load_inputs(self, q: np.ndarray) -> None:
        """Interpolate r' and r'' at all quadrature points (for energies and tension)."""
        np.copyto(self._q_buffer, q)
        np.matmul(self._interp_q, self._q_elements, out=self._q_points)

    def generalized_force(
        self,
        q: np.ndarray,
        v: np.ndarray,
        current: np.ndarray | None = None,
        *,
        out: np.ndarray | None = None,
    ) -> np.ndarray:
        """Total generalized force f(q, v) on the cable, without inertia (N).

        Elastic, internal damping, weight less buoyancy and drag, so that the equations
        of motion of the free coordinates read ``M(q) q'' = f(q, v) + f_ext``.

        Parameters
        ----------
        q, v : ndarray, shape (N,)
            Coordinates (m, -) and their rates (m/s, 1/s). Float arrays use the compiled
            kernel; if any of ``q``, ``v``, ``current`` is an object array (AutoDiffXd),
            the result is an object array computed by the same code uncompiled.
        current : array_like, shape (3,), optional
            Uniform current, world NED (m/s). Default ``water.current``. The profile
            ``current_profile`` is added to it at each point's depth (class docstring).
        out : ndarray, shape (N,), optional
            Where to write the result (float path only).

        Returns
        -------
        ndarray, shape (N,)
        """
        if is_float_vector(q, self.num_coordinates) and is_float_vector(v, self.num_coordinates):
            kernel, generic = force_kernel, False  # the hot path: no conversion
        else:
            generic = is_generic(q, v, current)
            kernel = generic_force_kernel if generic else force_kernel
            scalar = object if generic else float
            q = self._checked(q, "q", scalar)
            v = self._checked(v, "v", scalar)
        if current is None:
            u = self.current
        else:
            generic = generic or is_generic(current)
            kernel = generic_force_kernel if generic else force_kernel
            u = np.asarray(current, dtype=object if generic else float)
        if out is None or generic:
            out = np.empty(self.num_coordinates, dtype=object if generic else float)
        kernel(
            q,
            v,
            u,
            self.current_profile,
            out,
            self.gravity_force,
            self._kernel_tables,
            self._kernel_coefficients,
            True,
            self._with_drag,
        )
        if self.bending_damping:
            out -= self._bending_damping_times(v)
        return out

    def _checked(self, x: np.ndarray, name: str, scalar: type = float) -> np.ndarray:
        x = np.ascontiguousarray(x, dtype=scalar)
        if x.shape != (self.num_coordinates,):
            raise ValueError(
                f"{name} must have shape ({self.num_coordinates},) [6 (n + 1)], got {x.shape}"
            )
        return x

    def elastic_force(self, q: np.ndarray) -> np.ndarray:
        """Generalized elastic force -dU/dq (N), shape (N,)."""
        out = np.empty(self.num_coordinates)
        zeros = np.zeros(self.num_coordinates)
        force_kernel(
            self._checked(q, "q"),
            zeros,
            self.current,
            self.current_profile,
            out,
            zeros,
            self._kernel_tables,
            self._kernel_coefficients,
            False,
            False,
        )
        return out

    def static_force(self, q: np.ndarray, current: np.ndarray | None = None) -> np.ndarray:
        """Generalized force on a still cable (v = 0) in the current (N), shape (N,)."""
        return self.generalized_force(q, np.zeros(self.num_coordinates), current)

    def _bending_damping_times(self, v: np.ndarray) -> np.ndarray:
        return (self._bending_damping_scalar @ np.reshape(v, (-1, 3))).ravel()

    # ------------------------------------------------------------------ tangents
    def stiffness_banded(
        self, q: np.ndarray, v: np.ndarray | None = None, current: np.ndarray | None = None
    ) -> np.ndarray:
        """Tangent stiffness K = -df/dq in general banded form (23, N) (N/m).

        Includes the elastic, internal-damping and drag terms (the drag depends on q
        through the tangent direction and the stretch). ``v`` defaults to rest.
        Both tangents come from one pass: a following :meth:`damping_banded` call with
        the same arguments returns the damping of that pass without recomputing.
        """
        return self._one_tangent(0, q, v, current)

    def damping_banded(
        self, q: np.ndarray, v: np.ndarray | None = None, current: np.ndarray | None = None
    ) -> np.ndarray:
        """Tangent damping D = -df/dv in general banded form (23, N) (N s/m).

        Drag and internal damping. See :meth:`stiffness_banded` on reuse.
        """
        return self._one_tangent(1, q, v, current)

    def _one_tangent(
        self, which: int, q: np.ndarray, v: np.ndarray | None, current: np.ndarray | None
    ) -> np.ndarray:
        """One of (K, D); keeps the other for one matching call."""
        q = self._checked(q, "q")
        v = np.zeros(self.num_coordinates) if v is None else self._checked(v, "v")
        u = self.current if current is None else np.asarray(current, dtype=float)
        pending = self._pending_tangent
        self._pending_tangent = None
        if (
            pending is not None
            and pending[0] == which
            and np.array_equal(pending[1], q)
            and np.array_equal(pending[2], v)
            and np.array_equal(pending[3], u)
        ):
            return pending[4]
        both = self.tangents(q, v, u)
        self._pending_tangent = (1 - which, q.copy(), v.copy(), u.copy(), both[1 - which])
        return both[which]

    def tangents(
        self,
        q: np.ndarray,
        v: np.ndarray | None = None,
        current: np.ndarray | None = None,
        out: tuple[np.ndarray, np.ndarray] | None = None,
    ) -> tuple[np.ndarray, np.ndarray]:
        """Both tangents ``(K, D)`` = (-df/dq, -df/dv), general banded form (23, N) each.

        Parameters
        ----------
        q, v : ndarray, shape (N,)
            Coordinates and rates; ``v`` defaults to rest.
        current : array_like, shape (3,), optional
            Uniform current (m/s), default ``water.current``; the profile is added to it
            and its depth derivative enters K (class docstring).
        out : tuple of two ndarrays, shape (23, N), optional
            Where to write K and D (overwritten).
        """
        q = self._checked(q, "q")
        v = np.zeros(self.num_coordinates) if v is None else self._checked(v, "v")
        u = self.current if current is None else np.asarray(current, dtype=float)
        shape = (2 * LOWER_BANDWIDTH + 1, self.num_coordinates)
        stiffness, damping = (np.empty(shape), np.empty(shape)) if out is None else out
        tangent_kernel(
            q,
            v,
            u,
            self.current_profile,
            stiffness,
            damping,
            self._kernel_tables,
            self._kernel_coefficients,
            self._with_drag,
        )
        if self.bending_damping:
            damping += self._bending_damping_banded
        return stiffness, damping

    # ------------------------------------------------------------------ mass
    def mass_matrix_banded(self, q: np.ndarray | None = None) -> np.ndarray:
        """Mass matrix M(q) incl. added mass, lower banded form (12, N) (kg).

        With ``added_mass="normal"`` it depends on the tangent and needs ``q``.
        """
        if self.added_mass_model == "none" or self.added_mass_per_length == 0.0:
            return self.structural_mass_banded.copy()
        if self.added_mass_model == "isotropic":
            return self.structural_mass_banded * (
                (self.mass_per_length + self.added_mass_per_length) / self.mass_per_length
            )
        if q is None:
            raise ValueError("mass_matrix_banded needs q with added_mass='normal'")
        out = np.empty_like(self.structural_mass_banded)
        added_mass_kernel(
            self._checked(q, "q"),
            out,
            self.structural_mass_banded,
            self._kernel_tables[6],
            self._kernel_tables[7],
            self._weights_l,
            self.added_mass_per_length,
        )
        return out

    def mass_matrix_general_banded(self, q: np.ndarray | None = None) -> np.ndarray:
        """Mass matrix M(q) in the general banded form (23, N) of ``solve_banded`` (kg)."""
        return symmetric_to_general_banded(self.mass_matrix_banded(q))

    def accelerations(self, q: np.ndarray, force: np.ndarray) -> np.ndarray:
        """Accelerations q'' = M(q)^-1 f of an unconstrained cable (m/s^2, 1/s^2).

        Parameters
        ----------
        q : ndarray, shape (N,)
            Coordinates (m, -): M depends on them with normal-only added mass.
        force : ndarray, shape (N,)
            Generalized force f (N): :meth:`generalized_force` plus any external one, for
            example from :meth:`point_force_vector`.

        Returns
        -------
        ndarray, shape (N,)
        """
        force = np.asarray(force, dtype=float)
        if self._constant_mass_scalar is not None:
            return (self._constant_mass_scalar_inverse @ force.reshape(-1, 3)).ravel()
        factor = scipy.linalg.cholesky_banded(self.mass_matrix_banded(q), lower=True)
        return scipy.linalg.cho_solve_banded((factor, True), force)

    # ------------------------------------------------------------------ helpers
    def node_positions(self, q: np.ndarray) -> np.ndarray:
        """Node positions, shape (n + 1, 3), world NED (m)."""
        return np.asarray(q, dtype=float).reshape(self.num_nodes, 2, 3)[:, 0].copy()

    def node_gradients(self, q: np.ndarray) -> np.ndarray:
        """Node gradients r' = dr/dx, shape (n + 1, 3) (-)."""
        return np.asarray(q, dtype=float).reshape(self.num_nodes, 2, 3)[:, 1].copy()

    def node_arc_lengths(self) -> np.ndarray:
        """Unstretched arc length of each node from end A, shape (n + 1,) (m)."""
        return np.linspace(0.0, self.length, self.num_nodes)

    def positions_at(self, q: np.ndarray, arc_lengths: Sequence[float]) -> np.ndarray:
        """Positions at unstretched arc lengths ``arc_lengths`` (m), shape (k, 3) (m)."""
        element, xi = self._locate(arc_lengths)
        s, _, _ = hermite_shapes(xi, self.element_length)
        elements = self._element_view(np.ascontiguousarray(q, dtype=float))
        return np.einsum("kj,kjc->kc", s, elements[element])

    def _locate(self, arc_lengths: Sequence[float]) -> tuple[np.ndarray, np.ndarray]:
        s = np.atleast_1d(np.asarray(arc_lengths, dtype=float))
        if not np.all(np.isfinite(s)) or np.any(s < 0.0) or np.any(s > self.length * (1 + 1e-12)):
            raise ValueError(
                f"arc_length must be in [0, {self.length}] m, got {np.asarray(arc_lengths)!r}"
            )
        element = np.minimum((s / self.element_length).astype(int), self.num_elements - 1)
        xi = s / self.element_length - element
        return element, xi

    def _assumed_strain(self, q: np.ndarray) -> np.ndarray:
        """Assumed axial strain A eps at the axial Gauss points, shape (n, g) (-)."""
        self._load_inputs(self._checked(q, "q"))
        a = self._q_points[:, : self._num_axial_points]
        return (np.linalg.norm(a, axis=-1) - 1.0) @ self._strain_operator_T

    def tension_at_gauss_points(self, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Axial tension EA (A eps) at the axial Gauss points (elastic part).

        This is the axial force that enters the equilibrium. The raw strain
        ``|r'| - 1`` at a point is not: in a curved element it carries the parasitic
        component the assumed strain removes (3e-4 against a true 2e-5 to 4e-5 in the
        catenary of case 2), and so do the nodal gradients' lengths.

        Returns
        -------
        arc_length : ndarray, shape (n * g,)
            Unstretched arc length from end A (m).
        tension : ndarray, shape (n * g,)
            Tension (N).
        """
        tension = self.axial_stiffness * self._assumed_strain(q)
        arc = (np.arange(self.num_elements)[:, None] + self._axial_xi[None, :]) * (
            self.element_length
        )
        return arc.ravel(), tension.ravel()

    def tension(self, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Axial tension along the cable: same as :meth:`tension_at_gauss_points`."""
        return self.tension_at_gauss_points(q)

    def tension_at_nodes(self, q: np.ndarray) -> np.ndarray:
        """Axial tension at the nodes, shape (n + 1,) (N); pair with :meth:`node_arc_lengths`.

        Each element's assumed (linear) strain extrapolated to its ends, averaged at the
        interior nodes. The force on an attached body is best read from the reaction
        (the generalized force at the end's coordinates), not from this.
        """
        strain = self._assumed_strain(q)  # (n, g)
        ends = strain @ self._axial_end_extrapolation  # (n, 2): at xi = 0 and 1
        tension = np.empty(self.num_nodes)
        tension[0] = ends[0, 0]
        tension[-1] = ends[-1, 1]
        tension[1:-1] = 0.5 * (ends[:-1, 1] + ends[1:, 0])
        return self.axial_stiffness * tension

    def straight_configuration(self, start: Sequence[float], end: Sequence[float]) -> np.ndarray:
        """Coordinates of the cable straight from ``start`` (node 0) to ``end`` (node n).

        Nodes evenly spaced; gradients equal to the unit tangent times the stretch
        ``|end - start| / L``.

        Parameters
        ----------
        start, end : array_like, shape (3,)
            World NED positions (m); must differ.

        Returns
        -------
        ndarray, shape (N,)
        """
        p0 = require_vector("start", start, 3, "m")
        p1 = require_vector("end", end, 3, "m")
        chord = p1 - p0
        if float(np.linalg.norm(chord)) == 0.0:
            raise ValueError(f"start and end must differ [m], both are {p0.tolist()}")
        fractions = np.linspace(0.0, 1.0, self.num_nodes)
        q = np.empty((self.num_nodes, 2, 3))
        q[:, 0] = p0 + fractions[:, None] * chord
        q[:, 1] = chord / self.length
        return q.ravel()

    def point_force_vector(self, arc_length: float, force: Sequence[float]) -> np.ndarray:
        """Generalized force of a point force at unstretched arc length ``arc_length``.

        Parameters
        ----------
        arc_length : float
            From end A, in [0, L] (m).
        force : array_like, shape (3,)
            World NED force (N).

        Returns
        -------
        ndarray, shape (N,)
            S(x)^T F (N); at a node only that node's position coordinates are loaded.
        """
        value = require_vector("force", force, 3, "N")
        element, xi = self._locate([require_finite("arc_length", arc_length, "m")])
        s, _, _ = hermite_shapes(xi, self.element_length)
        out = np.zeros(self.num_coordinates)
        e = int(element[0])
        out[6 * e : 6 * e + 12] = np.kron(s[0], value)
        return out

    def elastic_energy(self, q: np.ndarray) -> float:
        """Strain energy 1/2 int (EA eps^2 + EI kappa^2) dx (J)."""
        return self.potential_energy(q) + float(self.gravity_force @ np.asarray(q, dtype=float))

    def gravity_potential(self, q: np.ndarray) -> float:
        """Potential of weight less buoyancy, -int w z dx = -f_g . q (J); zero at z = 0."""
        return -float(self.gravity_force @ np.asarray(q, dtype=float))

    def potential_energy(self, q: np.ndarray) -> float:
        """Elastic energy plus the potential of weight less buoyancy (J)."""
        self._load_inputs(q)
        ga, gb = self._num_axial_points, self._num_bending_points
        points = self._q_points
        eps = np.linalg.norm(points[:, :ga], axis=-1) - 1.0
        eps_assumed = eps @ self._strain_operator_T
        energy = 0.5 * self.axial_stiffness * float(np.sum((eps * eps_assumed) @ self._weights_a))
        if self.bending_stiffness:
            ab_, bb_ = points[:, ga : ga + gb], points[:, ga + gb : ga + 2 * gb]
            A = np.einsum("egc,egc->eg", ab_, ab_)
            B = np.einsum("egc,egc->eg", bb_, bb_)
            C = np.einsum("egc,egc->eg", ab_, bb_)
            energy += (
                0.5
                * self.bending_stiffness
                * float(np.sum(((A * B - C * C) / A**3) @ self._weights_b))
            )
        return energy - float(self.gravity_force @ np.asarray(q, dtype=float))

    def kinetic_energy(self, q: np.ndarray, v: np.ndarray) -> float:
        """Kinetic energy 1/2 v^T M(q) v incl. added mass (J)."""
        v = np.asarray(v, dtype=float)
        mass = banded_to_dense(self.mass_matrix_banded(q))
        return 0.5 * float(v @ mass @ v)
