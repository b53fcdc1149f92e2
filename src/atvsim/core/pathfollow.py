"""Path-following geometry and the articulated pure-pursuit law (pure functions, SI).

A path is a polyline of waypoints ``xs, ys`` (flat float arrays, at least
two points, no two consecutive points equal) with the cumulative arc length
``s`` (`cumulative_length`). Headings are in the plane frame, yaw
counter-clockwise positive; a point to the left of the path direction has a
positive cross-track error.

The steering law (docs/slopes-hydraulics.md): pure pursuit for the front
unit's CG, whose steady no-slip turning radius is
``R1(alpha) = (L1H cos(alpha) + L2H) / sin(alpha)``. The lookahead point,
at arc length ``s_proj + L_d`` along the path, defines the circle through
the front CG, tangent to its heading, with curvature
``kappa = 2 y_L / (x_L^2 + y_L^2)`` (lookahead point in the front body frame);
the articulation angle follows from inverting R1 in closed form,
``alpha = atan(L1H kappa) + asin(L2H kappa / sqrt(1 + (L1H kappa)^2))``.

Scalar, allocation-free, numba-compilable; called from Python it is plain
Python.
"""

from __future__ import annotations

import math

from ._jit import inline


@inline
def wrap_angle(a):
    """Angle wrapped to (-pi, pi], rad."""
    return math.atan2(math.sin(a), math.cos(a))


@inline
def cumulative_length(xs, ys, s):
    """Fill ``s[k]`` with the arc length from waypoint 0 to waypoint k, m; returns the total length."""
    s[0] = 0.0
    for k in range(1, xs.shape[0]):
        s[k] = s[k - 1] + math.hypot(xs[k] - xs[k - 1], ys[k] - ys[k - 1])
    return s[xs.shape[0] - 1]


@inline
def _segment_projection(xs, ys, i, px, py, first, last):
    """Parameter t and squared distance of the projection of (px, py) on segment i.

    t is clipped to [0, 1] except before the first (t < 0 allowed) and after
    the last segment (t > 1 allowed): the path continues straight there.
    """
    dx = xs[i + 1] - xs[i]
    dy = ys[i + 1] - ys[i]
    t = ((px - xs[i]) * dx + (py - ys[i]) * dy) / (dx * dx + dy * dy)
    if t < 0.0 and not first:
        t = 0.0
    if t > 1.0 and not last:
        t = 1.0
    qx = xs[i] + t * dx
    qy = ys[i] + t * dy
    return t, (px - qx) * (px - qx) + (py - qy) * (py - qy)


@inline
def project(xs, ys, s, px, py, hint, window):
    """Closest point of the path to (px, py), searched over segments ``hint - 1 .. hint + window``.

    The search is monotone along the path: a follower passes its last segment
    index as ``hint`` and the projection cannot jump back or far ahead.

    Parameters
    ----------
    xs, ys, s : ndarray
        Waypoints (m) and their cumulative arc length (m).
    px, py : float
        The point, m.
    hint : int
        Segment index of the previous projection (0 at the start).
    window : int
        Number of segments searched ahead of ``hint``.

    Returns
    -------
    i : int
        Segment of the projection (the next ``hint``).
    s_proj : float
        Arc length of the projection, m (< 0 before the start, > total length after the end).
    cross_track : float
        Signed distance, m, positive with the point to the left of the path direction.
    path_heading : float
        Heading of the path at the projection (the segment's direction), rad.
    """
    nseg = xs.shape[0] - 1
    lo = max(hint - 1, 0)
    hi = min(hint + window, nseg - 1)
    best_i = lo
    best_t = 0.0
    best_d = 1e300
    for i in range(lo, hi + 1):
        t, d2 = _segment_projection(xs, ys, i, px, py, i == 0, i == nseg - 1)
        if d2 < best_d:
            best_d, best_i, best_t = d2, i, t
    dx = xs[best_i + 1] - xs[best_i]
    dy = ys[best_i + 1] - ys[best_i]
    seg = math.hypot(dx, dy)
    tx, ty = dx / seg, dy / seg
    qx = xs[best_i] + best_t * dx
    qy = ys[best_i] + best_t * dy
    e = tx * (py - qy) - ty * (px - qx)
    return best_i, s[best_i] + best_t * seg, e, math.atan2(ty, tx)


