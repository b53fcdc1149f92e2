"""Rut record of a time simulation on soil: where each track pressed how deep, and the cover check.

The forces of a run on `SoilGround` with ``ruts="follow"`` put the rear tracks in the front ruts
with a covered fraction of their width computed from the current motion
(`atvsim.core.terradyn.track_cover`): smooth in the state, so the implicit methods' Jacobians hold.
`rut_record` builds, after the run, the record of where the ruts really are, from the run's rows:

- a grid in the ground frame (cells of side ``cell``) holds, per cell, the deepest rut pressed there
  (as the cell's mean depth: the rut volume over the cell, m) and which track pressed it;
- every track's footprint (contact length x track width, centred on the track's centre line, at the
  unit's centre of gravity) is stamped at its track's sinkage output (``sinkage_1L`` ...: Bekker's
  sinkage under the mean pressure at the track's load). Between two poses it sweeps the convex hull
  of its two positions, cut to the annulus the rotation between them keeps; each cell takes the
  fraction of it that area covers from its signed distance into it (a linear ramp one cell wide
  across the edge: exact for edges along the grid, averaging out along an edge at any other angle);
- between two rows the states are interpolated (cubic Hermite in x1, y1, theta1 and alpha with their
  rates from the states, linear in the sinkages; the rear unit's pose follows from the joint's
  geometry) at sub-steps small enough that no footprint corner moves more than ``substep`` cells.

With the defaults, halving the cell or the sub-step moves the rut volume of the docs' run (the Fig. 7
ramp on dry sand) by less than 0.1 % (docs "Terramechanics", the rut record of a time simulation).

The record then checks the forces' assumption: at each row the share of each rear footprint lying
in the front ruts pressed so far, against the cover the core used at that row (its own function).
Before the run the vehicle is taken to have moved as at its first row (the body velocities held:
a straight line or a circle), which lays the front ruts the rear unit starts in; a run that starts
from rest has none. Where the two differ by more than ``tolerance`` the record says so in its notes
(``notes`` attribute), with the largest difference and how long it lasted.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from ..core import params as P
from ..core import terradyn as td
from ..errors import ConfigError

__all__ = ["TRACKS", "DEFAULT_CELL_FRACTION", "DEFAULT_SUBSTEP", "COVER_TOLERANCE", "rut_record", "plot_rut_map",
           "rut_volume", "rear_cover_check",
           "plot_rut_check", "rut_figure", "save_rut_record"]

#: The tracks in the order of the record's ``track`` index: front left, front right, rear left, rear right.
TRACKS = ("1L", "1R", "2L", "2R")
#: Default cell side as a fraction of the narrower track width (0.1: halving it moves the rut volume
#: of the docs' run by less than 0.1 %).
DEFAULT_CELL_FRACTION = 0.1
#: Default largest movement of a footprint corner between two stamps, in cells (halving it moves the rut
#: volume of the docs' run by less than 0.1 %).
DEFAULT_SUBSTEP = 1.0
#: Largest difference (fraction of the track width) between the record's share of a rear footprint in
#: the front ruts and the core's cover before the record notes it.
COVER_TOLERANCE = 0.05
#: Largest grid (cells) a record may allocate; a larger run needs a larger cell.
MAX_CELLS = 20_000_000
_CHUNK = 16  # sub-steps stamped at once


def _soil_params(model: Any) -> np.ndarray:
    """The model's parameter array; a `ConfigError` unless its terrain is a soil."""
    from ..model.terrain import SoilGround

    if model is None:
        raise ConfigError("rut_record: the result carries no model; pass model=")
    if not isinstance(model.terrain, SoilGround):
        raise ConfigError(f"rut_record: the terrain is {type(model.terrain).__name__}; a rut record needs "
                          "SoilGround (a soil terrain)")
    return np.asarray(model.params, dtype=float)


def _rows(result: Any) -> dict[str, np.ndarray]:
    """The states and sinkages a record needs, without rows after a stop (NaN)."""
    if getattr(result, "ntraces", 0):
        raise ConfigError("rut_record: the result is a batch; pick one run with result.trace(k)")
    names = ("x1", "y1", "theta1", "alpha", "v1x", "v1y", "w1", "alpha_rate")
    data = {n: np.asarray(result[n], dtype=float) for n in names}
    data.update({f"z{k}": np.asarray(result[f"sinkage_{k}"], dtype=float) for k in TRACKS})
    data["t"] = np.asarray(result.time, dtype=float)
    c, s = np.cos(data["theta1"]), np.sin(data["theta1"])
    data["dx1"] = data["v1x"] * c - data["v1y"] * s  # the front unit's velocity in the ground frame
    data["dy1"] = data["v1x"] * s + data["v1y"] * c
    keep = np.all(np.isfinite(np.vstack(list(data.values()))), axis=0)
    if keep.sum() < 2:
        raise ConfigError(f"rut_record: the result has {int(keep.sum())} finite rows; at least 2 are needed")
    return {n: v[keep] for n, v in data.items()}


