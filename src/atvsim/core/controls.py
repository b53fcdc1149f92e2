"""Drivers, steering, profiles and events in compiled form: the one source of every control law.

The outer layer (``atvsim.model.assembly.Model``) packs a drive, a steer and
the events into one float64 array ``c`` (each Python class in
``atvsim.model`` describes its law and packs it; the law itself is written
only here). ``full_rhs`` evaluates the inputs from ``c`` and the dynamics of
``atvsim.core.dynamics``. Both integration paths use this code: the compiled
integrators call it inline, and the solve_ivp path and the Python objects
(``Profile.value``, the event values, the inputs of a result) call the
compiled entry points at the end of this module (``eval_*``), so the Python
and compiled inputs are the same numbers bit for bit. Layout (named positions
below, never bare indices):

- header: drive and steer kinds, gains, limits, the offset of every profile;
- profiles, each at its offset ``o``: ``c[o]`` kind (0 piecewise linear,
  1 sine); piecewise linear: ``c[o+1] = n`` knots, times ``c[o+2:o+2+n]``,
  values ``c[o+2+n:o+2+2n]`` (held before the first and after the last knot,
  right-continuous: the same law as `atvsim.model.profiles.Table`); sine:
  amplitude, period, offset, phase at ``c[o+1:o+5]``.
"""

from __future__ import annotations

import math

import numpy as np

from . import artsteer as AS
from . import params as P
from . import state as S
from ._jit import inline, jit
from .layout import TRACK_TAGS  # noqa: F401  (re-exported: the track tags of the per-track outputs)
from .dynamics import N_BASIS, WORKSPACE_SIZE, load_margin_of, load_moments_at, rhs_ws, state_derivative
from .dynamics import solve_unknowns_from_basis as solve_from_basis_inline
from .ground import BASIS_TRACKS, N_THRUST_AFFINE, TH_F0, TH_MX, TH_MY, rmax, rmin
from .kinematics import rear_velocity
from .terradyn import belt_slip, soil_track, soil_track_shear, track_cover

