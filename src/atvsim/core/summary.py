"""Run summaries, observed at the points the integrator accepts (not part of the stepping).

The driver of `atvsim.core.integrate` hands every accepted point's solved
evaluation (effective state ``xe``, inputs ``u``, unknowns ``z``) to these
functions; they keep, in a small array ``acc``:

- ``ACC_MAX_ABS_M``: the largest |steer moment|, N m;
- ``ACC_MIN_MARGIN``: the smallest load margin (< 0: lift-off);
- ``ACC_ENERGY``: the integral of the track power (on soil the sprocket power), J (trapezoid rule over the
  steps; at a breakpoint the power restarts from its right limit);
- ``ACC_POWER``: the track power at the last point, W.

The points are t0, every step end (left limit at a breakpoint), every
breakpoint's right limit and a terminal event's point.
"""

from __future__ import annotations

from . import controls as C
from ._jit import jit

# <generated layout summary: python -m atvsim.core.layoutgen --write; do not edit>
# the run summaries accumulated along a run (acc) (declared in atvsim.core.layout.SUMMARY)
ACC_MAX_ABS_M = 0  #: the largest |steer moment|, N m
ACC_MIN_MARGIN = 1  #: the smallest load margin (< 0: lift-off), 1
ACC_ENERGY = 2  #: the integral of the track power (on soil the sprocket power), J
ACC_POWER = 3  #: the track power at the last point, W
ACC_SIZE = 4  #: floats of acc
# </generated layout summary>


@jit
def summary_start(p, c, xe, u, z, acc):
    """Start the summaries at the first point."""
    acc[ACC_MAX_ABS_M] = abs(C.steer_moment_of(c, u, z))
    acc[ACC_MIN_MARGIN] = C.load_margin(p, c, xe, u, z)
    acc[ACC_ENERGY] = 0.0
    acc[ACC_POWER] = C.drive_power(p, c, xe, u, z)


@jit
def summary_restart(p, c, xe, u, z, acc):
    """Take in a breakpoint's right limit: the extremes include it, the power restarts from it."""
    acc[ACC_MAX_ABS_M] = max(acc[ACC_MAX_ABS_M], abs(C.steer_moment_of(c, u, z)))
    acc[ACC_MIN_MARGIN] = min(acc[ACC_MIN_MARGIN], C.load_margin(p, c, xe, u, z))
    acc[ACC_POWER] = C.drive_power(p, c, xe, u, z)


@jit
def summary_advance(p, c, dt, xe, u, z, acc):
    """Take in the point reached after ``dt`` s (one step, or part of one up to a terminal event)."""
    pw = C.drive_power(p, c, xe, u, z)
    acc[ACC_ENERGY] += 0.5 * (acc[ACC_POWER] + pw) * dt
    acc[ACC_POWER] = pw
    acc[ACC_MAX_ABS_M] = max(acc[ACC_MAX_ABS_M], abs(C.steer_moment_of(c, u, z)))
    acc[ACC_MIN_MARGIN] = min(acc[ACC_MIN_MARGIN], C.load_margin(p, c, xe, u, z))
