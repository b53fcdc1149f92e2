"""Plotting helpers (matplotlib). Every function takes ``ax=`` and returns what it drew on."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:  # pragma: no cover
    from .path import KinematicPath

__all__ = ["plot_path", "new_figure"]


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


def _axes(ax: Any) -> Any:
    if ax is not None:
        return ax
    import matplotlib.pyplot as plt

    _, ax = plt.subplots(layout="constrained")
    return ax


def plot_path(result: KinematicPath, ax: Any = None, *, label: str | None = None, rear: bool = True) -> Any:
    """Plot the front (solid) and rear (dashed) CG paths of a result in the world frame.

    Parameters
    ----------
    result : KinematicPath or any result with ``x1, y1, x2, y2``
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
    (line,) = ax.plot(result.x1, result.y1, label=label if label is not None else "front CG")
    if rear:
        ax.plot(result.x2, result.y2, "--", color=line.get_color(), lw=0.8,
                label=None if label is not None else "rear CG")
    ax.set_xlabel("x / m")
    ax.set_ylabel("y / m")
    ax.set_aspect("equal", adjustable="datalim")
    ax.grid(True, lw=0.3)
    ax.legend(fontsize="small")
    return ax
