"""Many runs at once: parameters varied per run, integrated in parallel in compiled code.

`simulate_batch` takes one assembled `Model` and columns of values for any of
its parameters, named by path (`Model.with_parameters`):

- ``vehicle.<symbol>``: any vehicle symbol or field (``vehicle.L2H``,
  ``vehicle.m1``, ``vehicle.B``, ``vehicle.h1c`` ...);
- ``terrain.<field>``: ``terrain.mu``, ``terrain.f_r``, ``terrain.eps_steer``,
  ``terrain.eps_long``, ``terrain.regularisation_speed``;
- ``drive.<field>`` and ``steer.<field>``, down into profiles and the thrust
  split: ``drive.speed`` (a number: constant), ``drive.kp``,
  ``drive.split.front_share``, ``steer.alpha.stop``, ``steer.alpha.duration``,
  ``steer.kp``, ``steer.moment.amplitude`` ...;
- ``x0.<state>``: an initial state (``atvsim.core.state.STATE_NAMES``).

Every run is validated as a single run would be (errors name the run and the
parameter); then all runs are integrated by ``atvsim.core.integrate.integrate_batch``
on all cores. The result is a `TimeResponse` with a trace axis and one summary
row per run; trajectories are kept only if asked, within ``max_memory``.
"""

from __future__ import annotations

import os
from collections.abc import Mapping
from typing import TYPE_CHECKING, Any

import numpy as np

from .. import _validate as v
from ..core import events as ce
from ..core import integrate as ci
from ..core import state as S
from ..errors import ConfigError
from ..model.events import event_by_id
from . import compiled as cb
from ..model.assembly import Model
from .options import METHODS, SolverOptions
from .results import TimeResponse
from .runs import output_columns, response_labels
from .simulation import MAX_T_END, compiled_options

if TYPE_CHECKING:
    import pandas as pd

__all__ = ["simulate_batch", "SUMMARY_COLUMNS"]

#: Per-run summary columns (after the varied parameters).
SUMMARY_COLUMNS = (
    "run", "status", "event", "event_time_s", "t_final_s", "x1_m", "y1_m", "theta1_rad", "alpha_rad", "v1x_m_s",
    "v1y_m_s", "w1_rad_s", "R1_final_m", "D1_final_m", "max_abs_M_Nm", "min_load_margin", "energy_J",
    "n_events", "nfev", "nsteps", "message",
)


def _columns(vary: Mapping[str, Any] | pd.DataFrame | None) -> tuple[dict[str, np.ndarray], int]:
    if vary is None:
        return {}, 1
    import pandas as pd  # imported when needed: pandas takes 0.25 s to import

    items = vary.items() if not isinstance(vary, pd.DataFrame) else ((c, vary[c].to_numpy()) for c in vary.columns)
    cols: dict[str, np.ndarray] = {}
    n = None
    for key, val in items:
        arr = np.asarray(val)
        if arr.ndim == 0:
            arr = arr.reshape(1)
        if arr.ndim != 1:
            raise ConfigError(f"vary[{key!r}]: expected a 1-D column of values, got shape {arr.shape}")
        if n is None:
            n = arr.size
        elif arr.size != n:
            raise ConfigError(f"vary[{key!r}]: {arr.size} values, but other columns have {n}")
        cols[str(key)] = arr
    if n == 0:
        raise ConfigError("vary: the columns are empty (no runs)")
    return cols, 1 if n is None else n


