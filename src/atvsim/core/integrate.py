"""Compiled integrators: the whole time loop inside compiled code.

Three methods, all with output at requested times and event location:

- ``METHOD_RK4``: classical fixed-step Runge-Kutta (order 4), cubic Hermite
  output between steps; deterministic.
- ``METHOD_DOPRI5``: Dormand-Prince 5(4) (Dormand & Prince 1980) with error
  control (local extrapolation, FSAL) and Shampine's (1986) 4th-order dense
  output, as in Hairer, Norsett & Wanner, *Solving ODEs I*, sec. II.6.
- ``METHOD_ROS23``: the L-stable Rosenbrock (W-)method of Shampine &
  Reichelt (1997), order 2 with a 3rd-order error estimate and its
  continuous extension (MATLAB's ode23s); Jacobian by finite differences.
  Regularised Coulomb friction makes the problem mildly stiff: this method's
  step is set by accuracy, not by stability.
- ``METHOD_ROS4``: Shampine's (1982) L-stable Rosenbrock 4(3) method (the
  parameters of Press et al., *Numerical Recipes*, sec. 16.6), Jacobian by
  finite differences at every step, cubic Hermite output. At equal accuracy
  the cheapest method here for this model.

With ``fixed_step`` the adaptive methods run at a constant step (no error
control): the tests use that to measure each method's order.

Integration stops at every time in ``breaks`` (kinks and jumps of the input
profiles) and restarts there; a stage that falls on the end of a segment is
evaluated just before it (left limit), so a kink never enters a step.

Events (:mod:`atvsim.core.controls`): after each accepted step every active
event value is compared with its value at the previous step; a sign change in
the event's direction is located by the Illinois method on the dense output.

Status, counters and run summaries are written to ``info`` (named positions
below); events to ``ev_out`` rows ``(event id, time, terminal)``.
"""

from __future__ import annotations

import math

import numpy as np

from . import controls as C
from . import state as S
from ._jit import inline, jit, jit_parallel, prange

METHOD_RK4 = 0
METHOD_DOPRI5 = 1
METHOD_ROS23 = 2
METHOD_ROS4 = 3

STATUS_COMPLETED = 0
STATUS_EVENT = 1
STATUS_FAILED = -1

FAIL_NONE = 0
FAIL_NONFINITE = 1  #: a derivative is NaN or inf (INFO_FAIL_INDEX names the state)
FAIL_SINGULAR = 2  #: the dynamics' linear system is singular
FAIL_MAX_STEPS = 3  #: more than max_steps steps
FAIL_STEP_SIZE = 4  #: the step fell below the smallest allowed

# info positions
INFO_STATUS = 0
INFO_T = 1  #: time reached (the event time for a terminal event), s
INFO_H = 2  #: last step size, s
INFO_FAIL = 3
INFO_FAIL_INDEX = 4
INFO_NFEV = 5
INFO_NSTEPS = 6
INFO_NREJECT = 7
INFO_N_OUT = 8  #: output rows filled
INFO_EVENT = 9  #: terminal event id, or -1
INFO_N_EVENTS = 10  #: rows of ev_out filled
INFO_MAX_ABS_M = 11  #: largest |steer moment| at the accepted steps, N m
INFO_MIN_MARGIN = 12  #: smallest load margin at the accepted steps
INFO_ENERGY = 13  #: integral of the track power (trapezoid over steps), J
INFO_SIZE = 14

# Dormand-Prince 5(4)
A21 = 1.0 / 5.0
A31, A32 = 3.0 / 40.0, 9.0 / 40.0
A41, A42, A43 = 44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0
A51, A52, A53, A54 = 19372.0 / 6561.0, -25360.0 / 2187.0, 64448.0 / 6561.0, -212.0 / 729.0
A61, A62, A63, A64, A65 = 9017.0 / 3168.0, -355.0 / 33.0, 46732.0 / 5247.0, 49.0 / 176.0, -5103.0 / 18656.0
A71, A73, A74, A75, A76 = 35.0 / 384.0, 500.0 / 1113.0, 125.0 / 192.0, -2187.0 / 6784.0, 11.0 / 84.0
C2, C3, C4, C5 = 0.2, 0.3, 0.8, 8.0 / 9.0
E1, E3, E4, E5, E6, E7 = (71.0 / 57600.0, -71.0 / 16695.0, 71.0 / 1920.0, -17253.0 / 339200.0,
                          22.0 / 525.0, -1.0 / 40.0)
