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

from ..core import events as ce
from ..core import integrate as ci
from ..core import outputs as co
from ..core import params as P
from ..core import state as S
from ..errors import ConfigError
from ..model.events import event_by_id
from ..model.assembly import Model, named_state
from .options import METHODS, SolverOptions
from .results import EventRecord
from .runs import RawRun

__all__ = ["run", "simulate", "failure_message", "band_cause", "FAIL_REASONS", "STATUS_NAMES", "event_records"]

#: Failure reasons by core code.
FAIL_REASONS = {ci.FAIL_NONFINITE: "non-finite derivative", ci.FAIL_SINGULAR: "singular dynamics matrix",
                ci.FAIL_MAX_STEPS: "too many steps", ci.FAIL_STEP_SIZE: "step size too small",
                ci.FAIL_STEP_BUDGET: "too many steps ahead"}
#: Run status by core code.
STATUS_NAMES = {ci.STATUS_COMPLETED: "completed", ci.STATUS_EVENT: "event", ci.STATUS_FAILED: "failed"}


def failure_message(method: str, info: np.ndarray) -> str:
    """Why and where a compiled run failed, from its ``info`` array: method, time, step, reason."""
    code = int(info[ci.INFO_FAIL])
    reason = FAIL_REASONS.get(code, "failure")
    if code == ci.FAIL_NONFINITE:
        i = int(info[ci.INFO_FAIL_INDEX])
        reason += f" of {S.STATE_NAMES[i]}" if i < len(S.STATE_NAMES) else f" of state {i} (a drive or steering state)"
    elif code == ci.FAIL_STEP_BUDGET:
        reason += (f": stopped early, at the rate of its recent steps (mean {info[ci.INFO_MEAN_H]:.3g} s) the run "
                   f"would need about {info[ci.INFO_NEED]:.3g} steps, more than max_steps")
    return f"solver {method!r} failed at t = {info[ci.INFO_T]:.6g} s (step {info[ci.INFO_H]:.3g} s): {reason}"


#: How near the edge of the friction band (as a fraction of its half-width) a road wheel's sliding
#: speed must be for `band_cause` to name it.
BAND_EDGE_SHARE = 0.1


def band_cause(model: Model, t: float, x: np.ndarray) -> str | None:
    """Why a run on point contacts takes tiny steps, if a road wheel sits at the edge of the friction band.

    On firm ground a road wheel whose lateral force is set by the balance slides inside the band
    ``|s| < eps`` (``eps`` the terrain's ``regularisation_speed``); when that force nears the
    wheel's friction limit, ``|s|`` nears ``eps``, where the regularised law has a kink (the slope
    ``c N / eps`` drops to 0). The Rosenbrock stages must then stay on one side of it, and the steps
    shrink towards `friction_time_scale` (docs/performance.md, "Runs that should be easy"). Returns one
    sentence naming the wheel, or None if no wheel is within `BAND_EDGE_SHARE` of the edge.
    """
    p = model.params
    eps = float(model.terrain.regularisation_speed)
    if not model.compiled or p[P.TERRAIN_KIND] != P.TERRAIN_FIRM or eps <= 0.0:
        return None
    table = model.output_table(np.array([float(t)]), np.asarray(x, dtype=float).reshape(1, -1))
    st, out = table["states"][0], table["outputs"][0]
    names = list(co.OUTPUT_NAMES)
    units = ((model.vehicle.front, st[S.V1Y], st[S.W1], "front"),
             (model.vehicle.rear, out[names.index("v2y")], out[names.index("w2")], "rear"))
    best: tuple[float, str, int, float] | None = None
    for unit, vy, w, tag in units:
        n, L = unit.road_wheels, unit.contact_length
        for k in range(n):
            share = abs(vy + w * (0.5 * L - k * L / (n - 1.0))) / eps
            if abs(share - 1.0) <= BAND_EDGE_SHARE and (best is None or abs(share - 1.0) < abs(best[0] - 1.0)):
                best = (share, tag, k + 1, float(vy + w * (0.5 * L - k * L / (n - 1.0))))
    if best is None:
        return None
    share, tag, k, s = best
    return (f"road wheel {k} of the {tag} unit slides sideways at {share:.3f} of the friction band's half-width "
            f"(sliding speed {s:.3g} m/s, regularisation_speed = {eps:g} m/s): near the band's edge the steps "
            f"shrink towards its time scale eps / (c g) = {friction_time_scale(model):.2g} s; a wider band "
            "(a larger regularisation_speed) or a larger max_steps lets the run finish (docs/performance.md, "
            "'Runs that should be easy')")


#: Largest |h lambda| on the negative real axis for which classical RK4 is stable (2.785; Hairer &
#: Wanner, Solving ODEs II, Fig. IV.2.1); dopri5's interval is longer (3.3), so one bound serves both.
EXPLICIT_STABILITY = 2.785


def friction_time_scale(model: Model) -> float:
    """The relaxation time of a track sliding inside the friction band, s.

    The regularised friction force of a track is ``c N s / v_r`` for a sliding
    speed ``s`` inside the band ``|s| < v_r`` (``c`` the larger resistance
    coefficient, ``N`` its normal load, ``v_r`` the terrain's
    ``regularisation_speed``): on a unit of mass ``N / g`` that is a decay
    rate ``c g / v_r``, and its inverse is the time scale returned. On a soil
    (no constant coefficients; ``v_r`` smooths the compaction resistance's
    direction) ``c = 1`` is taken, a bound of that resistance per load.
    """
    c = max(model.terrain.coefficients)
    if c <= 0.0:  # a soil: its forces come from the shear law; 1 bounds its compaction resistance per load
        c = 1.0
    return float(model.terrain.regularisation_speed) / (c * float(model.gravity))