def simulate_batch(
    model: Model,
    t_end: float,
    *,
    vary: Mapping[str, Any] | pd.DataFrame | None = None,
    x0: Mapping[str, float] | None = None,
    options: SolverOptions | None = None,
    trajectories: bool = False,
    max_memory: float = 512e6,
    threads: int | None = None,
    invalid: str = "raise",
    **solver: Any,
) -> TimeResponse:
    """Simulate many variants of one model in parallel (compiled methods only).

    Parameters
    ----------
    model : Model
        The base model.
    t_end : float
        End time of every run, s.
    vary : mapping of str to array-like, or DataFrame, optional
        Columns of per-run values by parameter path (module docstring); all
        the same length (the number of runs). Default: one run of the base.
    x0 : mapping, optional
        Initial states shared by all runs (``x0.<state>`` columns override).
    options : SolverOptions, optional
        As for `atvsim.simulate`; the method must be a compiled one (default here ``"ros4"``).
    trajectories : bool, optional
        Keep the states, inputs and outputs at the output times (``options.dt``);
        default False: the summaries only.
    max_memory : float, optional
        Bytes the kept trajectories may take (default 512 MB); more is an error
        that says how much it would take.
    threads : int, optional
        Threads that share the runs (default: numba's thread count, all cores; the compiled
        integrators release the GIL).
    invalid : str, optional
        A run whose parameters fail validation: ``"raise"`` (default: a
        `ConfigError` naming the run) or ``"record"`` (the run is not
        integrated; its status is ``"invalid"`` and its message the error;
        used by Monte Carlo sweeps, whose samples may fall outside a range).
    **solver
        Single `SolverOptions` fields overriding ``options``.

    Returns
    -------
    TimeResponse
        With a trace axis (one trace per run) and ``summary``, one row per run:
        the varied parameters, then `SUMMARY_COLUMNS` (status ``"completed"``,
        ``"event"``, ``"failed"`` or ``"invalid"``).
    """
    opts = compiled_options(model, options, solver, "a batch")
    t_end = v.real("t_end", t_end, gt=0, le=MAX_T_END, unit="s")
    mem = v.real("max_memory", max_memory, gt=0, unit="bytes")
    if invalid not in ("raise", "record"):
        raise ConfigError(f"invalid = {invalid!r}: expected 'raise' or 'record'")
    cols, n = _columns(vary)
    if trajectories:
        t_out = opts.output_times(t_end)
        sl, il, ol = response_labels(model)
        need = float(n) * t_out.size * (model.n_state + len(il) + len(ol)) * 8
        if need > mem:
            raise ConfigError(f"trajectories of {n} runs x {t_out.size} times need {need / 1e6:.1f} MB > max_memory "
                              f"= {mem / 1e6:.1f} MB: raise max_memory, coarsen dt, or split the runs (atvsim sweep)")
    else:
        t_out = np.array([t_end])
    models, x_rows, bad = _run_models(model, cols, n, opts, x0, invalid)
    stand_in = next((m for m in models if m is not None), model)
    runs = [m if m is not None else stand_in for m in models]
    Pm, Cm, Bm, NB = _pack(runs)
    Xm = np.vstack(x_rows)
    Y = np.full((n, t_out.size, model.n_state), np.nan)
    XF = np.zeros((n, model.n_state))
    EV = np.zeros((n, opts.max_events, ce.N_RECORD))
    INFO = np.zeros((n, ci.INFO_SIZE))
    if threads is not None:
        threads = v.integer("threads", threads, ge=1, le=os.cpu_count() or 1)
    h, max_step, max_steps, _ = cb.step_settings(opts)
    ci.integrate_batch(Pm, Cm, Xm, t_end, t_out, Bm, NB, METHODS[opts.method].code, opts.rtol, opts.atol, h,
                       max_step, max_steps, Y, XF, EV, INFO, threads=threads)
    summary = _summary(cols, n, XF, EV, INFO, opts.method)
    if bad:
        rows = sorted(bad)
        summary.loc[rows, "status"] = "invalid"
        summary.loc[rows, "message"] = [bad[r] for r in rows]
        num = [c for c in SUMMARY_COLUMNS if c not in ("run", "status", "event", "message", "n_events", "nfev",
                                                      "nsteps")]
        summary.loc[rows, num] = np.nan
    statuses = tuple(summary["status"])
    events = tuple(tuple(cb.event_records(runs[r], EV[r, : int(INFO[r, ci.INFO_N_EVENTS])])) if r not in bad else ()
                   for r in range(n))
    sl, il, ol = response_labels(model)
    time, states, inputs, outputs = _traces(model, runs, bad, t_out, Y, trajectories)
    return TimeResponse(time=time, states=states, inputs=inputs, outputs=outputs, state_labels=sl,
                        input_labels=il, output_labels=ol, status=statuses, message=tuple(summary["message"]),
                        success=tuple(s not in ("failed", "invalid") for s in statuses), events=events,
                        nfev=tuple(int(x) for x in summary["nfev"]), model=tuple(models), summary=summary,
                        kind="dynamics")


def _run_models(model: Model, cols: dict[str, np.ndarray], n: int, opts: SolverOptions,
                x0: Mapping[str, float] | None, invalid: str) -> tuple[list[Model | None], list[np.ndarray], dict[int, str]]:
    """Each run's model and initial state (equal rows share them), and the invalid runs' errors (``invalid="record"``)."""
    models: list[Model | None] = []
    x_rows: list[np.ndarray] = []
    bad: dict[int, str] = {}
    cache: dict[Any, tuple[Model, np.ndarray]] = {}
    for r in range(n):
        values = {k: (col[r].item() if hasattr(col[r], "item") else col[r]) for k, col in cols.items()}
        key = tuple(values.items())
        if key not in cache:
            try:
                m, x0r = model.with_parameters(values, where=f"run {r}")
                cb.check_model(m, opts)
                cache[key] = (m, m.initial_state({**(x0 or {}), **x0r} or None))
            except ConfigError as exc:
                if invalid == "raise":
                    raise
                bad[r] = str(exc)
                models.append(None)
                x_rows.append(model.initial_state(x0 or None))
                continue
        m, xi = cache[key]
        models.append(m)
        x_rows.append(xi)
    return models, x_rows, bad


