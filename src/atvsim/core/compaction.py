"""Bekker compaction of one track, with soil memory (repeated loading, ruts).

Units-free, scalar, allocation-free code that numba compiles inline (see
`atvsim.core._jit`); called from Python it is plain Python. SI units: loads in
N, lengths in m, pressures in Pa, ``k_c`` in N/m^(n+1), ``k_phi`` in N/m^(n+2),
the unloading-reloading stiffness ``k_u`` in Pa/m (N/m^3).

Compaction resistance (Bekker) from the mean pressure of the track,
``R_c = b k z0^(n+1) / (n+1)``, ``z0 = (W / (b L k))^(1/n)``, ``k = k_c / b + k_phi``,
against the track line's forward velocity ``vx - w y`` (regularised sign as in
`atvsim.core.ground.sat`), at the track's centre line. R_c grows as
W^((n+1)/n); to keep the dynamics affine it is linearised about the static
track load W0 = m g / 2: ``R_c(W) ~ R_c(W0) + z0(W0) / (n L) (W - W0)`` with
``W - W0 = side Mx / B`` (the pitch transfer moves load along the track and is
not seen by the mean-pressure formula). The relative error in the sum over the
two tracks of a unit is ``a (a - 1) e^2 / 2``, ``a = (n+1)/n``, ``e`` the
lateral transfer ratio ``Mx / (B W0)``.


Soil memory (docs "Terramechanics", soil memory and ruts). A soil element
remembers the largest pressure ``p_m`` it has carried and its sinkage ``z_m``.
Loaded again to ``p``:

- ``p <= p_m``: it follows the unloading-reloading line ``p = p_m - k_u (z_m - z)``
  from its rebound ``z_m - p_m / k_u``; the work per unit area is ``p^2 / (2 k_u)``;
- ``p > p_m``: the line up to ``p_m``, then Bekker's curve from ``z_m`` to ``(p / k)^(1/n)``:
  ``p_m^2 / (2 k_u) + k (z^(n+1) - z_m^(n+1)) / (n+1)``.

``k_u = inf`` is the rigid limit (no work below ``p_m``). Fresh soil is ``p_m = z_m = 0``.
A track whose width is covered over the fraction ``cover`` by a rut (the rest fresh soil,
the pressure uniform across the width) has ``R_c = b [cover w_rut + (1 - cover) w_fresh]``
(`rut_compaction`); `rut_offset`, `swept_band` and `band_cover` give ``cover`` from the
geometry of the motion: the band the leading track's footprint sweeps (wider than the track in
a turn) against the following track's centre line, averaged over its length.
"""

from __future__ import annotations

import math

from ._jit import inline
from .ground import sat

# ---------------------------------------------------------------------------------------------------------------
# Bekker: sinkage and compaction resistance
# ---------------------------------------------------------------------------------------------------------------

@inline
def bekker_modulus(kc, kphi, b):
    """``k = k_c / b + k_phi`` (N/m^(n+2)) for a contact of width ``b`` (m)."""
    return kc / b + kphi


@inline
def sinkage(p, kc, kphi, n, b):
    """Bekker sinkage ``z0 = (p / (k_c / b + k_phi))^(1/n)`` (m) under the pressure ``p`` (Pa).

    Zero for ``p <= 0``.
    """
    if p <= 0.0:
        return 0.0
    return (p / bekker_modulus(kc, kphi, b)) ** (1.0 / n)


@inline
def compaction_resistance(W, L, b, kc, kphi, n):
    """Bekker compaction resistance (N) of one track carrying ``W`` (N) on uniform pressure.

    ``R_c = b k z0^(n+1) / (n+1)`` with ``z0 = (W / (b L k))^(1/n)``, ``k = k_c / b + k_phi``:
    the work per unit travel of making a rut of depth z0 and width b.

    Returns
    -------
    Rc, z0 : float
        Resistance (N) and sinkage (m).
    """
    z0 = sinkage(W / (b * L), kc, kphi, n, b)
    return b * bekker_modulus(kc, kphi, b) * z0 ** (n + 1.0) / (n + 1.0), z0