# <generated layout control_header: python -m atvsim.core.layoutgen --write; do not edit>
# the header of the control array c (declared in atvsim.core.layout.CONTROL_HEADER)
DRIVE_KIND = 0  #: 0 four thrust profiles, 1 PI speed hold, 2 power-limited, 3 belt speeds, 4 sprocket torques
STEER_KIND = 1  #: 0 prescribed alpha, 1 steer-moment profile, 2 servo, 3 hydraulic, 4 path following
KP = 2  #: speed-hold proportional gain, N/(m/s)
KI = 3  #: speed-hold integral gain, N/m
FEEDFORWARD = 4  #: speed-hold feedforward thrust (0 without), N
MAX_THRUST = 5  #: speed-hold total-thrust limit, N
FRONT_SHARE = 6  #: thrust split: fraction on the front unit, 1
DIFFERENTIAL = 7  #: thrust split: left/right differential, 1
SERVO_KP = 8  #: servo stiffness, N m/rad
SERVO_KD = 9  #: servo damping, N m s/rad
SERVO_MAX_MOMENT = 10  #: servo moment limit, N m
SERVO_MAX_ANGLE = 11  #: servo reference-angle limit, rad
OFF_FL = 12  #: offset of the thrust profile (thrust drive), front-left
OFF_FR = 13  #: offset of the thrust profile (thrust drive), front-right
OFF_RL = 14  #: offset of the thrust profile (thrust drive), rear-left
OFF_RR = 15  #: offset of the thrust profile (thrust drive), rear-right
OFF_SPEED = 16  #: offset of the reference-speed profile (speed hold)
OFF_STEER = 17  #: offset of the alpha (prescribed, servo) or moment profile
# events, each block (EVENT_BLOCK): on, terminal, direction, then the event's parameters
EV_LIFT_ON = 18  #: lift-off: the load margin crosses the threshold: on (1) or off (0)
EV_LIFT_TERMINAL = 19  #: the event stops the run (1) or is recorded only (0)
EV_LIFT_DIRECTION = 20  #: -1 falling, +1 rising, 0 both
EV_LIFT_THRESHOLD = 21  #: load-margin threshold, 1
EV_ART_ON = 22  #: articulation limit: |alpha| reaches the limit: on (1) or off (0)
EV_ART_TERMINAL = 23  #: the event stops the run (1) or is recorded only (0)
EV_ART_DIRECTION = 24  #: -1 falling, +1 rising, 0 both
EV_ART_LIMIT = 25  #: articulation limit, rad
EV_STALL_ON = 26  #: stall: v1x falls below the speed after a delay: on (1) or off (0)
EV_STALL_TERMINAL = 27  #: the event stops the run (1) or is recorded only (0)
EV_STALL_DIRECTION = 28  #: -1 falling, +1 rising, 0 both
EV_STALL_SPEED = 29  #: stall speed, m/s
EV_STALL_AFTER = 30  #: time before which no stall counts, s
OFF_POWER = 31  #: offset of the power profile (power drive)
MIN_SPEED = 32  #: power drive: the speed below which the thrust no longer rises, m/s
DRIVE_STATES = 33  #: index in the state of the drive's own states (after the base state), or -1
STEER_STATES = 34  #: index in the state of the steering's own states, or -1
DRIVE_N_OUTPUTS = 35  #: number of the drive's own outputs (columns after the base outputs)
STEER_N_OUTPUTS = 36  #: number of the steering's own outputs (after the drive's)
DRIVE_BLOCK = 37  #: first slot of the drive modes of the terramechanics (to STEER_BLOCK)
# drive modes on soil (terramechanics): the tracks are driven through their belts
ACTUATOR = 37  #: speed hold: what the PI acts through (ACTUATOR_THRUST, _BELT_SPEED, _TORQUE)
OFF_TRACK_FL = 38  #: offset of the track's profile: belt speed (m/s) or sprocket torque (N m), front-left
OFF_TRACK_FR = 39  #: offset of the track's profile: belt speed (m/s) or sprocket torque (N m), front-right
OFF_TRACK_RL = 40  #: offset of the track's profile: belt speed (m/s) or sprocket torque (N m), rear-left
OFF_TRACK_RR = 41  #: offset of the track's profile: belt speed (m/s) or sprocket torque (N m), rear-right
BELT_RATIO_FL = 42  #: speed hold through the belts: belt speed over the commanded speed, front-left, 1
BELT_RATIO_FR = 43  #: speed hold through the belts: belt speed over the commanded speed, front-right, 1
BELT_RATIO_RL = 44  #: speed hold through the belts: belt speed over the commanded speed, rear-left, 1
BELT_RATIO_RR = 45  #: speed hold through the belts: belt speed over the commanded speed, rear-right, 1
MAX_BELT_SPEED = 46  #: speed hold through the belts: limit of the commanded belt speed, m/s
MAX_TORQUE = 47  #: speed hold through the sprockets: limit of the total sprocket torque, N m
# slots 48-69: free for further drive modes
STEER_BLOCK = 70  #: first slot of the steering modes of the real vehicle (atvsim.core.artsteer)
# slots 70-109: the steering block, declared in STEER_HEADER (atvsim.core.artsteer)
HEADER_SIZE = 110  #: length of the header; the profiles and the path follow it
# </generated layout control_header>
# <generated layout event_block: python -m atvsim.core.layoutgen --write; do not edit>
# one event's block in the header, from its first slot (EVENT_BASE) (declared in atvsim.core.layout.EVENT_BLOCK)
EVENT_ON = 0  #: on (1) or off (0)
EVENT_TERMINAL = 1  #: the event stops the run (1)
EVENT_DIRECTION = 2  #: -1 falling, +1 rising, 0 both
EVENT_PARAMETERS = 3  #: first of the event's own parameters
# </generated layout event_block>
# <generated layout profile: python -m atvsim.core.layoutgen --write; do not edit>
# a profile at its offset o in c (relative slots) (declared in atvsim.core.layout.PROFILE)
PROFILE_KIND = 0  #: PROFILE_PWL or PROFILE_SINE
# piecewise linear: n knots, times at PWL_KNOTS, then the n values
PWL_N = 1  #: number of knots n
PWL_KNOTS = 2  #: first knot time (n times, then n values)
# </generated layout profile>
# <generated layout sine: python -m atvsim.core.layoutgen --write; do not edit>
# a sine profile at its offset o in c (relative slots) (declared in atvsim.core.layout.SINE)
SINE_AMPLITUDE = 1  #: amplitude, unit of the profile
SINE_PERIOD = 2  #: period, s
SINE_OFFSET = 3  #: offset, unit of the profile
SINE_PHASE = 4  #: phase, rad
SINE_SIZE = 5  #: slots of a sine profile
# </generated layout sine>
# <generated layout profile_values: python -m atvsim.core.layoutgen --write; do not edit>
# the columns of eval_profile's output (declared in atvsim.core.layout.PROFILE_VALUES)
PV_VALUE = 0  #: the profile's value
PV_RATE = 1  #: its first time derivative
PV_ACCELERATION = 2  #: its second time derivative
N_PROFILE_VALUES = 3  #: columns of eval_profile's output
# </generated layout profile_values>
assert AS.HY_MODEL == STEER_BLOCK and AS.BLOCK_END == HEADER_SIZE  # the steering block of atvsim.core.artsteer

