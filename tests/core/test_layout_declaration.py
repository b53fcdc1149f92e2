"""The layout declaration (`atvsim.core.layout`): generated constants current, equal to today's, no bare indices.

Three checks with independent references:

- the generated blocks in the core modules are what `atvsim.core.layoutgen` writes now;
- every constant equals its value before the declaration existed: ``HEAD_CONSTANTS`` was copied
  once from the hand-numbered modules at git HEAD bec7fdf (before this change), ``HEAD_BARE``
  from the bare indices the HEAD code used where no name existed (the comment says where);
- no bare integer index into a packed array is left in ``src/`` (`bare_indices`, rules below).
"""

from __future__ import annotations

import ast
import importlib
from pathlib import Path

import pytest

from atvsim.core import layout as L
from atvsim.core import layoutgen as LG
from atvsim.core import slots as SL

SRC = Path(__file__).resolve().parents[2] / "src" / "atvsim"

HEAD_CONSTANTS = {
    "params": {
        "M1": 0, "I1Z": 1, "L1H": 2, "L1": 3, "H1C": 4, "N1": 5, "M2": 6, "I2Z": 7, "L2H": 8, "L2": 9, "H2C": 10,
        "N2": 11, "B": 12, "HH": 13, "VEHICLE_SIZE": 14, "G": 14, "TERRAIN_KIND": 15, "C_LAT": 16, "C_LON": 17,
        "EPS": 18, "FORMULATION": 19, "PAPER_CENTRIFUGAL": 20, "PAPER_ICR_MOMENTS": 21,
        "PAPER_CENTRIFUGAL_LOADS": 22, "SLOPE_ANGLE": 23, "SLOPE_HEADING": 24, "SOIL_BLOCK": 25, "SOIL_N": 25,
        "SOIL_KC": 26, "SOIL_KPHI": 27, "SOIL_C": 28, "SOIL_TANPHI": 29, "SOIL_K": 30, "SOIL_PRESSURE": 31,
        "SOIL_SHEAR": 32, "SOIL_ORDER": 33, "TRACK_WIDTH1": 34, "SPROCKET_RADIUS1": 35, "TRACK_INERTIA1": 36,
        "COMPACTION_R0_1": 37, "COMPACTION_SLOPE1": 38, "TRACK_WIDTH2": 39, "SPROCKET_RADIUS2": 40,
        "TRACK_INERTIA2": 41, "COMPACTION_R0_2": 42, "COMPACTION_SLOPE2": 43, "SOIL_RUTS": 44, "SOIL_KU": 45,
        "COMPACTION_RUT_R0_1": 46, "COMPACTION_RUT_SLOPE1": 47, "COMPACTION_RUT_R0_2": 48,
        "COMPACTION_RUT_SLOPE2": 49, "SHEAR_C1": 50, "SHEAR_TANPHI1": 51, "BULLDOZING_R0_1": 52,
        "BULLDOZING_SLOPE1": 53, "SHEAR_C2": 54, "SHEAR_TANPHI2": 55, "BULLDOZING_R0_2": 56,
        "BULLDOZING_SLOPE2": 57, "WALL1": 58, "WALL2": 59,
        # added after the declaration (2026-12-22): bulldozing in a rut
        "BULLDOZING_RUT_R0_1": 60, "BULLDOZING_RUT_SLOPE1": 61, "BULLDOZING_RUT_R0_2": 62, "BULLDOZING_RUT_SLOPE2": 63,
        "MODEL_SIZE": 64,
    },
    "state": {
        "X1": 0, "Y1": 1, "THETA1": 2, "ALPHA": 3, "V1X": 4, "V1Y": 5, "W1": 6, "DALPHA": 7,
        "SPEED_ERROR_INTEGRAL": 8, "N_STATE": 9, "T1L": 0, "T1R": 1, "T2L": 2, "T2R": 3, "STEER_MOMENT": 4,
        "DDALPHA": 5, "VT1L": 6, "VT1R": 7, "VT2L": 8, "VT2R": 9, "TQ1L": 10, "TQ1R": 11, "TQ2L": 12, "TQ2R": 13,
        "N_INPUT": 14, "DV1X": 0, "DV1Y": 1, "DW1": 2, "DDALPHA_OR_M": 3, "JOINT_FX": 4, "JOINT_FY": 5,
        "N_UNKNOWN": 6,
    },
    "controls": {
        "DRIVE_KIND": 0, "STEER_KIND": 1, "KP": 2, "KI": 3, "FEEDFORWARD": 4, "MAX_THRUST": 5, "FRONT_SHARE": 6,
        "DIFFERENTIAL": 7, "SERVO_KP": 8, "SERVO_KD": 9, "SERVO_MAX_MOMENT": 10, "SERVO_MAX_ANGLE": 11,
        "OFF_FL": 12, "OFF_FR": 13, "OFF_RL": 14, "OFF_RR": 15, "OFF_SPEED": 16, "OFF_STEER": 17, "EV_LIFT_ON": 18,
        "EV_LIFT_TERMINAL": 19, "EV_LIFT_DIRECTION": 20, "EV_LIFT_THRESHOLD": 21, "EV_ART_ON": 22,
        "EV_ART_TERMINAL": 23, "EV_ART_DIRECTION": 24, "EV_ART_LIMIT": 25, "EV_STALL_ON": 26,
        "EV_STALL_TERMINAL": 27, "EV_STALL_DIRECTION": 28, "EV_STALL_SPEED": 29, "EV_STALL_AFTER": 30,
        "OFF_POWER": 31, "MIN_SPEED": 32, "DRIVE_STATES": 33, "STEER_STATES": 34, "DRIVE_N_OUTPUTS": 35,
        "STEER_N_OUTPUTS": 36, "DRIVE_BLOCK": 37, "ACTUATOR": 37, "OFF_TRACK_FL": 38, "OFF_TRACK_FR": 39,
        "OFF_TRACK_RL": 40, "OFF_TRACK_RR": 41, "BELT_RATIO_FL": 42, "BELT_RATIO_FR": 43, "BELT_RATIO_RL": 44,
        "BELT_RATIO_RR": 45, "MAX_BELT_SPEED": 46, "MAX_TORQUE": 47, "STEER_BLOCK": 70, "HEADER_SIZE": 110,
    },
    "artsteer": {
        "HY_MODEL": 70, "HY_COMMAND": 71, "HY_GAIN": 72, "HY_AX": 73, "HY_AY": 74, "HY_BX": 75, "HY_BY": 76,
        "HY_AP": 77, "HY_AR": 78, "HY_Q": 79, "HY_PR": 80, "HY_BETA": 81, "HY_V0": 82, "HY_KT": 83, "HY_KR": 84,
        "HY_ALPHA_MAX": 85, "HY_LOCK": 86, "HY_STATE": 87, "PF_ON": 90, "PF_OFF": 91, "PF_N": 92, "PF_LD_MIN": 93,
        "PF_LD_TIME": 94, "PF_WINDOW": 95, "PF_S_GAIN": 96, "PF_ACTUATOR": 97, "PF_SPEED_ON": 98, "PF_PREVIEW": 99,
        "PF_ALPHA_MAX": 100, "PF_STATE": 101, "BLOCK_END": 110, "N_PATH_OUTPUTS": 5,
    },
    "outputs": {
        "N_OUTPUT": 28, "N_PLANT_INPUT": 5,
    },
    "ground": {
       
    },
    "terradyn": {
        "TRACK_BASIS": 6,
    },
    "dynamics": {
        "N_BASIS": 30, "WS_MATRIX": 0, "WS_R0": 36, "WS_R1": 42, "WS_PIV": 48, "WORKSPACE_SIZE": 54,
    },
    "integrate": {
       
    },
    "summary": {
        "ACC_MAX_ABS_M": 0, "ACC_MIN_MARGIN": 1, "ACC_ENERGY": 2, "ACC_POWER": 3, "ACC_SIZE": 4,
    },
    "runinfo": {
        "INFO_STATUS": 0, "INFO_T": 1, "INFO_H": 2, "INFO_FAIL": 3, "INFO_FAIL_INDEX": 4, "INFO_NFEV": 5,
        "INFO_NSTEPS": 6, "INFO_NREJECT": 7, "INFO_N_OUT": 8, "INFO_EVENT": 9, "INFO_N_EVENTS": 10,
        "INFO_MAX_ABS_M": 11, "INFO_MIN_MARGIN": 12, "INFO_ENERGY": 13, "INFO_NEED": 14, "INFO_MEAN_H": 15,
        "INFO_SIZE": 16,
    },
}
#: Constants new with the declaration, at the positions the HEAD code indexed with bare numbers.
HEAD_BARE = {
    # residual.py: out[0] .. out[5], the equations (26)-(31) in order
    "state": {"EQ_FRONT_X": 0, "EQ_FRONT_Y": 1, "EQ_FRONT_YAW": 2, "EQ_REAR_X": 3, "EQ_REAR_Y": 4, "EQ_REAR_YAW": 5,
              "N_EQUATION": 6,
              # controls.py: for k in range(4) over the tracks 1L 1R 2L 2R, unit k // 2
              "TRACK_1L": 0, "TRACK_1R": 1, "TRACK_2L": 2, "TRACK_2R": 3, "N_TRACKS": 4, "TRACKS_PER_UNIT": 2},
    "controls": {
        # events.py: c[EVENT_BASE[k] + 1] terminal, + 2 direction; model/events.py: base + 3 + k parameters
        "EVENT_ON": 0, "EVENT_TERMINAL": 1, "EVENT_DIRECTION": 2, "EVENT_PARAMETERS": 3,
        # profile_at: c[o] kind, c[o + 1] n, knots from o + 2; sine c[o + 1 .. o + 4]
        "PROFILE_KIND": 0, "PWL_N": 1, "PWL_KNOTS": 2, "SINE_AMPLITUDE": 1, "SINE_PERIOD": 2, "SINE_OFFSET": 3,
        "SINE_PHASE": 4, "SINE_SIZE": 5,
        # eval_profile: out[i, 0], out[i, 1], out[i, 2]
        "PV_VALUE": 0, "PV_RATE": 1, "PV_ACCELERATION": 2, "N_PROFILE_VALUES": 3,
        # soil_outputs: out[o + k], out[o + 4 + k] ... out[o + 24 + k], out[o + 28] ... out[o + 32]
        "SO_SLIP": 0, "SO_BELT_SPEED": 4, "SO_THRUST": 8, "SO_COMPACTION": 12, "SO_SINKAGE": 16,
        "SO_SPROCKET_TORQUE": 20, "SO_SPROCKET_POWER": 24, "SO_DRAWBAR_PULL": 28, "SO_TRACTIVE_EFFICIENCY": 29,
        "SO_SPROCKET_POWER_TOTAL": 30, "SO_SLIDING_POWER": 31, "SO_COMPACTION_POWER": 32, "N_SOIL_OUTPUT": 33,
    },
    "artsteer": {
        # xe[k], xe[k + 1]: p1, p2 over the relief pressure
        "HS_P1": 0, "HS_P2": 1, "N_HYDRAULIC_STATES": 2,
        # _path: c[o:o + n], c[o + n:o + 2 n], c[o + 2 n:o + 3 n], c[o + 3 n:o + 4 n]
        "PATH_X": 0, "PATH_Y": 1, "PATH_S": 2, "PATH_V": 3, "N_PATH_ARRAYS": 4,
        # hydraulic_outputs: out[o] .. out[o + 7]; steer_outputs: out[o] .. out[o + 4]
        "HO_VALVE_OPENING": 0, "HO_P1": 1, "HO_P2": 2, "HO_F_CYL_LEFT": 3, "HO_F_CYL_RIGHT": 4, "HO_Q1": 5,
        "HO_Q2": 6, "HO_HYDRAULIC_POWER": 7, "N_HYDRAULIC_OUTPUTS": 8,
        "PO_CROSS_TRACK": 0, "PO_HEADING_ERROR": 1, "PO_ALPHA_REF": 2, "PO_PATH_S": 3, "PO_SPEED_CAP": 4,
    },
    "outputs": {
        # output_table: row[0] .. row[12], _unit_outputs(row, 13, ...), (row, 20, ...), row[27]; U[i, 0] .. U[i, 4]
        "OUT_X2": 0, "OUT_Y2": 1, "OUT_THETA2": 2, "OUT_V2X": 3, "OUT_V2Y": 4, "OUT_W2": 5, "OUT_DV1X": 6,
        "OUT_DV1Y": 7, "OUT_DW1": 8, "OUT_ALPHA_ACC": 9, "OUT_DW2": 10, "OUT_JOINT_FX": 11, "OUT_JOINT_FY": 12,
        "OUT_UNIT1": 13, "OUT_MX1": 13, "OUT_MY1": 14, "OUT_BETA1": 15, "OUT_R1": 16, "OUT_D1": 17,
        "OUT_PHI1L": 18, "OUT_PHI1R": 19, "OUT_UNIT2": 20, "OUT_MX2": 20, "OUT_MY2": 21, "OUT_BETA2": 22,
        "OUT_R2": 23, "OUT_D2": 24, "OUT_PHI2L": 25, "OUT_PHI2R": 26, "OUT_LOAD_MARGIN": 27,
        # _unit_outputs: row[o] .. row[o + 4], row[o + 5 + j]
        "UO_MX": 0, "UO_MY": 1, "UO_BETA": 2, "UO_R": 3, "UO_D": 4, "UO_PHI_L": 5, "UO_PHI_R": 6,
        "N_UNIT_OUTPUT": 7,
        "PI_F1L": 0, "PI_F1R": 1, "PI_F2L": 2, "PI_F2R": 3, "PI_M": 4,
    },
    "ground": {
        # residual.py: basis[0] + mx1 basis[3] + my1 basis[6] ... basis[9] + mx2 basis[12] + my2 basis[15] ...
        "AF_FX": 0, "AF_FY": 1, "AF_MZ": 2, "AF_FX_MX": 3, "AF_FY_MX": 4, "AF_MZ_MX": 5, "AF_FX_MY": 6,
        "AF_FY_MY": 7, "AF_MZ_MY": 8, "N_AFFINE": 9,
        # soil_basis: out[ot] = a[0], out[ot + 1] = a[3], out[ot + 2] = a[6]; belt_rates: o = 18 + 3 k
        "TH_F0": 0, "TH_MX": 1, "TH_MY": 2, "N_THRUST_AFFINE": 3,
        "BASIS_FRONT": 0, "BASIS_REAR": 9, "BASIS_FIRM": 18, "BASIS_TRACKS": 18, "N_BASIS": 30,
    },
    # soil_basis: out[ot] .. out[ot + 2] left, out[ot + 3] .. out[ot + 5] right
    "terradyn": {"TB_LEFT": 0, "TB_RIGHT": 3},
    "integrate": {
        # vector_views: vec_o[0] .. vec_o[7]; small_views: ev_o[0] .. ev_o[3], small_o by N_INPUT, N_UNKNOWN
        "VEC_X": 0, "VEC_XN": 1, "VEC_F0": 2, "VEC_F1": 3, "VEC_XE": 4, "VEC_YE": 5, "VEC_FE": 6, "VEC_XE_E": 7,
        "N_VECTORS": 8, "EVR_G": 0, "EVR_GN": 1, "EVR_ORDER": 2, "EVR_TIMES": 3, "N_EVENT_ROWS": 4,
        "SM_U": 0, "SM_Z": 14, "SM_U_E": 20, "SM_Z_E": 34, "N_SMALL": 40,
    },
    # record: ev_out[n, 0] = k, ev_out[n, 1] = te, ev_out[n, 2] = terminal
    "events": {"REC_EVENT": 0, "REC_TIME": 1, "REC_TERMINAL": 2, "N_RECORD": 3},
}

