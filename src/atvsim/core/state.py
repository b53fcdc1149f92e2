"""Named positions in the state, input and unknown vectors of the dynamics and the rows of its residual.

Generated from the declaration in `atvsim.core.layout`. Drives and steering modes may append
states of their own after the base state; the offset of each block is in the control array
(``atvsim.core.controls``), and every core function takes the state size from its arrays.
"""

from __future__ import annotations

# <generated layout state: python -m atvsim.core.layoutgen --write; do not edit>
# the state x (world pose, articulation, body-frame velocities, controller) (declared in atvsim.core.layout.STATE)
X1 = 0  #: front CG position, world frame, m
Y1 = 1  #: front CG position, world frame, m
THETA1 = 2  #: heading, rad
ALPHA = 3  #: articulation angle theta1 - theta2, rad
V1X = 4  #: front CG velocity, front body frame, m/s
V1Y = 5  #: front CG velocity, front body frame, m/s
W1 = 6  #: yaw rate, rad/s
DALPHA = 7  #: articulation rate, rad/s
SPEED_ERROR_INTEGRAL = 8  #: integral of the speed-hold error, m
# drives and steering modes append states of their own; their offsets are in the control header
N_STATE = 9  #: size of the base state
STATE_NAMES = (
    "x1", "y1", "theta1", "alpha", "v1x", "v1y", "w1", "alpha_rate", "speed_error_integral",
)
# </generated layout state>
# <generated layout inputs: python -m atvsim.core.layoutgen --write; do not edit>
# the inputs u of the dynamics (declared in atvsim.core.layout.INPUTS)
T1L = 0  #: driving force of the front-left track, N
T1R = 1  #: driving force of the front-right track, N
T2L = 2  #: driving force of the rear-left track, N
T2R = 3  #: driving force of the rear-right track, N
STEER_MOMENT = 4  #: steer moment M (+M on the front unit, -M on the rear), N m
DDALPHA = 5  #: prescribed articulation acceleration (prescribed mode only), rad/s^2
# on soil the tracks are driven through their belts: the thrusts above are 0
VT1L = 6  #: belt speed of the front-left track relative to the body (sprocket radius x rate), m/s
VT1R = 7  #: belt speed of the front-right track, m/s
VT2L = 8  #: belt speed of the rear-left track, m/s
VT2R = 9  #: belt speed of the rear-right track, m/s
TQ1L = 10  #: sprocket torque of the front-left track (torque drives), N m
TQ1R = 11  #: sprocket torque of the front-right track, N m
TQ2L = 12  #: sprocket torque of the rear-left track, N m
TQ2R = 13  #: sprocket torque of the rear-right track, N m
N_INPUT = 14  #: size of the input vector
# </generated layout inputs>
# <generated layout unknowns: python -m atvsim.core.layoutgen --write; do not edit>
# the unknowns z of the per-evaluation linear solve (declared in atvsim.core.layout.UNKNOWNS)
DV1X = 0  #: front CG acceleration dv1x/dt, body frame, m/s^2
DV1Y = 1  #: front CG acceleration dv1y/dt, body frame, m/s^2
DW1 = 2  #: front yaw acceleration, rad/s^2
DDALPHA_OR_M = 3  #: ddalpha (moment mode, rad/s^2) or M (prescribed-alpha mode, N m)
JOINT_FX = 4  #: force of the rear unit on the front unit at the joint, front frame x, N
JOINT_FY = 5  #: the same, front frame y, N
N_UNKNOWN = 6  #: size of the unknown vector
# </generated layout unknowns>
# <generated layout equations: python -m atvsim.core.layoutgen --write; do not edit>
# the rows of the residual (equations (26)-(31)) (declared in atvsim.core.layout.EQUATIONS)
EQ_FRONT_X = 0  #: front unit, force balance along its x, N
EQ_FRONT_Y = 1  #: front unit, force balance along its y, N
EQ_FRONT_YAW = 2  #: front unit, yaw moment balance, N m
EQ_REAR_X = 3  #: rear unit, force balance along its x, N
EQ_REAR_Y = 4  #: rear unit, force balance along its y, N
EQ_REAR_YAW = 5  #: rear unit, yaw moment balance, N m
N_EQUATION = 6  #: rows of the residual (= N_UNKNOWN)
# </generated layout equations>
# <generated layout tracks: python -m atvsim.core.layoutgen --write; do not edit>
# the four tracks, in the order of every per-track block (declared in atvsim.core.layout.TRACKS)
TRACK_1L = 0  #: front-left track
TRACK_1R = 1  #: front-right track
TRACKS_PER_UNIT = 2  #: tracks per unit (track k is on unit k // TRACKS_PER_UNIT, left if k % it == 0)
TRACK_2L = 2  #: rear-left track
TRACK_2R = 3  #: rear-right track
N_TRACKS = 4  #: tracks (the per-track blocks of the inputs, the belt states and the soil outputs)
# </generated layout tracks>

MODE_MOMENT = 0  #: steer moment given, alpha free
MODE_PRESCRIBED = 1  #: alpha(t) prescribed, steer moment is an output
