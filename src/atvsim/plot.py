"""Plotting helpers (matplotlib). Every function takes ``ax=`` and returns what it drew on."""

from __future__ import annotations

from typing import Any

__all__ = ["plot_path", "plot_simulation", "plot_steady", "plot_traces", "new_figure", "save_png", "legend_outside",
           "plain_log_axis", "eigen_locus"]


def new_figure(nrows: int = 1, ncols: int = 1, *, figsize: tuple[float, float] = (6.4, 4.8)) -> tuple[Any, Any]:
    """A figure and axes not attached to any GUI (safe in scripts, servers and CI).

    Returns
    -------
    (matplotlib.figure.Figure, axes)
        ``axes`` is one Axes or an array of them, as ``plt.subplots`` returns.
    """
    from matplotlib.figure import Figure

    fig = Figure(figsize=figsize, layout="constrained")
    axes = fig.subplots(nrows, ncols, squeeze=True)
    return fig, axes


def save_png(fig: Any, path: Any, *, dpi: int = 200, force: bool = True) -> Any:
    """Render ``fig`` as PNG and write it atomically (``force=False`` refuses to overwrite)."""
    import io

    from .io import write_bytes_atomic

    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=dpi)
    return write_bytes_atomic(path, buf.getvalue(), force=force)


def _axes(ax: Any, nrows: int = 1, ncols: int = 1, figsize: tuple[float, float] | None = None) -> Any:
    """``ax`` if given, else new pyplot axes (so interactive sessions show them)."""
    if ax is not None:
        return ax
    import matplotlib.pyplot as plt

    _, ax = plt.subplots(nrows, ncols, figsize=figsize, layout="constrained")
    return ax


def plot_path(result: Any, ax: Any = None, *, label: str | None = None, rear: bool = True) -> Any:
    """Plot the front (solid) and rear (dashed) CG paths of a result in the world frame.

    Parameters
    ----------
    result : TimeResponse
        A path or a dynamic run (any result with ``x1, y1, x2, y2``).
    ax : matplotlib.axes.Axes, optional
    label : str, optional
        Legend label of the front-CG curve.
    rear : bool, optional
        Also draw the rear CG.

    Returns
    -------
    matplotlib.axes.Axes
    """
    ax = _axes(ax)
    (line,) = ax.plot(result["x1"], result["y1"], label=label if label is not None else "front CG")
    if rear:
        ax.plot(result["x2"], result["y2"], "--", color=line.get_color(), lw=0.8,
                label=None if label is not None else "rear CG")
    ax.set_xlabel("x / m")
    ax.set_ylabel("y / m")
    ax.set_aspect("equal", adjustable="datalim")
    ax.grid(True, lw=0.3)
    legend_outside(ax)
    return ax


def legend_outside(ax: Any, handles: Any = None, *, below: bool = False, **kw: Any) -> Any:
    """A legend beside (right of) or below the axes, never over the data."""
    opts: dict[str, Any] = dict(fontsize="small", frameon=False)
    if below:
        opts.update(loc="upper center", bbox_to_anchor=(0.5, -0.2), ncol=3)
    else:
        opts.update(loc="upper left", bbox_to_anchor=(1.02, 1.0), borderaxespad=0.0)
    opts.update(kw)
    return ax.legend(handles=handles, **opts) if handles is not None else ax.legend(**opts)


def plain_log_axis(ax: Any, which: str = "x") -> Any:
    """Log scale with plain tick labels: 1-2-5 x 10^k as ``2``, ``5``, ``10`` (no ``2x10^0``), minor ticks unlabelled.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
    which : {"x", "y"}, optional
        The axis made logarithmic.

    Returns
    -------
    matplotlib.axis.Axis
    """
    from matplotlib.ticker import FormatStrFormatter, LogLocator, NullFormatter

    (ax.set_xscale if which == "x" else ax.set_yscale)("log")
    axis = ax.xaxis if which == "x" else ax.yaxis
    axis.set_major_locator(LogLocator(base=10.0, subs=(1.0, 2.0, 5.0)))
    axis.set_major_formatter(FormatStrFormatter("%g"))
    axis.set_minor_formatter(NullFormatter())
    return axis


