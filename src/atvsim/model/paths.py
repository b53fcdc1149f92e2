"""Reference paths for path following: waypoints from a CSV file or from straight, arc and
clothoid segments.

A `ReferencePath` is a polyline of waypoints in the plane frame (m);
the followers of `atvsim.core.pathfollow` project onto it. Segments are
chained from a start pose: each begins where the previous one ends, with its
heading (no kinks). Curvature is positive turning left.
"""

from __future__ import annotations

import csv
import math
import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Union

import numpy as np

from .. import _validate as v
from ..core import pathfollow as pf
from ..errors import ConfigError
from ..io import write_text_atomic

__all__ = ["Straight", "Arc", "Clothoid", "Segment", "ReferencePath", "DEFAULT_SPACING", "path_from_dict"]

#: Default spacing of the waypoints sampled from segments, m.
DEFAULT_SPACING = 0.25
#: Gauss-Legendre nodes and weights on [0, 1] (8 points): the clothoid's position integrals.
_GL_X, _GL_W = np.polynomial.legendre.leggauss(8)
_GL_X = 0.5 * (_GL_X + 1.0)
_GL_W = 0.5 * _GL_W


@dataclass(frozen=True)
class Straight:
    """A straight segment of ``length`` m."""

    length: float

    def __post_init__(self) -> None:
        object.__setattr__(self, "length", v.real("straight length", self.length, gt=0, le=1e6, unit="m"))

    def curvature(self, s: np.ndarray) -> np.ndarray:
        """Curvature along the segment, 1/m."""
        return np.zeros_like(s)


@dataclass(frozen=True)
class Arc:
    """A circular arc of ``radius`` m turning by ``angle`` rad (> 0 left, < 0 right)."""

    radius: float
    angle: float

    def __post_init__(self) -> None:
        object.__setattr__(self, "radius", v.real("arc radius", self.radius, gt=0, le=1e6, unit="m"))
        a = v.real("arc angle", self.angle, ge=-100.0, le=100.0, unit="rad")
        if a == 0.0:
            raise ConfigError("arc angle = 0.0: must be non-zero (positive turns left, negative right)")
        object.__setattr__(self, "angle", a)

    @property
    def length(self) -> float:
        return self.radius * abs(self.angle)

    def curvature(self, s: np.ndarray) -> np.ndarray:
        return np.full_like(s, math.copysign(1.0 / self.radius, self.angle))


@dataclass(frozen=True)
class Clothoid:
    """A clothoid (Euler spiral) of ``length`` m whose curvature runs linearly from
    ``curvature_start`` to ``curvature_end`` (1/m, > 0 turning left)."""

    length: float
    curvature_start: float
    curvature_end: float

    def __post_init__(self) -> None:
        object.__setattr__(self, "length", v.real("clothoid length", self.length, gt=0, le=1e6, unit="m"))
        for name in ("curvature_start", "curvature_end"):
            object.__setattr__(self, name, v.real(f"clothoid {name}", getattr(self, name), ge=-100.0, le=100.0,
                                                  unit="1/m"))

    def curvature(self, s: np.ndarray) -> np.ndarray:
        return self.curvature_start + (self.curvature_end - self.curvature_start) * s / self.length


Segment = Union[Straight, Arc, Clothoid]


def _heading(seg: Segment, theta0: float, s: np.ndarray) -> np.ndarray:
    """Heading along a segment from its start heading, rad (curvature integrated exactly)."""
    if isinstance(seg, Straight):
        return np.full_like(s, theta0)
    if isinstance(seg, Arc):
        return theta0 + seg.curvature(s) * s
    k0, k1, L = seg.curvature_start, seg.curvature_end, seg.length
    return theta0 + k0 * s + (k1 - k0) * s * s / (2.0 * L)


