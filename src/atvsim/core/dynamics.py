"""Consistent Newton-Euler dynamics of the articulated tracked vehicle (docs/theory.md, "Equations of motion").

Two planar rigid bodies joined by a revolute joint at O_H; generalised
velocities v1x, v1y, w1 (front body frame) and the articulation rate. Forces:
the ground resistance of `atvsim.core.ground` (loads transferred by the
actual inertial and joint forces), the four track driving forces, the steer
moment M (+M on the front unit, -M on the rear) and the joint reaction
(F on the front unit, -F on the rear). Moments are taken about each CG and the
centripetal acceleration is counted once (no separate centrifugal force).

Per evaluation the six equations (Newton x, y and Euler for each unit) are
linear in the six unknowns ``z = [dv1x, dv1y, dw1, ddalpha or M, Fx, Fy]``:
the loads depend on the accelerations and joint forces linearly, and the
friction directions depend on velocities only. So the residual is exactly
affine in ``z``; its matrix is built from seven residual evaluations and one
6x6 solve gives the accelerations, the joint force and (prescribed-alpha
mode) the steer moment.

On a terrain plane (`atvsim.core.slope`) each unit also carries its
weight: the in-plane part ``m_i (g_ix, g_iy)`` at its CG in the Newton
equations and in the load-transfer moments (it acts at the CG height), and the
normal part ``m_i g cos(a)`` as the total normal load. Level ground adds
exact zeros, so its results are bit-for-bit those of the level-only model.

Everything is scalar, SI, flat-array code: ``rhs`` and friends are compiled
with numba (``.py_func`` runs the same code as plain Python). ``rhs`` also
accepts complex128 ``x``, ``u``, ``dx`` and ``z`` (a second compiled
specialisation) for complex-step derivatives: branches compare real parts and
scratch arrays take the dtype of the arguments (see `atvsim.core.ground`).

The equations themselves, as a residual and its matrix, are in
`atvsim.core.residual` (``centrifugal``, ``load_moments_at``, ``residual``,
``system_matrix`` are importable from here too); this module assembles the
ground basis, solves for the unknowns and forms the state derivative, the load
margins and the contact series.
"""

from __future__ import annotations


import numpy as np

from . import params as P
from . import state as S
from ._jit import borrow, cos, inline, jit, sin
from .ground import BASIS_FRONT, BASIS_REAR, BASIS_TRACKS, N_AFFINE, N_BASIS  # noqa: F401  (N_BASIS re-exported)
from .ground import firm_wheel_load, soft_pressure, track_forces, track_forces_affine, unit_min_load_margin
from .kinematics import rear_velocity
from .linalg import lu_factor, lu_solve
from .residual import centrifugal, load_moments_at, residual, residual_cs, system_matrix, unit_block  # noqa: F401
from .slope import normal_gravity, slope_gravity
from .terradyn import TRACK_BASIS, soil_basis, soil_load_margin, soil_track_force, soil_track_shear, track_cover



@inline
def ground_basis(p, unit, vx, vy, w, vtl, vtr, cl, cr, out, o):
    """Ground force (Fx, Fy, Mz) of ``unit`` as an affine function of the load moments, into out[o:o+N_AFFINE].

    ``out[o:o+3]`` is the force at (Mx, My) = (0, 0), ``out[o+3:o+6]`` its
    derivative with respect to Mx and ``out[o+6:o+9]`` with respect to My
    (one pass over the contact, `atvsim.core.ground.track_forces_affine`).
    On soil the force depends on the belt speeds ``vtl``, ``vtr`` of the unit's tracks
    (m/s) and the per-track shear thrust goes to ``out[BASIS_TRACKS + TRACK_BASIS unit:]``
    (`atvsim.core.terradyn.soil_basis`; real part only: the soil law is not complex-step
    differentiable); ``cl``, ``cr`` are its tracks' covered fractions by a rut
    (`atvsim.core.terradyn.track_cover`).
    """
    m, _, _, L, _, n = unit_block(p, unit)
    kind = int(p[P.TERRAIN_KIND])
    if kind == P.TERRAIN_SOIL:
        soil_basis(p, unit, vx.real, vy.real, w.real, vtl.real, vtr.real, cl, cr, out, o,
                   BASIS_TRACKS + TRACK_BASIS * unit)
        return
    g, B = normal_gravity(p), p[P.B]
    cl, cn, eps = p[P.C_LAT], p[P.C_LON], p[P.EPS]
    a = track_forces_affine(kind, m, g, L, n, B, cl, cn, eps, vx, vy, w, 1.0)
    b = track_forces_affine(kind, m, g, L, n, B, cl, cn, eps, vx, vy, w, -1.0)
    for i in range(N_AFFINE):
        out[o + i] = a[i] + b[i]


