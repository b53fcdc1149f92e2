"""The six Newton-Euler equations as a residual affine in the unknowns, and its matrix in closed form.

The equations of `atvsim.core.dynamics` (docs/theory.md, "Equations of
motion"): Newton x, y and Euler for each unit, each ``inertia term - applied
forces``, with the loads transferred by the actual inertial and joint forces
(`load_moments_at`), and the paper formulation's departures (its centrifugal
force, its moments about the ICR). The residual is affine in the unknowns
``z = [dv1x, dv1y, dw1, ddalpha or M, Fx, Fy]``; `system_matrix` is its matrix.
Everything accepts complex ``x`` and ``z`` (complex-step derivatives; branches
compare real parts).
"""

from __future__ import annotations

from . import params as P
from . import state as S
from ._jit import cos, inline, sin
from .ground import (AF_FX, AF_FX_MX, AF_FX_MY, AF_FY, AF_FY_MX, AF_FY_MY, AF_MZ, AF_MZ_MX, AF_MZ_MY, BASIS_FRONT,
                     BASIS_REAR, rmax, rmin)
from .slope import slope_gravity

__all__ = ["unit_block", "load_moments_at", "load_moments_cs", "centrifugal", "icr_offset", "residual",
           "residual_cs", "system_matrix"]


@inline
def unit_block(p, unit):
    """(m, I, LH, L, h, n) of unit 0 (front) or 1 (rear) from the flat parameter array."""
    o = unit * P.UNIT_STRIDE
    return p[o + P.M1], p[o + P.I1Z], p[o + P.L1H], p[o + P.L1], p[o + P.H1C], p[o + P.N1]


@inline
def load_moments_at(p, x, dv1x, dv1y, dw1, ddalpha, fx, fy):
    """Roll and pitch moments (Mx1, My1, Mx2, My2) of the forces at height at state ``x``, N m.

    Inertial force -m a and (on a slope) the weight's in-plane part m g_r at
    the CG height, joint force at hH (F on the front unit, -F rotated into the
    rear frame on the rear unit). Also returns the body accelerations
    (a1x, a1y, a2x, a2y). Alpha and its rate are taken from ``x`` (the
    effective state in prescribed mode).
    """
    ca, sa = cos(x[S.ALPHA]), sin(x[S.ALPHA])
    gr1x, gr1y, gr2x, gr2y = slope_gravity(p, x[S.THETA1], ca, sa)
    return load_moments_cs(p, x[S.V1X], x[S.V1Y], x[S.W1], ca, sa, x[S.DALPHA], dv1x, dv1y, dw1, ddalpha, fx, fy,
                           gr1x, gr1y, gr2x, gr2y)


@inline
def load_moments_cs(p, v1x, v1y, w1, ca, sa, dalpha, dv1x, dv1y, dw1, ddalpha, fx, fy, gr1x, gr1y, gr2x, gr2y):
    """`load_moments_at` with ``cos(alpha), sin(alpha)`` and the in-plane gravity of each unit given.

    ``gr1x, gr1y`` (front frame) and ``gr2x, gr2y`` (rear frame), m/s^2, from
    `atvsim.core.slope.slope_gravity`; the weight's in-plane part
    ``m g_r`` acts at the CG height like the inertial force.
    """
    m1, _, L1H, _, h1, _ = unit_block(p, 0)
    m2, _, L2H, _, h2, _ = unit_block(p, 1)
    hH = p[P.HH]
    a1x = dv1x - w1 * v1y
    a1y = dv1y + w1 * v1x
    # rear CG acceleration, eq. (5): the joint's acceleration on the front body, rotated by alpha,
    # carried to the rear CG (w2 = w1 - dalpha, dw2 = dw1 - ddalpha)
    ahx = a1x + w1 * w1 * L1H
    ahy = a1y - dw1 * L1H
    w2 = w1 - dalpha
    a2x = ahx * ca - ahy * sa + w2 * w2 * L2H
    a2y = ahx * sa + ahy * ca - (dw1 - ddalpha) * L2H
    f2x = -(ca * fx - sa * fy)
    f2y = -(sa * fx + ca * fy)
    # the force at the CG height: the inertial force -m a (consistent), or the paper's centrifugal force
    if p[P.PAPER_CENTRIFUGAL_LOADS] > 0.5:
        q1x, q1y, q2x, q2y = centrifugal(p, v1x, v1y, w1, ca, sa, dalpha, dv1x, dv1y, a2x, a2y)
    else:
        q1x, q1y, q2x, q2y = -m1 * a1x, -m1 * a1y, -m2 * a2x, -m2 * a2y
    # the weight's in-plane part at the CG height (exact zeros on level ground)
    q1x += m1 * gr1x
    q1y += m1 * gr1y
    q2x += m2 * gr2x
    q2y += m2 * gr2y
    mx1 = h1 * q1y + hH * fy
    my1 = h1 * q1x + hH * fx
    mx2 = h2 * q2y + hH * f2y
    my2 = h2 * q2x + hH * f2x
    return mx1, my1, mx2, my2, a1x, a1y, a2x, a2y


