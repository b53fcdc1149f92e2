"""Scenario files: one TOML file describing a complete dynamic run.

Layout (every key is checked; unknown keys are rejected with their name)::

    vehicle = "paper-fig5"          # preset, a vehicle TOML path, or a table
    terrain = "firm"                # preset, a terrain TOML path, or a table
    t_end = 50.0                    # s
    dt = 0.05                       # output interval, s
    method = "ros4"                 # a method of atvsim.sim.options.METHODS (default "ros4"; "LSODA", ...)
    rtol = 1e-6                     # also atol, step, first_step, max_step, max_steps: SolverOptions
    formulation = "consistent"      # or "paper": the paper's (26)-(33) as printed

    [drive]                         # kind: a name of atvsim.model.registry.DRIVES ("thrust", "power", ...)
    kind = "speed-hold"             # on a soil terrain (kind = "soil"): actuator = "belt-speed" or "torque",
    speed = 1.0                     # or kind = "track-speed" (belt speeds, m/s) / "torque" (N m)

    [steer]                         # mode: a name of atvsim.model.registry.STEERS ("moment", "servo", ...)
    mode = "prescribed"
    alpha = { kind = "ramp", start = 0.2618, stop = 0.7854, duration = 10.0 }

    [slope]                         # optional terrain plane: grade, cross (rad) felt at heading (rad),
    grade = 0.1                     # or angle and fall_heading (rad); default level
    cross = 0.0

    [initial]                       # optional named initial states
    v1x = 1.0

    [events]                        # optional; keys: the names of atvsim.model.registry.EVENTS
    lift_off = true
    articulation_limit = 1.2        # rad, or false
    stall = false                   # speed in m/s, or false

    [output]                        # optional; the command line's --out/--plot win
    csv = "run.csv"                 # .csv, .parquet or .pq
    plot = "run.png"                # .png

A vehicle or terrain table may name a ``preset`` and override some fields
(``[vehicle] preset = "paper-fig5"``, ``L2H = 0.7``). A reference to a vehicle,
terrain, soil or steering (``vehicle``, ``terrain``, ``preset``, ``soil``,
``cylinders``) is a file when it contains a path separator or ends in ``.toml``
(`atvsim.io.is_path`), else a shipped name; relative input paths (those files,
profile CSV files) are relative to the scenario file's folder, never to the
working folder. Output paths are relative to the scenario file's folder and stay
inside it: an absolute path, ``..``, a leading ``~`` (not expanded in files)
or a link that leads out of the folder is refused, and so is a wrong
extension. `Scenario.output_paths` places them; given an explicit output
file, only what is asked is written (the file's plot needs an explicit plot too).
"""

from __future__ import annotations

import dataclasses
import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from .. import _validate as v
from ..core import state as S
from ..errors import ConfigError, FileKindError, SimulationError
from ..io import file_reference, read_toml
from ..model.registry import EVENTS, DriveMode, SteerMode, drive_from_dict, steer_from_dict
from ..model.events import Event, LiftOff
from ..model.slope import Slope
from ..model.terrain import Terrain, load_terrain, terrain_from_dict
from ..model.vehicle import Vehicle, load_vehicle, vehicle_from_dict
from ..model.assembly import FORMULATIONS, Model
from .options import SolverOptions
from .results import TimeResponse
from .simulation import simulate

__all__ = ["Scenario", "load_scenario", "scenario_from_dict"]

#: Solver keys a scenario file may hold at its top level (fields of SolverOptions).
SOLVER_KEYS = {"dt", "method", "rtol", "atol", "step", "first_step", "max_step", "max_steps"}
#: Extensions of the outputs a scenario file may name.
OUTPUT_SUFFIXES = {"csv": (".csv", ".parquet", ".pq"), "plot": (".png",)}
_TOP = {"vehicle", "terrain", "t_end", "drive", "steer", "initial", "events", "output", "name", "description",
        "formulation", "slope"} | SOLVER_KEYS