@inline
def solve_small(a, o, b, n, piv, po):
    """Solve A y = b in place (LU with partial pivoting, `atvsim.core.linalg`); b holds y.

    ``A`` is the ``n x n`` matrix stored row by row at ``a[o:]``; ``piv[po:]``
    is scratch for ``n`` pivot rows. Returns False if the matrix is singular.
    """
    if not lu_factor(a, o, piv, po, n):
        return False
    lu_solve(a, o, piv, po, b, n)
    return True


@inline
def fill_basis(p, x, u, basis):
    """Ground-force basis of both units at state ``x`` and inputs ``u`` (the belt speeds on soil).

    ``basis`` holds `N_BASIS` floats (`BASIS_FIRM` off soil are enough: the rest is not written).
    """
    v1x, v1y, w1 = x[S.V1X], x[S.V1Y], x[S.W1]
    v2x, v2y, w2 = rear_velocity(v1x, v1y, w1, x[S.ALPHA], x[S.DALPHA], p[P.L1H], p[P.L2H])
    c1l = c1r = c2l = c2r = 0.0
    if int(p[P.TERRAIN_KIND]) == P.TERRAIN_SOIL:  # the belt speeds and ruts are read on soil only
        vl1, vr1, vl2, vr2 = u[S.VT1L].real, u[S.VT1R].real, u[S.VT2L].real, u[S.VT2R].real
        a, fx, fy, fw = x[S.ALPHA].real, v1x.real, v1y.real, w1.real
        c1l, c1r = track_cover(p, 0, 1.0, fx, fy, fw, a), track_cover(p, 0, -1.0, fx, fy, fw, a)
        c2l, c2r = track_cover(p, 1, 1.0, fx, fy, fw, a), track_cover(p, 1, -1.0, fx, fy, fw, a)
    else:
        vl1 = vr1 = vl2 = vr2 = 0.0
    ground_basis(p, 0, v1x, v1y, w1, vl1, vr1, c1l, c1r, basis, BASIS_FRONT)
    ground_basis(p, 1, v2x, v2y, w2, vl2, vr2, c2l, c2r, basis, BASIS_REAR)


@inline
def solve_unknowns_from_basis(p, x, u, mode, basis, z):
    """Solve the affine residual for ``z`` (6); returns False if singular."""
    ws = np.empty(WORKSPACE_SIZE, z.dtype)
    return solve_unknowns_ws(p, x, u, mode, basis, z, ws)


#: Scratch floats needed by `solve_unknowns_ws` (after an 18-float ground basis):
#: the 6x6 matrix (row by row, LU-factored after a solve), two residuals, six pivot rows.
# <generated layout workspace: python -m atvsim.core.layoutgen --write; do not edit>
# the scratch of solve_unknowns_ws (after the ground basis) (declared in atvsim.core.layout.WORKSPACE)
WS_MATRIX = 0  #: the 6x6 system matrix, row by row (LU-factored after a solve) (36 slots)
WS_R0 = 36  #: the residual at z = 0 (6 slots)
WS_R1 = 42  #: the second residual (6 slots)
WS_PIV = 48  #: the pivot rows (6 slots)
WORKSPACE_SIZE = 54  #: scratch floats of solve_unknowns_ws
# </generated layout workspace>
#: ``rhs_ws``'s scratch size (the ground basis, then the solve's scratch).
RHS_WS_SIZE = N_BASIS + WORKSPACE_SIZE


@inline
def solve_unknowns_ws(p, x, u, mode, basis, z, ws):
    """`solve_unknowns_from_basis` with caller-owned scratch ``ws`` (WORKSPACE_SIZE floats).

    The residual is affine in ``z``: its value at 0 (one residual evaluation)
    and its matrix, assembled column by column in closed form
    (`system_matrix`), give the 6x6 system; cos and sin of alpha are
    computed once.
    """
    return solve_unknowns_at(p, x, u, mode, basis, z, ws, 0)


