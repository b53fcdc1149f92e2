"""Planar kinematics of an articulated tracked vehicle (paper section II).

Units-free: SI floats or numpy arrays (every function broadcasts), ISO 8855
signs (x forward, y left, z up, yaw counter-clockwise positive); see
``docs/theory.md``. The printed equations (2), (3), (9), (13) carry signs of a
y-to-the-right frame; the forms here are re-derived in the ISO frame (and
checked in the tests against an independent numerical differentiation).

Symbols: unit 1 = front, unit 2 = rear; alpha = theta1 - theta2 (1);
``w`` = yaw rate; ``L1H``/``L2H`` = CG-to-joint distances.
"""

from __future__ import annotations

import numpy as np

from ._jit import inline

__all__ = [
    "rear_velocity",
    "body_acceleration",
    "rear_acceleration",
    "side_slip",
    "side_slip_rate",
    "icr_longitudinal_offset",
    "track_icr_lateral_offset",
    "turning_radius",
    "track_sliding_velocity",
    "slip_angle",
    "no_slip_yaw_rate",
    "steady_radii",
    "steady_radius_ratio",
    "no_slip_track_speeds",
    "road_wheel_positions",
]


@inline
def rear_velocity(v1x, v1y, w1, alpha, dalpha, L1H, L2H):
    """Rear-unit CG velocity in the rear body frame, eq. (2) in ISO signs.

    Parameters
    ----------
    v1x, v1y : float or array
        Front-unit CG velocity in the front body frame, m/s.
    w1 : float or array
        Front-unit yaw rate, rad/s.
    alpha, dalpha : float or array
        Articulation angle (rad) and its rate (rad/s).
    L1H, L2H : float
        CG-to-joint distances, m.

    Returns
    -------
    v2x, v2y, w2 : float or array
        Rear-unit CG velocity (m/s) in the rear frame and yaw rate (rad/s),
        ``w2 = w1 - dalpha``.
    """
    c, s = np.cos(alpha), np.sin(alpha)
    vhy = v1y - w1 * L1H  # lateral velocity of the joint, front frame
    w2 = w1 - dalpha
    v2x = v1x * c - vhy * s
    v2y = v1x * s + vhy * c - w2 * L2H
    return v2x, v2y, w2


@inline
def body_acceleration(vx, vy, w, dvx, dvy):
    """CG acceleration in the body frame, eqs. (3)-(4) in ISO signs.

    ``a_x = dvx/dt - w vy``, ``a_y = dvy/dt + w vx`` (m/s^2).
    """
    return dvx - w * vy, dvy + w * vx


@inline
def rear_acceleration(v1x, v1y, w1, dv1x, dv1y, dw1, alpha, dalpha, ddalpha, L1H, L2H):
    """Rear-unit CG acceleration in the rear body frame from the front unit, eq. (5).

    The joint acceleration is found on the front body, rotated into the rear
    frame by alpha, and carried to the rear CG (rigid-body transport with
    ``w2 = w1 - dalpha``, ``dw2 = dw1 - ddalpha``).

    Returns
    -------
    a2x, a2y : float or array
        m/s^2.
    """
    a1x, a1y = body_acceleration(v1x, v1y, w1, dv1x, dv1y)
    ahx = a1x + w1 * w1 * L1H  # joint at (-L1H, 0): a + dw x r - w^2 r
    ahy = a1y - dw1 * L1H
    c, s = np.cos(alpha), np.sin(alpha)
    w2 = w1 - dalpha
    dw2 = dw1 - ddalpha
    a2x = ahx * c - ahy * s + w2 * w2 * L2H  # rear CG at (-L2H, 0) from the joint
    a2y = ahx * s + ahy * c - dw2 * L2H
    return a2x, a2y


def side_slip(vx, vy):
    """Side-slip angle beta = atan2(vy, vx), eq. (6), rad."""
    return np.arctan2(vy, vx)


def side_slip_rate(vx, vy, dvx, dvy):
    """Rate of the side-slip angle, eq. (7): (dvy vx - vy dvx) / v^2, rad/s.

    Zero where the speed is zero (the angle is then undefined; its rate is
    taken as zero rather than NaN).
    """
    v2 = vx * vx + vy * vy
    num = dvy * vx - vy * dvx
    with np.errstate(divide="ignore", invalid="ignore"):
        out = np.where(v2 > 0, num / np.where(v2 > 0, v2, 1.0), 0.0)
    return out[()] if np.ndim(out) == 0 else out


def _ratio_or_limit(num, den):
    """num / den with den = 0 mapped to +-inf (num != 0) or 0 (num = 0)."""
    num = np.asarray(num, dtype=float)
    den = np.asarray(den, dtype=float)
    safe = np.where(den != 0, den, 1.0)
    out = np.where(den != 0, num / safe, np.where(num == 0, 0.0, np.copysign(np.inf, num)))
    return out[()] if out.ndim == 0 else out


