"""Compiled integrators: the whole time loop inside compiled code.

The methods are the entries of `atvsim.core.steppers.REGISTRY` (rk4, dopri5,
ros23, ros4; ``atvsim.METHODS`` describes them), each with output at requested
times and event location; a method's core code (`METHOD_CODES`) is its
position there.

With ``fixed_step`` the adaptive methods run at a constant step (no error
control): the tests use that to measure each method's order.

The integrator, by role:

- steppers (`atvsim.core.steppers`): one step of one method, all with one
  signature, each leaving its dense output as polynomial coefficients;
- the step controller (`first_step`, `step_after_accept`,
  `step_after_reject`): the classical ``0.9 err**(-1/order)`` rule;
- the event locator (`atvsim.core.events`);
- run summaries (`atvsim.core.summary`), fed the accepted points;
- the driver (segments, steps, outputs), compiled into one entry point per
  method (``integrate_<name>``: `integrate_rk4`, `integrate_dopri5`, `integrate_ros23`,
  `integrate_ros4`), each compiled once, when the package is built
  (`atvsim.core.precompile`). `integrate` picks the entry point by method
  code; `integrate_batch` runs it for many runs on threads (it releases the
  GIL).

The state size is the initial state's (``x0.shape[0]``).

Breakpoints. Integration stops at every time in ``breaks`` (kinks and jumps of
the input profiles) and restarts there; a stage that falls on the end of a
segment is evaluated just before it (left limit), the restart at it (right
limit), so a kink never enters a step.

Events (the rule, identical for every method and for the solve_ivp path of
`atvsim.simulate`; details in `atvsim.core.events`): an event with
direction -1 fires when its value enters ``g <= 0`` (+1: ``g >= 0``; 0: when
it passes between ``g > 0`` and ``g <= 0``, either way), judged between
consecutive points of the run: t0 itself
(a value that starts on the event side fires at t0), every step end, and at
every breakpoint between its left and right limits (a jump onto the event side
fires at the breakpoint). A crossing inside a step is located on the dense
output; a terminal event stops the run at its time, with the outputs strictly
before it.

Status, counters and run summaries are written to ``info`` (named positions in
`atvsim.core.runinfo`, re-exported here); events to ``ev_out`` rows
``(event id, time, terminal)``.
"""

from __future__ import annotations

import itertools
import math
import threading
from concurrent.futures import ThreadPoolExecutor

import numpy as np

from . import controls as C
from ._jit import as_readonly, as_writable, borrow, inline, jit, keep_alive, numba_threads
from .events import (any_crossed, before_start, event_active, event_direction, event_values, point_events,
                     step_events)
from .runinfo import (FAIL_MAX_STEPS, FAIL_NONE, FAIL_NONFINITE, FAIL_SINGULAR, FAIL_STEP_BUDGET, FAIL_STEP_SIZE,
                      INFO_ENERGY, INFO_EVENT, INFO_FAIL, INFO_FAIL_INDEX, INFO_H, INFO_MAX_ABS_M, INFO_MEAN_H,
                      INFO_MIN_MARGIN, INFO_N_EVENTS, INFO_N_OUT, INFO_NEED, INFO_NFEV, INFO_NREJECT, INFO_NSTEPS,
                      INFO_SIZE, INFO_STATUS, INFO_T, STATUS_COMPLETED, STATUS_EVENT, STATUS_FAILED)
from .steppers import DENSE_ROWS, REGISTRY, STEPPERS, borrow_work, dense_eval, evaluate, new_work, stage_time
from .summary import (ACC_ENERGY, ACC_MAX_ABS_M, ACC_MIN_MARGIN, ACC_SIZE, summary_advance, summary_restart,
                      summary_start)

