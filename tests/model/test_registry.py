"""The mode registry: a drive added as one class runs through every path that takes a drive.

A throw-away drive, `EqualPower`, is defined here the way docs/architecture.md
adds one: a class deriving from `DriveMode` with its scenario name, core kind,
inputs and rule. It reuses the power law of the core (a test cannot add
compiled code), without the split and limit fields of `PowerDrive`; so
everything it gives must equal `PowerDrive` with the equal split bit for bit
(a second formulation of the same model), and straight running must settle
at the closed-form speed ``v = P / (f_r (m1 + m2) g)``. Nothing else in the
package names it: if `Model`, the scenario reader, `simulate`, a batch, the
stepper, the FMU variables or the linearisation kept a list of drives of its
own, the class would be refused there.

A throw-away ground law (`IceGround`, firm ground with f_r = mu / 10) and a
throw-away event (`SlowDown`, the core's stall event read from a speed in km/h)
are registered the same way; the terrain and scenario readers find them by
name, their messages list them with the package's own names, and what they give
equals `FirmGround` and `Stall` with the same numbers bit for bit.
"""

from __future__ import annotations

import ast
import math
import re
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any, ClassVar

import numpy as np
import pytest

from atvsim import (ConfigError, FirmGround, Model, PowerDrive, PrescribedSteer, Ramp, SolverOptions, SteerServo,
                    Stepper, linearize, preset, simulate, simulate_batch)
from atvsim.core import controls as C
from atvsim.core import state as S
from atvsim.interop.fmu import fmu_variables
from atvsim.model.assembly import STANDARD_GRAVITY as G
from atvsim.model.profiles import Profile
from atvsim import _validate as v
from atvsim.core import params as P
from atvsim.model.events import Event, LiftOff, Stall
from atvsim.model.registry import DRIVES, EVENTS, TERRAINS, DriveMode, InputSpec, as_profile, drive_from_dict
from atvsim.model.terrain import Terrain, terrain_from_dict
from atvsim.sim.scenario import scenario_from_dict

ROOT = Path(__file__).resolve().parents[2]
VEH = preset("paper-fig5")
F_R = 0.06
KEY = "equal-power-test"


def _define() -> type:
    @dataclass(frozen=True, kw_only=True)
    class EqualPower(DriveMode, key=KEY):
        """Power ``power`` (W) at the tracks, shared equally: thrust P / max(v1x, min_speed)."""

        power: Profile | float = 0.0
        min_speed: float = 0.1
        core_kind: ClassVar[int] = C.DRIVE_POWER
        inputs: ClassVar[tuple[InputSpec, ...]] = (
            InputSpec("P", "W", "power at the tracks", "drive", "power", C.OFF_POWER, ge=0.0),)
        units: ClassVar[dict[str, str]] = {"power": "W", "min_speed": "m/s"}

        def __post_init__(self) -> None:
            object.__setattr__(self, "power", as_profile("drive.power", self.power))

        def hold(self, model: Any, x: Any, thrusts: tuple[float, ...], kind: str) -> dict[str, float]:
            return {"P": float(sum(thrusts)) * max(float(x[S.V1X]), self.min_speed)}

        def pack(self, pk: Any, ctx: Any) -> None:
            pk.set(C.DRIVE_KIND, self.core_kind)
            pk.set(C.MIN_SPEED, self.min_speed)
            pk.set(C.MAX_THRUST, math.inf)
            pk.set(C.FRONT_SHARE, 0.5)
            pk.set(C.DIFFERENTIAL, 0.0)
            pk.profile(C.OFF_POWER, self.power, "drive.power")

    return EqualPower


@pytest.fixture
def equal_power() -> Iterator[type]:
    cls = _define()
    try:
        yield cls
    finally:
        DRIVES.pop(KEY, None)


def _pair(cls: type, power: Any, steer: Any = None) -> tuple[Model, Model]:
    steer = steer if steer is not None else PrescribedSteer(alpha=0.0)
    ground = FirmGround(f_r=F_R)
    return (Model(VEH, ground, cls(power=power, min_speed=0.2), steer, events=()),
            Model(VEH, ground, PowerDrive(power=power, min_speed=0.2), steer, events=()))


