"""Vehicle-level kinematics: steady no-slip turning and the Fig. 5/6 table.

Thin, validated wrappers over `atvsim.core.kinematics` that take a
`Vehicle`. The general kinematic relations (2)-(14)
live in the core and are re-exported here for convenience.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

from .. import _validate as v
from ..core import kinematics as ck
from ..core.kinematics import (  # noqa: F401  (re-exported)
    body_acceleration,
    icr_longitudinal_offset,
    rear_acceleration,
    rear_velocity,
    side_slip,
    side_slip_rate,
    slip_angle,
    track_icr_lateral_offset,
    track_sliding_velocity,
    turning_radius,
)
from ..errors import ConfigError
from ..model.vehicle import Vehicle

if TYPE_CHECKING:
    import pandas as pd

__all__ = [
    "KINEMATICS_COLUMNS",
    "check_alpha",
    "kinematics_table",
    "steady_no_slip",
    "body_acceleration",
    "icr_longitudinal_offset",
    "rear_acceleration",
    "rear_velocity",
    "side_slip",
    "side_slip_rate",
    "slip_angle",
    "track_icr_lateral_offset",
    "track_sliding_velocity",
    "turning_radius",
]

#: Columns of `kinematics_table` and of ``atvsim kinematics`` (paper naming).
KINEMATICS_COLUMNS = (
    "alpha_rad",
    "R1_m",
    "R2_m",
    "R1_over_R2",
    "v11_m_s",
    "v12_m_s",
    "v21_m_s",
    "v22_m_s",
)


def check_alpha(vehicle: Vehicle, alpha: Any, *, name: str = "alpha") -> np.ndarray:
    """Validate articulation angles for ``vehicle``; return them as a float array.

    Allowed: finite, inside (-pi, pi), and short of the jack-knife angle where
    ``L1H cos(alpha) + L2H`` or ``L2H cos(alpha) + L1H`` reaches zero (the
    no-slip yaw rate is then unbounded).
    """
    a = np.asarray(alpha, dtype=float)
    flat = a.ravel()
    for x in flat:
        v.real(name, float(x), gt=-np.pi, lt=np.pi, unit="rad")
    d1 = vehicle.L1H * np.cos(flat) + vehicle.L2H
    d2 = vehicle.L2H * np.cos(flat) + vehicle.L1H
    bad = np.flatnonzero((d1 <= 0) | (d2 <= 0))
    if bad.size:
        x = float(flat[bad[0]])
        raise ConfigError(
            f"{name} = {x!r}: beyond the jack-knife angle of this vehicle "
            f"(needs L1H cos(alpha) + L2H > 0 and L2H cos(alpha) + L1H > 0)"
        )
    return a


def steady_no_slip(vehicle: Vehicle, alpha: Any, speed: Any = 1.0) -> dict[str, np.ndarray]:
    """Steady turn without slip at constant articulation angle.

    Parameters
    ----------
    vehicle : Vehicle
    alpha : float or array
        Articulation angle, rad (alpha > 0 turns left).
    speed : float or array, optional
        Front CG speed, m/s (>= 0). Default 1.

    Returns
    -------
    dict of numpy.ndarray
        ``R1``, ``R2`` (signed radii, m, +inf at alpha = 0), ``R1_over_R2``,
        ``yaw_rate`` (rad/s), ``v1``, ``v2`` (CG speeds, m/s) and the belt
        speeds ``v1_left``, ``v1_right``, ``v2_left``, ``v2_right`` (m/s).
    """
    a = check_alpha(vehicle, alpha)
    sp = np.asarray(speed, dtype=float)
    for x in sp.ravel():
        v.real("speed", float(x), ge=0, unit="m/s")
    a, sp = np.broadcast_arrays(a, sp)
    L1H, L2H, B = vehicle.L1H, vehicle.L2H, vehicle.B
    R1, R2 = ck.steady_radii(a, L1H, L2H)
    w = ck.no_slip_yaw_rate(sp, a, 0.0, L1H, L2H)
    v1l, v1r, v2l, v2r = ck.no_slip_track_speeds(sp, a, L1H, L2H, B)
    return {
        "alpha": np.asarray(a, dtype=float),
        "speed": np.asarray(sp, dtype=float),
        "R1": np.asarray(R1),
        "R2": np.asarray(R2),
        "R1_over_R2": np.asarray(ck.steady_radius_ratio(a, L1H, L2H)),
        "yaw_rate": np.asarray(w),
        "v1": np.asarray(sp, dtype=float),
        "v2": np.asarray((v2l + v2r) / 2),
        "v1_left": np.asarray(v1l),
        "v1_right": np.asarray(v1r),
        "v2_left": np.asarray(v2l),
        "v2_right": np.asarray(v2r),
    }


def kinematics_table(vehicle: Vehicle, alpha: Any, speed: float = 1.0) -> pd.DataFrame:
    """The steady no-slip quantities of Figs. 5 and 6, in the paper's naming.

    Radii are magnitudes (``inf`` at alpha = 0). Track speeds follow the
    paper's Fig. 6: ``v11`` front inside, ``v12`` front outside, ``v21`` rear
    inside, ``v22`` rear outside, where the inside track is the left one for
    alpha >= 0 and the right one for alpha < 0.

    Parameters
    ----------
    vehicle : Vehicle
    alpha : float or array
        Articulation angles, rad.
    speed : float, optional
        Front CG speed, m/s.

    Returns
    -------
    pandas.DataFrame
        Columns `KINEMATICS_COLUMNS`.
    """
    s = steady_no_slip(vehicle, np.atleast_1d(np.asarray(alpha, dtype=float)), speed)
    left_inside = s["alpha"] >= 0
    import pandas as pd  # imported when needed: pandas takes 0.25 s to import

    return pd.DataFrame(
        {
            "alpha_rad": s["alpha"],
            "R1_m": np.abs(s["R1"]),
            "R2_m": np.abs(s["R2"]),
            "R1_over_R2": s["R1_over_R2"],
            "v11_m_s": np.where(left_inside, s["v1_left"], s["v1_right"]),
            "v12_m_s": np.where(left_inside, s["v1_right"], s["v1_left"]),
            "v21_m_s": np.where(left_inside, s["v2_left"], s["v2_right"]),
            "v22_m_s": np.where(left_inside, s["v2_right"], s["v2_left"]),
        },
        columns=list(KINEMATICS_COLUMNS),
    )
