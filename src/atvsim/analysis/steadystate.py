"""One steady turn as a result, and what every steady solver shares: the state, Newton's method, the kinematics.

`SteadyState` is what `atvsim.analysis.steady.steady_turn` returns on every terrain;
`assemble` derives its radii, ICR offsets, side-slip and slip angles and track power from
the solved velocities, forces and load margin (the same for thrust-driven turns,
`atvsim.analysis.steadythrust`, and belt-driven turns on soil, `atvsim.analysis.steadybelt`);
`newton` is the solver both use.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..core import state as S
from ..core.kinematics import rear_velocity, steady_radii
from ..model.vehicle import Vehicle

__all__ = ["SteadyState", "turn_state", "newton", "assemble", "RELAX_TIME"]

#: Simulated time (s) of the pseudo-transient relaxation used when Newton's method fails.
RELAX_TIME = 40.0
#: A steady residual: the unknowns of a solver to its scaled accelerations (zero at a steady turn).
Residual = Callable[[np.ndarray], np.ndarray]


@dataclass(frozen=True)
class SteadyState:
    """One steady operating point (SI units; signed quantities, left/right tracks).

    ``converged`` is False when no steady state was found; ``reason`` says why
    (``"lift-off"``, ``"diverged"``, ``"thrust sign"``, on soil ``"traction limit"``) and
    the numbers are those of the last iterate (for lift-off: the solution that would need
    a negative load).
    ``n_solutions`` is the number of distinct solutions of the steady equations
    found (valid or not; 0 if none converged), ``others`` the ones not returned
    and ``note`` says which one is returned and why (empty if only one was found).
    On soil the search from further seeds is not made: ``n_solutions`` is 1.

    On soil ``thrusts`` are the shear thrusts, ``power`` the total sprocket power, and the
    soil fields are set (left/right tracks, front first): ``belt_speeds`` (m/s), ``slips``,
    ``sprocket_torques`` (N m), ``sprocket_powers`` (W), ``sinkages`` (m), and the
    ``sliding_power`` and ``compaction_power`` (W); elsewhere they are None / NaN.
    """

    alpha: float
    speed: float
    converged: bool
    reason: str
    v1y: float
    yaw_rate: float
    thrusts: tuple[float, float, float, float]
    steer_moment: float
    joint_force: tuple[float, float]
    R1: float
    R2: float
    R1_kin: float
    R2_kin: float
    D1: float
    D2: float
    beta1: float
    beta2: float
    min_load_margin: float
    slip_angles: tuple[float, float, float, float]
    power: float
    energy_per_m: float
    iterations: int
    residual: float
    belt_speeds: tuple[float, float, float, float] | None = None
    slips: tuple[float, float, float, float] | None = None
    sprocket_torques: tuple[float, float, float, float] | None = None
    sprocket_powers: tuple[float, float, float, float] | None = None
    sinkages: tuple[float, float, float, float] | None = None
    sliding_power: float = math.nan
    compaction_power: float = math.nan
    n_solutions: int = 1
    note: str = ""
    others: tuple[SteadyState, ...] = ()

    def state_vector(self) -> np.ndarray:
        """The state (`atvsim.core.state.STATE_NAMES`) of this turn, at the origin."""
        return turn_state(self.alpha, self.speed, self.v1y, self.yaw_rate)


def turn_state(alpha: float, speed: float, v1y: float, w: float) -> np.ndarray:
    """The core state of a steady turn at the origin: angle (rad), front velocities (m/s) and yaw rate (rad/s)."""
    x = np.zeros(S.N_STATE)
    x[S.ALPHA], x[S.V1X], x[S.V1Y], x[S.W1] = alpha, speed, v1y, w
    return x


def newton(F: Residual, y0: np.ndarray, scale: np.ndarray, tol: float, max_iter: int,
           bounds: Any = None) -> tuple[np.ndarray, bool, int, float]:
    """Newton's method with a forward-difference Jacobian and backtracking (``bounds(y)`` False: step too far).

    Returns ``(y, converged, iterations, residual norm)``; a floating-point error of ``F`` (numpy's
    error state raising) ends it unconverged at ``y0`` with an infinite residual.
    """
    try:
        return _newton(F, y0, scale, tol, max_iter, bounds)
    except FloatingPointError:
        return y0, False, 0, math.inf


def _newton(F: Residual, y0: np.ndarray, scale: np.ndarray, tol: float, max_iter: int,
            bounds: Any) -> tuple[np.ndarray, bool, int, float]:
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


def assemble(veh: Vehicle, alpha: float, speed: float, v1y: float, w: float, thrusts: Sequence[float],
             steer_moment: float, joint_force: tuple[float, float], load_margin: float, ok: bool, it: int,
             res: float, total: float | None) -> SteadyState:
    """The `SteadyState` of a solved turn: its kinematics, track power and validity.

    ``ok`` says whether Newton's method converged, ``total`` is the total thrust (None: not
    checked for its sign); ``reason`` is ``"diverged"``, ``"lift-off"`` (``load_margin`` < 0),
    ``"thrust sign"`` (``total`` < 0) or empty.
    """
    v2x, v2y, w2 = rear_velocity(speed, v1y, w, alpha, 0.0, veh.L1H, veh.L2H)
    v1 = math.hypot(speed, v1y)
    v2 = math.hypot(v2x, v2y)
    R1k, R2k = steady_radii(alpha, veh.L1H, veh.L2H)
    half = veh.B / 2
    line = (speed - w * half, speed + w * half, v2x - w * half, v2x + w * half)  # L, R front; L, R rear
    power = float(sum(f * s for f, s in zip(thrusts, line)))
    slip = (math.atan2(v1y, line[0]), math.atan2(v1y, line[1]), math.atan2(v2y, line[2]), math.atan2(v2y, line[3]))
    reason = ""
    if not ok:
        reason = "diverged"
    elif load_margin < 0:
        ok, reason = False, "lift-off"
    elif total is not None and total < 0:
        ok, reason = False, "thrust sign"

    def ratio(a: float, b: float) -> float:
        return a / b if b != 0 else (math.inf if a >= 0 else -math.inf)

    return SteadyState(
        alpha=alpha, speed=speed, converged=ok, reason=reason, v1y=v1y, yaw_rate=w,
        thrusts=tuple(float(t) for t in thrusts), steer_moment=steer_moment,  # type: ignore[arg-type]
        joint_force=joint_force, R1=ratio(v1, w), R2=ratio(v2, w2), R1_kin=float(R1k), R2_kin=float(R2k),
        D1=ratio(-v1y, w) if w else 0.0, D2=ratio(-v2y, w) if w else 0.0,
        beta1=math.atan2(v1y, speed), beta2=math.atan2(v2y, v2x), min_load_margin=load_margin,
        slip_angles=slip, power=power, energy_per_m=power / v1 if v1 > 0 else math.inf,
        iterations=it, residual=res,
    )