@inline
def solve_unknowns_at(p, x, u, mode, basis, z, ws, o):
    """`solve_unknowns_ws` with its scratch at ``ws[o : o + WORKSPACE_SIZE]`` (no array views)."""
    n = S.N_UNKNOWN
    ca = cos(x[S.ALPHA])
    sa = sin(x[S.ALPHA])
    gr1x, gr1y, gr2x, gr2y = slope_gravity(p, x[S.THETA1], ca, sa)
    r0 = ws[o + WS_R0 : o + WS_R0 + n]
    for i in range(n):
        z[i] = 0.0
    residual_cs(p, x, u, z, mode, basis, ca, sa, gr1x, gr1y, gr2x, gr2y, r0)
    for i in range(n):
        z[i] = -r0[i]
    system_matrix(p, x, mode, basis, ca, sa, ws, o + WS_MATRIX)
    return solve_small(ws, o + WS_MATRIX, z, n, ws, o + WS_PIV)


@inline
def seven_evaluation_matrix(p, x, u, mode, basis, ca, sa, gr1x, gr1y, gr2x, gr2y, a, o, r0, r1, z):
    """The residual at 0 into ``r0`` and its matrix from seven evaluations, ``A[:, k] = residual(e_k) - r0``.

    Exact for the affine residual up to the cancellation of the subtraction
    (the assembly before `system_matrix`; kept as a test reference). The
    matrix goes row by row into ``a[o:]``; ``r1`` and ``z`` are scratch
    (``z`` is left at 0).
    """
    n = S.N_UNKNOWN
    for i in range(n):
        z[i] = 0.0
    residual_cs(p, x, u, z, mode, basis, ca, sa, gr1x, gr1y, gr2x, gr2y, r0)
    for k in range(n):
        z[k] = 1.0
        residual_cs(p, x, u, z, mode, basis, ca, sa, gr1x, gr1y, gr2x, gr2y, r1)
        z[k] = 0.0
        for i in range(n):
            a[o + i * n + k] = r1[i] - r0[i]


@inline
def solve_unknowns_ws_reference(p, x, u, mode, basis, z, ws):
    """`solve_unknowns_ws` with the matrix of `seven_evaluation_matrix` (a test reference)."""
    n = S.N_UNKNOWN
    r0 = ws[WS_R0 : WS_R0 + n]
    ca = cos(x[S.ALPHA])
    sa = sin(x[S.ALPHA])
    gr1x, gr1y, gr2x, gr2y = slope_gravity(p, x[S.THETA1], ca, sa)
    seven_evaluation_matrix(p, x, u, mode, basis, ca, sa, gr1x, gr1y, gr2x, gr2y, ws, WS_MATRIX, r0,
                            ws[WS_R1 : WS_R1 + n], z)
    for i in range(n):
        z[i] = -r0[i]
    return solve_small(ws, WS_MATRIX, z, n, ws, WS_PIV)


@jit
def system_matrices(p, x, u, mode, A_direct, A_seven):
    """Both assemblies of the 6x6 matrix at state ``x`` into (6, 6) arrays (tests):
    `system_matrix` and `seven_evaluation_matrix`."""
    n = S.N_UNKNOWN
    basis = np.empty(N_BASIS, x.dtype)
    fill_basis(p, x, u, basis)
    ca, sa = cos(x[S.ALPHA]), sin(x[S.ALPHA])
    gr1x, gr1y, gr2x, gr2y = slope_gravity(p, x[S.THETA1], ca, sa)
    a = np.empty(n * n, x.dtype)
    system_matrix(p, x, mode, basis, ca, sa, a, 0)
    b = np.empty(n * n, x.dtype)
    seven_evaluation_matrix(p, x, u, mode, basis, ca, sa, gr1x, gr1y, gr2x, gr2y, b, 0, np.empty(n, x.dtype),
                            np.empty(n, x.dtype), np.empty(n, x.dtype))
    for i in range(n):
        for k in range(n):
            A_direct[i, k] = a[i * n + k]
            A_seven[i, k] = b[i * n + k]


@jit
def solve_unknowns_reference(p, x, u, mode, z):
    """`solve_unknowns` with the seven-evaluation matrix (`solve_unknowns_ws_reference`; tests)."""
    basis = np.empty(N_BASIS, x.dtype)
    fill_basis(p, x, u, basis)
    ws = np.empty(WORKSPACE_SIZE, x.dtype)
    return solve_unknowns_ws_reference(p, x, u, mode, basis, z, ws)