def check_model(model: Model, options: SolverOptions) -> None:
    """Refuse what the compiled methods cannot run.

    A user terrain model (the compiled methods know the built-in ones), and a
    fixed step of an explicit method (``Method.explicit``: rk4, dopri5 with ``fixed_step``) above
    its stability limit on the friction band, ``EXPLICIT_STABILITY`` times
    `friction_time_scale`: there the sliding speeds of the tracks oscillate
    from step to step and the result is wrong without any error being raised.
    """
    method = options.method
    if not model.compiled:
        raise ConfigError(f"method = {method!r}: compiled methods need a built-in terrain (FirmGround, SoftGround); "
                          f"{type(model.terrain).__name__} runs with a solve_ivp method such as 'LSODA'")
    if options.info.explicit and (options.fixed_step or not options.info.adaptive):
        limit = EXPLICIT_STABILITY * friction_time_scale(model)
        h = options.fixed_step_size
        if h > limit:
            raise ConfigError(
                f"step = {h:g} s: method = {method!r} with a fixed step is unstable above {limit:.3g} s on this "
                f"terrain (friction band regularisation_speed = {model.terrain.regularisation_speed:g} m/s); "
                "give step <= that, or use an adaptive method such as 'ros4' or 'LSODA'")


def step_settings(options: SolverOptions) -> tuple[float, float, int, bool]:
    """(h, max_step, max_steps, fixed) as the core integrator takes them."""
    fixed = options.fixed_step or not options.info.adaptive
    h = options.fixed_step_size if fixed else options.first_step
    max_step = options.max_step if math.isfinite(options.max_step) else 1e300
    return h, max_step, options.max_steps, options.fixed_step


def run(p: np.ndarray, c: np.ndarray, x0: np.ndarray, t_end: float, t_out: np.ndarray, breaks: np.ndarray,
        method: str, rtol: float, atol: float, h: float, max_step: float, max_steps: int,
        fixed_step: bool = False, max_events: int = 64, summaries: bool = True) -> dict[str, Any]:
    """One compiled integration; returns the raw arrays (``y``, ``x_final``, ``events``, ``info``).

    The state size is ``x0``'s; events are in time order (at most ``max_events`` kept). With
    ``summaries=False`` the run summaries in ``info`` are NaN and each step is cheaper.
    """
    x0 = np.asarray(x0, dtype=float)
    y = np.zeros((t_out.size, x0.shape[0]))
    xf = np.zeros(x0.shape[0])
    ev = np.zeros((max_events, ce.N_RECORD))
    info = np.zeros(ci.INFO_SIZE)
    ci.integrate(p, c, np.asarray(x0, dtype=float), 0.0, float(t_end), t_out, breaks, METHODS[method].code,
                 rtol, atol, h, max_step if math.isfinite(max_step) else 1e300, int(max_steps), bool(fixed_step),
                 y, xf, ev, info, summaries=summaries)
    n = int(info[ci.INFO_N_OUT])
    return {"y": y[:n], "x_final": xf, "events": ev[: int(info[ci.INFO_N_EVENTS])], "info": info}


def input_cause(model: Model, t: float, x: np.ndarray) -> str | None:
    """The non-finite inputs at (t, x), named, if any (the cause of a failure that the core saw as singular)."""
    from ..errors import SimulationError

    try:
        with np.errstate(all="ignore"):
            model.solve(t, x)
    except SimulationError as exc:
        msg = str(exc)
        return msg if msg.startswith("non-finite input") else None
    except Exception:  # noqa: BLE001 - only a diagnosis; the failure is reported anyway
        return None
    return None


def event_records(model: Model, ev_rows: np.ndarray) -> list[EventRecord]:
    """Event records from the integrator's ``(id, time, terminal)`` rows."""
    by_id = {ev.core_id: ev for ev in model.events}
    out = []
    for row in ev_rows:
        k, te = row[ce.REC_EVENT], row[ce.REC_TIME]
        ev = by_id.get(int(k))
        if ev is None:  # pragma: no cover - the core reports only packed events
            ev = event_by_id(int(k))()
        out.append(EventRecord(ev.name, float(te), ev.terminal, ev.describe(float(te))))
    return out


def simulate(model: Model, x0: np.ndarray, t_end: float, t_out: np.ndarray, options: SolverOptions,
             progress: Callable[[float], None] | None = None) -> RawRun:
    """Integrate ``model`` from ``x0`` at t = 0 to ``t_end`` in compiled code."""
    check_model(model, options)
    h, max_step, max_steps, fixed = step_settings(options)
    raw = run(model.params, model.controls, x0, t_end, t_out, np.asarray(model.breakpoints), options.method,
              options.rtol, options.atol, h, max_step, max_steps, fixed, options.max_events, summaries=False)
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
        cause = input_cause(model, t_reach, raw["x_final"])
        if cause:  # a non-finite input, not the dynamics, is to blame
            message = f"solver {options.method!r} failed at t = {t_reach:.6g} s: {cause}"
        elif int(info[ci.INFO_FAIL]) in (ci.FAIL_STEP_BUDGET, ci.FAIL_MAX_STEPS):
            band = band_cause(model, t_reach, raw["x_final"])
            if band:
                message = f"{message}; likely cause: {band}"
    if progress is not None:
        progress(t_reach)
    return RawRun(t=t_all, Y=Y, status=status, message=message, events=records, nfev=int(info[ci.INFO_NFEV]),
                  nsteps=int(info[ci.INFO_NSTEPS]))