@inline
def centrifugal(p, v1x, v1y, w1, ca, sa, dalpha, dv1x, dv1y, a2x, a2y):
    """The paper's centrifugal forces (32), F_ic = m_i v_i^2 / R_i, in each unit's frame, N.

    With R_i = v_i / (d phi_i / dt) from (11) and ``d phi/dt = w + d beta/dt``,
    ``d beta/dt = (dv_y v_x - v_y dv_x) / v^2`` (7): the force points away from
    the turning centre, ``F_c = m (d phi/dt) (v_y, -v_x)``. It is affine in the
    accelerations, so the equations stay linear in the unknowns. (It equals
    minus m times the normal part of the acceleration: adding it to m a = F
    counts the centripetal term twice: docs/theory.md, "The paper's formulation".)

    Returns
    -------
    c1x, c1y, c2x, c2y : float
    """
    m1, _, L1H, _, _, _ = unit_block(p, 0)
    m2, _, L2H, _, _, _ = unit_block(p, 1)
    s1 = v1x * v1x + v1y * v1y
    phi1 = w1 + ((dv1y * v1x - v1y * dv1x) / s1 if s1.real > 0.0 else 0.0)
    vhy = v1y - w1 * L1H
    w2 = w1 - dalpha
    v2x = v1x * ca - vhy * sa
    v2y = v1x * sa + vhy * ca - w2 * L2H
    dv2x = a2x + w2 * v2y
    dv2y = a2y - w2 * v2x
    s2 = v2x * v2x + v2y * v2y
    phi2 = w2 + ((dv2y * v2x - v2y * dv2x) / s2 if s2.real > 0.0 else 0.0)
    return m1 * phi1 * v1y, -m1 * phi1 * v1x, m2 * phi2 * v2y, -m2 * phi2 * v2x


@inline
def icr_offset(vy, w, L):
    """The paper's moment point: the ICR offset D = -v_y / w (9), kept within the contact [-L/2, L/2]
    (the paper splits the contact at D, (19), (25)); 0 when not yawing."""
    if w == 0.0:
        return 0.0
    d = -vy / w
    return rmin(rmax(d, -0.5 * L), 0.5 * L)


@inline
def residual(p, x, u, z, mode, basis, out):
    """The six Newton-Euler residuals for unknowns ``z`` (see the module docstring).

    Rows: front Newton x, front Newton y, front Euler (about CG1), rear Newton x,
    rear Newton y, rear Euler (about CG2); each ``inertia term - applied forces``.
    """
    ca, sa = cos(x[S.ALPHA]), sin(x[S.ALPHA])
    gr1x, gr1y, gr2x, gr2y = slope_gravity(p, x[S.THETA1], ca, sa)
    residual_cs(p, x, u, z, mode, basis, ca, sa, gr1x, gr1y, gr2x, gr2y, out)