@dataclass(frozen=True, kw_only=True)
class Scenario:
    """A complete dynamic run; `run` simulates it.

    Attributes
    ----------
    vehicle : Vehicle
    terrain : Terrain
    drive : DriveMode
        The drive (`ThrustDrive`, `SpeedHold`, `PowerDrive`, ...).
    steer : SteerMode
        The steering mode (`PrescribedSteer`, `SteerMoment`, `SteerServo`, ...).
    t_end : float
        End time, s.
    options : SolverOptions
        Method, tolerances, output interval.
    initial : dict of str to float
        Named initial states overriding the defaults.
    events : tuple of Event
    formulation : str
    slope : Slope or None
        The terrain plane (None: level ground).
    csv, plot : pathlib.Path or None
        Outputs named in the file, relative to ``folder`` (see `output_paths`).
    name, description : str
    folder : pathlib.Path
        The scenario file's folder (where its outputs go).
    """

    vehicle: Vehicle
    terrain: Terrain
    drive: DriveMode
    steer: SteerMode
    t_end: float
    options: SolverOptions = field(default_factory=SolverOptions)
    initial: dict[str, float] = field(default_factory=dict)
    events: tuple[Event, ...] = (LiftOff(),)
    formulation: str = "consistent"
    slope: Slope | None = None
    csv: Path | None = None
    plot: Path | None = None
    name: str = ""
    description: str = ""
    folder: Path = Path(".")

    def output_paths(self, out: str | os.PathLike[str] | None = None,
                     plot: str | os.PathLike[str] | None = None) -> tuple[Path | None, Path | None]:
        """Where a run writes: ``(table, figure)``.

        Parameters
        ----------
        out, plot : path-like, optional
            Explicit destinations (they win). Without ``out`` the file's
            ``csv`` and ``plot`` are placed in `folder`. Given ``out``, only
            what is asked is written: the table, and a figure only if
            ``plot`` is given too (the file's ``plot`` is then not written).

        Raises
        ------
        ConfigError
            An output named in the file leads out of its folder through a link.
        """
        table = Path(out) if out is not None else (self._inside(self.folder, self.csv, "csv") if self.csv else None)
        if plot is not None:
            figure: Path | None = Path(plot)
        elif self.plot is None or out is not None:
            figure = None
        else:
            figure = self._inside(self.folder, self.plot, "plot")
        return table, figure

    def _inside(self, base: Path, rel: Path, key: str) -> Path:
        p = base / rel
        try:
            p.resolve().relative_to(base.resolve())
        except (ValueError, OSError, RuntimeError):
            raise ConfigError(f"output.{key} = {str(rel)!r}: leads out of the folder {str(base)!r} (through a link); "
                              "outputs named in a scenario stay inside its folder") from None
        return p

    def model(self, **changes: Any) -> Model:
        """The assembled `Model` (keyword arguments override its parts, e.g. ``formulation="paper"``)."""
        kw: dict[str, Any] = dict(events=self.events, formulation=self.formulation, slope=self.slope)
        kw.update(changes)
        return Model(kw.pop("vehicle", self.vehicle), kw.pop("terrain", self.terrain), kw.pop("drive", self.drive),
                     kw.pop("steer", self.steer), **kw)

    def run(self, *, formulation: str | None = None, **overrides: Any) -> TimeResponse:
        """Simulate; keyword arguments override `SolverOptions` fields or `atvsim.simulate` arguments."""
        model = self.model(**({"formulation": formulation} if formulation else {}))
        try:
            return simulate(model, self.t_end, x0=self.initial or None, options=self.options, **overrides)
        except SimulationError as exc:
            raise SimulationError(f"scenario {self.name or '(unnamed)'}: {exc}") from None


#: Keys whose text names a shipped preset or an input file (`atvsim.io.is_path`): a file is relative to the
#: scenario's folder. A ``file`` key (a profile or path CSV) always names a file.
REFERENCE_KEYS = {"vehicle", "terrain", "preset", "cylinders", "soil"}