D1, D3, D4, D5, D6, D7 = (-12715105075.0 / 11282082432.0, 87487479700.0 / 32700410799.0,
                          -10690763975.0 / 1880347072.0, 701980252875.0 / 199316789632.0,
                          -1453857185.0 / 822651844.0, 69997945.0 / 29380423.0)
# Rosenbrock 2(3) of Shampine & Reichelt
RD = 1.0 / (2.0 + math.sqrt(2.0))
RE32 = 6.0 + math.sqrt(2.0)

# Rosenbrock 4(3) of Shampine (1982), in the form of Press et al., Numerical Recipes, sec. 16.6
G4 = 0.5
G4_A21, G4_A31, G4_A32 = 2.0, 48.0 / 25.0, 6.0 / 25.0
G4_C21, G4_C31, G4_C32 = -8.0, 372.0 / 25.0, 12.0 / 5.0
G4_C41, G4_C42, G4_C43 = -112.0 / 125.0, -54.0 / 125.0, -2.0 / 5.0
G4_B1, G4_B2, G4_B3, G4_B4 = 19.0 / 9.0, 0.5, 25.0 / 108.0, 125.0 / 108.0
G4_E1, G4_E2, G4_E3, G4_E4 = 17.0 / 54.0, 7.0 / 36.0, 0.0, 125.0 / 108.0
G4_C1X, G4_C2X, G4_C3X, G4_C4X = 0.5, -1.5, 121.0 / 50.0, 29.0 / 250.0
G4_A2X, G4_A3X = 1.0, 3.0 / 5.0

N = S.N_STATE
#: Accepted steps between Jacobian refreshes of the Rosenbrock method.
JAC_AGE = 4
#: The same for the 4th-order Rosenbrock method (not a W-method: a stale Jacobian costs accuracy).
JAC_AGE_ROS4 = 1


@inline
def _stage_time(t, t_stop):
    """``t``, or just before ``t_stop`` if ``t`` reaches it (left limit at a segment end)."""
    if t >= t_stop:
        return t_stop - 1e-12 * max(1.0, abs(t_stop))
    return t


@jit
def _f(p, c, t, t_stop, x, xe, u, z, dx, info, ws):
    """One right-hand side evaluation; returns FAIL_* (0 if fine)."""
    info[INFO_NFEV] += 1.0
    ok = C.full_rhs(p, c, _stage_time(t, t_stop), x, xe, u, z, dx, ws)
    if not ok:
        return FAIL_SINGULAR
    for i in range(N):
        if not math.isfinite(dx[i]):
            info[INFO_FAIL_INDEX] = i
            return FAIL_NONFINITE
    return FAIL_NONE


@inline
def _norm(e, y0, y1, rtol, atol):
    acc = 0.0
    for i in range(N):
        sc = atol + rtol * max(abs(y0[i]), abs(y1[i]))
        acc += (e[i] / sc) ** 2
    return math.sqrt(acc / N)


@inline
def _lu(A, piv, n):
    """LU factorisation with partial pivoting, in place; False if singular."""
    for k in range(n):
        p = k
        big = abs(A[k, k])
        for r in range(k + 1, n):
            if abs(A[r, k]) > big:
                big = abs(A[r, k])
                p = r
        piv[k] = p
        if big == 0.0 or not math.isfinite(big):
            return False
        if p != k:
            for j in range(n):
                A[k, j], A[p, j] = A[p, j], A[k, j]
        for r in range(k + 1, n):
            A[r, k] /= A[k, k]
            f = A[r, k]
            if f != 0.0:
                for j in range(k + 1, n):
                    A[r, j] -= f * A[k, j]
    return True


@inline
def _lu_solve(A, piv, b, n):
    for k in range(n):
        p = piv[k]
        if p != k:
            b[k], b[p] = b[p], b[k]
    for r in range(n):
        acc = b[r]
        for j in range(r):
            acc -= A[r, j] * b[j]
        b[r] = acc
    for r in range(n - 1, -1, -1):
        acc = b[r]
        for j in range(r + 1, n):
            acc -= A[r, j] * b[j]
        b[r] = acc / A[r, r]


