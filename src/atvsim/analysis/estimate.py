"""Weighted least squares with intervals: the solver and the result shared by `atvsim.fit` and `atvsim.fit_drawbar`.

The parameters ``theta`` minimise ``sum(r(theta)**2)``, ``r`` the weighted residuals
``w_c (model - measured) / scale_c`` of every measured value (`scipy.optimize.least_squares`,
trust-region reflective, within bounds). At the optimum, with ``J`` the Jacobian of ``r``
(forward differences, computed by the caller):

- the covariance ``s^2 (J^T J)^-1`` with the residual variance ``s^2 = sum(r^2) / (m - p)``
  (m residuals, p parameters; ``absolute_sigma=True`` takes ``s^2 = 1``: the scales are the
  noise's standard deviations);
- standard errors, and intervals ``estimate -+ t(m - p) * std_error`` (Student's t at ``level``);
- the singular values of the scaled sensitivity matrix ``J diag(scale)`` (the response to
  relative changes of the parameters). A singular value below ``rcond`` times the largest
  marks a direction of the parameters the data cannot determine: every parameter with a share
  of that direction above `NULL_SHARE` gets an infinite standard error and interval and
  ``identifiable = False``, and `FitResult.statement` names them; a smaller share still widens
  a parameter's interval, as if that direction's singular value were ``rcond`` times the largest
  (a lower bound of its uncertainty).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field, fields
from typing import TYPE_CHECKING, Any

import numpy as np

from ..errors import ConfigError, SimulationError

if TYPE_CHECKING:
    import pandas as pd

__all__ = ["FitResult", "Problem", "TABLE_COLUMNS", "DEFAULT_RCOND", "least_squares_fit", "solve", "uncertainty"]

#: The columns of `FitResult.to_pandas` (and of the ``atvsim fit`` table).
TABLE_COLUMNS = ("parameter", "estimate", "std_error", "ci_low", "ci_high", "unit")
#: Default relative singular-value threshold below which a direction counts as not determined:
#: well above the relative error of the finite-difference sensitivities (docs/fit.md).
DEFAULT_RCOND = 1e-3
#: Share of a not-determined direction above which a parameter is reported as not determined.
NULL_SHARE = 1e-2


@dataclass(frozen=True)
class Uncertainty:
    """What `uncertainty` computes (the statistical part of a `FitResult`)."""

    std_error: np.ndarray
    ci_low: np.ndarray
    ci_high: np.ndarray
    identifiable: tuple[bool, ...]
    covariance: np.ndarray
    correlation: np.ndarray
    singular_values: np.ndarray
    statement: str
    residual_variance: float
    dof: int


@dataclass(frozen=True, eq=False)
class FitResult(Uncertainty):
    """Parameters estimated from measurements, with their uncertainty.

    Attributes
    ----------
    names, units : tuple of str
        Parameter paths and units.
    start, estimate, std_error, ci_low, ci_high : numpy.ndarray
        Start values, estimates, standard errors and the ``level`` intervals (inf where not determined).
    identifiable : tuple of bool
        False for a parameter the data cannot determine (`statement` says why).
    covariance, correlation : numpy.ndarray
        (p, p); rows and columns of parameters not determined are NaN.
    singular_values : numpy.ndarray
        Of the scaled sensitivity matrix ``J diag(scale)``, largest first.
    statement : str
        In words: which parameters the data determine, and which it cannot tell apart.
    level : float
        Confidence level of the intervals.
    residual_variance : float
        ``s^2 = sum(r^2) / (m - p)`` of the weighted residuals (1 expected when the scales are the noise).
    n_residuals, dof : int
        m and m - p.
    columns : tuple of str
        The fitted columns.
    measured, fitted : pandas.DataFrame
        The abscissa (``t_s`` or ``slip``) and the fitted columns, as measured and as fitted (NaN: gaps).
    column_scale : dict of str to float
        The scale that divided each column's residuals (its spread or its given sigma).
    success : bool
        Whether the solver stopped at a converged optimum.
    message : str
    nfev : int
        Model evaluations (runs).
    notes : tuple of str
        What was left out or assumed (columns dropped, ...).
    model : object
        The fitted model (a `Model` for a time log, a `Soil` for a drawbar table).
    x0 : dict of str to float
        Fitted initial states (time logs; empty otherwise).
    """

    names: tuple[str, ...]
    units: tuple[str, ...]
    start: np.ndarray
    estimate: np.ndarray
    level: float
    n_residuals: int
    columns: tuple[str, ...]
    measured: pd.DataFrame
    fitted: pd.DataFrame
    column_scale: dict[str, float]
    success: bool
    message: str
    nfev: int
    notes: tuple[str, ...] = ()
    model: Any = None
    x0: dict[str, float] = field(default_factory=dict)

    @property
    def values(self) -> dict[str, float]:
        """The estimates by parameter path."""
        return {n: float(e) for n, e in zip(self.names, self.estimate)}

    @property
    def residuals(self) -> dict[str, np.ndarray]:
        """Fitted minus measured, per column, in the column's unit (NaN at gaps)."""
        return {c: self.fitted[c].to_numpy() - self.measured[c].to_numpy() for c in self.columns}

    def residual_table(self) -> pd.DataFrame:
        """Per fitted column: points, scale, RMS and mean of the residuals (the column's unit)."""
        import pandas as pd

        rows = []
        for c, r in self.residuals.items():
            ok = r[np.isfinite(r)]
            rows.append((c, ok.size, self.column_scale[c], float(np.sqrt(np.mean(ok ** 2))) if ok.size else math.nan,
                         float(np.mean(ok)) if ok.size else math.nan))
        return pd.DataFrame(rows, columns=["column", "points", "scale", "rms", "mean"])

    def to_pandas(self) -> pd.DataFrame:
        """The parameter table: `TABLE_COLUMNS` (infinite bounds where a parameter is not determined)."""
        import pandas as pd

        return pd.DataFrame({"parameter": list(self.names), "estimate": self.estimate, "std_error": self.std_error,
                             "ci_low": self.ci_low, "ci_high": self.ci_high, "unit": list(self.units)},
                            columns=list(TABLE_COLUMNS))

    def to_dict(self) -> dict[str, Any]:
        """Everything but the tables as plain values (non-finite numbers as None), for JSON reports."""

        def num(x: float) -> float | None:
            return float(x) if math.isfinite(x) else None

        def mat(a: np.ndarray) -> list[list[float | None]]:
            return [[num(x) for x in row] for row in a]

        return {"level": self.level, "statement": self.statement, "identifiable": dict(zip(self.names,
                                                                                        self.identifiable)),
                "singular_values": [num(x) for x in self.singular_values], "correlation": mat(self.correlation),
                "residual_variance": num(self.residual_variance), "n_residuals": self.n_residuals, "dof": self.dof,
                "columns": list(self.columns), "column_scale": {k: num(x) for k, x in self.column_scale.items()},
                "success": self.success, "message": self.message, "nfev": self.nfev, "notes": list(self.notes),
                "start": dict(zip(self.names, (num(x) for x in self.start)))}

    def plot(self, axes: Any = None) -> Any:
        """Measured against fitted (left) and the residuals (right), one row per fitted column.

        Parameters
        ----------
        axes : array of matplotlib Axes (n_columns, 2), optional
            Drawn on if given; otherwise a new figure (`atvsim.plot.new_figure`).

        Returns
        -------
        The axes drawn on.
        """
        from ..plot import legend_outside, new_figure
        from ..sim.results import UNITS

        n = len(self.columns)
        if axes is None:
            _, axes = new_figure(n, 2, figsize=(10.0, 2.4 * n + 0.6))
        axes = np.asarray(axes).reshape(n, 2)
        xname = self.measured.columns[0]
        xlab = "t / s" if xname == "t_s" else "slip / 1"
        x_m, x_f = self.measured[xname].to_numpy(), self.fitted[xname].to_numpy()
        for k, c in enumerate(self.columns):
            label, unit = _label_unit(c, UNITS)
            unit = f"({unit})" if (" " in unit or "/" in unit) else unit  # 'v1x / (m/s)'
            left, right = axes[k]
            left.plot(x_m, self.measured[c], ".", ms=3, color="0.45", label="measured")
            left.plot(x_f, self.fitted[c], "-", lw=1.2, color="C0", label="fitted")
            left.set_ylabel(f"{label} / {unit}")
            right.plot(x_m, self.residuals[c], ".", ms=3, color="C3")
            right.axhline(0.0, color="0.3", lw=0.6)
            right.set_ylabel(f"residual {label} / {unit}")
            for ax in (left, right):
                ax.set_xlabel(xlab)
            if k == 0:
                legend_outside(left, below=False)
        return axes


