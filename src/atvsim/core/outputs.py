"""Output tables of a run, computed in one compiled pass over the output times.

For each output time the inputs, the unknowns of the dynamics and every
derived quantity (rear-unit motion, accelerations, joint force, load moments,
side slip, turning radii, ICR offsets, track slip angles, load margin) are
written into a row of a float64 matrix; the column order is ``OUTPUT_NAMES``.
The outer layer (``atvsim.sim.results``) attaches the names and units.
Per-track ground forces and contact loads come from
``atvsim.core.dynamics.contact_series``.
"""

from __future__ import annotations

import math

import numpy as np

from . import controls as C
from . import params as P
from . import state as S
from ._jit import borrow, jit, keep_alive
from .dynamics import load_margin_of, load_moments_at
from .kinematics import rear_velocity

#: Derived outputs, in column order (names without units; the outer layer adds them), and the
#: plant inputs as applied (the steer moment is solved in prescribed-alpha mode).
# <generated layout outputs: python -m atvsim.core.layoutgen --write; do not edit>
# the derived output columns of a run (the rows of output_table) (declared in atvsim.core.layout.OUTPUTS)
OUT_X2 = 0  #: rear CG position, world frame, m
OUT_Y2 = 1  #: rear CG position, world frame, m
OUT_THETA2 = 2  #: heading, rad
OUT_V2X = 3  #: rear CG velocity, rear body frame, m/s
OUT_V2Y = 4  #: rear CG velocity, rear body frame, m/s
OUT_W2 = 5  #: yaw rate, rad/s
OUT_DV1X = 6  #: front CG acceleration dv/dt, body frame, m/s^2
OUT_DV1Y = 7  #: front CG acceleration dv/dt, body frame, m/s^2
OUT_DW1 = 8  #: yaw acceleration, rad/s^2
OUT_ALPHA_ACC = 9  #: articulation acceleration, rad/s^2
OUT_DW2 = 10  #: yaw acceleration, rad/s^2
OUT_JOINT_FX = 11  #: force of the rear unit on the front unit at the joint, front frame, N
OUT_JOINT_FY = 12  #: force of the rear unit on the front unit at the joint, front frame, N
OUT_UNIT1 = 13  #: first of the front unit's columns (UNIT_OUTPUTS)
OUT_MX1 = 13  #: roll / pitch moment of the forces at height, N m
OUT_MY1 = 14  #: roll / pitch moment of the forces at height, N m
OUT_BETA1 = 15  #: side-slip angle, rad
OUT_R1 = 16  #: turning radius, eq. (11), m
OUT_D1 = 17  #: ICR longitudinal offset, eq. (9), m
OUT_PHI1L = 18  #: track slip angle, rad
OUT_PHI1R = 19  #: track slip angle, rad
OUT_UNIT2 = 20  #: first of the rear unit's columns (UNIT_OUTPUTS)
OUT_MX2 = 20  #: roll / pitch moment of the forces at height, N m
OUT_MY2 = 21  #: roll / pitch moment of the forces at height, N m
OUT_BETA2 = 22  #: side-slip angle, rad
OUT_R2 = 23  #: turning radius, eq. (11), m
OUT_D2 = 24  #: ICR longitudinal offset, eq. (9), m
OUT_PHI2L = 25  #: track slip angle, rad
OUT_PHI2R = 26  #: track slip angle, rad
OUT_LOAD_MARGIN = 27  #: smallest normal load / mean load (< 0: lift-off), 1
N_OUTPUT = 28  #: number of the derived outputs; the drive's and the steering's own follow
OUTPUT_NAMES = (
    "x2", "y2", "theta2", "v2x", "v2y", "w2", "dv1x", "dv1y", "dw1", "alpha_acc", "dw2", "joint_Fx",
    "joint_Fy", "Mx1", "My1", "beta1", "R1", "D1", "phi1L", "phi1R", "Mx2", "My2", "beta2", "R2", "D2",
    "phi2L", "phi2R", "load_margin",
)
# </generated layout outputs>
# <generated layout unit_outputs: python -m atvsim.core.layoutgen --write; do not edit>
# one unit's output columns, from OUT_UNIT1 or OUT_UNIT2 (declared in atvsim.core.layout.UNIT_OUTPUTS)
UO_MX = 0  #: roll moment of the forces at height, N m
UO_MY = 1  #: pitch moment of the forces at height, N m
UO_BETA = 2  #: side-slip angle, rad
UO_R = 3  #: turning radius, eq. (11), m
UO_D = 4  #: ICR longitudinal offset, eq. (9), m
UO_PHI_L = 5  #: slip angle of the left track, rad
UO_PHI_R = 6  #: slip angle of the right track, rad
N_UNIT_OUTPUT = 7  #: columns per unit
# </generated layout unit_outputs>
# <generated layout plant_inputs: python -m atvsim.core.layoutgen --write; do not edit>
# the plant inputs as applied (the columns of U) (declared in atvsim.core.layout.PLANT_INPUTS)
PI_F1L = 0  #: track driving force, N
PI_F1R = 1  #: track driving force, N
PI_F2L = 2  #: track driving force, N
PI_F2R = 3  #: track driving force, N
PI_M = 4  #: steer moment (+ on the front unit), N m
N_PLANT_INPUT = 5  #: number of the plant inputs
INPUT_NAMES = (
    "F1L", "F1R", "F2L", "F2R", "M",
)
# </generated layout plant_inputs>