#: The name tuples at HEAD (copied once).
HEAD_NAMES = {
    ("state", "STATE_NAMES"): ("x1", "y1", "theta1", "alpha", "v1x", "v1y", "w1", "alpha_rate",
                               "speed_error_integral"),
    ("outputs", "OUTPUT_NAMES"): ("x2", "y2", "theta2", "v2x", "v2y", "w2", "dv1x", "dv1y", "dw1", "alpha_acc", "dw2",
                                  "joint_Fx", "joint_Fy", "Mx1", "My1", "beta1", "R1", "D1", "phi1L", "phi1R", "Mx2",
                                  "My2", "beta2", "R2", "D2", "phi2L", "phi2R", "load_margin"),
    ("outputs", "INPUT_NAMES"): ("F1L", "F1R", "F2L", "F2R", "M"),
    ("artsteer", "HYDRAULIC_OUTPUTS"): ("valve_opening", "p1", "p2", "F_cyl_left", "F_cyl_right", "q1", "q2",
                                        "hydraulic_power"),
    ("artsteer", "PATH_OUTPUTS"): ("cross_track", "heading_error", "alpha_ref", "path_s", "speed_cap"),
    ("controls", "SOIL_OUTPUT_NAMES"): tuple(f"{q}_{t}" for q in ("slip", "belt_speed", "thrust", "compaction",
                                                                 "sinkage", "sprocket_torque", "sprocket_power")
                                             for t in ("1L", "1R", "2L", "2R"))
    + ("drawbar_pull", "tractive_efficiency", "sprocket_power", "sliding_power", "compaction_power"),
}