@inline
def residual_cs(p, x, u, z, mode, basis, ca, sa, gr1x, gr1y, gr2x, gr2y, out):
    """`residual` with ``cos(alpha), sin(alpha)`` and the in-plane gravity (m/s^2) of each unit given.

    The weight's in-plane part ``m_i (gr_ix, gr_iy)`` acts at each CG (no yaw
    moment about it; about the paper's ICR moment point it has the arm D_i).
    """
    m1, I1, L1H, _, _, _ = unit_block(p, 0)
    m2, I2, L2H, _, _, _ = unit_block(p, 1)
    hb = 0.5 * p[P.B]
    v1x, v1y, w1 = x[S.V1X], x[S.V1Y], x[S.W1]
    dalpha = x[S.DALPHA]
    dv1x, dv1y, dw1 = z[S.DV1X], z[S.DV1Y], z[S.DW1]
    if mode == S.MODE_PRESCRIBED:
        ddalpha = u[S.DDALPHA]
        msteer = z[S.DDALPHA_OR_M]
    else:
        ddalpha = z[S.DDALPHA_OR_M]
        msteer = u[S.STEER_MOMENT]
    fx, fy = z[S.JOINT_FX], z[S.JOINT_FY]
    mx1, my1, mx2, my2, a1x, a1y, a2x, a2y = load_moments_cs(
        p, v1x, v1y, w1, ca, sa, dalpha, dv1x, dv1y, dw1, ddalpha, fx, fy, gr1x, gr1y, gr2x, gr2y
    )
    f2x = -(ca * fx - sa * fy)
    f2y = -(sa * fx + ca * fy)
    g1x = basis[BASIS_FRONT + AF_FX] + mx1 * basis[BASIS_FRONT + AF_FX_MX] + my1 * basis[BASIS_FRONT + AF_FX_MY]
    g1y = basis[BASIS_FRONT + AF_FY] + mx1 * basis[BASIS_FRONT + AF_FY_MX] + my1 * basis[BASIS_FRONT + AF_FY_MY]
    g1z = basis[BASIS_FRONT + AF_MZ] + mx1 * basis[BASIS_FRONT + AF_MZ_MX] + my1 * basis[BASIS_FRONT + AF_MZ_MY]
    g2x = basis[BASIS_REAR + AF_FX] + mx2 * basis[BASIS_REAR + AF_FX_MX] + my2 * basis[BASIS_REAR + AF_FX_MY]
    g2y = basis[BASIS_REAR + AF_FY] + mx2 * basis[BASIS_REAR + AF_FY_MX] + my2 * basis[BASIS_REAR + AF_FY_MY]
    g2z = basis[BASIS_REAR + AF_MZ] + mx2 * basis[BASIS_REAR + AF_MZ_MX] + my2 * basis[BASIS_REAR + AF_MZ_MY]
    c1x = c1y = c2x = c2y = 0.0
    if p[P.PAPER_CENTRIFUGAL] > 0.5:  # (26), (27), (29), (30) as printed: F_ic added to m a = F
        c1x, c1y, c2x, c2y = centrifugal(p, v1x, v1y, w1, ca, sa, dalpha, dv1x, dv1y, a2x, a2y)
    d1 = d2 = 0.0
    if p[P.PAPER_ICR_MOMENTS] > 0.5:  # (28), (31): moments about the ICR (D_i, 0), inertia I_iz
        d1 = icr_offset(v1y, w1, p[P.L1])
        w2 = w1 - dalpha
        v2y = v1x * sa + (v1y - w1 * L1H) * ca - w2 * L2H
        d2 = icr_offset(v2y, w2, p[P.L2])
    # weight terms are appended last: on level ground they add exact zeros (bit-for-bit level results)
    w1x, w1y, w2x, w2y = m1 * gr1x, m1 * gr1y, m2 * gr2x, m2 * gr2y
    out[S.EQ_FRONT_X] = m1 * a1x - (g1x + u[S.T1L] + u[S.T1R] + fx + c1x + w1x)
    out[S.EQ_FRONT_Y] = m1 * a1y - (g1y + fy + c1y + w1y)
    out[S.EQ_FRONT_YAW] = I1 * dw1 - (g1z - d1 * g1y + hb * (u[S.T1R] - u[S.T1L]) - (L1H + d1) * fy - d1 * c1y + msteer
                         - d1 * w1y)
    out[S.EQ_REAR_X] = m2 * a2x - (g2x + u[S.T2L] + u[S.T2R] + f2x + c2x + w2x)
    out[S.EQ_REAR_Y] = m2 * a2y - (g2y + f2y + c2y + w2y)
    out[S.EQ_REAR_YAW] = I2 * (dw1 - ddalpha) - (g2z - d2 * g2y + hb * (u[S.T2R] - u[S.T2L]) + (L2H - d2) * f2y
                                    - d2 * c2y - msteer - d2 * w2y)