def _hermite(y0: Any, y1: Any, d0: Any, d1: Any, h: float, s: np.ndarray) -> np.ndarray:
    """Cubic Hermite interpolant at the fractions ``s`` of an interval of length ``h``."""
    s2, s3 = s * s, s * s * s
    return ((2 * s3 - 3 * s2 + 1) * y0 + (s3 - 2 * s2 + s) * h * d0 + (-2 * s3 + 3 * s2) * y1
            + (s3 - s2) * h * d1)


def _front_pose(r: dict[str, np.ndarray], i: int, s: np.ndarray) -> tuple[np.ndarray, ...]:
    """(x1, y1, theta1, alpha) at the fractions ``s`` of the interval from row i to row i + 1."""
    h = r["t"][i + 1] - r["t"][i]
    out = []
    for q, dq in (("x1", "dx1"), ("y1", "dy1"), ("theta1", "w1"), ("alpha", "alpha_rate")):
        out.append(_hermite(r[q][i], r[q][i + 1], r[dq][i], r[dq][i + 1], h, s))
    return tuple(out)


def _tracks(p: np.ndarray, x1: Any, y1: Any, th1: Any, alpha: Any) -> list[tuple[Any, Any, Any, Any]]:
    """Centre (x, y) and heading (cos, sin) of the four tracks' footprints, in `TRACKS` order."""
    th2 = th1 - alpha
    c1, s1, c2, s2 = np.cos(th1), np.sin(th1), np.cos(th2), np.sin(th2)
    x2 = x1 - p[P.L1H] * c1 - p[P.L2H] * c2
    y2 = y1 - p[P.L1H] * s1 - p[P.L2H] * s2
    hb = 0.5 * p[P.B]
    return [(x1 - hb * s1, y1 + hb * c1, c1, s1), (x1 + hb * s1, y1 - hb * c1, c1, s1),
            (x2 - hb * s2, y2 + hb * c2, c2, s2), (x2 + hb * s2, y2 - hb * c2, c2, s2)]


def _sizes(p: np.ndarray) -> list[tuple[float, float]]:
    """(half length, half width) of the four footprints, m."""
    f = (0.5 * p[P.L1], 0.5 * p[P.TRACK_WIDTH1])
    r = (0.5 * p[P.L2], 0.5 * p[P.TRACK_WIDTH2])
    return [f, f, r, r]


