"""Event detection and location for the compiled integrators (one rule for every method).

Each event ``k`` of `atvsim.core.controls` has a value ``g_k`` (its
``event_value`` on the solved state) and a direction ``d``. The rule:

- The event side is ``g <= 0`` for ``d < 0`` and ``g >= 0`` for ``d > 0``.
  Between two consecutive points ``a``, ``b`` of the run the event fires if
  `crossed` ``(g_a, g_b, d)``: ``g_a > 0 >= g_b`` for ``d < 0``,
  ``g_a < 0 <= g_b`` for ``d > 0``; for ``d = 0`` whenever ``g`` passes
  between ``g > 0`` and ``g <= 0``, either way.
- The points are, in order: t0 (right limit of the inputs), preceded by a
  virtual point on the non-event side, so an event whose value starts on its
  event side fires at t0 (not for ``d = 0``); every accepted step end (the
  left limit at a segment end); at every breakpoint both its left limit (the
  last step's end) and its right limit (the restart), so a value that jumps
  onto the event side at a breakpoint fires at the breakpoint.
- Time of a crossing within a step: the first point where the value reaches
  the event side along the step's dense output, by the Illinois method
  (`locate`, to 1e-13 of the step); at t0 and at a breakpoint jump, that
  time itself.
- Within one step events are recorded in time order up to and including the
  first terminal one; the run stops there.
"""

from __future__ import annotations

import math

from . import controls as C
from . import runinfo as R
from . import state as S
from ._jit import inline, jit
from .steppers import dense_eval, evaluate

# <generated layout event_record: python -m atvsim.core.layoutgen --write; do not edit>
# one row of the event records ev_out (declared in atvsim.core.layout.EVENT_RECORD)
REC_EVENT = 0  #: event id (EVENT_LIFT_OFF, EVENT_ARTICULATION_LIMIT, EVENT_STALL)
REC_TIME = 1  #: time of the event, s
REC_TERMINAL = 2  #: 1 if the event stopped the run
N_RECORD = 3  #: columns of ev_out
# </generated layout event_record>


@inline
def event_active(c, k):
    """Whether event ``k`` is switched on in the control array."""
    return c[C.EVENT_BASE[k] + C.EVENT_ON] > 0.5


@inline
def event_value(p, c, k, t, xe, u, z):
    """Value of event ``k`` (crosses zero at the event)."""
    if k == C.EVENT_LIFT_OFF:
        return C.load_margin(p, c, xe, u, z) - c[C.EV_LIFT_THRESHOLD]
    if k == C.EVENT_ARTICULATION_LIMIT:
        return c[C.EV_ART_LIMIT] - abs(xe[S.ALPHA])
    if t < c[C.EV_STALL_AFTER]:
        return 1.0
    return xe[S.V1X] - c[C.EV_STALL_SPEED]


@inline
def event_terminal(c, k):
    return c[C.EVENT_BASE[k] + C.EVENT_TERMINAL] > 0.5


@inline
def event_direction(c, k):
    return c[C.EVENT_BASE[k] + C.EVENT_DIRECTION]


@inline
def crossed(ga, gb, direction):
    """Whether going from value ``ga`` to ``gb`` enters the event side (see the module docstring)."""
    if direction < 0:
        return ga > 0.0 and gb <= 0.0
    if direction > 0:
        return ga < 0.0 and gb >= 0.0
    return (ga > 0.0) != (gb > 0.0)


@inline
def before_start(direction, g0):
    """The virtual value before t0 for a value ``g0`` at t0: off the event side (``g0`` itself for
    ``d = 0``: no event at t0)."""
    if direction < 0:
        return math.inf
    if direction > 0:
        return -math.inf
    return g0


@inline
def any_crossed(c, ga, gb):
    """Whether some active event crosses between the values ``ga`` and ``gb``."""
    for k in range(C.N_EVENTS):
        if event_active(c, k) and crossed(ga[k], gb[k], event_direction(c, k)):
            return True
    return False


