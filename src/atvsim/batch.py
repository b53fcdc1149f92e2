"""Many runs at once: parameters varied per run, integrated in parallel in compiled code.

:func:`simulate_batch` takes one base model (vehicle, terrain, drive, steer)
and columns of values for any of its parameters, named by path:

- ``vehicle.<symbol>``: any vehicle symbol or field (``vehicle.L2H``,
  ``vehicle.m1``, ``vehicle.B``, ``vehicle.h1c`` ...);
- ``terrain.<field>``: ``terrain.mu``, ``terrain.f_r``, ``terrain.eps_steer``,
  ``terrain.eps_long``, ``terrain.regularisation_speed``;
- ``drive.<field>`` and ``steer.<field>``, down into profiles and the thrust
  split: ``drive.speed`` (a number: constant), ``drive.kp``,
  ``drive.split.front_share``, ``steer.alpha.stop``, ``steer.alpha.duration``,
  ``steer.kp``, ``steer.moment.amplitude`` ...;
- ``x0.<state>``: an initial state (:data:`atvsim.core.state.STATE_NAMES`).

Every run is validated as a single run would be (errors name the run and the
parameter); then all runs are integrated by :func:`atvsim.core.integrate.integrate_batch`
on all cores. The result holds one summary row per run and, if asked,
trajectories decimated to the interval ``dt``, within ``max_memory``.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import pandas as pd

from . import _validate as v
from . import compiled as cp
from .core import integrate as ci
from .core import state as S
from .dynamics import STANDARD_GRAVITY, model_array
from .errors import ConfigError
from .profiles import Constant, Profile, Table
from .simulate import Event, LiftOff, Model, _initial_state
from .terrain import Terrain
from .vehicle import Vehicle

__all__ = ["simulate_batch", "BatchResult", "SUMMARY_COLUMNS", "apply_parameters"]

#: Per-run summary columns of :class:`BatchResult` (after the varied parameters).
SUMMARY_COLUMNS = (
    "run", "status", "event", "event_time_s", "t_final_s", "x1_m", "y1_m", "theta1_rad", "alpha_rad", "v1x_m_s",
    "v1y_m_s", "w1_rad_s", "R1_final_m", "D1_final_m", "max_abs_M_Nm", "min_load_margin", "energy_J",
    "n_events", "nfev", "nsteps", "message",
)

_STATUS = {ci.STATUS_COMPLETED: "completed", ci.STATUS_EVENT: "event", ci.STATUS_FAILED: "failed"}


def _replace_path(obj: Any, path: list[str], value: Any, where: str) -> Any:
    """``obj`` with the field at ``path`` set to ``value`` (frozen dataclasses, validated again)."""
    name = path[0]
    if isinstance(obj, Vehicle):
        if len(path) != 1:
            raise ConfigError(f"{where}: a vehicle parameter has no sub-field ({'.'.join(path)})")
        return obj.replace(**{name: value})
    if not dataclasses.is_dataclass(obj):
        raise ConfigError(f"{where}: {type(obj).__name__} has no field {name!r}")
    fields = {f.name for f in dataclasses.fields(obj) if f.init}
    if isinstance(obj, Profile):
        fields -= set() if isinstance(obj, Table) else {"times", "values"}
    if name not in fields:
        raise ConfigError(f"{where}: {type(obj).__name__} has no parameter {name!r}; allowed are "
                          f"{', '.join(sorted(fields))}")
    if len(path) == 1:
        cur = getattr(obj, name)
        new: Any = value
        if isinstance(cur, Profile) and not isinstance(value, Profile):
            new = Constant(level=float(value))
        return dataclasses.replace(obj, **{name: new})
    return dataclasses.replace(obj, **{name: _replace_path(getattr(obj, name), path[1:], value, where)})


def apply_parameters(vehicle: Vehicle, terrain: Terrain, drive: Any, steer: Any, values: Mapping[str, Any],
                     *, where: str = "parameters") -> tuple[Vehicle, Terrain, Any, Any, dict[str, float]]:
    """The model with ``values`` (path -> value) applied, and the named initial states among them."""
    objs = {"vehicle": vehicle, "terrain": terrain, "drive": drive, "steer": steer}
    x0: dict[str, float] = {}
    for key, val in values.items():
        parts = str(key).split(".")
        head = parts[0]
        if head == "x0":
            if len(parts) != 2 or parts[1] not in S.STATE_NAMES:
                raise ConfigError(f"{where}: {key!r}: expected x0.<state> with a state among "
                                  f"{', '.join(S.STATE_NAMES)}")
            x0[parts[1]] = v.real(f"{where}: {key}", val)
            continue
        if head not in objs or len(parts) < 2:
            raise ConfigError(f"{where}: parameter {key!r}: expected vehicle.X, terrain.X, drive.X, steer.X "
                              "or x0.X")
        try:
            objs[head] = _replace_path(objs[head], parts[1:], val, f"{where}: {key}")
        except ConfigError as exc:
            msg = str(exc)
            raise ConfigError(msg if msg.startswith(where) else f"{where}: {key} = {val!r}: {msg}") from None
        except TypeError as exc:
            raise ConfigError(f"{where}: {key} = {val!r}: {exc}") from None
    return objs["vehicle"], objs["terrain"], objs["drive"], objs["steer"], x0


@dataclass(frozen=True)
class BatchResult:
    """Runs of :func:`simulate_batch`.

    Attributes
    ----------
    summary : pandas.DataFrame
        One row per run: the varied parameters, then :data:`SUMMARY_COLUMNS`
        (status ``"completed"``, ``"event"``, ``"failed"`` or ``"invalid"``).
    times : ndarray or None
        Output times of the trajectories, s.
    trajectories : ndarray or None
        States, shape (runs, len(times), N_STATE) (:data:`atvsim.core.state.STATE_NAMES`);
        rows after a run stopped are NaN.
    """

    summary: pd.DataFrame
    times: np.ndarray | None = None
    trajectories: np.ndarray | None = None

    def to_pandas(self) -> pd.DataFrame:
        """The summary table."""
        return self.summary

    def trajectory(self, run: int) -> pd.DataFrame:
        """The kept trajectory of one run as a table (``t_s`` and the states)."""
        if self.trajectories is None or self.times is None:
            raise ConfigError("trajectory(): the batch ran with trajectories=False")
        if not 0 <= run < self.trajectories.shape[0]:
            raise ConfigError(f"trajectory({run}): runs are 0..{self.trajectories.shape[0] - 1}")
        cols = {"t_s": self.times}
        for i, name in enumerate(S.STATE_NAMES):
            cols[name] = self.trajectories[run, :, i]
        return pd.DataFrame(cols)

    def plot(self, ax: Any = None, **kw: Any) -> Any:
        """Front-CG paths of the kept trajectories (or final positions without them); returns the axes."""
        from .plot import new_figure

        if ax is None:
            _, ax = new_figure()
        if self.trajectories is not None:
            for r in range(self.trajectories.shape[0]):
                ax.plot(self.trajectories[r, :, S.X1], self.trajectories[r, :, S.Y1], lw=0.8, **kw)
        else:
            ax.plot(self.summary.x1_m, self.summary.y1_m, "o", ms=3, **kw)
        ax.set_xlabel("x1 / m")
        ax.set_ylabel("y1 / m")
        ax.set_aspect("equal", adjustable="datalim")
        return ax


def _columns(vary: Mapping[str, Any] | pd.DataFrame | None) -> tuple[dict[str, np.ndarray], int]:
    if vary is None:
        return {}, 1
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
    vehicle: Vehicle,
    terrain: Terrain,
    drive: Any,
    steer: Any,
    t_end: float,
    *,
    vary: Mapping[str, Any] | pd.DataFrame | None = None,
    x0: Mapping[str, float] | None = None,
    method: str = "ros4",
    rtol: float = 1e-6,
    atol: float = 1e-8,
    h: float = 0.0,
    max_step: float = math.inf,
    max_steps: int = 1_000_000,
    events: Sequence[Event] = (LiftOff(),),
    gravity: float = STANDARD_GRAVITY,
    trajectories: bool = False,
    dt: float | None = None,
    max_memory: float = 512e6,
    threads: int | None = None,
    invalid: str = "raise",
    formulation: str = "consistent",
) -> BatchResult:
    """Simulate many variants of one model in parallel (compiled methods only).

    Parameters
    ----------
    vehicle, terrain, drive, steer
        The base model, as for :func:`atvsim.simulate`.
    t_end : float
        End time of every run, s.
    vary : mapping of str to array-like, or DataFrame, optional
        Columns of per-run values by parameter path (module docstring); all
        the same length (the number of runs). Default: one run of the base.
    x0 : mapping, optional
        Initial states shared by all runs (``x0.<state>`` columns override).
    method : str, optional
        ``"ros4"`` (default), ``"ros23"``, ``"dopri5"`` or ``"rk4"``.
    rtol, atol, h, max_step, max_steps, events, gravity
        As for :func:`atvsim.simulate`.
    trajectories : bool, optional
        Keep the states at every ``dt`` (default False: summaries only).
    dt : float, optional
        Interval of kept trajectories, s (default t_end / 100).
    max_memory : float, optional
        Bytes the kept trajectories may take (default 512 MB); more is an error
        that says how much it would take.
    threads : int, optional
        Threads for the parallel loop (default: numba's, all cores).
    formulation : str, optional
        ``"consistent"`` (default) or ``"paper"``.
    invalid : str, optional
        A run whose parameters fail validation: ``"raise"`` (default: a
        :class:`ConfigError` naming the run) or ``"record"`` (the run is not
        integrated; its status is ``"invalid"`` and its message the error;
        used by Monte Carlo sweeps, whose samples may fall outside a range).

    Returns
    -------
    BatchResult
    """
    code = cp.method_code(method)
    t_end = v.real("t_end", t_end, gt=0, le=1e7, unit="s")
    rtol = v.real("rtol", rtol, gt=0, lt=1)
    atol = v.real("atol", atol, gt=0)
    h = v.real("h", h, ge=0, unit="s")
    if method == "rk4" and h == 0:
        h = 1e-3
    if not (isinstance(max_steps, int) and max_steps > 0):
        raise ConfigError(f"max_steps = {max_steps!r}: expected an integer > 0")
    mem = v.real("max_memory", max_memory, gt=0, unit="bytes")
    if invalid not in ("raise", "record"):
        raise ConfigError(f"invalid = {invalid!r}: expected 'raise' or 'record'")
    cols, n = _columns(vary)
    if trajectories:
        step = v.real("dt", dt if dt is not None else t_end / 100, gt=0, le=t_end, unit="s")
        n_out = int(np.floor(t_end / step + 1e-9)) + 1
        t_out = np.linspace(0.0, (n_out - 1) * step, n_out)
        need = float(n) * n_out * S.N_STATE * 8
        if need > mem:
            raise ConfigError(f"trajectories of {n} runs x {n_out} times need {need / 1e6:.1f} MB > max_memory = "
                              f"{mem / 1e6:.1f} MB: raise max_memory, coarsen dt, or split the runs (atvsim sweep)")
    else:
        t_out = np.array([t_end])
    # build and validate every run
    P_rows, C_rows, X_rows, B_rows = [], [], [], []
    cache: dict[Any, tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]] = {}
    bad: dict[int, str] = {}
    good_example: tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray] | None = None
    for r in range(n):
        values = {k: (col[r].item() if hasattr(col[r], "item") else col[r]) for k, col in cols.items()}
        key = tuple(values.items())
        if key not in cache:
            try:
                veh, ter, drv, st, x0r = apply_parameters(vehicle, terrain, drive, steer, values, where=f"run {r}")
            except ConfigError as exc:
                if invalid == "raise":
                    raise
                bad[r] = str(exc)
                P_rows.append(np.full(0, np.nan))
                C_rows.append(np.zeros(0))
                X_rows.append(np.zeros(0))
                B_rows.append(np.zeros(0))
                continue
            if ter.core_kind is None:
                raise ConfigError(f"run {r}: compiled batches need a built-in terrain (FirmGround, SoftGround)")
            if ter.regularisation_speed <= 0:
                raise ConfigError(f"run {r}: terrain.regularisation_speed = 0: time simulation needs a value > 0")
            model = Model(veh, ter, drv, st, gravity=gravity, formulation=formulation)
            x_init = _initial_state(model, {**(x0 or {}), **x0r} or None)
            cache[key] = (model.p,
                          cp.control_array(veh, ter, drv, st, events, gravity), x_init,
                          cp.breakpoints_array(drv, st))
        p_arr, c_arr, x_arr, b_arr = cache[key]
        good_example = cache[key]
        P_rows.append(p_arr)
        C_rows.append(c_arr)
        X_rows.append(x_arr)
        B_rows.append(b_arr)
    if bad:  # invalid runs: integrate a valid stand-in for zero time, then mark them
        if good_example is None:
            good_example = (model_array(vehicle, terrain, gravity=gravity, formulation=formulation),
                            cp.control_array(vehicle, terrain, drive, steer, events, gravity),
                            _initial_state(Model(vehicle, terrain, drive, steer, gravity=gravity), x0 or None),
                            cp.breakpoints_array(drive, steer))
        for r in bad:
            P_rows[r], C_rows[r], X_rows[r], B_rows[r] = good_example
    Pm = np.vstack(P_rows)
    width = max(c.size for c in C_rows)
    Cm = np.zeros((n, width))
    for r, c in enumerate(C_rows):
        Cm[r, : c.size] = c
    nb = max(1, max(b.size for b in B_rows))
    Bm = np.zeros((n, nb))
    NB = np.zeros(n, dtype=np.int64)
    for r, b in enumerate(B_rows):
        Bm[r, : b.size] = b
        NB[r] = b.size
    Xm = np.vstack(X_rows)
    Y = np.full((n, t_out.size, S.N_STATE), np.nan)
    XF = np.zeros((n, S.N_STATE))
    EV = np.zeros((n, 16, 3))
    INFO = np.zeros((n, ci.INFO_SIZE))
    if threads is not None:
        import numba

        numba.set_num_threads(int(v.real("threads", threads, ge=1, le=numba.config.NUMBA_NUM_THREADS)))
    ci.integrate_batch(Pm, Cm, Xm, t_end, t_out, Bm, NB, code, rtol, atol, h,
                       max_step if math.isfinite(max_step) else 1e300, max_steps, Y, XF, EV, INFO)
    summary = _summary(cols, n, XF, EV, INFO, method)
    if bad:
        rows = sorted(bad)
        summary.loc[rows, "status"] = "invalid"
        summary.loc[rows, "message"] = [bad[r] for r in rows]
        num = [c for c in SUMMARY_COLUMNS if c not in ("run", "status", "event", "message", "n_events", "nfev",
                                                      "nsteps")]
        summary.loc[rows, num] = np.nan
        if trajectories:
            Y[rows] = np.nan
    if trajectories:
        return BatchResult(summary=summary, times=t_out, trajectories=Y)
    return BatchResult(summary=summary)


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
    first_time = np.where(n_ev > 0, EV[:, 0, 1], np.nan)
    messages = []
    for r in range(n):
        if status[r] == ci.STATUS_FAILED:
            messages.append(cp.failure_message(method, INFO[r]))
        elif status[r] == ci.STATUS_EVENT:
            messages.append(f"{cp.EVENT_NAMES[ev_id[r]]} at t = {INFO[r, ci.INFO_T]:.6g} s")
        else:
            messages.append("")
    data: dict[str, Any] = {k: col for k, col in cols.items()}
    data.update({
        "run": np.arange(n),
        "status": [_STATUS[s] for s in status],
        "event": [cp.EVENT_NAMES.get(e, "") if e >= 0 else "" for e in ev_id],
        "event_time_s": first_time,
        "t_final_s": INFO[:, ci.INFO_T],
        "x1_m": XF[:, S.X1], "y1_m": XF[:, S.Y1], "theta1_rad": XF[:, S.THETA1], "alpha_rad": XF[:, S.ALPHA],
        "v1x_m_s": v1x, "v1y_m_s": v1y, "w1_rad_s": w1, "R1_final_m": R1, "D1_final_m": D1,
        "max_abs_M_Nm": INFO[:, ci.INFO_MAX_ABS_M], "min_load_margin": INFO[:, ci.INFO_MIN_MARGIN],
        "energy_J": INFO[:, ci.INFO_ENERGY], "n_events": n_ev, "nfev": INFO[:, ci.INFO_NFEV].astype(np.int64),
        "nsteps": INFO[:, ci.INFO_NSTEPS].astype(np.int64), "message": messages,
    })
    return pd.DataFrame(data)