class _Grid:
    """Cells of side ``cell`` (m) from (x0, y0); ``index`` maps coordinates to cell indices."""

    def __init__(self, x0: float, y0: float, nx: int, ny: int, cell: float) -> None:
        self.x0, self.y0, self.nx, self.ny, self.cell = x0, y0, nx, ny, cell
        self.xc = x0 + (np.arange(nx) + 0.5) * cell
        self.yc = y0 + (np.arange(ny) + 0.5) * cell

    def window(self, cx: np.ndarray, cy: np.ndarray, reach: float) -> tuple[slice, slice] | None:
        """Index slices (y, x) of the cells within ``reach`` of any of the centres; None if off the grid."""
        c = self.cell
        i0 = max(int(math.floor((np.min(cx) - reach - self.x0) / c)), 0)
        i1 = min(int(math.ceil((np.max(cx) + reach - self.x0) / c)) + 1, self.nx)
        j0 = max(int(math.floor((np.min(cy) - reach - self.y0) / c)), 0)
        j1 = min(int(math.ceil((np.max(cy) + reach - self.y0) / c)) + 1, self.ny)
        if i0 >= i1 or j0 >= j1:
            return None
        return slice(j0, j1), slice(i0, i1)

    def distance(self, fp: tuple[Any, ...], size: tuple[float, float], win: tuple[slice, slice]) -> np.ndarray:
        """Signed distance of each cell centre of ``win`` into the footprints ``fp`` (arrays over sub-steps).

        Positive inside, negative outside; in units of the cell's extent across an edge of the footprint's
        direction, ``cell (|cos| + |sin|)``, so that ``clip(0.5 + d, 0, 1)`` is the cell's covered fraction
        (exact for edges along the grid; the error averages out along an edge at any other angle).
        """
        cx, cy, tx, ty = (np.asarray(a, dtype=float)[:, None, None] for a in fp)
        dx = self.xc[win[1]][None, None, :] - cx
        dy = self.yc[win[0]][None, :, None] - cy
        h = self.cell * (np.abs(tx) + np.abs(ty))
        a = np.abs(dx * tx + dy * ty) - size[0]  # beyond the ends (> 0 outside)
        b = np.abs(dy * tx - dx * ty) - size[1]  # beyond the sides
        inside = np.minimum(-a, -b)
        outside = np.hypot(np.maximum(a, 0.0), np.maximum(b, 0.0))
        return np.where(inside > 0.0, inside, -outside) / h


    def sweep(self, fa: tuple[Any, ...], fb: tuple[Any, ...], size: tuple[float, float],
              win: tuple[slice, slice]) -> np.ndarray:
        """Signed distance (as `distance`) into the area a footprint sweeps from the poses ``fa`` to ``fb``.

        The area is the convex hull of the footprint at the two poses (exact for a translation; the
        sub-steps keep the rotation between them below a fraction of a cell): the intersection of the
        half-planes bounded by the first rectangle's edges (moved out to the second's corners) and by the lines
        joining corresponding corners
        (inside: the smallest distance to them; outside: the largest distance beyond one, a lower bound that
        is exact off the hull's edges).
        """
        ca, cb = _corners(fa, size), _corners(fb, size)  # (n, 4, 2)
        ta = np.stack([np.asarray(fa[2], float), np.asarray(fa[3], float)], axis=-1)  # (n, 2)
        tb = np.stack([np.asarray(fb[2], float), np.asarray(fb[3], float)], axis=-1)
        d = cb - ca
        ln = np.hypot(d[..., 0], d[..., 1])
        safe = np.where(ln > 0.0, ln, 1.0)
        bridge = np.where((ln > 0.0)[..., None], np.stack([-d[..., 1], d[..., 0]], axis=-1) / safe[..., None],
                          ta[:, None, :])
        edges = [ta, -ta, _perp(ta), -_perp(ta)]  # the next pair's bounds the end pose's edges
        normals = np.concatenate([np.stack(edges, axis=1), bridge, -bridge], axis=1)  # (n, 12, 2)
        pts = np.concatenate([ca, cb], axis=1)  # (n, 8, 2)
        off = np.max(np.einsum("npi,nji->njp", pts, normals), axis=2)  # (n, 16)
        xs = self.xc[win[1]][None, None, :]
        ys = self.yc[win[0]][None, :, None]
        beyond = np.full((len(off), win[0].stop - win[0].start, win[1].stop - win[1].start), -np.inf)
        for j in range(normals.shape[1]):  # the two terms are small (n, 1, nx) and (n, ny, 1) arrays
            along_x = normals[:, j, 0][:, None, None] * xs
            along_y = normals[:, j, 1][:, None, None] * ys - off[:, j][:, None, None]
            np.maximum(beyond, along_x + along_y, out=beyond)
        inside = -beyond
        rot = _rotation(fa, fb, ca)
        if rot is not None:  # a rotation about O keeps every radius: the swept area lies in the annulus
            ox, oy, rmin, rmax = (a[:, None, None] for a in rot)
            rr = np.hypot(xs - ox, ys - oy)
            np.minimum(inside, np.minimum(rr - rmin, rmax - rr), out=inside)
        h = self.cell * (np.abs(ta[:, 0]) + np.abs(ta[:, 1]))[:, None, None]
        return inside / h


