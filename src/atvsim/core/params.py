"""Named positions in the flat vehicle parameter array (SI units).

The positions are generated from the declaration in `atvsim.core.layout`. The
outer layer (`atvsim.model.vehicle.Vehicle.to_array`) packs a vehicle into a
float64 array; the core reads it through these names, never through bare
indices.
"""

from __future__ import annotations

# <generated layout params: python -m atvsim.core.layoutgen --write; do not edit>
# the flat model parameter array p (SI units) (declared in atvsim.core.layout.PARAMS)
# front unit (1)
M1 = 0  #: mass of the front unit, kg
I1Z = 1  #: yaw moment of inertia of the front unit about its CG, kg m^2
L1H = 2  #: distance front CG -> articulation joint, m
L1 = 3  #: track ground-contact length of the front unit, m
H1C = 4  #: CG height of the front unit, m
N1 = 5  #: road wheels per side on the front unit (stored as float), 1
# rear unit (2)
M2 = 6  #: mass of the rear unit, kg
I2Z = 7  #: yaw moment of inertia of the rear unit about its CG, kg m^2
L2H = 8  #: distance rear CG -> articulation joint, m
L2 = 9  #: track ground-contact length of the rear unit, m
H2C = 10  #: CG height of the rear unit, m
N2 = 11  #: road wheels per side on the rear unit (stored as float), 1
# shared
B = 12  #: track gauge (distance between track centre lines), m
HH = 13  #: height of the articulation joint, m
VEHICLE_SIZE = 14  #: length of the flat vehicle parameter array
# model block, after the vehicle block (see atvsim.model.assembly.model_array)
G = 14  #: gravitational acceleration, m/s^2
TERRAIN_KIND = 15  #: 0 = firm ground (loads under road wheels), 1 = soft ground (uniform pressure), 2 = soil
C_LAT = 16  #: lateral (steer) resistance coefficient: mu on firm, eps_steer on soft ground, 1
C_LON = 17  #: longitudinal (motion) resistance coefficient: f_r on firm, eps_long on soft ground, 1
EPS = 18  #: regularisation speed of sign(): sign(s) -> clip(s / EPS, -1, 1) (0 = hard sign), m/s
FORMULATION = 19  #: 0 = consistent Newton-Euler (the default), 1 = the paper's (26)-(33) as printed
# the three departures of the paper's formulation from the consistent one (each 1.0 = on)
PAPER_CENTRIFUGAL = 20  #: add the centrifugal force F_ic = m_i v_i^2 / R_i (32) in (26)-(31)
PAPER_ICR_MOMENTS = 21  #: Euler equations (28), (31) about the instantaneous steering centre, not the CG
PAPER_CENTRIFUGAL_LOADS = 22  #: load transfer (16), (21), (22) from F_ic at h_ic instead of -m_i a_i
# terrain plane (docs/slopes-hydraulics.md): X1, Y1, theta1 are coordinates in the plane's frame
SLOPE_ANGLE = 23  #: angle a of the plane to the horizontal (its steepest slope), 0 <= a < pi/2, rad
SLOPE_HEADING = 24  #: heading psi of the fall line (the downhill direction) in the plane frame, rad
SOIL_BLOCK = 25  #: first slot of the block of the soil model (terramechanics), to MODEL_SIZE
# soil (SoilGround, docs/terramechanics.md): the Bekker and Janosi-Hanamoto parameters and the numerics
SOIL_N = 25  #: sinkage exponent n, 1
SOIL_KC = 26  #: cohesive modulus k_c, N/m^(n+1)
SOIL_KPHI = 27  #: frictional modulus k_phi, N/m^(n+2)
SOIL_C = 28  #: cohesion c, Pa
SOIL_TANPHI = 29  #: tan of the angle of internal shearing resistance, 1
SOIL_K = 30  #: shear deformation modulus K, m
SOIL_PRESSURE = 31  #: normal-load model (atvsim.core.terra PRESSURE_UNIFORM, _LINEAR, _ROAD_WHEELS)
SOIL_SHEAR = 32  #: shear-displacement form (atvsim.core.terra SHEAR_BODY, SHEAR_GROUND)
SOIL_ORDER = 33  #: Gauss-Legendre points per piece of the contact (1 to atvsim.core.terra.MAX_ORDER)
# the track geometry each unit's soil contact needs (front block, then the rear block)
TRACK_WIDTH1 = 34  #: track width b of the front unit, m
SPROCKET_RADIUS1 = 35  #: sprocket pitch radius of the front unit (belt speed = radius x rate), m
TRACK_INERTIA1 = 36  #: rotary inertia of sprocket, belt and running gear, front (0: not given), kg m^2
COMPACTION_R0_1 = 37  #: Bekker compaction resistance of one front track at its static load, N
COMPACTION_SLOPE1 = 38  #: its derivative with respect to the track load at the static load, 1
TRACK_WIDTH2 = 39  #: track width b of the rear unit, m
SPROCKET_RADIUS2 = 40  #: sprocket pitch radius of the rear unit (belt speed = radius x rate), m
TRACK_INERTIA2 = 41  #: rotary inertia of sprocket, belt and running gear, rear (0: not given), kg m^2
COMPACTION_R0_2 = 42  #: Bekker compaction resistance of one rear track at its static load, N
COMPACTION_SLOPE2 = 43  #: its derivative with respect to the track load at the static load, 1
# soil memory (atvsim.core.compaction): ruts of the front unit's tracks and of earlier passes
SOIL_RUTS = 44  #: 0 = every track on fresh soil; 1 = rear tracks in the front ruts (first pass); 2 = later
SOIL_KU = 45  #: unloading-reloading stiffness k_u of the soil (inf = rigid), Pa/m
COMPACTION_RUT_R0_1 = 46  #: compaction resistance of one front track fully in a rut at its static load, N
COMPACTION_RUT_SLOPE1 = 47  #: its derivative with respect to the track load at the static load, 1
COMPACTION_RUT_R0_2 = 48  #: the same for a rear track, N
COMPACTION_RUT_SLOPE2 = 49  #: its derivative with respect to the track load at the static load, 1
# track-surface shear strength and bulldozing resistance (atvsim.core.belt), front then rear block
SHEAR_C1 = 50  #: cohesion (soil, grousers: with Bekker's side-shear factor) or belt adhesion, front, Pa
SHEAR_TANPHI1 = 51  #: tan of the shearing angle (soil, grousers) or of the belt-soil friction angle, front, 1
BULLDOZING_R0_1 = 52  #: Bekker bulldozing resistance of one front track at its static load (0: off), N
BULLDOZING_SLOPE1 = 53  #: its derivative with respect to the track load at the static load, 1
SHEAR_C2 = 54  #: the same for the rear unit, Pa
SHEAR_TANPHI2 = 55  #: the same for the rear unit, 1
BULLDOZING_R0_2 = 56  #: the same for the rear unit, N
BULLDOZING_SLOPE2 = 57  #: the same for the rear unit, 1
WALL1 = 58  #: bulldozing resistance of a front track's side wall at the static load over that load (0: off), 1
WALL2 = 59  #: the same for the rear unit (WALL1 + unit), 1
# bulldozing in a rut (only the layer below the rut's depth is pushed), front then rear, RUT_UNIT_STRIDE apart
BULLDOZING_RUT_R0_1 = 60  #: bulldozing resistance of one front track fully in a rut at its static load, N
BULLDOZING_RUT_SLOPE1 = 61  #: its derivative with respect to the track load at the static load, 1
BULLDOZING_RUT_R0_2 = 62  #: the same for a rear track, N
BULLDOZING_RUT_SLOPE2 = 63  #: its derivative with respect to the track load at the static load, 1
MODEL_SIZE = 64  #: length of the full flat model parameter array
# </generated layout params>

#: offsets between the front and rear blocks of the soil track geometry, the ruts and the belts
SOIL_UNIT_STRIDE = TRACK_WIDTH2 - TRACK_WIDTH1
RUT_UNIT_STRIDE = COMPACTION_RUT_R0_2 - COMPACTION_RUT_R0_1
BELT_UNIT_STRIDE = SHEAR_C2 - SHEAR_C1

TERRAIN_FIRM = 0
TERRAIN_SOFT = 1
TERRAIN_SOIL = 2  #: soil: Janosi-Hanamoto shear and Bekker compaction from the belt speeds (the soil block)

#: offset between the front-unit and the rear-unit blocks
UNIT_STRIDE = M2 - M1
