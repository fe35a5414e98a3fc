r"""Gradient-deficient 3-D ANCF cable elements: forces, tangents and helpers.

The cable is cut into ``n`` equal elements of reference (unstretched) length
``l = L / n``. Each node ``i`` carries its position ``r_i`` and the position gradient
``r'_i = dr/dx`` (``x``: arc length along the unstretched cable), so the global coordinates

    q = [r_0, r'_0, r_1, r'_1, ..., r_n, r'_n],   size 6 (n + 1),

with node 0 at end A and node n at end B (Gerstmayr & Shabana 2006; Berzeri & Shabana
2000). Element ``j`` uses ``e_j = q[6 j : 6 j + 12]`` and the cubic Hermite shape functions
of ``xi = x / l`` in [0, 1]

    r(xi) = S1 r_a + S2 r'_a + S3 r_b + S4 r'_b,
    S1 = 1 - 3 xi^2 + 2 xi^3,  S2 = l (xi - 2 xi^2 + xi^3),
    S3 = 3 xi^2 - 2 xi^3,      S4 = l (xi^3 - xi^2).

Physics and approximations
--------------------------
Elastic energy (per element, integrated by Gauss-Legendre quadrature)

    U = 1/2 int (EA eps^2 + EI kappa^2) dx,
    eps = |r'| - 1                          (engineering / Biot axial strain),
    kappa^2 = |r' x r''|^2 / |r'|^6         (exact curvature of the deformed line).

``eps = |r'| - 1`` makes the axial force ``T = EA eps`` the true (Cauchy) tension, as in
Hooke's law for the elastic catenary (Irvine 1981) and in lumped-mass codes; the axial
tangent along the cable is then exactly ``EA`` at any pretension (a Green-Lagrange strain
would stiffen it by 1.5 eps and shift the axial frequencies by that much). The exact
curvature (rather than the simplified ``|r''|``, which errs by O(eps) and mixes in the
stretch gradient) keeps large-deflection bending right for an extensible line.

Quadrature and locking. A curved Hermite element cannot keep ``|r'| = 1`` everywhere:
its axial strain carries a parasitic component of the highest Legendre degree that grows
with (curvature * l)^2 and, weighted by EA l^2 / EI (6e5 for 2.5 m elements of the thesis
cable), stiffens bending (membrane or axial locking; on this coupling of axial and
bending deformation in the element see Gerstmayr & Irschik 2008). Measured
here on the large-deflection cantilever with 2 elements: full 5-point integration of the
axial term errs by 7.8 %, 3 points by 7.9 %, 2 points by 0.5 % (each with as many
bending points). Two points remove the
locking but leave a zero-energy mode (the P2 strain pattern: all nodal gradients scaled
alike), singular for a pinned straight cable, and under-integrate the geometric stiffness
``(T / |r'|) int S'^T P S'`` (errors of 7.5e-5 and 1.0e-3 on the 2nd and 5th string
frequencies with 20 elements).
So the axial term uses an assumed strain (B-bar): at ``axial_gauss_points`` = 3 Gauss
points the strain values are replaced by ``A eps``, ``A = (1 - beta) Pi + beta I``, where
``Pi`` projects (in the quadrature's inner product) onto linear polynomials, removing the
parasitic component, and ``beta = axial_stabilization`` (default 1e-4) keeps a trace of
it so that no zero-energy mode remains. The energy is ``EA / 2 sum_g w_g eps_g (A eps)_g``
and the force density at point g is ``w_g EA (A eps)_g t_g``, so the geometric stiffness
is integrated exactly. Bending uses ``bending_gauss_points`` = 3 and the distributed loads
(drag, added mass) ``load_gauss_points`` = 3 Gauss points; the mass matrix is exact
(4 points). With 8 elements the cantilever tip is within 2.2e-4 of the extensible elastica,
and the first five string frequencies with 20 elements within 2.4e-6.

The price of the stabilisation is one weak mode: the nodal gradient lengths breathing in
the removed strain pattern, which moves no node (only the interior points, axially). At
``beta = 1e-4`` it lies at 2.4 Hz with 20 elements (4.8 Hz with 40), below the first
axial mode of the 200 m cable (5.8 Hz); a larger ``beta`` moves it up (7.6 Hz at 1e-3,
24 Hz at 1e-2 with 20 elements) at the cost of some locking (case-2 sag error 0.09, 0.32,
0.52 mm; 8-element cantilever 2.2e-4, 2.6e-4, 3.8e-4 from the extensible elastica). In
dynamics the weak mode shows at long steps: in the case-4 pendulum (20 elements,
generalized-alpha with rho_inf = 1, 8 s) the worst energy error at 10 ms steps is 3.3 % at
beta = 1e-4, 1.4 % at 1e-3, 0.53 % at 1e-2 and 0.22 % with full integration (beta = 1);
at 5 ms steps all stay within 0.03 % (0.014 % at the default). Read
the tension from the assumed strain (:meth:`AncfCableModel.tension_at_gauss_points`): the
raw ``|r'| - 1`` at a point, or of a nodal gradient, carries the parasitic component.

Implementation: the generalized force, the two tangents and the added-mass matrix are
compiled loops over elements and Gauss points (numba, no per-call allocation beyond a few
3-vectors); they are the only implementation of the force physics, so the tangents are
checked against finite differences of the force in the tests. For object arrays
(AutoDiffXd, for Drake's ``Linearize``) :meth:`AncfCableModel.generalized_force` runs the
same code uncompiled (the kernels' ``py_func`` with their helpers rebound), about 0.1 s
per call for 20 elements and 252 derivatives; its derivatives equal the analytic
tangents to round-off. The tangents and the mass matrix are float only.

Internal (Kelvin-Voigt) damping: axial force ``N = EA (A eps) + c_a (A eps_dot)`` with
``eps_dot = t . r'_dot`` and ``c_a = 2 zeta_a EA / omega_a``, ``omega_a = (pi / l)
sqrt(EA / mu)`` (the axial half-wave of one element), so the mode at ``omega_a`` has damping
ratio ``zeta_a = CableParams.axial_damping_ratio`` and lower modes proportionally less
(stiffness-proportional damping). Bending: a linear damping of the rate of ``r''``,
``-c_b int S''^T S'' v dx`` with ``c_b = 2 zeta_b EI / omega_b``, ``omega_b = (pi / l)^2
sqrt(EI / mu)``; ``r''`` equals the curvature vector for an inextensible line. Both ratios
default to 0 (no internal damping).

Distributed loads per unit reference length:

- weight less buoyancy ``w e_z`` (NED: +z is down), ``w = (rho_c - rho_w) g A``;
- drag on the velocity relative to the water ``v_r = r_dot - u_c`` (uniform current
  ``u_c``), split along the unit tangent ``t = r' / |r'|`` into ``v_t = (v_r . t) t`` and
  ``v_n = v_r - v_t``, per unit deformed length:
  ``f_d = -(0.5 rho d Cn |v_n| v_n + 0.5 rho pi d Ct |v_t| v_t)``, multiplied by ``|r'|``
  to refer it to the reference length (the drag acts on the stretched, wetted length);
- normal added mass ``m_a (I - t t^T)`` per unit reference length,
  ``m_a = Ca rho_w pi d^2 / 4``, acting on the cable acceleration (the current is
  steady, so there is no Froude-Krylov term). It makes the mass matrix depend on the
  configuration:

      M(q) = M_s + m_a int S^T (I - t t^T) S dx,

  evaluated at the current tangent (``added_mass="normal"``, default and exact for the
  Morison normal added mass), or replaced by a constant matrix: ``"isotropic"`` applies
  ``m_a`` in all directions (overestimates the axial inertia by ``m_a / mu`` = 79 % in sea
  water, which lowers the axial frequencies by 25 % but allows a constant factor), and
  ``"none"`` drops it. The term ``dM/dq`` times the acceleration is neglected in the
  tangents (a gyroscopic-order term).

Buoyancy and added mass use the unstretched cross-section (no Poisson contraction);
mass and weight are per reference length (mass is conserved when the cable stretches).

Symbols
-------
====================  ==================================================================
``q``, ``v``           global coordinates and their rates, shape (6 (n + 1),)
``r``, ``r'``, ``r''``  position, first and second derivative in ``x`` (m, -, 1/m)
``t``                  unit tangent ``r' / |r'|``
``P``                  normal projector ``I - t t^T``
``S``, ``S'``, ``S''``  shape functions and their ``x``-derivatives at a Gauss point
``EA``, ``EI``         axial (N) and bending (N m^2) stiffness
``mu``                 structural mass per unit length (kg/m)
``m_a``                normal added mass per unit length (kg/m)
``w``                  wet weight per unit length (N/m)
``l``                  element reference length (m)
``A``, ``beta``         assumed-strain operator on Gauss-point strains, its stabilisation
====================  ==================================================================

Banded storage
--------------
The mass matrix and the tangents couple only the coordinates of adjacent nodes (12
consecutive indices), so their half bandwidth is 11 (``LOWER_BANDWIDTH``). Symmetric
matrices are returned in LAPACK lower form ``ab[i - j, j] = A[i, j]`` (shape
``(12, N)``, for :func:`scipy.linalg.cholesky_banded` with ``lower=True``); general
matrices in the form of :func:`scipy.linalg.solve_banded` with ``(l, u) = (11, 11)``:
``ab[11 + i - j, j] = A[i, j]`` (shape ``(23, N)``).

References
----------
J. Gerstmayr, A. A. Shabana (2006), Analysis of thin beams and cables using the absolute
nodal co-ordinate formulation, Nonlinear Dynamics 45, 109-130.
M. Berzeri, A. A. Shabana (2000), Development of simple models for the elastic forces in
the absolute nodal co-ordinate formulation, J. Sound and Vibration 235(4), 539-565.
J. Gerstmayr, H. Irschik (2008), On the correct representation of bending and axial
deformation in the absolute nodal coordinate formulation with an elastic line approach,
J. Sound and Vibration 318, 461-487.
H. M. Irvine (1981), Cable Structures, MIT Press.
"""