__all__ = [
    "METHOD_CODES", "integrate", "integrate_batch",
    *(f"integrate_{spec.name}" for spec in REGISTRY),
    "STATUS_COMPLETED", "STATUS_EVENT", "STATUS_FAILED", "FAIL_NONE", "FAIL_NONFINITE", "FAIL_SINGULAR",
    "FAIL_MAX_STEPS", "FAIL_STEP_SIZE", "FAIL_STEP_BUDGET", "INFO_STATUS", "INFO_T", "INFO_H", "INFO_FAIL",
    "INFO_FAIL_INDEX", "INFO_NFEV", "INFO_NSTEPS", "INFO_NREJECT", "INFO_N_OUT", "INFO_EVENT", "INFO_N_EVENTS",
    "INFO_MAX_ABS_M", "INFO_MIN_MARGIN", "INFO_ENERGY", "INFO_NEED", "INFO_MEAN_H", "INFO_SIZE",
]

#: The core code of each method: its position in `atvsim.core.steppers.REGISTRY`.
#: The rows of the state-sized and the event scratch of a run (`new_scratch`).
# <generated layout vectors: python -m atvsim.core.layoutgen --write; do not edit>
# the rows of the integrators' state-sized scratch (vec_o) (declared in atvsim.core.layout.VECTORS)
VEC_X = 0  #: state at the step start
VEC_XN = 1  #: state at the step end
VEC_F0 = 2  #: derivative at the step start
VEC_F1 = 3  #: derivative at the step end
VEC_XE = 4  #: effective state
VEC_YE = 5  #: event locator: state
VEC_FE = 6  #: event locator: derivative
VEC_XE_E = 7  #: event locator: effective state
N_VECTORS = 8  #: rows of vec_o
# </generated layout vectors>
# <generated layout event_rows: python -m atvsim.core.layoutgen --write; do not edit>
# the rows of the integrators' event scratch (ev_o, N_EVENTS wide) (declared in atvsim.core.layout.EVENT_ROWS)
EVR_G = 0  #: event values at the current point
EVR_GN = 1  #: event values at the step end
EVR_ORDER = 2  #: event locator: order of the events found
EVR_TIMES = 3  #: event locator: times of the events found
N_EVENT_ROWS = 4  #: rows of ev_o
# </generated layout event_rows>
# <generated layout small: python -m atvsim.core.layoutgen --write; do not edit>
# the integrators' small scratch (small_o): inputs and unknowns, twice (declared in atvsim.core.layout.SMALL)
SM_U = 0  #: the inputs u (N_INPUT slots)
SM_Z = 14  #: the unknowns z (N_UNKNOWN slots)
SM_U_E = 20  #: event locator: the inputs (N_INPUT slots)
SM_Z_E = 34  #: event locator: the unknowns (N_UNKNOWN slots)
N_SMALL = 40  #: floats of small_o
# </generated layout small>

METHOD_CODES = {spec.name: code for code, spec in enumerate(REGISTRY)}

#: Largest and smallest factor of one step-size change.
FAC_MAX = 5.0
FAC_MIN = 0.2
#: Safety factor of the step-size rule.
SAFETY = 0.9
#: The step budget is checked every ``max_steps // BUDGET_WINDOWS`` accepted steps (at least
#: `BUDGET_MIN_WINDOW`): a run stops early (FAIL_STEP_BUDGET) when, at the rate of each of the last
#: two windows, it would need more than ``max_steps`` to reach ``t_end`` (so it could only fail, later).
BUDGET_WINDOWS = 20
BUDGET_MIN_WINDOW = 1000


# ---------------------------------------------------------------- step controller


@inline
def first_step(x, f0, rtol, atol):
    """First step from the scales of y and f (Hairer's heuristic, simplified), s."""
    n = x.shape[0]
    d0 = 0.0
    d1 = 0.0
    for i in range(n):
        sc = atol + rtol * abs(x[i])
        d0 += (x[i] / sc) ** 2
        d1 += (f0[i] / sc) ** 2
    d0 = math.sqrt(d0 / n)
    d1 = math.sqrt(d1 / n)
    return 1e-6 if (d0 < 1e-5 or d1 < 1e-5) else 0.01 * d0 / d1


@inline
def step_after_reject(h, err, fail, order):
    """Next attempt after a rejected step ``h`` (a failed evaluation or ``err > 1``), s."""
    if fail != FAIL_NONE or not math.isfinite(err):
        return 0.25 * h
    return h * max(FAC_MIN, SAFETY * err ** (-1.0 / order))


