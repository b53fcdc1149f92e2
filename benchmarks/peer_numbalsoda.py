"""The benchmark's model written as a speed-minded user would: numba right-hand side, numbalsoda LSODA.

A peer of `bench_simulate.py` and `bench_peer.py`, independent of atvsim: the same equations as
`plain_reference.py` (the consistent Newton-Euler model of docs/theory.md on firm ground, the
Fig. 7 ramp of alpha from pi/12 to pi/4 in 10 s then held, a PI speed hold at 1 m/s, the
paper-fig5 vehicle read from its TOML file), restated with scalar loops for numba: the six
equations of motion are assembled as rows of a 6x6 system in the unknowns
``q = [dv1x, dv1y, dw1, M, Fx, Fy]`` and solved by Gaussian elimination with partial pivoting.
The right-hand side is a numba ``cfunc`` that numbalsoda's LSODA (a C++ port of ODEPACK's
LSODA, called from numba) integrates, in two segments (restarted at the end of the ramp, where
alpha has a kink), with output at the requested times; a ``prange`` loop runs batches.

numbalsoda is an optional benchmark dependency (``pip install numbalsoda``; it builds with
gfortran: ``apt-get install gfortran``).
"""

from __future__ import annotations

import math
import tomllib
from pathlib import Path

import numba as nb
import numpy as np
from numbalsoda import lsoda, lsoda_sig

G = 9.80665
PRESET = Path(__file__).resolve().parents[1] / "src" / "atvsim" / "presets" / "paper-fig5.toml"
MU, F_R = 0.6, 0.06  # FirmGround() defaults
A0, A1, T_RAMP = math.pi / 12, math.pi / 4, 10.0
V_REF = 1.0

# the data array: parameters, then an evaluation counter
(D_EPS, D_B, D_HH, D_M1, D_L1, D_H1, D_LH1, D_N1, D_I1, D_M2, D_L2, D_H2, D_LH2, D_N2, D_I2, D_KP, D_KI, D_FF,
 D_A1, D_NFEV, D_SIZE) = range(21)


def parameters(eps: float, a1: float = A1, preset: Path = PRESET) -> np.ndarray:
    """The data array of the right-hand side: the vehicle from the preset file, the friction band
    ``eps`` (m/s), the final articulation angle ``a1`` (rad)."""
    d = tomllib.loads(preset.read_text())
    B = float(d["gauge"])
    data = np.zeros(D_SIZE)
    data[D_EPS], data[D_B], data[D_HH] = eps, B, float(d["joint_height"])
    for unit, base in (("front", D_M1), ("rear", D_M2)):
        u = d[unit]
        m, L = float(u["mass"]), float(u["contact_length"])
        data[base:base + 6] = (m, L, float(u["cg_height"]), float(u["joint_distance"]), float(u["road_wheels"]),
                               m * (L**2 + B**2) / 12.0)  # yaw inertia of a uniform box
    mass = data[D_M1] + data[D_M2]
    data[D_KP] = data[D_KI] = 4.0 * mass
    data[D_FF] = F_R * mass * G
    data[D_A1] = a1
    return data


@nb.njit(cache=True, inline="always")
def _ground(d, base, vx, vy, w, mx, my, out):
    """Ground force (Fx, Fy, Mz) on a unit as affine rows: out[j] = c + k . q, out[j, 0] = c, out[j, 1:] = k,
    from its load moments ``mx``, ``my`` (affine rows too); loads per road wheel with load transfer."""
    eps, B = d[D_EPS], d[D_B]
    m, L, n = d[base], d[base + 1], int(d[base + 4])
    n0 = m * G / (2 * n)
    sum_x2 = 0.0
    for k in range(n):
        xk = L / 2 - k * L / (n - 1)
        sum_x2 += xk * xk
    s = np.zeros((3, 3))  # [force][sum of per-load, per-load * nx, per-load * ny]
    for side in (1.0, -1.0):
        y = side * B / 2
        for k in range(n):
            xk = L / 2 - k * L / (n - 1)
            lat = -MU * min(max((vy + w * xk) / eps, -1.0), 1.0)
            lon = -F_R * min(max((vx - w * y) / eps, -1.0), 1.0)
            nx, ny = side / (n * B), xk / (2 * sum_x2)
            for j, per in enumerate((lon, lat, xk * lat - y * lon)):
                s[j, 0] += per
                s[j, 1] += per * nx
                s[j, 2] += per * ny
    for j in range(3):
        for i in range(7):
            out[j, i] = s[j, 1] * mx[i] + s[j, 2] * my[i]
        out[j, 0] += s[j, 0] * n0