def plot_simulation(result: Any, axes: Any = None, *, title: str | None = None) -> Any:
    """Path, velocities and yaw rate, articulation angle with steer moment, and load margin of a dynamic run.

    Quantities of different units have their own axes: the yaw rate (rad/s) is
    on a right-hand axis beside the velocities (m/s), the steer moment (N m)
    beside the articulation angle (rad). Legends sit below the panels.

    Parameters
    ----------
    result : TimeResponse
        A dynamic run.
    axes : sequence of 4 Axes, optional
    title : str, optional
        Figure title (default: the result's title, if any).

    Returns
    -------
    numpy.ndarray of Axes
    """
    import numpy as np

    ax = np.asarray(_axes(axes, 2, 2, (10, 8.5))).ravel()
    t = result["t_s"]
    plot_path(result, ax=ax[0])
    ax[0].set_title("(a) path of the front and rear CG", fontsize="medium")
    h = ax[1].plot(t, result["v1x_m_s"], color="C0", label="$v_{1x}$ (left axis)")
    h += ax[1].plot(t, result["v1y_m_s"], color="C1", label="$v_{1y}$ (left axis)")
    ax[1].set_ylabel("front-unit velocity / (m/s)")
    yaw = ax[1].twinx()
    h += yaw.plot(t, result["w1_rad_s"], color="C2", ls="--", label=r"$\omega_1$ (right axis)")
    yaw.set_ylabel(r"yaw rate $\omega_1$ / (rad/s)", color="C2")
    ax[1].set_title("(b) front-unit velocities and yaw rate", fontsize="medium")
    legend_outside(ax[1], h, below=True)
    h = ax[2].plot(t, result["alpha_rad"], color="C0", label=r"$\alpha$ (left axis)")
    ax[2].set_ylabel(r"articulation angle $\alpha$ / rad")
    twin = ax[2].twinx()
    h += twin.plot(t, result["M_Nm"], color="C3", lw=0.9, label="M (right axis)")
    twin.set_ylabel("steer moment M / (N m)", color="C3")
    ax[2].set_title("(c) articulation angle and steer moment", fontsize="medium")
    legend_outside(ax[2], h, below=True)
    ax[3].plot(t, result["load_margin"], color="C0")
    ax[3].axhline(0.0, color="k", lw=0.6)
    ax[3].set_ylabel("load margin / 1")
    ax[3].set_title("(d) load margin: least track load / mean (< 0: lift-off)", fontsize="medium")
    for a in ax[1:]:
        a.set_xlabel("t / s")
        a.grid(True, lw=0.3)
    title = result.title if title is None else title
    if title:
        ax[0].figure.suptitle(title, fontsize="medium")
    return ax


#: Line styles of the speeds in `plot_steady` (colours are the radii: R1 and R2).
SPEED_STYLES = ("-", "--", "-.", ":")
SPEED_MARKERS = ("o", "s", "^", "v", "D")


