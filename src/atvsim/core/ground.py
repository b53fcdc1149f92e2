"""Normal loads and ground forces of one tracked unit (paper section III).

Units-free, scalar, allocation-free code that numba compiles inline (see
`atvsim.core._jit`); called from Python it is plain Python.

Friction law (docs/theory.md, "Ground forces"), thrust mode: at every contact point the
lateral resistance is ``-c_lat dN sign(s_y)`` with ``s_y = v_y + w x`` the
local lateral sliding velocity, and the longitudinal resistance is
``-c_lon dN sign(v_x - w y_j)`` (the track line's forward velocity). ``sign``
is regularised as ``sat(s / eps) = clip(s / eps, -1, 1)`` (a viscous zone of
half-width ``eps`` m/s); ``eps = 0`` is the hard sign.

Loads (docs/theory.md, "Normal loads"): linear in x, split between the sides so that
sum N = m g, sum y N = Mx and sum x N = My, where Mx and My are the moments of
the horizontal forces acting at height about the contact-patch centre.

- firm ground: loads at the n road wheels of each side, x_k = L/2 - (k-1) L/(n-1);
- soft ground: per unit length p_j(x) = m g / (2L) + s_j Mx / (L B) + 6 My x / L^3,
  integrated in closed form.

s_j = +1 for the left track (y = +B/2), -1 for the right (y = -B/2).

Complex-step safe: every branch compares real parts (``x.real`` is ``x`` for a
float), min and max are `rmin` and `rmax`, and integer powers are
products, so the same code evaluated at a complex state ``x + i h e_j`` returns
``f(x) + i h df/dx_j`` to rounding (the exact derivative of the branch the real
state is on; used by `atvsim.analysis.linearize`). For float arguments
the results are unchanged bit for bit.
"""

from __future__ import annotations

from ._jit import inline

# <generated layout affine: python -m atvsim.core.layoutgen --write; do not edit>
# an affine ground force (Fx, Fy, Mz) in the load moments (Mx, My): 9 floats (declared in atvsim.core.layout.AFFINE)
AF_FX = 0  #: Fx at Mx = My = 0, N
AF_FY = 1  #: Fy at Mx = My = 0, N
AF_MZ = 2  #: Mz at Mx = My = 0, N m
AF_FX_MX = 3  #: dFx/dMx, 1/m
AF_FY_MX = 4  #: dFy/dMx, 1/m
AF_MZ_MX = 5  #: dMz/dMx, 1
AF_FX_MY = 6  #: dFx/dMy, 1/m
AF_FY_MY = 7  #: dFy/dMy, 1/m
AF_MZ_MY = 8  #: dMz/dMy, 1
N_AFFINE = 9  #: floats of an affine force
# </generated layout affine>
# <generated layout thrust_affine: python -m atvsim.core.layoutgen --write; do not edit>
# one track's shear thrust Fx, affine in (Mx, My): 3 floats (declared in atvsim.core.layout.THRUST_AFFINE)
TH_F0 = 0  #: Fx at Mx = My = 0, N
TH_MX = 1  #: dFx/dMx, 1/m
TH_MY = 2  #: dFx/dMy, 1/m
N_THRUST_AFFINE = 3  #: floats of an affine thrust
# </generated layout thrust_affine>
#: The ground basis of one evaluation: an affine force per unit, then on soil the per-track thrusts.
# <generated layout basis: python -m atvsim.core.layoutgen --write; do not edit>
# the ground basis of one evaluation (BASIS rows of the output table) (declared in atvsim.core.layout.BASIS)
BASIS_FRONT = 0  #: the front unit's affine ground force (AFFINE) (9 slots)
BASIS_REAR = 9  #: the rear unit's affine ground force (AFFINE) (9 slots)
BASIS_FIRM = 18  #: floats of the basis off soil
BASIS_TRACKS = 18  #: on soil: per-track thrust bases, front unit then rear (TRACK_BASIS each) (12 slots)
N_BASIS = 30  #: floats of the ground basis
# </generated layout basis>


@inline
def rmin(a, b):
    """``min(a, b)`` by the real part (``b`` if ``b < a``, else ``a``, as the builtin), complex-step safe."""
    return b if b.real < a.real else a


@inline
def rmax(a, b):
    """``max(a, b)`` by the real part (``b`` if ``b > a``, else ``a``, as the builtin), complex-step safe."""
    return b if b.real > a.real else a


@inline
def sat(s, eps):
    """Regularised sign: ``clip(s / eps, -1, 1)``; the hard sign for ``eps == 0``."""
    if eps > 0.0:
        u = s / eps
        if u.real > 1.0:
            return 1.0
        if u.real < -1.0:
            return -1.0
        return u
    if s.real > 0.0:
        return 1.0
    if s.real < 0.0:
        return -1.0
    return 0.0


@inline
def _powint(xa, xb, k):
    """Integral of x**k over [xa, xb]."""
    pa = xa
    pb = xb
    for _ in range(k):
        pa = pa * xa
        pb = pb * xb
    return (pb - pa) / (k + 1)