def _rotation(fa: tuple[Any, ...], fb: tuple[Any, ...], ca: np.ndarray) -> tuple[np.ndarray, ...] | None:
    """Centre (x, y) of the rotation from the poses ``fa`` to ``fb`` and the radii (min, max) of the
    footprint ``fa`` (corners ``ca``) about it; None if no pair turns. A pair that does not turn gets
    radii that exclude nothing."""
    turn = np.arctan2(fa[2] * fb[3] - fa[3] * fb[2], fa[2] * fb[2] + fa[3] * fb[3])
    ok = np.abs(turn) > 1e-9
    if not ok.any():
        return None
    dx, dy = fb[0] - fa[0], fb[1] - fa[1]
    half = np.where(ok, np.tan(0.5 * turn), 1.0)
    k = np.where(ok, 0.5 / half, 0.0)  # O = midpoint + k (-dy, dx)
    ox, oy = 0.5 * (fa[0] + fb[0]) - k * dy, 0.5 * (fa[1] + fb[1]) + k * dx
    rc = np.hypot(ca[..., 0] - ox[:, None], ca[..., 1] - oy[:, None])
    rmax = rc.max(axis=1)
    # nearest point of the rectangle to O: O in the footprint's axes, clamped to it
    ux, uy = ox - fa[0], oy - fa[1]
    a, b = ux * fa[2] + uy * fa[3], -ux * fa[3] + uy * fa[2]
    hl = 0.5 * np.hypot(ca[:, 0, 0] - ca[:, 3, 0], ca[:, 0, 1] - ca[:, 3, 1])
    hw = 0.5 * np.hypot(ca[:, 0, 0] - ca[:, 1, 0], ca[:, 0, 1] - ca[:, 1, 1])
    rmin = np.hypot(a - np.clip(a, -hl, hl), b - np.clip(b, -hw, hw))
    big = np.inf
    return ox, oy, np.where(ok, rmin, -big), np.where(ok, rmax, big)


def _perp(t: np.ndarray) -> np.ndarray:
    """The unit vectors ``t`` turned by +90 degrees."""
    return np.stack([-t[..., 1], t[..., 0]], axis=-1)


def _corners(fp: tuple[Any, ...], size: tuple[float, float]) -> np.ndarray:
    """Corners (n, 4, 2) of the footprints ``fp`` (centre x, y and heading cos, sin arrays over n poses)."""
    cx, cy, tx, ty = (np.asarray(a, dtype=float)[:, None] for a in fp)
    su = np.array([1.0, 1.0, -1.0, -1.0])[None, :] * size[0]
    sw = np.array([1.0, -1.0, -1.0, 1.0])[None, :] * size[1]
    return np.stack([cx + su * tx - sw * ty, cy + su * ty + sw * tx], axis=-1)

def _covered(d: np.ndarray) -> np.ndarray:
    """Covered fraction of a cell from its signed distance into a footprint or a rut (`_Grid.distance`)."""
    return np.clip(0.5 + d, 0.0, 1.0)


def _grid(p: np.ndarray, r: dict[str, np.ndarray], cell: float) -> _Grid:
    """The grid that holds every footprint at every row, with a margin."""
    xs, ys = [], []
    for (cx, cy, _, _), (hl, hw) in zip(_tracks(p, r["x1"], r["y1"], r["theta1"], r["alpha"]), _sizes(p)):
        reach = math.hypot(hl, hw)
        xs += [np.min(cx) - reach, np.max(cx) + reach]
        ys += [np.min(cy) - reach, np.max(cy) + reach]
    pad = 4 * cell
    x0, y0 = min(xs) - pad, min(ys) - pad
    nx, ny = int(math.ceil((max(xs) + pad - x0) / cell)), int(math.ceil((max(ys) + pad - y0) / cell))
    if nx * ny > MAX_CELLS:
        raise ConfigError(f"rut_record: cell = {cell:g} m gives a grid of {nx} x {ny} cells; at most {MAX_CELLS} "
                          f"are allowed (a cell of at least {cell * math.sqrt(nx * ny / MAX_CELLS):.3g} m)")
    return _Grid(x0, y0, nx, ny, cell)


def _approach(p: np.ndarray, r: dict[str, np.ndarray], grid: _Grid, substep: float) -> list[tuple[Any, ...]]:
    """Front footprints before the run: the first row's body velocities held back over the vehicle's length."""
    vx, vy, w = r["v1x"][0], r["v1y"][0], r["w1"][0]
    if vx <= 0.0:
        return []
    back = p[P.L1H] + p[P.L2H] + p[P.L1] + p[P.L2]
    reach = math.hypot(0.5 * p[P.L1], 0.5 * p[P.TRACK_WIDTH1])
    n = int(math.ceil(back * (1.0 + abs(w) / math.hypot(vx, vy) * reach) / (substep * grid.cell))) + 1
    tau = -np.linspace(0.0, back / math.hypot(vx, vy), n)
    a = w * tau
    si = tau * np.sinc(a / math.pi)  # sin(w tau) / w
    co = tau * np.sin(0.5 * a) * np.sinc(a / (2 * math.pi))  # (1 - cos(w tau)) / w
    th0 = r["theta1"][0]
    lx, ly = si * vx - co * vy, co * vx + si * vy
    x1 = r["x1"][0] + math.cos(th0) * lx - math.sin(th0) * ly
    y1 = r["y1"][0] + math.sin(th0) * lx + math.cos(th0) * ly
    return _tracks(p, x1, y1, th0 + a, np.full(n, r["alpha"][0]))[:2]