def _label_unit(column: str, units: dict[str, tuple[str, str, str]]) -> tuple[str, str]:
    """(quantity, unit) of a table column (``x1_m`` -> ``("x1", "m")``)."""
    for lab, (unit, tag, _) in units.items():
        if (tag and column == f"{lab}_{tag}") or (not tag and column == lab):
            return lab, unit
    for suffix, unit in (("_N", "N"), ("_m", "m"), ("_Nm", "N m")):
        if column.endswith(suffix):
            return column[: -len(suffix)], unit
    return column, "1"


def solve(residual: Callable[[np.ndarray], np.ndarray], jacobian: Callable[[np.ndarray], np.ndarray],
          start: np.ndarray, lower: np.ndarray, upper: np.ndarray, scale: np.ndarray, *, max_nfev: int,
          tol: float = 1e-8) -> Any:
    """`scipy.optimize.least_squares` (trf) from ``start`` within [lower, upper]; returns its result."""
    from scipy.optimize import least_squares

    return least_squares(residual, start, jac=jacobian, bounds=(lower, upper), method="trf", x_scale=scale,
                         xtol=tol, ftol=tol, gtol=tol, max_nfev=max_nfev)


def uncertainty(J: np.ndarray, r: np.ndarray, estimate: np.ndarray, scale: np.ndarray, names: Sequence[str], *,
                level: float = 0.95, absolute_sigma: bool = False, rcond: float = DEFAULT_RCOND) -> Uncertainty:
    """Covariance, intervals and identifiability at an optimum (module docstring).

    Parameters
    ----------
    J : numpy.ndarray (m, p)
        Jacobian of the weighted residuals.
    r : numpy.ndarray (m,)
        Weighted residuals.
    estimate, scale : numpy.ndarray (p,)
        The estimates and each parameter's typical size (scales the sensitivities).
    names : sequence of str
    level : float, optional
        Confidence level, in (0, 1).
    absolute_sigma : bool, optional
        Take ``s^2 = 1`` (the residual scales are the noise's standard deviations).
    rcond : float, optional
        Relative singular value below which a direction is not determined.
    """
    from scipy import stats

    m, p = J.shape
    dof = m - p
    if dof <= 0:
        raise ConfigError(f"{m} measured values for {p} parameters: need more values than parameters")
    s2 = 1.0 if absolute_sigma else float(r @ r) / dof
    Js = J * scale[None, :]
    U, sv, Vt = np.linalg.svd(Js, full_matrices=False)
    top = sv[0] if sv.size and sv[0] > 0 else 0.0
    keep = sv > rcond * top if top > 0 else np.zeros(p, dtype=bool)
    null = Vt[~keep]  # rows: not-determined directions (in scaled parameters)
    share = np.sum(null ** 2, axis=0) if null.size else np.zeros(p)
    ident = share <= NULL_SHARE
    # covariance, back in the parameters' units. A not-determined direction counts with its singular value
    # raised to rcond * largest: a lower bound of its true uncertainty, so a parameter with a small share of
    # it gets at least that share of it, not a narrow interval that ignores where the other one wanders
    inv = np.zeros_like(sv)
    inv[keep] = 1.0 / sv[keep] ** 2
    if top > 0:
        inv[~keep] = 1.0 / (rcond * top) ** 2
    cov_s = (Vt.T * inv) @ Vt * s2
    cov = cov_s * scale[:, None] * scale[None, :]
    cov[~ident, :] = np.nan
    cov[:, ~ident] = np.nan
    se = np.where(ident, np.sqrt(np.clip(np.diag(cov), 0.0, None)), np.inf)
    tq = float(stats.t.ppf(0.5 + level / 2.0, dof))
    with np.errstate(invalid="ignore"):
        lo = np.where(ident, estimate - tq * se, -np.inf)
        hi = np.where(ident, estimate + tq * se, np.inf)
        d = np.sqrt(np.diag(cov))
        corr = cov / np.outer(d, d)
    return Uncertainty(std_error=se, ci_low=lo, ci_high=hi, identifiable=tuple(bool(x) for x in ident),
                       covariance=cov, correlation=corr, singular_values=sv,
                       statement=_statement(names, ident, null, sv, keep, rcond, J), residual_variance=s2, dof=dof)