@inline
def rhs_ws(p, x, u, mode, dx, z, ws):
    """`rhs` with caller-owned scratch ``ws`` (``RHS_WS_SIZE`` = N_BASIS + WORKSPACE_SIZE floats); no allocation.

    ``ws[0:N_BASIS]`` keeps the ground basis of this evaluation (the belt equations read it).
    """
    basis = ws[0:N_BASIS]
    fill_basis(p, x, u, basis)
    ok = solve_unknowns_at(p, x, u, mode, basis, z, ws, N_BASIS)
    state_derivative(p, x, u, mode, z, dx)
    dx[S.SPEED_ERROR_INTEGRAL] = 0.0
    return ok


@jit
def solve_unknowns(p, x, u, mode, z):
    """Accelerations, steer moment or ddalpha, and joint force at state ``x`` with inputs ``u``.

    Parameters
    ----------
    p : ndarray (MODEL_SIZE,)
        Flat model parameters (`atvsim.core.params`).
    x : ndarray (N_STATE,)
        State (`atvsim.core.state`).
    u : ndarray (N_INPUT,)
        Inputs: four thrusts (N), steer moment (N m, moment mode), ddalpha
        (rad/s^2, prescribed mode).
    mode : int
        ``MODE_MOMENT`` or ``MODE_PRESCRIBED``.
    z : ndarray (N_UNKNOWN,)
        Output: dv1x, dv1y (m/s^2), dw1 (rad/s^2), ddalpha (rad/s^2) or M (N m),
        joint force Fx, Fy on the front unit in its frame (N).

    Returns
    -------
    bool
        False if the linear system is singular.
    """
    basis = np.empty(N_BASIS, x.dtype)
    fill_basis(p, x, u, basis)
    return solve_unknowns_from_basis(p, x, u, mode, basis, z)



@jit
def solve_from_basis(p, x, u, mode, basis, z):
    """`solve_unknowns_from_basis` for Python callers (tests)."""
    return solve_unknowns_from_basis(p, x, u, mode, basis, z)


@inline
def state_derivative(p, x, u, mode, z, dx):
    """dx/dt from the state and the solved unknowns ``z``."""
    th1 = x[S.THETA1]
    v1x, v1y = x[S.V1X], x[S.V1Y]
    c, s = cos(th1), sin(th1)
    dx[S.X1] = v1x * c - v1y * s
    dx[S.Y1] = v1x * s + v1y * c
    dx[S.THETA1] = x[S.W1]
    dx[S.ALPHA] = x[S.DALPHA]
    dx[S.V1X] = z[S.DV1X]
    dx[S.V1Y] = z[S.DV1Y]
    dx[S.W1] = z[S.DW1]
    if mode == S.MODE_PRESCRIBED:
        dx[S.DALPHA] = u[S.DDALPHA]
    else:
        dx[S.DALPHA] = z[S.DDALPHA_OR_M]


@jit
def rhs(p, x, u, mode, dx, z):
    """State derivative ``dx`` (and unknowns ``z``) for state ``x`` and inputs ``u``.

    ``dx[SPEED_ERROR_INTEGRAL]`` is left at 0: drivers with state set it.
    Returns False if the linear system is singular.
    """
    ok = solve_unknowns(p, x, u, mode, z)
    state_derivative(p, x, u, mode, z, dx)
    dx[S.SPEED_ERROR_INTEGRAL] = 0.0
    return ok



@jit
def min_load_margin(p, x, z, mode, u):
    """Smallest load over both units relative to the mean (< 0: a wheel or track end lifts off)."""
    return load_margin_of(p, x, z, mode, u)


@inline
def load_margin_of(p, x, z, mode, u):
    """`min_load_margin`, inlined into compiled callers."""
    if mode == S.MODE_PRESCRIBED:
        ddalpha = u[S.DDALPHA]
    else:
        ddalpha = z[S.DDALPHA_OR_M]
    mx1, my1, mx2, my2, _, _, _, _ = load_moments_at(
        p, x, z[S.DV1X], z[S.DV1Y], z[S.DW1], ddalpha, z[S.JOINT_FX], z[S.JOINT_FY],
    )
    kind = int(p[P.TERRAIN_KIND])
    if kind == P.TERRAIN_SOIL:
        return min(soil_load_margin(p, 0, mx1.real, my1.real), soil_load_margin(p, 1, mx2.real, my2.real))
    m1, _, _, L1, _, n1 = unit_block(p, 0)
    m2, _, _, L2, _, n2 = unit_block(p, 1)
    gn = normal_gravity(p)
    a = unit_min_load_margin(kind, m1, gn, L1, n1, p[P.B], mx1, my1)
    b = unit_min_load_margin(kind, m2, gn, L2, n2, p[P.B], mx2, my2)
    return min(a, b)