@inline
def _dense(method, dense, s, h, y):
    """State at fraction ``s`` in [0, 1] of the last step, from its dense-output data."""
    if method == METHOD_DOPRI5:
        s1 = 1.0 - s
        for i in range(N):
            y[i] = dense[0, i] + s * (dense[1, i] + s1 * (dense[2, i] + s * (dense[3, i] + s1 * dense[4, i])))
    elif method == METHOD_ROS23:
        a = s * (1.0 - s) / (1.0 - 2.0 * RD)
        b = s * (s - 2.0 * RD) / (1.0 - 2.0 * RD)
        for i in range(N):
            y[i] = dense[0, i] + a * dense[1, i] + b * dense[2, i]
    else:  # cubic Hermite: y0, y1, h f0, h f1
        h00 = (1.0 + 2.0 * s) * (1.0 - s) ** 2
        h10 = s * (1.0 - s) ** 2
        h01 = s * s * (3.0 - 2.0 * s)
        h11 = s * s * (s - 1.0)
        for i in range(N):
            y[i] = h00 * dense[0, i] + h10 * dense[2, i] + h01 * dense[1, i] + h11 * dense[3, i]


@inline
def _event_active(c, k):
    return c[C.EVENT_BASE[k]] > 0.5


@inline
def _crossed(g0, g1, direction):
    if direction < 0:
        return g0 > 0.0 and g1 <= 0.0
    if direction > 0:
        return g0 < 0.0 and g1 >= 0.0
    return (g0 > 0.0 and g1 <= 0.0) or (g0 < 0.0 and g1 >= 0.0)


@jit
def _step_dopri5(p, c, t, hh, tn, t_stop, x, f0, xn, f1, K, ytmp, xe2, u2, z2, info, ws, rtol, atol, fixed):
    """One Dormand-Prince step; K rows 0..4 hold k2..k6. Returns (fail, error norm)."""
    k2, k3, k4, k5, k6 = K[0], K[1], K[2], K[3], K[4]
    for i in range(N):
        ytmp[i] = x[i] + hh * A21 * f0[i]
    fail = _f(p, c, t + C2 * hh, t_stop, ytmp, xe2, u2, z2, k2, info, ws)
    if fail != FAIL_NONE:
        return fail, 0.0
    for i in range(N):
        ytmp[i] = x[i] + hh * (A31 * f0[i] + A32 * k2[i])
    fail = _f(p, c, t + C3 * hh, t_stop, ytmp, xe2, u2, z2, k3, info, ws)
    if fail != FAIL_NONE:
        return fail, 0.0
    for i in range(N):
        ytmp[i] = x[i] + hh * (A41 * f0[i] + A42 * k2[i] + A43 * k3[i])
    fail = _f(p, c, t + C4 * hh, t_stop, ytmp, xe2, u2, z2, k4, info, ws)
    if fail != FAIL_NONE:
        return fail, 0.0
    for i in range(N):
        ytmp[i] = x[i] + hh * (A51 * f0[i] + A52 * k2[i] + A53 * k3[i] + A54 * k4[i])
    fail = _f(p, c, t + C5 * hh, t_stop, ytmp, xe2, u2, z2, k5, info, ws)
    if fail != FAIL_NONE:
        return fail, 0.0
    for i in range(N):
        ytmp[i] = x[i] + hh * (A61 * f0[i] + A62 * k2[i] + A63 * k3[i] + A64 * k4[i] + A65 * k5[i])
    fail = _f(p, c, tn, t_stop, ytmp, xe2, u2, z2, k6, info, ws)
    if fail != FAIL_NONE:
        return fail, 0.0
    for i in range(N):
        xn[i] = x[i] + hh * (A71 * f0[i] + A73 * k3[i] + A74 * k4[i] + A75 * k5[i] + A76 * k6[i])
    fail = _f(p, c, tn, t_stop, xn, xe2, u2, z2, f1, info, ws)
    if fail != FAIL_NONE or fixed:
        return fail, 0.0
    for i in range(N):
        ytmp[i] = hh * (E1 * f0[i] + E3 * k3[i] + E4 * k4[i] + E5 * k5[i] + E6 * k6[i] + E7 * f1[i])
    return FAIL_NONE, _norm(ytmp, x, xn, rtol, atol)