def test_generated_blocks_are_current():
    assert LG.stale() == [], "run python -m atvsim.core.layoutgen --write"


def test_generator_rewrites_a_stale_block(tmp_path):
    """`rendered` replaces exactly the lines between the markers (a block edited by hand comes back)."""
    lay = L.SUMMARY
    text = f"x = 1\n{LG.begin_marker(lay)}\nACC_SIZE = 99\n{LG.end_marker(lay)}\ny = 2"
    out = LG.rendered(text, [lay], "t.py")
    assert out.split("\n")[0] == "x = 1" and out.split("\n")[-1] == "y = 2"
    assert "ACC_SIZE = 4  #: floats of acc" in out and "ACC_SIZE = 99" not in out
    with pytest.raises(ValueError, match="needs exactly one line"):
        LG.rendered("x = 1\n", [lay], "t.py")


@pytest.mark.parametrize("table", [HEAD_CONSTANTS, HEAD_BARE], ids=["hand-numbered", "bare-indices"])
def test_constants_equal_head(table):
    for module, consts in table.items():
        mod = importlib.import_module(f"atvsim.core.{module}")
        got = {name: getattr(mod, name, None) for name in consts}
        assert got == consts, module


def test_every_declared_constant_has_a_head_reference():
    """No constant of the declaration escapes the two reference tables."""
    known = {(m, n) for t in (HEAD_CONSTANTS, HEAD_BARE) for m, c in t.items() for n in c}
    for lay in L.LAYOUTS:
        for name in SL.constants(lay):
            assert (lay.module, name) in known, (lay.key, name)