@inline
def heading_error(theta, path_heading):
    """Vehicle heading minus path heading, wrapped to (-pi, pi], rad (> 0: pointing left of the path)."""
    return wrap_angle(theta - path_heading)


@inline
def point_at(xs, ys, s, s_query, hint):
    """Point of the path at arc length ``s_query`` (extrapolated straight beyond both ends).

    Returns
    -------
    x, y : float
        m.
    i : int
        Its segment index (search forward from ``hint``).
    """
    nseg = xs.shape[0] - 1
    i = min(max(hint, 0), nseg - 1)
    while i > 0 and s_query < s[i]:
        i -= 1
    while i < nseg - 1 and s_query > s[i + 1]:
        i += 1
    seg = s[i + 1] - s[i]
    t = (s_query - s[i]) / seg
    return xs[i] + t * (xs[i + 1] - xs[i]), ys[i] + t * (ys[i + 1] - ys[i]), i


@inline
def pursuit_curvature(px, py, theta, lx, ly):
    """Curvature of the circle through (px, py), tangent to heading ``theta``, through (lx, ly), 1/m.

    ``2 y_L / (x_L^2 + y_L^2)`` with the lookahead point in the body frame
    (x forward, y left); positive turning left; 0 if the points coincide.
    """
    dx, dy = lx - px, ly - py
    c, s = math.cos(theta), math.sin(theta)
    xl = c * dx + s * dy
    yl = -s * dx + c * dy
    d2 = xl * xl + yl * yl
    if d2 == 0.0:
        return 0.0
    return 2.0 * yl / d2


@inline
def articulation_for_curvature(kappa, L1H, L2H):
    """Articulation angle whose steady no-slip front-CG path has curvature ``kappa`` (1/m), rad.

    Inverse of ``R1(alpha) = (L1H cos(alpha) + L2H) / sin(alpha)``:
    ``alpha = atan(L1H kappa) + asin(L2H kappa / sqrt(1 + (L1H kappa)^2))``,
    odd in kappa. For ``|L2H kappa| >= sqrt(1 + (L1H kappa)^2)`` (a radius
    below what any articulation reaches when L1H < L2H) the asin saturates at
    +-pi/2.
    """
    lk = L1H * kappa
    arg = L2H * kappa / math.sqrt(1.0 + lk * lk)
    arg = min(1.0, max(-1.0, arg))
    return math.atan(lk) + math.asin(arg)


@inline
def curvature_for_articulation(alpha, L1H, L2H):
    """Steady no-slip front-CG curvature ``sin(alpha) / (L1H cos(alpha) + L2H)``, 1/m (1/R1)."""
    return math.sin(alpha) / (L1H * math.cos(alpha) + L2H)


@inline
def lookahead_distance(speed, minimum, time_ahead):
    """Lookahead distance ``max(minimum, time_ahead |speed|)``, m."""
    return max(minimum, time_ahead * abs(speed))


