"""One model assembly: vehicle, terrain, drive, steer and events packed once for the core.

`Model` is built once from the friendly objects; it owns the flat parameter
array, the control array, the breakpoints of the inputs and the default
initial state. Every path starts from it: `atvsim.simulate` (solve_ivp or
compiled), batches and sweeps, steady turning, and the evaluation of a single
state (`Model.evaluate`).
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from .. import _validate as v
from ..core import controls as C
from ..core import events as ce
from ..core import ground as G
from ..core.dynamics import contact_series, contact_series_soil
from ..core import outputs as co
from ..core import params as P
from ..core._jit import as_writable
from ..core import state as S
from ..core.kinematics import no_slip_yaw_rate, rear_velocity
from ..core.slope import normal_gravity
from ..errors import ConfigError, SimulationError
from .registry import (DRIVES, STEERS, DriveMode, SteerMode, check_belts, check_events, drive_names, steer_names,
                       terrain_names)
from .events import Event, LiftOff
from .packing import ControlPacker, PackContext
from .profiles import Constant, Profile, Table
from .slope import Slope
from .terrain import Terrain, UnitContact
from .vehicle import Vehicle

__all__ = [
    "STANDARD_GRAVITY",
    "FORMULATIONS",
    "PAPER_OPTIONS",
    "Model",
    "StateSolution",
    "model_array",
    "unit_contact",
    "state_vector",
    "input_vector",
]

#: Standard gravity, m/s^2 (ISO 80000-3).
STANDARD_GRAVITY = 9.80665
#: Formulations: ``"consistent"`` (Newton-Euler, the default) and ``"paper"`` ((26)-(33) as printed:
#: explicit centrifugal force, moments about the instantaneous steering centre; see docs/theory.md).
FORMULATIONS = ("consistent", "paper")
#: The separate departures of the paper formulation (all on for ``"paper"``, all off for ``"consistent"``).
PAPER_OPTIONS = ("centrifugal", "icr_moments", "centrifugal_loads")

def model_array(
    vehicle: Vehicle, terrain: Terrain, *, gravity: float = STANDARD_GRAVITY, formulation: str = "consistent",
    paper_options: Mapping[str, bool] | None = None, slope: Slope | None = None,
) -> np.ndarray:
    """Pack vehicle, terrain and model options into the core's flat parameter array.

    Parameters
    ----------
    vehicle : Vehicle
    terrain : Terrain
    gravity : float, optional
        m/s^2.
    formulation : str, optional
        ``"consistent"`` or ``"paper"``.
    paper_options : mapping of str to bool, optional
        With ``formulation="paper"``: switch off single departures
        (`PAPER_OPTIONS`) to study their effect one by one.
    slope : Slope, optional
        The terrain plane (default level ground; level packs exact zeros).

    Returns
    -------
    numpy.ndarray (MODEL_SIZE,)
        Read-only, as the core's entry points are compiled for it (`atvsim.core.precompile`);
        ``.copy()`` gives an array to edit.
    """
    if not isinstance(formulation, str) or formulation not in FORMULATIONS:
        raise ConfigError(f"formulation = {formulation!r}: expected one of {', '.join(FORMULATIONS)}")
    opts = {k: formulation == "paper" for k in PAPER_OPTIONS}
    if paper_options:
        if formulation != "paper":
            raise ConfigError("paper_options: only with formulation = 'paper'")
        for k, val in paper_options.items():
            if k not in PAPER_OPTIONS:
                raise ConfigError(f"paper_options: unknown {k!r}; allowed are {', '.join(PAPER_OPTIONS)}")
            opts[k] = bool(val)
    p = np.zeros(P.MODEL_SIZE)
    p[: P.VEHICLE_SIZE] = vehicle.to_array()
    p[P.G] = v.real("gravity", gravity, ge=0.1, le=100.0, unit="m/s^2")
    kind = terrain.core_kind
    p[P.TERRAIN_KIND] = -1 if kind is None else kind
    if kind is not None:
        p[P.C_LAT], p[P.C_LON] = terrain.coefficients
    p[P.EPS] = terrain.regularisation_speed
    p[P.FORMULATION] = FORMULATIONS.index(formulation)
    p[P.PAPER_CENTRIFUGAL] = float(opts["centrifugal"])
    p[P.PAPER_ICR_MOMENTS] = float(opts["icr_moments"])
    p[P.PAPER_CENTRIFUGAL_LOADS] = float(opts["centrifugal_loads"])
    if slope is not None:
        if not isinstance(slope, Slope):
            raise ConfigError(f"slope = {slope!r}: expected an atvsim Slope")
        slope.pack(p)
    pack_soil = getattr(terrain, "pack_soil", None)
    if pack_soil is not None:  # SoilGround: the soil block, after gravity and the slope it depends on
        pack_soil(p, vehicle)
    p.setflags(write=False)
    return p


def unit_contact(vehicle: Vehicle, unit: int, gravity: float = STANDARD_GRAVITY) -> UnitContact:
    """The `UnitContact` of unit 0 (front) or 1 (rear)."""
    u = vehicle.front if unit == 0 else vehicle.rear
    return UnitContact(u.mass, u.contact_length, u.road_wheels, vehicle.gauge, gravity)


def state_vector(values: Mapping[str, float] | None = None, **kw: float) -> np.ndarray:
    """A core state vector from named values (others 0); names: ``atvsim.core.state.STATE_NAMES``."""
    x = np.zeros(S.N_STATE)
    for name, val in {**(values or {}), **kw}.items():
        if name not in S.STATE_NAMES:
            raise ConfigError(f"state {name!r}: unknown; allowed are {', '.join(S.STATE_NAMES)}")
        x[S.STATE_NAMES.index(name)] = v.real(f"state {name}", val)
    return x


def input_vector(
    thrusts: tuple[float, float, float, float] = (0.0, 0.0, 0.0, 0.0),
    steer_moment: float = 0.0,
    alpha_acceleration: float = 0.0,
) -> np.ndarray:
    """A core input vector: thrusts (front-left, front-right, rear-left, rear-right, N), M (N m), ddalpha."""
    u = np.zeros(S.N_INPUT)
    u[[S.T1L, S.T1R, S.T2L, S.T2R]] = thrusts
    u[S.STEER_MOMENT] = steer_moment
    u[S.DDALPHA] = alpha_acceleration
    return u


@dataclass(frozen=True)
class StateSolution:
    """Everything the dynamics determines at one state and time.

    Attributes
    ----------
    state : numpy.ndarray
        The effective state (alpha and its rate from the profile in prescribed mode).
    inputs : numpy.ndarray
        The core input vector (``atvsim.core.state``: four thrusts, M, ddalpha).
    dv1x, dv1y, dw1, ddalpha : float
        Accelerations (m/s^2, rad/s^2).
    steer_moment : float
        M, N m (given in moment mode, solved in prescribed mode).
    joint_force : (float, float)
        Force of the rear unit on the front unit at the joint, front frame, N.
    Mx, My : (float, float)
        Roll and pitch moments setting the loads of the front and rear units, N m.
    load_margin : float
        Smallest load over both units / mean load (< 0: lift-off).
    derivative : numpy.ndarray
        dx/dt of the core state.
    """

    state: np.ndarray
    inputs: np.ndarray
    dv1x: float
    dv1y: float
    dw1: float
    ddalpha: float
    steer_moment: float
    joint_force: tuple[float, float]
    Mx: tuple[float, float]
    My: tuple[float, float]
    load_margin: float
    derivative: np.ndarray


def _replace_path(obj: Any, path: list[str], value: Any, where: str) -> Any:
    """``obj`` with the field at ``path`` set to ``value`` (frozen dataclasses, validated again)."""
    name = path[0]
    if isinstance(obj, Vehicle):
        if len(path) != 1:
            raise ConfigError(f"{where}: a vehicle parameter has no sub-field ({'.'.join(path)})")
        return obj.replace(**{name: value})
    if not dataclasses.is_dataclass(obj):
        raise ConfigError(f"{where}: {type(obj).__name__} has no field {name!r}")
    fields = {f.name for f in dataclasses.fields(obj) if f.init}
    if isinstance(obj, Profile) and not isinstance(obj, Table):
        fields -= {"times", "values"}
    if name not in fields:
        raise ConfigError(f"{where}: {type(obj).__name__} has no parameter {name!r}; allowed are "
                          f"{', '.join(sorted(fields))}")
    if len(path) == 1:
        cur = getattr(obj, name)
        new: Any = value
        if isinstance(cur, Profile) and not isinstance(value, Profile):
            new = Constant(level=v.real(where, value))
        return dataclasses.replace(obj, **{name: new})
    return dataclasses.replace(obj, **{name: _replace_path(getattr(obj, name), path[1:], value, where)})


#: Physical bounds of the initial core states (positions within 1e9 m, angles within one turn of
#: the joint's range, speeds and rates as the inputs' bounds): every force stays finite.
_STATE_BOUNDS: dict[str, dict[str, Any]] = {
    "x1": {"ge": -1e9, "le": 1e9, "unit": "m"}, "y1": {"ge": -1e9, "le": 1e9, "unit": "m"},
    "theta1": {"ge": -1e6, "le": 1e6, "unit": "rad"}, "alpha": {"gt": -math.pi, "lt": math.pi, "unit": "rad"},
    "v1x": {"ge": -100.0, "le": 100.0, "unit": "m/s"}, "v1y": {"ge": -100.0, "le": 100.0, "unit": "m/s"},
    "w1": {"ge": -100.0, "le": 100.0, "unit": "rad/s"}, "alpha_rate": {"ge": -100.0, "le": 100.0, "unit": "rad/s"},
    "speed_error_integral": {"ge": -1e9, "le": 1e9, "unit": "m"},
}


class Model:
    """The assembled model of a run: friendly objects in, the core's flat arrays out.

    Parameters
    ----------
    vehicle : Vehicle
    terrain : Terrain
        `FirmGround`, `SoftGround` or a user model (a user model runs only
        with the solve_ivp methods).
    drive : DriveMode
        A drive of `atvsim.model.registry.DRIVES` (`ThrustDrive`, `SpeedHold`, ...). On
        `SoilGround` the tracks are driven through their belts (`TrackSpeedDrive`,
        `SprocketTorqueDrive`, or a `SpeedHold` acting through the belt speeds or torques).
    steer : SteerMode
        A steering mode of `atvsim.model.registry.STEERS` (`PrescribedSteer`, `SteerServo`, ...).
    events : sequence of Event, optional
        Watched conditions (default: a terminal `LiftOff`); one of each kind.
    gravity : float, optional
        m/s^2 (default standard gravity).
    formulation : str, optional
        ``"consistent"`` (Newton-Euler, the default) or ``"paper"`` ((26)-(33) as printed).
    paper_options : mapping of str to bool, optional
        With the paper formulation: switch its departures on or off one by one (`PAPER_OPTIONS`).
    slope : Slope, optional
        The terrain plane the vehicle drives on (default level ground).

    Attributes
    ----------
    params : numpy.ndarray
        The flat parameter array (read-only), ``atvsim.core.params``.
    controls : numpy.ndarray
        The flat control array (read-only), ``atvsim.core.controls``.
    breakpoints : numpy.ndarray
        Times (s) where the inputs have kinks or jumps (integrators stop there).
    """

    __slots__ = ("vehicle", "terrain", "drive", "steer", "events", "gravity", "formulation", "paper_options",
                 "slope", "params", "controls", "breakpoints", "n_state", "extra_states", "extra_outputs")

    def __init__(self, vehicle: Vehicle, terrain: Terrain, drive: DriveMode, steer: SteerMode, *,
                 events: Sequence[Event] = (LiftOff(),), gravity: float = STANDARD_GRAVITY,
                 formulation: str = "consistent", paper_options: Mapping[str, bool] | None = None,
                 slope: Slope | None = None) -> None:
        if not isinstance(vehicle, Vehicle):
            raise ConfigError(f"vehicle = {vehicle!r}: expected an atvsim.Vehicle")
        if not isinstance(terrain, Terrain):
            raise ConfigError(f"terrain = {terrain!r}: expected an atvsim terrain ({terrain_names()}, or a Terrain "
                              "subclass)")
        if not (isinstance(drive, DriveMode) and type(drive).key in DRIVES):
            raise ConfigError(f"drive = {v.show(drive)}: expected one of {drive_names()}")
        check_belts(terrain, drive)
        if not (isinstance(steer, SteerMode) and type(steer).key in STEERS):
            raise ConfigError(f"steer = {v.show(steer)}: expected one of {steer_names()}")
        if terrain.regularisation_speed <= 0:
            raise ConfigError("terrain.regularisation_speed = 0: the dynamics need a value > 0 m/s")
        evs = tuple(events)
        check_events(evs)
        set_ = object.__setattr__
        set_(self, "vehicle", vehicle)
        set_(self, "terrain", terrain)
        set_(self, "drive", drive)
        set_(self, "steer", steer)
        set_(self, "events", evs)
        set_(self, "gravity", v.real("gravity", gravity, ge=0.1, le=100.0, unit="m/s^2"))
        set_(self, "formulation", formulation)
        set_(self, "paper_options", dict(paper_options) if paper_options else None)
        set_(self, "slope", slope)
        p = model_array(vehicle, terrain, gravity=gravity, formulation=formulation, paper_options=paper_options,
                        slope=slope)
        pk = ControlPacker()
        ctx = PackContext(vehicle, terrain, self.gravity, float(normal_gravity(p)))
        drive.pack(pk, ctx)
        steer.pack(pk, ctx)
        for ev in evs:
            ev.pack(pk)
        c = pk.array()
        br = np.array(sorted({*drive.breakpoints(), *steer.breakpoints()}), dtype=float)
        for arr in (p, c, br):
            arr.setflags(write=False)
        set_(self, "params", p)
        set_(self, "controls", c)
        set_(self, "breakpoints", br)
        set_(self, "n_state", pk.n_state)
        set_(self, "extra_states", tuple(pk.state_labels))
        set_(self, "extra_outputs", tuple(pk.output_labels))

    def __setattr__(self, name: str, value: Any) -> None:
        raise AttributeError(f"Model is immutable; use replace({name}=...)")

    def __repr__(self) -> str:
        return (f"Model(vehicle={self.vehicle.name or 'vehicle'!r}, terrain={type(self.terrain).__name__}, "
                f"slope={self.slope!r}, "
                f"drive={type(self.drive).__name__}, steer={type(self.steer).__name__}, "
                f"events={[e.name for e in self.events]}, formulation={self.formulation!r})")

    # ------------------------------------------------------------------ description
    @property
    def mode(self) -> int:
        """Steering mode of the core (``MODE_PRESCRIBED`` or ``MODE_MOMENT``)."""
        return int(self.steer.mode)

    @property
    def compiled(self) -> bool:
        """Whether the terrain is built into the core (else only the solve_ivp methods run it)."""
        return self.terrain.core_kind is not None

    @property
    def core_state_names(self) -> tuple[str, ...]:
        """Names of every entry of the core state vector (the base state, then the added blocks)."""
        return (*S.STATE_NAMES, *self.extra_states)

    @property
    def state_index(self) -> tuple[int, ...]:
        """Positions in the core state of the states a result reports (`state_names`)."""
        base = range(S.N_STATE) if self.drive.speed_integral else range(S.SPEED_ERROR_INTEGRAL)
        return (*base, *range(S.N_STATE, self.n_state))

    @property
    def state_names(self) -> tuple[str, ...]:
        """Names of the states a result reports (the speed-error integral only with a speed hold)."""
        names = self.core_state_names
        return tuple(names[i] for i in self.state_index)

    def replace(self, **changes: Any) -> Model:
        """A copy with some of the constructor's arguments changed."""
        kw = {name: getattr(self, name) for name in ("vehicle", "terrain", "drive", "steer", "events", "gravity",
                                                       "formulation", "paper_options", "slope")}
        unknown = set(changes) - set(kw)
        if unknown:
            raise ConfigError(f"Model.replace: unknown argument {sorted(unknown)[0]!r}; allowed are {', '.join(kw)}")
        kw.update(changes)
        return Model(kw.pop("vehicle"), kw.pop("terrain"), kw.pop("drive"), kw.pop("steer"), **kw)

    def with_parameters(self, values: Mapping[str, Any], *, where: str = "parameters"
                        ) -> tuple[Model, dict[str, float]]:
        """The model with parameters set by path, and the initial states named among them.

        Paths: ``vehicle.<symbol>``, ``terrain.<field>``, ``drive.<field>`` and
        ``steer.<field>`` (down into profiles and the thrust split, e.g.
        ``steer.alpha.stop``, ``drive.split.front_share``), ``x0.<state>``.
        """
        objs: dict[str, Any] = {"vehicle": self.vehicle, "terrain": self.terrain, "drive": self.drive,
                                "steer": self.steer}
        x0: dict[str, float] = {}
        for key, val in values.items():
            parts = str(key).split(".")
            head = parts[0]
            if head == "x0":
                if len(parts) != 2 or parts[1] not in S.STATE_NAMES:
                    raise ConfigError(f"{where}: {key!r}: expected x0.<state> with a state among "
                                      f"{', '.join(S.STATE_NAMES)}")
                x0[parts[1]] = v.real(f"{where}: {key}", val)
                continue
            if head not in objs or len(parts) < 2:
                raise ConfigError(f"{where}: parameter {key!r}: expected vehicle.X, terrain.X, drive.X, steer.X "
                                  "or x0.X")
            try:
                objs[head] = _replace_path(objs[head], parts[1:], val, f"{where}: {key}")
            except ConfigError as exc:
                msg = str(exc)
                raise ConfigError(msg if msg.startswith(where) else f"{where}: {key} = {val!r}: {msg}") from None
            except TypeError as exc:
                raise ConfigError(f"{where}: {key} = {val!r}: {exc}") from None
        return self.replace(**objs), x0

    # ------------------------------------------------------------------ states
    def initial_state(self, x0: Mapping[str, float] | Sequence[float] | None = None) -> np.ndarray:
        """The core state to start from.

        Default: at the origin heading along +x, alpha and its rate from the
        steering, rolling without slip at the drive's reference speed (0 for a
        thrust drive). ``x0`` overrides it by name, or replaces it as a full
        vector (``atvsim.core.state.STATE_NAMES``).
        """
        x = np.zeros(self.n_state)
        a0, da0 = self.steer.initial()
        x[S.ALPHA], x[S.DALPHA] = a0, da0
        x[S.V1X] = self.drive.initial_speed()
        x[S.W1] = no_slip_yaw_rate(x[S.V1X], a0, da0, self.vehicle.L1H, self.vehicle.L2H)
        names = self.core_state_names
        given: dict[str, float] = {}
        if isinstance(x0, Mapping):
            given = {}
            for name, val in x0.items():
                if name not in names:
                    raise ConfigError(f"x0: unknown state {name!r}; allowed are {', '.join(names)}")
                given[name] = v.real(f"x0.{name}", val, **_STATE_BOUNDS.get(name, {}))
            for name, val in given.items():
                x[names.index(name)] = val
        # the added states start from the base state given (e.g. a path's arc length from the position) ...
        for part in (self.drive, self.steer):
            init = getattr(part, "initial_states", None)
            if init is not None:
                init(x, self.controls, self.vehicle)
        # ... unless named themselves
        for name, val in given.items():
            x[names.index(name)] = val
        if x0 is None or isinstance(x0, Mapping):
            return x
        arr = np.asarray(x0, dtype=float)
        if arr.shape != (self.n_state,):
            raise ConfigError(f"x0: expected {self.n_state} values ({', '.join(names)}), got shape {arr.shape}")
        for i, name in enumerate(names):
            v.real(f"x0.{name}", float(arr[i]), **_STATE_BOUNDS.get(name, {}))
        return arr.copy()

    # ------------------------------------------------------------------ evaluation (the Python path)
    def solve(self, t: float, x: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """(effective state, inputs u, unknowns z, dx/dt) at (t, x), by the core's laws.

        Raises `SimulationError` on a non-finite input, a non-finite ground
        force of a user terrain or a singular linear system.
        """
        p, c = self.params, self.controls  # read-only (set in __init__), as the core is compiled for
        x = as_writable(x)  # the type the entry points are compiled for (atvsim.core.precompile)
        xe = np.empty(x.shape[0])
        u = np.empty(S.N_INPUT)
        z = np.zeros(S.N_UNKNOWN)
        dx = np.zeros(x.shape[0])
        C.eval_inputs(p, c, float(t), x, xe, u)
        if not np.all(np.isfinite(u)):
            bad = [n for n, i in _INPUT_LABELS if not math.isfinite(u[i])]
            raise SimulationError(f"non-finite input {', '.join(bad)} at t = {t:.6g} s (state {named_state(xe)})")
        if self.compiled:
            ok = C.eval_rhs(p, c, float(t), x, xe, u, z, dx)
        else:
            basis = self.user_basis(xe, t)
            ok = C.eval_rhs_from_basis(p, c, float(t), x, basis, xe, u, z, dx)
        if not ok:
            raise SimulationError(f"singular dynamics matrix at t = {t:.6g} s (state {named_state(xe)})")
        return xe, u, z, dx

    def rhs(self, t: float, x: np.ndarray) -> np.ndarray:
        """dx/dt at (t, x) (the solve_ivp right-hand side); raises `SimulationError` if not finite."""
        xe, _, _, dx = self.solve(t, x)
        if not np.all(np.isfinite(dx)):
            names = self.core_state_names
            bad = [names[i] for i in range(dx.shape[0]) if not math.isfinite(dx[i])]
            raise SimulationError(f"non-finite derivative of {', '.join(bad)} at t = {t:.6g} s "
                                  f"(state {named_state(xe)})")
        return dx

    def event_values(self, t: float, x: np.ndarray) -> np.ndarray:
        """Every core event's value at (t, x) (NaN for events that are off); see `atvsim.model.events`."""
        xe, u, z, _ = self.solve(t, x)
        out = np.full(C.N_EVENTS, np.nan)
        ce.event_values(self.params, self.controls, float(t), xe, u, z, out)
        if not self.compiled and ce.event_active(self.controls, C.EVENT_LIFT_OFF):
            table = self.output_table(np.array([float(t)]), np.asarray(x, dtype=float).reshape(1, -1))
            margin = table["outputs"][0, co.OUTPUT_NAMES.index("load_margin")]
            out[C.EVENT_LIFT_OFF] = margin - self.controls[C.EV_LIFT_THRESHOLD]
        return out

    def evaluate(self, t: float, x: np.ndarray) -> StateSolution:
        """Everything the dynamics determines at (t, x)."""
        xe, u, z, dx = self.solve(t, x)
        dda = u[S.DDALPHA] if self.mode == S.MODE_PRESCRIBED else z[S.DDALPHA_OR_M]
        table = self.output_table(np.array([float(t)]), np.asarray(x, dtype=float).reshape(1, -1))
        o = table["outputs"][0]
        idx = {n: i for i, n in enumerate(co.OUTPUT_NAMES)}
        return StateSolution(
            state=xe, inputs=u, dv1x=float(z[S.DV1X]), dv1y=float(z[S.DV1Y]), dw1=float(z[S.DW1]),
            ddalpha=float(dda), steer_moment=float(table["inputs"][0, 4]),
            joint_force=(float(z[S.JOINT_FX]), float(z[S.JOINT_FY])),
            Mx=(float(o[idx["Mx1"]]), float(o[idx["Mx2"]])), My=(float(o[idx["My1"]]), float(o[idx["My2"]])),
            load_margin=float(o[idx["load_margin"]]), derivative=dx)

    def output_table(self, t: np.ndarray, Y: np.ndarray) -> dict[str, np.ndarray]:
        """Inputs, unknowns and derived outputs at many states in one compiled pass.

        Parameters
        ----------
        t : ndarray (nt,)
            Times, s.
        Y : ndarray (nt, n_state)
            Core states.

        Returns
        -------
        dict
            ``states`` (nt, n_state) effective core states, ``inputs`` (nt, 5) thrusts and M,
            ``unknowns`` (nt, 6), ``outputs`` (nt, len(OUTPUT_NAMES)), ``ok`` (nt,) and,
            for a built-in terrain, ``forces`` (nt, 2, 2, 3) and ``loads`` (nt, 2, 2, k)
            (``atvsim.core.dynamics.contact_series``).
        """
        nt = t.size
        t, Y = as_writable(t), as_writable(Y)  # the types the entry points are compiled for
        XE = np.empty((nt, Y.shape[1]))
        U = np.empty((nt, co.N_PLANT_INPUT))
        Z = np.empty((nt, S.N_UNKNOWN))
        O = np.empty((nt, co.N_OUTPUT + len(self.extra_outputs)))
        OK = np.empty(nt, dtype=np.bool_)
        p, c = self.params, self.controls
        if self.compiled:
            co.output_table(p, c, t, Y, False, np.zeros((1, 18)), XE, U, Z, O, OK)
        else:
            basis = np.empty((nt, 18))
            xe = np.empty(Y.shape[1])
            u = np.empty(S.N_INPUT)
            for i in range(nt):
                C.eval_inputs(p, c, float(t[i]), Y[i], xe, u)
                basis[i] = self.user_basis(xe, float(t[i]))
            co.output_table(p, c, t, Y, True, basis, XE, U, Z, O, OK)
            if type(self.terrain).load_margin is not Terrain.load_margin:
                im = co.OUTPUT_NAMES.index("load_margin")
                for i in range(nt):
                    O[i, im] = self._user_margin_rows(O[i])
        out = {"states": XE, "inputs": U, "unknowns": Z, "outputs": O, "ok": OK}
        if self.compiled:
            veh = self.vehicle
            firm = wheel_loads(self.params)
            nmax = max(veh.front.road_wheels, veh.rear.road_wheels) if firm else 2
            forces = np.zeros((nt, 2, 2, 3))
            loads = np.zeros((nt, 2, 2, nmax))
            dda = O[:, co.OUTPUT_NAMES.index("alpha_acc")].copy()
            if self.params[P.TERRAIN_KIND] == P.TERRAIN_SOIL:
                io = co.N_OUTPUT + self.extra_outputs.index("belt_speed_1L")
                contact_series_soil(p, XE, Z, dda, np.ascontiguousarray(O[:, io:io + S.N_TRACKS]), forces, loads)
            else:
                contact_series(p, XE, Z, dda, forces, loads)
            out["forces"], out["loads"] = forces, loads
        return out

    # ------------------------------------------------------------------ user terrain models
    def user_basis(self, xe: np.ndarray, t: float = 0.0) -> np.ndarray:
        """Ground-force basis (``BASIS_FIRM`` numbers) of a user terrain's Python ``unit_forces`` at state ``xe``."""
        veh, ter = self.vehicle, self.terrain
        v1 = (xe[S.V1X], xe[S.V1Y], xe[S.W1])
        v2 = rear_velocity(xe[S.V1X], xe[S.V1Y], xe[S.W1], xe[S.ALPHA], xe[S.DALPHA], veh.L1H, veh.L2H)
        basis = np.empty(G.BASIS_FIRM)
        for unit, (vx, vy, w) in enumerate((v1, v2)):
            ct = unit_contact(veh, unit, float(normal_gravity(self.params)))
            a = np.array(ter.unit_forces(ct, vx, vy, w, 0.0, 0.0), dtype=float)
            b = np.array(ter.unit_forces(ct, vx, vy, w, 1.0, 0.0), dtype=float)
            d = np.array(ter.unit_forces(ct, vx, vy, w, 0.0, 1.0), dtype=float)
            o = G.BASIS_REAR if unit else G.BASIS_FRONT
            basis[o + G.AF_FX : o + G.AF_FX_MX] = a  # (Fx, Fy, Mz) at Mx = My = 0
            basis[o + G.AF_FX_MX : o + G.AF_FX_MY] = b - a  # d/dMx
            basis[o + G.AF_FX_MY : o + G.N_AFFINE] = d - a  # d/dMy
        if not np.all(np.isfinite(basis)):
            unit_name = "front" if not np.all(np.isfinite(basis[G.BASIS_FRONT:G.BASIS_REAR])) else "rear"
            raise SimulationError(f"terrain {type(ter).__name__} returned a non-finite ground force on the "
                                  f"{unit_name} unit at t = {t:.6g} s (state {named_state(xe)})")
        return basis

    def _user_margin_rows(self, o: np.ndarray) -> float:
        idx = {n: i for i, n in enumerate(co.OUTPUT_NAMES)}
        gn = float(normal_gravity(self.params))
        return min(self.terrain.load_margin(unit_contact(self.vehicle, 0, gn), o[idx["Mx1"]], o[idx["My1"]]),
                   self.terrain.load_margin(unit_contact(self.vehicle, 1, gn), o[idx["Mx2"]], o[idx["My2"]]))


_INPUT_LABELS = (("thrust front-left", S.T1L), ("thrust front-right", S.T1R), ("thrust rear-left", S.T2L),
                 ("thrust rear-right", S.T2R), ("steer moment", S.STEER_MOMENT), ("alpha acceleration", S.DDALPHA))


def wheel_loads(p: np.ndarray) -> bool:
    """Whether the contact loads of the output table are road-wheel loads (firm ground, soil under road wheels)."""
    kind = p[P.TERRAIN_KIND]
    return bool(kind == P.TERRAIN_FIRM or (kind == P.TERRAIN_SOIL and p[P.SOIL_PRESSURE] == 2))


def named_state(x: np.ndarray) -> str:
    """``x1=..., y1=..., ...``: a state for messages."""
    return ", ".join(f"{n}={x[i]:.4g}" for i, n in enumerate(S.STATE_NAMES))