@jit
def output_table(p, c, T, Y, use_basis, BASIS, XE, U, Z, O, OK):
    """Fill the output rows for the states ``Y`` (nt, n_state) at the times ``T``.

    Parameters
    ----------
    p, c : ndarray
        Model parameters and control array.
    T : ndarray (nt,)
        Times, s.
    Y : ndarray (nt, n_state)
        States (as integrated).
    use_basis : bool
        Take the ground-force basis from ``BASIS`` (user terrain models) instead of the core.
    BASIS : ndarray (nt, N_BASIS)
        Ground-force bases (read only with ``use_basis``).
    XE : ndarray (nt, n_state)
        Output: effective states (alpha and its rate from the profile in prescribed mode).
    U : ndarray (nt, N_PLANT_INPUT)
        Output: thrusts (N) and steer moment (N m).
    Z : ndarray (nt, N_UNKNOWN)
        Output: the unknowns of the linear solve (``atvsim.core.state``).
    O : ndarray (nt, N_OUTPUT + drive and steering outputs)
        Output: derived quantities in the order of ``OUTPUT_NAMES``, then the drive's and the
        steering's own outputs (``atvsim.core.controls.drive_outputs``, ``steer_outputs``).
    OK : ndarray (nt,) of bool
        Output: False where the linear system was singular.
    """
    n = Y.shape[1]
    own = (np.empty(n), np.empty(S.N_INPUT), np.empty(S.N_UNKNOWN), np.empty(n), np.empty(C.RHS_WORKSPACE))
    xe, u, z, dx, ws = borrow(own[0]), borrow(own[1]), borrow(own[2]), borrow(own[3]), borrow(own[4])
    p, c, Y, BASIS, O = borrow(p), borrow(c), borrow(Y), borrow(BASIS), borrow(O)  # no reference counting inside
    mode = C.mode_of(c)
    L1H, L2H, hb = p[P.L1H], p[P.L2H], 0.5 * p[P.B]
    for i in range(T.shape[0]):
        x = Y[i]
        if use_basis:
            C.effective_state(c, T[i], x, xe)
            ok = C.eval_rhs_from_basis(p, c, T[i], x, BASIS[i], xe, u, z, dx)
        else:
            ok = C.full_rhs(p, c, T[i], x, xe, u, z, dx, ws)
        OK[i] = ok
        for k in range(n):
            XE[i, k] = xe[k]
        for k in range(S.N_UNKNOWN):
            Z[i, k] = z[k]
        U[i, PI_F1L] = u[S.T1L]
        U[i, PI_F1R] = u[S.T1R]
        U[i, PI_F2L] = u[S.T2L]
        U[i, PI_F2R] = u[S.T2R]
        U[i, PI_M] = C.steer_moment_of(c, u, z)
        dda = u[S.DDALPHA] if mode == S.MODE_PRESCRIBED else z[S.DDALPHA_OR_M]
        v1x, v1y, w1, a, da = xe[S.V1X], xe[S.V1Y], xe[S.W1], xe[S.ALPHA], xe[S.DALPHA]
        v2x, v2y, w2 = rear_velocity(v1x, v1y, w1, a, da, L1H, L2H)
        th1 = xe[S.THETA1]
        th2 = th1 - a
        mx1, my1, mx2, my2, a1x, a1y, a2x, a2y = load_moments_at(
            p, xe, z[S.DV1X], z[S.DV1Y], z[S.DW1], dda, z[S.JOINT_FX], z[S.JOINT_FY])
        row = O[i]
        row[OUT_X2] = xe[S.X1] - L1H * math.cos(th1) - L2H * math.cos(th2)
        row[OUT_Y2] = xe[S.Y1] - L1H * math.sin(th1) - L2H * math.sin(th2)
        row[OUT_THETA2] = th2
        row[OUT_V2X] = v2x
        row[OUT_V2Y] = v2y
        row[OUT_W2] = w2
        row[OUT_DV1X] = z[S.DV1X]
        row[OUT_DV1Y] = z[S.DV1Y]
        row[OUT_DW1] = z[S.DW1]
        row[OUT_ALPHA_ACC] = dda
        row[OUT_DW2] = z[S.DW1] - dda
        row[OUT_JOINT_FX] = z[S.JOINT_FX]
        row[OUT_JOINT_FY] = z[S.JOINT_FY]
        dv2x = a2x + w2 * v2y
        dv2y = a2y - w2 * v2x
        _unit_outputs(row, OUT_UNIT1, v1x, v1y, w1, z[S.DV1X], z[S.DV1Y], mx1, my1, hb)
        _unit_outputs(row, OUT_UNIT2, v2x, v2y, w2, dv2x, dv2y, mx2, my2, hb)
        row[OUT_LOAD_MARGIN] = load_margin_of(p, xe, z, mode, u)
        C.drive_outputs(p, c, T[i], xe, u, z, row, N_OUTPUT)
        C.steer_outputs(p, c, T[i], xe, u, z, row, N_OUTPUT + int(c[C.DRIVE_N_OUTPUTS]))
    keep_alive(own)


@jit
def _unit_outputs(row, o, vx, vy, w, dvx, dvy, mx, my, hb):
    """Mx, My, beta, R, D and the two track slip angles of one unit into ``row[o:o+N_UNIT_OUTPUT]``."""
    row[o + UO_MX] = mx
    row[o + UO_MY] = my
    v2 = vx * vx + vy * vy
    dphi = w + ((dvy * vx - vy * dvx) / v2 if v2 > 0.0 else 0.0)  # (7), (11)
    speed = math.sqrt(v2)
    row[o + UO_BETA] = math.atan2(vy, vx) if speed > 0.0 else 0.0
    row[o + UO_R] = speed / dphi if dphi != 0.0 else math.inf
    if w != 0.0:
        row[o + UO_D] = -vy / w
    else:
        row[o + UO_D] = 0.0 if vy == 0.0 else math.copysign(math.inf, -vy)
    for j in range(2):
        y = hb if j == 0 else -hb
        sx = vx - w * y
        row[o + UO_PHI_L + j] = math.atan2(vy, sx) if (vy != 0.0 or sx != 0.0) else 0.0