@inline
def compaction_linearised(W0, L, b, kc, kphi, n):
    """``R_c(W0)``, ``dR_c/dW`` at W0 (m/m = -, from ``z0 / (n L)``) and ``z0(W0)`` (m)."""
    rc, z0 = compaction_resistance(W0, L, b, kc, kphi, n)
    return rc, z0 / (n * L), z0



@inline
def track_compaction_affine(m, g, L, B, b, n, kc, kphi, eps, vx, w, side):
    """Bekker compaction resistance of one track, linearised in Mx about the static load.

    Returns
    -------
    tuple of 9 floats
        The layout of `track_shear_affine` (no Fy, no My dependence).
    """
    rc, rp, _ = compaction_linearised(0.5 * m * g, L, b, kc, kphi, n)
    return compaction_affine_from(rc, rp, B, eps, vx, w, side)


@inline
def compaction_affine_from(rc, rp, B, eps, vx, w, side):
    """`track_compaction_affine` from the linearisation ``R_c(W0)`` (N) and ``dR_c/dW`` (-) computed once."""
    y = 0.5 * B * side
    lon = sat(vx - w * y, eps)
    fx0 = -rc * lon
    fxm = -rp * side / B * lon
    return fx0, 0.0, -y * fx0, fxm, 0.0, -y * fxm, 0.0, 0.0, 0.0


# ---------------------------------------------------------------------------------------------------------------
# Soil memory: the unloading-reloading line, ruts
# ---------------------------------------------------------------------------------------------------------------

@inline
def reload_work(p, pm, zm, k, n, ku):
    """Work per unit area of loading a soil element with memory to the pressure ``p``.

    Parameters
    ----------
    p : float
        Pressure the element is loaded to, Pa.
    pm, zm : float
        The largest pressure (Pa) the element has carried and its sinkage then (m);
        0, 0 for fresh soil.
    k : float
        Bekker modulus ``k_c / b + k_phi``, N/m^(n+2).
    n : float
        Sinkage exponent, -.
    ku : float
        Unloading-reloading stiffness, Pa/m (``inf``: rigid).

    Returns
    -------
    w : float
        Work per unit area, J/m^2 (N/m): the compaction resistance per unit width.
    z : float
        Sinkage under ``p``, m (from the original surface).
    dw : float
        ``dw/dp``, m: ``p / k_u`` on the line, ``z / n`` on Bekker's curve.
    """
    if p <= 0.0:
        return 0.0, max(zm - pm / ku, 0.0), 0.0
    if p <= pm:
        return p * p / (2.0 * ku), zm - (pm - p) / ku, p / ku
    z = (p / k) ** (1.0 / n)
    if z <= zm:  # the line meets Bekker's curve above p_m (a curve of another width made the rut)
        return p * p / (2.0 * ku), zm + (p - pm) / ku, p / ku
    return pm * pm / (2.0 * ku) + k * (z ** (n + 1.0) - zm ** (n + 1.0)) / (n + 1.0), z, z / n