def test_name_tuples_equal_head():
    for (module, name), names in HEAD_NAMES.items():
        assert getattr(importlib.import_module(f"atvsim.core.{module}"), name) == names, name


def test_declaration_is_consistent():
    from atvsim.core import artsteer as AS
    from atvsim.core import controls as C
    from atvsim.core import ground as G
    from atvsim.core import outputs as O
    from atvsim.core import state as S
    from atvsim.core import terradyn as TD

    assert L.STEER_HEADER.start == C.STEER_BLOCK and AS.BLOCK_END == C.HEADER_SIZE
    assert S.N_EQUATION == S.N_UNKNOWN
    for k in (1, 2):  # each unit's output columns in the order of UNIT_OUTPUTS
        base = getattr(O, f"OUT_UNIT{k}")
        cols = [getattr(O, f"OUT_{q}{k}") for q in ("MX", "MY", "BETA", "R", "D")]
        cols += [getattr(O, f"OUT_PHI{k}L"), getattr(O, f"OUT_PHI{k}R")]
        assert cols == [base + o for o in (O.UO_MX, O.UO_MY, O.UO_BETA, O.UO_R, O.UO_D, O.UO_PHI_L, O.UO_PHI_R)]
    assert O.OUT_UNIT2 - O.OUT_UNIT1 == O.N_UNIT_OUTPUT
    assert G.BASIS_REAR - G.BASIS_FRONT == G.N_AFFINE and G.BASIS_FIRM == 2 * G.N_AFFINE
    assert G.N_BASIS == G.BASIS_TRACKS + 2 * TD.TRACK_BASIS and TD.TB_RIGHT - TD.TB_LEFT == G.N_THRUST_AFFINE
    assert len(C.SOIL_OUTPUT_NAMES) == C.N_SOIL_OUTPUT and len(AS.HYDRAULIC_OUTPUTS) == AS.N_HYDRAULIC_OUTPUTS
    assert len(O.OUTPUT_NAMES) == O.N_OUTPUT and len(S.STATE_NAMES) == S.N_STATE
    assert C.EVENT_BASE == (C.EV_LIFT_ON, C.EV_ART_ON, C.EV_STALL_ON)
    for base, terminal in ((C.EV_LIFT_ON, C.EV_LIFT_TERMINAL), (C.EV_ART_ON, C.EV_ART_TERMINAL),
                           (C.EV_STALL_ON, C.EV_STALL_TERMINAL)):
        assert terminal == base + C.EVENT_TERMINAL


