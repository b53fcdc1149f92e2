"""The compiled backend: the whole time loop of `atvsim.core.integrate` in compiled code.

Used by `atvsim.simulate` when the method is a compiled one (`METHODS`
entries with backend ``"compiled"``) and by batches and sweeps. The model's
parameter and control arrays come from `Model`; this module only calls the
integrator and reads its status, events and counters back.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

import numpy as np

from ..core import integrate as ci
from ..core import state as S
from ..errors import ConfigError, SimulationError
from ..model.events import event_by_id
from .assembly import Model, named_state
from .options import METHODS, SolverOptions
from .results import EventRecord
from .runs import RawRun

__all__ = ["run", "simulate", "failure_message", "FAIL_REASONS", "STATUS_NAMES", "event_records"]

#: Failure reasons by core code.
FAIL_REASONS = {ci.FAIL_NONFINITE: "non-finite derivative", ci.FAIL_SINGULAR: "singular dynamics matrix",
                ci.FAIL_MAX_STEPS: "too many steps", ci.FAIL_STEP_SIZE: "step size too small"}
#: Run status by core code.
STATUS_NAMES = {ci.STATUS_COMPLETED: "completed", ci.STATUS_EVENT: "event", ci.STATUS_FAILED: "failed"}


def failure_message(method: str, info: np.ndarray) -> str:
    """Why and where a compiled run failed, from its ``info`` array: method, time, step, reason."""
    code = int(info[ci.INFO_FAIL])
    reason = FAIL_REASONS.get(code, "failure")
    if code == ci.FAIL_NONFINITE:
        reason += f" of {S.STATE_NAMES[int(info[ci.INFO_FAIL_INDEX])]}"
    return f"solver {method!r} failed at t = {info[ci.INFO_T]:.6g} s (step {info[ci.INFO_H]:.3g} s): {reason}"


def nonfinite_input_message(model: Model, t: float, x: np.ndarray) -> str | None:
    """The message naming the non-finite inputs at ``(t, x)`` (the solve_ivp path's wording), if any."""
    try:
        model.solve(t, x)
    except SimulationError as exc:
        return str(exc) if str(exc).startswith("non-finite input") else None
    return None


def check_model(model: Model, method: str) -> None:
    """Refuse what the compiled methods cannot run (user terrain models)."""
    if not model.compiled:
        raise ConfigError(f"method = {method!r}: compiled methods need a built-in terrain (FirmGround, SoftGround); "
                          f"{type(model.terrain).__name__} runs with a solve_ivp method such as 'LSODA'")


def step_settings(options: SolverOptions) -> tuple[float, float, int, bool]:
    """(h, max_step, max_steps, fixed) as the core integrator takes them."""
    fixed = options.fixed_step or not options.info.adaptive
    h = options.fixed_step_size if fixed else options.first_step
    max_step = options.max_step if math.isfinite(options.max_step) else 1e300
    return h, max_step, options.max_steps, options.fixed_step


def run(p: np.ndarray, c: np.ndarray, x0: np.ndarray, t_end: float, t_out: np.ndarray, breaks: np.ndarray,
        method: str, rtol: float, atol: float, h: float, max_step: float, max_steps: int,
        fixed_step: bool = False, max_events: int = 64) -> dict[str, Any]:
    """One compiled integration; returns the raw arrays (``y``, ``x_final``, ``events``, ``info``)."""
    x0 = np.asarray(x0, dtype=float)
    y = np.zeros((t_out.size, x0.shape[0]))
    xf = np.zeros(x0.shape[0])
    ev = np.zeros((max_events, 3))
    info = np.zeros(ci.INFO_SIZE)
    ci.integrate(p, c, np.asarray(x0, dtype=float), 0.0, float(t_end), t_out, breaks, METHODS[method].code,
                 rtol, atol, h, max_step if math.isfinite(max_step) else 1e300, int(max_steps), bool(fixed_step),
                 y, xf, ev, info)
    n = int(info[ci.INFO_N_OUT])
    return {"y": y[:n], "x_final": xf, "events": ev[: int(info[ci.INFO_N_EVENTS])], "info": info}


def event_records(model: Model, ev_rows: np.ndarray) -> list[EventRecord]:
    """Event records from the integrator's ``(id, time, terminal)`` rows."""
    by_id = {ev.core_id: ev for ev in model.events}
    out = []
    for k, te, _ in ev_rows:
        ev = by_id.get(int(k))
        if ev is None:  # pragma: no cover - the core reports only packed events
            ev = event_by_id(int(k))()
        out.append(EventRecord(ev.name, float(te), ev.terminal, ev.describe(float(te))))
    return out


def simulate(model: Model, x0: np.ndarray, t_end: float, t_out: np.ndarray, options: SolverOptions,
             progress: Callable[[float], None] | None = None) -> RawRun:
    """Integrate ``model`` from ``x0`` at t = 0 to ``t_end`` in compiled code."""
    check_model(model, options.method)
    h, max_step, max_steps, fixed = step_settings(options)
    raw = run(model.params, model.controls, x0, t_end, t_out, np.asarray(model.breakpoints), options.method,
              options.rtol, options.atol, h, max_step, max_steps, fixed, options.max_events)
    info = raw["info"]
    records = event_records(model, raw["events"])
    t_all = t_out[: raw["y"].shape[0]]
    Y = raw["y"]
    status = STATUS_NAMES[int(info[ci.INFO_STATUS])]
    t_reach = float(info[ci.INFO_T])
    message = "completed"
    if status == "event":
        t_all = np.append(t_all, t_reach)
        Y = np.vstack([Y, raw["x_final"].reshape(1, -1)])
        message = next((r.message for r in records if r.terminal and r.time == t_reach), "event")
    elif status == "failed":
        message = f"{failure_message(options.method, info)} (state {named_state(raw['x_final'])})"
        if int(info[ci.INFO_FAIL]) == ci.FAIL_NONFINITE:
            message = nonfinite_input_message(model, t_reach, raw["x_final"]) or message
    if progress is not None:
        progress(t_reach)
    return RawRun(t=t_all, Y=Y, status=status, message=message, events=records, nfev=int(info[ci.INFO_NFEV]),
                  nsteps=int(info[ci.INFO_NSTEPS]))