def _resolve_files(obj: Any, base: Path) -> Any:
    """Make every input file named in ``obj`` (``file`` entries, and the `REFERENCE_KEYS` that are paths)
    relative to ``base``, the scenario's folder; shipped names stay as they are."""
    if isinstance(obj, dict):
        out: dict[str, Any] = {}
        for k, val in obj.items():
            if k == "file" and isinstance(val, str) and val and not os.path.isabs(val):
                out[k] = str(base / val)
            elif k in REFERENCE_KEYS and isinstance(val, str):
                out[k] = file_reference(val, base)
            else:
                out[k] = _resolve_files(val, base)
        return out
    return obj


def _vehicle(data: Any, base: Path, where: str) -> Vehicle:
    if isinstance(data, str):
        return load_vehicle(data)
    if isinstance(data, dict) and "preset" in data:
        veh = load_vehicle(v.text(f"{where}.preset", data["preset"]))
        try:
            return veh.replace(**{k: val for k, val in data.items() if k != "preset"})
        except ConfigError as exc:
            raise ConfigError(f"{where}: {exc}") from None
    return vehicle_from_dict(data, where=where)


def _terrain(data: Any, base: Path, where: str) -> Terrain:
    if isinstance(data, str):
        return load_terrain(data)
    if isinstance(data, dict) and "preset" in data:
        ter = load_terrain(v.text(f"{where}.preset", data["preset"]))
        rest = {k: val for k, val in data.items() if k != "preset"}
        allowed = {f.name for f in dataclasses.fields(ter)}
        v.check_keys(where, rest, allowed)
        try:
            return dataclasses.replace(ter, **rest)
        except ConfigError as exc:
            raise ConfigError(f"{where}: {exc}") from None
    return terrain_from_dict(data, where=where)


def _events(data: Any, where: str) -> tuple[Event, ...]:
    """The watched events of an ``[events]`` table: each key a name of `atvsim.model.registry.EVENTS`, its value
    read by its class (`atvsim.model.events.Event.from_scenario`); an absent key keeps the class's default."""
    v.check_keys(where, data, set(EVENTS))
    out: list[Event] = []
    for key, cls in EVENTS.items():
        ev = cls.from_scenario(data.get(key, cls.watched_by_default), f"{where}.{key}")
        if ev is not None:
            out.append(ev)
    return tuple(out)


def slope_from_dict(data: Any, where: str = "[slope]") -> Slope:
    """A terrain plane from a table: ``grade``, ``cross`` (rad) felt at ``heading`` (rad), or ``angle`` and
    ``fall_heading`` (rad)."""
    v.check_keys(where, data, {"grade", "cross", "heading", "angle", "fall_heading"})
    if set(data) & {"angle", "fall_heading"} and set(data) & {"grade", "cross", "heading"}:
        raise ConfigError(f"{where}: give grade/cross/heading or angle/fall_heading, not both")
    try:
        if set(data) & {"angle", "fall_heading"}:
            return Slope(**data)
        return Slope.from_grade_cross(**data)
    except ConfigError as exc:
        raise ConfigError(f"{where}: {exc}") from None


def output_path(value: Any, key: str, where: str) -> Path:
    """Check an output path named in a file: relative, inside its folder, with an allowed extension."""
    text = v.text(f"{where}.{key}", value)
    allowed = OUTPUT_SUFFIXES[key]
    shown = v.show(text)
    inside = "give a path relative to the scenario file's folder"
    if not text.strip() or "\x00" in text:
        raise ConfigError(f"{where}.{key} = {shown}: expected a file name ({', '.join(allowed)})")
    if text.startswith("~"):
        raise ConfigError(f"{where}.{key} = {shown}: '~' is not expanded in files; {inside}")
    p = Path(text)
    if p.is_absolute() or p.drive or p.root:
        raise ConfigError(f"{where}.{key} = {shown}: absolute paths are not allowed in files; {inside}")
    if ".." in p.parts:
        raise ConfigError(f"{where}.{key} = {shown}: '..' leads out of the scenario's folder; {inside}")
    if p.suffix.lower() not in allowed:
        raise ConfigError(f"{where}.{key} = {shown}: expected a {' or '.join(allowed)} file")
    return p


