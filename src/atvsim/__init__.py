"""atvsim: kinematics and dynamics of articulated tracked vehicles.

Two tracked units joined by an articulation joint and steered by the
articulation angle (Bv206-class carriers, forestry and robotic crawlers).
Conventions: ISO 8855 (x forward, y left, z up), SI units. See
``docs/theory.md`` for the model and every deviation from the seed paper.
"""

from .errors import ConfigError
from .kinematics import kinematics_table, steady_no_slip
from .path import KinematicPath, simulate_path
from .drivers import PrescribedSteer, SpeedHold, SteerMoment, SteerServo, ThrustDrive, ThrustSplit
from .profiles import Constant, Ramp, Sine, Step, Table, parse_profile
from .results import SimulationResult
from .scenario import Scenario, load_scenario
from .simulate import ArticulationLimit, LiftOff, SimulationError, Stall, simulate
from .terrain import FirmGround, SoftGround, Terrain, load_terrain
from .vehicle import Unit, Vehicle, list_presets, load_vehicle, preset

__version__ = "0.1.0"

__all__ = [
    "ArticulationLimit",
    "FirmGround",
    "LiftOff",
    "PrescribedSteer",
    "Scenario",
    "SimulationError",
    "SimulationResult",
    "SoftGround",
    "SpeedHold",
    "Stall",
    "SteerMoment",
    "SteerServo",
    "Terrain",
    "ThrustDrive",
    "ThrustSplit",
    "load_scenario",
    "load_terrain",
    "simulate",
    "ConfigError",
    "Constant",
    "KinematicPath",
    "Ramp",
    "Sine",
    "Step",
    "Table",
    "Unit",
    "Vehicle",
    "kinematics_table",
    "list_presets",
    "load_vehicle",
    "parse_profile",
    "preset",
    "simulate_path",
    "steady_no_slip",
    "__version__",
]
