"""Kinematic trajectory: the vehicle follows its articulation angle without slip.

Neither unit slips sideways (v1y = v2y = 0), so the front yaw rate follows
from the articulation angle, its rate and the front CG speed (MODEL.md
section 2), and the path is eq. (8) integrated:

    dX1/dt = v cos(theta1),  dY1/dt = v sin(theta1),
    dtheta1/dt = (v sin(alpha) + dalpha L2H) / (L1H cos(alpha) + L2H).

A jump of alpha (a :class:`~atvsim.profiles.Step`) swings the units without
moving the front CG: theta1 jumps by the integral of
``L2H / (L1H cos(a) + L2H) da`` across it.
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
from scipy.integrate import quad, solve_ivp

from . import _validate as v
from .core import kinematics as ck
from .errors import ConfigError
from .io import atomic_write
from .kinematics import check_alpha
from .profiles import Constant, Profile, check_range
from .vehicle import Vehicle

__all__ = ["KinematicPath", "simulate_path", "PATH_COLUMNS"]

#: Column names of :meth:`KinematicPath.to_pandas` (units in the names).
PATH_COLUMNS = {
    "time": "t_s",
    "x1": "x1_m",
    "y1": "y1_m",
    "theta1": "theta1_rad",
    "x2": "x2_m",
    "y2": "y2_m",
    "theta2": "theta2_rad",
    "alpha": "alpha_rad",
    "alpha_rate": "alpha_rate_rad_s",
    "v1": "v1_m_s",
    "v2": "v2_m_s",
    "yaw_rate1": "yaw_rate1_rad_s",
    "yaw_rate2": "yaw_rate2_rad_s",
    "R1": "R1_m",
    "R2": "R2_m",
}


@dataclass(frozen=True, eq=False)
class KinematicPath:
    """Result of :func:`simulate_path`: time series of the no-slip motion.

    Attributes
    ----------
    time : numpy.ndarray
        s.
    x1, y1, theta1 : numpy.ndarray
        Front CG position (m) and heading (rad) in the world frame.
    x2, y2, theta2 : numpy.ndarray
        Rear CG position (m) and heading (rad).
    alpha, alpha_rate : numpy.ndarray
        Articulation angle (rad) and its rate (rad/s).
    v1, v2 : numpy.ndarray
        CG speeds, m/s.
    yaw_rate1, yaw_rate2 : numpy.ndarray
        rad/s.
    R1, R2 : numpy.ndarray
        Instantaneous signed turning radii, eq. (11), m (+-inf when straight).
    vehicle : Vehicle
        The vehicle simulated.
    steer, speed : Profile
        The inputs.
    """

    time: np.ndarray
    x1: np.ndarray
    y1: np.ndarray
    theta1: np.ndarray
    x2: np.ndarray
    y2: np.ndarray
    theta2: np.ndarray
    alpha: np.ndarray
    alpha_rate: np.ndarray
    v1: np.ndarray
    v2: np.ndarray
    yaw_rate1: np.ndarray
    yaw_rate2: np.ndarray
    R1: np.ndarray
    R2: np.ndarray
    vehicle: Vehicle
    steer: Profile
    speed: Profile

    def to_pandas(self) -> pd.DataFrame:
        """All time series as a DataFrame with unit-named columns (:data:`PATH_COLUMNS`)."""
        return pd.DataFrame({col: getattr(self, attr) for attr, col in PATH_COLUMNS.items()})

    def to_csv(self, path: str | os.PathLike[str], *, force: bool = True) -> Path:
        """Write :meth:`to_pandas` to CSV atomically (``force=False`` refuses to overwrite)."""
        df = self.to_pandas()
        return atomic_write(path, lambda fh: df.to_csv(fh, index=False, float_format="%.10g"), force=force)

    def plot(self, ax: Any = None, *, label: str | None = None, rear: bool = True) -> Any:
        """Plot the CG paths in the world frame.

        Parameters
        ----------
        ax : matplotlib.axes.Axes, optional
            Axes to draw on; a new figure is made if omitted.
        label : str, optional
            Legend label of the front-CG path.
        rear : bool, optional
            Also draw the rear CG path (dashed).

        Returns
        -------
        matplotlib.axes.Axes
        """
        from .plot import plot_path

        return plot_path(self, ax=ax, label=label, rear=rear)


def _yaw_rate(vehicle: Vehicle, steer: Profile, speed: Profile, t: Any) -> Any:
    a = steer.value(t)
    return ck.no_slip_yaw_rate(speed.value(t), a, steer.rate(t), vehicle.L1H, vehicle.L2H)


def simulate_path(
    vehicle: Vehicle,
    steer: Profile | float,
    speed: Profile | float,
    t_end: float,
    *,
    dt: float = 0.01,
    x0: tuple[float, float, float] = (0.0, 0.0, 0.0),
    rtol: float = 1e-10,
    atol: float = 1e-10,
) -> KinematicPath:
    """Integrate the no-slip motion, eq. (8), under an articulation-angle profile.

    Parameters
    ----------
    vehicle : Vehicle
    steer : Profile or float
        Articulation angle alpha(t), rad (a float means constant).
    speed : Profile or float
        Front CG speed v(t), m/s, >= 0.
    t_end : float
        End time, s; > 0.
    dt : float, optional
        Output interval, s (default 0.01). The integration itself is adaptive
        (DOP853) and stops at every breakpoint of the inputs.
    x0 : (float, float, float), optional
        Initial front CG position (m) and heading theta1 (rad).
    rtol, atol : float, optional
        Integrator tolerances.

    Returns
    -------
    KinematicPath

    Raises
    ------
    ConfigError
        For out-of-range inputs (named).
    RuntimeError
        If the integrator fails.
    """
    steer = steer if isinstance(steer, Profile) else Constant(level=v.real("steer", steer, unit="rad"))
    speed = speed if isinstance(speed, Profile) else Constant(level=v.real("speed", speed, unit="m/s"))
    check_range(steer, "steer", gt=-np.pi, lt=np.pi, unit="rad")
    check_alpha(vehicle, np.array(steer.bounds()), name="steer")
    check_range(speed, "speed", ge=0, unit="m/s")
    t_end = v.real("t_end", t_end, gt=0, unit="s")
    dt = v.real("dt", dt, gt=0, le=t_end, unit="s")
    if len(x0) != 3:
        raise ConfigError(f"x0 = {x0!r}: expected (x1_m, y1_m, theta1_rad)")
    x0 = tuple(v.real(f"x0[{k}]", x) for k, x in enumerate(x0))  # type: ignore[assignment]
    n_out = int(np.floor(t_end / dt + 1e-9)) + 1
    t_out = np.linspace(0.0, (n_out - 1) * dt, n_out)
    if t_out[-1] < t_end - 1e-12:
        t_out = np.append(t_out, t_end)

    L1H, L2H = vehicle.L1H, vehicle.L2H

    def rhs(t: float, y: np.ndarray) -> np.ndarray:
        vel = float(speed.value(t))
        return np.array([vel * np.cos(y[2]), vel * np.sin(y[2]), float(_yaw_rate(vehicle, steer, speed, t))])

    def swing(a0: float, a1: float) -> float:
        val, _ = quad(lambda a: L2H / (L1H * np.cos(a) + L2H), a0, a1, epsabs=1e-13, epsrel=1e-12)
        return float(val)

    cuts = sorted({0.0, t_end, *(b for b in (*steer.breakpoints, *speed.breakpoints) if 0 < b < t_end)})
    jumps = {t: (b, a) for t, b, a in steer.jumps()}
    state = np.array(x0, dtype=float)
    out = np.empty((3, t_out.size))
    for k in range(len(cuts) - 1):
        ta, tb = cuts[k], cuts[k + 1]
        if ta in jumps and ta > 0:
            before, after = jumps[ta]
            state[2] += swing(before, after)
        last = k == len(cuts) - 2
        mask = (t_out >= ta) & ((t_out < tb) | (last & (t_out <= tb)))
        t_eval = t_out[mask]
        n_keep = t_eval.size
        if n_keep == 0 or t_eval[-1] < tb:
            t_eval = np.append(t_eval, tb)
        sol = solve_ivp(rhs, (ta, tb), state, method="DOP853", t_eval=t_eval, rtol=rtol, atol=atol)
        if not sol.success:
            raise RuntimeError(f"kinematic path integration failed on [{ta}, {tb}] s: {sol.message}")
        out[:, mask] = sol.y[:, :n_keep]
        state = sol.y[:, -1].copy()

    t = t_out
    x1, y1, th1 = out
    alpha = np.asarray(steer.value(t), dtype=float) * np.ones_like(t)
    dalpha = np.asarray(steer.rate(t), dtype=float) * np.ones_like(t)
    v1 = np.asarray(speed.value(t), dtype=float) * np.ones_like(t)
    w1 = ck.no_slip_yaw_rate(v1, alpha, dalpha, L1H, L2H)
    v2x, _, w2 = ck.rear_velocity(v1, 0.0, w1, alpha, dalpha, L1H, L2H)
    th2 = th1 - alpha
    x2 = x1 - L1H * np.cos(th1) - L2H * np.cos(th2)
    y2 = y1 - L1H * np.sin(th1) - L2H * np.sin(th2)
    return KinematicPath(
        time=t, x1=x1, y1=y1, theta1=th1, x2=x2, y2=y2, theta2=th2,
        alpha=alpha, alpha_rate=dalpha, v1=v1, v2=np.abs(v2x),
        yaw_rate1=w1, yaw_rate2=w2,
        R1=ck.turning_radius(v1, w1), R2=ck.turning_radius(np.abs(v2x), w2),
        vehicle=vehicle, steer=steer, speed=speed,
    )