@jit
def _jacobian(p, c, t, t_stop, x, xe, f0, J, Tv, ytmp, fx, xe2, u2, z2, info, ws):
    """Finite-difference Jacobian (x1, y1 do not enter f; theta1 only the world velocity) and df/dt."""
    mode = C.mode_of(c)
    for i in range(N):
        for jj in range(N):
            J[i, jj] = 0.0
    th = x[S.THETA1]
    J[S.X1, S.THETA1] = -xe[S.V1X] * math.sin(th) - xe[S.V1Y] * math.cos(th)
    J[S.Y1, S.THETA1] = xe[S.V1X] * math.cos(th) - xe[S.V1Y] * math.sin(th)
    for jj in range(3, N):
        if mode == S.MODE_PRESCRIBED and (jj == S.ALPHA or jj == S.DALPHA):
            continue
        if jj == S.SPEED_ERROR_INTEGRAL and int(c[C.DRIVE_KIND]) != C.DRIVE_SPEED_HOLD:
            continue
        dlt = 1e-7 * max(1.0, abs(x[jj]))
        for i in range(N):
            ytmp[i] = x[i]
        ytmp[jj] += dlt
        fail = _f(p, c, t, t_stop, ytmp, xe2, u2, z2, fx, info, ws)
        if fail != FAIL_NONE:
            return fail
        for i in range(N):
            J[i, jj] = (fx[i] - f0[i]) / dlt
    dt_ = 1e-7 * max(1.0, abs(t))
    if t + dt_ >= t_stop:
        dt_ = 0.5 * (t_stop - t)
    fail = _f(p, c, t + dt_, t_stop, x, xe2, u2, z2, fx, info, ws)
    for i in range(N):
        Tv[i] = (fx[i] - f0[i]) / dt_
    return fail


@jit
def _step_ros23(p, c, t, hh, tn, t_stop, x, f0, xn, f1, K, ytmp, xe2, u2, z2, info, ws, rtol, atol, fixed,
                J, Tv, W, piv):
    """One Rosenbrock 2(3) step with the Jacobian ``J``, ``Tv``; K rows: k1, k2, k3, F1.
    Returns (fail, error norm)."""
    k1, k2, k3, F1 = K[0], K[1], K[2], K[3]
    for i in range(N):
        for jj in range(N):
            W[i, jj] = -hh * RD * J[i, jj]
        W[i, i] += 1.0
    if not _lu(W, piv, N):
        return FAIL_SINGULAR, 0.0
    for i in range(N):
        k1[i] = f0[i] + hh * RD * Tv[i]
    _lu_solve(W, piv, k1, N)
    for i in range(N):
        ytmp[i] = x[i] + 0.5 * hh * k1[i]
    fail = _f(p, c, t + 0.5 * hh, t_stop, ytmp, xe2, u2, z2, F1, info, ws)
    if fail != FAIL_NONE:
        return fail, 0.0
    for i in range(N):
        k2[i] = F1[i] - k1[i]
    _lu_solve(W, piv, k2, N)
    for i in range(N):
        k2[i] += k1[i]
        xn[i] = x[i] + hh * k2[i]
    fail = _f(p, c, tn, t_stop, xn, xe2, u2, z2, f1, info, ws)
    if fail != FAIL_NONE or fixed:
        return fail, 0.0
    for i in range(N):
        k3[i] = f1[i] - RE32 * (k2[i] - F1[i]) - 2.0 * (k1[i] - f0[i]) + hh * RD * Tv[i]
    _lu_solve(W, piv, k3, N)
    for i in range(N):
        ytmp[i] = hh / 6.0 * (k1[i] - 2.0 * k2[i] + k3[i])
    return FAIL_NONE, _norm(ytmp, x, xn, rtol, atol)