@inline
def step_after_accept(h, err, order, rejected_last):
    """Next step after an accepted step ``h`` with error norm ``err`` (no growth right after a rejection), s."""
    fac = FAC_MAX if err == 0.0 else min(FAC_MAX, max(FAC_MIN, SAFETY * err ** (-1.0 / order)))
    if rejected_last:
        fac = min(fac, 1.0)
    return h * fac


# ---------------------------------------------------------------- driver


@inline
def budget_need(nsteps, window, t, t_win, t_end):
    """Steps a run would need to reach ``t_end`` at the rate of its last ``window`` steps (from ``t_win`` to ``t``)."""
    if t <= t_win:
        return math.inf
    return nsteps + window * (t_end - t) / (t - t_win)


@inline
def segment_ends(breaks, t0, t_end):
    """Sorted breakpoints inside (t0, t_end), then t_end (insertion sort: a handful of times)."""
    stops = np.empty(breaks.shape[0] + 1)
    nb = 0
    for b in breaks:
        if t0 < b < t_end:
            j = nb
            while j > 0 and stops[j - 1] > b:
                stops[j] = stops[j - 1]
                j -= 1
            stops[j] = b
            nb += 1
    stops[nb] = t_end
    return stops[: nb + 1]


@inline
def copy_into(dst, src):
    """``dst[:] = src`` for equal-length vectors (an explicit loop compiles faster than the slice)."""
    for i in range(src.shape[0]):
        dst[i] = src[i]


@inline
def write_outputs(t_out, j, t, h, tn, dense, xn, inclusive, t_lim, y_out):
    """Output rows at ``t_out[j:]`` up to ``t_lim`` (included if ``inclusive``) from the step [t, tn]."""
    n_out = t_out.shape[0]
    while j < n_out and (t_out[j] <= t_lim if inclusive else t_out[j] < t_lim):
        if t_out[j] >= tn:
            copy_into(y_out[j], xn)
        else:
            dense_eval(dense, (t_out[j] - t) / h, y_out[j])
        j += 1
    return j


@inline
def new_scratch(n):
    """The driver's arrays for a state of size ``n``: the steppers' work (`new_work`); x, xn, f0, f1, xe and
    the event locator's ye, fe, xe_e (8, n); the dense output; u, z and the locator's u_e, z_e; the
    right-hand side's scratch; event values at the current point, at the step end, and the locator's
    scratch (4, N_EVENTS); the run summaries (NaN: they stay so without summaries)."""
    acc = np.empty(ACC_SIZE)
    for i in range(ACC_SIZE):
        acc[i] = math.nan
    return (new_work(n), np.empty((N_VECTORS, n)), np.zeros((DENSE_ROWS, n)), np.zeros(N_SMALL),
            np.empty(C.RHS_WORKSPACE), np.zeros((N_EVENT_ROWS, C.N_EVENTS)), acc)


@inline
def vector_views(vec_o, dense_o):
    """Borrowed views of `new_scratch`'s state-sized arrays: x, xn, f0, f1, xe, ye, fe, xe_e, dense."""
    return (borrow(vec_o[VEC_X]), borrow(vec_o[VEC_XN]), borrow(vec_o[VEC_F0]), borrow(vec_o[VEC_F1]),
            borrow(vec_o[VEC_XE]), borrow(vec_o[VEC_YE]), borrow(vec_o[VEC_FE]), borrow(vec_o[VEC_XE_E]), borrow(dense_o))


@inline
def small_views(small_o, ev_o):
    """Borrowed views of `new_scratch`'s small arrays: u, z, u_e, z_e, then g, gn and the event locator's scratch."""
    return (borrow(small_o[SM_U:SM_Z]), borrow(small_o[SM_Z:SM_U_E]), borrow(small_o[SM_U_E:SM_Z_E]),
            borrow(small_o[SM_Z_E:N_SMALL]), borrow(ev_o[EVR_G]), borrow(ev_o[EVR_GN]), borrow(ev_o[EVR_ORDER]),
            borrow(ev_o[EVR_TIMES]))


@inline
def events_active(c):
    """Whether any event is packed in ``c``."""
    has_events = False
    for k in range(C.N_EVENTS):
        has_events = has_events or event_active(c, k)
    return has_events


