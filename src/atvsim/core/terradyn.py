"""The soil contact of the whole vehicle: `atvsim.core.terra` read from the flat parameter array.

On soil (``TERRAIN_SOIL``) each track's ground force is the Janosi-Hanamoto
shear of `atvsim.core.terra` for its belt speed (with the strength of the unit's
track surface, `atvsim.core.belt`) plus the Bekker compaction and bulldozing
resistances linearised about the static load (and, with bulldozing on, the lateral
bulldozing resistance of the track's side walls in a turn, `wall_affine`), all affine
in the unit's load moments (Mx, My). This module reads the soil block of the parameter array
(`atvsim.core.params`, slots ``SOIL_*``, ``TRACK_WIDTH*``, ...) and gives

- `soil_basis`: one unit's ground-force basis (the 9 numbers of
  `atvsim.core.ground.track_forces_affine` summed over its two tracks) and,
  per track, the affine shear thrust Fx (for the sprocket and belt equations);
- `soil_track`: one track's shear force, compaction force and resistance,
  sinkage and sliding dissipation at solved load moments (outputs);
- `belt_slip`: the slip convention of the outputs;
- `track_cover`, `rut_memory`, `unit_compaction`: the soil memory (``SOIL_RUTS``): the
  covered fraction of a track's width from the geometry of the motion, the memory of the
  rut's soil, the compaction linearisation blended between fresh soil and rut.

The belt speeds come from the input vector (``atvsim.core.state.VT1L`` ...):
profiles in the track-speed drive, states in the sprocket-torque drive.
"""

from __future__ import annotations

import math

from . import compaction as C
from . import ground as G
from . import params as P
from . import terra as T
from ._jit import inline
from .slope import normal_gravity

#: The per-track thrust part of the ground basis, per unit: (Fx0, dFx/dMx, dFx/dMy) left, then right.
# <generated layout track_basis: python -m atvsim.core.layoutgen --write; do not edit>
# one unit's per-track thrust basis (THRUST_AFFINE per track) (declared in atvsim.core.layout.TRACK_BASIS)
TB_LEFT = 0  #: the left track's affine thrust (3 slots)
TB_RIGHT = 3  #: the right track's affine thrust (3 slots)
TRACK_BASIS = 6  #: floats per unit of the per-track thrust basis
# </generated layout track_basis>


@inline
def soil_unit(p, unit):
    """(m, L, n road wheels, track width b, sprocket radius r, track inertia J, R_c(W0), dR_c/dW) of ``unit``."""
    o = unit * P.UNIT_STRIDE
    q = unit * P.SOIL_UNIT_STRIDE
    return (p[o + P.M1], p[o + P.L1], p[o + P.N1], p[q + P.TRACK_WIDTH1], p[q + P.SPROCKET_RADIUS1],
            p[q + P.TRACK_INERTIA1], p[q + P.COMPACTION_R0_1], p[q + P.COMPACTION_SLOPE1])


@inline
def rut_memory(p, unit):
    """Memory (largest pressure p_m in Pa, its sinkage z_m in m) of the rut soil under ``unit``'s tracks.

    First pass (``SOIL_RUTS`` 1): the rear tracks run in the front tracks' ruts, loaded at the
    front tracks' static mean pressure. A later pass (2): every track runs in the ruts of the
    earlier passes, whose soil has carried the larger of the two units' static pressures.
    """
    g = normal_gravity(p)
    best_p = best_z = 0.0
    for u in range(2 if p[P.SOIL_RUTS] >= 2.0 else 1):
        m, L, _, b, _, _, _, _ = soil_unit(p, u)
        pu = 0.5 * m * g / (b * L)
        if pu > best_p:
            best_p, best_z = pu, C.sinkage(pu, p[P.SOIL_KC], p[P.SOIL_KPHI], p[P.SOIL_N], b)
    return best_p, best_z


@inline
def rut_loadings(p, unit):
    """Loadings of a soil element by one track of ``unit``: its road wheels under the road-wheel model, else 1."""
    return p[unit * P.UNIT_STRIDE + P.N1] if int(p[P.SOIL_PRESSURE]) == T.PRESSURE_ROAD_WHEELS else 1.0