def _statement(names: Sequence[str], ident: np.ndarray, null: np.ndarray, sv: np.ndarray, keep: np.ndarray,
               rcond: float, J: np.ndarray) -> str:
    """Plain words: which parameters are determined, which the data cannot tell apart."""
    if ident.all():
        ratio = sv[-1] / sv[0] if sv[0] > 0 else 0.0
        return (f"all {len(names)} parameters are determined by the data (smallest / largest singular value "
                f"{ratio:.3g}, threshold {rcond:g})")
    parts = []
    for vec in null:
        members = [(names[j], vec[j]) for j in range(len(names)) if vec[j] ** 2 > NULL_SHARE]
        members = members or [(names[j], vec[j]) for j in np.argsort(-np.abs(vec))[:2]]
        if len(members) == 1:
            j = names.index(members[0][0])
            what = "does not depend on" if not np.any(J[:, j]) else "cannot determine"
            parts.append(f"the data {what} {members[0][0]}")
        else:
            combo = " and ".join(n for n, _ in members)
            dirn = ", ".join(f"{c:+.3g} {n}" for n, c in members)
            parts.append(f"the data cannot tell apart {combo}: changing them together along the relative "
                         f"direction ({dirn}) leaves the fit unchanged")
    bad = [n for n, ok in zip(names, ident) if not ok]
    good = [n for n, ok in zip(names, ident) if ok]
    return ("; ".join(parts) + f". Infinite intervals: {', '.join(bad)}. "
            + (f"Determined: {', '.join(good)}." if good else "No parameter is determined."))


