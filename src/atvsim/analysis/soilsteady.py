"""Steady turning on soil: the belt speeds by a rule, slips, sprocket torques and powers.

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

`soil_skid_turn` turns the vehicle with the joint locked straight by a left/right
belt-speed difference (the left belts at one speed, the right belts at another).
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

__all__ = ["BeltRule", "BELT_RULES", "parse_belt_rule", "SOIL_STEADY_COLUMNS"]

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
        out["steer_moment"] = float(tab["inputs"][0, 4])
        return out


def state(alpha: float, speed: float, v1y: float, w: float) -> np.ndarray:
    """The core state of a steady turn at the origin."""
    x = np.zeros(S.N_STATE)
    x[S.ALPHA], x[S.V1X], x[S.V1Y], x[S.W1] = alpha, speed, v1y, w
    return x


def newton(F: Any, y0: np.ndarray, scale: np.ndarray, tol: float, max_iter: int,
           bounds: Any = None) -> tuple[np.ndarray, bool, int, float]:
    """Newton's method with a forward-difference Jacobian and backtracking (``bounds(y)`` False: step too far)."""
    y = y0.astype(float).copy()
    r = F(y)
    norm = float(np.linalg.norm(r))
    for it in range(1, max_iter + 1):
        if norm < tol:
            return y, True, it - 1, norm
        J = np.empty((r.size, y.size))
        for k in range(y.size):
            h = 1e-7 * scale[k]
            yp = y.copy()
            yp[k] += h
            J[:, k] = (F(yp) - r) / h
        try:
            dy = np.linalg.solve(J, -r)
        except np.linalg.LinAlgError:
            return y, False, it, norm
        step = 1.0
        for _ in range(30):
            yt = y + step * dy
            if bounds is None or bounds(yt):
                rt = F(yt)
                nt = float(np.linalg.norm(rt))
                if np.all(np.isfinite(rt)) and nt < norm * (1 - 1e-4 * step):
                    break
            step *= 0.5
        else:
            return y, False, it, norm
        y, r, norm = yt, rt, nt
    return y, norm < tol, max_iter, norm


def paper_order(vals: Sequence[float], alpha: float) -> tuple[float, float, float, float]:
    """(front-left, front-right, rear-left, rear-right) to the paper's (11 front inside, 12, 21, 22)."""
    a, b, c, d = (float(x) for x in vals)
    return (a, b, c, d) if alpha >= 0 else (b, a, d, c)


def soil_fields(prob: SoilProblem, x: np.ndarray, vt: Sequence[float]) -> dict[str, Any]:
    """The soil quantities of a `atvsim.analysis.steady.SteadyState` at a solved state."""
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


def with_soil(st: Any, fields: dict[str, Any], reason: str, converged: bool) -> Any:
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