@inline
def event_values(p, c, t, xe, u, z, g):
    """Every active event's value at time ``t`` from a solved evaluation (inactive: left alone)."""
    for k in range(C.N_EVENTS):
        if event_active(c, k):
            g[k] = event_value(p, c, k, t, xe, u, z)


@inline
def record(c, k, te, ev_out, info):
    """Append event ``k`` at time ``te`` to ``ev_out`` (while there is room)."""
    n_ev = int(info[R.INFO_N_EVENTS])
    if n_ev < ev_out.shape[0]:
        ev_out[n_ev, REC_EVENT] = k
        ev_out[n_ev, REC_TIME] = te
        ev_out[n_ev, REC_TERMINAL] = 1.0 if event_terminal(c, k) else 0.0
        info[R.INFO_N_EVENTS] = n_ev + 1


@jit
def point_events(c, ga, gb, te, ev_out, info):
    """Events between two values at the same time ``te`` (t0, a breakpoint's left and right limits).

    Records them in event order up to the first terminal one; returns its id or -1.
    """
    for k in range(C.N_EVENTS):
        if event_active(c, k) and crossed(ga[k], gb[k], event_direction(c, k)):
            record(c, k, te, ev_out, info)
            if event_terminal(c, k):
                return k
    return -1


@jit
def locate(p, c, k, dense, t, h, t_stop, ga, gb, direction, y, xe, u, z, f, ws, info):
    """Fraction of the step ``[t, t + h]`` where event ``k`` enters its event side.

    Illinois (modified regula falsi) on ``g(s)`` along the dense output, with
    ``g(0) = ga`` off and ``g(1) = gb`` on the event side, bisecting whenever
    two iterations have not halved the bracket (a value that jumps inside the
    step, such as the stall event's start); returns the end of the final
    bracket on the event side (width below 1e-13).
    """
    sa, sb = 0.0, 1.0
    side = 0
    w1 = w2 = math.inf  # bracket widths one and two iterations ago
    for _ in range(200):
        w = sb - sa
        if w < 1e-13:
            break
        sm = (sa * gb - sb * ga) / (gb - ga) if gb != ga else 0.5 * (sa + sb)
        if not (sa < sm < sb) or w > 0.5 * w2:  # bisect if two iterations did not halve the bracket
            sm = 0.5 * (sa + sb)
        w2, w1 = w1, w
        dense_eval(dense, sm, y)
        tm = t + sm * h
        evaluate(p, c, tm, t_stop, y, xe, u, z, f, ws, info)
        gm = event_value(p, c, k, tm, xe, u, z)
        if crossed(ga, gm, direction):
            sb, gb = sm, gm
            if side == -1:
                ga *= 0.5
            side = -1
        else:
            sa, ga = sm, gm
            if side == 1:
                gb *= 0.5
            side = 1
    return sb


@jit
def step_events(p, c, dense, t, h, t_stop, ga, gb, order, times, y, xe, u, z, f, ws, ev_out, info):
    """Locate and record the events of the step ``[t, t + h]`` (values ``ga`` at t, ``gb`` at its end).

    ``order``, ``times`` are scratch of N_EVENTS. Records in time order up to
    the first terminal event; returns ``(its id or -1, its time)``.
    """
    m = 0
    for k in range(C.N_EVENTS):
        if not event_active(c, k):
            continue
        direction = event_direction(c, k)
        if crossed(ga[k], gb[k], direction):
            s = locate(p, c, k, dense, t, h, t_stop, ga[k], gb[k], direction, y, xe, u, z, f, ws, info)
            te = t + s * h
            j = m  # insertion in time order (ties: event order)
            while j > 0 and times[j - 1] > te:
                times[j] = times[j - 1]
                order[j] = order[j - 1]
                j -= 1
            times[j] = te
            order[j] = k
            m += 1
    for j in range(m):
        k = int(order[j])
        record(c, k, times[j], ev_out, info)
        if event_terminal(c, k):
            return k, times[j]
    return -1, math.inf