@inline
def track_cover(p, unit, side, v1x, v1y, w1, alpha):
    """Covered fraction (0 to 1) of the width of track ``side`` of ``unit`` by a rut.

    ``SOIL_RUTS`` 0: 0 (fresh soil). A later pass (2): 1 (the vehicle retraces its ruts). First pass
    (1): 0 for the front unit; for the rear unit the share of its track in the band the front track's
    footprint sweeps in the current motion (`atvsim.core.compaction.swept_band`, `band_cover`: the
    front unit's velocity (v1x, v1y) (m/s) and yaw rate w1 (rad/s), the articulation angle ``alpha``
    (rad)); 0 when the front unit does not move forward.
    """
    ruts = p[P.SOIL_RUTS]
    if ruts == 0.0:
        return 0.0
    if ruts >= 2.0:
        return 1.0
    if unit == 0 or v1x <= 0.0:
        return 0.0
    ca, sa = math.cos(alpha), math.sin(alpha)
    L2H, B = p[P.L2H], p[P.B]
    lo, hi = C.swept_band(v1x, v1y, w1, p[P.L1], p[P.TRACK_WIDTH1], side, B)
    return C.band_cover(v1x, v1y, w1, -p[P.L1H] - L2H * ca, L2H * sa, ca, -sa, side, B, p[P.L2], p[P.TRACK_WIDTH2],
                        lo, hi)


@inline
def unit_compaction(p, unit, cover):
    """(R_c(W0) in N, dR_c/dW) of one track of ``unit`` with the fraction ``cover`` of its width in a rut."""
    q = unit * P.SOIL_UNIT_STRIDE
    rc, rp = p[q + P.COMPACTION_R0_1], p[q + P.COMPACTION_SLOPE1]
    if cover == 0.0:
        return rc, rp
    r = unit * P.RUT_UNIT_STRIDE
    return (rc + cover * (p[r + P.COMPACTION_RUT_R0_1] - rc),
            rp + cover * (p[r + P.COMPACTION_RUT_SLOPE1] - rp))


@inline
def unit_strength(p, unit):
    """(c, tan(phi)) of the shear law for ``unit``'s track surface (Pa, -; `atvsim.core.belt.shear_strength`)."""
    q = unit * P.BELT_UNIT_STRIDE
    return p[q + P.SHEAR_C1], p[q + P.SHEAR_TANPHI1]


@inline
def unit_bulldozing(p, unit, cover):
    """Bulldozing resistance of one of ``unit``'s tracks at the static load (N) and its load slope (-), the
    fraction ``cover`` of its width in a rut pushing only the layer below the rut (`atvsim.core.belt.
    bulldozing_linearised` with the rut depth); (0, 0) unless bulldozing is on."""
    r = unit * P.BELT_UNIT_STRIDE
    rb, rbp = p[r + P.BULLDOZING_R0_1], p[r + P.BULLDOZING_SLOPE1]
    if cover != 0.0:
        q = unit * P.RUT_UNIT_STRIDE
        rb += cover * (p[q + P.BULLDOZING_RUT_R0_1] - rb)
        rbp += cover * (p[q + P.BULLDOZING_RUT_SLOPE1] - rbp)
    return rb, rbp


@inline
def unit_resistance(p, unit, cover):
    """Compaction (`unit_compaction`) plus bulldozing (`unit_bulldozing`) resistance of one of ``unit``'s
    tracks, the fraction ``cover`` of its width in a rut, at the static load (N) and its load slope (-)."""
    rc, rp = unit_compaction(p, unit, cover)
    rb, rbp = unit_bulldozing(p, unit, cover)
    return rc + rb, rp + rbp


@inline
def shear_setup(p):
    """What the shear law of every track reads from ``p``: (pressure model, shear form, Gauss nodes, weights,
    normal gravity (m/s^2), gauge B (m), regularisation speed (m/s), K (m))."""
    s, ws = T.order_rule(int(p[P.SOIL_ORDER]))
    return int(p[P.SOIL_PRESSURE]), int(p[P.SOIL_SHEAR]), s, ws, normal_gravity(p), p[P.B], p[P.EPS], p[P.SOIL_K]


@inline
def wall_affine(p, unit, m, g, L, nw, B, eps, vx, vy, w, side):
    """Bulldozing by one track's side walls in a turn, affine in (Mx, My) (9 numbers; zeros when off).

    The side wall (length L, depth the sinkage) pushes soil sideways against the local lateral
    sliding velocity ``vy + w x``: the lateral resistance of the soft-ground model
    (`atvsim.core.ground.track_forces_affine`, regularised sign) with the coefficient ``WALL1 + unit``
    (Bekker's bulldozing resistance of the wall at the static load over that load), distributed
    along the track with the normal load (no pitch transfer unless the load model is linear).
    """
    cw = p[P.WALL1 + unit]
    if cw == 0.0:
        return 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0
    a = G.track_forces_affine(P.TERRAIN_SOFT, m, g, L, nw, B, cw, 0.0, eps, vx, vy, w, side)
    if int(p[P.SOIL_PRESSURE]) == T.PRESSURE_LINEAR:
        return a
    return a[G.AF_FX], a[G.AF_FY], a[G.AF_MZ], a[G.AF_FX_MX], a[G.AF_FY_MX], a[G.AF_MZ_MX], 0.0, 0.0, 0.0