@jit
def contact_series(p, XE, Z, DDA, forces, loads):
    """Per-track ground forces and contact loads at many solved states (output tables).

    Parameters
    ----------
    p : ndarray
        Model parameters (a built-in terrain; on soil use `contact_series_soil`).
    XE : ndarray (nt, N_STATE)
        Effective states; ``Z`` (nt, N_UNKNOWN) the solved unknowns; ``DDA`` (nt,) ddalpha.
    forces : ndarray (nt, 2, 2, 3)
        Output: (unit, side left/right, Fx Fy Mz) ground force on each track, body frame.
    loads : ndarray (nt, 2, 2, k)
        Output: firm ground, the load under each road wheel (front first), N; soft ground,
        the normal load per unit length at the front and rear track ends, N/m.
    """
    contact_rows(p, XE, Z, DDA, np.zeros((XE.shape[0], 4)), forces, loads)


@jit
def contact_series_soil(p, XE, Z, DDA, VT, forces, loads):
    """`contact_series` with the belt speeds ``VT`` (nt, 4: front-left ... rear-right, m/s) the soil needs."""
    contact_rows(p, XE, Z, DDA, VT, forces, loads)


@inline
def contact_rows(p, XE, Z, DDA, VT, forces, loads):
    """The rows of `contact_series`.

    Parameters
    ----------
    p : ndarray
        Model parameters (a built-in terrain).
    XE : ndarray (nt, N_STATE)
        Effective states; ``Z`` (nt, N_UNKNOWN) the solved unknowns; ``DDA`` (nt,) ddalpha.
    VT : ndarray (nt, 4)
        Belt speeds (front-left, front-right, rear-left, rear-right), m/s (read on soil only).
    forces : ndarray (nt, 2, 2, 3)
        Output: (unit, side left/right, Fx Fy Mz) ground force on each track, body frame.
    loads : ndarray (nt, 2, 2, k)
        Output: firm ground and soil with the road-wheel load model, the load under each road
        wheel (front first), N; soft ground and the other soil models, the normal load per unit
        length at the front and rear track ends, N/m.
    """
    p, XE = borrow(p), borrow(XE)  # no reference counting in the calls below
    kind = int(p[P.TERRAIN_KIND])
    wheels = kind == P.TERRAIN_FIRM or (kind == P.TERRAIN_SOIL and int(p[P.SOIL_PRESSURE]) == 2)
    g, B = normal_gravity(p), p[P.B]
    cl, cn, eps = p[P.C_LAT], p[P.C_LON], p[P.EPS]
    for i in range(XE.shape[0]):
        x = XE[i]
        mx1, my1, mx2, my2, _, _, _, _ = load_moments_at(
            p, x, Z[i, S.DV1X], Z[i, S.DV1Y], Z[i, S.DW1], DDA[i], Z[i, S.JOINT_FX], Z[i, S.JOINT_FY])
        v2x, v2y, w2 = rear_velocity(x[S.V1X], x[S.V1Y], x[S.W1], x[S.ALPHA], x[S.DALPHA], p[P.L1H], p[P.L2H])
        for unit in range(2):
            m, _, _, L, _, n = unit_block(p, unit)
            if unit == 0:
                vx, vy, w, Mx, My = x[S.V1X], x[S.V1Y], x[S.W1], mx1, my1
            else:
                vx, vy, w, Mx, My = v2x, v2y, w2, mx2, my2
            for j in range(2):
                side = 1.0 if j == 0 else -1.0
                if kind == P.TERRAIN_SOIL:
                    cov = track_cover(p, unit, side, x[S.V1X], x[S.V1Y], x[S.W1], x[S.ALPHA])
                    fx, fy, mz = soil_track_force(p, unit, vx, vy, w, VT[i, 2 * unit + j], side, Mx, My, cov)
                else:
                    fx, fy, mz = track_forces(kind, m, g, L, n, B, cl, cn, eps, vx, vy, w, Mx, My, side)
                forces[i, unit, j, 0] = fx
                forces[i, unit, j, 1] = fy
                forces[i, unit, j, 2] = mz
                if wheels:
                    for k in range(int(n + 0.5)):
                        loads[i, unit, j, k] = firm_wheel_load(m, g, L, n, B, Mx, My, side, k)
                else:
                    p0, p1 = soft_pressure(m, g, L, B, Mx, My, side)
                    if kind == P.TERRAIN_SOIL and int(p[P.SOIL_PRESSURE]) == 0:
                        p1 = 0.0  # uniform along the track
                    loads[i, unit, j, 0] = p0 + p1 * L / 2
                    loads[i, unit, j, 1] = p0 - p1 * L / 2