@inline
def after_reject(adaptive, h, hh, err, fail, order, t, info):
    """A step ``hh`` that failed or whose error is above 1: (failure code of the run, next step; ``h`` if none)."""
    if not adaptive:
        return (fail if fail != FAIL_NONE else FAIL_NONFINITE), h
    info[INFO_NREJECT] += 1.0
    h = step_after_reject(hh, err, fail, order)
    if h < 1e-14 * max(1.0, abs(t)):
        return (fail if fail != FAIL_NONE else FAIL_STEP_SIZE), h
    return FAIL_NONE, h


@inline
def check_budget(nsteps, window, tn, t_win, t_end, max_steps, over, info):
    """The step budget at the end ``tn`` of a window (`BUDGET_WINDOWS`): (failure code, windows over, window start)."""
    need = budget_need(nsteps, window, tn, t_win, t_end)
    over = over + 1 if need > max_steps else 0
    if over >= 2:
        info[INFO_NEED] = need
        info[INFO_MEAN_H] = (tn - t_win) / window
        return FAIL_STEP_BUDGET, over, t_win
    return FAIL_NONE, over, tn


@inline
def events_in_step(p, c, dense, t, hh, tn, t_stop, g, gn, ev_order, ev_times, ye, xe_e, u_e, z_e, fe, ws, ev_out,
                   info, wk):
    """The event values at the step end (``wk.xe``, ``wk.u``, ``wk.z`` are at (tn, xn)) into ``gn``, and the
    events in (t, tn] located on the dense output (`atvsim.core.events.step_events`); returns the
    terminal event (-1 if none) and its time."""
    event_values(p, c, stage_time(tn, t_stop), wk.xe, wk.u, wk.z, gn)
    if any_crossed(c, g, gn):
        return step_events(p, c, dense, t, hh, t_stop, g, gn, ev_order, ev_times, ye, xe_e, u_e, z_e, fe, ws,
                           ev_out, info)
    return -1, math.inf


@inline
def outputs_at(t_out, j, t, x, y_out):
    """Output rows at ``t_out[j:]`` up to ``t`` (included) from the state ``x`` at ``t``; returns the next row."""
    while j < t_out.shape[0] and t_out[j] <= t:
        copy_into(y_out[j], x)
        j += 1
    return j


@inline
def start_run(p, c, t0, x, xe, u, z, f0, ws, info, summaries, acc, g, gn, ev_out, t_out, y_out):
    """The run's first point: f0 (the right limit at t0), the summaries' start, the events at t0 and the
    outputs at t0; returns (failure code, status, next output row)."""
    for i in range(INFO_SIZE):
        info[i] = 0.0
    info[INFO_EVENT] = -1.0
    status = STATUS_COMPLETED
    failed = evaluate(p, c, t0, math.inf, x, xe, u, z, f0, ws, info)
    if failed == FAIL_NONE:
        if summaries:
            summary_start(p, c, xe, u, z, acc)
        event_values(p, c, t0, xe, u, z, g)
        for k in range(C.N_EVENTS):
            gn[k] = before_start(event_direction(c, k), g[k])
        k_term = point_events(c, gn, g, t0, ev_out, info)
        if k_term >= 0:
            status = STATUS_EVENT
            info[INFO_EVENT] = k_term
    j_out = 0
    if status == STATUS_COMPLETED:
        j_out = outputs_at(t_out, 0, t0, x, y_out)
    return failed, status, j_out


@inline
def restart_at_break(p, c, t, x, xe, u, z, f0, ws, info, summaries, acc, g, gn, ev_out, t_out, j_out, y_out):
    """Restart at a breakpoint ``t``: f0 from the right-continuous inputs, the events between the left and
    right limits (`g` holds the left), the outputs at ``t``; returns (failure code, status, next output row)."""
    failed = evaluate(p, c, t, math.inf, x, xe, u, z, f0, ws, info)
    if failed != FAIL_NONE:
        return failed, STATUS_COMPLETED, j_out
    if summaries:
        summary_restart(p, c, xe, u, z, acc)
    event_values(p, c, t, xe, u, z, gn)
    k_term = point_events(c, g, gn, t, ev_out, info)
    copy_into(g, gn)
    if k_term >= 0:
        info[INFO_EVENT] = k_term
        return FAIL_NONE, STATUS_EVENT, j_out
    return FAIL_NONE, STATUS_COMPLETED, outputs_at(t_out, j_out, t, x, y_out)