@dataclass(frozen=True, eq=False)
class Problem:
    """A weighted least-squares problem: measured columns against a model of parameters.

    ``measured`` is (rows, columns) with NaN at gaps; each column's residuals are multiplied by ``weight``
    (its extra weight over its scale); ``typical`` scales the parameters (and their difference steps).
    """

    names: tuple[str, ...]
    units: tuple[str, ...]
    start: np.ndarray
    lower: np.ndarray
    upper: np.ndarray
    columns: tuple[str, ...]
    xname: str
    x: np.ndarray
    measured: np.ndarray
    weight: np.ndarray
    scales: dict[str, float]
    notes: tuple[str, ...] = ()

    @property
    def mask(self) -> np.ndarray:
        return ~np.isnan(self.measured)

    @property
    def typical(self) -> np.ndarray:
        width = self.upper - self.lower
        return np.where(self.start != 0, np.abs(self.start), np.where(np.isfinite(width), width, 1.0))

    def weighted(self, Y: np.ndarray) -> np.ndarray:
        """The weighted residuals of model values ``Y`` (rows, columns), gaps left out."""
        return ((Y - self.measured) * self.weight[None, :])[self.mask]


def least_squares_fit(problem: Problem, evaluate: Callable[[np.ndarray], np.ndarray], *, rel_step: float,
                      level: float, absolute_sigma: bool, rcond: float, max_nfev: int, model_of: Callable[
                          [np.ndarray], tuple[Any, dict[str, float]]], count: Callable[[], int],
                      failure: Callable[[], str]) -> FitResult:
    """Solve ``problem`` with ``evaluate`` ((k, p) parameter sets -> (k, rows, columns) values, NaN: no value).

    The sensitivities are forward differences of relative step ``rel_step`` (of max(|value|, typical)),
    stepping down from an upper bound; ``model_of`` gives the fitted model and initial states,
    ``count`` the model evaluations made, ``failure`` why the last evaluation gave no values.
    """
    hi, typical = problem.upper, problem.typical
    cache: dict[bytes, np.ndarray] = {}  # the model's values at the last point evaluated

    def values(theta: np.ndarray) -> np.ndarray:
        key = theta.tobytes()
        if key not in cache:
            cache.clear()
            cache[key] = evaluate(theta[None, :])[0]
        return cache[key]

    def residual(theta: np.ndarray) -> np.ndarray:
        return problem.weighted(values(theta))

    def jacobian(theta: np.ndarray) -> np.ndarray:
        h = rel_step * np.maximum(np.abs(theta), typical)
        h = np.where(theta + h > hi, -h, h)
        Y = evaluate(theta[None, :] + np.diag(h))
        bad = [j for j in range(theta.size) if not np.all(np.isfinite(problem.weighted(Y[j])))]
        if bad:  # a run beside the point fails (a bound of validity, an event): step the other way
            h[bad] = -h[bad]
            Y[bad] = evaluate(theta[None, :] + np.diag(h)[bad])
            for j in bad:
                if not np.all(np.isfinite(problem.weighted(Y[j]))):
                    raise SimulationError(f"the runs on both sides of {problem.names[j]} = {theta[j]:.6g} give no "
                                          f"values for the data ({failure()}); bound it (bounds) or start elsewhere")
        r0 = residual(theta)
        return np.column_stack([(problem.weighted(y) - r0) / hj for y, hj in zip(Y, h)])

    if not np.all(np.isfinite(residual(problem.start))):
        raise SimulationError(f"the model at the start values gives no values for the data ({failure()}); "
                              "check the model and the start values")
    sol = solve(residual, jacobian, problem.start, problem.lower, hi, typical, max_nfev=max_nfev)
    theta = np.asarray(sol.x, dtype=float)
    J = np.asarray(sol.jac, dtype=float)  # trf evaluates the Jacobian at every accepted point: this is at theta
    Y = values(theta)
    unc = uncertainty(J, problem.weighted(Y), theta, typical, problem.names, level=level,
                      absolute_sigma=absolute_sigma, rcond=rcond)
    unc, notes = _at_bounds(unc, np.asarray(sol.active_mask), theta, problem)
    fitted_model, x0 = model_of(theta)
    import pandas as pd

    cols = problem.columns
    fitted = pd.DataFrame({problem.xname: problem.x, **{c: Y[:, k] for k, c in enumerate(cols)}})
    measured = pd.DataFrame({problem.xname: problem.x, **{c: problem.measured[:, k] for k, c in enumerate(cols)}})
    stats = {f.name: getattr(unc, f.name) for f in fields(Uncertainty)}
    return FitResult(**stats, names=problem.names, units=problem.units, start=problem.start, estimate=theta,
                     level=level, n_residuals=int(problem.mask.sum()), columns=cols, measured=measured,
                     fitted=fitted, column_scale=dict(problem.scales), success=bool(sol.status > 0),
                     message=str(sol.message), nfev=count(), notes=notes, model=fitted_model, x0=x0)