@inline
def pure_pursuit(xs, ys, s, px, py, theta, speed, hint, window, ld_min, ld_time, L1H, L2H, alpha_max):
    """The articulated pure-pursuit law: one evaluation.

    Parameters
    ----------
    xs, ys, s : ndarray
        Path waypoints and arc length, m.
    px, py, theta : float
        Front CG position (m) and heading (rad).
    speed : float
        Front CG forward speed, m/s (sets the lookahead distance).
    hint, window : int
        Segment search start and width (`project`).
    ld_min, ld_time : float
        Lookahead distance ``max(ld_min, ld_time |speed|)``, m and s.
    L1H, L2H : float
        CG-to-joint distances, m.
    alpha_max : float
        Articulation limit, rad (the command is clipped to +-alpha_max).

    Returns
    -------
    alpha_cmd : float
        Commanded articulation angle, rad.
    i : int
        Segment of the projection (the next ``hint``).
    cross_track, heading_err, s_proj : float
        m, rad, m.
    """
    i, s_proj, e, ph = project(xs, ys, s, px, py, hint, window)
    ld = lookahead_distance(speed, ld_min, ld_time)
    lx, ly, _ = point_at(xs, ys, s, s_proj + ld, i)
    kappa = pursuit_curvature(px, py, theta, lx, ly)
    a = articulation_for_curvature(kappa, L1H, L2H)
    a = min(alpha_max, max(-alpha_max, a))
    return a, i, e, heading_error(theta, ph), s_proj


@inline
def path_curvature(xs, ys, k):
    """Discrete curvature at each waypoint (Menger: 4 area / product of the three sides), 1/m.

    Signed, positive turning left; the end points copy their neighbours.
    """
    n = xs.shape[0]
    for j in range(1, n - 1):
        ax, ay = xs[j] - xs[j - 1], ys[j] - ys[j - 1]
        bx, by = xs[j + 1] - xs[j], ys[j + 1] - ys[j]
        cx, cy = xs[j + 1] - xs[j - 1], ys[j + 1] - ys[j - 1]
        den = math.hypot(ax, ay) * math.hypot(bx, by) * math.hypot(cx, cy)
        k[j] = 2.0 * (ax * by - ay * bx) / den if den > 0.0 else 0.0
    if n > 2:
        k[0] = k[1]
        k[n - 1] = k[n - 2]
    else:
        k[0] = 0.0
        k[n - 1] = 0.0


@inline
def curvature_speed(kappa, v_max, a_lat):
    """Speed profile: ``min(v_max, sqrt(a_lat / |kappa|))``, m/s (``a_lat`` the lateral-acceleration limit)."""
    ak = abs(kappa)
    if ak * v_max * v_max <= a_lat:
        return v_max
    return math.sqrt(a_lat / ak)


@inline
def segment_at(s, s_query):
    """Index of the segment holding arc length ``s_query`` (0 before the start, the last after the end)."""
    nseg = s.shape[0] - 1
    lo, hi = 0, nseg
    while lo < hi:  # number of waypoints with s <= s_query (bisect_right), minus 1
        mid = (lo + hi) // 2
        if s_query < s[mid]:
            hi = mid
        else:
            lo = mid + 1
    return min(max(lo - 1, 0), nseg - 1)


@inline
def project_between(xs, ys, s, px, py, s_lo, s_hi):
    """`project` searched over the segments that overlap the arc-length window ``[s_lo, s_hi]``.

    A follower that carries an estimate ``s_hat`` of its arc length as a state
    passes ``s_hat -+ window``: the projection is a function of the state
    alone (no memory), unique on paths that come back near themselves (a
    circle driven several times) as long as the window is shorter than the
    distance along the path between the passes.

    Returns
    -------
    i : int
        Segment of the projection.
    s_proj, cross_track, path_heading : float
        m, m (+ left of the path), rad.
    """
    lo = segment_at(s, s_lo)
    hi = segment_at(s, s_hi)
    return project(xs, ys, s, px, py, lo + 1, hi - lo)


@inline
def value_at(s, vals, s_query):
    """Linear interpolation of the waypoint values ``vals`` at arc length ``s_query`` (held beyond the ends)."""
    n = s.shape[0]
    if s_query <= s[0]:
        return vals[0]
    if s_query >= s[n - 1]:
        return vals[n - 1]
    i = segment_at(s, s_query)
    t = (s_query - s[i]) / (s[i + 1] - s[i])
    return vals[i] + t * (vals[i + 1] - vals[i])
