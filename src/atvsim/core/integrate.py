"""Compiled integrators: the whole time loop inside compiled code.

Four methods (`atvsim.core.steppers`), each with output at requested
times and event location:

- ``METHOD_RK4``: classical fixed-step Runge-Kutta (order 4), cubic Hermite
  output between steps; deterministic.
- ``METHOD_DOPRI5``: Dormand-Prince 5(4) with error control and 4th-order
  dense output.
- ``METHOD_ROS23``: the L-stable Rosenbrock W-method 2(3) of Shampine &
  Reichelt (MATLAB's ode23s). Regularised Coulomb friction makes the problem
  mildly stiff: this method's step is set by accuracy, not by stability.
- ``METHOD_ROS4``: Shampine's A-stable Rosenbrock 4(3), Jacobian at every
  step, stage-based dense output of order 3. At equal accuracy the cheapest method here for this model.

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
  method (`integrate_rk4`, `integrate_dopri5`, `integrate_ros23`,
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
from . import state as S
from ._jit import as_readonly, as_writable, borrow, inline, jit, keep_alive, numba_threads
from .events import (any_crossed, before_start, event_active, event_direction, event_values, point_events,
                     step_events)
from .runinfo import (FAIL_MAX_STEPS, FAIL_NONE, FAIL_NONFINITE, FAIL_SINGULAR, FAIL_STEP_BUDGET, FAIL_STEP_SIZE,
                      INFO_ENERGY, INFO_EVENT, INFO_FAIL, INFO_FAIL_INDEX, INFO_H, INFO_MAX_ABS_M, INFO_MEAN_H,
                      INFO_MIN_MARGIN, INFO_N_EVENTS, INFO_N_OUT, INFO_NEED, INFO_NFEV, INFO_NREJECT, INFO_NSTEPS,
                      INFO_SIZE, INFO_STATUS, INFO_T, STATUS_COMPLETED, STATUS_EVENT, STATUS_FAILED)
from .steppers import (DENSE_ROWS, ORDER_DOPRI5, ORDER_RK4, ORDER_ROS4, ORDER_ROS23, borrow_work, dense_eval,
                       evaluate, new_work, stage_time, step_dopri5, step_rk4, step_ros4, step_ros23)
from .summary import (ACC_ENERGY, ACC_MAX_ABS_M, ACC_MIN_MARGIN, ACC_SIZE, summary_advance, summary_restart,
                      summary_start)

__all__ = [
    "METHOD_RK4", "METHOD_DOPRI5", "METHOD_ROS23", "METHOD_ROS4", "integrate", "integrate_batch",
    "integrate_rk4", "integrate_dopri5", "integrate_ros23", "integrate_ros4",
    "STATUS_COMPLETED", "STATUS_EVENT", "STATUS_FAILED", "FAIL_NONE", "FAIL_NONFINITE", "FAIL_SINGULAR",
    "FAIL_MAX_STEPS", "FAIL_STEP_SIZE", "FAIL_STEP_BUDGET", "INFO_STATUS", "INFO_T", "INFO_H", "INFO_FAIL",
    "INFO_FAIL_INDEX", "INFO_NFEV", "INFO_NSTEPS", "INFO_NREJECT", "INFO_N_OUT", "INFO_EVENT", "INFO_N_EVENTS",
    "INFO_MAX_ABS_M", "INFO_MIN_MARGIN", "INFO_ENERGY", "INFO_NEED", "INFO_MEAN_H", "INFO_SIZE",
]

METHOD_RK4 = 0
METHOD_DOPRI5 = 1
METHOD_ROS23 = 2
METHOD_ROS4 = 3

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


def _driver(step, order, adaptive_method, name):
    """The compiled driver of one method: ``step`` a stepper of `atvsim.core.steppers`.

    ``order`` is the order of its error estimate, ``adaptive_method`` whether it
    has one. Output rows come from the step's dense output (steps are set by
    accuracy, not by the rows). (A closure over an inlined stepper: numba caches it on disk,
    keyed on the stepper's name; a stepper passed as a first-class function
    argument would not be cacheable.)
    """

    def driver(p, c, x0, t0, t_end, t_out, breaks, rtol, atol, h_init, max_step, max_steps, fixed_step, summaries,
               y_out, x_final, ev_out, info):
        n = x0.shape[0]
        # every array the loop passes on is borrowed (no reference counting in the inner calls);
        # the owners are kept alive to the end (keep_alive below)
        p, c, x0, t_out, breaks, y_out = borrow(p), borrow(c), borrow(x0), borrow(t_out), borrow(breaks), borrow(y_out)
        x_final, ev_out, info = borrow(x_final), borrow(ev_out), borrow(info)
        for i in range(INFO_SIZE):
            info[i] = 0.0
        info[INFO_EVENT] = -1.0
        wk_o = new_work(n)
        wk = borrow_work(wk_o)
        vec_o = np.empty((8, n))  # x, xn, f0, f1, xe, and the event locator's ye, fe, xe_e
        x, xn, f0, f1 = borrow(vec_o[0]), borrow(vec_o[1]), borrow(vec_o[2]), borrow(vec_o[3])
        xe = borrow(vec_o[4])  # the solved evaluation at the current point
        ye, fe, xe_e = borrow(vec_o[5]), borrow(vec_o[6]), borrow(vec_o[7])
        copy_into(x, x0)
        dense_o = np.zeros((DENSE_ROWS, n))
        dense = borrow(dense_o)
        ni, nz = S.N_INPUT, S.N_UNKNOWN
        small_o = np.zeros(2 * (ni + nz))  # u, z and the locator's u_e, z_e
        u, z = borrow(small_o[0:ni]), borrow(small_o[ni : ni + nz])
        u_e, z_e = borrow(small_o[ni + nz : 2 * ni + nz]), borrow(small_o[2 * ni + nz : 2 * (ni + nz)])
        ws_o = np.empty(C.RHS_WORKSPACE)
        ws = borrow(ws_o)
        ev_o = np.zeros((4, C.N_EVENTS))  # event values at the current point, at the step end; locator scratch
        g, gn, ev_order, ev_times = borrow(ev_o[0]), borrow(ev_o[1]), borrow(ev_o[2]), borrow(ev_o[3])
        acc_o = np.empty(ACC_SIZE)
        acc = borrow(acc_o)
        for i in range(ACC_SIZE):
            acc[i] = math.nan  # stays NaN without summaries
        has_events = False
        for k in range(C.N_EVENTS):
            has_events = has_events or event_active(c, k)
        stops = segment_ends(breaks, t0, t_end)
        nb = stops.shape[0] - 1
        n_out = t_out.shape[0]

        t = t0
        j_out = 0
        status = STATUS_COMPLETED
        failed = evaluate(p, c, t, math.inf, x, xe, u, z, f0, ws, info)  # right limit at t0
        h = h_init
        nsteps = 0
        if failed == FAIL_NONE:
            if summaries:
                summary_start(p, c, xe, u, z, acc)
            event_values(p, c, t, xe, u, z, g)
            for k in range(C.N_EVENTS):
                gn[k] = before_start(event_direction(c, k), g[k])
            k_term = point_events(c, gn, g, t, ev_out, info)
            if k_term >= 0:
                status = STATUS_EVENT
                info[INFO_EVENT] = k_term
        if status == STATUS_COMPLETED:
            while j_out < n_out and t_out[j_out] <= t0:
                copy_into(y_out[j_out], x)
                j_out += 1
        adaptive = adaptive_method and not fixed_step
        if adaptive and h <= 0.0 and failed == FAIL_NONE:
            h = first_step(x, f0, rtol, atol)
        h = min(h, max_step)
        seg = 0
        rejected = False
        fresh = True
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
                if not adaptive:
                    failed = fail if fail != FAIL_NONE else FAIL_NONFINITE
                    break
                info[INFO_NREJECT] += 1.0
                h = step_after_reject(hh, err, fail, order)
                rejected = True
                fresh = True
                if h < 1e-14 * max(1.0, abs(t)):
                    failed = fail if fail != FAIL_NONE else FAIL_STEP_SIZE
                    break
                continue
            nsteps += 1
            if adaptive and nsteps % window == 0:  # the step budget (BUDGET_WINDOWS)
                need = budget_need(nsteps, window, tn, t_win, t_end)
                over = over + 1 if need > max_steps else 0
                if over >= 2:
                    info[INFO_NEED] = need
                    info[INFO_MEAN_H] = (tn - t_win) / window
                    nsteps -= 1  # reported at this step's start (t, x), after the last output written
                    failed = FAIL_STEP_BUDGET
                    break
                t_win = tn
            # -------------------------------------------- events in (t, tn]; wk.xe, wk.u, wk.z are at (tn, xn)
            k_term, t_term = -1, math.inf
            if has_events:
                event_values(p, c, stage_time(tn, t_stop), wk.xe, wk.u, wk.z, gn)
            if has_events and any_crossed(c, g, gn):
                k_term, t_term = step_events(p, c, dense, t, hh, t_stop, g, gn, ev_order, ev_times, ye, xe_e, u_e,
                                             z_e, fe, ws, ev_out, info)
            # -------------------------------------------- outputs: strictly before a terminal event; a
            # segment's end is written after the restart's events (a jump there can stop the run)
            if k_term >= 0:
                j_out = write_outputs(t_out, j_out, t, hh, tn, dense, xn, False, t_term, y_out)
                dense_eval(dense, (t_term - t) / hh, x)
                evaluate(p, c, t_term, t_stop, x, xe, u, z, fe, ws, info)
                if summaries:
                    summary_advance(p, c, t_term - t, xe, u, z, acc)
                t = t_term
                status = STATUS_EVENT
                info[INFO_EVENT] = k_term
                break
            j_out = write_outputs(t_out, j_out, t, hh, tn, dense, xn, not last or seg == nb, tn, y_out)
            if summaries:
                summary_advance(p, c, hh, wk.xe, wk.u, wk.z, acc)
            t = tn
            copy_into(x, xn)
            copy_into(f0, f1)
            copy_into(g, gn)
            if adaptive:
                hnew = step_after_accept(hh, err, order, rejected)
                h = hnew if not last else max(h, hnew)
            rejected = False
            fresh = False
            if last:
                seg += 1
                if seg <= nb:  # restart at the breakpoint: right-continuous inputs
                    fresh = True
                    failed = evaluate(p, c, t, math.inf, x, xe, u, z, f0, ws, info)
                    if failed != FAIL_NONE:
                        break
                    if summaries:
                        summary_restart(p, c, xe, u, z, acc)
                    event_values(p, c, t, xe, u, z, gn)
                    k_term = point_events(c, g, gn, t, ev_out, info)
                    copy_into(g, gn)
                    if k_term >= 0:
                        status = STATUS_EVENT
                        info[INFO_EVENT] = k_term
                        break
                    while j_out < n_out and t_out[j_out] <= t:
                        copy_into(y_out[j_out], x)
                        j_out += 1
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
        keep_alive((wk_o, vec_o, dense_o, small_o, ws_o, ev_o, acc_o))

    driver.__name__ = driver.__qualname__ = name
    driver.__doc__ = f"""`integrate` with the stepper `{step.__name__}` (one compiled entry point per method)."""
    return jit(driver)


# ---------------------------------------------------------------- entry points, one per method

integrate_rk4 = _driver(step_rk4, ORDER_RK4, False, "integrate_rk4")
integrate_dopri5 = _driver(step_dopri5, ORDER_DOPRI5, True, "integrate_dopri5")
integrate_ros23 = _driver(step_ros23, ORDER_ROS23, True, "integrate_ros23")
integrate_ros4 = _driver(step_ros4, ORDER_ROS4, True, "integrate_ros4")

_INTEGRATORS = {METHOD_RK4: integrate_rk4, METHOD_DOPRI5: integrate_dopri5, METHOD_ROS23: integrate_ros23,
                METHOD_ROS4: integrate_ros4}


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
        METHOD_RK4, METHOD_DOPRI5, METHOD_ROS23 or METHOD_ROS4.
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