N_EVENTS = 3
EVENT_LIFT_OFF = 0
EVENT_ARTICULATION_LIMIT = 1
EVENT_STALL = 2
EVENT_BASE = (EV_LIFT_ON, EV_ART_ON, EV_STALL_ON)  #: first slot of each event's block

PROFILE_PWL = 0
PROFILE_SINE = 1

DRIVE_THRUST = 0
DRIVE_SPEED_HOLD = 1
DRIVE_POWER = 2
DRIVE_TRACK_SPEED = 3  #: the four belt speeds as profiles (soil)
DRIVE_TORQUE = 4  #: the four sprocket torques as profiles, the belt speeds as states (soil)
ACTUATOR_THRUST = 0
ACTUATOR_BELT_SPEED = 1
ACTUATOR_TORQUE = 2

#: The outputs of the drives on soil (`soil_outputs`), per track (1L, 1R, 2L, 2R) and then for the
#: vehicle; a drive on soil declares them in this order.
# <generated layout soil_outputs: python -m atvsim.core.layoutgen --write; do not edit>
# the outputs of the drives on soil, from their first column (declared in atvsim.core.layout.SOIL_OUTPUTS)
SO_SLIP = 0  #: track slip (vt - v) / max(|vt|, |v|); 1 - v / vt when driving (4 slots, one per track 1L 1R 2L 2R), 1
SO_BELT_SPEED = 4  #: belt speed relative to the body (4 slots, one per track 1L 1R 2L 2R), m/s
SO_THRUST = 8  #: shear thrust of the soil on the track (4 slots, one per track 1L 1R 2L 2R), N
SO_COMPACTION = 12  #: Bekker compaction resistance of the track (4 slots, one per track 1L 1R 2L 2R), N
SO_SINKAGE = 16  #: Bekker sinkage of the track (4 slots, one per track 1L 1R 2L 2R), m
SO_SPROCKET_TORQUE = 20  #: sprocket torque (4 slots, one per track 1L 1R 2L 2R), N m
SO_SPROCKET_POWER = 24  #: sprocket power (4 slots, one per track 1L 1R 2L 2R), W
SO_DRAWBAR_PULL = 28  #: net longitudinal ground force of the four tracks (shear - compaction), N
SO_TRACTIVE_EFFICIENCY = 29  #: power of the ground forces on the hulls / sprocket power (0 where either is not positive), 1
SO_SPROCKET_POWER_TOTAL = 30  #: total sprocket power, W
SO_SLIDING_POWER = 31  #: power dissipated by the belts' sliding over the soil, W
SO_COMPACTION_POWER = 32  #: power spent on compaction, W
N_SOIL_OUTPUT = 33  #: number of the soil drives' outputs
SOIL_OUTPUT_NAMES = (
    "slip_1L", "slip_1R", "slip_2L", "slip_2R", "belt_speed_1L", "belt_speed_1R", "belt_speed_2L",
    "belt_speed_2R", "thrust_1L", "thrust_1R", "thrust_2L", "thrust_2R", "compaction_1L", "compaction_1R",
    "compaction_2L", "compaction_2R", "sinkage_1L", "sinkage_1R", "sinkage_2L", "sinkage_2R",
    "sprocket_torque_1L", "sprocket_torque_1R", "sprocket_torque_2L", "sprocket_torque_2R",
    "sprocket_power_1L", "sprocket_power_1R", "sprocket_power_2L", "sprocket_power_2R", "drawbar_pull",
    "tractive_efficiency", "sprocket_power", "sliding_power", "compaction_power",
)
# </generated layout soil_outputs>
STEER_PRESCRIBED = 0
STEER_MOMENT = 1
STEER_SERVO = 2
STEER_HYDRAULIC = 3  #: hydraulic cylinders (`atvsim.core.artsteer`, header slots 70-109)
STEER_PATH = 4  #: path following (`atvsim.core.artsteer`), on an ideal servo or the hydraulic steering


