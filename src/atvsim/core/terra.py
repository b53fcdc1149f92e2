"""Terramechanics of one track: Bekker sinkage and compaction, Janosi-Hanamoto shear.

Units-free, scalar, allocation-free code that numba compiles inline (see
`atvsim.core._jit`); called from Python it is plain Python. SI units inside:
pressures and the moduli in N and m (``k_c`` in N/m^(n+1), ``k_phi`` in
N/m^(n+2), ``c`` in Pa), angles as ``tan(phi)``; the outer layer converts the
kN, kPa and degrees of the soil tables.

Conventions (body axes of the unit, ISO 8855): x forward, y left; a track's
contact runs from x = -L/2 to +L/2 at y = side B/2 (side +1 left, -1 right).
The ground run of the belt moves rearward relative to the body at the belt
speed ``vt`` (``vt = r * omega_sprocket``). The sliding velocity of the belt
element at (x, y) over the ground is

    u = (vx - w y - vt,  vy + w x)

The element entered the contact at the front ``x_e = +L/2`` when ``vt > 0``
(at the rear, ``-L/2``, when ``vt < 0``) a time ``t = (x_e - x) / vt`` ago.
Its shear displacement, in body axes with the rotation of the axes during the
contact time neglected (quasi-steady shear, the current velocities held):

    j_x = (vx - w y - vt) t,   j_y = t (vy + w (x_e + x) / 2)

or, in ground-fixed axes (Wong and Chiang 2001), the exact displacement of the
element relative to the ground point it first touched for constant body
velocities (`SHEAR_GROUND`). The ground's shear stress on the belt is the
Janosi-Hanamoto law against the sliding direction,

    tau = -(c + p tan(phi)) (1 - exp(-|j| / K)) u / |u|

(zero where u = 0; ``K = 0`` is Coulomb friction, ``vt = 0`` full shear).
Its integral over the contact, with the normal load per unit length p_l(x)
of the load model, gives the track's Fx, Fy and Mz about the CG:

    F = integral of (b c + p_l(x) tan(phi)) g(x) d(x) dx,   g = 1 - exp(-|j|/K), d = -u/|u|

g and d depend on velocities only and p_l is affine in the load moments Mx, My,
so F is exactly affine in (Mx, My). Load models (``pressure``):

- `PRESSURE_UNIFORM`: p_l = m g / (2L) + side Mx / (L B), uniform along the
  track, with the lateral load transfer but no pitch transfer;
- `PRESSURE_LINEAR`: p_l = m g / (2L) + side Mx / (L B) + 6 My x / L^3 (the soft
  ground load model of `atvsim.core.ground`);
- `PRESSURE_ROAD_WHEELS`: the friction part concentrated under the n road
  wheels with the loads of the firm model (`atvsim.core.ground.firm_wheel_load`);
  cohesion acts over the whole contact area.

Compaction resistance (Bekker, with soil memory): `atvsim.core.compaction`.

Quadrature: the contact is split where the integrand is not smooth or varies
steeply: at x = D = -vy/w (u_y changes sign), at D +- 3 |u_x / w| (the width
of the turn of the sliding direction), where j_y = 0 (|j| has a kink when
u_x = 0), and at 4 K |vt| / |u(x_e)| behind the entry (the boundary layer of
the exponential). Each piece gets an n-point Gauss-Legendre rule mapped by the
smoothstep ``x = 3 s^2 - 2 s^3``, which clusters nodes at both ends
(`contact_rule`).
"""

from __future__ import annotations

import math


from ._jit import inline, stack_array
from .compaction import (bekker_modulus, compaction_affine_from, compaction_linearised, compaction_resistance,
                         sinkage, track_compaction_affine)
from .ground import (AF_FX, AF_FX_MX, AF_FX_MY, AF_FY, AF_FY_MX, AF_FY_MY, AF_MZ, AF_MZ_MX, AF_MZ_MY, add_wheel,
                     firm_wheel_load, wheel_weights)
from .quadrature import MAX_ORDER, RULE_S, RULE_W, contact_rule, gauss_legendre, order_rule, rule_tables