def _pack(runs: list[Model]) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """The runs' parameter, control and breakpoint arrays as rows (controls and breakpoints zero-padded),
    and the number of breakpoints of each run."""
    n = len(runs)
    Pm = np.vstack([m.params for m in runs])
    Cm = np.zeros((n, max(m.controls.size for m in runs)))
    Bm = np.zeros((n, max(1, max(m.breakpoints.size for m in runs))))
    NB = np.zeros(n, dtype=np.int64)
    for r, m in enumerate(runs):
        Cm[r, : m.controls.size] = m.controls
        Bm[r, : m.breakpoints.size] = m.breakpoints
        NB[r] = m.breakpoints.size
    return Pm, Cm, Bm, NB


def _traces(model: Model, runs: list[Model], bad: dict[int, str], t_out: np.ndarray, Y: np.ndarray,
            trajectories: bool) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """(time, states, inputs, outputs) of the batch's response: the output columns of every valid run's
    rows that were reached, or empty traces without ``trajectories``."""
    sl, il, ol = response_labels(model)
    n = len(runs)
    if not trajectories:
        return np.zeros(0), np.zeros((n, 0, len(sl))), np.zeros((n, 0, len(il))), np.zeros((n, 0, len(ol)))
    states = np.full((n, t_out.size, len(sl)), np.nan)
    inputs = np.full((n, t_out.size, len(il)), np.nan)
    outputs = np.full((n, t_out.size, len(ol)), np.nan)
    for r in range(n):
        if r in bad:
            continue
        rows_ok = ~np.any(np.isnan(Y[r]), axis=1)
        if rows_ok.any():
            s_, i_, o_ = output_columns(runs[r], t_out[rows_ok], Y[r][rows_ok])
            states[r, rows_ok], inputs[r, rows_ok], outputs[r, rows_ok] = s_, i_, o_
    return t_out, states, inputs, outputs


def _summary(cols: dict[str, np.ndarray], n: int, XF: np.ndarray, EV: np.ndarray, INFO: np.ndarray,
             method: str) -> pd.DataFrame:
    status = INFO[:, ci.INFO_STATUS].astype(int)
    ev_id = INFO[:, ci.INFO_EVENT].astype(int)
    v1x, v1y, w1 = XF[:, S.V1X], XF[:, S.V1Y], XF[:, S.W1]
    speed = np.hypot(v1x, v1y)
    with np.errstate(divide="ignore", invalid="ignore"):
        R1 = np.where(w1 != 0, speed / np.abs(w1), np.inf)
        D1 = np.where(w1 != 0, -v1y / np.where(w1 != 0, w1, 1.0), 0.0)
    n_ev = INFO[:, ci.INFO_N_EVENTS].astype(int)
    first_time = np.where(n_ev > 0, EV[:, 0, ce.REC_TIME], np.nan)
    messages = []
    names = []
    for r in range(n):
        names.append(event_by_id(int(ev_id[r])).name if ev_id[r] >= 0 else "")
        if status[r] == ci.STATUS_FAILED:
            messages.append(cb.failure_message(method, INFO[r]))
        elif status[r] == ci.STATUS_EVENT:
            messages.append(f"{names[-1]} at t = {INFO[r, ci.INFO_T]:.6g} s")
        else:
            messages.append("")
    data: dict[str, Any] = {k: col for k, col in cols.items()}
    data.update({
        "run": np.arange(n),
        "status": [cb.STATUS_NAMES[s] for s in status],
        "event": names,
        "event_time_s": first_time,
        "t_final_s": INFO[:, ci.INFO_T],
        "x1_m": XF[:, S.X1], "y1_m": XF[:, S.Y1], "theta1_rad": XF[:, S.THETA1], "alpha_rad": XF[:, S.ALPHA],
        "v1x_m_s": v1x, "v1y_m_s": v1y, "w1_rad_s": w1, "R1_final_m": R1, "D1_final_m": D1,
        "max_abs_M_Nm": INFO[:, ci.INFO_MAX_ABS_M], "min_load_margin": INFO[:, ci.INFO_MIN_MARGIN],
        "energy_J": INFO[:, ci.INFO_ENERGY], "n_events": n_ev, "nfev": INFO[:, ci.INFO_NFEV].astype(np.int64),
        "nsteps": INFO[:, ci.INFO_NSTEPS].astype(np.int64), "message": messages,
    })
    import pandas as pd  # imported when needed: pandas takes 0.25 s to import

    return pd.DataFrame(data)

