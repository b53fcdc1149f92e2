"""A reviewer's read of a matplotlib figure, from the window extents of its artists (display pixels).

`problems(fig)` draws the figure on an Agg canvas and lists what a journal's reviewer would stop at:

- two texts that overlap: tick labels, axis labels, offset texts, titles, figure texts, texts in the
  axes and legends (a legend counts as one box), within one axes and across axes;
- a text outside the figure (cut off in the file);
- an axes with data whose x or y label is not ``quantity / unit`` (a twin axes may take its x label
  from the axes it shares x with; a colour bar needs its long axis labelled);
- a tick label in mixed form ``A x 10^B`` (e.g. ``6x10^0`` on a log axis) or an offset text
  (``1e5`` above an axis): scale the quantity into its unit instead;
- a legend that takes more than `LEGEND_AREA` of an axes it lies on;
- an axes with lines of several styles, one of which is in no legend of the figure (what is it?);
- a legend or a text over the drawn data of any axes (lines sampled every pixel along their drawn
  path, scatter and marker points): more than `DATA_PX` and `DATA_FRACTION` of the box's smaller side.

Units (`UNITS`): SI and the multiples the figures use. A unit with a space or a slash is written in
parentheses (``M / (N m)``, ``v / (m/s)``). Dimensionless quantities are written ``/ 1`` (ISO 80000-1:
the unit of a quantity of dimension one is the number one), or ``/ %``.
"""

from __future__ import annotations

import re
from typing import Any

import numpy as np

#: Units allowed after `` / `` in an axis label (inside parentheses when they hold a space or a slash).
UNITS = frozenset({"m", "mm", "km", "s", "rad", "deg", "m/s", "rad/s", "1/s", "N", "kN", "N m", "kN m", "Pa", "kPa",
                   "MPa", "W", "kW", "kg", "kg m^2", "1", "%", "frames"})
#: A legend or a text lies over data when more drawn data than `DATA_PX` pixels and than
#: `DATA_FRACTION` of its smaller side runs through its box (lines are sampled once per pixel).
DATA_PX = 3
DATA_FRACTION = 0.1
#: Largest share of an axes' area that a legend inside it may take.
LEGEND_AREA = 0.15
#: Overlap below this many pixels (in both directions) is not counted (anti-aliasing, rounding).
TOLERANCE_PX = 1.0
_MIXED = re.compile(r"\d(\.\d+)?\s*(\\times|\u00d7)\s*10")


def unit_of(label: str) -> str | None:
    """The unit of a ``quantity / unit`` label (None if the label has no `` / ``, or an empty side)."""
    label = " ".join(label.split())  # line breaks count as spaces
    if " / " not in label:
        return None
    quantity, unit = label.rsplit(" / ", 1)
    if not quantity.strip() or not unit.strip():
        return None
    return unit.strip()


def label_problem(label: str) -> str | None:
    """Why ``label`` is not ``quantity / unit`` (None if it is)."""
    unit = unit_of(label)
    if unit is None:
        return f"label {label!r} is not 'quantity / unit'"
    bare = unit[1:-1] if unit.startswith("(") and unit.endswith(")") else unit
    bare = bare.replace("$", "")
    if bare not in UNITS:
        return f"label {label!r}: unit {unit!r} is not one of {sorted(UNITS)}"
    if (" " in bare or "/" in bare) and not unit.startswith("("):
        return f"label {label!r}: a unit with a space or a slash goes in parentheses"
    return None


def _canvas(fig: Any) -> Any:
    if fig.canvas is None or not hasattr(fig.canvas, "get_renderer"):
        from matplotlib.backends.backend_agg import FigureCanvasAgg

        FigureCanvasAgg(fig)
    fig.canvas.draw()
    return fig.canvas.get_renderer()


def _shown(artist: Any) -> bool:
    return bool(artist is not None and artist.get_visible() and str(artist.get_text()).strip())


def _ticks(axis: Any) -> list[Any]:
    """The tick labels drawn: ticks inside the view interval (matplotlib's own selection)."""
    if not axis.get_visible():
        return []
    out = []
    for tick in axis._update_ticks():  # noqa: SLF001  (the ticks the axis draws; no public equivalent)
        out += [lab for lab in (tick.label1, tick.label2) if lab.get_visible() and lab.get_text()]
    return out


def _is_colorbar(ax: Any) -> bool:
    return getattr(ax, "_colorbar", None) is not None


