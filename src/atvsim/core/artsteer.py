"""Steering modes of the full-size vehicle: hydraulic articulation steering and path following.

The laws (docs/slopes-hydraulics.md) evaluated from the control array ``c``;
their parameters sit in the header block reserved for them
(``atvsim.core.controls.STEER_BLOCK``, slots 70-109, named below), the path's
waypoints in the array's tail. ``atvsim.core.controls`` dispatches to these
functions for the steer kinds ``STEER_HYDRAULIC`` and ``STEER_PATH``; both
steer in moment mode (alpha free).

Hydraulic steering (`atvsim.core.hydraulics` has the cylinder laws). The valve
opening ``u`` in [-1, 1] is a profile (open loop) or a proportional servo on
an angle reference, ``u = clip(K (alpha_ref - alpha), -1, 1)``, the reference
clipped to the articulation limit. Either way the opening is also limited by
the stroke-end cushion ``K (-alpha_max - alpha) <= u <= K (alpha_max - alpha)``
(no flow further into the end stop). Two oil models:

- compressible (two states, the line pressures scaled by the relief pressure,
  ``p_i / p_relief``): ``M = p1 D1 - p2 D2`` and ``dp_i/dt`` from the valve
  flows, the relief and make-up valves and the oil stiffness;
- incompressible (no state): the valve commands the rate ``u Q / D(alpha)``
  and a stiff lock holds it, ``M = clip(c_lock (u Q / D - dalpha), -p_r D2,
  p_r D1)``: a first-order lag of the rate with time constant ``J / c_lock``
  (J the articulation inertia); the lock's default makes the rate error
  at the largest moment 0.1 % of the flow-limited rate.

Path following: articulated pure pursuit (`atvsim.core.pathfollow`) on the
front CG. One state ``s_hat`` (m) tracks the arc length of the projection,
``ds_hat/dt = v_t + k_s (s_proj - s_hat)`` (``v_t`` the front CG's speed along
the path tangent), and the projection is searched in ``s_hat -+ window``: the
law is a function of the state alone. The commanded angle ``alpha_ref`` drives
an ideal servo (the `SteerServo` moment law of ``atvsim.core.controls``) or the
hydraulic steering above. With a lateral-acceleration limit the path also caps
a speed hold's reference at ``min(v(s_proj), v(s_proj + preview))``, ``v`` the
waypoints' `curvature_speed`.

Scalar, allocation-free, numba-compilable.
"""

from __future__ import annotations

import math

from . import hydraulics as hy
from . import params as P
from . import pathfollow as pf
from . import state as S
from ._jit import inline