@inline
def profile_at(c, o, t):
    """(value, first derivative, second derivative) at time ``t`` of the profile stored at offset ``o``."""
    kind = int(c[o + PROFILE_KIND])
    if kind == PROFILE_SINE:
        amp, period, off, phase = c[o + SINE_AMPLITUDE], c[o + SINE_PERIOD], c[o + SINE_OFFSET], c[o + SINE_PHASE]
        w = 2.0 * math.pi / period
        arg = w * t + phase
        return off + amp * math.sin(arg), amp * w * math.cos(arg), -amp * w * w * math.sin(arg)
    n = int(c[o + PWL_N])
    ot = o + PWL_KNOTS
    ov = o + PWL_KNOTS + n
    # i = number of knots <= t, minus 1 (bisect_right)
    lo, hi = 0, n
    while lo < hi:
        mid = (lo + hi) // 2
        if t < c[ot + mid]:
            hi = mid
        else:
            lo = mid + 1
    i = lo - 1
    if i < 0:
        return c[ov], 0.0, 0.0
    if i >= n - 1:
        return c[ov + n - 1], 0.0, 0.0  # not a slot: the last knot's value
    dt = c[ot + i + 1] - c[ot + i]  # not a slot: the next knot
    slope = (c[ov + i + 1] - c[ov + i]) / dt if dt > 0.0 else 0.0  # not a slot: the next knot
    return c[ov + i] + slope * (t - c[ot + i]), slope, 0.0


@inline
def split_thrust(total, front_share, differential):
    """Share a total thrust (N) among the four tracks: (front-left, front-right, rear-left, rear-right).

    ``front_share`` of it on the front unit; on each unit the right track gets
    ``(1 + d) / 2`` and the left ``(1 - d) / 2`` (``d = differential``; d > 0 turns left).
    """
    f = total * front_share
    r = total - f
    d = differential
    return f * (1.0 - d) / 2.0, f * (1.0 + d) / 2.0, r * (1.0 - d) / 2.0, r * (1.0 + d) / 2.0


@inline
def effective_state(c, t, x, xe):
    """Copy ``x`` into ``xe`` with alpha and its rate from the profile when alpha is prescribed."""
    for i in range(x.shape[0]):
        xe[i] = x[i]
    if int(c[STEER_KIND]) == STEER_PRESCRIBED:
        a, da, _ = profile_at(c, int(c[OFF_STEER]), t)
        xe[S.ALPHA] = a
        xe[S.DALPHA] = da


@inline
def inputs(p, c, t, xe, u):
    """Fill the input vector ``u`` at time ``t`` and effective state ``xe``; returns the speed-error rate."""
    rate = 0.0
    sk = int(c[STEER_KIND])
    aref = cap = 0.0
    if sk == STEER_PATH:
        # the hydraulic and path laws take the real parts: they are not written for complex states, and the
        # complex-step linearisation (atvsim.analysis.linearize) refuses these modes by name
        aref, _, _, _, _, cap = AS.path_command(p, c, xe.real)
    dk = int(c[DRIVE_KIND])
    ib = belt_states(c)
    for k in range(S.N_TRACKS):
        u[S.VT1L + k] = xe[ib + k] if ib >= 0 else 0.0
        u[S.TQ1L + k] = 0.0
    if dk == DRIVE_THRUST:
        u[S.T1L] = profile_at(c, int(c[OFF_FL]), t)[0]
        u[S.T1R] = profile_at(c, int(c[OFF_FR]), t)[0]
        u[S.T2L] = profile_at(c, int(c[OFF_RL]), t)[0]
        u[S.T2R] = profile_at(c, int(c[OFF_RR]), t)[0]
    elif dk == DRIVE_SPEED_HOLD:
        ref = profile_at(c, int(c[OFF_SPEED]), t)[0]
        if sk == STEER_PATH and c[AS.PF_SPEED_ON] > 0.5:  # the path's speed cap
            ref = rmin(ref, cap)
        e = ref - xe[S.V1X]
        rate = e
        total = c[KP] * e + c[KI] * xe[S.SPEED_ERROR_INTEGRAL] + c[FEEDFORWARD]
        act = int(c[ACTUATOR])
        if act == ACTUATOR_BELT_SPEED:  # belt speed = ratio x (v_ref + PI); the integral supplies the slip
            vmax = c[MAX_BELT_SPEED]
            cmd = rmin(rmax(ref + total, -vmax), vmax)
            u[S.T1L] = u[S.T1R] = u[S.T2L] = u[S.T2R] = 0.0
            for k in range(S.N_TRACKS):
                u[S.VT1L + k] = c[BELT_RATIO_FL + k] * cmd
        elif act == ACTUATOR_TORQUE:  # total sprocket torque from the PI, shared like a thrust
            mt = c[MAX_TORQUE]
            total = rmin(rmax(total, -mt), mt)  # rmin/rmax: the builtins on floats, complex-step safe
            u[S.T1L] = u[S.T1R] = u[S.T2L] = u[S.T2R] = 0.0
            u[S.TQ1L], u[S.TQ1R], u[S.TQ2L], u[S.TQ2R] = split_thrust(total, c[FRONT_SHARE], c[DIFFERENTIAL])
        else:
            mt = c[MAX_THRUST]
            total = rmin(rmax(total, -mt), mt)  # rmin/rmax: the builtins on floats, complex-step safe
            u[S.T1L], u[S.T1R], u[S.T2L], u[S.T2R] = split_thrust(total, c[FRONT_SHARE], c[DIFFERENTIAL])
    # --8<-- [start:power-law]
    elif dk == DRIVE_POWER:  # total thrust P / v, limited at low speed by min_speed and max_thrust
        power = profile_at(c, int(c[OFF_POWER]), t)[0]
        total = rmin(power / rmax(xe[S.V1X], c[MIN_SPEED]), c[MAX_THRUST])
        u[S.T1L], u[S.T1R], u[S.T2L], u[S.T2R] = split_thrust(total, c[FRONT_SHARE], c[DIFFERENTIAL])
    # --8<-- [end:power-law]
    elif dk == DRIVE_TRACK_SPEED:
        u[S.T1L] = u[S.T1R] = u[S.T2L] = u[S.T2R] = 0.0
        for k in range(S.N_TRACKS):
            u[S.VT1L + k] = profile_at(c, int(c[OFF_TRACK_FL + k]), t)[0]
    elif dk == DRIVE_TORQUE:
        u[S.T1L] = u[S.T1R] = u[S.T2L] = u[S.T2R] = 0.0
        for k in range(S.N_TRACKS):
            u[S.TQ1L + k] = profile_at(c, int(c[OFF_TRACK_FL + k]), t)[0]
    u[S.STEER_MOMENT] = 0.0
    u[S.DDALPHA] = 0.0
    if sk == STEER_PRESCRIBED:
        u[S.DDALPHA] = profile_at(c, int(c[OFF_STEER]), t)[2]
    elif sk == STEER_MOMENT:
        u[S.STEER_MOMENT] = profile_at(c, int(c[OFF_STEER]), t)[0]
    elif sk == STEER_SERVO:
        ref, dref, _ = profile_at(c, int(c[OFF_STEER]), t)
        u[S.STEER_MOMENT] = servo_moment(c, ref, dref, xe)
    elif sk == STEER_HYDRAULIC:
        cmd = profile_at(c, int(c[OFF_STEER]), t)[0]
        u[S.STEER_MOMENT] = AS.hydraulic_moment(c, xe.real, AS.valve_opening(c, xe[S.ALPHA].real, cmd, cmd))
    elif sk == STEER_PATH:
        if int(c[AS.PF_ACTUATOR]) == AS.PF_HYDRAULIC:
            u[S.STEER_MOMENT] = AS.hydraulic_moment(c, xe.real, AS.valve_opening(c, xe[S.ALPHA].real, 0.0, aref))
        else:
            u[S.STEER_MOMENT] = servo_moment(c, aref, 0.0, xe)
    return rate