def _sample(seg: Segment, x0: float, y0: float, th0: float, spacing: float) -> tuple[np.ndarray, np.ndarray, float]:
    """Waypoints of one segment after its start point, and its end heading."""
    n = max(1, math.ceil(seg.length / spacing))
    s = np.linspace(0.0, seg.length, n + 1)
    th = _heading(seg, th0, s)
    if isinstance(seg, Straight):
        x, y = x0 + s * math.cos(th0), y0 + s * math.sin(th0)
    elif isinstance(seg, Arc):
        k = math.copysign(1.0 / seg.radius, seg.angle)
        x = x0 + (np.sin(th) - math.sin(th0)) / k
        y = y0 - (np.cos(th) - math.cos(th0)) / k
    else:  # position = integral of (cos, sin)(heading): Gauss-Legendre on each sample interval
        ds = np.diff(s)
        nodes = s[:-1, None] + ds[:, None] * _GL_X[None, :]
        thn = _heading(seg, th0, nodes)
        x = x0 + np.concatenate([[0.0], np.cumsum((np.cos(thn) @ _GL_W) * ds)])
        y = y0 + np.concatenate([[0.0], np.cumsum((np.sin(thn) @ _GL_W) * ds)])
    return x[1:], y[1:], float(th[-1])


@dataclass(frozen=True, eq=False)
class ReferencePath:
    """A polyline path: waypoints ``x``, ``y`` in the plane frame, m.

    Parameters
    ----------
    x, y : array-like
        At least two waypoints; consecutive waypoints must differ; finite.
    name : str, optional

    Attributes
    ----------
    s : numpy.ndarray
        Cumulative arc length at each waypoint, m.
    """

    x: np.ndarray
    y: np.ndarray
    name: str = ""
    s: np.ndarray = field(init=False, repr=False)

    def __post_init__(self) -> None:
        x = np.asarray(self.x, dtype=float).ravel()
        y = np.asarray(self.y, dtype=float).ravel()
        if x.shape != y.shape:
            raise ConfigError(f"path: x has {x.size} waypoints, y has {y.size}; they must match")
        if x.size < 2:
            raise ConfigError(f"path: {x.size} waypoint(s); at least 2 are needed")
        bad = np.flatnonzero(~(np.isfinite(x) & np.isfinite(y)))
        if bad.size:
            raise ConfigError(f"path: waypoint {bad[0]} = ({x[bad[0]]!r}, {y[bad[0]]!r}) is not finite")
        same = np.flatnonzero((np.diff(x) == 0) & (np.diff(y) == 0))
        if same.size:
            raise ConfigError(f"path: waypoints {same[0]} and {same[0] + 1} coincide at ({x[same[0]]!r}, "
                              f"{y[same[0]]!r}); consecutive waypoints must differ")
        v.text("name", self.name)
        s = np.empty_like(x)
        pf.cumulative_length(x, y, s)
        object.__setattr__(self, "x", x)
        object.__setattr__(self, "y", y)
        object.__setattr__(self, "s", s)

    @property
    def length(self) -> float:
        """Total arc length, m."""
        return float(self.s[-1])

    @classmethod
    def from_segments(cls, segments: list[Segment] | tuple[Segment, ...], *, start: tuple[float, float] = (0.0, 0.0),
                      heading: float = 0.0, spacing: float = DEFAULT_SPACING, name: str = "") -> ReferencePath:
        """Chain segments from a start pose and sample them to waypoints.

        Parameters
        ----------
        segments : list or tuple of Segment
            `Straight`, `Arc` and `Clothoid` pieces, in order.
        start : (float, float), optional
            Start point, m.
        heading : float, optional
            Start heading, rad.
        spacing : float, optional
            Largest distance along the path between waypoints, m (each segment
            is split evenly).
        name : str, optional
        """
        if not segments:
            raise ConfigError("path: no segments given")
        for k, seg in enumerate(segments):
            if not isinstance(seg, (Straight, Arc, Clothoid)):
                raise ConfigError(f"path: segment {k} = {seg!r}: expected Straight, Arc or Clothoid")
        spacing = v.real("path spacing", spacing, gt=0, le=1e3, unit="m")
        x0 = v.real("path start x", start[0], unit="m")
        y0 = v.real("path start y", start[1], unit="m")
        th = v.real("path heading", heading, unit="rad")
        xs, ys = [np.array([x0])], [np.array([y0])]
        for seg in segments:
            x, y, th = _sample(seg, float(xs[-1][-1]), float(ys[-1][-1]), th, spacing)
            xs.append(x)
            ys.append(y)
        return cls(np.concatenate(xs), np.concatenate(ys), name=name)

    @classmethod
    def from_csv(cls, path: str | os.PathLike[str]) -> ReferencePath:
        """Read waypoints from a CSV file with columns ``x`` and ``y`` (or ``x_m``, ``y_m``), m."""
        from ..io import read_text

        p = Path(path)
        try:
            rows = list(csv.reader(read_text(p, what="CSV file").splitlines()))
        except ConfigError as exc:
            raise ConfigError(f"path file: cannot read {exc}") from None
        if not rows:
            raise ConfigError(f"path file {str(p)!r}: empty")
        head = [h.strip().lower() for h in rows[0]]
        cols = None
        for cx, cy in (("x", "y"), ("x_m", "y_m")):
            if cx in head and cy in head:
                cols = head.index(cx), head.index(cy)
        if cols is None:
            raise ConfigError(f"path file {str(p)!r}: the header (line 1) needs columns x and y (or x_m, y_m)")
        xs, ys = [], []
        for line, row in enumerate(rows[1:], start=2):
            if not row or all(not c.strip() for c in row):
                continue
            try:
                xs.append(float(row[cols[0]]))
                ys.append(float(row[cols[1]]))
            except (ValueError, IndexError):
                raise ConfigError(f"path file {str(p)!r}, line {line}: expected numbers in columns {cols[0] + 1} (x) "
                                  f"and {cols[1] + 1} (y)") from None
        try:
            return cls(np.array(xs), np.array(ys), name=p.stem)
        except ConfigError as exc:
            raise ConfigError(f"path file {str(p)!r}: {exc}") from None

    def to_csv(self, path: str | os.PathLike[str], *, force: bool = False) -> Path:
        """Write the waypoints as CSV (columns ``x_m, y_m``)."""
        lines = ["x_m,y_m", *(f"{a!r},{b!r}" for a, b in zip(self.x.tolist(), self.y.tolist()))]
        return write_text_atomic(path, "\n".join(lines) + "\n", force=force)

    def curvature(self) -> np.ndarray:
        """Discrete (Menger) curvature at each waypoint, 1/m."""
        k = np.empty_like(self.x)
        pf.path_curvature(self.x, self.y, k)
        return k


