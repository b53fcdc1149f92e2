"""Soil parameters from a drawbar-pull-against-slip table (`fit_drawbar`).

The model is `atvsim.analysis.drawbar.drawbar_curve`: the whole vehicle running straight at a
steady slip under static loads. Its columns (``drawbar_pull_N``, ``thrust_N``,
``compaction_resistance_N``, ``sinkage_front_m``, ``sinkage_rear_m``, ``tractive_efficiency``)
are fitted against the same columns of the table, by weighted least squares
(`atvsim.analysis.estimate`), with forward-difference sensitivities (the curve is a smooth,
fixed-order quadrature: no integration error).

What a table can determine: the drawbar pull of one vehicle is
``sum over tracks (c A + W tan(phi)) g(i, K, L) - R``, so with equal contact lengths it depends
on c and phi only through ``c A + W tan(phi)`` (one normal load cannot separate them: a shear
test at two or more loads can), and on ``n``, ``k_c``, ``k_phi`` only through the compaction
resistance ``R`` (constant in slip). `FitResult.statement` says so when it happens.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import TYPE_CHECKING, Any

import numpy as np

from .. import _validate as v
from ..errors import ConfigError
from ..model.soil import PARAMETERS, Soil, load_soil
from ..model.vehicle import Vehicle, load_vehicle
from .drawbar import COLUMNS, drawbar_curve
from .estimate import DEFAULT_RCOND, FitResult, Problem, least_squares_fit
from .fit import _bounds, _per_column, check_cells, read_table

if TYPE_CHECKING:
    import pandas as pd

__all__ = ["fit_drawbar", "DRAWBAR_REL_STEP"]

#: Relative forward-difference step of the drawbar fit (the curve is smooth to rounding).
DRAWBAR_REL_STEP = 1e-6


def _table(table: Any) -> pd.DataFrame:
    df = read_table(table, "slip", where="drawbar table", increasing=False)
    s = df["slip"].to_numpy()
    if np.isnan(s).any():
        raise ConfigError(f"drawbar table: slip, row {int(np.flatnonzero(np.isnan(s))[0]) + 1}: missing slip")
    if np.any(np.abs(s) > 1):
        k = int(np.flatnonzero(np.abs(s) > 1)[0])
        raise ConfigError(f"drawbar table: slip, row {k + 1} = {s[k]!r}: slips are from -1 to 1")
    return df


def fit_drawbar(
    table: Any,
    *,
    soil: Soil | str,
    vehicle: Vehicle | str,
    params: Sequence[str] = ("c", "phi", "K"),
    bounds: Mapping[str, tuple[float | None, float | None]] | Sequence[tuple[float, float]] | None = None,
    columns: Sequence[str] | None = None,
    sigma: float | Mapping[str, float] | None = None,
    weights: float | Mapping[str, float] | None = None,
    pressure: str = "uniform",
    track_width: float | tuple[float, float] | None = None,
    level: float = 0.95,
    absolute_sigma: bool = False,
    rcond: float = DEFAULT_RCOND,
    max_nfev: int = 100,
) -> FitResult:
    """Estimate Janosi and Bekker parameters from a drawbar-pull-against-slip table.

    Parameters
    ----------
    table : DataFrame, str or path
        A ``slip`` column and columns of `atvsim.analysis.drawbar.COLUMNS` (``drawbar_pull_N`` ...),
        as ``atvsim drawbar`` writes them; empty cells are gaps.
    soil : Soil or str
        The start soil (its other parameters stay fixed).
    vehicle : Vehicle or str
        The vehicle of the test (its masses, contact lengths and track widths).
    params : sequence of str, optional
        Soil parameters to fit, among ``n``, ``k_c``, ``k_phi``, ``c``, ``phi``, ``K`` (default c, phi, K).
    bounds : mapping or sequence of (low, high), optional
        Bounds in the soil's units; they must contain the start.
    columns : sequence of str, optional
        Table columns to fit (default: the columns ``sigma`` names if it is a mapping, else every one
        of `COLUMNS` in the table that is not constant).
    sigma, weights : float or mapping of column to float, optional
        Noise standard deviation of columns (default each column's spread) and extra factors.
    pressure : str, optional
        Normal-load model of the curve (`drawbar_curve`).
    track_width : float or (float, float), optional
        Track widths (default the vehicle's).
    level, absolute_sigma, rcond, max_nfev
        As for `atvsim.fit`.

    Returns
    -------
    FitResult
        Its ``model`` is the fitted `Soil`.
    """
    veh = vehicle if isinstance(vehicle, Vehicle) else load_vehicle(vehicle)
    sl = load_soil(soil)
    df = _table(table)
    names = _names(params)
    start = np.array([float(getattr(sl, n)) for n in names])
    lo, hi = _bounds(names, start, bounds)
    if columns is None and isinstance(sigma, Mapping):  # the columns given a noise level are the fitted ones
        columns = [str(c) for c in sigma]
    cols, notes = _drawbar_columns(df, columns)
    check_cells(df, cols)
    sig, wts = _per_column("sigma", sigma, cols), _per_column("weights", weights, cols)
    scales = {}
    for c in cols:
        spread = float(np.nanstd(df[c].to_numpy()))
        if c not in sig and not spread > 0:
            raise ConfigError(f"columns: {c!r} is constant in the table: no spread to scale it; give its sigma")
        scales[c] = sig.get(c, spread)
    slips = df["slip"].to_numpy()
    problem = Problem(names=tuple(names), units=tuple(PARAMETERS[n] for n in names), start=start, lower=lo, upper=hi,
                      columns=tuple(cols), xname="slip", x=slips, measured=df[cols].to_numpy(),
                      weight=np.array([wts.get(c, 1.0) / scales[c] for c in cols]), scales=scales, notes=tuple(notes))
    count = [0]

    def curves(thetas: np.ndarray) -> np.ndarray:
        out = np.full((thetas.shape[0], slips.size, len(cols)), np.nan)
        for k, theta in enumerate(thetas):
            count[0] += 1
            try:
                trial = sl.replace(**{n: float(x) for n, x in zip(names, theta)})
                out[k] = drawbar_curve(veh, trial, slips, pressure=pressure, track_width=track_width)[cols].to_numpy()
            except ConfigError:  # outside a soil parameter's range: no curve (the solver steps back)
                pass
        return out

    def model_of(theta: np.ndarray) -> tuple[Soil, dict[str, float]]:
        return _fitted_soil(sl, names, theta), {}

    return least_squares_fit(problem, curves, rel_step=DRAWBAR_REL_STEP, level=v.real("level", level, gt=0, lt=1),
                             absolute_sigma=bool(absolute_sigma), rcond=v.real("rcond", rcond, gt=0, lt=1),
                             max_nfev=v.integer("max_nfev", max_nfev, ge=1, le=100000), model_of=model_of,
                             count=lambda: count[0], failure=lambda: "the start soil gives no drawbar curve")


def _names(params: Any) -> list[str]:
    if isinstance(params, str):
        params = [p.strip() for p in params.split(",") if p.strip()]
    names = [str(p).removeprefix("terrain.").removeprefix("soil.") for p in params]
    if not names:
        raise ConfigError("params: empty; name soil parameters among " + ", ".join(PARAMETERS))
    for n in names:
        if n not in PARAMETERS:
            raise ConfigError(f"params: {n!r} is not a soil parameter; allowed are {', '.join(PARAMETERS)}")
    if len(set(names)) != len(names):
        raise ConfigError("params: a parameter is named twice")
    return names


def _fitted_soil(sl: Soil, names: Sequence[str], theta: np.ndarray) -> Soil:
    """The start soil with the fitted values, renamed, its source saying so, and no 'assumed' for them."""
    label = sl.name or "soil"
    return sl.replace(**{n: float(x) for n, x in zip(names, theta)}, name=f"{label}-fitted",
                      description=f"{label} with {', '.join(names)} fitted to a drawbar table",
                      source=f"atvsim fit_drawbar ({', '.join(names)}); the other parameters from {label}: {sl.source}",
                      assumed={k: why for k, why in sl.assumptions.items() if k not in names})


def _drawbar_columns(df: pd.DataFrame, columns: Sequence[str] | None) -> tuple[list[str], list[str]]:
    known = [c for c in COLUMNS if c != "slip"]
    present = [c for c in df.columns if c != "slip"]
    for c in present if columns is None else list(columns):
        if c not in known:
            raise ConfigError(f"drawbar table: unknown column {c!r}; allowed are slip, {', '.join(known)}")
        if c not in df.columns:
            raise ConfigError(f"columns: {c!r} is not in the table")
    if columns is not None:
        cols = [str(c) for c in columns]
        if not cols:
            raise ConfigError("columns: empty; name at least one column of the table")
        return cols, []
    flat = [c for c in present if not math.isfinite(np.nanstd(df[c].to_numpy())) or np.nanstd(df[c].to_numpy()) == 0]
    cols = [c for c in present if c not in flat]
    if not cols:
        raise ConfigError("drawbar table: no column that varies with slip (drawbar_pull_N ...)")
    notes = [f"left out the columns constant in the table (no spread to scale them): {', '.join(flat)}"] if flat else []
    return cols, notes
