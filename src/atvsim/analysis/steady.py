"""Steady turning with slip: radii, ICR offsets, thrusts and steer moment vs alpha and speed.

A steady turn holds the articulation angle constant and all body-frame
velocities constant: both units share one yaw rate and the accelerations
dv1x, dv1y, dw1 vanish. For a front-unit forward speed ``v`` and an angle
``alpha`` the unknowns are the side-slip velocity v1y, the yaw rate w and the
thrust level T (shared by a `ThrustSplit` rule); the
steer moment M and the joint force come out of the same linear solve as in the
time simulation (prescribed-alpha mode, `atvsim.core.dynamics`). Newton's
method (finite-difference Jacobian, backtracking) with continuation along
alpha and v.

Where no steady state exists the result says so, with the reason:
``"lift-off"`` (a load would be negative), ``"diverged"`` (Newton did not
converge), ``"thrust sign"`` (the rule would need a negative total thrust,
i.e. braking to hold the speed).

The steady equations can have more than one solution (e.g. firm ground,
2 m/s, alpha = 0.8 rad: the turn with R1 = 1.58 m and one with R1 = 0.80 m
that needs a negative wheel load). Newton's method is also started from a
fixed set of other points (`SEARCH_SEEDS`); ``n_solutions`` counts the
distinct solutions found and ``note`` names the one returned, why, and the
others. The one returned is the solution continued from the no-slip turn
(from small angles and speeds, or the state a time simulation at this angle
and speed settles to): the turn a vehicle steered there slowly reaches.

`skid_steer_turn` turns the same vehicle with the joint locked straight
(alpha = 0) by a left/right thrust difference, for the articulated-vs-skid
power comparison.

The solvers live in `atvsim.analysis.steadythrust` (the thrusts as inputs: firm and
soft ground) and `atvsim.analysis.steadybelt` (the belt speeds as inputs: soil); the
result `SteadyState` and what both share (Newton's method, the turn's kinematics) in
`atvsim.analysis.steadystate`. This module holds the entry points and the tables.

On a soil (`atvsim.model.terrain.SoilGround`) the thrusts are the soil's shear
for the belts' slip: the rule is then a belt-speed rule
(`atvsim.analysis.steadybelt.BeltRule`: equal belt speeds, a given ratio, the
no-slip ratio, or equal sprocket torques), the unknowns are v1y, w and the belt
speeds, and the result also gives the slips, sprocket torques and powers and the
sinkages (reasons for no steady state there: ``"lift-off"``, ``"traction limit"``,
``"diverged"``); skid steering turns with a left/right belt-speed difference.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

import numpy as np

from .. import _validate as v
from ..errors import ConfigError
from ..model.assembly import STANDARD_GRAVITY
from ..model.drives import ThrustSplit
from ..model.terrain import SoilGround, Terrain
from ..model.vehicle import Vehicle
from . import steadybelt, steadythrust
from .kinematics import check_alpha
from .steadybelt import SOIL_STEADY_COLUMNS, BeltRule, belt_rule, paper_order
from .steadystate import RELAX_TIME, SteadyState  # noqa: F401 (RELAX_TIME: see __all__)
from .steadythrust import SEARCH_ITERATIONS, SEARCH_SEEDS, parse_rule  # noqa: F401

if TYPE_CHECKING:
    import pandas as pd

# SteadyState and parse_rule are defined in steadystate and steadythrust and stay public here, as do (outside
# __all__) SOIL_STEADY_COLUMNS, SEARCH_SEEDS, SEARCH_ITERATIONS and RELAX_TIME, for the code that imports them from here.
__all__ = ["SteadyState", "steady_turn", "steady_sweep", "skid_steer_turn", "skid_comparison", "STEADY_COLUMNS",
           "parse_rule"]

#: The documented columns of `steady_sweep` (paper naming for the thrusts, as in Fig. 6:
#: F11d front inside, F12d front outside, F21d rear inside, F22d rear outside; inside = left for alpha >= 0).
STEADY_COLUMNS = (
    "alpha_rad", "speed_m_s", "R1_m", "R2_m", "R1_kin_m", "R2_kin_m", "D1_m", "D2_m", "yaw_rate_rad_s",
    "F11d_N", "F12d_N", "F21d_N", "F22d_N", "M_Nm", "power_W", "converged",
    "reason", "v1y_m_s", "beta1_rad", "beta2_rad", "joint_Fx_N", "joint_Fy_N", "min_load_margin",
    "slip_angle_11_rad", "slip_angle_12_rad", "slip_angle_21_rad", "slip_angle_22_rad",
    "energy_per_m_J_m", "iterations", "n_solutions", "note",
)


def steady_turn(
    vehicle: Vehicle,
    terrain: Terrain,
    alpha: float,
    speed: float,
    *,
    rule: ThrustSplit | BeltRule | str | None = None,
    guess: SteadyState | None = None,
    gravity: float = STANDARD_GRAVITY,
    tol: float = 1e-10,
    max_iter: int = 60,
    formulation: str = "consistent",
    search: bool = True,
) -> SteadyState:
    """Solve one steady turn at articulation angle ``alpha`` (rad) and front forward speed ``speed`` (m/s).

    Parameters
    ----------
    vehicle : Vehicle
    terrain : Terrain
        A built-in terrain (`FirmGround`, `SoftGround`, or `SoilGround`: there
        the tracks are driven through their belts, module docstring).
    alpha : float
        Articulation angle, rad (inside (-pi, pi), short of the jack-knife angle).
    speed : float
        Front CG forward speed v1x, m/s (> 0).
    rule : ThrustSplit, BeltRule or str, optional
        How the total thrust is shared (default: equally); on soil a belt-speed rule
        (`atvsim.analysis.steadybelt.BeltRule` or its text, default equal belt speeds).
    guess : SteadyState, optional
        Starting point (continuation); default: the no-slip kinematic turn.
    tol : float, optional
        Residual tolerance on the accelerations, m/s^2 and rad/s^2.
    formulation : str, optional
        ``"consistent"`` (default) or ``"paper"`` (`atvsim.model.assembly.FORMULATIONS`).
    search : bool, optional
        Also start Newton's method from `SEARCH_SEEDS` and report every distinct
        solution found (``n_solutions``, ``note``, ``others``); default True.

    Returns
    -------
    SteadyState
        The solution continued from the no-slip turn (see the module notes).
    """
    st = _steady_turn(vehicle, terrain, alpha, speed, rule=rule, guess=guess, gravity=gravity, tol=tol,
                      max_iter=max_iter, formulation=formulation)
    if not search or isinstance(terrain, SoilGround):  # on soil: the continued solution only (n_solutions 1)
        return st
    return steadythrust.search(vehicle, terrain, st, rule or ThrustSplit(), gravity, tol, formulation)


def _steady_turn(
    vehicle: Vehicle,
    terrain: Terrain,
    alpha: float,
    speed: float,
    *,
    rule: ThrustSplit | BeltRule | str | None,
    guess: SteadyState | None,
    gravity: float,
    tol: float,
    max_iter: int,
    formulation: str,
) -> SteadyState:
    alpha = float(check_alpha(vehicle, alpha))
    speed = v.real("speed", speed, gt=0, le=100, unit="m/s")
    if isinstance(terrain, SoilGround):
        return steadybelt.belt_turn(vehicle, terrain, alpha, speed, belt_rule(rule), guess, gravity, tol, max_iter,
                                    formulation)
    if not (rule is None or isinstance(rule, ThrustSplit)):
        raise ConfigError(f"rule = {rule!r}: on {type(terrain).__name__} the rule is a thrust split "
                          "(equal, or front_share=F[,differential=D]); belt-speed rules are for SoilGround")
    return steadythrust.thrust_turn(vehicle, terrain, alpha, speed, rule or ThrustSplit(), guess, gravity, tol,
                                    max_iter, formulation)


def steady_sweep(
    vehicle: Vehicle,
    terrain: Terrain,
    alphas: Sequence[float] | np.ndarray,
    speeds: Sequence[float] | np.ndarray = (1.0,),
    *,
    rule: ThrustSplit | BeltRule | str | None = None,
    gravity: float = STANDARD_GRAVITY,
    formulation: str = "consistent",
    search: bool = True,
) -> pd.DataFrame:
    """Steady turns over a grid of angles and speeds, by continuation, as a table.

    On soil ``rule`` is a belt-speed rule (see `steady_turn`) and the table has the
    columns `SOIL_STEADY_COLUMNS` after `STEADY_COLUMNS`.

    For each speed the angles are solved in order of increasing |alpha| from
    the one closest to zero (each solution seeds the next); the first angle of
    each speed is seeded by the previous speed's solution there.

    ``search`` is passed to `steady_turn`: with it (the default) the columns
    ``n_solutions`` and ``note`` report other solutions of the steady equations.

    Returns
    -------
    pandas.DataFrame
        Columns `STEADY_COLUMNS` (thrusts and slip angles in the paper's
        inside/outside naming), one row per (speed, alpha) in the order given.
    """
    a = np.asarray(alphas, dtype=float).ravel()
    sp = np.asarray(speeds, dtype=float).ravel()
    if a.size == 0 or sp.size == 0:
        raise ConfigError("steady_sweep: give at least one angle and one speed")
    check_alpha(vehicle, a)
    soil = isinstance(terrain, SoilGround)
    if soil:
        rule = belt_rule(rule)
    rows = []
    seed_first: SteadyState | None = None
    order = np.argsort(np.abs(a), kind="stable")
    for s in sp:
        results: dict[int, SteadyState] = {}
        prev = seed_first
        last_good: dict[float, SteadyState] = {}
        for idx in order:
            sign = 1.0 if a[idx] >= 0 else -1.0
            g = last_good.get(sign, prev if prev is not None and np.sign(prev.alpha) in (0.0, sign) else None)
            st = steady_turn(vehicle, terrain, float(a[idx]), float(s), rule=rule, guess=g, gravity=gravity,
                             formulation=formulation, search=search)
            if not st.converged and st.reason == "diverged" and g is not None:
                st = steady_turn(vehicle, terrain, float(a[idx]), float(s), rule=rule, gravity=gravity,
                                 formulation=formulation, search=search)
            results[int(idx)] = st
            if st.reason in ("", "lift-off", "thrust sign"):
                last_good[sign] = st
        seed_first = results[int(order[0])]
        rows += [_row(results[i]) for i in range(a.size)]
    import pandas as pd  # imported when needed: pandas takes 0.25 s to import

    return pd.DataFrame(rows, columns=list(STEADY_COLUMNS) + (list(SOIL_STEADY_COLUMNS) if soil else []))


def _row(st: SteadyState) -> dict[str, Any]:
    left_inside = st.alpha >= 0
    fl, fr, rl, rr = st.thrusts
    sl = st.slip_angles
    inside = (fl, fr, rl, rr) if left_inside else (fr, fl, rr, rl)
    slips = sl if left_inside else (sl[1], sl[0], sl[3], sl[2])
    return {
        "alpha_rad": st.alpha, "speed_m_s": st.speed, "R1_m": abs(st.R1), "R2_m": abs(st.R2),
        "R1_kin_m": abs(st.R1_kin), "R2_kin_m": abs(st.R2_kin), "D1_m": st.D1, "D2_m": st.D2,
        "yaw_rate_rad_s": st.yaw_rate, "F11d_N": inside[0], "F12d_N": inside[1], "F21d_N": inside[2],
        "F22d_N": inside[3], "M_Nm": st.steer_moment, "power_W": st.power, "converged": st.converged,
        "reason": st.reason, "v1y_m_s": st.v1y, "beta1_rad": st.beta1, "beta2_rad": st.beta2,
        "joint_Fx_N": st.joint_force[0], "joint_Fy_N": st.joint_force[1], "min_load_margin": st.min_load_margin,
        "slip_angle_11_rad": slips[0], "slip_angle_12_rad": slips[1], "slip_angle_21_rad": slips[2],
        "slip_angle_22_rad": slips[3], "energy_per_m_J_m": st.energy_per_m, "iterations": st.iterations,
        "n_solutions": st.n_solutions, "note": st.note,
        **_soil_row(st),
    }


def _soil_row(st: SteadyState) -> dict[str, Any]:
    if st.belt_speeds is None:
        return {}
    out: dict[str, Any] = {}
    for q, unit, vals in (("belt_speed", "_m_s", st.belt_speeds), ("slip", "", st.slips),
                          ("sprocket_torque", "_Nm", st.sprocket_torques), ("sprocket_power", "_W", st.sprocket_powers),
                          ("sinkage", "_m", st.sinkages)):
        for k, val in zip(("11", "12", "21", "22"), paper_order(vals, st.alpha)):  # type: ignore[arg-type]
            out[f"{q}_{k}{unit}"] = val
    out["max_abs_slip"] = max(abs(x) for x in st.slips)  # type: ignore[union-attr]
    out["max_abs_sprocket_torque_Nm"] = max(abs(x) for x in st.sprocket_torques)  # type: ignore[union-attr]
    out["sliding_power_W"] = st.sliding_power
    out["compaction_power_W"] = st.compaction_power
    return out


def skid_steer_turn(
    vehicle: Vehicle,
    terrain: Terrain,
    radius: float,
    speed: float,
    *,
    guess: tuple[float, float, float, float] | None = None,
    gravity: float = STANDARD_GRAVITY,
    tol: float = 1e-10,
    max_iter: int = 80,
) -> SteadyState:
    """Skid steering: the joint locked straight (alpha = 0), turned by a thrust difference.

    Every left track gets ``T/4 - dF/2`` and every right track ``T/4 + dF/2``;
    the unknowns v1y, w, T, dF make the accelerations vanish with the front CG
    on a circle of ``radius`` (m, > 0: a left turn) at forward speed ``speed``.
    A negative thrust is a braking track (its power counts negative: ideal
    regeneration). On soil the two left belts run at one speed and the two right
    belts at another (the unknowns are v1y, w and the two belt speeds; ``guess``
    is (v1y, w, left belt speed, right belt speed)).
    """
    radius = v.real("radius", radius, gt=0, unit="m")
    speed = v.real("speed", speed, gt=0, le=100, unit="m/s")
    if isinstance(terrain, SoilGround):
        return steadybelt.skid_turn(vehicle, terrain, radius, speed, guess, gravity, tol, max_iter)
    return steadythrust.skid_turn(vehicle, terrain, radius, speed, guess, gravity, tol, max_iter)


#: Extra columns of `skid_comparison` on soil.
SOIL_SKID_COLUMNS = ("max_abs_slip_articulated", "max_abs_slip_skid", "max_abs_torque_articulated_Nm",
                     "max_abs_torque_skid_Nm", "mean_abs_slip_articulated", "mean_abs_slip_skid")


def skid_comparison(
    vehicle: Vehicle, terrain: Terrain, alphas: Sequence[float] | np.ndarray, speed: float = 1.0,
    *, gravity: float = STANDARD_GRAVITY, rule: BeltRule | str | None = None,
) -> pd.DataFrame:
    """Articulated vs skid steering at the same radius and speed.

    For each alpha the articulated steady turn (equal thrusts; on soil the belt-speed
    ``rule``, default equal belt speeds) gives the front CG radius R1; the same vehicle
    with the joint locked straight is then skid-steered onto that radius. Columns:
    ``alpha_rad``, ``R1_m``, ``power_articulated_W``, ``power_skid_W``,
    ``power_ratio_skid_over_articulated``, ``converged_articulated``, ``converged_skid``;
    on soil (powers are sprocket powers) also `SOIL_SKID_COLUMNS`: the largest and the
    mean |slip| of the four tracks and the largest |sprocket torque| of each way of steering.
    """
    soil = isinstance(terrain, SoilGround)
    if soil:
        art_states = _sweep_states(vehicle, terrain, alphas, speed, belt_rule(rule), gravity)
    else:
        if rule is not None:
            raise ConfigError("skid_comparison: rule is for SoilGround only")
        art = steady_sweep(vehicle, terrain, alphas, [speed], gravity=gravity)
    rows = []
    guess: Any = None
    it = art_states if soil else [r for _, r in art.iterrows()]
    for r in it:
        if soil:
            conv, R1, pw = r.converged, abs(r.R1), r.power
        else:
            conv, R1, pw = bool(r.converged), r.R1_m, r.power_W
        alpha = r.alpha if soil else r.alpha_rad
        extra: tuple[float, ...] = ()
        if not conv or not math.isfinite(R1):
            if soil:
                extra = (max(abs(x) for x in r.slips), math.nan, max(abs(x) for x in r.sprocket_torques), math.nan,
                         float(np.mean(np.abs(r.slips))), math.nan)
            rows.append((alpha, R1, pw, math.nan, math.nan, bool(conv), False, *extra))
            continue
        sk = skid_steer_turn(vehicle, terrain, float(R1), speed, guess=guess, gravity=gravity)
        if sk.converged:
            guess = ((sk.v1y, sk.yaw_rate, sk.belt_speeds[0], sk.belt_speeds[1]) if soil  # type: ignore[index]
                     else (sk.v1y, sk.yaw_rate, sum(sk.thrusts), sk.thrusts[1] - sk.thrusts[0]))
        ratio = sk.power / pw if sk.converged else math.nan
        if soil:
            ok = sk.converged
            extra = (max(abs(x) for x in r.slips), max(abs(x) for x in sk.slips) if ok else math.nan,  # type: ignore
                     max(abs(x) for x in r.sprocket_torques),
                     max(abs(x) for x in sk.sprocket_torques) if ok else math.nan,  # type: ignore[union-attr]
                     float(np.mean(np.abs(r.slips))), float(np.mean(np.abs(sk.slips))) if ok else math.nan)
        rows.append((alpha, R1, pw, sk.power if sk.converged else math.nan, ratio, bool(conv), sk.converged, *extra))
    cols = ["alpha_rad", "R1_m", "power_articulated_W", "power_skid_W", "power_ratio_skid_over_articulated",
            "converged_articulated", "converged_skid"]
    import pandas as pd  # imported when needed: pandas takes 0.25 s to import

    return pd.DataFrame(rows, columns=cols + (list(SOIL_SKID_COLUMNS) if soil else []))


def _sweep_states(vehicle: Vehicle, terrain: SoilGround, alphas: Sequence[float] | np.ndarray, speed: float,
                  rule: BeltRule, gravity: float) -> list[SteadyState]:
    """Steady turns on soil at one speed over ``alphas`` (continuation from the smallest |alpha|)."""
    a = np.asarray(alphas, dtype=float).ravel()
    if a.size == 0:
        raise ConfigError("skid_comparison: give at least one angle")
    check_alpha(vehicle, a)
    out: dict[int, SteadyState] = {}
    last: dict[float, SteadyState] = {}
    for idx in np.argsort(np.abs(a), kind="stable"):
        sign = 1.0 if a[idx] >= 0 else -1.0
        st = steady_turn(vehicle, terrain, float(a[idx]), speed, rule=rule, guess=last.get(sign), gravity=gravity)
        out[int(idx)] = st
        if st.converged:
            last[sign] = st
    return [out[i] for i in range(a.size)]