def texts(fig: Any, renderer: Any = None) -> list[tuple[str, Any, Any]]:
    """Every text box of the figure: ``(kind, artist, bbox)``; a legend is one box (kind ``legend``)."""
    renderer = renderer or _canvas(fig)
    found: list[tuple[str, Any]] = []
    for ax in fig.axes:
        if not ax.get_visible():
            continue
        if ax.axison:
            for axis in (ax.xaxis, ax.yaxis):
                found += [("tick", lab) for lab in _ticks(axis)]
                found += [("axis label", axis.label), ("offset text", axis.get_offset_text())]
        found += [("title", t) for t in (ax.title, ax._left_title, ax._right_title)]  # noqa: SLF001
        found += [("text", t) for t in ax.texts]
        if ax.get_legend() is not None and ax.get_legend().get_visible():
            found.append(("legend", ax.get_legend()))
    found += [("figure text", t) for t in fig.texts]
    found += [("figure text", getattr(fig, k, None)) for k in ("_suptitle", "_supxlabel", "_supylabel")]
    found += [("legend", leg) for leg in fig.legends if leg.get_visible()]
    out, seen = [], set()
    for kind, art in found:
        if id(art) in seen or (kind != "legend" and not _shown(art)):
            continue
        seen.add(id(art))
        bb = art.get_window_extent(renderer)
        if bb.width > 0 and bb.height > 0:
            out.append((kind, art, bb))
    return out


def _describe(kind: str, art: Any) -> str:
    if kind == "legend":
        return "legend [" + ", ".join(t.get_text() for t in art.get_texts())[:60] + "]"
    return f"{kind} {str(art.get_text())[:50]!r}"


def _overlaps(boxes: list[tuple[str, Any, Any]]) -> list[str]:
    out = []
    ext = np.array([[b.x0, b.y0, b.x1, b.y1] for _, _, b in boxes])
    for i in range(len(boxes)):
        w = np.minimum(ext[i, 2], ext[i + 1:, 2]) - np.maximum(ext[i, 0], ext[i + 1:, 0])
        h = np.minimum(ext[i, 3], ext[i + 1:, 3]) - np.maximum(ext[i, 1], ext[i + 1:, 1])
        for j in np.nonzero((w > TOLERANCE_PX) & (h > TOLERANCE_PX))[0]:
            a, b = boxes[i], boxes[i + 1 + j]
            out.append(f"{_describe(a[0], a[1])} overlaps {_describe(b[0], b[1])}")
    return out


def _sample_line(line: Any) -> np.ndarray:
    """Display points along a drawn line: every pixel along its segments, or its markers."""
    xy = np.asarray(line.get_xydata(), dtype=float)
    if xy.size == 0:
        return np.zeros((0, 2))
    pts = line.get_transform().transform(xy)
    pts = pts[np.all(np.isfinite(pts), axis=1)]
    if line.get_linestyle() in ("None", "none", "", " ") or len(pts) < 2:
        return pts
    seg = np.diff(pts, axis=0)
    n = np.maximum(1, np.ceil(np.hypot(seg[:, 0], seg[:, 1])).astype(int))
    n = np.minimum(n, 5000)
    out = [pts[:1]]
    for p, d, k in zip(pts[:-1], seg, n):
        out.append(p + d * (np.arange(1, k + 1) / k)[:, None])
    return np.concatenate(out)


def data_points(ax: Any) -> np.ndarray:
    """Display points of the data drawn in ``ax`` (lines in data coordinates and scatter points), clipped to it."""
    bb = ax.get_window_extent()
    parts = []
    for line in ax.lines:
        if line.get_visible() and line.get_transform().contains_branch(ax.transData):
            parts.append(_sample_line(line))
    for coll in ax.collections:
        if coll.get_visible() and type(coll).__name__ == "PathCollection":  # scatter
            offs = np.asarray(coll.get_offsets(), dtype=float)
            if offs.size:
                parts.append(coll.get_offset_transform().transform(offs))
    if not parts:
        return np.zeros((0, 2))
    pts = np.concatenate(parts)
    keep = (pts[:, 0] >= bb.x0) & (pts[:, 0] <= bb.x1) & (pts[:, 1] >= bb.y0) & (pts[:, 1] <= bb.y1)
    return pts[keep]


def _covers(boxes: list[tuple[str, Any, Any]], fig: Any) -> list[str]:
    out = []
    data = [(ax, data_points(ax)) for ax in fig.axes if ax.get_visible()]
    for kind, art, bb in boxes:
        if kind not in ("legend", "text"):
            continue
        for ax, _ in data:
            ab = ax.get_window_extent()
            w = min(bb.x1, ab.x1) - max(bb.x0, ab.x0)
            h = min(bb.y1, ab.y1) - max(bb.y0, ab.y0)
            if kind == "legend" and w > 0 and h > 0 and w * h > LEGEND_AREA * ab.width * ab.height:
                out.append(f"{_describe(kind, art)} takes {100 * w * h / (ab.width * ab.height):.0f} % of the "
                           f"axes {ax.get_title() or ax.get_ylabel() or '(untitled)'!r}: put it outside")
        for ax, pts in data:
            if len(pts) == 0 or not bb.overlaps(ax.get_window_extent()):
                continue
            inside = (pts[:, 0] > bb.x0) & (pts[:, 0] < bb.x1) & (pts[:, 1] > bb.y0) & (pts[:, 1] < bb.y1)
            covered = int(np.sum(inside))  # about one point per pixel of drawn line
            if covered > max(DATA_PX, DATA_FRACTION * min(bb.width, bb.height)):
                out.append(f"{_describe(kind, art)} lies over the data of the axes "
                           f"{ax.get_title() or ax.get_ylabel() or '(untitled)'!r} ({covered} px of it)")
    return out