@nb.njit(cache=True)
def rhs(t, s, ds, d):
    """The right-hand side: s = [x1, y1, theta1, v1x, v1y, w1, integral of the speed error]."""
    d[D_NFEV] += 1.0
    v1x, v1y, w1, integ, th1 = s[3], s[4], s[5], s[6], s[2]
    if t < T_RAMP:
        da = (d[D_A1] - A0) / T_RAMP
        a = A0 + da * t
    else:
        a, da = d[D_A1], 0.0
    ca, sa = math.cos(a), math.sin(a)
    LH1, LH2, hH = d[D_LH1], d[D_LH2], d[D_HH]
    thrust = (d[D_FF] + d[D_KP] * (V_REF - v1x) + d[D_KI] * integ) / 4.0
    w2 = w1 - da
    v2x = v1x * ca - (v1y - w1 * LH1) * sa
    v2y = v1x * sa + (v1y - w1 * LH1) * ca - w2 * LH2
    r = np.zeros((12, 7))  # affine rows: c, then the coefficients of the six unknowns
    a1x, a1y, a2x, a2y, f2x, f2y, mx1, my1, mx2, my2 = r[0], r[1], r[2], r[3], r[4], r[5], r[6], r[7], r[8], r[9]
    a1x[0], a1x[1] = -w1 * v1y, 1.0
    a1y[0], a1y[2] = w1 * v1x, 1.0
    # joint acceleration in the front frame: a1 + w1^2 LH1 along x, - LH1 dw1 along y
    for i in range(7):
        ahx = a1x[i] + (w1 * w1 * LH1 if i == 0 else 0.0)
        ahy = a1y[i] - (LH1 if i == 3 else 0.0)
        a2x[i] = ca * ahx - sa * ahy + (w2 * w2 * LH2 if i == 0 else 0.0)
        a2y[i] = sa * ahx + ca * ahy - (LH2 if i == 3 else 0.0)
    f2x[5], f2x[6] = -ca, sa  # joint force on the rear unit, rear frame: -R(alpha)^T F
    f2y[5], f2y[6] = -sa, -ca
    for i in range(7):
        mx1[i] = -d[D_H1] * d[D_M1] * a1y[i] + (hH if i == 6 else 0.0)
        my1[i] = -d[D_H1] * d[D_M1] * a1x[i] + (hH if i == 5 else 0.0)
        mx2[i] = -d[D_H2] * d[D_M2] * a2y[i] + hH * f2y[i]
        my2[i] = -d[D_H2] * d[D_M2] * a2x[i] + hH * f2x[i]
    g1 = np.zeros((3, 7))
    g2 = np.zeros((3, 7))
    _ground(d, D_M1, v1x, v1y, w1, mx1, my1, g1)
    _ground(d, D_M2, v2x, v2y, w2, mx2, my2, g2)
    A = np.zeros((6, 7))  # the six equations, rows [c, k]: c + k . q = 0
    for i in range(7):
        A[0, i] = d[D_M1] * a1x[i] - g1[0, i] - (1.0 if i == 5 else 0.0)
        A[1, i] = d[D_M1] * a1y[i] - g1[1, i] - (1.0 if i == 6 else 0.0)
        A[2, i] = (d[D_I1] if i == 3 else 0.0) - g1[2, i] + (LH1 if i == 6 else 0.0) - (1.0 if i == 4 else 0.0)
        A[3, i] = d[D_M2] * a2x[i] - g2[0, i] - f2x[i]
        A[4, i] = d[D_M2] * a2y[i] - g2[1, i] - f2y[i]
        A[5, i] = (d[D_I2] if i == 3 else 0.0) - g2[2, i] - LH2 * f2y[i] + (1.0 if i == 4 else 0.0)
    A[0, 0] -= 2 * thrust
    A[3, 0] -= 2 * thrust
    q = _solve6(A)
    ds[0] = v1x * math.cos(th1) - v1y * math.sin(th1)
    ds[1] = v1x * math.sin(th1) + v1y * math.cos(th1)
    ds[2] = w1
    ds[3], ds[4], ds[5] = q[0], q[1], q[2]
    ds[6] = V_REF - v1x