@inline
def servo_moment(c, ref, dref, xe):
    """The servo law: ``clip(kp (ref - alpha) + kd (dref - dalpha), +-max_moment)``, the reference clipped, N m."""
    lim = c[SERVO_MAX_ANGLE]
    if abs(ref) >= lim:
        ref = math.copysign(lim, ref)
        dref = 0.0
    m = c[SERVO_KP] * (ref - xe[S.ALPHA]) + c[SERVO_KD] * (dref - xe[S.DALPHA])
    mm = c[SERVO_MAX_MOMENT]
    return rmin(rmax(m, -mm), mm)


@inline
def steer_state_rates(p, c, t, xe, dx):
    """Write the derivatives of the steering's own states (``c[STEER_STATES]`` on) into ``dx``."""
    sk = int(c[STEER_KIND])
    if sk == STEER_HYDRAULIC:
        cmd = profile_at(c, int(c[OFF_STEER]), t)[0]
        AS.hydraulic_rates(c, xe.real, AS.valve_opening(c, xe[S.ALPHA].real, cmd, cmd), dx)
    elif sk == STEER_PATH:
        aref, _, _, _, srate, _ = AS.path_command(p, c, xe.real)
        dx[int(c[AS.PF_STATE])] = srate
        if int(c[AS.PF_ACTUATOR]) == AS.PF_HYDRAULIC:
            AS.hydraulic_rates(c, xe.real, AS.valve_opening(c, xe[S.ALPHA].real, 0.0, aref), dx)


@inline
def belt_states(c):
    """Index in the state of the four belt speeds (front-left, front-right, rear-left, rear-right), or -1.

    The sprocket-torque drives (`DRIVE_TORQUE`, a speed hold through `ACTUATOR_TORQUE`) carry the
    belt speeds as states; the other drives have none.
    """
    dk = int(c[DRIVE_KIND])
    if dk == DRIVE_TORQUE or (dk == DRIVE_SPEED_HOLD and int(c[ACTUATOR]) == ACTUATOR_TORQUE):
        return int(c[DRIVE_STATES])
    return -1