@inline
def rut_compaction(W, L, b, kc, kphi, n, ku, pm, zm, cover, nw):
    """Compaction resistance of a track whose width is covered over the fraction ``cover`` by a rut.

    Parameters
    ----------
    W, L, b : float
        Track load (N), contact length and width (m); the pressure is ``W / (b L)``.
    kc, kphi, n : float
        Bekker moduli (N/m^(n+1), N/m^(n+2)) and exponent (-).
    ku : float
        Unloading-reloading stiffness, Pa/m (``inf``: rigid).
    pm, zm : float
        Memory of the rut's soil: largest pressure (Pa) and its sinkage (m).
    cover : float
        Covered fraction of the track width, 0 to 1 (the rest is fresh soil).
    nw : float
        Loadings of each soil element by the track: 1 for a pressure spread along the contact,
        the number of road wheels when it is concentrated under them (`wheels_work`: each
        wheel reloads the soil its predecessor unloaded, all at the mean pressure).

    Returns
    -------
    rc : float
        ``b [cover w_rut + (1 - cover) w_fresh]``, N (`reload_work`).
    rp : float
        ``dR_c/dW``, -.
    z : float
        Width-mean sinkage, m.
    """
    k = bekker_modulus(kc, kphi, b)
    p = W / (b * L)
    wr, zr, dr = wheels_work(nw, p, pm, zm, k, n, ku)
    wf, zf, df = wheels_work(nw, p, 0.0, 0.0, k, n, ku)
    rc = b * (cover * wr + (1.0 - cover) * wf)
    rp = (cover * dr + (1.0 - cover) * df) / L
    return rc, rp, cover * zr + (1.0 - cover) * zf


@inline
def wheels_work(nw, p, pm, zm, k, n, ku):
    """Work per unit area of ``nw`` road wheels in a row loading one soil element to ``p`` each.

    The first wheel loads the soil with memory (``pm``, ``zm``); the soil unloads between
    the wheels and each next wheel reloads it (`reload_work`). Returns (w (J/m^2), z (m),
    dw/dp (m)) as `reload_work`.
    """
    w, z, dw = reload_work(p, pm, zm, k, n, ku)
    if p > pm:
        pm, zm = p, z
    for _ in range(int(nw + 0.5) - 1):
        w2, z, dw2 = reload_work(p, pm, zm, k, n, ku)
        w += w2
        dw += dw2
    return w, z, dw


@inline
def rut_offset(vx, vy, w, dx, dy, hx, hy, side, B):
    """Lateral offset (m) of a following track point from the path of a leading track's centre.

    The leading track's centre ``Q = (0, side B / 2)`` of a unit moving at (vx, vy, w)
    (m/s, rad/s, its body axes) runs on a circle about the instantaneous centre (a line when
    w = 0). The following track's centre is ``P = (dx, dy) + side B / 2 (hx, hy)`` in the
    same axes ((hx, hy) the following unit's lateral unit vector). Returns P's signed offset
    to the left of that path, ``(2 c - kappa (a^2 + c^2)) / (1 + sqrt(kappa^2 a^2 + (1 - kappa c)^2))``
    (a, c: P - Q along and to the left of Q's velocity; kappa its signed curvature), exact and
    free of cancellation as kappa -> 0 (then it is c). Not moving: Q's path is the body x axis.
    """
    qy = 0.5 * side * B
    ux, uy = vx - w * qy, vy
    sp = math.sqrt(ux * ux + uy * uy)
    if sp > 0.0:
        tx, ty, kap = ux / sp, uy / sp, w / sp
    else:
        tx, ty, kap = 1.0, 0.0, 0.0
    rx, ry = dx + qy * hx, dy + qy * hy - qy
    a = rx * tx + ry * ty
    c = -rx * ty + ry * tx
    return (2.0 * c - kap * (a * a + c * c)) / (1.0 + math.sqrt(kap * kap * a * a + (1.0 - kap * c) ** 2))


#: Segments of a following track's length over which its covered fraction is averaged (`band_cover`).
#: Converged: halving them (32) moves the cover of a steady turn by less than 0.1 % (docs "Terramechanics").
RUT_SEGMENTS = 16
#: Below this change of the offset along a segment (relative to the track width) a segment's mean is its midpoint value.
_FLAT = 1e-7