@jit
def _step_ros4(p, c, t, hh, tn, t_stop, x, f0, xn, f1, K, ytmp, xe2, u2, z2, info, ws, rtol, atol, fixed,
               J, Tv, W, piv):
    """One Rosenbrock 4(3) step (Shampine); K rows g1..g4, row 4 the stage derivative.
    Returns (fail, error norm)."""
    g1, g2, g3, g4, fs = K[0], K[1], K[2], K[3], K[4]
    gh = G4 * hh
    for i in range(N):
        for jj in range(N):
            W[i, jj] = -gh * J[i, jj]
        W[i, i] += 1.0
    if not _lu(W, piv, N):
        return FAIL_SINGULAR, 0.0
    # (1/(gamma h) - J) g = r  <=>  W g = gamma h r
    for i in range(N):
        g1[i] = gh * (f0[i] + hh * G4_C1X * Tv[i])
    _lu_solve(W, piv, g1, N)
    for i in range(N):
        ytmp[i] = x[i] + G4_A21 * g1[i]
    fail = _f(p, c, t + G4_A2X * hh, t_stop, ytmp, xe2, u2, z2, fs, info, ws)
    if fail != FAIL_NONE:
        return fail, 0.0
    for i in range(N):
        g2[i] = gh * (fs[i] + hh * G4_C2X * Tv[i] + G4_C21 * g1[i] / hh)
    _lu_solve(W, piv, g2, N)
    for i in range(N):
        ytmp[i] = x[i] + G4_A31 * g1[i] + G4_A32 * g2[i]
    fail = _f(p, c, t + G4_A3X * hh, t_stop, ytmp, xe2, u2, z2, fs, info, ws)
    if fail != FAIL_NONE:
        return fail, 0.0
    for i in range(N):
        g3[i] = gh * (fs[i] + hh * G4_C3X * Tv[i] + (G4_C31 * g1[i] + G4_C32 * g2[i]) / hh)
    _lu_solve(W, piv, g3, N)
    for i in range(N):
        g4[i] = gh * (fs[i] + hh * G4_C4X * Tv[i] + (G4_C41 * g1[i] + G4_C42 * g2[i] + G4_C43 * g3[i]) / hh)
    _lu_solve(W, piv, g4, N)
    for i in range(N):
        xn[i] = x[i] + G4_B1 * g1[i] + G4_B2 * g2[i] + G4_B3 * g3[i] + G4_B4 * g4[i]
    fail = _f(p, c, tn, t_stop, xn, xe2, u2, z2, f1, info, ws)
    if fail != FAIL_NONE or fixed:
        return fail, 0.0
    for i in range(N):
        ytmp[i] = G4_E1 * g1[i] + G4_E2 * g2[i] + G4_E3 * g3[i] + G4_E4 * g4[i]
    return FAIL_NONE, _norm(ytmp, x, xn, rtol, atol)


@jit
def _step_rk4(p, c, t, hh, tn, t_stop, x, f0, xn, f1, K, ytmp, xe2, u2, z2, info, ws):
    """One classical Runge-Kutta step; K rows 0..2 hold k2..k4. Returns (fail, 0)."""
    k2, k3, k4 = K[0], K[1], K[2]
    for i in range(N):
        ytmp[i] = x[i] + 0.5 * hh * f0[i]
    fail = _f(p, c, t + 0.5 * hh, t_stop, ytmp, xe2, u2, z2, k2, info, ws)
    if fail != FAIL_NONE:
        return fail, 0.0
    for i in range(N):
        ytmp[i] = x[i] + 0.5 * hh * k2[i]
    fail = _f(p, c, t + 0.5 * hh, t_stop, ytmp, xe2, u2, z2, k3, info, ws)
    if fail != FAIL_NONE:
        return fail, 0.0
    for i in range(N):
        ytmp[i] = x[i] + hh * k3[i]
    fail = _f(p, c, tn, t_stop, ytmp, xe2, u2, z2, k4, info, ws)
    if fail != FAIL_NONE:
        return fail, 0.0
    for i in range(N):
        xn[i] = x[i] + hh / 6.0 * (f0[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i])
    return _f(p, c, tn, t_stop, xn, xe2, u2, z2, f1, info, ws), 0.0


@jit
def _dense_data(method, hh, x, xn, f0, f1, K, dense):
    """Dense-output data of the step just accepted."""
    if method == METHOD_DOPRI5:
        for i in range(N):
            dy = xn[i] - x[i]
            bspl = hh * f0[i] - dy
            dense[0, i] = x[i]
            dense[1, i] = dy
            dense[2, i] = bspl
            dense[3, i] = dy - hh * f1[i] - bspl
            dense[4, i] = hh * (D1 * f0[i] + D3 * K[1, i] + D4 * K[2, i] + D5 * K[3, i] + D6 * K[4, i]
                                + D7 * f1[i])
    elif method == METHOD_ROS23:
        for i in range(N):
            dense[0, i] = x[i]
            dense[1, i] = hh * K[0, i]
            dense[2, i] = hh * K[1, i]
    else:
        for i in range(N):
            dense[0, i] = x[i]
            dense[1, i] = xn[i]
            dense[2, i] = hh * f0[i]
            dense[3, i] = hh * f1[i]


