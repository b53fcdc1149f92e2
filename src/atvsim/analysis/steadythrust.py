"""Steady turns with the track thrusts as inputs (firm and soft ground): the thrust rule, the solve, the search.

For a front-unit forward speed ``v`` and an angle ``alpha`` the unknowns are the side-slip
velocity v1y, the yaw rate w and the thrust level T, shared by a `ThrustSplit` rule
(`parse_rule` reads one from text); the steer moment M and the joint force come out of the
core's linear solve (prescribed alpha). Newton's method from the continued guess and the
no-slip turn; where it fails, a time run under a PI speed hold relaxes to the turn
(`relax`) and Newton polishes it. `search` starts Newton's method from `SEARCH_SEEDS` and
counts the distinct solutions. `skid_turn` turns the vehicle with the joint locked straight
by a left/right thrust difference. The public entry points are in `atvsim.analysis.steady`.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Sequence

import numpy as np

from ..core import dynamics as cd
from ..core import state as S
from ..core.kinematics import no_slip_yaw_rate
from ..errors import ConfigError
from ..model.assembly import Model
from ..model.drives import SpeedHold, ThrustDrive, ThrustSplit
from ..model.events import LiftOff
from ..model.steering import PrescribedSteer
from ..model.terrain import Terrain
from ..model.vehicle import Vehicle
from ..sim.simulation import simulate
from .steadystate import RELAX_TIME, Residual, SteadyState, assemble, newton, turn_state

__all__ = ["parse_rule", "ThrustProblem", "thrust_turn", "skid_turn", "search", "relax", "SEARCH_SEEDS",
           "SEARCH_ITERATIONS"]

#: Where the search for other steady states starts Newton's method: pairs (k, d) meaning the yaw rate
#: k times the no-slip one and the front ICR offset d times the front contact length (v1y = -d L1 w),
#: with the total thrust k times the motion resistance.
SEARCH_SEEDS = ((1.5, 0.5), (2.5, -0.5), (0.5, 0.0))
#: Newton iterations per search seed.
SEARCH_ITERATIONS = 40


def parse_rule(text: str) -> ThrustSplit:
    """A thrust rule from ``equal`` or ``front_share=F[,differential=D]``."""
    s = text.strip()
    if s == "equal":
        return ThrustSplit()
    args: dict[str, float] = {}
    for part in s.split(","):
        key, sep, val = part.partition("=")
        key = key.strip()
        if not sep or key not in ("front_share", "differential"):
            raise ConfigError(f"rule = {text!r}: expected 'equal' or front_share=F[,differential=D]")
        try:
            args[key] = float(val)
        except ValueError:
            raise ConfigError(f"rule = {text!r}: {key} must be a number") from None
    try:
        return ThrustSplit(**args)
    except ConfigError as exc:
        raise ConfigError(f"rule = {text!r}: {exc}") from None


class ThrustProblem:
    """The core equations of one vehicle on one built-in ground, evaluated at given thrusts (prescribed alpha)."""

    def __init__(self, vehicle: Vehicle, terrain: Terrain, gravity: float, formulation: str = "consistent") -> None:
        if terrain.core_kind is None:
            raise ConfigError("steady_turn: needs a built-in terrain (FirmGround or SoftGround)")
        self.vehicle, self.terrain, self.gravity = vehicle, terrain, gravity
        self.model = Model(vehicle, terrain, ThrustDrive(), PrescribedSteer(), events=(), gravity=gravity,
                           formulation=formulation)
        self.p = self.model.params
        self.mass = vehicle.m1 + vehicle.m2
        _, self.c_lon = terrain.coefficients

    def solve(self, x: np.ndarray, thrusts: Sequence[float]) -> tuple[np.ndarray, np.ndarray]:
        """(unknowns z, inputs u) at state ``x`` with the four track thrusts (N)."""
        u = np.zeros(S.N_INPUT)
        u[[S.T1L, S.T1R, S.T2L, S.T2R]] = thrusts
        z = np.zeros(S.N_UNKNOWN)
        if not cd.solve_unknowns(self.p, x, u, S.MODE_PRESCRIBED, z):
            raise FloatingPointError("singular dynamics matrix")
        return z, u

    def residual(self, alpha: float, speed: float, rule: ThrustSplit) -> Residual:
        """The steady residual of the unknowns (v1y, w, T) at ``alpha`` and ``speed``: the accelerations."""
        L1 = self.vehicle.L1

        def F(y: np.ndarray) -> np.ndarray:
            z, _ = self.solve(turn_state(alpha, speed, y[0], y[1]), rule.split(y[2]))
            return np.array([z[S.DV1X], z[S.DV1Y], z[S.DW1] * L1])

        return F


def finish(prob: ThrustProblem, alpha: float, speed: float, v1y: float, w: float, thrusts: Sequence[float],
           ok: bool, it: int, res: float, total: float | None) -> SteadyState:
    """The `SteadyState` at a solved (or last) iterate."""
    x = turn_state(alpha, speed, v1y, w)
    z, u = prob.solve(x, thrusts)
    load_margin = float(cd.min_load_margin(prob.p, x, z, S.MODE_PRESCRIBED, u))
    return assemble(prob.vehicle, alpha, speed, v1y, w, thrusts, float(z[S.DDALPHA_OR_M]),
                    (float(z[S.JOINT_FX]), float(z[S.JOINT_FY])), load_margin, ok, it, res, total)


def attempt(prob: ThrustProblem, F: Residual, alpha: float, speed: float, rule: ThrustSplit, y0: np.ndarray,
            scale: np.ndarray, tol: float, max_iter: int) -> SteadyState:
    """Newton's method from ``y0`` = (v1y, w, T); the `SteadyState` it ends on."""
    y, ok, it, res = newton(F, y0, scale, tol, max_iter)
    return finish(prob, alpha, speed, y[0], y[1], rule.split(y[2]), ok, it, res, y[2])