def test_a_new_drive_is_registered_read_and_named_in_messages(equal_power):
    assert DRIVES[KEY] is equal_power
    assert drive_from_dict({"kind": KEY, "power": 40.0}, where="[drive]") == equal_power(power=40.0)
    with pytest.raises(ConfigError, match=f"'{KEY}'"):  # the allowed kinds come from the registry
        drive_from_dict({"kind": "no-such-drive"}, where="[drive]")
    with pytest.raises(ConfigError, match="EqualPower"):
        Model(VEH, FirmGround(), object(), PrescribedSteer(alpha=0.0))  # type: ignore[arg-type]
    with pytest.raises(ConfigError, match="key = 'power'"):  # a taken name is refused
        type("Again", (DriveMode,), {}, key="power")


def test_a_new_drive_runs_through_simulate_and_a_batch(equal_power):
    new, ref = _pair(equal_power, Ramp(start=20.0, stop=60.0, duration=5.0), SteerServo(alpha=0.3))
    assert np.array_equal(new.controls, ref.controls) and np.array_equal(new.breakpoints, ref.breakpoints)
    a, b = simulate(new, 8.0, method="ros4", dt=0.5), simulate(ref, 8.0, method="ros4", dt=0.5)
    assert a.output_labels == b.output_labels
    assert np.array_equal(a.states, b.states) and np.array_equal(a.outputs, b.outputs)
    vary = {"drive.min_speed": [0.2, 0.5], "drive.power.stop": [50.0, 70.0]}
    ba = simulate_batch(new, 8.0, vary=vary, trajectories=True, method="ros4", dt=0.5)
    bb = simulate_batch(ref, 8.0, vary=vary, trajectories=True, method="ros4", dt=0.5)
    assert np.array_equal(ba.states, bb.states) and np.array_equal(ba.outputs, bb.outputs)
    assert not np.array_equal(ba.states[0], ba.states[1])  # the varied field reached the runs


def test_a_new_drive_settles_at_the_closed_form_speed(equal_power):
    power = 50.0
    model = Model(VEH, FirmGround(f_r=F_R), equal_power(power=power), PrescribedSteer(alpha=0.0), events=())
    res = simulate(model, 60.0, method="ros4", rtol=1e-9, atol=1e-11)
    assert res["v1x"][-1] == pytest.approx(power / (F_R * (VEH.m1 + VEH.m2) * G), rel=1e-7)


def test_a_new_drive_steps_with_its_inputs_and_exports_them(equal_power):
    new, ref = _pair(equal_power, 40.0, SteerServo(alpha=0.2))
    sa, sb = Stepper(new, method="ros4"), Stepper(ref, method="ros4")
    assert sa.input_names == sb.input_names == ("P", "alpha_ref")
    for k, level in enumerate((40.0, 80.0, 60.0)):
        for s in (sa, sb):
            s.set_input("P", level)
            s.advance(1.0 + k)
    assert sa.t == sb.t == 3.0 and np.array_equal(sa.state, sb.state) and sa.outputs() == sb.outputs()
    opts = SolverOptions(method="ros4")
    x0 = new.initial_state()
    fa = {f.name: (f.causality, f.unit, f.start) for f in fmu_variables(new, x0, opts)}
    assert fa["P"] == ("input", "W", 40.0) and fa["drive.min_speed"] == ("parameter", "m/s", 0.2)


def test_a_new_drive_linearises_like_its_twin(equal_power):
    new, ref = _pair(equal_power, 40.0, SteerServo(alpha=0.0))
    la, lb = linearize(new, 1.5), linearize(ref, 1.5)
    assert la.input_labels == lb.input_labels == ["P", "alpha_ref"]
    for m in ("A", "B", "C", "D"):
        assert np.array_equal(np.asarray(getattr(la, m)), np.asarray(getattr(lb, m))), m


def test_a_removed_drive_is_refused(equal_power):
    DRIVES.pop(KEY)
    with pytest.raises(ConfigError, match="drive = "):
        Model(VEH, FirmGround(), equal_power(power=1.0), PrescribedSteer(alpha=0.0))