@inline
def _piece(c, w, eps, xa, xb):
    """Moments (k = 0, 1, 2) of sat((c + w x)/eps) over [xa, xb] where its form is fixed."""
    if xb.real <= xa.real:
        return 0.0, 0.0, 0.0
    xm = 0.5 * (xa + xb)
    sm = c + w * xm
    if eps > 0.0 and -eps < sm.real < eps:  # linear zone: (c + w x)/eps
        i0 = (c * _powint(xa, xb, 0) + w * _powint(xa, xb, 1)) / eps
        i1 = (c * _powint(xa, xb, 1) + w * _powint(xa, xb, 2)) / eps
        i2 = (c * _powint(xa, xb, 2) + w * _powint(xa, xb, 3)) / eps
        return i0, i1, i2
    sg = sat(sm, 0.0)
    return sg * _powint(xa, xb, 0), sg * _powint(xa, xb, 1), sg * _powint(xa, xb, 2)


@inline
def sign_moments(c, w, eps, a, b):
    """Closed-form ``I_k = integral_a^b x**k sat((c + w x) / eps) dx`` for k = 0, 1, 2.

    Exact for the piecewise-linear law: the interval is split where
    ``c + w x`` crosses ``-eps``, ``0`` and ``+eps``.

    Returns
    -------
    I0, I1, I2 : float
    """
    if w == 0.0:
        sg = sat(c, eps)
        return sg * _powint(a, b, 0), sg * _powint(a, b, 1), sg * _powint(a, b, 2)
    # breakpoints where c + w x = -eps, 0, +eps, sorted and clipped to [a, b]
    p = (-eps - c) / w
    q = (eps - c) / w
    r = -c / w
    lo = rmin(p, q)
    hi = rmax(p, q)
    x1 = rmin(rmax(lo, a), b)
    x2 = rmin(rmax(r, a), b)
    x3 = rmin(rmax(hi, a), b)
    a0, a1, a2 = _piece(c, w, eps, a, x1)
    b0, b1, b2 = _piece(c, w, eps, x1, x2)
    c0, c1, c2 = _piece(c, w, eps, x2, x3)
    d0, d1, d2 = _piece(c, w, eps, x3, b)
    t0 = a0 + b0 + c0 + d0
    t1 = a1 + b1 + c1 + d1
    t2 = a2 + b2 + c2 + d2
    return t0, t1, t2


@inline
def firm_sum_x2(L, n):
    """Sum of x_k**2 over the n evenly spaced road wheels: n (n+1) L^2 / (12 (n-1))."""
    return n * (n + 1.0) * L * L / (12.0 * (n - 1.0))


@inline
def wheel_weights(m, g, L, n, B, side, k):
    """Road wheel k (0-based, from the front) of ``n`` per side of track ``side``: its position x (m) and its
    normal load's constant part and derivatives in Mx and My, ``(x, m g / (2 n), side / (n B),
    x / (2 sum x^2))`` (paper (16)-(20); `firm_wheel_load` is their sum at (Mx, My))."""
    x = 0.5 * L - k * L / (n - 1.0)
    return x, m * g / (2.0 * n), side / (n * B), x / (2.0 * firm_sum_x2(L, n))


@inline
def add_wheel(a, n0, nx, ny, fx, fy, mz):
    """The affine forces ``a`` (9 numbers, AF_* layout) plus one road wheel's force per unit load
    (fx, fy, mz) times its load weights (n0, nx, ny) of `wheel_weights`."""
    return (a[AF_FX] + n0 * fx, a[AF_FY] + n0 * fy, a[AF_MZ] + n0 * mz,
            a[AF_FX_MX] + nx * fx, a[AF_FY_MX] + nx * fy, a[AF_MZ_MX] + nx * mz,
            a[AF_FX_MY] + ny * fx, a[AF_FY_MY] + ny * fy, a[AF_MZ_MY] + ny * mz)


@inline
def firm_wheel_load(m, g, L, n, B, Mx, My, side, k):
    """Normal load (N) under road wheel k (0-based, from the front) of track ``side`` (+1 left, -1 right)."""
    x = 0.5 * L - k * L / (n - 1.0)
    return m * g / (2.0 * n) + side * Mx / (n * B) + My * x / (2.0 * firm_sum_x2(L, n))


@inline
def soft_pressure(m, g, L, B, Mx, My, side):
    """Soft-ground pressure per unit length of track ``side``: ``p(x) = p0 + p1 x`` (N/m, N/m^2)."""
    return m * g / (2.0 * L) + side * Mx / (L * B), 6.0 * My / (L * L * L)