@nb.njit(cache=True, inline="always")
def _solve6(A):
    """q with A[:, 1:] q = -A[:, 0], Gaussian elimination with partial pivoting (A is overwritten)."""
    for col in range(6):
        piv = col
        for r in range(col + 1, 6):
            if abs(A[r, col + 1]) > abs(A[piv, col + 1]):
                piv = r
        if piv != col:
            for i in range(7):
                A[col, i], A[piv, i] = A[piv, i], A[col, i]
        for r in range(col + 1, 6):
            f = A[r, col + 1] / A[col, col + 1]
            for i in range(7):
                A[r, i] -= f * A[col, i]
    q = np.zeros(6)
    for col in range(5, -1, -1):
        acc = -A[col, 0]
        for i in range(col + 1, 6):
            acc -= A[col, i + 1] * q[i]
        q[col] = acc / A[col, col + 1]
    return q


@nb.cfunc(lsoda_sig, cache=True)
def _rhs_c(t, s_, ds_, d_):
    s = nb.carray(s_, (7,))
    ds = nb.carray(ds_, (7,))
    d = nb.carray(d_, (D_SIZE,))
    rhs(t, s, ds, d)


FUNCPTR = _rhs_c.address


@nb.njit(cache=True)
def initial_state(d):
    """At the no-slip turn at 1 m/s, no side slip: [x1, y1, theta1, v1x, v1y, w1, integral]."""
    da = (d[D_A1] - A0) / T_RAMP
    w1 = (V_REF * math.sin(A0) + da * d[D_LH2]) / (d[D_LH1] * math.cos(A0) + d[D_LH2])
    return np.array([0.0, 0.0, 0.0, V_REF, 0.0, w1, 0.0])


@nb.njit(cache=True)
def simulate(d, t_out, rtol, atol):
    """Rows [x1, y1, theta1, v1x, v1y, w1] at ``t_out`` (from 0, increasing, last = the end), and success."""
    s0 = initial_state(d)
    Y = np.empty((t_out.shape[0], 6))
    ok = True
    row = 0
    for seg in range(2):
        ta = 0.0 if seg == 0 else T_RAMP
        tb = T_RAMP if seg == 0 else t_out[-1]
        while row < t_out.shape[0] and t_out[row] == ta:  # rows at the segment's start: its state
            Y[row, :] = s0[:6]
            row += 1
        k = row
        while k < t_out.shape[0] and (t_out[k] < tb or (seg == 1 and t_out[k] <= tb)):
            k += 1
        te = np.empty(k - row + 2)
        te[0] = ta
        te[1:k - row + 1] = t_out[row:k]
        te[-1] = tb
        if k - row > 0 and te[-2] == tb:  # the last row is the end
            te = te[:-1]
        usol, good = lsoda(FUNCPTR, s0, te, d, rtol, atol, 10**7)
        ok = ok and good
        for i in range(k - row):
            Y[row + i, :] = usol[1 + i, :6]
        s0 = usol[-1].copy()
        row = k
    return Y, ok


@nb.njit(cache=True, parallel=True)
def simulate_batch(D, t_out, rtol, atol):
    """`simulate` for each row of ``D`` in parallel (numba ``prange``): final states (runs, 6), successes."""
    n = D.shape[0]
    XF = np.empty((n, 6))
    OK = np.empty(n, dtype=np.bool_)
    for r in nb.prange(n):
        Y, ok = simulate(D[r], t_out, rtol, atol)
        XF[r] = Y[-1]
        OK[r] = ok
    return XF, OK
