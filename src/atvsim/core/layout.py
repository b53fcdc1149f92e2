"""The layout of every packed array of the core, declared once (plain Python, nothing compiled).

Each slot of the parameter array ``p`` and of the control header ``c``, each
entry of the state, the inputs and the unknowns, each output column, each block
of the affine ground-force basis and of the loop scratch, and each slot of an
event block and of the run info is declared here with its name, unit, size and
description. The compiled code reads plain integer module constants (numba
freezes module globals that are ints), so `atvsim.core.layoutgen` writes them,
between markers, into the modules that own them (``params.py``, ``state.py``,
``controls.py`` ...)::

    python -m atvsim.core.layoutgen --write    # rewrite the generated blocks
    python -m atvsim.core.layoutgen --check    # exit 1 if a block is not current

``tests/core/test_layout_declaration.py`` fails when a generated block is not
what the generator writes now, and when a bare integer index into a packed
array appears in ``src/``. Output labels, units and descriptions
(``atvsim.sim.results.UNITS``) read the same declaration
(`atvsim.core.slots.units`).

Adding a slot: declare it here (in the free slots of its block, or before the
block's closing mark), run the generator, then ``python -m atvsim.core.precompile``
(the core changed).
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Slot:
    """One named slot (or a run of ``size`` slots) of a packed array.

    ``name`` is the integer constant the core reads (the slot's offset), ``unit`` the SI unit
    ("1" dimensionless, "" none: a flag, a kind or an index), ``label`` the name of the
    quantity in results and tables (states, inputs, outputs; "" for none).
    """

    name: str  #: "" for a slot another layout names (no constant)
    unit: str
    description: str
    size: int | str = 1  #: a count, or the name of another layout's constant (``"N_INPUT"``)
    label: str = ""


@dataclass(frozen=True)
class Mark:
    """A constant equal to the current offset (a block start, or the size of the array so far)."""

    name: str
    description: str


@dataclass(frozen=True)
class Reserve:
    """Slots up to ``until`` (exclusive) left free for a block declared elsewhere or for later."""

    until: int
    description: str


@dataclass(frozen=True)
class Note:
    """A comment line in the generated block."""

    text: str


Item = Slot | Mark | Reserve | Note


@dataclass(frozen=True)
class Layout:
    """A packed array (or one block of it) and the module whose generated block holds its constants."""

    key: str
    module: str
    title: str
    items: tuple[Item, ...]
    start: int = 0
    names: str = ""  #: if given, the generated block also defines this tuple of the slots' labels


def _s(name: str, unit: str, description: str, label: str = "", size: int | str = 1) -> Slot:
    return Slot(name, unit, description, size, label)


def _unit_params(k: int, front: bool) -> tuple[Item, ...]:
    which = "front" if front else "rear"
    return (
        _s(f"M{k}", "kg", f"mass of the {which} unit"),
        _s(f"I{k}Z", "kg m^2", f"yaw moment of inertia of the {which} unit about its CG"),
        _s(f"L{k}H", "m", f"distance {which} CG -> articulation joint"),
        _s(f"L{k}", "m", f"track ground-contact length of the {which} unit"),
        _s(f"H{k}C", "m", f"CG height of the {which} unit"),
        _s(f"N{k}", "1", f"road wheels per side on the {which} unit (stored as float)"),
    )


def _soil_unit(k: int) -> tuple[Item, ...]:
    unit = "front" if k == 1 else "rear"
    return (
        _s(f"TRACK_WIDTH{k}", "m", f"track width b of the {unit} unit"),
        _s(f"SPROCKET_RADIUS{k}", "m", f"sprocket pitch radius of the {unit} unit (belt speed = radius x rate)"),
        _s(f"TRACK_INERTIA{k}", "kg m^2", f"rotary inertia of sprocket, belt and running gear, {unit} (0: not given)"),
        _s(f"COMPACTION_R0_{k}", "N", f"Bekker compaction resistance of one {unit} track at its static load"),
        _s(f"COMPACTION_SLOPE{k}", "1", "its derivative with respect to the track load at the static load"),
    )


PARAMS = Layout("params", "params", "the flat model parameter array p (SI units)", (
    Note("front unit (1)"), *_unit_params(1, True),
    Note("rear unit (2)"), *_unit_params(2, False),
    Note("shared"),
    _s("B", "m", "track gauge (distance between track centre lines)"),
    _s("HH", "m", "height of the articulation joint"),
    Mark("VEHICLE_SIZE", "length of the flat vehicle parameter array"),
    Note("model block, after the vehicle block (see atvsim.model.assembly.model_array)"),
    _s("G", "m/s^2", "gravitational acceleration"),
    _s("TERRAIN_KIND", "", "0 = firm ground (loads under road wheels), 1 = soft ground (uniform pressure), 2 = soil"),
    _s("C_LAT", "1", "lateral (steer) resistance coefficient: mu on firm, eps_steer on soft ground"),
    _s("C_LON", "1", "longitudinal (motion) resistance coefficient: f_r on firm, eps_long on soft ground"),
    _s("EPS", "m/s", "regularisation speed of sign(): sign(s) -> clip(s / EPS, -1, 1) (0 = hard sign)"),
    _s("FORMULATION", "", "0 = consistent Newton-Euler (the default), 1 = the paper's (26)-(33) as printed"),
    Note("the three departures of the paper's formulation from the consistent one (each 1.0 = on)"),
    _s("PAPER_CENTRIFUGAL", "", "add the centrifugal force F_ic = m_i v_i^2 / R_i (32) in (26)-(31)"),
    _s("PAPER_ICR_MOMENTS", "", "Euler equations (28), (31) about the instantaneous steering centre, not the CG"),
    _s("PAPER_CENTRIFUGAL_LOADS", "", "load transfer (16), (21), (22) from F_ic at h_ic instead of -m_i a_i"),
    Note("terrain plane (docs/slopes-hydraulics.md): X1, Y1, theta1 are coordinates in the plane's frame"),
    _s("SLOPE_ANGLE", "rad", "angle a of the plane to the horizontal (its steepest slope), 0 <= a < pi/2"),
    _s("SLOPE_HEADING", "rad", "heading psi of the fall line (the downhill direction) in the plane frame"),
    Mark("SOIL_BLOCK", "first slot of the block of the soil model (terramechanics), to MODEL_SIZE"),
    Note("soil (SoilGround, docs/terramechanics.md): the Bekker and Janosi-Hanamoto parameters and the numerics"),
    _s("SOIL_N", "1", "sinkage exponent n"),
    _s("SOIL_KC", "N/m^(n+1)", "cohesive modulus k_c"),
    _s("SOIL_KPHI", "N/m^(n+2)", "frictional modulus k_phi"),
    _s("SOIL_C", "Pa", "cohesion c"),
    _s("SOIL_TANPHI", "1", "tan of the angle of internal shearing resistance"),
    _s("SOIL_K", "m", "shear deformation modulus K"),
    _s("SOIL_PRESSURE", "", "normal-load model (atvsim.core.terra PRESSURE_UNIFORM, _LINEAR, _ROAD_WHEELS)"),
    _s("SOIL_SHEAR", "", "shear-displacement form (atvsim.core.terra SHEAR_BODY, SHEAR_GROUND)"),
    _s("SOIL_ORDER", "", "Gauss-Legendre points per piece of the contact (1 to atvsim.core.terra.MAX_ORDER)"),
    Note("the track geometry each unit's soil contact needs (front block, then the rear block)"),
    *_soil_unit(1), *_soil_unit(2),
    Note("soil memory (atvsim.core.compaction): ruts of the front unit's tracks and of earlier passes"),
    _s("SOIL_RUTS", "", "0 = every track on fresh soil; 1 = rear tracks in the front ruts (first pass); 2 = later"),
    _s("SOIL_KU", "Pa/m", "unloading-reloading stiffness k_u of the soil (inf = rigid)"),
    _s("COMPACTION_RUT_R0_1", "N", "compaction resistance of one front track fully in a rut at its static load"),
    _s("COMPACTION_RUT_SLOPE1", "1", "its derivative with respect to the track load at the static load"),
    _s("COMPACTION_RUT_R0_2", "N", "the same for a rear track"),
    _s("COMPACTION_RUT_SLOPE2", "1", "its derivative with respect to the track load at the static load"),
    Note("track-surface shear strength and bulldozing resistance (atvsim.core.belt), front then rear block"),
    _s("SHEAR_C1", "Pa", "cohesion (soil, grousers: with Bekker's side-shear factor) or belt adhesion, front"),
    _s("SHEAR_TANPHI1", "1", "tan of the shearing angle (soil, grousers) or of the belt-soil friction angle, front"),
    _s("BULLDOZING_R0_1", "N", "Bekker bulldozing resistance of one front track at its static load (0: off)"),
    _s("BULLDOZING_SLOPE1", "1", "its derivative with respect to the track load at the static load"),
    _s("SHEAR_C2", "Pa", "the same for the rear unit"),
    _s("SHEAR_TANPHI2", "1", "the same for the rear unit"),
    _s("BULLDOZING_R0_2", "N", "the same for the rear unit"),
    _s("BULLDOZING_SLOPE2", "1", "the same for the rear unit"),
    _s("WALL1", "1", "bulldozing resistance of a front track's side wall at the static load over that load (0: off)"),
    _s("WALL2", "1", "the same for the rear unit (WALL1 + unit)"),
    Note("bulldozing in a rut (only the layer below the rut's depth is pushed), front then rear, RUT_UNIT_STRIDE apart"),
    _s("BULLDOZING_RUT_R0_1", "N", "bulldozing resistance of one front track fully in a rut at its static load"),
    _s("BULLDOZING_RUT_SLOPE1", "1", "its derivative with respect to the track load at the static load"),
    _s("BULLDOZING_RUT_R0_2", "N", "the same for a rear track"),
    _s("BULLDOZING_RUT_SLOPE2", "1", "its derivative with respect to the track load at the static load"),
    Mark("MODEL_SIZE", "length of the full flat model parameter array"),
))

STATE = Layout("state", "state", "the state x (world pose, articulation, body-frame velocities, controller)", (
    _s("X1", "m", "front CG position, world frame", "x1"),
    _s("Y1", "m", "front CG position, world frame", "y1"),
    _s("THETA1", "rad", "heading", "theta1"),
    _s("ALPHA", "rad", "articulation angle theta1 - theta2", "alpha"),
    _s("V1X", "m/s", "front CG velocity, front body frame", "v1x"),
    _s("V1Y", "m/s", "front CG velocity, front body frame", "v1y"),
    _s("W1", "rad/s", "yaw rate", "w1"),
    _s("DALPHA", "rad/s", "articulation rate", "alpha_rate"),
    _s("SPEED_ERROR_INTEGRAL", "m", "integral of the speed-hold error", "speed_error_integral"),
    Note("drives and steering modes append states of their own; their offsets are in the control header"),
    Mark("N_STATE", "size of the base state"),
), names="STATE_NAMES")

INPUTS = Layout("inputs", "state", "the inputs u of the dynamics", (
    _s("T1L", "N", "driving force of the front-left track"),
    _s("T1R", "N", "driving force of the front-right track"),
    _s("T2L", "N", "driving force of the rear-left track"),
    _s("T2R", "N", "driving force of the rear-right track"),
    _s("STEER_MOMENT", "N m", "steer moment M (+M on the front unit, -M on the rear)"),
    _s("DDALPHA", "rad/s^2", "prescribed articulation acceleration (prescribed mode only)"),
    Note("on soil the tracks are driven through their belts: the thrusts above are 0"),
    _s("VT1L", "m/s", "belt speed of the front-left track relative to the body (sprocket radius x rate)"),
    _s("VT1R", "m/s", "belt speed of the front-right track"),
    _s("VT2L", "m/s", "belt speed of the rear-left track"),
    _s("VT2R", "m/s", "belt speed of the rear-right track"),
    _s("TQ1L", "N m", "sprocket torque of the front-left track (torque drives)"),
    _s("TQ1R", "N m", "sprocket torque of the front-right track"),
    _s("TQ2L", "N m", "sprocket torque of the rear-left track"),
    _s("TQ2R", "N m", "sprocket torque of the rear-right track"),
    Mark("N_INPUT", "size of the input vector"),
))

UNKNOWNS = Layout("unknowns", "state", "the unknowns z of the per-evaluation linear solve", (
    _s("DV1X", "m/s^2", "front CG acceleration dv1x/dt, body frame"),
    _s("DV1Y", "m/s^2", "front CG acceleration dv1y/dt, body frame"),
    _s("DW1", "rad/s^2", "front yaw acceleration"),
    _s("DDALPHA_OR_M", "", "ddalpha (moment mode, rad/s^2) or M (prescribed-alpha mode, N m)"),
    _s("JOINT_FX", "N", "force of the rear unit on the front unit at the joint, front frame x"),
    _s("JOINT_FY", "N", "the same, front frame y"),
    Mark("N_UNKNOWN", "size of the unknown vector"),
))

EQUATIONS = Layout("equations", "state", "the rows of the residual (equations (26)-(31))", (
    _s("EQ_FRONT_X", "N", "front unit, force balance along its x"),
    _s("EQ_FRONT_Y", "N", "front unit, force balance along its y"),
    _s("EQ_FRONT_YAW", "N m", "front unit, yaw moment balance"),
    _s("EQ_REAR_X", "N", "rear unit, force balance along its x"),
    _s("EQ_REAR_Y", "N", "rear unit, force balance along its y"),
    _s("EQ_REAR_YAW", "N m", "rear unit, yaw moment balance"),
    Mark("N_EQUATION", "rows of the residual (= N_UNKNOWN)"),
))


TRACKS = Layout("tracks", "state", "the four tracks, in the order of every per-track block", (
    _s("TRACK_1L", "", "front-left track"),
    _s("TRACK_1R", "", "front-right track"),
    Mark("TRACKS_PER_UNIT", "tracks per unit (track k is on unit k // TRACKS_PER_UNIT, left if k % it == 0)"),
    _s("TRACK_2L", "", "rear-left track"),
    _s("TRACK_2R", "", "rear-right track"),
    Mark("N_TRACKS", "tracks (the per-track blocks of the inputs, the belt states and the soil outputs)"),
))

def _four(prefix: str, unit: str, what: str, suffixes: tuple[str, ...] = ("FL", "FR", "RL", "RR")) -> tuple[Slot, ...]:
    names = {"FL": "front-left", "FR": "front-right", "RL": "rear-left", "RR": "rear-right"}
    return tuple(_s(f"{prefix}{k}", unit, f"{what}, {names[k]}") for k in suffixes)


def _event(tag: str, what: str, params: tuple[Slot, ...]) -> tuple[Item, ...]:
    return (
        _s(f"EV_{tag}_ON", "", f"{what}: on (1) or off (0)"),
        _s(f"EV_{tag}_TERMINAL", "", "the event stops the run (1) or is recorded only (0)"),
        _s(f"EV_{tag}_DIRECTION", "", "-1 falling, +1 rising, 0 both"),
        *params,
    )


CONTROL_HEADER = Layout("control_header", "controls", "the header of the control array c", (
    _s("DRIVE_KIND", "", "0 four thrust profiles, 1 PI speed hold, 2 power-limited, 3 belt speeds, 4 sprocket torques"),
    _s("STEER_KIND", "", "0 prescribed alpha, 1 steer-moment profile, 2 servo, 3 hydraulic, 4 path following"),
    _s("KP", "N/(m/s)", "speed-hold proportional gain"),
    _s("KI", "N/m", "speed-hold integral gain"),
    _s("FEEDFORWARD", "N", "speed-hold feedforward thrust (0 without)"),
    _s("MAX_THRUST", "N", "speed-hold total-thrust limit"),
    _s("FRONT_SHARE", "1", "thrust split: fraction on the front unit"),
    _s("DIFFERENTIAL", "1", "thrust split: left/right differential"),
    _s("SERVO_KP", "N m/rad", "servo stiffness"),
    _s("SERVO_KD", "N m s/rad", "servo damping"),
    _s("SERVO_MAX_MOMENT", "N m", "servo moment limit"),
    _s("SERVO_MAX_ANGLE", "rad", "servo reference-angle limit"),
    *_four("OFF_", "", "offset of the thrust profile (thrust drive)"),
    _s("OFF_SPEED", "", "offset of the reference-speed profile (speed hold)"),
    _s("OFF_STEER", "", "offset of the alpha (prescribed, servo) or moment profile"),
    Note("events, each block (EVENT_BLOCK): on, terminal, direction, then the event's parameters"),
    *_event("LIFT", "lift-off: the load margin crosses the threshold",
            (_s("EV_LIFT_THRESHOLD", "1", "load-margin threshold"),)),
    *_event("ART", "articulation limit: |alpha| reaches the limit",
            (_s("EV_ART_LIMIT", "rad", "articulation limit"),)),
    *_event("STALL", "stall: v1x falls below the speed after a delay",
            (_s("EV_STALL_SPEED", "m/s", "stall speed"), _s("EV_STALL_AFTER", "s", "time before which no stall counts"))),
    _s("OFF_POWER", "", "offset of the power profile (power drive)"),
    _s("MIN_SPEED", "m/s", "power drive: the speed below which the thrust no longer rises"),
    _s("DRIVE_STATES", "", "index in the state of the drive's own states (after the base state), or -1"),
    _s("STEER_STATES", "", "index in the state of the steering's own states, or -1"),
    _s("DRIVE_N_OUTPUTS", "", "number of the drive's own outputs (columns after the base outputs)"),
    _s("STEER_N_OUTPUTS", "", "number of the steering's own outputs (after the drive's)"),
    Mark("DRIVE_BLOCK", "first slot of the drive modes of the terramechanics (to STEER_BLOCK)"),
    Note("drive modes on soil (terramechanics): the tracks are driven through their belts"),
    _s("ACTUATOR", "", "speed hold: what the PI acts through (ACTUATOR_THRUST, _BELT_SPEED, _TORQUE)"),
    *_four("OFF_TRACK_", "", "offset of the track's profile: belt speed (m/s) or sprocket torque (N m)"),
    *_four("BELT_RATIO_", "1", "speed hold through the belts: belt speed over the commanded speed"),
    _s("MAX_BELT_SPEED", "m/s", "speed hold through the belts: limit of the commanded belt speed"),
    _s("MAX_TORQUE", "N m", "speed hold through the sprockets: limit of the total sprocket torque"),
    Reserve(70, "free for further drive modes"),
    Mark("STEER_BLOCK", "first slot of the steering modes of the real vehicle (atvsim.core.artsteer)"),
    Reserve(110, "the steering block, declared in STEER_HEADER (atvsim.core.artsteer)"),
    Mark("HEADER_SIZE", "length of the header; the profiles and the path follow it"),
))

STEER_HEADER = Layout("steer_header", "artsteer", "the steering block of the control header (hydraulics, path)", (
    _s("HY_MODEL", "", "oil model: 1 compressible (pressure states), 2 incompressible (stiff lock)"),
    _s("HY_COMMAND", "", "0 valve-opening profile (open loop), 1 servo on the angle reference"),
    _s("HY_GAIN", "1/rad", "servo and stroke-end cushion gain K"),
    _s("HY_AX", "m", "front mount x of the left cylinder, front frame from the joint"),
    _s("HY_AY", "m", "front mount y (the right cylinder mirrors it)"),
    _s("HY_BX", "m", "rear mount x, rear frame from the joint"),
    _s("HY_BY", "m", "rear mount y"),
    _s("HY_AP", "m^2", "piston area"),
    _s("HY_AR", "m^2", "annulus area (piston minus rod)"),
    _s("HY_Q", "m^3/s", "pump flow"),
    _s("HY_PR", "Pa", "relief pressure (also the scale of the pressure states)"),
    _s("HY_BETA", "Pa", "effective bulk modulus"),
    _s("HY_V0", "m^3", "oil volume of each line at alpha = 0"),
    _s("HY_KT", "m^3/(s Pa)", "return-path conductance at full opening"),
    _s("HY_KR", "m^3/(s Pa)", "relief (and make-up) valve conductance"),
    _s("HY_ALPHA_MAX", "rad", "articulation limit (stroke ends)"),
    _s("HY_LOCK", "N m s/rad", "incompressible: lock damping c_lock"),
    _s("HY_STATE", "", "index in the state of p1 / p_relief (p2 follows), or -1"),
    Reserve(90, "free for the hydraulic steering"),
    _s("PF_ON", "", "1: the steering follows a path"),
    _s("PF_OFF", "", "offset of the path data in c: x[n], y[n], s[n], v_limit[n]"),
    _s("PF_N", "", "number of waypoints n"),
    _s("PF_LD_MIN", "m", "smallest lookahead distance"),
    _s("PF_LD_TIME", "s", "lookahead time (lookahead = max(min, time |v1x|))"),
    _s("PF_WINDOW", "m", "half-width of the projection's search window around s_hat"),
    _s("PF_S_GAIN", "1/s", "pull k_s of s_hat towards the projection"),
    _s("PF_ACTUATOR", "", "0 ideal servo (SERVO_* slots of atvsim.core.controls), 1 the hydraulic steering"),
    _s("PF_SPEED_ON", "", "1: the path caps a speed hold's reference speed"),
    _s("PF_PREVIEW", "m", "preview distance of the speed cap"),
    _s("PF_ALPHA_MAX", "rad", "articulation limit of the command"),
    _s("PF_STATE", "", "index in the state of s_hat"),
    Reserve(110, "free for the path follower"),
    Mark("BLOCK_END", "end of the steering block (= atvsim.core.controls.HEADER_SIZE)"),
), start=70)

EVENT_BLOCK = Layout("event_block", "controls", "one event's block in the header, from its first slot (EVENT_BASE)", (
    _s("EVENT_ON", "", "on (1) or off (0)"),
    _s("EVENT_TERMINAL", "", "the event stops the run (1)"),
    _s("EVENT_DIRECTION", "", "-1 falling, +1 rising, 0 both"),
    _s("EVENT_PARAMETERS", "", "first of the event's own parameters"),
))

PROFILE = Layout("profile", "controls", "a profile at its offset o in c (relative slots)", (
    _s("PROFILE_KIND", "", "PROFILE_PWL or PROFILE_SINE"),
    Note("piecewise linear: n knots, times at PWL_KNOTS, then the n values"),
    _s("PWL_N", "", "number of knots n"),
    _s("PWL_KNOTS", "", "first knot time (n times, then n values)"),
))

SINE = Layout("sine", "controls", "a sine profile at its offset o in c (relative slots)", (
    _s("", "", "PROFILE_KIND (PROFILE_SINE)"),
    _s("SINE_AMPLITUDE", "", "amplitude, unit of the profile"),
    _s("SINE_PERIOD", "s", "period"),
    _s("SINE_OFFSET", "", "offset, unit of the profile"),
    _s("SINE_PHASE", "rad", "phase"),
    Mark("SINE_SIZE", "slots of a sine profile"),
))

_TRACKS = (("1L", "front-left"), ("1R", "front-right"), ("2L", "rear-left"), ("2R", "rear-right"))


def _per_track(name: str, label: str, unit: str, what: str) -> Slot:
    return _s(name, unit, what, f"{label}_*", size=4)


#: The soil drives' outputs (``atvsim.core.controls.soil_outputs``), relative to their first column.
SOIL_OUTPUTS = Layout("soil_outputs", "controls", "the outputs of the drives on soil, from their first column", (
    _per_track("SO_SLIP", "slip", "1", "track slip (vt - v) / max(|vt|, |v|); 1 - v / vt when driving"),
    _per_track("SO_BELT_SPEED", "belt_speed", "m/s", "belt speed relative to the body"),
    _per_track("SO_THRUST", "thrust", "N", "shear thrust of the soil on the track"),
    _per_track("SO_COMPACTION", "compaction", "N", "Bekker compaction resistance of the track"),
    _per_track("SO_SINKAGE", "sinkage", "m", "Bekker sinkage of the track"),
    _per_track("SO_SPROCKET_TORQUE", "sprocket_torque", "N m", "sprocket torque"),
    _per_track("SO_SPROCKET_POWER", "sprocket_power", "W", "sprocket power"),
    _s("SO_DRAWBAR_PULL", "N", "net longitudinal ground force of the four tracks (shear - compaction)",
       "drawbar_pull"),
    _s("SO_TRACTIVE_EFFICIENCY", "1", "power of the ground forces on the hulls / sprocket power (0 where either "
       "is not positive)", "tractive_efficiency"),
    _s("SO_SPROCKET_POWER_TOTAL", "W", "total sprocket power", "sprocket_power"),
    _s("SO_SLIDING_POWER", "W", "power dissipated by the belts' sliding over the soil", "sliding_power"),
    _s("SO_COMPACTION_POWER", "W", "power spent on compaction", "compaction_power"),
    Mark("N_SOIL_OUTPUT", "number of the soil drives' outputs"),
), names="SOIL_OUTPUT_NAMES")

HYDRAULIC_OUTPUTS = Layout("hydraulic_outputs", "artsteer", "the hydraulic steering's outputs, from their first "
                           "column", (
    _s("HO_VALVE_OPENING", "1", "valve opening in [-1, 1] (> 0 feeds line 1, turning left)", "valve_opening"),
    _s("HO_P1", "Pa", "steering line pressure", "p1"),
    _s("HO_P2", "Pa", "steering line pressure", "p2"),
    _s("HO_F_CYL_LEFT", "N", "steering cylinder force (> 0 pushing)", "F_cyl_left"),
    _s("HO_F_CYL_RIGHT", "N", "steering cylinder force (> 0 pushing)", "F_cyl_right"),
    _s("HO_Q1", "m^3/s", "net oil inflow of a steering line", "q1"),
    _s("HO_Q2", "m^3/s", "net oil inflow of a steering line", "q2"),
    _s("HO_HYDRAULIC_POWER", "W", "hydraulic power into the steering lines", "hydraulic_power"),
    Mark("N_HYDRAULIC_OUTPUTS", "number of the hydraulic steering's outputs"),
), names="HYDRAULIC_OUTPUTS")

PATH_OUTPUTS = Layout("path_outputs", "artsteer", "the path follower's outputs, from their first column", (
    _s("PO_CROSS_TRACK", "m", "cross-track error (+ left of the path)", "cross_track"),
    _s("PO_HEADING_ERROR", "rad", "path follower: heading error, commanded articulation", "heading_error"),
    _s("PO_ALPHA_REF", "rad", "path follower: heading error, commanded articulation", "alpha_ref"),
    _s("PO_PATH_S", "m", "arc length of the projection on the path", "path_s"),
    _s("PO_SPEED_CAP", "m/s", "speed cap of the path ahead", "speed_cap"),
    Mark("N_PATH_OUTPUTS", "number of the path follower's outputs"),
), names="PATH_OUTPUTS")


def _unit_columns(k: int) -> tuple[Slot, ...]:
    return (
        _s(f"OUT_MX{k}", "N m", "roll / pitch moment of the forces at height", f"Mx{k}"),
        _s(f"OUT_MY{k}", "N m", "roll / pitch moment of the forces at height", f"My{k}"),
        _s(f"OUT_BETA{k}", "rad", "side-slip angle", f"beta{k}"),
        _s(f"OUT_R{k}", "m", "turning radius, eq. (11)", f"R{k}"),
        _s(f"OUT_D{k}", "m", "ICR longitudinal offset, eq. (9)", f"D{k}"),
        _s(f"OUT_PHI{k}L", "rad", "track slip angle", f"phi{k}L"),
        _s(f"OUT_PHI{k}R", "rad", "track slip angle", f"phi{k}R"),
    )


OUTPUTS = Layout("outputs", "outputs", "the derived output columns of a run (the rows of output_table)", (
    _s("OUT_X2", "m", "rear CG position, world frame", "x2"),
    _s("OUT_Y2", "m", "rear CG position, world frame", "y2"),
    _s("OUT_THETA2", "rad", "heading", "theta2"),
    _s("OUT_V2X", "m/s", "rear CG velocity, rear body frame", "v2x"),
    _s("OUT_V2Y", "m/s", "rear CG velocity, rear body frame", "v2y"),
    _s("OUT_W2", "rad/s", "yaw rate", "w2"),
    _s("OUT_DV1X", "m/s^2", "front CG acceleration dv/dt, body frame", "dv1x"),
    _s("OUT_DV1Y", "m/s^2", "front CG acceleration dv/dt, body frame", "dv1y"),
    _s("OUT_DW1", "rad/s^2", "yaw acceleration", "dw1"),
    _s("OUT_ALPHA_ACC", "rad/s^2", "articulation acceleration", "alpha_acc"),
    _s("OUT_DW2", "rad/s^2", "yaw acceleration", "dw2"),
    _s("OUT_JOINT_FX", "N", "force of the rear unit on the front unit at the joint, front frame", "joint_Fx"),
    _s("OUT_JOINT_FY", "N", "force of the rear unit on the front unit at the joint, front frame", "joint_Fy"),
    Mark("OUT_UNIT1", "first of the front unit's columns (UNIT_OUTPUTS)"), *_unit_columns(1),
    Mark("OUT_UNIT2", "first of the rear unit's columns (UNIT_OUTPUTS)"), *_unit_columns(2),
    _s("OUT_LOAD_MARGIN", "1", "smallest normal load / mean load (< 0: lift-off)", "load_margin"),
    Mark("N_OUTPUT", "number of the derived outputs; the drive's and the steering's own follow"),
), names="OUTPUT_NAMES")

UNIT_OUTPUTS = Layout("unit_outputs", "outputs", "one unit's output columns, from OUT_UNIT1 or OUT_UNIT2", (
    _s("UO_MX", "N m", "roll moment of the forces at height"),
    _s("UO_MY", "N m", "pitch moment of the forces at height"),
    _s("UO_BETA", "rad", "side-slip angle"),
    _s("UO_R", "m", "turning radius, eq. (11)"),
    _s("UO_D", "m", "ICR longitudinal offset, eq. (9)"),
    _s("UO_PHI_L", "rad", "slip angle of the left track"),
    _s("UO_PHI_R", "rad", "slip angle of the right track"),
    Mark("N_UNIT_OUTPUT", "columns per unit"),
))

PLANT_INPUTS = Layout("plant_inputs", "outputs", "the plant inputs as applied (the columns of U)", (
    _s("PI_F1L", "N", "track driving force", "F1L"),
    _s("PI_F1R", "N", "track driving force", "F1R"),
    _s("PI_F2L", "N", "track driving force", "F2L"),
    _s("PI_F2R", "N", "track driving force", "F2R"),
    _s("PI_M", "N m", "steer moment (+ on the front unit)", "M"),
    Mark("N_PLANT_INPUT", "number of the plant inputs"),
), names="INPUT_NAMES")

AFFINE = Layout("affine", "ground", "an affine ground force (Fx, Fy, Mz) in the load moments (Mx, My): 9 floats", (
    _s("AF_FX", "N", "Fx at Mx = My = 0"),
    _s("AF_FY", "N", "Fy at Mx = My = 0"),
    _s("AF_MZ", "N m", "Mz at Mx = My = 0"),
    _s("AF_FX_MX", "1/m", "dFx/dMx"),
    _s("AF_FY_MX", "1/m", "dFy/dMx"),
    _s("AF_MZ_MX", "1", "dMz/dMx"),
    _s("AF_FX_MY", "1/m", "dFx/dMy"),
    _s("AF_FY_MY", "1/m", "dFy/dMy"),
    _s("AF_MZ_MY", "1", "dMz/dMy"),
    Mark("N_AFFINE", "floats of an affine force"),
))

THRUST_AFFINE = Layout("thrust_affine", "ground", "one track's shear thrust Fx, affine in (Mx, My): 3 floats", (
    _s("TH_F0", "N", "Fx at Mx = My = 0"),
    _s("TH_MX", "1/m", "dFx/dMx"),
    _s("TH_MY", "1/m", "dFx/dMy"),
    Mark("N_THRUST_AFFINE", "floats of an affine thrust"),
))

TRACK_BASIS = Layout("track_basis", "terradyn", "one unit's per-track thrust basis (THRUST_AFFINE per track)", (
    _s("TB_LEFT", "", "the left track's affine thrust", size=3),
    _s("TB_RIGHT", "", "the right track's affine thrust", size=3),
    Mark("TRACK_BASIS", "floats per unit of the per-track thrust basis"),
))

BASIS = Layout("basis", "ground", "the ground basis of one evaluation (BASIS rows of the output table)", (
    _s("BASIS_FRONT", "", "the front unit's affine ground force (AFFINE)", size=9),
    _s("BASIS_REAR", "", "the rear unit's affine ground force (AFFINE)", size=9),
    Mark("BASIS_FIRM", "floats of the basis off soil"),
    _s("BASIS_TRACKS", "", "on soil: per-track thrust bases, front unit then rear (TRACK_BASIS each)", size=12),
    Mark("N_BASIS", "floats of the ground basis"),
))

WORKSPACE = Layout("workspace", "dynamics", "the scratch of solve_unknowns_ws (after the ground basis)", (
    _s("WS_MATRIX", "", "the 6x6 system matrix, row by row (LU-factored after a solve)", size=36),
    _s("WS_R0", "", "the residual at z = 0", size=6),
    _s("WS_R1", "", "the second residual", size=6),
    _s("WS_PIV", "", "the pivot rows", size=6),
    Mark("WORKSPACE_SIZE", "scratch floats of solve_unknowns_ws"),
))

VECTORS = Layout("vectors", "integrate", "the rows of the integrators' state-sized scratch (vec_o)", (
    _s("VEC_X", "", "state at the step start"),
    _s("VEC_XN", "", "state at the step end"),
    _s("VEC_F0", "", "derivative at the step start"),
    _s("VEC_F1", "", "derivative at the step end"),
    _s("VEC_XE", "", "effective state"),
    _s("VEC_YE", "", "event locator: state"),
    _s("VEC_FE", "", "event locator: derivative"),
    _s("VEC_XE_E", "", "event locator: effective state"),
    Mark("N_VECTORS", "rows of vec_o"),
))

EVENT_ROWS = Layout("event_rows", "integrate", "the rows of the integrators' event scratch (ev_o, N_EVENTS wide)", (
    _s("EVR_G", "", "event values at the current point"),
    _s("EVR_GN", "", "event values at the step end"),
    _s("EVR_ORDER", "", "event locator: order of the events found"),
    _s("EVR_TIMES", "", "event locator: times of the events found"),
    Mark("N_EVENT_ROWS", "rows of ev_o"),
))

SMALL = Layout("small", "integrate", "the integrators' small scratch (small_o): inputs and unknowns, twice", (
    _s("SM_U", "", "the inputs u", size="N_INPUT"),
    _s("SM_Z", "", "the unknowns z", size="N_UNKNOWN"),
    _s("SM_U_E", "", "event locator: the inputs", size="N_INPUT"),
    _s("SM_Z_E", "", "event locator: the unknowns", size="N_UNKNOWN"),
    Mark("N_SMALL", "floats of small_o"),
))

SUMMARY = Layout("summary", "summary", "the run summaries accumulated along a run (acc)", (
    _s("ACC_MAX_ABS_M", "N m", "the largest |steer moment|"),
    _s("ACC_MIN_MARGIN", "1", "the smallest load margin (< 0: lift-off)"),
    _s("ACC_ENERGY", "J", "the integral of the track power (on soil the sprocket power)"),
    _s("ACC_POWER", "W", "the track power at the last point"),
    Mark("ACC_SIZE", "floats of acc"),
))

HYDRAULIC_STATES = Layout("hydraulic_states", "artsteer", "the compressible hydraulic steering's states, from HY_STATE", (
    _s("HS_P1", "1", "line pressure / relief pressure (state)", "p1_rel"),
    _s("HS_P2", "1", "line pressure / relief pressure (state)", "p2_rel"),
    Mark("N_HYDRAULIC_STATES", "states of the compressible hydraulic steering"),
))

PATH_DATA = Layout("path_data", "artsteer", "the path's waypoint arrays at PF_OFF in c, each PF_N long (run k at "
                   "PF_OFF + k PF_N)", (
    _s("PATH_X", "m", "waypoint x"),
    _s("PATH_Y", "m", "waypoint y"),
    _s("PATH_S", "m", "arc length at the waypoints"),
    _s("PATH_V", "m/s", "speed limit at the waypoints (curvature_speed)"),
    Mark("N_PATH_ARRAYS", "arrays of the path data"),
))

PROFILE_VALUES = Layout("profile_values", "controls", "the columns of eval_profile's output", (
    _s("PV_VALUE", "", "the profile's value"),
    _s("PV_RATE", "", "its first time derivative"),
    _s("PV_ACCELERATION", "", "its second time derivative"),
    Mark("N_PROFILE_VALUES", "columns of eval_profile's output"),
))

EVENT_RECORD = Layout("event_record", "events", "one row of the event records ev_out", (
    _s("REC_EVENT", "", "event id (EVENT_LIFT_OFF, EVENT_ARTICULATION_LIMIT, EVENT_STALL)"),
    _s("REC_TIME", "s", "time of the event"),
    _s("REC_TERMINAL", "", "1 if the event stopped the run"),
    Mark("N_RECORD", "columns of ev_out"),
))

RUN_INFO = Layout("run_info", "runinfo", "the info array a compiled run fills", (
    _s("INFO_STATUS", "", "STATUS_COMPLETED, STATUS_EVENT or STATUS_FAILED"),
    _s("INFO_T", "s", "time reached (the event time for a terminal event)"),
    _s("INFO_H", "s", "last step size"),
    _s("INFO_FAIL", "", "failure code (FAIL_*)"),
    _s("INFO_FAIL_INDEX", "", "the state a non-finite derivative was found in"),
    _s("INFO_NFEV", "", "right-hand side evaluations"),
    _s("INFO_NSTEPS", "", "accepted steps"),
    _s("INFO_NREJECT", "", "rejected steps"),
    _s("INFO_N_OUT", "", "output rows filled"),
    _s("INFO_EVENT", "", "terminal event id, or -1"),
    _s("INFO_N_EVENTS", "", "rows of ev_out filled"),
    _s("INFO_MAX_ABS_M", "N m", "largest |steer moment| over the accepted points"),
    _s("INFO_MIN_MARGIN", "1", "smallest load margin over the accepted points"),
    _s("INFO_ENERGY", "J", "integral of the track power (trapezoid over the steps)"),
    _s("INFO_NEED", "", "steps the run would need at its recent rate (FAIL_STEP_BUDGET), else 0"),
    _s("INFO_MEAN_H", "s", "mean step of the last budget window (FAIL_STEP_BUDGET), else 0"),
    Mark("INFO_SIZE", "floats of info"),
))

#: Every declared layout, in the order of the generated blocks.
LAYOUTS = (PARAMS, STATE, INPUTS, UNKNOWNS, EQUATIONS, TRACKS, CONTROL_HEADER, EVENT_BLOCK, PROFILE, SINE,
           PROFILE_VALUES, SOIL_OUTPUTS, STEER_HEADER, HYDRAULIC_STATES, PATH_DATA, HYDRAULIC_OUTPUTS, PATH_OUTPUTS,
           OUTPUTS, UNIT_OUTPUTS, PLANT_INPUTS, AFFINE, THRUST_AFFINE, TRACK_BASIS, BASIS, WORKSPACE, VECTORS, EVENT_ROWS,
           SMALL, SUMMARY, EVENT_RECORD, RUN_INFO)

TRACK_TAGS = tuple(t for t, _ in _TRACKS)
