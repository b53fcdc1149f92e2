"""A plain scipy + numpy implementation of the benchmark's model, written independently of atvsim.

The reference of `bench_simulate.py`: the consistent Newton-Euler model of
docs/theory.md ("Dynamics (section III)") on firm ground, for one manoeuvre
(the Fig. 7 ramp: alpha from pi/12 to pi/4 in 10 s, then held; a PI speed
hold at 1 m/s), integrated by ``scipy.integrate.solve_ivp`` (RK45). It uses
nothing of atvsim: the vehicle is read from the preset's TOML file and every
equation is restated here from the documentation, in a different form from
the core's (the six equations of motion are built as affine expressions in
the unknowns, with numpy vectors over the road wheels), so the agreement of
the two trajectories is also an independent check of the core.

Equations (docs/theory.md, ISO signs, unit 1 front, unit 2 rear):

- kinematics: rear velocity (2), body accelerations a = dv/dt + w x v (3)-(4),
  rear acceleration by transport of the joint's acceleration (5);
- loads at road wheel k of side j: N = m g/(2n) + s_j Mx/(n B) + My x_k / (2 sum x_k^2),
  with Mx = h (-m a_y) + hH F_y, My = h (-m a_x) + hH F_x (inertial force at the
  CG height, joint force at hH: F on the front unit, -R(alpha) F on the rear);
- friction: dF_y = -mu N sat((v_y + w x_k)/eps), dF_x = -f_r N sat((v_x - w y_j)/eps);
- Newton-Euler about each CG (six equations, linear in dv1x, dv1y, dw1, M, Fx, Fy);
- drive: total thrust f_r (m1 + m2) g + kp e + ki integral(e), e = 1 - v1x, shared equally.
"""

from __future__ import annotations

import math
import tomllib
from pathlib import Path

import numpy as np
from scipy.integrate import solve_ivp

G = 9.80665
PRESET = Path(__file__).resolve().parents[1] / "src" / "atvsim" / "presets" / "paper-fig5.toml"
MU, F_R = 0.6, 0.06  # FirmGround() defaults (docs: mu 0.6, f_r 0.06)
A0, A1, T_RAMP = math.pi / 12, math.pi / 4, 10.0
V_REF = 1.0


class Unit:
    """One tracked unit from the preset file: mass, yaw inertia (uniform box), road wheels."""

    def __init__(self, d: dict, gauge: float) -> None:
        self.m = float(d["mass"])
        self.L = float(d["contact_length"])
        self.h = float(d["cg_height"])
        self.LH = float(d["joint_distance"])
        self.n = int(d["road_wheels"])
        self.I = self.m * (self.L**2 + gauge**2) / 12.0
        # wheel positions, both sides: x from +L/2 (front) to -L/2; side +1 left, -1 right
        xk = np.linspace(self.L / 2, -self.L / 2, self.n)
        self.x = np.concatenate([xk, xk])
        self.side = np.concatenate([np.ones(self.n), -np.ones(self.n)])
        self.y = self.side * gauge / 2
        self.sum_x2 = float(np.sum(xk**2))


class Affine:
    """c + k . q for the unknowns q = [dv1x, dv1y, dw1, M, Fx, Fy] (c a number, k a 6-vector)."""

    def __init__(self, c: float = 0.0, k: np.ndarray | None = None) -> None:
        self.c = c
        self.k = np.zeros(6) if k is None else k

    @staticmethod
    def unknown(i: int) -> Affine:
        k = np.zeros(6)
        k[i] = 1.0
        return Affine(0.0, k)

    def __add__(self, o):
        return Affine(self.c + o.c, self.k + o.k) if isinstance(o, Affine) else Affine(self.c + o, self.k)

    __radd__ = __add__

    def __sub__(self, o):
        return self + (-1.0) * o

    def __rsub__(self, o):
        return (-1.0) * self + o

    def __mul__(self, s: float) -> Affine:
        return Affine(self.c * s, self.k * s)

    __rmul__ = __mul__

    def __neg__(self) -> Affine:
        return self * -1.0