def thrust_turn(vehicle: Vehicle, terrain: Terrain, alpha: float, speed: float, rule: ThrustSplit,
                guess: SteadyState | None, gravity: float, tol: float, max_iter: int,
                formulation: str) -> SteadyState:
    """The steady turn continued from ``guess`` (or the no-slip turn), relaxed by a time run where Newton fails."""
    prob = ThrustProblem(vehicle, terrain, gravity, formulation)
    F = prob.residual(alpha, speed, rule)
    w_kin = float(no_slip_yaw_rate(speed, alpha, 0.0, vehicle.L1H, vehicle.L2H))
    t_res = prob.c_lon * prob.mass * gravity
    seeds = []
    if guess is not None:  # continuation: carry the previous slip over, scaled to this angle and speed
        w_prev_kin = float(no_slip_yaw_rate(guess.speed, guess.alpha, 0.0, vehicle.L1H, vehicle.L2H))
        k = w_kin / w_prev_kin if w_prev_kin != 0 else 1.0
        seeds.append(np.array([guess.v1y * k, guess.yaw_rate * k if w_prev_kin != 0 else w_kin, sum(guess.thrusts)]))
    seeds.append(np.array([0.0, w_kin, t_res]))
    scale = np.array([1.0, 1.0, prob.mass * gravity])
    fallback: SteadyState | None = None
    for y0 in seeds:
        st = attempt(prob, F, alpha, speed, rule, y0, scale, tol, max_iter)
        if st.converged:
            return st
        fallback = fallback if fallback is not None and fallback.reason != "diverged" else st
    # no valid solution from the seeds: relax to it with the time simulation, then polish
    y0r, lifted = relax(vehicle, terrain, alpha, speed, rule, gravity, formulation)
    if y0r is None:
        st = fallback if fallback is not None else attempt(prob, F, alpha, speed, rule, seeds[-1], scale, tol, 0)
        return dataclasses.replace(st, converged=False, reason="lift-off") if st.reason == "diverged" and lifted \
            else st
    st = attempt(prob, F, alpha, speed, rule, y0r, scale, tol, max_iter)
    return st if st.converged or fallback is None else (st if st.reason != "diverged" else fallback)


def _key(st: SteadyState, scale: float) -> tuple[float, float, float]:
    return (st.v1y, st.yaw_rate, sum(st.thrusts) / scale)


def _same(a: SteadyState, b: SteadyState, scale: float) -> bool:
    return all(abs(x - y) <= 1e-6 * max(1.0, abs(y)) for x, y in zip(_key(a, scale), _key(b, scale)))


def _describe(st: SteadyState) -> str:
    what = "valid" if st.converged else {"lift-off": "needs a negative load, lift-off",
                                         "thrust sign": "needs a negative total thrust"}.get(st.reason, st.reason)
    return f"R1 = {abs(st.R1):.4g} m, D1 = {st.D1:.4g} m, M = {st.steer_moment:.4g} N m ({what})"