@inline
def swept_band(vx, vy, w, L, b, side, B):
    """The band a track's footprint sweeps, as offsets (m) to the left of the path of its centre: (lo, hi).

    The footprint (length ``L``, width ``b``, centre ``Q = (0, side B / 2)`` in the axes of a unit moving at
    (vx, vy, w), m/s and rad/s) turns about the instantaneous centre; each of its points runs on a circle, and
    the band between the nearest point's and the farthest corner's circles is the rut it leaves: wider than
    ``b`` by the side slip and the curvature. Offsets by `rut_offset` (to the left of Q's path): the four
    corners and the point nearest the centre. Straight running: ``(-b / 2, b / 2)``.
    """
    lo, hi = math.inf, -math.inf
    for k in range(4):
        e = rut_offset(vx, vy, w, (k % 2 - 0.5) * L, (k // 2 - 0.5) * b, 0.0, 1.0, side, B)
        lo, hi = min(lo, e), max(hi, e)
    if w != 0.0:
        cx = min(max(-vy / w, -0.5 * L), 0.5 * L)
        cy = min(max(vx / w - 0.5 * side * B, -0.5 * b), 0.5 * b)
        e = rut_offset(vx, vy, w, cx, cy, 0.0, 1.0, side, B)
        lo, hi = min(lo, e), max(hi, e)
    return lo, hi


@inline
def _ramp(s):
    return s if s > 0.0 else 0.0


@inline
def band_overlap(e, lo, hi, b):
    """Width (m) of a strip of width ``b`` at offset ``e`` that lies in the band ``[lo, hi]`` (m)."""
    h = 0.5 * b
    return _ramp(e + h - lo) - _ramp(e + h - hi) - _ramp(e - h - lo) + _ramp(e - h - hi)


@inline
def _ramp_integral(s):
    return 0.5 * s * s if s > 0.0 else 0.0


@inline
def segment_cover(ea, eb, lo, hi, b):
    """Covered fraction of a strip of width ``b`` whose offset runs linearly from ``ea`` to ``eb`` (m), band ``[lo, hi]``.

    The mean of `band_overlap` over the segment, exact (the overlap is piecewise linear in ``e``), so the
    cover is continuously differentiable in the offsets.
    """
    d = eb - ea
    if abs(d) <= _FLAT * b:
        return band_overlap(0.5 * (ea + eb), lo, hi, b) / b
    h = 0.5 * b
    q = (_ramp_integral(eb + h - lo) - _ramp_integral(ea + h - lo) - _ramp_integral(eb + h - hi)
         + _ramp_integral(ea + h - hi) - _ramp_integral(eb - h - lo) + _ramp_integral(ea - h - lo)
         + _ramp_integral(eb - h - hi) - _ramp_integral(ea - h - hi))
    return q / (d * b)


@inline
def band_cover(vx, vy, w, dx, dy, fx, fy, side, B, L, b, lo, hi):
    """Covered fraction (0 to 1) of a following track of length ``L`` and width ``b`` (m) by the band ``[lo, hi]``.

    The following track's centre line runs from ``(dx, dy) - L/2 (fx, fy)`` to ``(dx, dy) + L/2 (fx, fy)``
    in the leading unit's axes ((fx, fy) its forward unit vector, its lateral one ``(-fy, fx)``; the track
    ``side B / 2`` to the side). Its offsets from the leading track's path (`rut_offset`, the leading unit
    at (vx, vy, w)) at `RUT_SEGMENTS` + 1 points, linear between them; the fraction averaged over the
    length with `segment_cover`.
    """
    total = 0.0
    ea = rut_offset(vx, vy, w, dx - 0.5 * L * fx, dy - 0.5 * L * fy, -fy, fx, side, B)
    for k in range(1, RUT_SEGMENTS + 1):
        s = (k / RUT_SEGMENTS - 0.5) * L
        eb = rut_offset(vx, vy, w, dx + s * fx, dy + s * fy, -fy, fx, side, B)
        total += segment_cover(ea, eb, lo, hi, b)
        ea = eb
    return min(max(total / RUT_SEGMENTS, 0.0), 1.0)