def test_packers_follow_the_declaration():
    """The Python packers (lists in slot order) put each number where the declaration says."""
    from atvsim.core import controls as C
    from atvsim.model.profiles import Sine, Table

    sine = Sine(amplitude=2.0, period=3.0, offset=4.0, phase=0.5).pack()
    assert (sine[C.PROFILE_KIND], sine[C.SINE_AMPLITUDE], sine[C.SINE_PERIOD], sine[C.SINE_OFFSET],
            sine[C.SINE_PHASE], len(sine)) == (C.PROFILE_SINE, 2.0, 3.0, 4.0, 0.5, C.SINE_SIZE)
    pwl = Table(times=(0.0, 1.0, 2.0), values=(5.0, 6.0, 7.0)).pack()
    n = int(pwl[C.PWL_N])
    assert pwl[C.PROFILE_KIND] == C.PROFILE_PWL and n == 3
    assert pwl[C.PWL_KNOTS:C.PWL_KNOTS + n] == [0.0, 1.0, 2.0] and pwl[C.PWL_KNOTS + n:] == [5.0, 6.0, 7.0]


def test_units_read_the_declaration():
    from atvsim.sim.results import UNITS, column_name

    for lab, (unit, what) in SL.units().items():
        assert UNITS[lab][0] == unit and UNITS[lab][2] == what, lab
    # the column names the command line prints (docs/howto-files.md) are unchanged
    assert [column_name(x) for x in ("x1", "v1x", "dv1x", "M", "load_margin", "q1", "slip_1L")] == \
        ["x1_m", "v1x_m_s", "dv1x_m_s2", "M_Nm", "load_margin", "q1_m3_s", "slip_1L"]