@inline
def soil_basis(p, unit, vx, vy, w, vtl, vtr, cl, cr, out, o, ot):
    """Ground-force basis of ``unit`` on soil into ``out[o:o+9]``, per-track thrust basis into ``out[ot:ot+6]``.

    Parameters
    ----------
    p : ndarray
        Model parameters with the soil block.
    unit : int
        0 front, 1 rear.
    vx, vy, w : float
        Body velocity (m/s) and yaw rate (rad/s) of the unit (real numbers).
    vtl, vtr : float
        Belt speeds of its left and right tracks, m/s.
    cl, cr : float
        Covered fractions of its left and right tracks' widths by a rut (`track_cover`).
    out : ndarray
        The ground basis: ``out[o:o+3]`` (Fx, Fy, Mz) at Mx = My = 0, ``out[o+3:o+6]`` the
        derivative in Mx, ``out[o+6:o+9]`` in My (shear plus compaction, both tracks);
        ``out[ot:ot+3]`` the left track's shear thrust Fx as (F0, dF/dMx, dF/dMy), ``out[ot+3:ot+6]``
        the right track's.
    """
    m, L, nw, b, _, _, _, _ = soil_unit(p, unit)
    pressure, mode, s, ws, g, B, eps, K = shear_setup(p)
    c, tp = unit_strength(p, unit)
    a = T.track_shear_affine(pressure, mode, m, g, L, nw, B, b, c, tp, K, vtl, vx, vy, w, 1.0, s, ws)
    d = T.track_shear_affine(pressure, mode, m, g, L, nw, B, b, c, tp, K, vtr, vx, vy, w, -1.0, s, ws)
    rc0, rcp = unit_resistance(p, unit, cl)
    ca = C.compaction_affine_from(rc0, rcp, B, eps, vx, w, 1.0)
    rc0, rcp = unit_resistance(p, unit, cr)
    cd = C.compaction_affine_from(rc0, rcp, B, eps, vx, w, -1.0)
    wa = wall_affine(p, unit, m, g, L, nw, B, eps, vx, vy, w, 1.0)
    wd = wall_affine(p, unit, m, g, L, nw, B, eps, vx, vy, w, -1.0)
    for i in range(G.N_AFFINE):
        out[o + i] = a[i] + d[i] + ca[i] + cd[i] + wa[i] + wd[i]
    out[ot + TB_LEFT + G.TH_F0] = a[G.AF_FX]
    out[ot + TB_LEFT + G.TH_MX] = a[G.AF_FX_MX]
    out[ot + TB_LEFT + G.TH_MY] = a[G.AF_FX_MY]
    out[ot + TB_RIGHT + G.TH_F0] = d[G.AF_FX]
    out[ot + TB_RIGHT + G.TH_MX] = d[G.AF_FX_MX]
    out[ot + TB_RIGHT + G.TH_MY] = d[G.AF_FX_MY]


@inline
def soil_track_shear(p, unit, vx, vy, w, vt, side, Mx, My):
    """One track's shear force on soil at the load moments (Mx, My): (Fx, Fy, Mz), N and N m about the CG."""
    m, L, nw, b, _, _, _, _ = soil_unit(p, unit)
    s, ws = T.order_rule(int(p[P.SOIL_ORDER]))
    c, tp = unit_strength(p, unit)
    a = T.track_shear_affine(int(p[P.SOIL_PRESSURE]), int(p[P.SOIL_SHEAR]), m, normal_gravity(p), L, nw, p[P.B], b,
                             c, tp, p[P.SOIL_K], vt, vx, vy, w, side, s, ws)
    return T.apply_affine(a, Mx, My)


