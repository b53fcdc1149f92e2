"""The closed-loop right-hand side in the form the linearisation differentiates.

`closed_loop_rhs` evaluates dx/dt of a whole model (its control laws from the
control array ``c`` and the dynamics) at a state ``x`` that may be complex:
the complex step of `atvsim.analysis.linearize` calls it at ``x + i h e_j``
(its scratch space takes the state's dtype). The control laws and the
dynamics are complex-step safe (branches on real parts, `rmin`/`rmax` for
limits; see `atvsim.core.ground`).

In moment mode it is `atvsim.core.controls.full_rhs` itself. In prescribed
mode the articulation is not read from its profile: ``alpha`` and its rate
are states and the articulation acceleration is the input ``alpha_acc``
(rad/s^2), so that a linear model has them as a chain of two integrators.
"""

from __future__ import annotations

import numpy as np

from . import controls as C
from . import state as S
from ._jit import jit
from .dynamics import rhs_ws

__all__ = ["closed_loop_rhs"]


@jit
def closed_loop_rhs(p, c, t, x, alpha_acc, xe, u, z, dx):
    """dx/dt at (t, x) of the model packed in (p, c); returns False if the dynamics are singular.

    Parameters
    ----------
    p, c : ndarray
        Model parameters and control array (float).
    t : float
        Time, s (the profiles are evaluated there).
    x : ndarray (n,)
        State (float or complex).
    alpha_acc : float or complex
        Articulation acceleration, rad/s^2 (prescribed mode only; ignored in moment mode).
    xe, u, z, dx : ndarray
        Outputs of x's dtype: effective state, plant inputs, unknowns, derivative.
    """
    ws = np.zeros(C.RHS_WORKSPACE, x.dtype)
    if C.mode_of(c) == S.MODE_MOMENT:
        return C.full_rhs(p, c, t, x, xe, u, z, dx, ws)
    for i in range(x.shape[0]):
        xe[i] = x[i]
    rate = C.inputs(p, c, t, xe, u)
    u[S.DDALPHA] = alpha_acc
    ok = rhs_ws(p, xe, u, S.MODE_PRESCRIBED, dx, z, ws)
    dx[S.SPEED_ERROR_INTEGRAL] = rate
    return ok