# <generated layout steer_header: python -m atvsim.core.layoutgen --write; do not edit>
# the steering block of the control header (hydraulics, path) (declared in atvsim.core.layout.STEER_HEADER)
HY_MODEL = 70  #: oil model: 1 compressible (pressure states), 2 incompressible (stiff lock)
HY_COMMAND = 71  #: 0 valve-opening profile (open loop), 1 servo on the angle reference
HY_GAIN = 72  #: servo and stroke-end cushion gain K, 1/rad
HY_AX = 73  #: front mount x of the left cylinder, front frame from the joint, m
HY_AY = 74  #: front mount y (the right cylinder mirrors it), m
HY_BX = 75  #: rear mount x, rear frame from the joint, m
HY_BY = 76  #: rear mount y, m
HY_AP = 77  #: piston area, m^2
HY_AR = 78  #: annulus area (piston minus rod), m^2
HY_Q = 79  #: pump flow, m^3/s
HY_PR = 80  #: relief pressure (also the scale of the pressure states), Pa
HY_BETA = 81  #: effective bulk modulus, Pa
HY_V0 = 82  #: oil volume of each line at alpha = 0, m^3
HY_KT = 83  #: return-path conductance at full opening, m^3/(s Pa)
HY_KR = 84  #: relief (and make-up) valve conductance, m^3/(s Pa)
HY_ALPHA_MAX = 85  #: articulation limit (stroke ends), rad
HY_LOCK = 86  #: incompressible: lock damping c_lock, N m s/rad
HY_STATE = 87  #: index in the state of p1 / p_relief (p2 follows), or -1
# slots 88-89: free for the hydraulic steering
PF_ON = 90  #: 1: the steering follows a path
PF_OFF = 91  #: offset of the path data in c: x[n], y[n], s[n], v_limit[n]
PF_N = 92  #: number of waypoints n
PF_LD_MIN = 93  #: smallest lookahead distance, m
PF_LD_TIME = 94  #: lookahead time (lookahead = max(min, time |v1x|)), s
PF_WINDOW = 95  #: half-width of the projection's search window around s_hat, m
PF_S_GAIN = 96  #: pull k_s of s_hat towards the projection, 1/s
PF_ACTUATOR = 97  #: 0 ideal servo (SERVO_* slots of atvsim.core.controls), 1 the hydraulic steering
PF_SPEED_ON = 98  #: 1: the path caps a speed hold's reference speed
PF_PREVIEW = 99  #: preview distance of the speed cap, m
PF_ALPHA_MAX = 100  #: articulation limit of the command, rad
PF_STATE = 101  #: index in the state of s_hat
# slots 102-109: free for the path follower
BLOCK_END = 110  #: end of the steering block (= atvsim.core.controls.HEADER_SIZE)
# </generated layout steer_header>
# <generated layout hydraulic_states: python -m atvsim.core.layoutgen --write; do not edit>
# the compressible hydraulic steering's states, from HY_STATE (declared in atvsim.core.layout.HYDRAULIC_STATES)
HS_P1 = 0  #: line pressure / relief pressure (state), 1
HS_P2 = 1  #: line pressure / relief pressure (state), 1
N_HYDRAULIC_STATES = 2  #: states of the compressible hydraulic steering
# </generated layout hydraulic_states>
# <generated layout path_data: python -m atvsim.core.layoutgen --write; do not edit>
# the path's waypoint arrays at PF_OFF in c, each PF_N long (run k at PF_OFF + k PF_N) (declared in atvsim.core.layout.PATH_DATA)
PATH_X = 0  #: waypoint x, m
PATH_Y = 1  #: waypoint y, m
PATH_S = 2  #: arc length at the waypoints, m
PATH_V = 3  #: speed limit at the waypoints (curvature_speed), m/s
N_PATH_ARRAYS = 4  #: arrays of the path data
# </generated layout path_data>

HY_COMPRESSIBLE = 1
HY_INCOMPRESSIBLE = 2
HY_OPEN_LOOP = 0
HY_SERVO = 1
PF_SERVO = 0
PF_HYDRAULIC = 1

#: Outputs written by `hydraulic_outputs` and by the path follower (`atvsim.core.controls.steer_outputs`).
# <generated layout hydraulic_outputs: python -m atvsim.core.layoutgen --write; do not edit>
# the hydraulic steering's outputs, from their first column (declared in atvsim.core.layout.HYDRAULIC_OUTPUTS)
HO_VALVE_OPENING = 0  #: valve opening in [-1, 1] (> 0 feeds line 1, turning left), 1
HO_P1 = 1  #: steering line pressure, Pa
HO_P2 = 2  #: steering line pressure, Pa
HO_F_CYL_LEFT = 3  #: steering cylinder force (> 0 pushing), N
HO_F_CYL_RIGHT = 4  #: steering cylinder force (> 0 pushing), N
HO_Q1 = 5  #: net oil inflow of a steering line, m^3/s
HO_Q2 = 6  #: net oil inflow of a steering line, m^3/s
HO_HYDRAULIC_POWER = 7  #: hydraulic power into the steering lines, W
N_HYDRAULIC_OUTPUTS = 8  #: number of the hydraulic steering's outputs
HYDRAULIC_OUTPUTS = (
    "valve_opening", "p1", "p2", "F_cyl_left", "F_cyl_right", "q1", "q2", "hydraulic_power",
)
# </generated layout hydraulic_outputs>
# <generated layout path_outputs: python -m atvsim.core.layoutgen --write; do not edit>
# the path follower's outputs, from their first column (declared in atvsim.core.layout.PATH_OUTPUTS)
PO_CROSS_TRACK = 0  #: cross-track error (+ left of the path), m
PO_HEADING_ERROR = 1  #: path follower: heading error, commanded articulation, rad
PO_ALPHA_REF = 2  #: path follower: heading error, commanded articulation, rad
PO_PATH_S = 3  #: arc length of the projection on the path, m
PO_SPEED_CAP = 4  #: speed cap of the path ahead, m/s
N_PATH_OUTPUTS = 5  #: number of the path follower's outputs
PATH_OUTPUTS = (
    "cross_track", "heading_error", "alpha_ref", "path_s", "speed_cap",
)
# </generated layout path_outputs>