def plot_steady(table: Any, axes: Any = None, *, label: str = "", kinematic: bool = True,
                colour: str | None = None) -> Any:
    """Steady turning: R1 and R2 with slip against the kinematic ones, and the steer moment, vs alpha.

    Three panels: (a) R1, (b) R2, each with the no-slip radius of Fig. 5
    (black dotted), (c) the steer moment. One line style and marker per speed;
    angles without a steady state are left out. Legends sit right of the panels.

    Parameters
    ----------
    table : pandas.DataFrame
        From `atvsim.steady_sweep`.
    axes : three Axes, optional
    label : str, optional
        Prefix of the legend entries (e.g. the terrain).
    kinematic : bool, optional
        Also draw the no-slip radii of Fig. 5 (default True).
    colour : str, optional
        One colour for this table (e.g. per terrain); default one per speed.

    Returns
    -------
    numpy.ndarray of Axes
    """
    import numpy as np

    ax = np.asarray(_axes(axes, 1, 3, (14, 4.4))).ravel()
    pre = f"{label}, " if label else ""
    for k, (speed, block) in enumerate(table.groupby("speed_m_s", sort=True)):
        ok = block[block.converged.astype(bool)]
        style = dict(ls=SPEED_STYLES[k % len(SPEED_STYLES)], marker=SPEED_MARKERS[k % len(SPEED_MARKERS)],
                     ms=3, markevery=max(1, len(ok) // 8), color=colour or f"C{k}", lw=1.3)
        ax[0].plot(ok.alpha_rad, ok.R1_m, label=f"{pre}{speed:g} m/s", **style)
        ax[1].plot(ok.alpha_rad, ok.R2_m, label=f"{pre}{speed:g} m/s", **style)
        ax[2].plot(ok.alpha_rad, ok.M_Nm, label=f"{pre}{speed:g} m/s", **style)
    if kinematic:
        first = table[table.speed_m_s == table.speed_m_s.iloc[0]]
        ax[0].plot(first.alpha_rad, first.R1_kin_m, "k:", lw=1.4, label="no slip (Fig. 5)")
        ax[1].plot(first.alpha_rad, first.R2_kin_m, "k:", lw=1.4, label="no slip (Fig. 5)")
    ok_all = table[table.converged.astype(bool)]
    top = [float(np.nanmax(np.concatenate([ok_all[c].to_numpy(float), table[k].to_numpy(float)])))
           for c, k in (("R1_m", "R1_kin_m"), ("R2_m", "R2_kin_m"))] if len(ok_all) else [12.0, 12.0]
    for a, name, hi in zip(ax[:2], ("$R_1$ (front CG)", "$R_2$ (rear CG)"), top):
        a.set_ylim(0, min(12.0, 1.08 * hi) if np.isfinite(hi) else 12.0)  # radii beyond 12 m: off the axes
        a.set_ylabel(f"turning radius {name} / m")
    ax[0].set_title("(a) front-unit radius $R_1$", fontsize="medium")
    ax[1].set_title("(b) rear-unit radius $R_2$", fontsize="medium")
    ax[2].set_title("(c) steer moment that holds alpha", fontsize="medium")
    ax[2].set_ylabel("steer moment M / (N m)")
    for a in ax:
        a.set_xlabel(r"articulation angle $\alpha$ / rad")
        a.grid(True, lw=0.3)
    legend_outside(ax[2], ax[0].get_legend_handles_labels()[0])
    return ax


def plot_traces(result: Any, ax: Any = None, **kw: Any) -> Any:
    """Front-CG paths of the runs of a batch (or their final positions if no trajectories were kept).

    Parameters
    ----------
    result : TimeResponse
        A batch (a response with a trace axis).
    ax : matplotlib.axes.Axes, optional
    **kw
        Passed to ``Axes.plot``.

    Returns
    -------
    matplotlib.axes.Axes
    """
    ax = _axes(ax)
    kw.setdefault("color", "C0")  # one style for all runs: the runs are not told apart (a legend of many runs is noise)
    if result.time.size:
        x1, y1 = result["x1"], result["y1"]
        for r in range(result.ntraces):
            ax.plot(x1[r], y1[r], lw=0.8, **kw)
    else:
        ax.plot(result.summary.x1_m, result.summary.y1_m, "o", ms=3, ls="none", **kw)
    ax.set_xlabel("x1 / m")
    ax.set_ylabel("y1 / m")
    ax.set_aspect("equal", adjustable="datalim")
    ax.grid(True, lw=0.3)
    return ax


#: Eigenvalues beyond a gap of this many decades in magnitude are "fast" (left out of the default view).
FAST_GAP_DECADES = 1.5


def _slow_modes(re: Any, im: Any) -> Any:
    """Mask of the slow eigenvalues: magnitudes below the largest gap of more than `FAST_GAP_DECADES` decades."""
    import numpy as np

    mag = np.hypot(re, im)
    logs = np.unique(np.log10(mag[mag > 1e-9]))
    if logs.size < 2:
        return np.ones(re.shape, dtype=bool)
    gaps = np.diff(logs)
    k = int(np.argmax(gaps))
    if gaps[k] < FAST_GAP_DECADES:
        return np.ones(re.shape, dtype=bool)
    return mag < 10.0 ** (0.5 * (logs[k] + logs[k + 1]))


def _plain(x: float) -> str:
    return f"{x:,.0f}".replace(",", "\u2009") if abs(x) >= 1000 else f"{x:.3g}"


def eigen_locus(table: Any, ax: Any = None, *, xlim: tuple[float, float] | None = None) -> Any:
    """The drawing of `atvsim.analysis.linearize.plot_eigen_locus` (see there)."""
    import numpy as np
    from matplotlib import colormaps
    from matplotlib.colors import Normalize
    from matplotlib.lines import Line2D

    ax = _axes(ax)
    t = table[table["converged"].astype(bool)]
    re, im, sp = (t[c].to_numpy(float) for c in ("real_1_s", "imag_1_s", "speed_m_s"))
    shown = _slow_modes(re, im) if xlim is None else (re >= xlim[0]) & (re <= xlim[1])
    lo, hi = (float(np.min(re[shown], initial=0.0)), float(np.max(re[shown], initial=0.0))) if xlim is None else xlim
    speeds = np.unique(sp)
    norm = Normalize(float(speeds.min()), float(speeds.max()) if speeds.size > 1 else float(speeds.min()) + 1.0)
    rank = np.searchsorted(speeds, sp)
    size = np.interp(rank, [0, max(1, speeds.size - 1)], [80.0, 14.0])
    order = np.argsort(-size, kind="stable")  # the slowest (largest markers) first: equal poles show as rings
    order = order[shown[order]]
    sc = ax.scatter(re[order], im[order], c=sp[order], cmap=colormaps["viridis"], norm=norm, s=size[order],
                    edgecolors="k", linewidths=0.3, zorder=3)
    ax.figure.colorbar(sc, ax=ax, label="speed / (m/s)")
    ax.axvline(0.0, color="k", lw=0.6)
    ax.axhline(0.0, color="k", lw=0.3)
    ax.set_xlabel(r"Re $\lambda$ / (1/s)")
    ax.set_ylabel(r"Im $\lambda$ / (1/s)")
    pad = 0.08 * (hi - lo) if hi > lo else 0.5
    ax.set_xlim(lo - pad, hi + pad) if xlim is None else ax.set_xlim(*xlim)
    top = float(np.max(np.abs(im[shown]), initial=0.0))
    ax.set_ylim(-1.15 * top - pad, 1.15 * top + pad)
    hidden = ~shown
    if np.any(hidden):
        n = int(hidden.sum())
        each = f"{n // speeds.size} per speed" if n % speeds.size == 0 else f"at {np.unique(sp[hidden]).size} speeds"
        note = (f"not shown: {n} fast poles ({each}) with "
                f"Re from {_plain(float(re[hidden].min()))} to {_plain(float(re[hidden].max()))} 1/s")
        legend_outside(ax, [Line2D([], [], ls="none", label=note)], below=True, ncol=1, handlelength=0,
                       bbox_to_anchor=(0.5, -0.14))
    ax.grid(True, lw=0.3)
    return ax