@inline
def stop_at_event(p, c, t, hh, tn, t_stop, t_term, dense, xn, x, xe, u, z, fe, ws, info, summaries, acc, t_out, j_out,
                  y_out):
    """A terminal event at ``t_term`` in the step [t, tn]: the outputs strictly before it, ``x`` the state at it
    (and its evaluation, for the summaries); returns the next output row."""
    j_out = write_outputs(t_out, j_out, t, hh, tn, dense, xn, False, t_term, y_out)
    dense_eval(dense, (t_term - t) / hh, x)
    evaluate(p, c, t_term, t_stop, x, xe, u, z, fe, ws, info)
    if summaries:
        summary_advance(p, c, t_term - t, xe, u, z, acc)
    return j_out


@inline
def finish_run(failed, status, t, h, nsteps, j_out, acc, x, x_final, info):
    """Status, counters and summaries into ``info``; the state reached into ``x_final``."""
    if failed != FAIL_NONE:
        status = STATUS_FAILED
        info[INFO_FAIL] = failed
    info[INFO_STATUS] = status
    info[INFO_T] = t
    info[INFO_H] = h
    info[INFO_NSTEPS] = nsteps
    info[INFO_N_OUT] = j_out
    info[INFO_MAX_ABS_M] = acc[ACC_MAX_ABS_M]
    info[INFO_MIN_MARGIN] = acc[ACC_MIN_MARGIN]
    info[INFO_ENERGY] = acc[ACC_ENERGY]
    copy_into(x_final, x)