#: Load model: uniform along each track (lateral transfer only).
PRESSURE_UNIFORM = 0
#: Load model: linear along each track (lateral and pitch transfer), as soft ground.
PRESSURE_LINEAR = 1
#: Load model: friction concentrated under the road wheels, as firm ground.
PRESSURE_ROAD_WHEELS = 2

#: Shear displacement in body axes (rotation of the axes during contact neglected).
SHEAR_BODY = 0
#: Shear displacement in ground-fixed axes (Wong and Chiang), exact for constant velocities.
SHEAR_GROUND = 1

#: Default number of Gauss-Legendre points per piece of the contact.
DEFAULT_ORDER = 12

#: Boundary-layer split: this many decay lengths K |vt| / |u(x_e)| behind the entry.
_BL_LENGTHS = 4.0
#: Direction-turn split: D +- this many |u_x / w|.
_TURN_WIDTHS = 3.0

#: Nodes queued for the vectorised body-axes loop (`_moments_body`): all pieces (at most 6) of a rule of
#: `MAX_ORDER` nodes.
_QUEUE = 6 * MAX_ORDER
#: The queue is padded to a multiple of this many nodes (zero weights), the width of the vector loop.
_LANES = 8
#: Scratch floats of `_moments_body`: per queued node its position and weight, force components and x.
_SCRATCH = 5 * _QUEUE

#: ln 2 in two parts (Cody and Waite): ``k * _LN2_HI`` is exact for ``|k| < 2^11``.
_LN2_HI = 6.93145751953125e-1
_LN2_LO = 1.42860682030941723212e-6
_LOG2E = 1.4426950408889634
#: exp(r) ~ sum c[i] r^i on |r| <= 1.0002 ln 2 / 2 (`exp_neg`): the degree-11 Chebyshev fit of mpmath
#: (``chebyfit``, 40 digits), largest absolute error 3.2e-18, coefficients rounded to double; c[0] = c[1] = 1.
_EXP_POLY = (1.0, 1.0, 0.5000000000000019, 0.1666666666666668, 0.04166666666648781, 0.008333333333319579,
             0.001388888895239097, 0.00019841269890105706, 2.4801485400781884e-05, 2.755724085587135e-06,
             2.7632669807530295e-07, 2.5110060804838346e-08)
#: Above this argument ``exp_neg`` returns exp(-40) = 4.2e-18: below half an ulp of 1, so ``1 - exp_neg(z)``
#: is exactly 1, as ``1 - exp(-z)`` is for every z above 37.5.
_EXP_NEG_CLAMP = 40.0


# ---------------------------------------------------------------------------------------------------------------
# Janosi-Hanamoto: closed form for straight running under uniform pressure
# ---------------------------------------------------------------------------------------------------------------

@inline
def thrust_closed_form(A, c, W, tanphi, K, L, i):
    """Thrust (N) of a track in straight running at slip ``i``, uniform pressure (Janosi-Hanamoto).

    ``F = (A c + W tan(phi)) [1 - K / (i L) (1 - exp(-i L / K))]`` (Wong, Theory of Ground
    Vehicles), for ``i < 0`` (skid) the same with ``|i|`` and the sign of ``i``;
    ``F = 0`` at ``i = 0``; ``K = 0`` is Coulomb friction.

    Parameters
    ----------
    A : float
        Contact area b L, m^2.
    c : float
        Cohesion, Pa.
    W : float
        Normal load of the track, N.
    tanphi : float
        tan of the angle of internal shearing resistance.
    K : float
        Shear deformation modulus, m.
    L : float
        Contact length, m.
    i : float
        Slip ``1 - v / vt``.
    """
    if i == 0.0:
        return 0.0
    fmax = A * c + W * tanphi
    sg = 1.0 if i > 0.0 else -1.0
    if K == 0.0:
        return sg * fmax
    a = abs(i) * L / K
    return sg * fmax * (1.0 + math.expm1(-a) / a)


# ---------------------------------------------------------------------------------------------------------------
# Shear stress direction and mobilisation at one point of the contact
# ---------------------------------------------------------------------------------------------------------------