def icr_longitudinal_offset(vy, w):
    """Longitudinal offset D_i of the instantaneous centre of rotation, eq. (9).

    In ISO signs ``D = -vy / w``: positive ahead of the CG. At ``w = 0`` the
    centre is at infinity; ``D`` is returned as +-inf, or 0 when ``vy`` is 0
    too (the no-slip limit).
    """
    return _ratio_or_limit(-np.asarray(vy, dtype=float), w)


def track_icr_lateral_offset(sx, w):
    """Lateral offset A_ij of a track's instantaneous centre, eq. (10).

    ``A = sx / w`` where ``sx`` is the longitudinal sliding velocity of the
    track's ground run (`track_sliding_velocity`): the distance, to the
    left, from the track centre line to the point of the body's lateral line
    through it where the track is momentarily at rest. Zero for a track rolling
    without slip; +-inf (or 0 with ``sx = 0``) at ``w = 0``.
    """
    return _ratio_or_limit(sx, w)


def turning_radius(v, dphi):
    """Turning radius R = v / (dphi/dt), eq. (11), m; signed, positive for a left turn.

    ``dphi`` is the course-angle rate ``w + dbeta/dt``. Returns +-inf where it
    is zero (straight running), never NaN (``v = dphi = 0`` gives +inf).
    """
    v = np.asarray(v, dtype=float)
    dphi = np.asarray(dphi, dtype=float)
    safe = np.where(dphi != 0, dphi, 1.0)
    out = np.where(dphi != 0, v / safe, np.inf)
    return out[()] if out.ndim == 0 else out


def track_sliding_velocity(vx, vy, w, belt_speed, y, x):
    """Sliding velocity of the track element under a road wheel, eqs. (12)-(13).

    The ground run of the track moves rearward relative to the body at the
    belt speed ``u``; the element at body position (x, y) slides over the
    ground with

        s_x = vx - w y - u,    s_y = vy + w x.

    Parameters
    ----------
    vx, vy, w : float or array
        Body velocity (m/s) and yaw rate (rad/s) of the unit.
    belt_speed : float or array
        Track belt speed ``u`` relative to the body, m/s (0 for an idle track).
    y : float or array
        Lateral position of the track centre line, m (+B/2 left, -B/2 right).
    x : float or array
        Longitudinal position of the road wheel, m.

    Returns
    -------
    sx, sy : float or array
        m/s, in the body frame.
    """
    return vx - w * y - belt_speed, vy + w * x


def slip_angle(sx, sy):
    """Slip angle of a track element with respect to the body x axis, eq. (14), rad."""
    return np.arctan2(sy, sx)


@inline
def no_slip_yaw_rate(v, alpha, dalpha, L1H, L2H):
    """Front yaw rate when neither unit slips sideways (v1y = v2y = 0).

    ``w1 = (v sin(alpha) + dalpha L2H) / (L1H cos(alpha) + L2H)``, rad/s, with
    ``v`` the front CG speed (m/s). The denominator must stay positive
    (articulation short of the jack-knife angle).
    """
    return (v * np.sin(alpha) + dalpha * L2H) / (L1H * np.cos(alpha) + L2H)


def steady_radii(alpha, L1H, L2H):
    """Steady no-slip turning radii of the front and rear CGs, m (signed).

    ``R1 = (L1H cos a + L2H) / sin a``, ``R2 = (L2H cos a + L1H) / sin a``;
    positive for alpha > 0 (left turn); +inf at alpha = 0.
    """
    s = np.sin(alpha)
    c = np.cos(alpha)
    return turning_radius(L1H * c + L2H, s), turning_radius(L2H * c + L1H, s)


def steady_radius_ratio(alpha, L1H, L2H):
    """R1 / R2 in a steady no-slip turn: (L1H cos a + L2H) / (L2H cos a + L1H).

    Finite at alpha = 0 (ratio 1, the limit of both radii going to infinity).
    """
    c = np.cos(alpha)
    return (L1H * c + L2H) / (L2H * c + L1H)


def no_slip_track_speeds(v, alpha, L1H, L2H, B):
    """Belt speeds that roll every track without slip in a steady turn (Fig. 6).

    Parameters
    ----------
    v : float or array
        Front CG speed, m/s.
    alpha : float or array
        Articulation angle, rad.
    L1H, L2H, B : float
        Geometry, m.

    Returns
    -------
    v1_left, v1_right, v2_left, v2_right : float or array
        ``v_i - w B/2`` (left) and ``v_i + w B/2`` (right), m/s, with the common
        yaw rate ``w`` and the rear CG speed ``v2 = w R2``.
    """
    w = no_slip_yaw_rate(v, alpha, 0.0, L1H, L2H)
    v2 = v * np.cos(alpha) + w * L1H * np.sin(alpha)
    half = 0.5 * B * w
    return v - half, v + half, v2 - half, v2 + half


def road_wheel_positions(L, n):
    """Road-wheel positions x_k = L/2 - (k-1) L/(n-1), k = 1 (front) .. n, m."""
    return np.linspace(0.5 * L, -0.5 * L, int(n))