class PlainModel:
    """The benchmark's model and manoeuvre, restated from docs/theory.md."""

    def __init__(self, eps: float, preset: Path = PRESET) -> None:
        self.eps = eps  # half-width of the linear zone of the regularised sign, m/s
        d = tomllib.loads(preset.read_text())
        self.B = float(d["gauge"])
        self.hH = float(d["joint_height"])
        self.u1 = Unit(d["front"], self.B)
        self.u2 = Unit(d["rear"], self.B)
        mass = self.u1.m + self.u2.m
        self.kp = self.ki = 4.0 * mass
        self.feedforward = F_R * mass * G
        self.nfev = 0

    # ------------------------------------------------------------------ inputs
    @staticmethod
    def alpha(t: float) -> tuple[float, float]:
        """Prescribed articulation angle and rate (the ramp, then held)."""
        if t < T_RAMP:
            rate = (A1 - A0) / T_RAMP
            return A0 + rate * t, rate
        return A1, 0.0

    def initial_state(self) -> np.ndarray:
        """[x1, y1, theta1, v1x, v1y, w1, integral]: at rest on the no-slip turn at 1 m/s."""
        a, da = self.alpha(0.0)
        L1H, L2H = self.u1.LH, self.u2.LH
        w1 = (V_REF * math.sin(a) + da * L2H) / (L1H * math.cos(a) + L2H)  # no side slip
        return np.array([0.0, 0.0, 0.0, V_REF, 0.0, w1, 0.0])

    # ------------------------------------------------------------------ ground
    def ground(self, u: Unit, vx: float, vy: float, w: float, Mx: Affine, My: Affine):
        """Ground force (Fx, Fy, Mz about the CG) on a unit as affine expressions."""
        lat = -MU * np.clip((vy + w * u.x) / self.eps, -1.0, 1.0)  # per unit load
        lon = -F_R * np.clip((vx - w * u.y) / self.eps, -1.0, 1.0)
        n0 = u.m * G / (2 * u.n)
        nx = u.side / (u.n * self.B)
        ny = u.x / (2 * u.sum_x2)
        out = []
        for per_load in (lon, lat, u.x * lat - u.y * lon):  # Fx, Fy, Mz = x Fy - y Fx
            out.append(float(np.sum(per_load)) * n0 + float(np.sum(per_load * nx)) * Mx
                       + float(np.sum(per_load * ny)) * My)
        return out

    # ------------------------------------------------------------------ right-hand side
    def rhs(self, t: float, s: np.ndarray) -> np.ndarray:
        self.nfev += 1
        x1, y1, th1, v1x, v1y, w1, integ = s
        a, da = self.alpha(t)
        u1, u2 = self.u1, self.u2
        ca, sa = math.cos(a), math.sin(a)
        q = [Affine.unknown(i) for i in range(6)]
        dv1x, dv1y, dw1, M, Fx, Fy = q
        # drive
        total = self.feedforward + self.kp * (V_REF - v1x) + self.ki * integ
        thrust = total / 4.0
        # kinematics: rear velocity (2), accelerations (3)-(5); ddalpha = 0 on the ramp and after
        w2 = w1 - da
        v2x = v1x * ca - (v1y - w1 * u1.LH) * sa
        v2y = v1x * sa + (v1y - w1 * u1.LH) * ca - w2 * u2.LH
        a1x = dv1x - w1 * v1y
        a1y = dv1y + w1 * v1x
        ahx = a1x + w1 * w1 * u1.LH
        ahy = a1y - u1.LH * dw1
        a2x = ca * ahx - sa * ahy + w2 * w2 * u2.LH
        a2y = sa * ahx + ca * ahy - u2.LH * dw1
        dw2 = dw1
        # joint force on the rear unit, rear frame
        F2x = -(ca * Fx - sa * Fy)
        F2y = -(sa * Fx + ca * Fy)
        # load moments: inertial force at the CG height, joint force at hH
        Mx1 = u1.h * (-u1.m) * a1y + self.hH * Fy
        My1 = u1.h * (-u1.m) * a1x + self.hH * Fx
        Mx2 = u2.h * (-u2.m) * a2y + self.hH * F2y
        My2 = u2.h * (-u2.m) * a2x + self.hH * F2x
        G1x, G1y, G1z = self.ground(u1, v1x, v1y, w1, Mx1, My1)
        G2x, G2y, G2z = self.ground(u2, v2x, v2y, w2, Mx2, My2)
        # Newton-Euler, each as (left side) - (right side) = 0; equal thrusts give no yaw moment
        eqs = [
            u1.m * a1x - (G1x + 2 * thrust + Fx),
            u1.m * a1y - (G1y + Fy),
            u1.I * dw1 - (G1z - u1.LH * Fy + M),
            u2.m * a2x - (G2x + 2 * thrust + F2x),
            u2.m * a2y - (G2y + F2y),
            u2.I * dw2 - (G2z + u2.LH * F2y - M),
        ]
        A = np.array([e.k for e in eqs])
        b = -np.array([e.c for e in eqs])
        sol = np.linalg.solve(A, b)
        return np.array([v1x * math.cos(th1) - v1y * math.sin(th1), v1x * math.sin(th1) + v1y * math.cos(th1),
                         w1, sol[0], sol[1], sol[2], V_REF - v1x])

    def simulate(self, t_out: np.ndarray, rtol: float = 1e-6, atol: float = 1e-8, method: str = "RK45") -> np.ndarray:
        """solve_ivp from 0 to t_out[-1], restarted at the end of the ramp; rows [x1, y1, theta1, v1x, v1y, w1]."""
        self.nfev = 0
        s = self.initial_state()
        rows = []
        t_end = float(t_out[-1])
        for ta, tb in ((0.0, T_RAMP), (T_RAMP, t_end)):
            keep = (t_out >= ta) & ((t_out < tb) if tb < t_end else (t_out <= tb))
            te = np.append(t_out[keep], tb) if tb < t_end else t_out[keep]
            sol = solve_ivp(self.rhs, (ta, tb), s, method=method, t_eval=te, rtol=rtol, atol=atol)
            if not sol.success:
                raise RuntimeError(sol.message)
            s = sol.y[:, -1]
            rows.append(sol.y[:6, : keep.sum()].T)
        return np.vstack(rows)


if __name__ == "__main__":
    import time

    import sys

    eps, method = float(sys.argv[1]), sys.argv[2]  # e.g. 2e-5 LSODA
    pm = PlainModel(eps)
    t_out = np.linspace(0.0, 50.0, 1001)
    t0 = time.perf_counter()
    Y = pm.simulate(t_out, method=method)
    print(f"{method} eps {eps:g}: {time.perf_counter() - t0:.2f} s, {pm.nfev} evaluations; "
          f"final x1, y1 = {Y[-1, 0]:.6f}, {Y[-1, 1]:.6f}")