def _substeps(p: np.ndarray, r: dict[str, np.ndarray], i: int, cell: float, substep: float) -> int:
    """Sub-steps of the interval from row i so that no footprint corner moves more than ``substep`` cells."""
    reach = max(math.hypot(hl, hw) for hl, hw in _sizes(p))
    move = 0.0
    a = _tracks(p, r["x1"][i], r["y1"][i], r["theta1"][i], r["alpha"][i])
    b = _tracks(p, r["x1"][i + 1], r["y1"][i + 1], r["theta1"][i + 1], r["alpha"][i + 1])
    for k in range(4):
        turn = abs(math.atan2(a[k][2] * b[k][3] - a[k][3] * b[k][2], a[k][2] * b[k][2] + a[k][3] * b[k][3]))
        move = max(move, math.hypot(b[k][0] - a[k][0], b[k][1] - a[k][1]) + turn * reach)
    return max(int(math.ceil(move / (substep * cell))), 1)


class _Record:
    """The layers a record fills, per track: the signed distance into its rut (the largest over its stamps,
    that of the union of its footprints) and the deepest sinkage it pressed; the front ruts' distance."""

    def __init__(self, p: np.ndarray, grid: _Grid) -> None:
        self.p, self.grid, self.sizes = p, grid, _sizes(p)
        self.dist = np.full((4, grid.ny, grid.nx), -1.0)
        self.zmax = np.zeros((4, grid.ny, grid.nx))
        self.front = np.full((grid.ny, grid.nx), -1.0)  # into a front rut, with the approach
        self.reach = [math.hypot(hl, hw) for hl, hw in self.sizes]

    def stamp(self, k: int, fp: tuple[Any, ...], z: np.ndarray | None) -> None:
        """Stamp the area track k's footprint sweeps through the poses ``fp`` (arrays over a sequence of
        poses, each joined to the next) at the depths ``z`` (m, per pose; None: the front layer only)."""
        fp = tuple(np.atleast_1d(np.asarray(a, dtype=float)) for a in fp)
        n = len(fp[0])
        if n == 1:
            fp = tuple(np.repeat(a, 2) for a in fp)
            z = None if z is None else np.repeat(np.atleast_1d(z), 2)
            n = 2
        for j in range(0, n - 1, _CHUNK):
            fa = tuple(a[j:j + _CHUNK] for a in fp)
            fb = tuple(a[j + 1:j + 1 + _CHUNK] for a in fp)
            fa = tuple(a[:len(fb[0])] for a in fa)
            win = self.grid.window(np.concatenate([fa[0], fb[0]]), np.concatenate([fa[1], fb[1]]), self.reach[k])
            if win is None:
                continue
            d = self.grid.sweep(fa, fb, self.sizes[k], win)
            if k < 2:
                np.maximum(self.front[win], d.max(axis=0), out=self.front[win])
            if z is not None:
                zp = np.asarray(z, dtype=float)
                zpair = np.maximum(zp[j:j + len(fb[0])], zp[j + 1:j + 1 + len(fb[0])])
                zz = np.where(d > -0.5, zpair[:, None, None], 0.0)
                np.maximum(self.dist[k][win], d.max(axis=0), out=self.dist[k][win])
                np.maximum(self.zmax[k][win], zz.max(axis=0), out=self.zmax[k][win])

    def depth(self) -> tuple[np.ndarray, np.ndarray]:
        """The cell-mean depth of the deepest ruts (ny, nx), m, and the track that pressed most of it (-1: none).

        In a cell covered by several ruts the deeper covers its fraction and each shallower one only the
        part of its fraction beyond the deeper ones' (the ruts' edges nest: an edge of the rear rut inside the
        front rut leaves the rest of the cell at the front rut's depth). Equal depths count for the front.
        """
        cover = _covered(self.dist)
        order = np.argsort(-self.zmax, axis=0, kind="stable")  # deepest first; the front first among equals
        z = np.take_along_axis(self.zmax, order, axis=0)
        f = np.take_along_axis(cover, order, axis=0)
        gain = np.diff(np.maximum.accumulate(f, axis=0), axis=0, prepend=0.0)
        part = z * gain
        best = np.take_along_axis(order, np.argmax(part, axis=0)[None], axis=0)[0].astype(np.int8)
        depth = part.sum(axis=0)
        best[depth <= 0.0] = -1
        return depth, best

    def share(self, k: int, fp: tuple[float, ...]) -> float:
        """Share of track k's footprint ``fp`` lying in the front ruts stamped so far."""
        win = self.grid.window(np.array([fp[0]]), np.array([fp[1]]), self.reach[k])
        if win is None:
            return 0.0
        wt = _covered(self.grid.distance(tuple(np.array([a]) for a in fp), self.sizes[k], win)[0])
        total = wt.sum()
        return float(np.minimum(wt, _covered(self.front[win])).sum() / total) if total > 0.0 else 0.0