_SEGMENT_KEYS = {"straight": (Straight, ("length",)), "arc": (Arc, ("radius", "angle")),
                 "clothoid": (Clothoid, ("length", "curvature_start", "curvature_end"))}


def path_from_dict(data: object, *, where: str = "path") -> ReferencePath:
    """A path from a TOML table: ``file = "waypoints.csv"``, or ``segments = [...]`` chained from a start pose.

    Segments are tables ``{kind = "straight", length}``, ``{kind = "arc", radius, angle}`` or
    ``{kind = "clothoid", length, curvature_start, curvature_end}`` (m, rad, 1/m); optional
    ``start = [x, y]`` (m), ``heading`` (rad), ``spacing`` (m), ``name``.
    """
    if not isinstance(data, dict):
        raise ConfigError(f"{where}: expected a table with 'file' or 'segments', got {data!r}")
    if "file" in data:
        v.check_keys(where, data, {"file"})
        return ReferencePath.from_csv(v.text(f"{where}.file", data["file"]))
    v.check_keys(where, data, {"segments", "start", "heading", "spacing", "name"}, {"segments"})
    segs = data["segments"]
    if not isinstance(segs, list) or not segs:
        raise ConfigError(f"{where}.segments = {segs!r}: expected a non-empty list of segment tables")
    out: list[Segment] = []
    for k, seg in enumerate(segs):
        w = f"{where}.segments[{k}]"
        if not isinstance(seg, dict) or seg.get("kind") not in _SEGMENT_KEYS:
            kind = seg.get("kind") if isinstance(seg, dict) else seg
            raise ConfigError(f"{w}.kind = {kind!r}: expected one of {', '.join(_SEGMENT_KEYS)}")
        cls, keys = _SEGMENT_KEYS[seg["kind"]]
        v.check_keys(w, seg, {"kind", *keys}, set(keys))
        try:
            out.append(cls(*(seg[key] for key in keys)))
        except ConfigError as exc:
            raise ConfigError(f"{w}: {exc}") from None
    start = data.get("start", [0.0, 0.0])
    if not isinstance(start, (list, tuple)) or len(start) != 2:
        raise ConfigError(f"{where}.start = {start!r}: expected [x, y] in m")
    try:
        return ReferencePath.from_segments(out, start=(start[0], start[1]), heading=data.get("heading", 0.0),
                                           spacing=data.get("spacing", DEFAULT_SPACING),
                                           name=data.get("name", ""))
    except ConfigError as exc:
        raise ConfigError(f"{where}: {exc}") from None