def _names_in_code(path: Path) -> set[str]:
    """The identifiers a module uses in code (names, attributes, imports), not in its docstrings or comments."""
    names: set[str] = set()
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.Name):
            names.add(node.id)
        elif isinstance(node, ast.Attribute):
            names.add(node.attr)
        elif isinstance(node, ast.ClassDef):
            names.add(node.name)
        elif isinstance(node, ast.alias):
            names.add(node.name.rsplit(".", 1)[-1])
    return names


def test_the_worked_example_drive_lives_in_two_files():
    """docs/architecture.md's worked example shows two files, and no other module names the drive in code."""
    pkg = ROOT / "src" / "atvsim"
    files = {str(p.relative_to(ROOT)) for p in pkg.rglob("*.py")
             if _names_in_code(p) & {"PowerDrive", "DRIVE_POWER"}}
    assert files == {"src/atvsim/core/controls.py", "src/atvsim/model/drives.py"}
    assert "PowerDrive" in _names_in_code(pkg / "model" / "drives.py")  # the scan sees the class itself
    text = (ROOT / "docs" / "architecture.md").read_text(encoding="utf-8")
    start = text.index("## Worked example: the power-limited drive")
    example = text[start:text.index("\n## ", start + 1)]
    shown = {m.split(":", 1)[0] for m in re.findall(r'--8<-- "([^"]+)"', example)}
    assert shown == files


# ---------------------------------------------------------------- a ground law and an event class
GROUND_KEY = "ice-test"
EVENT_KEY = "slow_down_test"


def _define_ground() -> type:
    @dataclass(frozen=True, kw_only=True)
    class IceGround(Terrain, key=GROUND_KEY):
        """Firm ground (the core's firm law) with one coefficient: lateral friction mu, resistance mu / 10."""

        mu: float = 0.1
        core_kind: ClassVar[int | None] = P.TERRAIN_FIRM

        @property
        def coefficients(self) -> tuple[float, float]:
            return self.mu, self.mu / 10

    return IceGround


def _define_event() -> type:
    @dataclass(frozen=True, kw_only=True)
    class SlowDown(Event, key=EVENT_KEY):
        """The core's stall condition, its speed given in km/h in a scenario."""

        speed: float = 0.01
        after: float = 0.5
        name: ClassVar[str] = "slow-down-test"
        core_id: ClassVar[int] = C.EVENT_STALL

        @classmethod
        def from_scenario(cls, value: Any, where: str) -> Event | None:
            return None if value is False else cls(speed=v.real(where, value, gt=0, unit="km/h") / 3.6)

        def parameters(self) -> tuple[float, ...]:
            return (self.speed, self.after)

    return SlowDown


@pytest.fixture
def ice_ground() -> Iterator[type]:
    cls = _define_ground()
    try:
        yield cls
    finally:
        TERRAINS.pop(GROUND_KEY, None)


@pytest.fixture
def slow_down() -> Iterator[type]:
    cls = _define_event()
    try:
        yield cls
    finally:
        EVENTS.pop(EVENT_KEY, None)


def _scenario(terrain: Any, events: dict[str, Any]) -> dict[str, Any]:
    """A coasting run: no thrust from 2 m/s, straight; the motion resistance slows it down."""
    return {"vehicle": "paper-fig5", "terrain": terrain, "t_end": 4.0, "dt": 0.5, "events": events,
            "drive": {"kind": "thrust"}, "steer": {"mode": "prescribed", "alpha": 0.0}, "initial": {"v1x": 2.0}}


def test_a_new_ground_law_is_registered_read_and_named_in_messages(ice_ground):
    assert TERRAINS[GROUND_KEY] is ice_ground and ice_ground.kind == GROUND_KEY
    ice = ice_ground(mu=0.2)
    assert terrain_from_dict({"kind": GROUND_KEY, "mu": 0.2}) == ice
    assert terrain_from_dict(ice.to_dict()) == ice  # the TOML layout writes the registered name
    sc = scenario_from_dict(_scenario({"kind": GROUND_KEY, "mu": 0.2}, {}))
    assert sc.terrain == ice
    with pytest.raises(ConfigError) as err:  # the allowed kinds come from the registry
        scenario_from_dict(_scenario({"kind": "no-such-ground"}, {}))
    listed = str(err.value).split("expected one of ", 1)[1].split(", ")
    assert {"firm", "soft", "soil", GROUND_KEY} <= set(listed)
    with pytest.raises(ConfigError, match=f"{GROUND_KEY}.*unknown key 'f_r'"):  # its reader: its own fields
        terrain_from_dict({"kind": GROUND_KEY, "f_r": 0.1}, where=GROUND_KEY)
    with pytest.raises(ConfigError) as err:
        Model(VEH, object(), PowerDrive(), PrescribedSteer(alpha=0.0))  # type: ignore[arg-type]
    assert all(name in str(err.value) for name in ("FirmGround", "SoftGround", "SoilGround", "IceGround"))
    with pytest.raises(ConfigError, match="key = 'firm'.*taken by FirmGround"):
        type("Again", (Terrain,), {}, key="firm")