@inline
def exp_neg(z):
    """``exp(-z)`` for ``z >= 0`` without a library call, so that a loop over it vectorises (no SVML here).

    Range reduction ``z = k ln 2 - r`` (k the nearest integer, ln 2 in two parts, ``|r| <= ln 2 / 2``),
    the polynomial `_EXP_POLY` of degree 11 for ``exp(r)`` (absolute error 3.2e-18 on that range),
    evaluated as ``1 + (r + r^2 t(r))`` with the tail t by Estrin's scheme (a short dependency
    chain), and the exact scaling by ``2^-k`` (an integer power of two, converted exactly). Within
    1 ulp of the exact value for 0 <= z <= 40 (tests: against a 50-digit reference and
    ``math.exp``). Above 40 (``inf`` included) it returns exp(-40) = 4.2e-18, which leaves
    ``1 - exp_neg(z)`` exactly 1, as ``1 - exp(-z)`` rounds to 1 for every z above 37.5; NaN gives NaN.
    Not for negative z (the reduction takes k >= 0; the contact's z = |j| / K is never negative).
    """
    zc = z if z < _EXP_NEG_CLAMP else _EXP_NEG_CLAMP  # NaN -> the clamp here, NaN again at the end
    k = int(zc * _LOG2E + 0.5)
    fk = float(k)
    r = (fk * _LN2_HI - zc) + fk * _LN2_LO  # -(z - k ln 2)
    c = _EXP_POLY
    r2 = r * r
    r4 = r2 * r2
    t = (c[2] + c[3] * r + (c[4] + c[5] * r) * r2) \
        + ((c[6] + c[7] * r + (c[8] + c[9] * r) * r2) + (c[10] + c[11] * r) * r4) * r4
    e = (1.0 + (r + r2 * t)) * (float(1 << (62 - k)) * 2.168404344971009e-19)  # 2^(62 - k) 2^-62, k <= 58
    return e if z == z else z


@inline
def shear_displacement(mode, vt, ux, vy, w, xe, x):
    """Shear displacement (jx, jy) (m) of the belt element now at ``x``, body axes; ``inf`` for vt = 0.

    ``mode`` `SHEAR_BODY`: rotation of the axes during the contact neglected;
    `SHEAR_GROUND`: ground-fixed displacement since the element touched down, for
    constant (vx, vy, w), expressed in the current body axes.
    """
    if vt == 0.0:
        return math.inf, math.inf
    t = (xe - x) / vt
    if mode == SHEAR_BODY:
        return ux * t, t * (vy + w * 0.5 * (xe + x))
    if not t < 1e300:
        return math.inf, math.inf
    # j = int_0^t R(-w s) (ux, a + w vt s) ds, a = vy + w x; every term is t (or vt t = xe - x) times a
    # bounded factor of the half turn h = w t / 2 (one sine and one cosine)
    a = vy + w * x
    h = 0.5 * w * t
    sh = math.sin(h)
    ch = math.cos(h)
    sc = sh / h if abs(h) > 1e-4 else 1.0 - h * h / 6.0  # sinc(h)
    d = xe - x                                           # vt t
    c0 = t * sc * ch                                     # int cos = sin(w t) / w
    s0 = t * sh * sc                                     # int sin = (1 - cos(w t)) / w
    bc1 = d * sh * (2.0 * ch - sc)                       # w vt int s cos
    if abs(h) > 1e-4:
        bs1 = d * (sc * ch - 1.0 + 2.0 * sh * sh)        # w vt int s sin
    else:
        bs1 = d * 4.0 * h * h / 3.0
    return ux * c0 + a * s0 + bs1, -ux * s0 + a * c0 + bc1