from __future__ import annotations

import math
import types
from collections.abc import Sequence
from dataclasses import dataclass

import numba
import numpy as np
import scipy.linalg
from numpy.lib.stride_tricks import as_strided

from tow_drake._validation import require_finite, require_vector
from tow_drake.params import CableParams, WaterParams

LOWER_BANDWIDTH = 11  # half bandwidth of the banded matrices (coordinates)
COORDINATES_PER_NODE = 6  # r (3) and r' (3)
END_KINDS = ("pinned", "clamped", "free")  # accepted end conditions
ADDED_MASS_MODELS = ("normal", "isotropic", "none")  # see the module docstring
_MASS_GAUSS_POINTS = 4  # exact for the degree-6 mass integrand


def _hermite(xi: np.ndarray, l: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Cubic Hermite shape functions and their x-derivatives at ``xi`` in [0, 1].

    Returns three arrays of shape (len(xi), 4): S, dS/dx, d2S/dx2 (x = xi l).
    """
    xi = np.asarray(xi, dtype=float)
    s = np.stack(
        [
            1 - 3 * xi**2 + 2 * xi**3,
            l * (xi - 2 * xi**2 + xi**3),
            3 * xi**2 - 2 * xi**3,
            l * (xi**3 - xi**2),
        ],
        axis=-1,
    )
    ds = np.stack(
        [
            (-6 * xi + 6 * xi**2) / l,
            1 - 4 * xi + 3 * xi**2,
            (6 * xi - 6 * xi**2) / l,
            3 * xi**2 - 2 * xi,
        ],
        axis=-1,
    )
    dds = np.stack(
        [
            (-6 + 12 * xi) / l**2,
            (-4 + 6 * xi) / l,
            (6 - 12 * xi) / l**2,
            (6 * xi - 2) / l,
        ],
        axis=-1,
    )
    return s, ds, dds


def _gauss(num_points: int) -> tuple[np.ndarray, np.ndarray]:
    """Gauss-Legendre points on [0, 1] and weights summing to 1."""
    x, w = np.polynomial.legendre.leggauss(num_points)
    return 0.5 * (x + 1.0), 0.5 * w


def _strain_operator(xi: np.ndarray, weights: np.ndarray, stabilization: float) -> np.ndarray:
    """Assumed-strain operator A = (1 - beta) Pi + beta I on strain values at Gauss points.

    Pi is the projection (in the quadrature's inner product) onto polynomials of degree
    ``len(xi) - 2``, i.e. it removes the highest Legendre component, which carries the
    parasitic axial strain of a bent element (membrane locking). ``beta`` keeps a small
    part of the full strain so that the removed component is not a zero-energy mode.
    A is self-adjoint in that inner product: diag(weights) A is symmetric.
    """
    degree = len(xi) - 2
    basis = np.vander(2.0 * xi - 1.0, degree + 1, increasing=True)  # (g, degree + 1)
    weighted = basis.T * weights  # (degree + 1, g)
    projection = basis @ np.linalg.solve(weighted @ basis, weighted)
    return (1.0 - stabilization) * projection + stabilization * np.eye(len(xi))


def _require_count(name: str, value: object, low: int = 1) -> int:
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)):
        raise ValueError(f"{name} must be an integer >= {low} [-], got {value!r}")
    if int(value) < low:
        raise ValueError(f"{name} must be an integer >= {low} [-], got {value!r}")
    return int(value)


def fixed_coordinate_mask(
    num_elements: int, end_a: str = "pinned", end_b: str = "free"
) -> np.ndarray:
    """Boolean mask of the coordinates that end conditions fix.

    Parameters
    ----------
    num_elements : int
        Number of elements n (>= 1).
    end_a, end_b : {"pinned", "clamped", "free"}
        ``"pinned"`` fixes the node's position (3 coordinates), the gradient stays free
        (a ball joint); ``"clamped"`` also fixes the gradient r' (3 more; this fixes the
        axial strain at that node too); ``"free"`` fixes nothing.

    Returns
    -------
    ndarray of bool, shape (6 (n + 1),)
        True where the coordinate is prescribed.
    """
    n = _require_count("num_elements", num_elements)
    mask = np.zeros(COORDINATES_PER_NODE * (n + 1), dtype=bool)
    for name, kind, node in (("end_a", end_a, 0), ("end_b", end_b, n)):
        if kind not in END_KINDS:
            raise ValueError(f"{name} must be one of {END_KINDS}, got {kind!r}")
        base = COORDINATES_PER_NODE * node
        if kind in ("pinned", "clamped"):
            mask[base : base + 3] = True
        if kind == "clamped":
            mask[base + 3 : base + 6] = True
    return mask


@dataclass(frozen=True)
class CableEnd:
    """How one end of the cable is held, for statics and tests.

    Attributes
    ----------
    kind : {"pinned", "clamped", "free"}
        See :func:`fixed_coordinate_mask`.
    position : array_like, shape (3,), optional
        World NED position of a pinned or clamped end (m). Required for those kinds.
    tangent : array_like, shape (3,), optional
        Gradient r' imposed at a clamped end (-); normalised to a unit vector. Required
        for ``"clamped"``.
    force : array_like, shape (3,), optional
        Constant point force on the end, world NED (N), e.g. an end body's wet weight.
    drag_area : float
        Drag area Cd A of an end body (m^2): a force ``0.5 rho Cd A |u| u`` along the
        current ``u`` on a still body. Default 0.
    """

    kind: str = "free"
    position: Sequence[float] | None = None
    tangent: Sequence[float] | None = None
    force: Sequence[float] | None = None
    drag_area: float = 0.0

    def __post_init__(self) -> None:
        if self.kind not in END_KINDS:
            raise ValueError(f"CableEnd.kind must be one of {END_KINDS}, got {self.kind!r}")
        if self.kind in ("pinned", "clamped"):
            if self.position is None:
                raise ValueError(f"CableEnd.position [m] is required for a {self.kind} end")
            object.__setattr__(
                self, "position", require_vector("CableEnd.position", self.position, 3, "m")
            )
        if self.kind == "clamped":
            if self.tangent is None:
                raise ValueError("CableEnd.tangent [-] is required for a clamped end")
            tangent = require_vector("CableEnd.tangent", self.tangent, 3, "-")
            norm = float(np.linalg.norm(tangent))
            if norm == 0.0:
                raise ValueError("CableEnd.tangent [-] must be non-zero, got [0, 0, 0]")
            object.__setattr__(self, "tangent", tangent / norm)
        if self.force is not None:
            object.__setattr__(self, "force", require_vector("CableEnd.force", self.force, 3, "N"))
        drag_area = require_finite("CableEnd.drag_area", self.drag_area, "m^2")
        if drag_area < 0.0:
            raise ValueError(f"CableEnd.drag_area must be in [0, inf) m^2, got {drag_area!r}")
        object.__setattr__(self, "drag_area", drag_area)


def banded_to_dense(
    ab: np.ndarray, lower: int = LOWER_BANDWIDTH, upper: int | None = None
) -> np.ndarray:
    """Expand a banded matrix to a dense one.

    Parameters
    ----------
    ab : ndarray, shape (lower + 1, N) or (lower + upper + 1, N)
        With ``upper`` None: symmetric lower form ``ab[i - j, j] = A[i, j]``. Otherwise the
        general form ``ab[upper + i - j, j] = A[i, j]``.
    lower, upper : int
        Bandwidths.

    Returns
    -------
    ndarray, shape (N, N)
    """
    size = ab.shape[1]
    dense = np.zeros((size, size))
    if upper is None:
        for k in range(lower + 1):
            idx = np.arange(size - k)
            dense[idx + k, idx] = ab[k, : size - k]
            dense[idx, idx + k] = ab[k, : size - k]
        return dense
    for row in range(lower + upper + 1):
        k = row - upper  # i - j
        j = np.arange(max(0, -k), min(size, size - k))
        dense[j + k, j] = ab[row, j]
    return dense


def symmetric_to_general_banded(lower_form: np.ndarray) -> np.ndarray:
    """Convert a symmetric lower banded matrix (12, N) to the general form (23, N)."""
    bands, size = lower_form.shape
    general = np.zeros((2 * bands - 1, size))
    general[bands - 1 :] = lower_form
    for k in range(1, bands):
        general[bands - 1 - k, k:] = lower_form[k, : size - k]
    return general


_FASTMATH = {"contract", "reassoc", "arcp", "afn", "nsz"}  # keeps NaN/inf semantics


@numba.njit(cache=True, fastmath=_FASTMATH)
def _at_point(x: np.ndarray, base: int, shape: np.ndarray, g: int, out: np.ndarray) -> None:
    """``out = sum_k shape[g, k] x[base + 3 k : base + 3 k + 3]``: an interpolated 3-vector."""
    for c in range(3):
        acc = 0.0
        for k in range(4):
            acc += shape[g, k] * x[base + 3 * k + c]
        out[c] = acc


@numba.njit(cache=True, fastmath=_FASTMATH)
def _dot(a: np.ndarray, b: np.ndarray) -> float:
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


@numba.njit(cache=True, fastmath=_FASTMATH)
def _axial_points(
    q: np.ndarray,
    v: np.ndarray,
    base: int,
    ds_a: np.ndarray,
    axial_operator: np.ndarray,
    work: np.ndarray,
    t: np.ndarray,
    norms: np.ndarray,
    rate_normal: np.ndarray,
    assumed: np.ndarray,
    assumed_rate: np.ndarray,
) -> None:
    """Axial kinematics of one element at its axial points.

    Fills the unit tangents ``t`` (g, 3), ``|r'|``, ``P r'_dot / |r'|`` (g, 3) and the
    assumed strain and strain rate ``A eps``, ``A eps_dot`` (g,). ``work`` is
    (4, max(3, g)).
    """
    ga = norms.size
    for g in range(ga):
        _at_point(q, base, ds_a, g, work[0])
        _at_point(v, base, ds_a, g, work[1])
        norm = np.sqrt(_dot(work[0], work[0]))
        for c in range(3):
            t[g, c] = work[0, c] / norm
        rate = _dot(t[g], work[1])
        for c in range(3):
            rate_normal[g, c] = (work[1, c] - rate * t[g, c]) / norm
        norms[g] = norm
        work[2, g] = norm - 1.0  # raw strain and rate
        work[3, g] = rate
    for h in range(ga):
        acc = 0.0
        acc_rate = 0.0
        for g in range(ga):
            acc += work[2, g] * axial_operator[g, h]
            acc_rate += work[3, g] * axial_operator[g, h]
        assumed[h] = acc
        assumed_rate[h] = acc_rate


@numba.njit(cache=True, fastmath=_FASTMATH)
def _bending_point(
    q: np.ndarray,
    base: int,
    ds_b: np.ndarray,
    dds_b: np.ndarray,
    g: int,
    a: np.ndarray,
    b: np.ndarray,
) -> tuple[float, float, float]:
    """r' (``a``) and r'' (``b``) at bending point g; returns A = a.a, B = b.b, C = a.b."""
    _at_point(q, base, ds_b, g, a)
    _at_point(q, base, dds_b, g, b)
    return _dot(a, a), _dot(b, b), _dot(a, b)


@numba.njit(cache=True, fastmath=_FASTMATH)
def _drag_point(
    q: np.ndarray,
    v: np.ndarray,
    current: np.ndarray,
    base: int,
    s_l: np.ndarray,
    ds_l: np.ndarray,
    g: int,
    tangent: np.ndarray,
    relative: np.ndarray,
    normal: np.ndarray,
) -> tuple[float, float, float]:
    """Kinematics of the drag at load point g.

    Fills the unit tangent, the velocity relative to the current and its normal part;
    returns ``|r'|``, the tangential relative speed ``s = v_r . t`` and ``|v_n|``.
    """
    _at_point(q, base, ds_l, g, tangent)
    _at_point(v, base, s_l, g, relative)
    norm = np.sqrt(_dot(tangent, tangent))
    for c in range(3):
        tangent[c] /= norm
        relative[c] -= current[c]
    along = _dot(relative, tangent)
    for c in range(3):
        normal[c] = relative[c] - along * tangent[c]
    return norm, along, np.sqrt(_dot(normal, normal))


@numba.njit(cache=True, fastmath=_FASTMATH)
def _force_kernel(
    q: np.ndarray,
    v: np.ndarray,
    current: np.ndarray,
    out: np.ndarray,
    base_force: np.ndarray,
    tables: tuple,
    coefficients: np.ndarray,
    with_velocity: bool,
    with_drag: bool,
) -> None:  # pragma: no cover - compiled
    """Generalized force of all elements (the one implementation of the force physics).

    ``tables`` = (S' at the axial points, A^T the assumed-strain operator transposed,
    axial weights, S' and S'' at the bending points, bending weights, S and S' at the
    load points, load weights), see ``AncfCableModel._kernel_tables``;
    ``coefficients`` = [EA, c_a, EI, 0.5 rho d Cn, 0.5 rho pi d Ct]. ``out`` =
    ``base_force`` + the sum of -int S'^T N t - int (S'^T dW/dr' + S''^T dW/dr'')
    + int S^T |r'| f_d.
    """
    ds_a, axial_operator, weights_a, ds_b, dds_b, weights_b, s_l, ds_l, weights_l = tables
    ea, c_axial, ei, c_normal, c_tangential = coefficients
    ga, gb, gl = weights_a.size, weights_b.size, weights_l.size
    out[:] = base_force
    scalar = out.dtype  # float64 compiled; object (AutoDiffXd) in the generic path
    work = np.empty((4, max(3, ga)), scalar)
    a, b, w = np.empty(3, scalar), np.empty(3, scalar), np.empty(3, scalar)
    t = np.empty((ga, 3), scalar)
    rate_normal = np.empty((ga, 3), scalar)
    norms, assumed, assumed_rate = np.empty(ga, scalar), np.empty(ga, scalar), np.empty(ga, scalar)
    for e in range(q.size // 6 - 1):
        base = 6 * e
        # Axial: density -w_h N_h t_h on r', N = EA A eps + c_a A eps_dot.
        _axial_points(
            q, v, base, ds_a, axial_operator, work, t, norms, rate_normal, assumed, assumed_rate
        )
        for h in range(ga):
            axial_force = ea * assumed[h]
            if with_velocity:
                axial_force += c_axial * assumed_rate[h]
            for k in range(4):
                factor = weights_a[h] * axial_force * ds_a[h, k]
                for c in range(3):
                    out[base + 3 * k + c] -= factor * t[h, c]
        # Bending: W = EI / 2 (A B - C^2) / A^3.
        if ei != 0.0:
            for g in range(gb):
                big_a, big_b, big_c = _bending_point(q, base, ds_b, dds_b, g, a, b)
                inv_a = 1.0 / big_a
                inv_a3 = inv_a * inv_a * inv_a
                weight = weights_b[g] * ei
                # dW/da = EI (B / A^3 - 3 g / A^4) a - EI C / A^3 b; dW/db = EI (b - C a / A) / A^2
                coef_aa = weight * inv_a3 * (3.0 * big_c * big_c * inv_a - 2.0 * big_b)
                coef_ab = -weight * big_c * inv_a3
                coef_bb = weight * inv_a * inv_a
                for c in range(3):
                    dw_da = coef_aa * a[c] + coef_ab * b[c]
                    dw_db = coef_ab * a[c] + coef_bb * b[c]
                    for k in range(4):
                        out[base + 3 * k + c] -= ds_b[g, k] * dw_da + dds_b[g, k] * dw_db
        # Drag on the velocity relative to the current, per unit deformed length.
        if with_drag:
            for g in range(gl):
                norm, along, speed_normal = _drag_point(q, v, current, base, s_l, ds_l, g, a, w, b)
                normal_factor = -c_normal * norm * speed_normal * weights_l[g]
                tangential_factor = -c_tangential * norm * abs(along) * along * weights_l[g]
                for c in range(3):
                    density = normal_factor * b[c] + tangential_factor * a[c]
                    for k in range(4):
                        out[base + 3 * k + c] += s_l[g, k] * density


@numba.njit(cache=True, fastmath=_FASTMATH)
def _add_to_band(band: np.ndarray, base: int, element: np.ndarray, lower_only: bool) -> None:
    """Add a 12x12 element matrix at coordinates base..base + 11 to a banded matrix.

    General form (23, N): ``band[11 + i - j, j]``; lower symmetric form (12, N):
    ``band[i - j, j]`` for i >= j.
    """
    for m in range(12):
        for n in range(m + 1 if lower_only else 12):
            row = m - n if lower_only else 11 + m - n
            band[row, base + n] += element[m, n]


@numba.njit(cache=True, fastmath=_FASTMATH)
def _tangent_kernel(
    q: np.ndarray,
    v: np.ndarray,
    current: np.ndarray,
    stiffness: np.ndarray,
    damping: np.ndarray,
    tables: tuple,
    coefficients: np.ndarray,
    with_drag: bool,
) -> None:  # pragma: no cover - compiled
    """K = -df/dq and D = -df/dv of :func:`_force_kernel`, general banded (23, N) each.

    Arguments as :func:`_force_kernel`. The bending-rate damping (a constant matrix)
    is not included.
    """
    ds_a, axial_operator, weights_a, ds_b, dds_b, weights_b, s_l, ds_l, weights_l = tables
    ea, c_axial, ei, c_normal, c_tangential = coefficients
    ga, gb, gl = weights_a.size, weights_b.size, weights_l.size
    stiffness[:, :] = 0.0
    damping[:, :] = 0.0
    ke, de = np.empty((12, 12)), np.empty((12, 12))
    work = np.empty((4, max(3, ga)))
    a, b, w = np.empty(3), np.empty(3), np.empty(3)
    t = np.empty((ga, 3))
    rate_normal = np.empty((ga, 3))
    norms, assumed, assumed_rate = np.empty(ga), np.empty(ga), np.empty(ga)
    g_vec, p_vec = np.empty((ga, 12)), np.empty((ga, 12))
    right_k, right_d = np.empty(12), np.empty(12)
    h_aa, h_ab, h_bb = np.empty((3, 3)), np.empty((3, 3)), np.empty((3, 3))
    dg_dv, dg_dt = np.empty((3, 3)), np.empty((3, 3))
    d_da, proj = np.empty((3, 3)), np.empty((3, 3))
    for e in range(q.size // 6 - 1):
        base = 6 * e
        ke[:, :] = 0.0
        de[:, :] = 0.0
        # Axial: geometric part w_h (N_h / |a_h|) P_h at each point; material part
        # sum_hg w_h A[h, g] g_h (EA g_g + c p_g)^T with g = S'^T t, p = S'^T P a_dot / |a|.
        _axial_points(
            q, v, base, ds_a, axial_operator, work, t, norms, rate_normal, assumed, assumed_rate
        )
        for g in range(ga):
            for k in range(4):
                for c in range(3):
                    g_vec[g, 3 * k + c] = ds_a[g, k] * t[g, c]
                    p_vec[g, 3 * k + c] = ds_a[g, k] * rate_normal[g, c]
        for h in range(ga):
            geometric = weights_a[h] * (ea * assumed[h] + c_axial * assumed_rate[h]) / norms[h]
            for k in range(4):
                for l in range(4):
                    factor = geometric * ds_a[h, k] * ds_a[h, l]
                    for i in range(3):
                        for j in range(3):
                            delta = 1.0 if i == j else 0.0
                            ke[3 * k + i, 3 * l + j] += factor * (delta - t[h, i] * t[h, j])
            for n in range(12):
                acc_k = 0.0
                acc_d = 0.0
                for g in range(ga):
                    coupling = weights_a[h] * axial_operator[g, h]
                    acc_k += coupling * (ea * g_vec[g, n] + c_axial * p_vec[g, n])
                    acc_d += coupling * c_axial * g_vec[g, n]
                right_k[n] = acc_k
                right_d[n] = acc_d
            for m in range(12):
                for n in range(12):
                    ke[m, n] += g_vec[h, m] * right_k[n]
                    de[m, n] += g_vec[h, m] * right_d[n]
        # Bending: Hessian of W = EI / 2 f, f = (A B - C^2) / A^3.
        if ei != 0.0:
            for g in range(gb):
                big_a, big_b, big_c = _bending_point(q, base, ds_b, dds_b, g, a, b)
                gg = big_a * big_b - big_c * big_c
                inv_a = 1.0 / big_a
                inv_a3 = inv_a * inv_a * inv_a
                inv_a4 = inv_a3 * inv_a
                inv_a5 = inv_a4 * inv_a
                half = 0.5 * ei * weights_b[g]
                for i in range(3):
                    grad_a_i = 2.0 * big_b * a[i] - 2.0 * big_c * b[i]
                    for j in range(3):
                        grad_a_j = 2.0 * big_b * a[j] - 2.0 * big_c * b[j]
                        grad_b_j = 2.0 * big_a * b[j] - 2.0 * big_c * a[j]
                        delta = 1.0 if i == j else 0.0
                        h_aa[i, j] = half * (
                            (2.0 * big_b * delta - 2.0 * b[i] * b[j]) * inv_a3
                            - 6.0 * (grad_a_i * a[j] + a[i] * grad_a_j) * inv_a4
                            - 6.0 * gg * delta * inv_a4
                            + 48.0 * gg * a[i] * a[j] * inv_a5
                        )
                        h_ab[i, j] = half * (
                            (4.0 * a[i] * b[j] - 2.0 * b[i] * a[j] - 2.0 * big_c * delta) * inv_a3
                            - 6.0 * a[i] * grad_b_j * inv_a4
                        )
                        h_bb[i, j] = half * (2.0 * big_a * delta - 2.0 * a[i] * a[j]) * inv_a3
                for k in range(4):
                    for l in range(4):
                        f_aa = ds_b[g, k] * ds_b[g, l]
                        f_ab = ds_b[g, k] * dds_b[g, l]
                        f_ba = dds_b[g, k] * ds_b[g, l]
                        f_bb = dds_b[g, k] * dds_b[g, l]
                        for i in range(3):
                            for j in range(3):
                                ke[3 * k + i, 3 * l + j] += (
                                    f_aa * h_aa[i, j]
                                    + f_ab * h_ab[i, j]
                                    + f_ba * h_ab[j, i]
                                    + f_bb * h_bb[i, j]
                                )
        # Drag: density |a| f_d(v_rel, t); K -= S^T d/da S', D -= S^T d/dv S.
        if with_drag:
            for g in range(gl):
                norm, s, vn = _drag_point(q, v, current, base, s_l, ds_l, g, a, w, b)
                abs_s = abs(s)
                for i in range(3):
                    n_i = b[i] / vn if vn > 0.0 else 0.0
                    g_i = c_normal * vn * b[i] + c_tangential * abs_s * s * a[i]
                    for j in range(3):
                        n_j = b[j] / vn if vn > 0.0 else 0.0
                        delta = 1.0 if i == j else 0.0
                        proj[i, j] = delta - a[i] * a[j]
                        dg_dv[i, j] = (
                            c_normal * vn * (n_i * n_j + delta - a[i] * a[j])
                            + 2.0 * c_tangential * abs_s * a[i] * a[j]
                        )
                        dg_dt[i, j] = c_normal * (
                            -s * b[i] * n_j - vn * (a[i] * w[j] + s * delta)
                        ) + c_tangential * (2.0 * abs_s * a[i] * w[j] + abs_s * s * delta)
                        d_da[i, j] = -g_i * a[j]
                for i in range(3):
                    for j in range(3):
                        for m in range(3):
                            d_da[i, j] -= dg_dt[i, m] * proj[m, j]
                for k in range(4):
                    for l in range(4):
                        f_q = weights_l[g] * s_l[g, k] * ds_l[g, l]
                        f_v = weights_l[g] * s_l[g, k] * s_l[g, l] * norm
                        for i in range(3):
                            for j in range(3):
                                ke[3 * k + i, 3 * l + j] -= f_q * d_da[i, j]
                                de[3 * k + i, 3 * l + j] += f_v * dg_dv[i, j]
        _add_to_band(stiffness, base, ke, False)
        _add_to_band(damping, base, de, False)


@numba.njit(cache=True, fastmath=_FASTMATH)
def _added_mass_kernel(
    q: np.ndarray,
    out: np.ndarray,
    base_mass: np.ndarray,
    s_l: np.ndarray,
    ds_l: np.ndarray,
    weights_l: np.ndarray,
    added_mass: float,
) -> None:  # pragma: no cover - compiled
    """``out`` = ``base_mass`` + m_a int S^T (I - t t^T) S dx, lower banded (12, N)."""
    out[:, :] = base_mass
    a = np.empty(3)
    me = np.empty((12, 12))
    for e in range(q.size // 6 - 1):
        base = 6 * e
        me[:, :] = 0.0
        for g in range(weights_l.size):
            _at_point(q, base, ds_l, g, a)
            norm_sq = _dot(a, a)
            for k in range(4):
                for l in range(4):
                    factor = added_mass * weights_l[g] * s_l[g, k] * s_l[g, l]
                    for i in range(3):
                        for j in range(3):
                            delta = 1.0 if i == j else 0.0
                            me[3 * k + i, 3 * l + j] += factor * (delta - a[i] * a[j] / norm_sq)
        _add_to_band(out, base, me, True)


def _generic_kernels(names: Sequence[str]) -> dict:
    """Pure-Python twins of compiled kernels, for object arrays (AutoDiffXd).

    Each twin runs the same code object as the compiled function (``py_func``), with its
    helper names bound to the twins: one formulation, two scalar types.
    """
    namespace = dict(globals())
    for name in names:
        original = globals()[name].py_func
        namespace[name] = types.FunctionType(original.__code__, namespace, name)
    return namespace


_GENERIC = _generic_kernels(
    ("_at_point", "_dot", "_axial_points", "_bending_point", "_drag_point", "_force_kernel")
)


def _is_float_vector(x: object, size: int) -> bool:
    """True for a contiguous float64 array of shape (size,): usable by the kernels as is."""
    return (
        type(x) is np.ndarray
        and x.dtype == np.float64
        and x.shape == (size,)
        and x.flags.c_contiguous
    )


def _is_generic(*arrays: object) -> bool:
    """True if any argument is an object array (AutoDiffXd or symbolic scalars)."""
    return any(
        isinstance(x, np.ndarray) and x.dtype == np.dtype(object) for x in arrays if x is not None
    )


class AncfCableModel:
    """The ANCF cable: constant matrices, generalized forces and their tangents.

    Parameters
    ----------
    params : CableParams
        The cable.
    num_elements : int
        Number of elements n (>= 1).
    water : WaterParams, optional
        Density, gravity and default current (default sea water, still).
        ``WaterParams.air()`` removes buoyancy, drag and added mass.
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

    Notes
    -----
    The force, the tangents and the added-mass matrix are compiled loops (numba) over
    elements and Gauss points; measured per call with 20 elements (one core, load
    average 3-4 on 2 cores): force 15-23 us, both tangents 70-120 us, M(q) 19 us
    (``analysis/bench_cable_kernel.py``). An instance keeps work arrays and is not
    thread-safe. Returned arrays are fresh unless an ``out`` is passed.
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
        n = _require_count("num_elements", num_elements)
        self.params = params
        self.water = WaterParams() if water is None else water
        if added_mass not in ADDED_MASS_MODELS:
            raise ValueError(f"added_mass must be one of {ADDED_MASS_MODELS}, got {added_mass!r}")
        self.added_mass_model = added_mass
        n_axial = _require_count("axial_gauss_points", axial_gauss_points)
        n_bending = _require_count("bending_gauss_points", bending_gauss_points)
        n_load = _require_count("load_gauss_points", load_gauss_points)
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
        xi_a, w_a = _gauss(n_axial)
        # N at the axial points = EA (A eps) (+ c_a A eps_dot); see _strain_operator.
        self._strain_operator_T = _strain_operator(xi_a, w_a, axial_stabilization).T.copy()
        self._axial_xi = xi_a
        # Linear least-squares fit of point values, evaluated at xi = 0 and 1: (g, 2).
        basis = np.vander(2.0 * xi_a - 1.0, 2, increasing=True)
        fit = np.linalg.solve((basis.T * w_a) @ basis, basis.T * w_a)  # (2, g)
        self._axial_end_extrapolation = (np.array([[1.0, -1.0], [1.0, 1.0]]) @ fit).T.copy()
        xi_b, w_b = _gauss(n_bending)
        xi_l, w_l = _gauss(n_load)
        _, ds_a, _ = _hermite(xi_a, l)
        _, ds_b, dds_b = _hermite(xi_b, l)
        s_l, ds_l, _ = _hermite(xi_l, l)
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

        # Index maps for banded assembly of element matrices (local (m, p) -> band row).
        m_idx, p_idx = np.meshgrid(np.arange(12), np.arange(12), indexing="ij")
        self._band_rows = (LOWER_BANDWIDTH + m_idx - p_idx).ravel()
        self._band_cols = p_idx.ravel()

        # Constant matrices.
        xi_m, w_m = _gauss(_MASS_GAUSS_POINTS)
        s_m, _, _ = _hermite(xi_m, l)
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
        n = self.num_elements
        band = np.zeros((n, 2 * LOWER_BANDWIDTH + 1, 12))
        band[:, self._band_rows, self._band_cols] = element_matrices.reshape(n, 144)
        ab = np.zeros((2 * LOWER_BANDWIDTH + 1, self.num_coordinates))
        nodes = ab.reshape(2 * LOWER_BANDWIDTH + 1, self.num_nodes, 6)
        nodes[:, :-1] += band[:, :, :6].transpose(1, 0, 2)
        nodes[:, 1:] += band[:, :, 6:].transpose(1, 0, 2)
        return ab

    def _assemble_symmetric(self, element_matrices: np.ndarray) -> np.ndarray:
        """Assemble symmetric element matrices into lower banded form (12, N)."""
        return self._assemble_general(element_matrices)[LOWER_BANDWIDTH:].copy()

    def _blocks_to_elements(shape_pairs: np.ndarray, blocks: np.ndarray) -> np.ndarray:
        """Element matrices from per-point 3x3 blocks.

        ``shape_pairs`` (G, 16) holds w_g S_row[g, k] S_col[g, l]; ``blocks`` (n, G, 3, 3).
        Returns (n, 12, 12) with K[e, 3 k + i, 3 l + j] = sum_g pairs[g, k l] H[e, g, i, j].
        """
        n = blocks.shape[0]
        kl_ij = np.matmul(shape_pairs.T, blocks.reshape(n, -1, 9))  # (n, 16, 9)
        return kl_ij.reshape(n, 4, 4, 3, 3).transpose(0, 1, 3, 2, 4).reshape(n, 12, 12)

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
            Uniform current, world NED (m/s). Default ``water.current``.
        out : ndarray, shape (N,), optional
            Where to write the result (float path only).

        Returns
        -------
        ndarray, shape (N,)
        """
        if _is_float_vector(q, self.num_coordinates) and _is_float_vector(v, self.num_coordinates):
            kernel, generic = _force_kernel, False  # the hot path: no conversion
        else:
            generic = _is_generic(q, v, current)
            kernel = _GENERIC["_force_kernel"] if generic else _force_kernel
            scalar = object if generic else float
            q = self._checked(q, "q", scalar)
            v = self._checked(v, "v", scalar)
        if current is None:
            u = self.current
        else:
            generic = generic or _is_generic(current)
            kernel = _GENERIC["_force_kernel"] if generic else _force_kernel
            u = np.asarray(current, dtype=object if generic else float)
        if out is None or generic:
            out = np.empty(self.num_coordinates, dtype=object if generic else float)
        kernel(
            q,
            v,
            u,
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
        _force_kernel(
            self._checked(q, "q"),
            zeros,
            self.current,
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
            Default ``water.current``.
        out : tuple of two ndarrays, shape (23, N), optional
            Where to write K and D (overwritten).
        """
        q = self._checked(q, "q")
        v = np.zeros(self.num_coordinates) if v is None else self._checked(v, "v")
        u = self.current if current is None else np.asarray(current, dtype=float)
        shape = (2 * LOWER_BANDWIDTH + 1, self.num_coordinates)
        stiffness, damping = (np.empty(shape), np.empty(shape)) if out is None else out
        _tangent_kernel(
            q,
            v,
            u,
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
        _added_mass_kernel(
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

    def accelerations(
        self,
        q: np.ndarray,
        v: np.ndarray,
        external_force: np.ndarray | None = None,
        current: np.ndarray | None = None,
    ) -> np.ndarray:
        """Accelerations q'' = M(q)^-1 (f(q, v) + f_ext) of an unconstrained cable.

        Parameters
        ----------
        q, v : ndarray, shape (N,)
        external_force : ndarray, shape (N,), optional
            Additional generalized force (N), e.g. from :meth:`point_force_vector`.
        current : array_like, shape (3,), optional

        Returns
        -------
        ndarray, shape (N,)
        """
        force = self.generalized_force(q, v, current)
        if external_force is not None:
            force += external_force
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
        s, _, _ = _hermite(xi, self.element_length)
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
        s, _, _ = _hermite(xi, self.element_length)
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