def _driver(step, order, adaptive_method, name):
    """The compiled driver of one method: ``step`` a stepper of `atvsim.core.steppers`, ``order`` the
    step-size controller's exponent, ``adaptive_method`` whether it has an error estimate. Output rows
    come from the step's dense output. (A closure over an inlined stepper: numba caches it on disk, keyed
    on the stepper's name; a stepper passed as a first-class function argument would not be cacheable.)"""
    def driver(p, c, x0, t0, t_end, t_out, breaks, rtol, atol, h_init, max_step, max_steps, fixed_step, summaries,
               y_out, x_final, ev_out, info):
        n = x0.shape[0]
        # every array the loop passes on is borrowed (no reference counting); the owners are kept alive (keep_alive)
        p, c, x0, t_out, breaks, y_out = borrow(p), borrow(c), borrow(x0), borrow(t_out), borrow(breaks), borrow(y_out)
        x_final, ev_out, info = borrow(x_final), borrow(ev_out), borrow(info)
        wk_o, vec_o, dense_o, small_o, ws_o, ev_o, acc_o = new_scratch(n)
        wk, ws, acc = borrow_work(wk_o), borrow(ws_o), borrow(acc_o)
        x, xn, f0, f1, xe, ye, fe, xe_e, dense = vector_views(vec_o, dense_o)  # xe: the evaluation at (t, x)
        u, z, u_e, z_e, g, gn, ev_order, ev_times = small_views(small_o, ev_o)
        copy_into(x, x0)
        has_events = events_active(c)
        stops = segment_ends(breaks, t0, t_end)
        nb = stops.shape[0] - 1
        t = t0
        failed, status, j_out = start_run(p, c, t0, x, xe, u, z, f0, ws, info, summaries, acc, g, gn, ev_out, t_out,
                                          y_out)
        h, nsteps = h_init, 0
        adaptive = adaptive_method and not fixed_step
        if adaptive and h <= 0.0 and failed == FAIL_NONE:
            h = first_step(x, f0, rtol, atol)
        h = min(h, max_step)
        seg, rejected, fresh = 0, False, True
        window = max(max_steps // BUDGET_WINDOWS, BUDGET_MIN_WINDOW)
        t_win = t
        over = 0  # consecutive budget windows whose rate would exceed max_steps
        while seg <= nb and failed == FAIL_NONE and status == STATUS_COMPLETED:
            t_stop = stops[seg]
            if t >= t_stop:
                seg += 1
                continue
            remaining = t_stop - t
            hh = min(h, remaining, max_step)
            last = False
            if hh >= remaining - 1e-12 * max(1.0, abs(t_stop)):
                hh = remaining
                last = True
            if nsteps >= max_steps:
                failed = FAIL_MAX_STEPS
                break
            tn = t_stop if last else t + hh
            fail, err = step(p, c, t, hh, tn, t_stop, x, f0, xn, f1, dense, wk, info, rtol, atol, fixed_step, fresh)
            # -------------------------------------------- step controller: accept or reject
            if fail != FAIL_NONE or not err <= 1.0:
                failed, h = after_reject(adaptive, h, hh, err, fail, order, t, info)
                rejected = fresh = True
                if failed != FAIL_NONE:
                    break
                continue
            nsteps += 1
            if adaptive and nsteps % window == 0:  # the step budget (BUDGET_WINDOWS)
                failed, over, t_win = check_budget(nsteps, window, tn, t_win, t_end, max_steps, over, info)
                if failed != FAIL_NONE:
                    nsteps -= 1  # reported at this step's start (t, x), after the last output written
                    break
            # -------------------------------------------- events in (t, tn]; wk.xe, wk.u, wk.z are at (tn, xn)
            k_term, t_term = -1, math.inf
            if has_events:
                k_term, t_term = events_in_step(p, c, dense, t, hh, tn, t_stop, g, gn, ev_order, ev_times, ye, xe_e,
                                                u_e, z_e, fe, ws, ev_out, info, wk)
            # -------------------------------------------- outputs: strictly before a terminal event; a
            # segment's end is written after the restart's events (a jump there can stop the run)
            if k_term >= 0:
                j_out = stop_at_event(p, c, t, hh, tn, t_stop, t_term, dense, xn, x, xe, u, z, fe, ws, info, summaries,
                                      acc, t_out, j_out, y_out)
                t = t_term
                status = STATUS_EVENT
                info[INFO_EVENT] = k_term
                break
            j_out = write_outputs(t_out, j_out, t, hh, tn, dense, xn, not last or seg == nb, tn, y_out)
            if summaries:
                summary_advance(p, c, hh, wk.xe, wk.u, wk.z, acc)
            t = tn
            for i in range(n):
                x[i], f0[i] = xn[i], f1[i]
            copy_into(g, gn)
            if adaptive:
                hnew = step_after_accept(hh, err, order, rejected)
                h = hnew if not last else max(h, hnew)
            rejected = fresh = False
            if last:
                seg += 1
                if seg <= nb:  # restart at the breakpoint: right-continuous inputs
                    fresh = True
                    failed, status, j_out = restart_at_break(p, c, t, x, xe, u, z, f0, ws, info, summaries, acc, g, gn,
                                                             ev_out, t_out, j_out, y_out)
                    if failed != FAIL_NONE or status != STATUS_COMPLETED:
                        break
        finish_run(failed, status, t, h, nsteps, j_out, acc, x, x_final, info)
        keep_alive((wk_o, vec_o, dense_o, small_o, ws_o, ev_o, acc_o))

    driver.__name__, driver.__qualname__ = name, name
    driver.__doc__ = f"""`integrate` with the stepper `{step.__name__}` (one compiled entry point per method)."""
    return jit(driver)


# ---------------------------------------------------------------- entry points, one per method

#: The compiled entry point of each method, by core code: ``integrate_<name>`` (module attributes, so
#: that numba's disk cache and `atvsim.core.precompile` find them by name).
_INTEGRATORS = tuple(_driver(step, spec.exponent, spec.adaptive, f"integrate_{spec.name}")
                     for spec, step in zip(REGISTRY, STEPPERS))
globals().update({f.__name__: f for f in _INTEGRATORS})


def integrate(p, c, x0, t0, t_end, t_out, breaks, method, rtol, atol, h_init, max_step, max_steps, fixed_step,
              y_out, x_final, ev_out, info, summaries=True):
    """Integrate from ``t0`` to ``t_end``; see the module docstring.

    Parameters
    ----------
    p : ndarray (MODEL_SIZE,)
        Model parameters (`atvsim.core.params`).
    c : ndarray
        Control array (`atvsim.core.controls`).
    x0 : ndarray (n,)
        Initial state (its size is the model's state size).
    t0, t_end : float
        Time span, s.
    t_out : ndarray (n_out,)
        Increasing output times in [t0, t_end], s.
    breaks : ndarray
        Times where the inputs have kinks or jumps, s (any order; outside
        (t0, t_end) ignored).
    method : int
        A method's core code (`METHOD_CODES`).
    rtol, atol : float
        Tolerances (adaptive methods).
    h_init : float
        Step (RK4 and ``fixed_step``) or first step (0: chosen), s.
    max_step : float
        Largest step, s.
    max_steps : int
        Largest number of steps.
    fixed_step : bool
        Run the adaptive methods at the constant step ``h_init``.
    y_out : ndarray (n_out, n)
        Output states at ``t_out`` (rows up to INFO_N_OUT filled).
    x_final : ndarray (n,)
        State at the time reached.
    ev_out : ndarray (k, 3)
        Events (id, time, terminal), in time order.
    info : ndarray (INFO_SIZE,)
        Status and summaries.
    summaries : bool, optional
        Observe the run summaries (INFO_MAX_ABS_M, INFO_MIN_MARGIN,
        INFO_ENERGY) at every accepted point (default); without, they are NaN
        and each step is cheaper (one load-margin and power evaluation less).
    """
    # the types the entry points are compiled for (atvsim.core.precompile)
    _INTEGRATORS[int(method)](as_readonly(p), as_readonly(c), as_writable(x0), float(t0), float(t_end),
                              as_writable(t_out), as_readonly(breaks), float(rtol), float(atol), float(h_init),
                              float(max_step), int(max_steps), bool(fixed_step), bool(summaries), y_out, x_final,
                              ev_out, info)


def integrate_batch(P, Cs, X0, t_end, t_out, BR, NBR, method, rtol, atol, h_init, max_step, max_steps, Y, XF, EV,
                    INFO, threads=None):
    """`integrate` for every row of ``P`` (runs), in parallel over runs on ``threads`` threads.

    ``P`` (runs, MODEL_SIZE), ``Cs`` (runs, control length), ``X0`` (runs, n),
    ``BR`` (runs, k) breakpoints of which the first ``NBR[r]`` count; outputs
    ``Y`` (runs, n_out, n), ``XF`` (runs, n), ``EV`` (runs, k, 3),
    ``INFO`` (runs, INFO_SIZE). ``threads`` defaults to ``NUMBA_NUM_THREADS``
    (the CPUs).

    Each run is the single-run entry point of the method, which releases the GIL
    (``nogil``): the threads take the next run from a shared counter, so a batch
    compiles nothing beyond what one run compiles.
    """
    step = _INTEGRATORS[int(method)]
    P, Cs, X0, t_out, BR = as_writable(P), as_writable(Cs), as_writable(X0), as_writable(t_out), as_writable(BR)
    NBR = as_writable(NBR, np.int64)
    args = (float(t_end), t_out)
    tol = (float(rtol), float(atol), float(h_init), float(max_step), int(max_steps), False, True)
    runs = P.shape[0]
    counter = itertools.count()  # next() is atomic under the GIL
    stop = threading.Event()  # set by a failing thread (or an interrupt): the others take no new run

    def worker() -> None:
        for r in counter:
            if r >= runs or stop.is_set():
                return
            step(as_readonly(P[r]), as_readonly(Cs[r]), X0[r], 0.0, *args, as_readonly(BR[r, : NBR[r]]), *tol, Y[r],
                 XF[r], EV[r], INFO[r])

    n_threads = max(1, min(runs, numba_threads() if threads is None else int(threads)))
    if n_threads == 1:
        worker()
        return
    with ThreadPoolExecutor(n_threads) as pool:
        futures = [pool.submit(worker) for _ in range(n_threads)]
        try:
            for f in futures:
                f.result()
        except BaseException:
            stop.set()
            raise