# ---------------------------------------------------------------------------------------- the scan
#: What counts as a packed array: the arrays whose slots the declaration names travel through
#: src/ under these variable names (the core's parameter names, kept by convention everywhere):
#: ``p`` parameters, ``c`` controls, ``x``/``xe``/``x0`` states, ``u`` inputs, ``z`` unknowns, ``dx``
#: derivatives, ``row``/``out`` output rows, ``basis`` the ground basis, ``ws`` solver scratch,
#: ``acc`` summaries, ``info`` run info, ``vec_o``/``ev_o``/``small_o`` loop scratch, ``ev_out`` event
#: records. A bare index is an integer literal anywhere in the index expression (``row[13]``,
#: ``c[o + 1]``, ``a[o + 2 * n + k]``, a slice bound ``x[S.N_STATE:S.N_STATE + 4]``; a slice's
#: lower bound 0 is allowed).
PACKED = {"p", "c", "x", "xe", "x0", "u", "z", "dx", "row", "out", "basis", "ws", "acc", "info", "vec_o", "ev_o",
          "small_o", "ev_out"}
#: Tables with one row per time (or run) and the packed axis last: only the last index counts.
TABLES = {"O", "U", "Z", "XE", "Y", "BASIS", "EV", "INFO"}
#: In the ground-force modules the affine forces (AF_* layout) and the residual matrix travel as these names.
AFFINE_MODULES = {"core/terra.py", "core/terradyn.py", "core/compaction.py", "core/ground.py", "core/dynamics.py",
                  "core/residual.py"}
