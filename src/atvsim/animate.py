"""Animation of a dynamic run: both units to scale with their tracks, the joint and the path (GIF or MP4).

`animate(result, "run.gif")` draws, per frame, each unit as its body between
the tracks and its two tracks (rectangles of the contact length by the track
width, centred on the unit's CG at +-B/2), the articulation joint, the
articulation angle (an arc between the two unit axes, and its value), the
path the two CGs have traced so far, and the time and forward speed.

The tracks are drawn to scale with the vehicle's track widths (``track_width`` of each unit,
b1 and b2); a vehicle without them has its tracks drawn `TRACK_WIDTH_FRACTION` of the gauge
wide, and the key says so (``track_width=`` overrides both, m). The time, speed and angle sit in a
strip above the map, the key (units, tracks, joint, paths, grid spacing) in a strip below it, so
no text runs over the paths. `snapshot` draws one frame as a Figure (for a paper or a check).

Frames are spaced ``speedup / fps`` seconds of simulated time apart; by
default ``speedup`` is chosen so that the whole run takes at most
`MAX_FRAMES` frames (a 50 s run: 150 frames at 15 frames/s, 5x speed).
GIF is written with Pillow (matplotlib's PillowWriter); MP4 (H.264) with the
ffmpeg binary shipped by imageio-ffmpeg (extra ``atvsim[interop]``). No
display is needed (the Agg canvas).
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from . import _validate as v
from .errors import ConfigError
from .io import check_writable

__all__ = ["animate", "snapshot", "AnimationInfo", "TRACK_WIDTH_FRACTION", "MAX_FRAMES", "FRONT_COLOR", "REAR_COLOR",
           "TRACK_COLOR", "unit_outline"]

#: Drawn track width as a fraction of the gauge B, for a vehicle without track widths.
TRACK_WIDTH_FRACTION = 0.25
#: Largest number of frames chosen by default (``speedup`` grows to fit the run).
MAX_FRAMES = 150
#: Most frames an animation may have: every frame is held in memory until the file is written (640 x 480
#: pixels: 0.9 MB a frame, 0.9 GB for 1000 frames).
FRAME_LIMIT = 1000
#: Body colours of the front and rear unit, and of the tracks (RGB hex).
FRONT_COLOR = "#1f77b4"
REAR_COLOR = "#d62728"
TRACK_COLOR = "#404040"

_NEEDED = ("t_s", "x1_m", "y1_m", "theta1_rad", "alpha_rad", "x2_m", "y2_m", "theta2_rad", "v1x_m_s")


@dataclass(frozen=True)
class AnimationInfo:
    """What `animate` wrote.

    Attributes
    ----------
    path : pathlib.Path
    frames : int
        Number of frames.
    fps : float
        Frames per second of the file.
    size : tuple of int
        (width, height) in pixels.
    speedup : float
        Simulated seconds per second of animation.
    times : numpy.ndarray
        Simulated time of each frame, s.
    views : numpy.ndarray (frames, 4)
        Axes limits of each frame (xmin, xmax, ymin, ymax), m.
    axes_box : tuple of float
        The map axes' extent in pixels (left, bottom, width, height), origin at the bottom left
        (the strips above and below it hold the text and the key).
    track_width : tuple of float
        Drawn track widths (front, rear), m.
    """

    path: Path
    frames: int
    fps: float
    size: tuple[int, int]
    speedup: float
    times: np.ndarray
    views: np.ndarray
    axes_box: tuple[float, float, float, float]
    track_width: tuple[float, float]


def unit_outline(x: float, y: float, theta: float, length: float, width: float, offset: float = 0.0) -> np.ndarray:
    """Corners (4, 2) of a rectangle ``length`` x ``width`` centred ``offset`` to the left of (x, y), heading theta.

    Parameters
    ----------
    x, y : float
        Centre of the unit (CG), m.
    theta : float
        Heading, rad.
    length, width : float
        Along and across the heading, m.
    offset : float, optional
        Lateral offset of the rectangle's centre, m (+ left).
    """
    c, s = math.cos(theta), math.sin(theta)
    hl, hw = 0.5 * length, 0.5 * width
    local = np.array([[hl, offset + hw], [-hl, offset + hw], [-hl, offset - hw], [hl, offset - hw]])
    rot = np.array([[c, -s], [s, c]])
    return local @ rot.T + np.array([x, y])


def _check_format(suffix: str) -> None:
    if suffix == ".gif":
        return
    if suffix == ".mp4":
        try:
            import imageio_ffmpeg  # noqa: F401
        except ImportError:
            raise ConfigError("animation .mp4 needs the ffmpeg binary of imageio-ffmpeg "
                              "(pip install 'atvsim[interop]'); .gif needs nothing more") from None
        return
    raise ConfigError(f"animation file suffix {suffix!r}: expected .gif or .mp4")


def _write_gif(path: Path, frames: list[np.ndarray], fps: float) -> None:
    """One palette (from the first frame, plus the unit colours) for all frames: no per-frame quantisation."""
    from PIL import Image

    first = Image.fromarray(frames[0])
    palette = first.quantize(colors=64, method=Image.Quantize.FASTOCTREE, dither=Image.Dither.NONE)
    images = [Image.fromarray(f).quantize(palette=palette, dither=Image.Dither.NONE) for f in frames]
    images[0].save(path, format="GIF", save_all=True, append_images=images[1:], duration=round(1000.0 / fps),
                   loop=0, optimize=False, disposal=1)


def _write_mp4(path: Path, frames: list[np.ndarray], fps: float) -> None:
    import imageio_ffmpeg

    h, w = frames[0].shape[:2]
    gen = imageio_ffmpeg.write_frames(str(path), (w, h), fps=fps, codec="libx264", pix_fmt_out="yuv420p",
                                      macro_block_size=2, output_params=["-f", "mp4"])
    gen.send(None)
    for f in frames:
        gen.send(np.ascontiguousarray(f))
    gen.close()


def frame_plan(duration: float, fps: float = 15.0, speedup: float | None = None, *,
               names: tuple[str, str] = ("fps", "speedup")) -> tuple[float, float, int]:
    """Check the frame rate and speed-up of an animation of ``duration`` s; return ``(fps, speedup, frames)``.

    Called by `animate`, and before a run by whoever will animate it (``atvsim simulate --animate``), so
    that a bad option is refused before any work. ``names`` are the names the messages give the two values.

    Raises
    ------
    ConfigError
        ``fps`` outside (0, 120] frames/s, ``speedup`` not > 0, or more than `FRAME_LIMIT` frames (with the
        smallest speed-up that fits).
    """
    fps = v.real(names[0], fps, gt=0, le=120, unit="frames/s")
    if speedup is None:
        speedup = max(1.0, duration * fps / (MAX_FRAMES - 1)) if duration > 0 else 1.0
    speedup = v.real(names[1], speedup, gt=0, unit="")
    count = duration * fps / speedup  # a float: inf for a speed-up near zero, never an integer overflow
    if not count + 1 <= FRAME_LIMIT + 1e-9:
        shown = str(math.floor(count) + 1) if count < 1e12 else "more than 1e12"
        raise ConfigError(f"{names[1]} = {speedup:g}: {duration:g} s at {fps:g} frames/s make {shown} "
                          f"frames, at most {FRAME_LIMIT} (each is held in memory); give {names[1]} >= "
                          f"{duration * fps / (FRAME_LIMIT - 1):.3g} or fewer frames per second")
    return fps, speedup, int(math.floor(count + 1e-9)) + 1


def animate(
    result: Any,
    path: str | os.PathLike[str],
    *,
    fps: float = 15.0,
    speedup: float | None = None,
    size: tuple[int, int] = (640, 480),
    view: str = "follow",
    window: float | None = None,
    track_width: float | None = None,
    force: bool = True,
) -> AnimationInfo:
    """Write an animation of a simulation result as GIF or MP4 (by the suffix of ``path``).

    Parameters
    ----------
    result : TimeResponse
        A dynamic run (`atvsim.simulate`), with its vehicle.
    path : path-like
        ``.gif`` or ``.mp4`` file; written atomically.
    fps : float, optional
        Frames per second of the file (default 15).
    speedup : float, optional
        Simulated seconds per second of animation. Default: 1, or more so that
        the run fits in `MAX_FRAMES` frames.
    size : (int, int), optional
        Frame width and height in pixels (default 640 x 480; even numbers for MP4).
    view : str, optional
        ``"follow"`` (default): a window of ``window`` metres centred on the
        vehicle; ``"fit"``: the whole path in every frame.
    window : float, optional
        Width of the follow window, m (default 4 x the vehicle's length).
    track_width : float, optional
        Drawn width of all tracks, m (default: the vehicle's ``track_width`` of each unit, or
        `TRACK_WIDTH_FRACTION` x gauge where the vehicle has none).
    force : bool, optional
        Overwrite an existing file (default True).

    Returns
    -------
    AnimationInfo
    """
    p = Path(path)
    suffix = p.suffix.lower()
    fps = v.real("fps", fps, gt=0, le=120, unit="frames/s")  # before the run's data (frame_plan below)
    _check_format(suffix)
    veh, w_px, h_px = _checked(result, size, view, window)
    if suffix == ".mp4" and (w_px % 2 or h_px % 2):
        raise ConfigError(f"size = {tuple(size)!r}: an MP4 frame needs even width and height")
    widths = _track_widths(veh, track_width)
    check_writable(p, force=force)

    t = np.asarray(result["t_s"], dtype=float)
    t0, t1 = float(t[0]), float(t[-1])
    duration = t1 - t0
    fps, speedup, n_frames = frame_plan(duration, fps, speedup)
    times = t0 + np.arange(n_frames) * speedup / fps
    fig, ax, draw, views = _scene(result, veh, times, widths, (w_px, h_px), view, window)
    frames: list[np.ndarray] = []
    for k in range(n_frames):
        draw(k)
        fig.canvas.draw()
        frames.append(np.asarray(fig.canvas.buffer_rgba())[:, :, :3].copy())
    tmp = p.with_name(f".{p.stem}.part{suffix}")
    p.parent.mkdir(parents=True, exist_ok=True)
    try:
        (_write_gif if suffix == ".gif" else _write_mp4)(tmp, frames, fps)
        os.replace(tmp, p)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise
    bb = ax.get_window_extent()
    return AnimationInfo(path=p, frames=n_frames, fps=fps, size=(w_px, h_px), speedup=float(speedup), times=times,
                         views=views, axes_box=(float(bb.x0), float(bb.y0), float(bb.width), float(bb.height)),
                         track_width=widths)


def _checked(result: Any, size: tuple[int, int], view: str, window: float | None) -> tuple[Any, int, int]:
    model = getattr(result, "model", None)
    veh = getattr(model, "vehicle", None)
    if getattr(result, "kind", "") != "dynamics" or getattr(result, "ntraces", 1) != 0 or veh is None:
        raise ConfigError("result: expected the TimeResponse of one run of atvsim.simulate")
    missing = [c for c in _NEEDED if c not in result]
    if missing:
        raise ConfigError(f"result: missing columns {', '.join(missing)}")
    w_px = v.integer("size[0]", size[0], ge=16, le=4096)
    h_px = v.integer("size[1]", size[1], ge=16, le=4096)
    if view not in ("follow", "fit"):
        raise ConfigError(f"view = {view!r}: expected 'follow' or 'fit'")
    if window is not None:
        v.real("window", window, gt=0, unit="m")
    return veh, w_px, h_px


def _track_widths(veh: Any, track_width: float | None) -> tuple[float, float]:
    """Drawn (front, rear) track widths, m: the given one, the vehicle's, or the assumed fraction of the gauge."""
    B = veh.gauge
    if track_width is not None:
        tw = v.real("track_width", track_width, gt=0, le=B, unit="m")
        return tw, tw
    return tuple(float(b) if b is not None else TRACK_WIDTH_FRACTION * B for b in (veh.b1, veh.b2))  # type: ignore


def snapshot(result: Any, time: float | None = None, *, size: tuple[int, int] = (640, 480), view: str = "follow",
             window: float | None = None, track_width: float | None = None) -> Any:
    """One frame of `animate` as a matplotlib Figure (Agg canvas, drawn), at ``time`` (default: the end).

    Parameters
    ----------
    result : TimeResponse
        A dynamic run (`atvsim.simulate`), with its vehicle.
    time : float, optional
        Simulated time of the frame, s (default the last).
    size, view, window, track_width
        As in `animate`.

    Returns
    -------
    matplotlib.figure.Figure
    """
    veh, w_px, h_px = _checked(result, size, view, window)
    t = np.asarray(result["t_s"], dtype=float)
    when = float(t[-1]) if time is None else v.real("time", time, ge=float(t[0]), le=float(t[-1]), unit="s")
    fig, _, draw, _ = _scene(result, veh, np.array([when]), _track_widths(veh, track_width), (w_px, h_px), view,
                             window)
    draw(0)
    fig.canvas.draw()
    return fig


def _key(fig: Any, veh: Any, widths: tuple[float, float], step: float, font: float) -> None:
    """The key below the map: units, tracks (their widths, or that they are assumed), joint, paths, grid."""
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch

    given = veh.b1 is not None and veh.b2 is not None
    tracks = (f"tracks, {widths[0]:g} / {widths[1]:g} m wide" if widths[0] != widths[1] else
              f"tracks, {widths[0]:g} m wide") + ("" if given else " (assumed)")
    handles = [Patch(color=FRONT_COLOR, label="front unit"), Patch(color=REAR_COLOR, label="rear unit"),
               Patch(color=TRACK_COLOR, label=tracks),
               Line2D([], [], color="black", lw=1.5, marker="o", mfc="white", mec="black", label="joint, CG links"),
               Line2D([], [], color=FRONT_COLOR, lw=1.0, label="front CG path"),
               Line2D([], [], color=REAR_COLOR, lw=1.0, ls="--", label="rear CG path"),
               Line2D([], [], color="#d0d0d0", lw=0.8, label=f"grid {step:g} m")]
    fig.legend(handles=handles, loc="lower center", ncol=4, fontsize=font, frameon=False, borderaxespad=0.2,
               handlelength=1.5, columnspacing=1.0, handletextpad=0.4, labelspacing=0.2)


def _scene(result: Any, veh: Any, times: np.ndarray, widths: tuple[float, float], size: tuple[int, int], view: str,
           window: float | None) -> tuple[Any, Any, Any, np.ndarray]:
    """The figure of the animation and ``draw(k)``, which poses it at ``times[k]``; (fig, map axes, draw, views)."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.collections import LineCollection
    from matplotlib.figure import Figure
    from matplotlib.patches import Arc, Circle, Polygon

    t = np.asarray(result["t_s"], dtype=float)
    run = {k: np.asarray(result[k], dtype=float) for k in _NEEDED[1:]}
    col = {k: np.interp(times, t, run[k]) for k in _NEEDED[1:]}
    w_px, h_px = size
    B, L1, L2 = veh.gauge, veh.L1, veh.L2
    length = 0.5 * L1 + veh.L1H + veh.L2H + 0.5 * L2
    win = 4.0 * length if window is None else v.real("window", window, gt=0, unit="m")
    dpi = 100.0
    fig = Figure(figsize=(w_px / dpi, h_px / dpi), dpi=dpi)
    FigureCanvasAgg(fig)
    font = 8.0 * min(w_px / 640.0, h_px / 480.0)
    top, bottom = 2.6 * font / 72.0 * dpi / h_px, 4.4 * font / 72.0 * dpi / h_px  # strips: one and two text lines
    ax = fig.add_axes((0.0, bottom, 1.0, 1.0 - top - bottom))
    ax.set_axis_off()  # tick labels of a moving view cost most of a frame: a grid and its spacing instead
    (path1,) = ax.plot([], [], color=FRONT_COLOR, lw=1.0)
    (path2,) = ax.plot([], [], color=REAR_COLOR, lw=1.0, ls="--")
    patches = []
    for colour, tw in zip((FRONT_COLOR, REAR_COLOR), widths):
        body = Polygon(np.zeros((4, 2)), closed=True, facecolor=colour, edgecolor="none", zorder=3)
        left = Polygon(np.zeros((4, 2)), closed=True, facecolor=TRACK_COLOR, edgecolor="none", zorder=3)
        right = Polygon(np.zeros((4, 2)), closed=True, facecolor=TRACK_COLOR, edgecolor="none", zorder=3)
        for patch in (body, left, right):
            ax.add_patch(patch)
        patches.append((body, left, right, tw))
    (bar,) = ax.plot([], [], color="black", lw=1.5, zorder=2)  # CG - joint - CG, under the bodies
    joint = Circle((0, 0), 0.12 * B, facecolor="white", edgecolor="black", lw=1.0, zorder=5)
    ax.add_patch(joint)
    gap = min(veh.L1H - 0.5 * L1, veh.L2H - 0.5 * L2)  # clear space between the joint and the bodies
    r_arc = 0.8 * gap if gap > 0.2 * B else 0.4 * B
    arc = Arc((0, 0), 2 * r_arc, 2 * r_arc, color="black", lw=1.2, zorder=5)
    ax.add_patch(arc)
    label = fig.text(0.01, 1.0 - 0.5 * top, "", va="center", ha="left", fontsize=font, family="monospace")
    x_all = np.concatenate([run["x1_m"], run["x2_m"]])
    y_all = np.concatenate([run["y1_m"], run["y2_m"]])
    aspect = (1.0 - top - bottom) * h_px / w_px
    views = np.zeros((len(times), 4))
    # world grid (fixed in the ground frame), spacing 1-2-5 x 10^k m for about 8 lines across the window
    span = win if view == "follow" else max(float(np.ptp(x_all)), float(np.ptp(y_all)) / aspect) + 2 * length
    raw = span / 8.0
    mag = 10.0 ** math.floor(math.log10(raw))
    step = next(m * mag for m in (1.0, 2.0, 5.0, 10.0) if m * mag >= raw)
    lo_x, hi_x = x_all.min() - span, x_all.max() + span
    lo_y, hi_y = y_all.min() - span, y_all.max() + span
    gx = np.arange(math.floor(lo_x / step), math.ceil(hi_x / step) + 1) * step
    gy = np.arange(math.floor(lo_y / step), math.ceil(hi_y / step) + 1) * step
    segs = [[(x, lo_y), (x, hi_y)] for x in gx] + [[(lo_x, y), (hi_x, y)] for y in gy]
    ax.add_collection(LineCollection(segs, colors="#d0d0d0", linewidths=0.5, zorder=0))
    _key(fig, veh, widths, step, font)

    def set_view(k: int) -> None:
        if view == "fit":
            pad = length
            cx, cy = 0.5 * (x_all.min() + x_all.max()), 0.5 * (y_all.min() + y_all.max())
            half_w = max(0.5 * (x_all.max() - x_all.min()) + pad, (0.5 * (y_all.max() - y_all.min()) + pad) / aspect)
        else:
            cx = 0.5 * (col["x1_m"][k] + col["x2_m"][k])
            cy = 0.5 * (col["y1_m"][k] + col["y2_m"][k])
            half_w = 0.5 * win
        half_h = half_w * aspect
        views[k] = (cx - half_w, cx + half_w, cy - half_h, cy + half_h)
        ax.set_xlim(views[k, 0], views[k, 1])
        ax.set_ylim(views[k, 2], views[k, 3])

    def draw(k: int) -> None:
        x1, y1, th1 = col["x1_m"][k], col["y1_m"][k], col["theta1_rad"][k]
        x2, y2, th2 = col["x2_m"][k], col["y2_m"][k], col["theta2_rad"][k]
        for (body, left, right, tw), (x, y, th, L) in zip(patches, ((x1, y1, th1, L1), (x2, y2, th2, L2))):
            body.set_xy(unit_outline(x, y, th, L, max(B - tw, 1e-3)))
            left.set_xy(unit_outline(x, y, th, L, tw, 0.5 * B))
            right.set_xy(unit_outline(x, y, th, L, tw, -0.5 * B))
        jx, jy = x1 - veh.L1H * math.cos(th1), y1 - veh.L1H * math.sin(th1)
        bar.set_data([x1, jx, x2], [y1, jy, y2])
        joint.center = (jx, jy)
        arc.center = (jx, jy)
        # the angle between the rear unit's axis (pointing forward) and the front unit's, at the joint
        a_deg = math.degrees(col["alpha_rad"][k])
        base = math.degrees(th2)
        arc.theta1, arc.theta2 = (base, base + a_deg) if a_deg >= 0 else (base + a_deg, base)
        n = int(np.searchsorted(t, times[k], side="right"))  # the run's own points up to this frame
        path1.set_data(np.append(run["x1_m"][:n], x1), np.append(run["y1_m"][:n], y1))
        path2.set_data(np.append(run["x2_m"][:n], x2), np.append(run["y2_m"][:n], y2))
        label.set_text(f"t = {times[k]:6.2f} s   v1x = {col['v1x_m_s'][k]:6.3f} m/s   alpha = {a_deg:5.1f} deg")
        set_view(k)

    return fig, ax, draw, views