@inline
def system_matrix(p, x, mode, basis, ca, sa, a, o):
    """The matrix of the affine residual, ``A[i, k] = d residual_i / d z_k``, in closed form, into ``a[o + n i + k]`` (``n = N_UNKNOWN``).

    Column ``k`` is the residual's linear part (`residual_cs` without the
    terms that do not depend on ``z``: velocity products, thrusts, the ground
    force at zero load moments, gravity) along the unit vector ``e_k``,
    propagated through the same relations: the body accelerations, the joint
    force in the rear frame, the load moments (the inertial force at the CG
    height, or the paper's centrifugal force), the ground forces' load
    derivatives (``basis[3:9]``, ``basis[12:18]``) and, in the paper
    formulation, the centrifugal force in the equations and the ICR moment
    arms. Equal to the difference of two residual evaluations
    (`seven_evaluation_matrix`) to rounding, without its cancellation.
    """
    m1, I1, L1H, _, h1, _ = unit_block(p, 0)
    m2, I2, L2H, _, h2, _ = unit_block(p, 1)
    hH = p[P.HH]
    v1x, v1y, w1 = x[S.V1X], x[S.V1Y], x[S.W1]
    dalpha = x[S.DALPHA]
    w2 = w1 - dalpha
    vhy = v1y - w1 * L1H
    v2x = v1x * ca - vhy * sa
    v2y = v1x * sa + vhy * ca - w2 * L2H
    # d(phi_i)/d(a) of the paper's centrifugal force: phi_i = w_i + (dv_y v_x - v_y dv_x) / v^2
    s1 = v1x * v1x + v1y * v1y
    s2 = v2x * v2x + v2y * v2y
    k1x = k1y = k2x = k2y = 0.0 * v1x
    if s1.real > 0.0:
        k1x, k1y = -v1y / s1, v1x / s1
    if s2.real > 0.0:
        k2x, k2y = -v2y / s2, v2x / s2
    cen_loads = p[P.PAPER_CENTRIFUGAL_LOADS] > 0.5
    cen = p[P.PAPER_CENTRIFUGAL] > 0.5
    d1 = d2 = 0.0 * v1x
    if p[P.PAPER_ICR_MOMENTS] > 0.5:
        d1 = icr_offset(v1y, w1, p[P.L1])
        d2 = icr_offset(v2y, w2, p[P.L2])
    prescribed = mode == S.MODE_PRESCRIBED
    n = S.N_UNKNOWN
    for k in range(n):
        # the unit direction e_k in the primitive unknowns
        e_dv1x = 1.0 if k == S.DV1X else 0.0
        e_dv1y = 1.0 if k == S.DV1Y else 0.0
        e_dw1 = 1.0 if k == S.DW1 else 0.0
        e_z3 = 1.0 if k == S.DDALPHA_OR_M else 0.0
        e_dda = 0.0 if prescribed else e_z3
        e_ms = e_z3 if prescribed else 0.0
        e_fx = 1.0 if k == S.JOINT_FX else 0.0
        e_fy = 1.0 if k == S.JOINT_FY else 0.0
        # body accelerations (3)-(5), joint force on the rear unit
        a1x, a1y = e_dv1x, e_dv1y
        ahy = a1y - e_dw1 * L1H
        a2x = a1x * ca - ahy * sa
        a2y = a1x * sa + ahy * ca - (e_dw1 - e_dda) * L2H
        f2x = -(ca * e_fx - sa * e_fy)
        f2y = -(sa * e_fx + ca * e_fy)
        # the paper's centrifugal force along e_k (its linear part: through d(beta)/dt)
        p1 = k1x * a1x + k1y * a1y
        p2 = k2x * a2x + k2y * a2y
        c1x, c1y, c2x, c2y = m1 * p1 * v1y, -m1 * p1 * v1x, m2 * p2 * v2y, -m2 * p2 * v2x
        if cen_loads:
            q1x, q1y, q2x, q2y = c1x, c1y, c2x, c2y
        else:
            q1x, q1y, q2x, q2y = -m1 * a1x, -m1 * a1y, -m2 * a2x, -m2 * a2y
        mx1 = h1 * q1y + hH * e_fy
        my1 = h1 * q1x + hH * e_fx
        mx2 = h2 * q2y + hH * f2y
        my2 = h2 * q2x + hH * f2x
        g1x = mx1 * basis[BASIS_FRONT + AF_FX_MX] + my1 * basis[BASIS_FRONT + AF_FX_MY]
        g1y = mx1 * basis[BASIS_FRONT + AF_FY_MX] + my1 * basis[BASIS_FRONT + AF_FY_MY]
        g1z = mx1 * basis[BASIS_FRONT + AF_MZ_MX] + my1 * basis[BASIS_FRONT + AF_MZ_MY]
        g2x = mx2 * basis[BASIS_REAR + AF_FX_MX] + my2 * basis[BASIS_REAR + AF_FX_MY]
        g2y = mx2 * basis[BASIS_REAR + AF_FY_MX] + my2 * basis[BASIS_REAR + AF_FY_MY]
        g2z = mx2 * basis[BASIS_REAR + AF_MZ_MX] + my2 * basis[BASIS_REAR + AF_MZ_MY]
        if not cen:
            c1x = c1y = c2x = c2y = 0.0 * v1x
        a[o + S.EQ_FRONT_X * n + k] = m1 * a1x - (g1x + e_fx + c1x)
        a[o + S.EQ_FRONT_Y * n + k] = m1 * a1y - (g1y + e_fy + c1y)
        a[o + S.EQ_FRONT_YAW * n + k] = I1 * e_dw1 - (g1z - d1 * g1y - (L1H + d1) * e_fy - d1 * c1y + e_ms)
        a[o + S.EQ_REAR_X * n + k] = m2 * a2x - (g2x + f2x + c2x)
        a[o + S.EQ_REAR_Y * n + k] = m2 * a2y - (g2y + f2y + c2y)
        a[o + S.EQ_REAR_YAW * n + k] = I2 * (e_dw1 - e_dda) - (g2z - d2 * g2y + (L2H - d2) * f2y - d2 * c2y - e_ms)