def scenario_from_dict(data: dict[str, Any], *, base: str | os.PathLike[str] = ".", where: str = "scenario") -> Scenario:
    """Build a `Scenario` from a parsed TOML table (paths relative to ``base``)."""
    b = Path(base)
    if isinstance(data, dict) and "sweep" in data and "parameters" in data:
        raise FileKindError(f"{where}: a sweep file ([sweep], [parameters]), not a scenario (read it with load_sweep_spec)",
                            kind="sweep")
    v.check_keys(where, data, _TOP, {"vehicle", "terrain", "t_end", "drive", "steer"})
    data = _resolve_files(data, b)
    try:
        veh = _vehicle(data["vehicle"], b, f"{where}: [vehicle]")
        ter = _terrain(data["terrain"], b, f"{where}: [terrain]")
    except ConfigError as exc:
        msg = str(exc)
        raise ConfigError(msg if msg.startswith(where) else f"{where}: {msg}") from None
    drive = drive_from_dict(data["drive"], where=f"{where}: [drive]")
    steer = steer_from_dict(data["steer"], where=f"{where}: [steer]")
    t_end = v.real(f"{where}: t_end", data["t_end"], gt=0, le=1e7, unit="s")
    options = SolverOptions.from_dict({k: data[k] for k in SOLVER_KEYS if k in data}, where=where)
    try:
        options.output_times(t_end)  # dt within t_end, output size within bounds
    except ConfigError as exc:
        raise ConfigError(f"{where}: {exc}") from None
    formulation = data.get("formulation", "consistent")
    if not isinstance(formulation, str) or formulation not in FORMULATIONS:
        raise ConfigError(f"{where}: formulation = {formulation!r}: expected one of {', '.join(FORMULATIONS)}")
    initial = data.get("initial", {})
    names = set(S.STATE_NAMES)
    if isinstance(initial, dict) and set(initial) - names:  # states a drive or steering mode adds (belts, ...)
        try:
            names |= set(Model(veh, ter, drive, steer, events=()).core_state_names)
        except ConfigError as exc:
            raise ConfigError(f"{where}: {exc}") from None
    v.check_keys(f"{where}: [initial]", initial, names)
    init = {k: v.real(f"{where}: initial.{k}", val) for k, val in initial.items()}
    events = _events(data.get("events", {}), f"{where}: [events]")
    slope = slope_from_dict(data["slope"], f"{where}: [slope]") if "slope" in data else None
    out = data.get("output", {})
    v.check_keys(f"{where}: [output]", out, {"csv", "plot"})
    csv = output_path(out["csv"], "csv", f"{where}: output") if "csv" in out else None
    plot = output_path(out["plot"], "plot", f"{where}: output") if "plot" in out else None
    sc = Scenario(vehicle=veh, terrain=ter, drive=drive, steer=steer, t_end=t_end, options=options,
                  initial=init, events=events, csv=csv, plot=plot, formulation=formulation, slope=slope, folder=b,
                  name=v.text(f"{where}: name", data.get("name", "")),
                  description=v.text(f"{where}: description", data.get("description", "")))
    try:
        sc.model().initial_state(init or None)  # the parts fit together, the initial states are within bounds
    except ConfigError as exc:
        raise ConfigError(f"{where}: {exc}") from None
    return sc


def load_scenario(path: str | os.PathLike[str]) -> Scenario:
    """Read a scenario TOML file (see the module docstring for the layout).

    Every error names the file (and the key, the value and what is allowed).
    """
    p = Path(path)
    try:
        return scenario_from_dict(read_toml(p), base=p.parent, where=str(p))
    except ConfigError as exc:
        msg = str(exc)
        if str(p) in msg:
            raise
        raise ConfigError(f"{p}: {msg}") from None