@jit
def _locate(p, c, method, dense, t, hh, t_stop, k, ga, gb, direction, ytmp, xe, u, z, ftmp, info, ws):
    """Fraction of the step where event ``k`` crosses zero (Illinois method on the dense output)."""
    sa, sb = 0.0, 1.0
    side = 0
    for _ in range(80):
        if sb - sa < 1e-13:
            break
        sm = (sa * gb - sb * ga) / (gb - ga) if gb != ga else 0.5 * (sa + sb)
        if not (sa < sm < sb):
            sm = 0.5 * (sa + sb)
        _dense(method, dense, sm, hh, ytmp)
        tm = t + sm * hh
        _f(p, c, tm, t_stop, ytmp, xe, u, z, ftmp, info, ws)
        gm = C.event_value(p, c, k, tm, xe, u, z)
        if _crossed(ga, gm, direction) or gm == 0.0:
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
def integrate(p, c, x0, t0, t_end, t_out, breaks, method, rtol, atol, h_init, max_step, max_steps,
              fixed_step, y_out, x_final, ev_out, info):
    """Integrate from ``t0`` to ``t_end``; see the module docstring.

    Parameters
    ----------
    p : ndarray (MODEL_SIZE,)
        Model parameters (:mod:`atvsim.core.params`).
    c : ndarray
        Control array (:mod:`atvsim.core.controls`).
    x0 : ndarray (N_STATE,)
        Initial state.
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
    y_out : ndarray (n_out, N_STATE)
        Output states at ``t_out`` (rows up to INFO_N_OUT filled).
    x_final : ndarray (N_STATE,)
        State at the time reached.
    ev_out : ndarray (k, 3)
        Events (id, time, terminal).
    info : ndarray (INFO_SIZE,)
        Status and summaries.
    """
    for i in range(INFO_SIZE):
        info[i] = 0.0
    info[INFO_EVENT] = -1.0
    n_out = t_out.shape[0]
    ev_cap = ev_out.shape[0]
    xe = np.empty(N)
    u = np.empty(S.N_INPUT)
    z = np.empty(S.N_UNKNOWN)
    x = x0.copy()
    xn = np.empty(N)
    f0 = np.empty(N)
    f1 = np.empty(N)
    K = np.empty((5, N))
    ytmp = np.empty(N)
    dense = np.empty((5, N))
    W = np.empty((N, N))
    J = np.zeros((N, N))
    piv = np.empty(N, dtype=np.int64)
    Tv = np.zeros(N)
    fx = np.empty(N)
    xe2 = np.empty(N)
    u2 = np.empty(S.N_INPUT)
    z2 = np.empty(S.N_UNKNOWN)
    ftmp = np.empty(N)
    ws = np.empty(C.RHS_WORKSPACE)
    gprev = np.zeros(C.N_EVENTS)
    gnew = np.zeros(C.N_EVENTS)

    # sorted breakpoints inside (t0, t_end), then t_end
    nb = 0
    bk = np.empty(breaks.shape[0] + 1)
    for b in breaks:
        if t0 < b < t_end:
            bk[nb] = b
            nb += 1
    stops = np.empty(nb + 1)
    stops[:nb] = np.sort(bk[:nb])
    stops[nb] = t_end

    t = t0
    j_out = 0
    while j_out < n_out and t_out[j_out] <= t0:
        for i in range(N):
            y_out[j_out, i] = x[i]
        j_out += 1
    fail = _f(p, c, t, math.inf, x, xe, u, z, f0, info, ws)  # right-continuous at t0
    if fail != FAIL_NONE:
        info[INFO_STATUS] = STATUS_FAILED
        info[INFO_FAIL] = fail
        info[INFO_T] = t
        x_final[:] = x
        info[INFO_N_OUT] = j_out
        return
    info[INFO_MAX_ABS_M] = abs(C.steer_moment_of(c, u, z))
    info[INFO_MIN_MARGIN] = C.load_margin(p, c, xe, u, z)
    pw_prev = C.track_power(p, xe, u)
    for k in range(C.N_EVENTS):
        if _event_active(c, k):
            gprev[k] = C.event_value(p, c, k, t, xe, u, z)

    adaptive = method != METHOD_RK4 and not fixed_step
    h = h_init
    if adaptive and h <= 0.0:  # first step from the scales of y and f (Hairer's heuristic, simplified)
        d0 = 0.0
        d1 = 0.0
        for i in range(N):
            sc = atol + rtol * abs(x[i])
            d0 += (x[i] / sc) ** 2
            d1 += (f0[i] / sc) ** 2
        d0 = math.sqrt(d0 / N)
        d1 = math.sqrt(d1 / N)
        h = 1e-6 if (d0 < 1e-5 or d1 < 1e-5) else 0.01 * d0 / d1
    h = min(h, max_step)
    order = 5.0 if method == METHOD_DOPRI5 else (4.0 if method == METHOD_ROS4 else 3.0)
    seg = 0
    nsteps = 0
    status = STATUS_COMPLETED
    failed = FAIL_NONE
    rejected_last = False
    jac_age = JAC_AGE
    while seg <= nb:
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
        # ---------------------------------------------------------------- one step
        if method == METHOD_DOPRI5:
            fail, errn = _step_dopri5(p, c, t, hh, tn, t_stop, x, f0, xn, f1, K, ytmp, xe2, u2, z2, info, ws,
                                      rtol, atol, fixed_step)
        elif method == METHOD_ROS23 or method == METHOD_ROS4:
            # ros23 is a W-method (order 2 with any Jacobian): refresh J after a rejection, at a
            # restart and every JAC_AGE steps; ros4 refreshes it every JAC_AGE_ROS4 steps
            fail = FAIL_NONE
            if jac_age >= (JAC_AGE if method == METHOD_ROS23 else JAC_AGE_ROS4) or rejected_last:
                jac_age = 0
                fail = _jacobian(p, c, t, t_stop, x, xe, f0, J, Tv, ytmp, fx, xe2, u2, z2, info, ws)
            errn = 0.0
            if fail == FAIL_NONE:
                if method == METHOD_ROS23:
                    fail, errn = _step_ros23(p, c, t, hh, tn, t_stop, x, f0, xn, f1, K, ytmp, xe2, u2, z2, info,
                                             ws, rtol, atol, fixed_step, J, Tv, W, piv)
                else:
                    fail, errn = _step_ros4(p, c, t, hh, tn, t_stop, x, f0, xn, f1, K, ytmp, xe2, u2, z2, info,
                                            ws, rtol, atol, fixed_step, J, Tv, W, piv)
        else:
            fail, errn = _step_rk4(p, c, t, hh, tn, t_stop, x, f0, xn, f1, K, ytmp, xe2, u2, z2, info, ws)
        # ---------------------------------------------------------------- accept or reject
        if fail != FAIL_NONE or errn > 1.0 or not math.isfinite(errn):
            if not adaptive:
                failed = fail if fail != FAIL_NONE else FAIL_NONFINITE
                break
            info[INFO_NREJECT] += 1.0
            if fail != FAIL_NONE or not math.isfinite(errn):
                h = 0.25 * hh
            else:
                h = hh * max(0.2, 0.9 * errn ** (-1.0 / order))
            rejected_last = True
            if h < 1e-14 * max(1.0, abs(t)):
                failed = fail if fail != FAIL_NONE else FAIL_STEP_SIZE
                break
            continue
        nsteps += 1
        _dense_data(method, hh, x, xn, f0, f1, K, dense)
        # events between t and tn (xe2, u2, z2 hold the evaluation at (tn, xn))
        t_term = math.inf
        k_term = -1
        for k in range(C.N_EVENTS):
            if not _event_active(c, k):
                continue
            gnew[k] = C.event_value(p, c, k, _stage_time(tn, t_stop), xe2, u2, z2)
            base = C.EVENT_BASE[k]
            direction = c[base + 2]
            if _crossed(gprev[k], gnew[k], direction):
                sb = _locate(p, c, method, dense, t, hh, t_stop, k, gprev[k], gnew[k], direction, ytmp, xe, u, z,
                             ftmp, info, ws)
                te = t + sb * hh
                terminal = c[base + 1] > 0.5
                n_ev = int(info[INFO_N_EVENTS])
                if n_ev < ev_cap:
                    ev_out[n_ev, 0] = k
                    ev_out[n_ev, 1] = te
                    ev_out[n_ev, 2] = 1.0 if terminal else 0.0
                    info[INFO_N_EVENTS] = n_ev + 1
                if terminal and te < t_term:
                    t_term = te
                    k_term = k
        t_reach = tn if k_term < 0 else t_term
        # outputs in (t, t_reach] (strictly before a terminal event)
        while j_out < n_out and (t_out[j_out] <= t_reach if k_term < 0 else t_out[j_out] < t_reach):
            _dense(method, dense, min(1.0, (t_out[j_out] - t) / hh), hh, ytmp)
            for i in range(N):
                y_out[j_out, i] = ytmp[i]
            j_out += 1
        if k_term >= 0:
            _dense(method, dense, (t_term - t) / hh, hh, x)
            _f(p, c, t_term, t_stop, x, xe, u, z, ftmp, info, ws)
            pw = C.track_power(p, xe, u)
            info[INFO_ENERGY] += 0.5 * (pw_prev + pw) * (t_term - t)
            info[INFO_MAX_ABS_M] = max(info[INFO_MAX_ABS_M], abs(C.steer_moment_of(c, u, z)))
            info[INFO_MIN_MARGIN] = min(info[INFO_MIN_MARGIN], C.load_margin(p, c, xe, u, z))
            t = t_term
            status = STATUS_EVENT
            info[INFO_EVENT] = k_term
            break
        # summaries at the new point (left limit at a segment end)
        pw = C.track_power(p, xe2, u2)
        info[INFO_ENERGY] += 0.5 * (pw_prev + pw) * hh
        info[INFO_MAX_ABS_M] = max(info[INFO_MAX_ABS_M], abs(C.steer_moment_of(c, u2, z2)))
        info[INFO_MIN_MARGIN] = min(info[INFO_MIN_MARGIN], C.load_margin(p, c, xe2, u2, z2))
        gprev[:] = gnew
        t = tn
        x[:] = xn
        f0[:] = f1
        xe[:] = xe2
        u[:] = u2
        z[:] = z2
        pw_prev = pw
        if adaptive:
            fac = 5.0 if errn == 0.0 else min(5.0, max(0.2, 0.9 * errn ** (-1.0 / order)))
            if rejected_last:
                fac = min(fac, 1.0)
            hnew = hh * fac
            h = hnew if not last else max(h, hnew)
        rejected_last = False
        jac_age += 1
        if last:
            jac_age = JAC_AGE
            seg += 1
            if seg <= nb:  # restart at the breakpoint: right-continuous inputs
                fail = _f(p, c, t, math.inf, x, xe, u, z, f0, info, ws)
                if fail != FAIL_NONE:
                    failed = fail
                    break
                pw_prev = C.track_power(p, xe, u)
                for k in range(C.N_EVENTS):
                    if _event_active(c, k):
                        gprev[k] = C.event_value(p, c, k, t, xe, u, z)
    if failed != FAIL_NONE:
        status = STATUS_FAILED
        info[INFO_FAIL] = failed
    info[INFO_STATUS] = status
    info[INFO_T] = t
    info[INFO_H] = h
    info[INFO_NSTEPS] = nsteps
    info[INFO_N_OUT] = j_out
    x_final[:] = x


@jit_parallel
def integrate_batch(P, Cs, X0, t_end, t_out, BR, NBR, method, rtol, atol, h_init, max_step, max_steps, Y, XF,
                    EV, INFO):
    """:func:`integrate` for every row of ``P`` (runs), in parallel over runs (numba ``prange``).

    ``P`` (runs, MODEL_SIZE), ``Cs`` (runs, control length), ``X0`` (runs, N_STATE),
    ``BR`` (runs, k) breakpoints of which the first ``NBR[r]`` count; outputs
    ``Y`` (runs, n_out, N_STATE), ``XF`` (runs, N_STATE), ``EV`` (runs, k, 3),
    ``INFO`` (runs, INFO_SIZE).
    """
    n = P.shape[0]
    for r in prange(n):
        integrate(P[r], Cs[r], X0[r], 0.0, t_end, t_out, BR[r, : NBR[r]], method, rtol, atol, h_init, max_step,
                  max_steps, False, Y[r], XF[r], EV[r], INFO[r])