@inline
def belt_rates(p, c, xe, u, z, basis, dx):
    """dv_t/dt of the belt states of a sprocket-torque drive into ``dx`` (nothing for other drives).

    Each track: ``J domega/dt = T - r F_x`` with ``v_t = r omega``, so
    ``dv_t/dt = r (T - r F_x) / J``; ``F_x`` is the track's shear thrust at the solved load
    moments (its affine form is in ``basis[BASIS_TRACKS:N_BASIS]``, `atvsim.core.terradyn.soil_basis`). The
    compaction resistance acts on the running gear, not through the sprocket. A closed belt
    loop has no net momentum relative to the hull, so the hull equations see the belts only
    through the shear forces.
    """
    ib = belt_states(c)
    if ib < 0:
        return
    dda = u[S.DDALPHA] if mode_of(c) == S.MODE_PRESCRIBED else z[S.DDALPHA_OR_M]
    mx1, my1, mx2, my2, _, _, _, _ = load_moments_at(p, xe, z[S.DV1X], z[S.DV1Y], z[S.DW1], dda,
                                                     z[S.JOINT_FX], z[S.JOINT_FY])
    for k in range(S.N_TRACKS):
        unit = k // S.TRACKS_PER_UNIT
        mx = mx1 if unit == 0 else mx2
        my = my1 if unit == 0 else my2
        o = BASIS_TRACKS + N_THRUST_AFFINE * k
        fx = basis[o + TH_F0] + mx * basis[o + TH_MX] + my * basis[o + TH_MY]
        q = unit * P.SOIL_UNIT_STRIDE
        r = p[q + P.SPROCKET_RADIUS1]
        dx[ib + k] = r * (u[S.TQ1L + k] - r * fx) / p[q + P.TRACK_INERTIA1]


@inline
def mode_of(c):
    """Steering mode of the dynamics (MODE_PRESCRIBED or MODE_MOMENT)."""
    return S.MODE_PRESCRIBED if int(c[STEER_KIND]) == STEER_PRESCRIBED else S.MODE_MOMENT


@inline
def full_rhs(p, c, t, x, xe, u, z, dx, ws):
    """dx/dt at (t, x) with the inputs of ``c``; also fills xe, u, z. Returns False if singular.

    ``ws`` is scratch space of `RHS_WORKSPACE` floats.
    """
    effective_state(c, t, x, xe)
    rate = inputs(p, c, t, xe, u)
    ok = rhs_ws(p, xe, u, mode_of(c), dx, z, ws)
    dx[S.SPEED_ERROR_INTEGRAL] = rate
    if c[STEER_STATES] >= 0.0:
        steer_state_rates(p, c, t, xe, dx)
    belt_rates(p, c, xe, u, z, ws, dx)
    return ok


#: Scratch floats `full_rhs` needs.
RHS_WORKSPACE = N_BASIS + WORKSPACE_SIZE


@inline
def load_margin(p, c, xe, u, z):
    """Smallest normal load relative to its unit's mean (< 0: lift-off), from a solved state."""
    return load_margin_of(p, xe, z, mode_of(c), u)


@inline
def steer_moment_of(c, u, z):
    """The steer moment acting (solved in prescribed mode, the input otherwise), N m."""
    if mode_of(c) == S.MODE_PRESCRIBED:
        return z[S.DDALPHA_OR_M]
    return u[S.STEER_MOMENT]


@inline
def track_power(p, xe, u):
    """Sum over the four tracks of thrust x track-line forward speed, W."""
    hb = 0.5 * p[P.B]
    v1x, w1 = xe[S.V1X], xe[S.W1]
    v2x, _, w2 = rear_velocity(v1x, xe[S.V1Y], w1, xe[S.ALPHA], xe[S.DALPHA], p[P.L1H], p[P.L2H])
    return (u[S.T1L] * (v1x - w1 * hb) + u[S.T1R] * (v1x + w1 * hb)
            + u[S.T2L] * (v2x - w2 * hb) + u[S.T2R] * (v2x + w2 * hb))


@inline
def drive_power(p, c, xe, u, z):
    """Power the drive delivers, W: on soil the sprocket power (`sprocket_power`), else `track_power`."""
    if int(p[P.TERRAIN_KIND]) == P.TERRAIN_SOIL:
        return sprocket_power(p, c, xe, u, z)
    return track_power(p, xe, u)