def unified_form(p, x):
    """The unified matrix form (34)-(35) at state ``x`` (moment mode).

    ``A @ [dv1x, dv1y, ddtheta1, ddalpha] = T + B @ [F1L, F1R, F2L, F2R, M]``.
    The joint force is eliminated with the front unit's two Newton equations;
    the four rows are then the front Euler, rear Newton x, rear Newton y and
    rear Euler equations. Thrust columns are left/right (the paper's
    inside/outside is left/right for alpha > 0).

    Returns
    -------
    A : ndarray (4, 4)
    T : ndarray (4,)
    B : ndarray (4, 5)
    """
    basis = np.empty(N_BASIS)
    u0 = np.zeros(S.N_INPUT)
    fill_basis(p, x, u0, basis)
    n = S.N_UNKNOWN
    zero = np.zeros(n)
    r00 = np.empty(n)
    residual(p, x, u0, zero, S.MODE_MOMENT, basis, r00)
    J = np.empty((n, n))
    K = np.empty((n, 5))
    r = np.empty(n)
    for k in range(n):
        z = zero.copy()
        z[k] = 1.0
        residual(p, x, u0, z, S.MODE_MOMENT, basis, r)
        J[:, k] = r - r00
    for k, idx in enumerate((S.T1L, S.T1R, S.T2L, S.T2R, S.STEER_MOMENT)):
        u = u0.copy()
        u[idx] = 1.0
        residual(p, x, u, zero, S.MODE_MOMENT, basis, r)
        K[:, k] = r - r00
    E = [0, 1]
    R = [2, 3, 4, 5]
    q = [S.DV1X, S.DV1Y, S.DW1, S.DDALPHA_OR_M]
    F = [S.JOINT_FX, S.JOINT_FY]
    Sm = J[np.ix_(R, F)] @ np.linalg.inv(J[np.ix_(E, F)])
    A = J[np.ix_(R, q)] - Sm @ J[np.ix_(E, q)]
    T = -(r00[R] - Sm @ r00[E])
    Bm = -(K[R, :] - Sm @ K[E, :])
    return A, T, Bm


@jit
def soil_track_thrusts(p, x, u, mode, z, out):
    """Shear thrust F_x (N) of the four tracks (front-left, front-right, rear-left, rear-right) at a solved point.

    ``x`` the effective state, ``u`` the inputs (belt speeds), ``z`` the solved unknowns of
    `solve_unknowns`; soil only (`atvsim.core.terradyn.soil_track_shear` at the solved load moments).
    """
    dda = u[S.DDALPHA] if mode == S.MODE_PRESCRIBED else z[S.DDALPHA_OR_M]
    mx1, my1, mx2, my2, _, _, _, _ = load_moments_at(p, x, z[S.DV1X], z[S.DV1Y], z[S.DW1], dda,
                                                     z[S.JOINT_FX], z[S.JOINT_FY])
    v2x, v2y, w2 = rear_velocity(x[S.V1X], x[S.V1Y], x[S.W1], x[S.ALPHA], x[S.DALPHA], p[P.L1H], p[P.L2H])
    for k in range(S.N_TRACKS):
        side = 1.0 if k % S.TRACKS_PER_UNIT == 0 else -1.0
        if k < 2:
            vx, vy, w, mx, my = x[S.V1X], x[S.V1Y], x[S.W1], mx1, my1
        else:
            vx, vy, w, mx, my = v2x, v2y, w2, mx2, my2
        out[k] = soil_track_shear(p, k // S.TRACKS_PER_UNIT, vx, vy, w, u[S.VT1L + k], side, mx, my)[0]