def _style(line: Any) -> tuple[str, str, str]:
    from matplotlib.colors import to_hex

    ls = line.get_linestyle()
    return (to_hex(line.get_color()), "" if ls in ("None", "none", "", " ") else ls, str(line.get_marker() or ""))


def _keys(fig: Any) -> list[str]:
    """Every line style of an axes with several styles appears in a legend of the figure.

    A style is keyed by an entry of its colour, line style and marker, or by two entries, one of its
    colour and one of its line style and marker (a legend of soils by colour and of curve kinds by style).
    """
    legends = [ax.get_legend() for ax in fig.axes if ax.get_legend() is not None] + list(fig.legends)
    keyed = {_style(h) for leg in legends for h in leg.legend_handles if hasattr(h, "get_marker")}
    colours = {k[0] for k in keyed}
    dashes = {k[1:] for k in keyed}
    out = []
    for ax in fig.axes:
        if not ax.get_visible():
            continue
        styles = {_style(ln) for ln in ax.lines if ln.get_visible() and len(ln.get_xydata())
                  and ln.get_transform().contains_branch(ax.transData)}
        loose = {k for k in styles if k not in keyed and not (k[0] in colours and k[1:] in dashes)}
        if len(styles) > 1 and loose:
            out.append(f"axes {ax.get_title() or ax.get_ylabel() or '(untitled)'!r}: {len(loose)} of its "
                       f"{len(styles)} line styles are in no legend")
    return out


def _has_data(ax: Any) -> bool:
    return bool(ax.lines or ax.collections or ax.images)


def _labels(fig: Any) -> list[str]:
    out = []
    for ax in fig.axes:
        if not (ax.get_visible() and ax.axison):
            continue
        if _is_colorbar(ax):
            long = ax.yaxis if ax.get_position().height >= ax.get_position().width else ax.xaxis
            why = label_problem(long.get_label_text())
            if why:
                out.append(f"colour bar: {why}")
            continue
        if not _has_data(ax):
            continue
        name = ax.get_title() or "(untitled axes)"
        for which, axis in (("x", ax.xaxis), ("y", ax.yaxis)):
            text = axis.get_label_text()
            if not text and which == "x":  # a twin: the x label of the axes it shares x with, at its place
                twins = [o for o in fig.axes if o is not ax and ax.get_shared_x_axes().joined(ax, o)
                         and np.allclose(o.get_position().bounds, ax.get_position().bounds)]
                text = next((o.get_xlabel() for o in twins if o.get_xlabel()), "")
            why = label_problem(text)
            if why:
                out.append(f"{name!r}, {which} axis: {why}")
    return out


def _ticks_form(fig: Any) -> list[str]:
    out = []
    for ax in fig.axes:
        if not (ax.get_visible() and ax.axison):
            continue
        for which, axis in (("x", ax.xaxis), ("y", ax.yaxis)):
            mixed = [lab.get_text() for lab in _ticks(axis) if _MIXED.search(lab.get_text())]
            if mixed:
                out.append(f"{ax.get_title() or ax.get_ylabel()!r}, {which} ticks in mixed form: {mixed[:3]}")
            off = axis.get_offset_text().get_text()
            if off.strip():
                out.append(f"{ax.get_title() or ax.get_ylabel()!r}, {which} axis offset text {off!r}: scale the unit")
    return out


def problems(fig: Any) -> list[str]:
    """What a reviewer would stop at in ``fig`` (an empty list: none of the checks above)."""
    renderer = _canvas(fig)
    boxes = texts(fig, renderer)
    out = _overlaps(boxes)
    fb = fig.bbox
    for kind, art, bb in boxes:
        if bb.x0 < fb.x0 - TOLERANCE_PX or bb.y0 < fb.y0 - TOLERANCE_PX or bb.x1 > fb.x1 + TOLERANCE_PX \
                or bb.y1 > fb.y1 + TOLERANCE_PX:
            out.append(f"{_describe(kind, art)} runs outside the figure")
    return out + _covers(boxes, fig) + _keys(fig) + _labels(fig) + _ticks_form(fig)