def _core_cover(p: np.ndarray, r: dict[str, np.ndarray], i: int) -> tuple[float, float]:
    """The covered fractions of the rear left and right tracks that the forces used at row i."""
    args = (r["v1x"][i], r["v1y"][i], r["w1"][i], r["alpha"][i])
    return td.track_cover(p, 1, 1.0, *args), td.track_cover(p, 1, -1.0, *args)


def _fill(p: np.ndarray, r: dict[str, np.ndarray], grid: _Grid, substep: float) -> tuple[_Record, np.ndarray, int]:
    """Stamp the run into a record; return it, the rear shares at each row (nt, 2) and the stamps per track."""
    rec = _Record(p, grid)
    for k, fp in enumerate(_approach(p, r, grid, substep)):
        rec.stamp(k, fp, None)
    nt = r["t"].size
    shares = np.zeros((nt, 2))
    first = _tracks(p, r["x1"][0], r["y1"][0], r["theta1"][0], r["alpha"][0])
    for k in range(4):
        rec.stamp(k, tuple(np.array([a]) for a in first[k]), np.array([r[f"z{TRACKS[k]}"][0]]))
    shares[0] = [rec.share(2, first[2]), rec.share(3, first[3])]
    stamps = 1
    for i in range(nt - 1):
        if r["t"][i + 1] <= r["t"][i]:
            shares[i + 1] = shares[i]
            continue
        n = _substeps(p, r, i, grid.cell, substep)
        s = np.arange(0, n + 1) / n
        fps = _tracks(p, *_front_pose(r, i, s))
        for k in range(4):
            zk = r[f"z{TRACKS[k]}"]
            rec.stamp(k, fps[k], zk[i] + s * (zk[i + 1] - zk[i]))
        end = [tuple(float(np.asarray(a)[-1]) for a in fps[k]) for k in (2, 3)]
        shares[i + 1] = [rec.share(2, end[0]), rec.share(3, end[1])]
        stamps += n
    return rec, shares, stamps


def rear_cover_check(shares: np.ndarray, covers: np.ndarray, time: np.ndarray,
                     tolerance: float = COVER_TOLERANCE) -> tuple[float, float, str]:
    """Compare the record's rear shares with the core's covers (arrays (nt, 2): rear left, rear right).

    Returns
    -------
    largest : float
        The largest ``|share - cover|`` over the rows and the two rear tracks, -.
    duration : float
        How long (s) it exceeded ``tolerance``: the sum of the row intervals ending at a row beyond it.
    note : str
        ``""`` within ``tolerance`` at every row; else one sentence with the largest difference, its track
        and time, and how long and between which times it was beyond the tolerance.
    """
    diff = np.abs(np.asarray(shares) - np.asarray(covers))
    largest = float(diff.max()) if diff.size else 0.0
    over = np.any(diff > tolerance, axis=1)
    if not over.any():
        return largest, 0.0, ""
    dt = np.diff(time, prepend=time[0])
    duration = float(dt[over].sum())
    i, k = np.unravel_index(int(np.argmax(diff)), diff.shape)
    t_over = time[over]
    note = (f"rear cover: the share of the rear footprints in the front ruts (record) differs from the cover the "
            f"forces used (from the current motion) by up to {largest:.3g} (track {TRACKS[2 + k]} at t = "
            f"{time[i]:.4g} s, share {shares[i, k]:.3g}, cover {covers[i, k]:.3g}); beyond {tolerance:g} over "
            f"{duration:.4g} s of the run, between t = {t_over[0]:.4g} and {t_over[-1]:.4g} s")
    return largest, duration, note