@inline
def shear_point(mode, vt, ux, vy, w, y, xe, x, K):
    """``g d`` at contact point x: mobilised fraction ``1 - exp(-|j|/K)`` times the unit vector ``-u/|u|``.

    Returns (gx, gy); (0, 0) where the sliding velocity vanishes.
    """
    uy = vy + w * x
    un = math.sqrt(ux * ux + uy * uy)
    if un == 0.0:
        return 0.0, 0.0
    if vt == 0.0:
        g = 1.0
    elif mode == SHEAR_BODY:
        t = (xe - x) / vt
        jy_rate = vy + w * 0.5 * (xe + x)
        m = math.sqrt(ux * ux + jy_rate * jy_rate)
        j = t * m if m > 0.0 else 0.0
        g = (1.0 if j > 0.0 else 0.0) if K == 0.0 else 1.0 - math.exp(-j / K)
    else:
        jx, jy = shear_displacement(mode, vt, ux, vy, w, xe, x)
        j = math.sqrt(jx * jx + jy * jy)
        g = (1.0 if j > 0.0 else 0.0) if K == 0.0 else 1.0 - math.exp(-j / K)
    return -g * ux / un, -g * uy / un


@inline
def _next_break(cur, L, b1, b2, b3, b4, b5):
    nxt = L
    for bp in (b1, b2, b3, b4, b5):
        if cur + 1e-12 * L < bp < nxt:
            nxt = bp
    return nxt


@inline
def _add_node(acc, x, y, ex, ey):
    """``acc`` (Gx, Gy, Gz, Hx, Hy, Hz) plus one node's weighted stress (ex, ey) at (x, y), in that order."""
    gx, gy, gz, hx, hy, hz = acc
    ez = x * ey - y * ex
    return gx + ex, gy + ey, gz + ez, hx + x * ex, hy + x * ey, hz + x * ez