AFFINE_NAMES = {"a", "r", "d", "f", "cc", "ca", "cd", "wa", "wd"}
#: Outside the core, ``out`` and ``row`` are ordinary result lists: only the core's names above count.
OUTER_EXCLUDED = {"out", "row"}
#: Modules where a packed name means something else (reason), and the names it covers there.
NOT_PACKED = {
    "core/quadrature.py": ({"x"}, "x holds the Gauss-Legendre nodes"),
    "core/tableau.py": ({"row"}, "row is a row of a Butcher tableau"),
    "core/terra.py": ({"c"}, "c is the cohesion or the Chebyshev coefficients of the exponential"),
    "model/paths.py": ({"x"}, "x holds the waypoints' x coordinates"),
}
#: A line may carry this comment where an integer offset is not a slot (the next knot of a profile).
WAIVER = "# not a slot:"
#: Modules the scan skips (none: every module of src/ is scanned).
SKIP: tuple[str, ...] = ()


def _has_literal(node: ast.AST | None) -> bool:
    if node is None:
        return False
    if isinstance(node, ast.Constant):
        return isinstance(node.value, int) and not isinstance(node.value, bool)
    if isinstance(node, ast.BinOp):
        return _has_literal(node.left) or _has_literal(node.right)
    if isinstance(node, ast.UnaryOp):
        return _has_literal(node.operand)
    return False


def _bare(index: ast.AST) -> bool:
    if isinstance(index, ast.Slice):
        lower = None if isinstance(index.lower, ast.Constant) and index.lower.value == 0 else index.lower
        return any(_has_literal(b) for b in (lower, index.upper, index.step))
    return _has_literal(index)


def bare_indices(path: Path, rel: str) -> list[str]:
    """``file:line: expression`` of every bare integer index into a packed array in ``path``."""
    names = set(PACKED) if rel.startswith("core/") else PACKED - OUTER_EXCLUDED
    if rel in AFFINE_MODULES:
        names |= AFFINE_NAMES
    names -= NOT_PACKED.get(rel, (set(), ""))[0]
    text = path.read_text()
    lines = text.split("\n")
    hits = []
    for node in ast.walk(ast.parse(text)):
        if WAIVER in lines[getattr(node, "lineno", 1) - 1]:
            continue
        if isinstance(node, ast.Subscript) and isinstance(node.value, ast.Name):
            name, sl = node.value.id, node.slice
            if name in TABLES:
                bad = _bare(sl.elts[-1]) if isinstance(sl, ast.Tuple) else False
            elif name in names:
                bad = any(_bare(e) for e in sl.elts) if isinstance(sl, ast.Tuple) else _bare(sl)
            else:
                continue
        elif (isinstance(node, ast.Call) and isinstance(node.func, ast.Attribute) and node.func.attr == "set"
              and isinstance(node.func.value, ast.Name) and node.func.value.id == "pk" and node.args):
            bad = _has_literal(node.args[0])  # ControlPacker.set(slot, value): the slot of c
        else:
            continue
        if bad:
            hits.append(f"{rel}:{node.lineno}: {ast.unparse(node)}")
    return hits


def test_no_bare_index_into_a_packed_array():
    hits = []
    for path in sorted(SRC.rglob("*.py")):
        rel = path.relative_to(SRC).as_posix()
        if not SKIP or not rel.startswith(SKIP):
            hits += bare_indices(path, rel)
    assert hits == [], "bare indices into packed arrays (use the names of atvsim.core.layout):\n" + "\n".join(hits)


def test_the_scan_finds_bare_indices(tmp_path):
    """The scan flags the forms the declaration replaced, and passes their named versions."""
    src = tmp_path / "m.py"
    src.write_text("row[13] = 1\nc[o + 1]\nO[:, 3]\nx[S.N_STATE:S.N_STATE + 4]\npk.set(base + 2, 1.0)\n"
                   "row[OUT_MX1]\nc[o + PWL_N]\nO[0]\nO[:, io]\nparts[0]\nc[o + 1]  # not a slot: next knot\n")
    assert [h.split(": ", 1)[1] for h in bare_indices(src, "core/m.py")] == [
        "row[13]", "c[o + 1]", "O[:, 3]", "x[S.N_STATE:S.N_STATE + 4]", "pk.set(base + 2, 1.0)"]
