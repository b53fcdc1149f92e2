"""Named positions in the state, input and unknown vectors of the dynamics."""

from __future__ import annotations

# state x (world pose, articulation, body-frame velocities, controller state)
X1 = 0  #: front CG x in the world frame, m
Y1 = 1  #: front CG y in the world frame, m
THETA1 = 2  #: front heading, rad
ALPHA = 3  #: articulation angle theta1 - theta2, rad
V1X = 4  #: front CG forward velocity (front body frame), m/s
V1Y = 5  #: front CG lateral velocity (front body frame, + left), m/s
W1 = 6  #: front yaw rate, rad/s
DALPHA = 7  #: articulation rate, rad/s
SPEED_ERROR_INTEGRAL = 8  #: integral of the speed-hold error, m (0 without a PI driver)
#: Size of the base state. Drives and steering modes may append states of their own after it;
#: the offset of each block is in the control array (``atvsim.core.controls``), and every
#: core function takes the state size from its arrays.
N_STATE = 9

STATE_NAMES = ("x1", "y1", "theta1", "alpha", "v1x", "v1y", "w1", "alpha_rate", "speed_error_integral")

# inputs u
T1L = 0  #: driving force of the front-left track, N
T1R = 1  #: driving force of the front-right track, N
T2L = 2  #: driving force of the rear-left track, N
T2R = 3  #: driving force of the rear-right track, N
STEER_MOMENT = 4  #: steer moment M (+M on the front unit, -M on the rear), N m
DDALPHA = 5  #: prescribed articulation acceleration, rad/s^2 (prescribed mode only)
# on soil (TERRAIN_SOIL) the tracks are driven through their belts: the thrusts above are 0 and the
# ground law takes the belt speeds; the sprocket torques drive the belt states of a torque drive
VT1L = 6  #: belt speed of the front-left track relative to the body (sprocket radius x rate), m/s
VT1R = 7  #: belt speed of the front-right track, m/s
VT2L = 8  #: belt speed of the rear-left track, m/s
VT2R = 9  #: belt speed of the rear-right track, m/s
TQ1L = 10  #: sprocket torque of the front-left track, N m (torque drives)
TQ1R = 11
TQ2L = 12
TQ2R = 13
N_INPUT = 14

# unknowns z of the per-evaluation linear solve
DV1X = 0
DV1Y = 1
DW1 = 2
DDALPHA_OR_M = 3  #: ddalpha (moment mode) or M (prescribed-alpha mode)
JOINT_FX = 4  #: force of the rear unit on the front unit at the joint, front frame x, N
JOINT_FY = 5  #: the same, front frame y, N
N_UNKNOWN = 6

MODE_MOMENT = 0  #: steer moment given, alpha free
MODE_PRESCRIBED = 1  #: alpha(t) prescribed, steer moment is an output