def test_a_new_ground_law_runs_like_its_twin(ice_ground):
    twin = FirmGround(mu=0.2, f_r=0.2 / 10)
    a = scenario_from_dict(_scenario({"kind": GROUND_KEY, "mu": 0.2}, {}))
    b = scenario_from_dict(_scenario({"kind": "firm", "mu": 0.2, "f_r": 0.2 / 10}, {}))
    assert b.terrain == twin and np.array_equal(a.model().params, b.model().params)
    ra, rb = a.run(), b.run()
    assert np.array_equal(ra.states, rb.states) and np.array_equal(ra.outputs, rb.outputs)
    g = 0.2 / 10 * G  # coasting on the resistance alone: v1x = 2 - f_r g t, closed form
    assert ra["v1x"][-1] == pytest.approx(2.0 - g * 4.0, rel=1e-6)


def test_a_new_event_is_registered_read_and_named_in_messages(slow_down):
    assert EVENTS[EVENT_KEY] is slow_down
    sc = scenario_from_dict(_scenario("firm", {EVENT_KEY: 3.6, "lift_off": False}))
    assert sc.events == (slow_down(speed=1.0),)
    assert scenario_from_dict(_scenario("firm", {})).events == (LiftOff(),)  # absent: not watched
    with pytest.raises(ConfigError) as err:  # the allowed keys come from the registry
        scenario_from_dict(_scenario("firm", {"no_such_event": True}))
    assert all(k in str(err.value) for k in ("lift_off", "articulation_limit", "stall", EVENT_KEY))
    with pytest.raises(ConfigError, match=f"\\[events\\].{EVENT_KEY} = -1"):  # its reader checks its value
        scenario_from_dict(_scenario("firm", {EVENT_KEY: -1}))
    with pytest.raises(ConfigError, match="LiftOff, ArticulationLimit, Stall, SlowDown"):
        Model(VEH, FirmGround(), PowerDrive(), PrescribedSteer(alpha=0.0), events=(object(),))  # type: ignore
    with pytest.raises(ConfigError, match="SlowDown and Stall are the same core event"):
        Model(VEH, FirmGround(), PowerDrive(), PrescribedSteer(alpha=0.0), events=(Stall(), slow_down()))


def test_a_new_event_fires_like_its_twin(slow_down):
    a = scenario_from_dict(_scenario("firm", {EVENT_KEY: 3.6, "lift_off": False})).run()
    b = scenario_from_dict(_scenario("firm", {"stall": 1.0, "lift_off": False})).run()
    assert [e.name for e in a.events] == ["slow-down-test"] and [e.name for e in b.events] == ["stall"]
    assert a.events[0].time == b.events[0].time and np.array_equal(a.states, b.states)
    t_closed = 1.0 / (F_R * G)  # 2 m/s to 1 m/s at the deceleration f_r g of firm ground (f_r 0.06)
    assert a.events[0].time == pytest.approx(t_closed, rel=1e-6)


def test_a_removed_ground_law_or_event_is_refused(ice_ground, slow_down):
    ice, ev = ice_ground(), slow_down()
    TERRAINS.pop(GROUND_KEY)
    EVENTS.pop(EVENT_KEY)
    with pytest.raises(ConfigError, match=f"kind = '{GROUND_KEY}'"):
        terrain_from_dict({"kind": GROUND_KEY})
    with pytest.raises(ConfigError, match="is not an atvsim event"):
        Model(VEH, ice, PowerDrive(), PrescribedSteer(alpha=0.0), events=(ev,))