@inline
def _path(c):
    o = int(c[PF_OFF])
    n = int(c[PF_N])
    return (c[o + PATH_X * n:o + PATH_Y * n], c[o + PATH_Y * n:o + PATH_S * n], c[o + PATH_S * n:o + PATH_V * n],
            c[o + PATH_V * n:o + N_PATH_ARRAYS * n])


@inline
def path_command(p, c, xe):
    """Pure pursuit at the effective state ``xe``.

    Returns
    -------
    alpha_ref : float
        Commanded articulation angle, rad (within the limit).
    cross_track, heading_err, s_proj : float
        m, rad, m.
    s_rate : float
        d s_hat / dt, m/s.
    speed_cap : float
        Speed limit of the path ahead, m/s (inf without one).
    """
    xs, ys, s, vl = _path(c)
    k = int(c[PF_STATE])
    sh = xe[k]
    w = c[PF_WINDOW]
    px, py, th = xe[S.X1], xe[S.Y1], xe[S.THETA1]
    v1x, v1y = xe[S.V1X], xe[S.V1Y]
    i, sp, e, ph = pf.project_between(xs, ys, s, px, py, sh - w, sh + w)
    ld = pf.lookahead_distance(v1x, c[PF_LD_MIN], c[PF_LD_TIME])
    lx, ly, _ = pf.point_at(xs, ys, s, sp + ld, i)
    kappa = pf.pursuit_curvature(px, py, th, lx, ly)
    amax = c[PF_ALPHA_MAX]
    a = pf.articulation_for_curvature(kappa, p[P.L1H], p[P.L2H])
    a = min(amax, max(-amax, a))
    ct, st = math.cos(th), math.sin(th)
    vx, vy = v1x * ct - v1y * st, v1x * st + v1y * ct
    vt = vx * math.cos(ph) + vy * math.sin(ph)
    rate = vt + c[PF_S_GAIN] * (sp - sh)
    cap = math.inf
    if c[PF_SPEED_ON] > 0.5:
        cap = min(pf.value_at(s, vl, sp), pf.value_at(s, vl, sp + c[PF_PREVIEW]))
    return a, e, pf.heading_error(th, ph), sp, rate, cap


@inline
def valve_opening(c, alpha, command, reference):
    """Valve opening in [-1, 1]: the profile ``command`` (open loop) or the servo on ``reference``.

    The reference is clipped to the articulation limit, and the opening to the
    stroke-end cushion ``K (-alpha_max - alpha) <= u <= K (alpha_max - alpha)``.
    """
    k = c[HY_GAIN]
    amax = c[HY_ALPHA_MAX]
    if int(c[HY_COMMAND]) == HY_SERVO:
        ref = min(amax, max(-amax, reference))
        u = hy.servo_opening(ref, alpha, k)
    else:
        u = command
    u = min(u, k * (amax - alpha))
    u = max(u, k * (-amax - alpha))
    return min(1.0, max(-1.0, u))


@inline
def _geometry(c):
    return c[HY_AX], c[HY_AY], c[HY_BX], c[HY_BY], c[HY_AP], c[HY_AR]