@inline
def _flush_nodes(buf, m, xe, sg, ux, vy, w, y, ivt, iK, acc):
    """Add the ``m`` nodes queued in ``buf`` (`_moments_body`) to the six sums ``acc``, in queue order.

    The first loop has no branch, no call and no carried sum (`exp_neg`; a select where u = 0),
    over the queue padded with zeros to a multiple of `_LANES`, so LLVM vectorises it; it stores
    the two force components per node. The second sums the m nodes in order, as a single loop would.
    """
    mp = min(_QUEUE, (m + _LANES - 1) // _LANES * _LANES)
    for k in range(m, mp):
        buf[k] = 0.0
        buf[_QUEUE + k] = 0.0
    ux2 = ux * ux
    for k in range(mp):
        x = xe - sg * buf[k]
        uy = vy + w * x
        un2 = ux2 + uy * uy
        jr = vy + w * 0.5 * (xe + x)
        j = (xe - x) * ivt * math.sqrt(ux2 + jr * jr)
        g = 1.0 - exp_neg(j * iK)
        q = buf[_QUEUE + k] * g / math.sqrt(un2) if un2 > 0.0 else 0.0  # no stress where u = 0
        buf[2 * _QUEUE + k] = q * ux
        buf[3 * _QUEUE + k] = q * uy
        buf[4 * _QUEUE + k] = x
    for k in range(m):
        acc = _add_node(acc, buf[4 * _QUEUE + k], y, buf[2 * _QUEUE + k], buf[3 * _QUEUE + k])
    return acc


@inline
def _moments_body(L, sg, xe, ux, vy, w, y, ivt, iK, b1, b2, b3, b4, b5, s, ws):
    """`shear_moments` for `SHEAR_BODY` with ``vt != 0`` and ``K > 0`` (the hot path).

    The nodes of all pieces are queued (distance from the entry ``cur + h s_k`` and weight
    ``-h w_k``) and evaluated together by `_flush_nodes`, in blocks of the vector width
    without a padded block per piece; a queue of `_QUEUE` nodes holds every piece of a rule
    of up to `MAX_ORDER` nodes (longer rules flush when it is full).
    """
    acc = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
    buf = stack_array(_SCRATCH)
    n = s.shape[0]
    m = 0
    cur = 0.0
    while cur < L:
        nxt = _next_break(cur, L, b1, b2, b3, b4, b5)
        h = nxt - cur
        for k in range(n):
            if m == _QUEUE:
                acc = _flush_nodes(buf, m, xe, sg, ux, vy, w, y, ivt, iK, acc)
                m = 0
            buf[m] = cur + h * s[k]
            buf[_QUEUE + m] = -h * ws[k]
            m += 1
        cur = nxt
    return _flush_nodes(buf, m, xe, sg, ux, vy, w, y, ivt, iK, acc)


@inline
def _piece_generic(mode, cur, h, s, ws, xe, sg, vt, ux, vy, w, y, K, acc):
    """One piece of `shear_moments` through `shear_point` (any shear mode)."""
    for k in range(s.shape[0]):
        x = xe - sg * (cur + h * s[k])
        ex, ey = shear_point(mode, vt, ux, vy, w, y, xe, x, K)
        q = h * ws[k]
        acc = _add_node(acc, x, y, ex * q, ey * q)
    return acc


@inline
def contact_breaks(L, vt, vx, vy, w, y, K):
    """Entry side, entry point, u_x and the five split points of the contact (module docstring).

    Split points are distances from the entry, ``xi = sign(vt) (x_e - x)`` in [0, L]; values
    outside (0, L) are ignored by the integration.

    Returns
    -------
    sg, xe, ux, b1, b2, b3, b4, b5 : float
        sign(vt) (+1 for vt = 0), x_e (m), u_x (m/s), split points (m).
    """
    sg = 1.0 if vt >= 0.0 else -1.0
    xe = 0.5 * L * sg
    ux = vx - w * y - vt
    b1 = b2 = b3 = b4 = b5 = -1.0
    if w != 0.0:
        D = -vy / w
        b1 = sg * (xe - D)
        dw = _TURN_WIDTHS * abs(ux / w)
        if dw < L:
            b2 = sg * (xe - (D - dw))
            b3 = sg * (xe - (D + dw))
            b4 = sg * (xe - (-2.0 * vy / w - xe))
    uye = vy + w * xe
    ue = math.sqrt(ux * ux + uye * uye)
    if ue > 0.0 and vt != 0.0:
        b5 = _BL_LENGTHS * K * abs(vt) / ue
    return sg, xe, ux, b1, b2, b3, b4, b5


@inline
def shear_moments(mode, L, vt, vx, vy, w, y, K, s, ws):
    """Contact integrals of ``g d`` (G) and of ``x g d`` (H), with their yaw moments.

    ``G = (int g dx, int g dy, int g (x dy - y dx))`` over x in [-L/2, L/2], and ``H``
    the same with an extra factor x. Quadrature: the pieces of the module docstring
    (the turn and j_y = 0 splits only where the turn of the sliding direction,
    3 |u_x / w|, is shorter than the contact), each with the rule (s, ws) of
    `contact_rule`.

    Returns
    -------
    tuple of 6 floats
        Gx, Gy, Gz, Hx, Hy, Hz (m, m, m^2, m^2, m^2, m^3).
    """
    sg, xe, ux, b1, b2, b3, b4, b5 = contact_breaks(L, vt, vx, vy, w, y, K)
    ivt = 1.0 / vt if vt != 0.0 else math.inf
    iK = 1.0 / K if K > 0.0 else math.inf
    if mode == SHEAR_BODY and abs(ivt) < math.inf and iK < math.inf:
        return _moments_body(L, sg, xe, ux, vy, w, y, ivt, iK, b1, b2, b3, b4, b5, s, ws)
    # a stopped belt (full shear), Coulomb friction (K = 0) or the ground-fixed form: point by point
    acc = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
    cur = 0.0
    while cur < L:
        nxt = _next_break(cur, L, b1, b2, b3, b4, b5)
        acc = _piece_generic(mode, cur, nxt - cur, s, ws, xe, sg, vt, ux, vy, w, y, K, acc)
        cur = nxt
    return acc


# ---------------------------------------------------------------------------------------------------------------
# Forces of one track, affine in the load moments
# ---------------------------------------------------------------------------------------------------------------

@inline
def track_shear_affine(pressure, mode, m, g, L, nw, B, b, c, tanphi, K, vt, vx, vy, w, side, s, ws):
    """Janosi-Hanamoto shear force of one track as an affine function of (Mx, My).

    Parameters
    ----------
    pressure : int
        `PRESSURE_UNIFORM`, `PRESSURE_LINEAR` or `PRESSURE_ROAD_WHEELS`.
    mode : int
        `SHEAR_BODY` or `SHEAR_GROUND`.
    m, g : float
        Unit mass (kg) and gravity (m/s^2).
    L, nw, B, b : float
        Contact length (m), road wheels per side, gauge (m), track width (m).
    c, tanphi, K : float
        Cohesion (Pa), tan of the shearing angle, shear deformation modulus (m).
    vt : float
        Belt speed relative to the body, m/s (> 0 drives forward).
    vx, vy, w : float
        Body velocity (m/s) and yaw rate (rad/s) of the unit.
    side : float
        +1 left track, -1 right track.
    s, ws : ndarray
        Quadrature rule of `contact_rule`.

    Returns
    -------
    tuple of 9 floats
        ``F0`` (Fx, Fy, Mz about the CG; N, N, N m) at Mx = My = 0, then ``dF/dMx`` and
        ``dF/dMy`` (per N m), as `atvsim.core.ground.track_forces_affine`.
    """
    y = 0.5 * B * side
    gx, gy, gz, hx, hy, hz = shear_moments(mode, L, vt, vx, vy, w, y, K, s, ws)
    bc = b * c
    if pressure == PRESSURE_ROAD_WHEELS:
        acc = (bc * gx, bc * gy, bc * gz, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
        xe = 0.5 * L * (1.0 if vt >= 0.0 else -1.0)
        ux = vx - w * y - vt
        for k in range(int(nw + 0.5)):
            x, n0, nx, ny = wheel_weights(m, g, L, nw, B, side, k)
            ex, ey = shear_point(mode, vt, ux, vy, w, y, xe, x, K)
            ex *= tanphi
            ey *= tanphi
            acc = add_wheel(acc, n0, nx, ny, ex, ey, x * ey - y * ex)
        return acc
    p0 = m * g / (2.0 * L)
    f0 = bc + p0 * tanphi
    qx = tanphi * side / (L * B)
    qy = tanphi * 6.0 / (L * L * L) if pressure == PRESSURE_LINEAR else 0.0
    return (f0 * gx, f0 * gy, f0 * gz,
            qx * gx, qx * gy, qx * gz,
            qy * hx, qy * hy, qy * hz)


@inline
def track_terra_affine(pressure, mode, m, g, L, nw, B, b, n, kc, kphi, c, tanphi, K, eps, vt, vx, vy, w, side,
                       s, ws):
    """Total ground force of one track on soil (shear plus compaction), affine in (Mx, My).

    Parameters as `track_shear_affine` and `track_compaction_affine`: ``n``, ``kc``,
    ``kphi`` the Bekker exponent and moduli (N/m^(n+1), N/m^(n+2)); ``eps`` the
    regularisation speed (m/s) of the compaction resistance's direction.

    Returns
    -------
    tuple of 9 floats
        ``F0`` (Fx, Fy, Mz), ``dF/dMx``, ``dF/dMy``.
    """
    a = track_shear_affine(pressure, mode, m, g, L, nw, B, b, c, tanphi, K, vt, vx, vy, w, side, s, ws)
    r = track_compaction_affine(m, g, L, B, b, n, kc, kphi, eps, vx, w, side)
    return add_affine(a, r)


@inline
def track_shear_dissipation(pressure, mode, m, g, L, nw, B, b, c, tanphi, K, vt, vx, vy, w, side, Mx, My, s, ws):
    """Power (W) dissipated by the shear stress in the sliding of the belt over the soil, at (Mx, My).

    ``P = int tau . (-u) dA = int [b c + p_l(x) tan(phi)] g(x) |u(x)| dx`` with the load model
    and quadrature of `track_shear_affine` (for the power balance: sprocket power
    ``vt Fx`` = this + the power ``Fx vx + Fy vy + w Mz`` into the body).
    """
    y = 0.5 * B * side
    sg, xe, ux, b1, b2, b3, b4, b5 = contact_breaks(L, vt, vx, vy, w, y, K)
    bc = b * c
    p0 = m * g / (2.0 * L) + side * Mx / (L * B)
    p1 = 6.0 * My / (L * L * L) if pressure == PRESSURE_LINEAR else 0.0
    fric = 0.0 if pressure == PRESSURE_ROAD_WHEELS else tanphi
    total = 0.0
    cur = 0.0
    while cur < L:
        nxt = _next_break(cur, L, b1, b2, b3, b4, b5)
        h = nxt - cur
        for k in range(s.shape[0]):
            x = xe - sg * (cur + h * s[k])
            ex, ey = shear_point(mode, vt, ux, vy, w, y, xe, x, K)  # g d, |g d| = g
            uy = vy + w * x
            total += h * ws[k] * (bc + (p0 + p1 * x) * fric) * math.sqrt(ex * ex + ey * ey) \
                * math.sqrt(ux * ux + uy * uy)
        cur = nxt
    if pressure == PRESSURE_ROAD_WHEELS:
        for k in range(int(nw + 0.5)):
            x = 0.5 * L - k * L / (nw - 1.0)
            ex, ey = shear_point(mode, vt, ux, vy, w, y, xe, x, K)
            uy = vy + w * x
            total += firm_wheel_load(m, g, L, nw, B, Mx, My, side, k) * tanphi * math.sqrt(ex * ex + ey * ey) \
                * math.sqrt(ux * ux + uy * uy)
    return total


@inline
def apply_affine(f, Mx, My):
    """(Fx, Fy, Mz) of a 9-number affine force at the load moments (Mx, My)."""
    return (f[AF_FX] + Mx * f[AF_FX_MX] + My * f[AF_FX_MY],
            f[AF_FY] + Mx * f[AF_FY_MX] + My * f[AF_FY_MY],
            f[AF_MZ] + Mx * f[AF_MZ_MX] + My * f[AF_MZ_MY])


@inline
def add_affine(a, r):
    """The sum of two affine forces (`atvsim.core.ground` AF_* layout), component by component."""
    return (a[AF_FX] + r[AF_FX], a[AF_FY] + r[AF_FY], a[AF_MZ] + r[AF_MZ],
            a[AF_FX_MX] + r[AF_FX_MX], a[AF_FY_MX] + r[AF_FY_MX], a[AF_MZ_MX] + r[AF_MZ_MX],
            a[AF_FX_MY] + r[AF_FX_MY], a[AF_FY_MY] + r[AF_FY_MY], a[AF_MZ_MY] + r[AF_MZ_MY])


@inline
def track_load(m, g, B, Mx, side):
    """Normal load (N) of track ``side``: ``m g / 2 + side Mx / B`` (every load model)."""
    return 0.5 * m * g + side * Mx / B


@inline
def unit_terra_affine(pressure, mode, m, g, L, nw, B, b, n, kc, kphi, c, tanphi, K, eps, vt_left, vt_right,
                      vx, vy, w, s, ws):
    """`track_terra_affine` summed over the two tracks of a unit (the layout of the dynamics' ground basis)."""
    a = track_terra_affine(pressure, mode, m, g, L, nw, B, b, n, kc, kphi, c, tanphi, K, eps, vt_left,
                           vx, vy, w, 1.0, s, ws)
    r = track_terra_affine(pressure, mode, m, g, L, nw, B, b, n, kc, kphi, c, tanphi, K, eps, vt_right,
                           vx, vy, w, -1.0, s, ws)
    return add_affine(a, r)


@inline
def min_pressure_margin(pressure, m, g, L, nw, B, Mx, My):
    """Smallest normal load over the unit's contact divided by the mean (< 0: lift-off, model invalid)."""
    worst = 1e300
    for side in (1.0, -1.0):
        if pressure == PRESSURE_ROAD_WHEELS:
            for k in (0, int(nw + 0.5) - 1):
                worst = min(worst, firm_wheel_load(m, g, L, nw, B, Mx, My, side, k) / (m * g / (2.0 * nw)))
        else:
            p0 = m * g / (2.0 * L) + side * Mx / (L * B)
            p1 = 6.0 * My / (L * L * L) if pressure == PRESSURE_LINEAR else 0.0
            for x in (-0.5 * L, 0.5 * L):
                worst = min(worst, (p0 + p1 * x) / (m * g / (2.0 * L)))
    return worst
