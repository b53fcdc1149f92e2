"""What a compiled run reports: status and failure codes, and the named positions of its ``info`` array.

`atvsim.core.integrate` fills ``info``; `atvsim.sim.compiled` and
`atvsim.sim.batch` read it through these names.
"""

from __future__ import annotations

STATUS_COMPLETED = 0
STATUS_EVENT = 1
STATUS_FAILED = -1

FAIL_NONE = 0
FAIL_NONFINITE = 1  #: a derivative is NaN or inf (INFO_FAIL_INDEX names the state)
FAIL_SINGULAR = 2  #: the dynamics' linear system is singular
FAIL_MAX_STEPS = 3  #: more than max_steps steps
FAIL_STEP_SIZE = 4  #: the step fell below the smallest allowed
FAIL_STEP_BUDGET = 5  #: at the rate of its recent steps the run would need more than max_steps (INFO_NEED)

# <generated layout run_info: python -m atvsim.core.layoutgen --write; do not edit>
# the info array a compiled run fills (declared in atvsim.core.layout.RUN_INFO)
INFO_STATUS = 0  #: STATUS_COMPLETED, STATUS_EVENT or STATUS_FAILED
INFO_T = 1  #: time reached (the event time for a terminal event), s
INFO_H = 2  #: last step size, s
INFO_FAIL = 3  #: failure code (FAIL_*)
INFO_FAIL_INDEX = 4  #: the state a non-finite derivative was found in
INFO_NFEV = 5  #: right-hand side evaluations
INFO_NSTEPS = 6  #: accepted steps
INFO_NREJECT = 7  #: rejected steps
INFO_N_OUT = 8  #: output rows filled
INFO_EVENT = 9  #: terminal event id, or -1
INFO_N_EVENTS = 10  #: rows of ev_out filled
INFO_MAX_ABS_M = 11  #: largest |steer moment| over the accepted points, N m
INFO_MIN_MARGIN = 12  #: smallest load margin over the accepted points, 1
INFO_ENERGY = 13  #: integral of the track power (trapezoid over the steps), J
INFO_NEED = 14  #: steps the run would need at its recent rate (FAIL_STEP_BUDGET), else 0
INFO_MEAN_H = 15  #: mean step of the last budget window (FAIL_STEP_BUDGET), else 0, s
INFO_SIZE = 16  #: floats of info
# </generated layout run_info>