@inline
def track_forces(kind, m, g, L, n, B, c_lat, c_lon, eps, vx, vy, w, Mx, My, side):
    """Ground force on one track of a unit, in the unit's body frame.

    Parameters
    ----------
    kind : int
        0 firm ground (loads under road wheels), 1 soft ground (uniform pressure).
    m, g, L, n, B : float
        Unit mass (kg), gravity (m/s^2), contact length (m), road wheels per side, gauge (m).
    c_lat, c_lon : float
        Lateral and longitudinal resistance coefficients.
    eps : float
        Regularisation speed of sign(), m/s.
    vx, vy, w : float
        Body velocity (m/s) and yaw rate (rad/s) of the unit.
    Mx, My : float
        Roll and pitch moments of the forces at height, N m.
    side : float
        +1 left track, -1 right track.

    Returns
    -------
    Fx, Fy, Mz : float
        Resistance force (N) and its yaw moment about the CG (N m).
    """
    y = 0.5 * B * side
    lon = sat(vx - w * y, eps)
    if kind == 0:
        fx_sum = 0.0
        fy_sum = 0.0
        mz = 0.0
        nn = int(n + 0.5)
        for k in range(nn):
            x = 0.5 * L - k * L / (n - 1.0)
            N = firm_wheel_load(m, g, L, n, B, Mx, My, side, k)
            fy = -c_lat * N * sat(vy + w * x, eps)
            fx = -c_lon * N * lon
            fx_sum += fx
            fy_sum += fy
            mz += x * fy - y * fx
        return fx_sum, fy_sum, mz
    p0, p1 = soft_pressure(m, g, L, B, Mx, My, side)
    i0, i1, i2 = sign_moments(vy, w, eps, -0.5 * L, 0.5 * L)
    fy = -c_lat * (p0 * i0 + p1 * i1)
    mz_lat = -c_lat * (p0 * i1 + p1 * i2)
    fx = -c_lon * p0 * L * lon
    return fx, fy, mz_lat - y * fx


@inline
def track_forces_affine(kind, m, g, L, n, B, c_lat, c_lon, eps, vx, vy, w, side):
    """`track_forces` as an affine function of the load moments, in one pass.

    The force is affine in (Mx, My): ``F(Mx, My) = F0 + Mx FMx + My FMy``.

    Returns
    -------
    tuple of 9 floats
        ``F0`` (Fx, Fy, Mz), then ``FMx`` and ``FMy`` (per N m).
    """
    y = 0.5 * B * side
    lon = sat(vx - w * y, eps)
    if kind == 0:
        acc = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
        for k in range(int(n + 0.5)):
            x, n0, nx, ny = wheel_weights(m, g, L, n, B, side, k)
            ly = -c_lat * sat(vy + w * x, eps)  # lateral force per unit load
            lx = -c_lon * lon
            acc = add_wheel(acc, n0, nx, ny, lx, ly, x * ly - y * lx)
        return acc
    i0, i1, i2 = sign_moments(vy, w, eps, -0.5 * L, 0.5 * L)
    # p0 = m g/(2L) + side Mx/(L B), p1 = 6 My / L^3
    q0 = m * g / (2.0 * L)
    qx = side / (L * B)
    qy = 6.0 / (L * L * L)
    fx0 = -c_lon * L * lon  # per unit p0
    # per unit p0: Fx = fx0, Fy = -c_lat i0, Mz = -c_lat i1 - y fx0; per unit p1: Fy = -c_lat i1, Mz = -c_lat i2
    e0x, e0y, e0z = fx0, -c_lat * i0, -c_lat * i1 - y * fx0
    e1y, e1z = -c_lat * i1, -c_lat * i2
    return (q0 * e0x, q0 * e0y, q0 * e0z,
            qx * e0x, qx * e0y, qx * e0z,
            0.0, qy * e1y, qy * e1z)


@inline
def unit_forces(kind, m, g, L, n, B, c_lat, c_lon, eps, vx, vy, w, Mx, My):
    """Total ground resistance (Fx, Fy, Mz) on a unit: the sum over its two tracks."""
    ax, ay, az = track_forces(kind, m, g, L, n, B, c_lat, c_lon, eps, vx, vy, w, Mx, My, 1.0)
    bx, by, bz = track_forces(kind, m, g, L, n, B, c_lat, c_lon, eps, vx, vy, w, Mx, My, -1.0)
    return ax + bx, ay + by, az + bz


@inline
def unit_min_load_margin(kind, m, g, L, n, B, Mx, My):
    """Smallest normal load over the unit's contact, divided by the mean load (1 = even, < 0 = lift-off).

    Firm ground: over all road wheels; soft ground: over both track ends.
    """
    worst = 1e300
    for side in (1.0, -1.0):
        if kind == 0:
            for k in (0, int(n + 0.5) - 1):
                N = firm_wheel_load(m, g, L, n, B, Mx, My, side, k)
                worst = min(worst, N / (m * g / (2.0 * n)))
        else:
            p0, p1 = soft_pressure(m, g, L, B, Mx, My, side)
            for x in (-0.5 * L, 0.5 * L):
                worst = min(worst, (p0 + p1 * x) / (m * g / (2.0 * L)))
    return worst
