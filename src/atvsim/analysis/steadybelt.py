"""Steady turns driven through the belts (on a soil): the belt-speed rule, slips, sprocket torques and powers.

On a `SoilGround` the thrust of each track is the soil's shear for its belt's
slip, so a steady turn is set by the belt speeds. For a front-unit forward
speed ``v`` and an articulation angle ``alpha`` the unknowns are the side-slip
velocity v1y, the yaw rate w and the belt speeds, tied by a `BeltRule`:

- ``equal``: the four belts at one speed (a rigid drive line, locked differentials);
- ``ratio=a:b:c:d``: the belts (front-left, front-right, rear-left, rear-right) in a
  given ratio;
- ``kinematic``: the ratio of the track lines' speeds in the no-slip turn at that
  angle (the belt speeds of the seed paper's Fig. 6);
- ``equal-torque``: the four sprocket torques equal, the belt speeds free (open
  differentials).

The equations are the dynamics' own (the same core, prescribed alpha: the steer
moment and the joint force come out of its linear solve) with zero accelerations,
solved by Newton's method; where that fails, a time simulation under a speed hold
acting through the belts relaxes to the turn and Newton polishes it. Where no steady
state exists the result says why: ``"lift-off"``, ``"traction limit"`` (the solve
fails with a driving track's slip running towards 1: the soil cannot carry the
thrust), ``"diverged"``. A braking track's slip may pass -1 (its belt runs
backwards, as the inner belts of a tight skid-steered turn do).

`skid_turn` turns the vehicle with the joint locked straight by a left/right
belt-speed difference (the left belts at one speed, the right belts at another).
The public entry points are in `atvsim.analysis.steady`; the turns with the thrusts
as inputs (firm and soft ground) in `atvsim.analysis.steadythrust`.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from .. import _validate as v
from ..core import dynamics as cd
from ..core import outputs as co
from ..core import state as S
from ..core.kinematics import no_slip_yaw_rate, rear_velocity, steady_radii
from ..errors import ConfigError
from ..model.drives import SpeedHold, TrackSpeedDrive
from ..model.steering import PrescribedSteer
from ..model.events import LiftOff
from ..model.terrain import SoilGround, sinkage_notes
from ..model.vehicle import Vehicle
from ..model.assembly import STANDARD_GRAVITY, Model
from ..sim.simulation import simulate
from .steadystate import RELAX_TIME, Residual, SteadyState, assemble, newton, turn_state

__all__ = ["BeltRule", "BELT_RULES", "parse_belt_rule", "belt_rule", "SOIL_STEADY_COLUMNS", "SoilProblem",
           "belt_turn", "skid_turn", "soil_fields", "paper_order", "kinematic_radii"]

#: Rule kinds of `BeltRule`.
BELT_RULES = ("ratio", "kinematic", "equal-torque")
#: A failed solve whose last iterate has a driving track's slip above this is reported as beyond the soil's
#: traction: the Janosi-Hanamoto thrust rises monotonically to (A c + W tan(phi)) (1 - K / L) as the slip
#: tends to 1, so a thrust above that has no steady state and Newton's iterates run the slip towards 1.
TRACTION_LIMIT_SLIP = 0.8
#: Extra columns of a steady sweep on soil (paper naming: 11 front inside, 12 front outside,
#: 21 rear inside, 22 rear outside; inside = left for alpha >= 0).
SOIL_STEADY_COLUMNS = tuple(
    f"{q}_{k}{unit}" for q, unit in (("belt_speed", "_m_s"), ("slip", ""), ("sprocket_torque", "_Nm"),
                                     ("sprocket_power", "_W"), ("sinkage", "_m"))
    for k in ("11", "12", "21", "22")
) + ("max_abs_slip", "max_abs_sprocket_torque_Nm", "sliding_power_W", "compaction_power_W")


@dataclass(frozen=True)
class BeltRule:
    """How the four belt speeds of a steady turn on soil are tied.

    Parameters
    ----------
    kind : str
        ``"ratio"`` (belt speeds proportional to ``ratios``), ``"kinematic"`` (in the ratio of
        the no-slip turn's track-line speeds) or ``"equal-torque"`` (equal sprocket torques).
    ratios : tuple of 4 floats
        Front-left, front-right, rear-left, rear-right factors for ``"ratio"``, each in (0, 10]
        (default all 1: equal belt speeds).
    """

    kind: str = "ratio"
    ratios: tuple[float, float, float, float] = (1.0, 1.0, 1.0, 1.0)

    def __post_init__(self) -> None:
        if self.kind not in BELT_RULES:
            raise ConfigError(f"rule kind = {self.kind!r}: expected one of {', '.join(BELT_RULES)}")
        r = self.ratios
        if not (isinstance(r, tuple | list) and len(r) == 4):
            raise ConfigError(f"rule ratios = {r!r}: expected four numbers (front-left, front-right, rear-left, "
                              "rear-right)")
        object.__setattr__(self, "ratios", tuple(v.real(f"rule ratio {k + 1}", x, gt=0, le=10)
                                                 for k, x in enumerate(r)))

    def factors(self, vehicle: Vehicle, alpha: float) -> tuple[float, float, float, float]:
        """The four belt-speed factors at ``alpha`` (for ``"equal-torque"``: a starting guess)."""
        if self.kind == "ratio":
            return self.ratios  # type: ignore[return-value]
        w = float(no_slip_yaw_rate(1.0, alpha, 0.0, vehicle.L1H, vehicle.L2H))
        v2x, _, w2 = rear_velocity(1.0, 0.0, w, alpha, 0.0, vehicle.L1H, vehicle.L2H)
        hb = 0.5 * vehicle.B
        return (1.0 - w * hb, 1.0 + w * hb, float(v2x) - float(w2) * hb, float(v2x) + float(w2) * hb)

    def label(self) -> str:
        """The rule as text (`parse_belt_rule` reads it back)."""
        if self.kind != "ratio":
            return self.kind
        if self.ratios == (1.0, 1.0, 1.0, 1.0):
            return "equal"
        return "ratio=" + ":".join(f"{x:g}" for x in self.ratios)


def parse_belt_rule(text: str) -> BeltRule:
    """A `BeltRule` from ``equal``, ``kinematic``, ``equal-torque`` or ``ratio=FL:FR:RL:RR``."""
    s = text.strip() if isinstance(text, str) else ""
    if s == "equal":
        return BeltRule()
    if s in ("kinematic", "equal-torque"):
        return BeltRule(kind=s)
    if s.startswith("ratio="):
        parts = s[len("ratio="):].split(":")
        try:
            vals = [float(x) for x in parts]
        except ValueError:
            vals = []
        if len(vals) == 4:
            try:
                return BeltRule(ratios=(vals[0], vals[1], vals[2], vals[3]))
            except ConfigError as exc:
                raise ConfigError(f"track-speed rule = {text!r}: {exc}") from None
    raise ConfigError(f"track-speed rule = {text!r}: expected equal, kinematic, equal-torque or "
                      "ratio=FL:FR:RL:RR (four positive numbers)")


class SoilProblem:
    """The core equations of one vehicle on one soil, evaluated at given belt speeds (prescribed alpha)."""

    def __init__(self, vehicle: Vehicle, terrain: SoilGround, gravity: float = STANDARD_GRAVITY,
                 formulation: str = "consistent") -> None:
        if not isinstance(terrain, SoilGround):
            raise ConfigError(f"terrain = {terrain!r}: expected a SoilGround")
        self.vehicle, self.terrain, self.gravity, self.formulation = vehicle, terrain, gravity, formulation
        self.model = Model(vehicle, terrain, TrackSpeedDrive(), PrescribedSteer(), events=(), gravity=gravity,
                           formulation=formulation)
        self.p = self.model.params

    def solve(self, x: np.ndarray, vt: Sequence[float]) -> tuple[np.ndarray, np.ndarray]:
        """(unknowns z, inputs u) at state ``x`` with the belt speeds ``vt`` (m/s)."""
        u = np.zeros(S.N_INPUT)
        u[S.VT1L:S.VT1L + S.N_TRACKS] = vt
        z = np.zeros(S.N_UNKNOWN)
        if not cd.solve_unknowns(self.p, x, u, S.MODE_PRESCRIBED, z):
            raise FloatingPointError("singular dynamics matrix")
        return z, u

    def thrusts(self, x: np.ndarray, u: np.ndarray, z: np.ndarray) -> np.ndarray:
        """Shear thrust of the four tracks at a solved point, N."""
        out = np.empty(4)
        cd.soil_track_thrusts(self.p, x, u, S.MODE_PRESCRIBED, z, out)
        return out

    def outputs(self, x: np.ndarray, vt: Sequence[float]) -> dict[str, float]:
        """The soil outputs (`atvsim.core.controls.SOIL_OUTPUT_NAMES`) and the load margin at a state."""
        drive = TrackSpeedDrive(front_left=float(vt[0]), front_right=float(vt[1]), rear_left=float(vt[2]),
                                rear_right=float(vt[3]))
        model = self.model.replace(drive=drive, steer=PrescribedSteer(alpha=float(x[S.ALPHA])))
        tab = model.output_table(np.zeros(1), np.asarray(x, dtype=float).reshape(1, -1))
        names = (*co.OUTPUT_NAMES, *model.extra_outputs)
        out = {n: float(tab["outputs"][0, i]) for i, n in enumerate(names)}
        out["steer_moment"] = float(tab["inputs"][0, S.STEER_MOMENT])
        return out


def paper_order(vals: Sequence[float], alpha: float) -> tuple[float, float, float, float]:
    """(front-left, front-right, rear-left, rear-right) to the paper's (11 front inside, 12, 21, 22)."""
    a, b, c, d = (float(x) for x in vals)
    return (a, b, c, d) if alpha >= 0 else (b, a, d, c)


def soil_fields(prob: SoilProblem, x: np.ndarray, vt: Sequence[float]) -> dict[str, Any]:
    """The soil quantities of a `atvsim.analysis.steadystate.SteadyState` at a solved state."""
    out = prob.outputs(x, vt)
    tags = ("1L", "1R", "2L", "2R")
    notes: list[str] = []
    for k, role in enumerate(("front", "rear")):
        u = getattr(prob.vehicle, role)
        z = max(out[f"sinkage_{tags[2 * k]}"], out[f"sinkage_{tags[2 * k + 1]}"])
        notes += sinkage_notes(prob.terrain.soil, role, float(u.track_width), z, u.grouser_height)
    return dict(
        note="; ".join(notes),
        belt_speeds=tuple(float(x) for x in vt),
        slips=tuple(out[f"slip_{t}"] for t in tags),
        sprocket_torques=tuple(out[f"sprocket_torque_{t}"] for t in tags),
        sprocket_powers=tuple(out[f"sprocket_power_{t}"] for t in tags),
        sinkages=tuple(out[f"sinkage_{t}"] for t in tags),
        sliding_power=out["sliding_power"], compaction_power=out["compaction_power"],
        thrusts=tuple(out[f"thrust_{t}"] for t in tags), power=out["sprocket_power"],
        load_margin=out["load_margin"], steer_moment=out["steer_moment"],
    )


def relax(vehicle: Vehicle, terrain: SoilGround, alpha: float, speed: float, rule: BeltRule, gravity: float,
          formulation: str, t_end: float) -> tuple[np.ndarray | None, bool]:
    """Pseudo-transient continuation: a speed hold through the belts at constant alpha.

    Returns the final (v1y, w, belt speeds...) or None if the run did not complete, and whether it lifted off.
    """
    if rule.kind == "equal-torque":
        drive = SpeedHold(speed=speed, actuator="torque")
    else:
        drive = SpeedHold(speed=speed, actuator="belt-speed", belt_ratios=rule.factors(vehicle, alpha))
    x0 = {"alpha": alpha, "v1x": speed, "w1": float(no_slip_yaw_rate(speed, alpha, 0.0, vehicle.L1H, vehicle.L2H))}
    model = Model(vehicle, terrain, drive, PrescribedSteer(alpha=alpha), events=(LiftOff(),), gravity=gravity,
                  formulation=formulation)
    res = simulate(model, t_end, x0=x0, dt=t_end / 4, method="ros4", rtol=1e-8, atol=1e-10,
                   raise_on_failure=False)
    lifted = any(e.name == "lift-off" for e in res.events)
    if res.status != "completed":
        return None, lifted
    vt = [float(res[f"belt_speed_{t}"][-1]) for t in ("1L", "1R", "2L", "2R")]
    return np.array([res["v1y"][-1], res["w1"][-1], *vt]), lifted


def with_soil(st: SteadyState, fields: dict[str, Any], reason: str, converged: bool) -> SteadyState:
    """A steady state with its soil quantities filled in (``fields`` from `soil_fields`)."""
    f = dict(fields)
    lm = f.pop("load_margin")
    pw = f["power"]
    v1 = math.hypot(st.speed, st.v1y)
    return replace(st, converged=converged, reason=reason, min_load_margin=lm,
                   energy_per_m=pw / v1 if v1 > 0 else math.inf, **f)


def kinematic_radii(vehicle: Vehicle, alpha: float) -> tuple[float, float]:
    """No-slip radii (R1, R2) at ``alpha``, m."""
    a, b = steady_radii(alpha, vehicle.L1H, vehicle.L2H)
    return float(a), float(b)


def belt_rule(rule: Any) -> BeltRule:
    """``rule`` as a `BeltRule`: None (equal belt speeds), a `BeltRule`, or its text (`parse_belt_rule`)."""
    if rule is None:
        return BeltRule()
    if isinstance(rule, BeltRule):
        return rule
    if isinstance(rule, str):
        return parse_belt_rule(rule)
    raise ConfigError(f"rule = {rule!r}: on SoilGround the rule is a belt-speed rule (equal, kinematic, "
                      "equal-torque or ratio=FL:FR:RL:RR)")


def finish(prob: SoilProblem, alpha: float, speed: float, v1y: float, w: float, vt: Sequence[float],
           ok: bool, it: int, res: float) -> SteadyState:
    """The `SteadyState` at a solved (or last) iterate, with its soil quantities and its reason."""
    x = turn_state(alpha, speed, v1y, w)
    z, u = prob.solve(x, vt)
    fields = soil_fields(prob, x, vt)
    st = assemble(prob.vehicle, alpha, speed, v1y, w, fields["thrusts"], fields["steer_moment"],
                  (float(z[S.JOINT_FX]), float(z[S.JOINT_FY])), fields["load_margin"], ok, it, res, None)
    slip = max(fields["slips"])  # a driving track's slip tends to 1 as its thrust saturates
    if not ok:
        reason = "traction limit" if slip > TRACTION_LIMIT_SLIP else "diverged"
    elif fields["load_margin"] < 0:
        reason = "lift-off"
    else:
        reason = ""
    return with_soil(st, fields, reason, reason == "")


def belt_turn(vehicle: Vehicle, terrain: SoilGround, alpha: float, speed: float, rule: BeltRule,
              guess: SteadyState | None, gravity: float, tol: float, max_iter: int,
              formulation: str) -> SteadyState:
    """The steady turn on soil continued from ``guess`` (or the no-slip turn), relaxed where Newton fails."""
    prob = SoilProblem(vehicle, terrain, gravity, formulation)
    mg = (vehicle.m1 + vehicle.m2) * gravity
    L1 = vehicle.L1
    w_kin = float(no_slip_yaw_rate(speed, alpha, 0.0, vehicle.L1H, vehicle.L2H))
    torque = rule.kind == "equal-torque"
    radii = np.array([vehicle.rs1, vehicle.rs1, vehicle.rs2, vehicle.rs2], dtype=float)
    kin = BeltRule(kind="kinematic").factors(vehicle, alpha)
    fac = np.array(rule.factors(vehicle, alpha))

    def belts(y: np.ndarray) -> np.ndarray:
        return y[2:6] if torque else y[2] * fac

    def F(y: np.ndarray) -> np.ndarray:
        x = turn_state(alpha, speed, y[0], y[1])
        z, u = prob.solve(x, belts(y))
        r = [z[S.DV1X], z[S.DV1Y], z[S.DW1] * L1]
        if torque:
            T = prob.thrusts(x, u, z) * radii
            r += [(T[k] - T[0]) / (mg * radii[0]) for k in (1, 2, 3)]
        return np.array(r)

    seeds = []
    if guess is not None and guess.belt_speeds is not None and guess.speed > 0:
        w_prev = float(no_slip_yaw_rate(guess.speed, guess.alpha, 0.0, vehicle.L1H, vehicle.L2H))
        k = w_kin / w_prev if w_prev != 0 else 1.0
        vt_prev = np.array(guess.belt_speeds) * speed / guess.speed
        tail = vt_prev if torque else [float(np.mean(vt_prev / np.array(rule.factors(vehicle, guess.alpha))))]
        seeds.append(np.array([guess.v1y * k, guess.yaw_rate * k if w_prev != 0 else w_kin, *tail]))
    seeds.append(np.array([0.0, w_kin, *(speed * 1.02 * np.array(kin) if torque else [speed * 1.02])]))
    scale = np.ones(6 if torque else 3)
    fallback: SteadyState | None = None
    for y0 in seeds:
        st = attempt(prob, F, belts, alpha, speed, y0, scale, tol, max_iter)
        if st.converged:
            return st
        fallback = st if fallback is None or fallback.reason == "diverged" else fallback
    y0r, lifted = relax(vehicle, terrain, alpha, speed, rule, gravity, formulation, RELAX_TIME)
    if y0r is None:
        assert fallback is not None
        return replace(fallback, reason="lift-off") if lifted and fallback.reason == "diverged" else fallback
    y0 = y0r if torque else np.array([y0r[0], y0r[1], float(np.mean(y0r[2:6] / fac))])
    st = attempt(prob, F, belts, alpha, speed, y0, scale, tol, max_iter)
    return st if st.converged or fallback is None or st.reason != "diverged" else fallback


def attempt(prob: SoilProblem, F: Residual, belts: Any, alpha: float, speed: float, y0: np.ndarray,
            scale: np.ndarray, tol: float, max_iter: int) -> SteadyState:
    """Newton's method from ``y0`` (v1y, w, then the belt unknowns ``belts`` maps to four belt speeds)."""
    y, ok, it, res = newton(F, y0, scale, tol, max_iter)
    return finish(prob, alpha, speed, y[0], y[1], belts(y), ok, it, res)


def skid_turn(vehicle: Vehicle, terrain: SoilGround, radius: float, speed: float, guess: Any, gravity: float,
              tol: float, max_iter: int) -> SteadyState:
    """Skid steering on soil: unknowns (v1y, w, left belt speed, right belt speed)."""
    prob = SoilProblem(vehicle, terrain, gravity)
    L1, hb = vehicle.L1, 0.5 * vehicle.B

    def belts(y: np.ndarray) -> tuple[float, float, float, float]:
        return (y[2], y[3], y[2], y[3])

    def F(y: np.ndarray) -> np.ndarray:
        z, _ = prob.solve(turn_state(0.0, speed, y[0], y[1]), belts(y))
        return np.array([z[S.DV1X], z[S.DV1Y], z[S.DW1] * L1, (math.hypot(speed, y[0]) - radius * y[1]) / radius])

    w0 = speed / radius
    y0 = np.array(guess if guess is not None else (0.0, w0, (speed - w0 * hb) * 1.02, (speed + w0 * hb) * 1.02))
    return attempt(prob, F, belts, 0.0, speed, y0, np.ones(4), tol, max_iter)