def rut_record(result: Any, model: Any = None, *, cell: float | None = None, substep: float = DEFAULT_SUBSTEP,
               tolerance: float = COVER_TOLERANCE) -> Any:
    """The rut record of a time simulation on soil: a rut map and the check of the rear tracks' cover.

    Parameters
    ----------
    result : TimeResponse
        One run (not a batch) of a model on `SoilGround`.
    model : Model, optional
        The model that was run (default ``result.model``).
    cell : float, optional
        Side of the grid's square cells, m, > 0 (default `DEFAULT_CELL_FRACTION` times the narrower
        track width: halving it moves the rut volume by less than 0.1 %).
    substep : float, optional
        Largest movement of a footprint corner between two stamps, in cells, > 0 and <= 4 (default `DEFAULT_SUBSTEP`).
    tolerance : float, optional
        Largest difference between a rear footprint's share in the front ruts and the core's cover
        (fractions of the width, -) before the record notes it (default 0.05).

    Returns
    -------
    xarray.Dataset
        ``depth`` (y, x), m: the deepest rut pressed in each cell, as the cell's mean depth (the rut
        volume over the cell's area; 0 where no track pressed); ``track_index`` (y, x): the track that
        pressed it (0..3 in `TRACKS` order, -1 none); per row (``time``, s) ``share_2L``, ``share_2R``
        (the record's share of each rear footprint in the front ruts, -) and ``cover_2L``, ``cover_2R``
        (the cover the forces used, -). Attributes: ``cell_m``, ``substep_cells``, ``tolerance``,
        ``rut_volume_m3``, ``max_cover_difference``, ``cover_difference_duration_s``, ``stamps`` and
        ``notes`` (``""``, or what the check found).

    Raises
    ------
    ConfigError
        The terrain is not a soil, the result is a batch, or a parameter is out of range.
    """
    import xarray as xr

    model = result.model if model is None else model
    p = _soil_params(model)
    width = min(p[P.TRACK_WIDTH1], p[P.TRACK_WIDTH2])
    cell = DEFAULT_CELL_FRACTION * width if cell is None else cell
    if not (isinstance(cell, (int, float)) and math.isfinite(cell) and 0.0 < cell <= width):
        raise ConfigError(f"rut_record: cell = {cell!r} m; allowed: > 0 and <= the track width {width:g} m")
    if not (isinstance(substep, (int, float)) and 0.0 < substep <= 4.0):
        raise ConfigError(f"rut_record: substep = {substep!r} cells; allowed: > 0 and <= 4")
    if not (isinstance(tolerance, (int, float)) and 0.0 <= tolerance <= 1.0):
        raise ConfigError(f"rut_record: tolerance = {tolerance!r}; allowed: 0 to 1")
    r = _rows(result)
    grid = _grid(p, r, float(cell))
    rec, shares, stamps = _fill(p, r, grid, float(substep))
    covers = np.array([_core_cover(p, r, i) for i in range(r["t"].size)])
    terrain = model.terrain
    if terrain.ruts != "follow" or terrain.passes != 1:
        where = "on fresh soil" if terrain.ruts != "follow" else "in the ruts of earlier passes"
        largest, duration = float("nan"), float("nan")
        note = (f"rear cover not checked: the forces put the rear tracks {where} (ruts = {terrain.ruts!r}, "
                f"passes = {terrain.passes})")
    else:
        largest, duration, note = rear_cover_check(shares, covers, r["t"], tolerance)
    depth, best = rec.depth()
    cells = grid.cell * grid.cell
    ds = xr.Dataset(
        {"depth": (("y", "x"), depth, {"units": "m", "long_name": "rut depth (cell mean, deepest track)"}),
         "track_index": (("y", "x"), best, {"long_name": "track that pressed the rut: " + ", ".join(
             f"{k} {t}" for k, t in enumerate(TRACKS)) + ", -1 none"}),
         **{f"share_{t}": ("time", shares[:, k], {"units": "1", "long_name": f"share of track {t}'s footprint "
                                                  "in the front ruts (record)"}) for k, t in enumerate(TRACKS[2:])},
         **{f"cover_{t}": ("time", covers[:, k], {"units": "1", "long_name": f"covered fraction of track {t} "
                                                  "that the forces used"}) for k, t in enumerate(TRACKS[2:])}},
        coords={"x": ("x", grid.xc, {"units": "m"}), "y": ("y", grid.yc, {"units": "m"}),
                "time": ("time", r["t"], {"units": "s"})},
        attrs={"title": "rut record", "tracks": ", ".join(TRACKS), "cell_m": grid.cell,
               "substep_cells": float(substep), "tolerance": float(tolerance),
               "rut_volume_m3": float(depth.sum() * cells), "max_cover_difference": largest,
               "cover_difference_duration_s": duration, "stamps": int(stamps), "notes": note})
    return ds