@inline
def sprocket_power(p, c, xe, u, z):
    """Sum over the four sprockets of torque x rate, W (soil).

    Torque drives: ``T v_t / r``; belt-speed drives: ``F_x v_t``, the shear thrust at the
    solved loads (the torque that holds the belt speed is ``r F_x``).
    """
    total = 0.0
    if belt_states(c) >= 0:
        for k in range(S.N_TRACKS):
            total += u[S.TQ1L + k] * u[S.VT1L + k] / p[(k // S.TRACKS_PER_UNIT) * P.SOIL_UNIT_STRIDE + P.SPROCKET_RADIUS1]
        return total
    dda = u[S.DDALPHA] if mode_of(c) == S.MODE_PRESCRIBED else z[S.DDALPHA_OR_M]
    mx1, my1, mx2, my2, _, _, _, _ = load_moments_at(p, xe, z[S.DV1X], z[S.DV1Y], z[S.DW1], dda,
                                                     z[S.JOINT_FX], z[S.JOINT_FY])
    v1x, v1y, w1 = xe[S.V1X], xe[S.V1Y], xe[S.W1]
    v2x, v2y, w2 = rear_velocity(v1x, v1y, w1, xe[S.ALPHA], xe[S.DALPHA], p[P.L1H], p[P.L2H])
    for k in range(S.N_TRACKS):
        side = 1.0 if k % S.TRACKS_PER_UNIT == 0 else -1.0
        vt = u[S.VT1L + k]
        if k < 2:
            vx, vy, w, mx, my = v1x, v1y, w1, mx1, my1
        else:
            vx, vy, w, mx, my = v2x, v2y, w2, mx2, my2
        fx, _, _ = soil_track_shear(p, k // S.TRACKS_PER_UNIT, vx, vy, w, vt, side, mx, my)
        total += fx * vt
    return total


@inline
def soil_outputs(p, c, xe, u, z, out, o):
    """The outputs `SOIL_OUTPUT_NAMES` at a solved point into ``out[o:o+33]``.

    Per track (1L, 1R, 2L, 2R): slip (`atvsim.core.terradyn.belt_slip` of the belt speed and
    the track line's forward speed ``v_x - w y``), belt speed (m/s), shear thrust F_x (N),
    compaction resistance (N), sinkage (m), sprocket torque (N m: the input of a torque
    drive, else ``r F_x``) and sprocket power (W, torque x v_t / r). For the vehicle: the
    drawbar pull (the sum of the four tracks' net longitudinal ground forces, shear plus
    compaction and bulldozing, each in its unit's frame, N), the tractive efficiency (the power of the
    ground forces on the hulls, ``sum F_x v_x + F_y v_y + M_z w`` over the tracks, over the
    sprocket power; 0 where either is not positive: running straight with a drawbar load
    it is ``DP v / P``), the total sprocket power, the power dissipated by the belts'
    sliding over the soil and the power spent on compaction (W; with bulldozing on, compaction
    plus bulldozing ahead of the tracks and by their side walls, `atvsim.core.terradyn.soil_track`).
    """
    dda = u[S.DDALPHA] if mode_of(c) == S.MODE_PRESCRIBED else z[S.DDALPHA_OR_M]
    mx1, my1, mx2, my2, _, _, _, _ = load_moments_at(p, xe, z[S.DV1X], z[S.DV1Y], z[S.DW1], dda,
                                                     z[S.JOINT_FX], z[S.JOINT_FY])
    v1x, v1y, w1 = xe[S.V1X], xe[S.V1Y], xe[S.W1]
    v2x, v2y, w2 = rear_velocity(v1x, v1y, w1, xe[S.ALPHA], xe[S.DALPHA], p[P.L1H], p[P.L2H])
    hb = 0.5 * p[P.B]
    torque_drive = belt_states(c) >= 0
    dp = ptot = slide = comp = pbody = 0.0
    for k in range(S.N_TRACKS):
        unit = k // S.TRACKS_PER_UNIT
        side = 1.0 if k % S.TRACKS_PER_UNIT == 0 else -1.0
        if unit == 0:
            vx, vy, w, mx, my = v1x, v1y, w1, mx1, my1
        else:
            vx, vy, w, mx, my = v2x, v2y, w2, mx2, my2
        vt = u[S.VT1L + k]
        cov = track_cover(p, unit, side, v1x, v1y, w1, xe[S.ALPHA])
        fx, fy, mz, fxc, rc, zk, diss, _, fyw, mzw = soil_track(p, unit, vx, vy, w, vt, side, mx, my, cov)
        r = p[unit * P.SOIL_UNIT_STRIDE + P.SPROCKET_RADIUS1]
        vline = vx - w * side * hb
        tq = u[S.TQ1L + k] if torque_drive else r * fx
        pw = tq * vt / r
        out[o + SO_SLIP + k] = belt_slip(vt, vline)
        out[o + SO_BELT_SPEED + k] = vt
        out[o + SO_THRUST + k] = fx
        out[o + SO_COMPACTION + k] = rc
        out[o + SO_SINKAGE + k] = zk
        out[o + SO_SPROCKET_TORQUE + k] = tq
        out[o + SO_SPROCKET_POWER + k] = pw
        dp += fx + fxc
        pwall = fyw * vy + mzw * w
        pbody += fx * vx + fy * vy + mz * w + fxc * vline + pwall
        ptot += pw
        slide += diss
        comp -= fxc * vline + pwall
    out[o + SO_DRAWBAR_PULL] = dp
    out[o + SO_TRACTIVE_EFFICIENCY] = pbody / ptot if (ptot > 0.0 and pbody > 0.0) else 0.0
    out[o + SO_SPROCKET_POWER_TOTAL] = ptot
    out[o + SO_SLIDING_POWER] = slide
    out[o + SO_COMPACTION_POWER] = comp


@inline
def drive_outputs(p, c, t, xe, u, z, out, o):
    """Write the drive's own outputs (``c[DRIVE_N_OUTPUTS]`` of them) into ``out[o:]``.

    The drives on soil write `SOIL_OUTPUT_NAMES` (`soil_outputs`); the other drives have none.
    """
    if int(c[DRIVE_N_OUTPUTS]) > 0 and int(p[P.TERRAIN_KIND]) == P.TERRAIN_SOIL:
        soil_outputs(p, c, xe, u, z, out, o)


@inline
def steer_outputs(p, c, t, xe, u, z, out, o):
    """Write the steering's own outputs (``c[STEER_N_OUTPUTS]`` of them) into ``out[o:]``.

    Hydraulic steering: `atvsim.core.artsteer.HYDRAULIC_OUTPUTS`; path following:
    `atvsim.core.artsteer.PATH_OUTPUTS`, then the hydraulic ones with the hydraulic actuator.
    """
    sk = int(c[STEER_KIND])
    if sk == STEER_HYDRAULIC:
        cmd = profile_at(c, int(c[OFF_STEER]), t)[0]
        AS.hydraulic_outputs(c, xe.real, AS.valve_opening(c, xe[S.ALPHA].real, cmd, cmd), u[S.STEER_MOMENT], out, o)
    elif sk == STEER_PATH:
        aref, e, he, sp, _, cap = AS.path_command(p, c, xe.real)
        out[o + AS.PO_CROSS_TRACK] = e
        out[o + AS.PO_HEADING_ERROR] = he
        out[o + AS.PO_ALPHA_REF] = aref
        out[o + AS.PO_PATH_S] = sp
        out[o + AS.PO_SPEED_CAP] = cap
        if int(c[AS.PF_ACTUATOR]) == AS.PF_HYDRAULIC:
            AS.hydraulic_outputs(c, xe.real, AS.valve_opening(c, xe[S.ALPHA].real, 0.0, aref), u[S.STEER_MOMENT], out,
                                 o + AS.N_PATH_OUTPUTS)


# ------------------------------------------------------------------ compiled entry points for Python callers
@jit
def eval_profile(c, o, t, out):
    """Value, rate and second derivative of the profile at offset ``o`` at the times ``t`` (into ``out`` (n, 3))."""
    for i in range(t.shape[0]):
        a, b, d = profile_at(c, o, t[i])
        out[i, PV_VALUE] = a
        out[i, PV_RATE] = b
        out[i, PV_ACCELERATION] = d


@jit
def eval_inputs(p, c, t, x, xe, u):
    """Effective state ``xe`` and inputs ``u`` at (t, x); returns the rate of the speed-error integral."""
    effective_state(c, t, x, xe)
    return inputs(p, c, t, xe, u)


@jit
def eval_rhs(p, c, t, x, xe, u, z, dx):
    """`full_rhs` for Python callers (allocates its scratch); returns False if singular."""
    ws = np.empty(RHS_WORKSPACE)
    return full_rhs(p, c, t, x, xe, u, z, dx, ws)


@jit
def eval_rhs_from_basis(p, c, t, x, basis, xe, u, z, dx):
    """`eval_rhs` with a ground-force basis computed outside (user terrain models).

    ``xe`` must already hold the effective state (`eval_inputs`), from which the caller
    computed ``basis``.
    """
    rate = inputs(p, c, t, xe, u)
    mode = mode_of(c)
    ok = solve_from_basis_inline(p, xe, u, mode, basis, z)
    state_derivative(p, xe, u, mode, z, dx)
    dx[S.SPEED_ERROR_INTEGRAL] = rate
    if c[STEER_STATES] >= 0.0:
        steer_state_rates(p, c, t, xe, dx)
    return ok