@inline
def hydraulic_moment(c, xe, u):
    """Steer moment of the cylinders at the effective state ``xe`` with valve opening ``u``, N m."""
    ax, ay, bx, by, ap, ar = _geometry(c)
    alpha = xe[S.ALPHA]
    if int(c[HY_MODEL]) == HY_COMPRESSIBLE:
        k = int(c[HY_STATE])
        ps = c[HY_PR]
        d1, d2 = hy.displacements(ax, ay, bx, by, ap, ar, alpha)
        return xe[k + HS_P1] * ps * d1 - xe[k + HS_P2] * ps * d2
    rate = hy.flow_limited_rate(ax, ay, bx, by, ap, ar, alpha, c[HY_Q], u)
    lo, hi = hy.moment_limits(ax, ay, bx, by, ap, ar, alpha, c[HY_PR])
    return min(hi, max(lo, c[HY_LOCK] * (rate - xe[S.DALPHA])))


@inline
def hydraulic_line_state(c, xe, u, moment):
    """(p1, p2, q1, q2): line pressures (Pa) and net inflows (m^3/s) of the hydraulic steering.

    Compressible: the states and the valve and relief flows. Incompressible:
    the loaded line carries ``M / D`` (the other at tank pressure) and the
    lines pass the displaced flows ``dalpha D1`` and ``-dalpha D2``.
    """
    ax, ay, bx, by, ap, ar = _geometry(c)
    alpha = xe[S.ALPHA]
    d1, d2 = hy.displacements(ax, ay, bx, by, ap, ar, alpha)
    if int(c[HY_MODEL]) == HY_COMPRESSIBLE:
        k = int(c[HY_STATE])
        ps = c[HY_PR]
        p1, p2 = xe[k + HS_P1] * ps, xe[k + HS_P2] * ps
        q1, q2 = hy.valve_flows(u, p1, p2, c[HY_Q], c[HY_PR], c[HY_KT], c[HY_KR])
        return p1, p2, q1, q2
    p1 = moment / d1 if moment > 0.0 else 0.0
    p2 = -moment / d2 if moment < 0.0 else 0.0
    return p1, p2, xe[S.DALPHA] * d1, -xe[S.DALPHA] * d2


@inline
def hydraulic_rates(c, xe, u, dx):
    """Write d(p_i / p_relief)/dt of the compressible model into ``dx`` (nothing for the incompressible one)."""
    if int(c[HY_MODEL]) != HY_COMPRESSIBLE:
        return
    ax, ay, bx, by, ap, ar = _geometry(c)
    k = int(c[HY_STATE])
    ps = c[HY_PR]
    p1, p2, q1, q2 = hydraulic_line_state(c, xe, u, 0.0)
    dp1, dp2 = hy.pressure_rates(ax, ay, bx, by, ap, ar, xe[S.ALPHA], xe[S.DALPHA], q1, q2, c[HY_BETA], c[HY_V0])
    dx[k + HS_P1] = dp1 / ps
    dx[k + HS_P2] = dp2 / ps


@inline
def hydraulic_outputs(c, xe, u, moment, out, o):
    """`HYDRAULIC_OUTPUTS` into ``out[o:o+N_HYDRAULIC_OUTPUTS]``: opening, p1, p2 (Pa), cylinder forces (N), flows (m^3/s), power (W)."""
    p1, p2, q1, q2 = hydraulic_line_state(c, xe, u, moment)
    fl, fr = hy.cylinder_forces(p1, p2, c[HY_AP], c[HY_AR])
    out[o + HO_VALVE_OPENING] = u
    out[o + HO_P1] = p1
    out[o + HO_P2] = p2
    out[o + HO_F_CYL_LEFT] = fl
    out[o + HO_F_CYL_RIGHT] = fr
    out[o + HO_Q1] = q1
    out[o + HO_Q2] = q2
    out[o + HO_HYDRAULIC_POWER] = hy.hydraulic_power(p1, p2, q1, q2)