def _at_bounds(unc: Uncertainty, active: np.ndarray, theta: np.ndarray,
               problem: Problem) -> tuple[Uncertainty, tuple[str, ...]]:
    """A parameter that ends on a bound (``active``: -1 lower, +1 upper, the solver's mask) has no
    normal-theory interval: it is reported as not determined by the data (infinite interval), and a
    note names it and its bound (the others' intervals then hold with it fixed there)."""
    notes = problem.notes
    hit = active != 0
    if not hit.any():
        return unc, notes
    from dataclasses import replace

    names = [n for n, h in zip(problem.names, hit) if h]
    where = ", ".join(f"{n} = {theta[j]:.6g} ({'lower' if active[j] < 0 else 'upper'} bound)"
                      for j, n in enumerate(problem.names) if hit[j])
    note = (f"ended on a bound: {where}; the data pull it beyond the range allowed, so it has no interval "
            "(check the model, the columns fitted and the bounds)")
    ident = tuple(i and not h for i, h in zip(unc.identifiable, hit))
    unc = replace(unc, std_error=np.where(hit, np.inf, unc.std_error), ci_low=np.where(hit, -np.inf, unc.ci_low),
                  ci_high=np.where(hit, np.inf, unc.ci_high), identifiable=ident,
                  statement=f"{', '.join(names)} ended on a bound (no interval); without it: {unc.statement}")
    return unc, (*notes, note)