def rut_volume(record: Any) -> float:
    """The rut volume of a record, m^3: the sum over the cells of depth times cell area."""
    return float(record["depth"].values.sum() * record.attrs["cell_m"] ** 2)


def plot_rut_map(record: Any, ax: Any = None, *, cmap: str = "viridis") -> Any:
    """Draw a record's rut map: the depth (mm) over the ground, with a colour bar.

    Parameters
    ----------
    record : xarray.Dataset
        A `rut_record`.
    ax : matplotlib.axes.Axes, optional
        Drawn on if given; otherwise a new figure (`atvsim.plot.new_figure`).
    cmap : str, optional
        Matplotlib colour map of the depth (unpressed cells are left blank).

    Returns
    -------
    matplotlib.axes.Axes
    """
    if ax is None:
        from ..plot import new_figure

        _, ax = new_figure(figsize=(7.0, 4.5))
    depth = np.ma.masked_less_equal(1e3 * record["depth"].values, 0.0)
    gx, gy = record["x"].values, record["y"].values  # the cell centres
    c = record.attrs["cell_m"]
    img = ax.imshow(depth, origin="lower", extent=(gx.min() - c / 2, gx.max() + c / 2, gy.min() - c / 2,
                                                   gy.max() + c / 2),
                    cmap=cmap, interpolation="nearest", vmin=0.0)
    cax = ax.inset_axes((1.03, 0.0, 0.035, 1.0))  # beside the map's own box, whatever its aspect
    ax.figure.colorbar(img, cax=cax, label="rut depth / mm")
    ax.set_xlabel("x / m")
    ax.set_ylabel("y / m")
    ax.set_aspect("equal")
    return ax


def plot_rut_check(record: Any, ax: Any = None) -> Any:
    """Draw a record's cover check: each rear footprint's share in the front ruts and the core's cover over time."""
    if ax is None:
        from ..plot import new_figure

        _, ax = new_figure(figsize=(7.0, 3.0))
    from ..plot import legend_outside

    t = record["time"].values
    for k, (track, color) in enumerate((("2L", "C0"), ("2R", "C1"))):
        ax.plot(t, record[f"share_{track}"].values, "-", color=color, label=f"{track}: share in the front ruts")
        ax.plot(t, record[f"cover_{track}"].values, "--", color=color, label=f"{track}: cover of the forces")
    ax.set_xlabel("t / s")
    ax.set_ylabel("rear track in the ruts / 1")
    ax.set_ylim(-0.05, 1.05)
    ax.grid(True, lw=0.3)
    legend_outside(ax)
    return ax


def rut_figure(record: Any) -> Any:
    """A figure of a record: the rut map (`plot_rut_map`) above the cover check (`plot_rut_check`)."""
    from ..plot import new_figure

    fig, axes = new_figure(2, 1, figsize=(7.5, 7.5))
    plot_rut_map(record, ax=axes[0])
    plot_rut_check(record, ax=axes[1])
    return fig

def save_rut_record(record: Any, path: Any, *, force: bool = True) -> Any:
    """Write a record as netCDF (``.nc``, the whole dataset) or CSV (``.csv``: x_m, y_m, depth_m, track of
    every pressed cell) atomically (``force=False`` refuses to overwrite)."""
    from pathlib import Path

    from ..io import atomic_write, write_bytes_atomic

    suffix = Path(path).suffix.lower()
    if suffix == ".nc":
        return write_bytes_atomic(path, record.to_netcdf(), force=force)
    if suffix == ".csv":
        d = record["depth"].values
        j, i = np.nonzero(d > 0.0)
        names = np.array([*TRACKS, ""])[record["track_index"].values[j, i]]
        rows = "".join(f"{x:.6g},{y:.6g},{z:.6g},{n}\n" for x, y, z, n in
                       zip(record["x"].values[i], record["y"].values[j], d[j, i], names))
        data = ("x_m,y_m,depth_m,track\n" + rows).encode()
        return atomic_write(path, lambda fh: fh.write(data), force=force)
    raise ConfigError(f"rut record output {str(path)!r}: unknown format {suffix!r}; use .nc or .csv")