@inline
def soil_track_force(p, unit, vx, vy, w, vt, side, Mx, My, cover):
    """One track's ground force on soil at the load moments (Mx, My): (Fx, Fy, Mz) shear plus compaction and
    bulldozing (N, N m).

    ``cover``: the covered fraction of its width by a rut (`track_cover`).
    """
    rc0, rcp = unit_resistance(p, unit, cover)
    m, L, nw, _, _, _, _, _ = soil_unit(p, unit)
    B = p[P.B]
    fx, fy, mz = soil_track_shear(p, unit, vx, vy, w, vt, side, Mx, My)
    cc = C.compaction_affine_from(rc0, rcp, B, p[P.EPS], vx, w, side)
    fxc = cc[G.AF_FX] + Mx * cc[G.AF_FX_MX]
    _, fyw, mzw = T.apply_affine(wall_affine(p, unit, m, normal_gravity(p), L, nw, B, p[P.EPS], vx, vy, w, side),
                                 Mx, My)
    return fx + fxc, fy + fyw, mz - 0.5 * B * side * fxc + mzw


@inline
def soil_track(p, unit, vx, vy, w, vt, side, Mx, My, cover):
    """One track's soil contact at the load moments (Mx, My) of its unit, ``cover`` of its width in a rut.

    Returns
    -------
    fx, fy, mz : float
        Shear force on the track (N) and its yaw moment about the CG (N m), body frame.
    fxc : float
        Compaction plus bulldozing force along x (N; against the track line's motion, regularised sign).
    rc : float
        Compaction resistance (N, >= 0 at any load the linearisation is valid for).
    z : float
        Sinkage under the track's mean pressure at its load (m; Bekker on fresh soil, the
        width-mean of `atvsim.core.compaction.rut_compaction` in a rut).
    diss : float
        Power dissipated by the shear stress in the belt's sliding over the soil (W).
    load : float
        Normal load of the track (N).
    fyw, mzw : float
        Lateral force (N) and yaw moment about the CG (N m) of the bulldozing by the track's side walls
        (`wall_affine`; 0 unless bulldozing is on).
    """
    m, L, nw, b, _, _, _, _ = soil_unit(p, unit)
    rc0, rcp = unit_compaction(p, unit, cover)
    rb0, rbp = unit_bulldozing(p, unit, cover)
    rt0, rtp = rc0 + rb0, rcp + rbp
    pressure, mode, s, ws, g, B, eps, K = shear_setup(p)
    c, tp = unit_strength(p, unit)
    a = T.track_shear_affine(pressure, mode, m, g, L, nw, B, b, c, tp, K, vt, vx, vy, w, side, s, ws)
    fx, fy, mz = T.apply_affine(a, Mx, My)
    cc = C.compaction_affine_from(rt0, rtp, B, eps, vx, w, side)
    fxc = cc[G.AF_FX] + Mx * cc[G.AF_FX_MX]
    load = T.track_load(m, g, B, Mx, side)
    rc = rc0 + rcp * (load - 0.5 * m * g)
    if cover == 0.0:
        z = C.sinkage(load / (b * L), p[P.SOIL_KC], p[P.SOIL_KPHI], p[P.SOIL_N], b)
    else:
        pm, zm = rut_memory(p, unit)
        _, _, z = C.rut_compaction(load, L, b, p[P.SOIL_KC], p[P.SOIL_KPHI], p[P.SOIL_N], p[P.SOIL_KU], pm, zm,
                                   cover, rut_loadings(p, unit))
    diss = T.track_shear_dissipation(pressure, mode, m, g, L, nw, B, b, c, tp, K, vt, vx, vy, w, side, Mx, My,
                                     s, ws)
    _, fyw, mzw = T.apply_affine(wall_affine(p, unit, m, g, L, nw, B, eps, vx, vy, w, side), Mx, My)
    return fx, fy, mz, fxc, rc, z, diss, load, fyw, mzw


@inline
def soil_load_margin(p, unit, Mx, My):
    """Smallest normal load over the unit's contact divided by the mean, for the soil's load model."""
    m, L, nw, _, _, _, _, _ = soil_unit(p, unit)
    return T.min_pressure_margin(int(p[P.SOIL_PRESSURE]), m, normal_gravity(p), L, nw, p[P.B], Mx, My)


@inline
def belt_slip(vt, v):
    """Slip of a track, ``(vt - v) / max(|vt|, |v|)``; 0 when both are 0.

    ``vt`` the belt speed relative to the body, ``v`` the forward speed of the track line over
    the ground (m/s). Driving (|vt| >= |v|, same sign) it is the usual ``1 - v / vt`` (0 to 1); in
    skid (|v| > |vt|, braking) it is ``vt / v - 1`` (0 to -1, -1 for a locked belt), so it stays
    bounded at a stopped belt.
    """
    a = max(abs(vt), abs(v))
    if a == 0.0:
        return 0.0
    return (vt - v) / a