def search(vehicle: Vehicle, terrain: Terrain, st: SteadyState, rule: ThrustSplit, gravity: float, tol: float,
           formulation: str) -> SteadyState:
    """Start Newton's method from `SEARCH_SEEDS`; count the distinct solutions; say which is returned."""
    prob = ThrustProblem(vehicle, terrain, gravity, formulation)
    alpha, speed = st.alpha, st.speed
    F = prob.residual(alpha, speed, rule)
    mg = prob.mass * gravity
    found = [st] if st.reason != "diverged" else []
    w_kin = float(no_slip_yaw_rate(speed, alpha, 0.0, vehicle.L1H, vehicle.L2H))
    t_res = prob.c_lon * mg
    if w_kin != 0.0:
        for k, d in SEARCH_SEEDS:
            w = k * w_kin
            y0 = np.array([-d * vehicle.L1 * w, w, k * t_res])
            cand = attempt(prob, F, alpha, speed, rule, y0, np.array([1.0, 1.0, mg]), tol, SEARCH_ITERATIONS)
            if cand.reason != "diverged" and not any(_same(cand, f, mg) for f in found):
                found.append(cand)
    others = tuple(f for f in found if f is not st)
    if not others:
        return dataclasses.replace(st, n_solutions=len(found))
    head = (f"{len(found)} steady states found; returned {_describe(st)}: the one continued from the no-slip "
            "turn" if found and found[0] is st else
            f"{len(found)} steady states found, none by continuation from the no-slip turn (returned: {st.reason})")
    note = head + "; also " + "; ".join(_describe(o) for o in others)
    return dataclasses.replace(st, n_solutions=len(found), note=note, others=others)


def relax(vehicle: Vehicle, terrain: Terrain, alpha: float, speed: float, rule: ThrustSplit,
          gravity: float, formulation: str = "consistent") -> tuple[np.ndarray | None, bool]:
    """Pseudo-transient continuation: run the dynamics at constant alpha under a PI speed hold.

    Returns its final (v1y, w, T), or None if it did not complete, and whether it lifted off.
    """
    x0 = {"alpha": alpha, "v1x": speed,
          "w1": float(no_slip_yaw_rate(speed, alpha, 0.0, vehicle.L1H, vehicle.L2H))}
    model = Model(vehicle, terrain, SpeedHold(speed=speed, split=rule), PrescribedSteer(alpha=alpha),
                  events=(LiftOff(),), gravity=gravity, formulation=formulation)
    res = simulate(model, RELAX_TIME, x0=x0, dt=RELAX_TIME / 10, method="LSODA", rtol=1e-8, atol=1e-10,
                   raise_on_failure=False)
    lifted = any(e.name == "lift-off" for e in res.events)
    if res.status != "completed":
        return None, lifted
    T = res["F1L"][-1] + res["F1R"][-1] + res["F2L"][-1] + res["F2R"][-1]
    return np.array([res["v1y"][-1], res["w1"][-1], T]), lifted


def skid_turn(vehicle: Vehicle, terrain: Terrain, radius: float, speed: float,
              guess: tuple[float, float, float, float] | None, gravity: float, tol: float,
              max_iter: int) -> SteadyState:
    """Skid steering with the thrusts as inputs: unknowns (v1y, w, T, dF); left tracks T/4 - dF/2, right T/4 + dF/2."""
    prob = ThrustProblem(vehicle, terrain, gravity)

    def thrusts(y: np.ndarray) -> tuple[float, float, float, float]:
        return (y[2] / 4 - y[3] / 2, y[2] / 4 + y[3] / 2, y[2] / 4 - y[3] / 2, y[2] / 4 + y[3] / 2)

    def F(y: np.ndarray) -> np.ndarray:
        z, _ = prob.solve(turn_state(0.0, speed, y[0], y[1]), thrusts(y))
        return np.array([z[S.DV1X], z[S.DV1Y], z[S.DW1] * vehicle.L1,
                         (math.hypot(speed, y[0]) - radius * y[1]) / radius])

    mg = prob.mass * gravity
    y0 = np.array(guess if guess is not None else (0.0, speed / radius, prob.c_lon * mg, 0.1 * mg))
    y, ok, it, res = newton(F, y0, np.array([1.0, 1.0, mg, mg]), tol, max_iter)
    return finish(prob, 0.0, speed, y[0], y[1], thrusts(y), ok, it, res, y[2])
