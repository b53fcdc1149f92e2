"""Audit of the paper's appendix: its closed form of (34)-(35) against (26)-(33) as printed.

Everything here is in the paper's own convention, as printed: body frames with
x forward and y to the RIGHT (the printed (2)-(5) and (9) are consistent with
that; docs/theory.md, "Deviations from the printed paper"), yaw counter-clockwise, track 1 = inside,
2 = outside, soft ground (the appendix is the soft-ground form), and the
centrifugal components F_icx, F_icy and the ICR offsets D_i treated as given
quantities, as the appendix treats them.

"Assembled" means: the printed equations (26)-(31) with the soft-ground forces
(21)-(25) and the joint relation (33) are evaluated as affine functions of
the unknowns q = (dv1x, dv1y, ddtheta1, ddalpha) and the inputs
u = (F11d, F12d, F21d, F22d, M). The joint forces are eliminated the way the
appendix does it: F1x and F1y come from (26)-(27), and F2x and F2y from (33).
The rows are then (28), (29), (30) and (31), each scaled so that one printed
structural entry matches (a13 = I1z, b23 = 1, a34 = -m2 L2H, a43 = I2z). The
appendix's formulas are implemented exactly as printed, reading the "a32" of
row 4 of (34) as a42. Both are evaluated at random states, and each
coefficient is reported as agreeing or differing, with the largest difference.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
import numpy as np
import pandas as pd

from .. import _validate as v
from ..model.terrain import SoftGround
from ..model.vehicle import Vehicle

__all__ = ["Params", "assembled", "printed", "audit", "audit_markdown", "REASONS", "NOTES", "random_state"]


@dataclass(frozen=True)
class Params:
    """The symbols of the appendix (SI): vehicle, gravity, eps_s (steer, the printed varepsilon)
    and eps_r (longitudinal, the printed epsilon)."""

    m1: float
    m2: float
    I1z: float
    I2z: float
    L1H: float
    L2H: float
    L1: float
    L2: float
    h1c: float
    h2c: float
    hH: float
    B: float
    g: float
    eps_s: float
    eps_r: float

    @classmethod
    def of(cls, vehicle: Vehicle, terrain: SoftGround, g: float = 9.80665) -> Params:
        return cls(m1=vehicle.m1, m2=vehicle.m2, I1z=vehicle.I1z, I2z=vehicle.I2z, L1H=vehicle.L1H,
                   L2H=vehicle.L2H, L1=vehicle.L1, L2=vehicle.L2, h1c=vehicle.h1c, h2c=vehicle.h2c,
                   hH=vehicle.hH, B=vehicle.B, g=g, eps_s=terrain.eps_steer, eps_r=terrain.eps_long)


# state s: dict with v1x, v1y, w1 (dtheta1), alpha, dalpha, D1, D2, F1cx, F1cy, F2cx, F2cy


def _track_pressure(pr: Params, unit: int, j: int, s: dict[str, float], Fx: float, Fy: float) -> tuple[float, float]:
    """(21), (22): per unit length F_ij(x) = p0 + p1 x for track j (1 inside, 2 outside)."""
    sign = -1.0 if j == 1 else 1.0
    if unit == 1:
        m, L, h, cx, cy = pr.m1, pr.L1, pr.h1c, s["F1cx"], s["F1cy"]
        p0 = m * pr.g / (2 * L) + sign * (cy * h - Fy * pr.hH) / (L * pr.B)
        p1 = -6.0 / L**3 * (cx * h + Fx * pr.hH)
    else:
        m, L, h, cx, cy = pr.m2, pr.L2, pr.h2c, s["F2cx"], s["F2cy"]
        p0 = m * pr.g / (2 * L) + sign * (cy * h - Fy * pr.hH) / (L * pr.B)
        p1 = -6.0 / L**3 * (cx * h - Fx * pr.hH)
    return p0, p1


def _int(p0: float, p1: float, a: float, b: float, k: int) -> float:
    """Integral of (p0 + p1 x) x^k over [a, b]."""
    return p0 * (b ** (k + 1) - a ** (k + 1)) / (k + 1) + p1 * (b ** (k + 2) - a ** (k + 2)) / (k + 2)


def _soft_forces(pr: Params, unit: int, s: dict[str, float], Fx: float, Fy: float) -> dict[str, float]:
    """(23)-(25) on one unit: longitudinal resistance per track, lateral resistance ahead of
    (s1) and behind (s2) the ICR, and the turning-resistance moment about the ICR."""
    L = pr.L1 if unit == 1 else pr.L2
    D = s["D1"] if unit == 1 else s["D2"]
    out: dict[str, float] = {}
    for j in (1, 2):
        p0, p1 = _track_pressure(pr, unit, j, s, Fx, Fy)
        out[f"r{j}"] = pr.eps_r * _int(p0, p1, -L / 2, L / 2, 0)
        out[f"s1{j}"] = pr.eps_s * _int(p0, p1, D, L / 2, 0)
        out[f"s2{j}"] = pr.eps_s * _int(p0, p1, -L / 2, D, 0)
        ahead = _int(p0, p1, D, L / 2, 1) - D * _int(p0, p1, D, L / 2, 0)
        behind = D * _int(p0, p1, -L / 2, D, 0) - _int(p0, p1, -L / 2, D, 1)
        out[f"M{j}"] = pr.eps_s * (ahead + behind)
    return out


def _rear_acc(pr: Params, s: dict[str, float], q: np.ndarray) -> tuple[float, float]:
    """(5): rear-unit accelerations a2x, a2y, with f2 including -ddalpha L2H."""
    v1x, v1y, w1, al, da = s["v1x"], s["v1y"], s["w1"], s["alpha"], s["dalpha"]
    c, sn = math.cos(al), math.sin(al)
    f1 = (w1 - da) ** 2 * pr.L2H + ((v1y + w1 * pr.L1H) * c - v1x * sn) * w1
    f2 = -(v1x * c + (v1y + w1 * pr.L1H) * sn) * w1 - q[3] * pr.L2H
    a2x = q[0] * c + q[1] * sn + q[2] * pr.L1H * sn + f1
    a2y = -q[0] * sn + q[1] * c + q[2] * (pr.L2H + pr.L1H * c) + f2
    return a2x, a2y


def _equations(pr: Params, s: dict[str, float], q: np.ndarray, u: np.ndarray, F1x: float, F1y: float) -> np.ndarray:
    """Residuals (LHS - RHS) of (26)-(31) as printed, with F2 from (33)."""
    v1x, v1y, w1, al = s["v1x"], s["v1y"], s["w1"], s["alpha"]
    c, sn = math.cos(al), math.sin(al)
    F2x = F1x * c + F1y * sn  # (33) inverted (its matrix is its own inverse)
    F2y = F1x * sn - F1y * c
    f1 = _soft_forces(pr, 1, s, F1x, F1y)
    f2 = _soft_forces(pr, 2, s, F2x, F2y)
    F11d, F12d, F21d, F22d, M = u
    a1x = q[0] + v1y * w1  # (3)
    a1y = q[1] - v1x * w1
    a2x, a2y = _rear_acc(pr, s, q)
    th2dd = q[2] - q[3]
    e = np.empty(6)
    e[0] = pr.m1 * a1x - (F11d + F12d - (f1["r1"] + f1["r2"]) - F1x - s["F1cx"])  # (26)
    e[1] = pr.m1 * a1y - ((f1["s11"] + f1["s12"]) + s["F1cy"] - (f1["s21"] + f1["s22"]) - F1y)  # (27)
    e[2] = pr.I1z * q[2] - ((f1["r2"] - f1["r1"]) * pr.B / 2 + (f1["M1"] + f1["M2"]) + (F11d - F12d) * pr.B / 2
                            - s["F1cy"] * s["D1"] + F1y * (pr.L1H + s["D1"]) - M)  # (28)
    e[3] = pr.m2 * a2x - (F21d + F22d - (f2["r1"] + f2["r2"]) + F2x - s["F2cx"])  # (29)
    e[4] = pr.m2 * a2y - ((f2["s11"] + f2["s12"]) + s["F2cy"] - (f2["s21"] + f2["s22"]) - F2y)  # (30)
    e[5] = pr.I2z * th2dd - ((f2["r2"] - f2["r1"]) * pr.B / 2 + (f2["M1"] + f2["M2"]) + (F21d - F22d) * pr.B / 2
                             - s["F2cy"] * s["D2"] - F2y * (pr.L2H - s["D2"]) + M)  # (31)
    return e


def _rows(pr: Params, s: dict[str, float], q: np.ndarray, u: np.ndarray) -> np.ndarray:
    """(28)-(31) with F1x, F1y eliminated by (26)-(27) (affine: solved exactly)."""
    e00 = _equations(pr, s, q, u, 0.0, 0.0)[:2]
    ex = _equations(pr, s, q, u, 1.0, 0.0)[:2] - e00
    ey = _equations(pr, s, q, u, 0.0, 1.0)[:2] - e00
    F1x, F1y = np.linalg.solve(np.column_stack([ex, ey]), -e00)
    return _equations(pr, s, q, u, float(F1x), float(F1y))[2:]


def assembled(pr: Params, s: dict[str, float]) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """A (4x4), T (4), B (4x5) of (34)-(35) assembled from (26)-(33), rows scaled as the appendix's."""
    q0, u0 = np.zeros(4), np.zeros(5)
    r0 = _rows(pr, s, q0, u0)
    A = np.column_stack([_rows(pr, s, np.eye(4)[k], u0) - r0 for k in range(4)])
    Bm = -np.column_stack([_rows(pr, s, q0, np.eye(5)[k]) - r0 for k in range(5)])
    T = -r0
    scale = np.array([pr.I1z / A[0, 2], 1.0 / Bm[1, 2], -pr.m2 * pr.L2H / A[2, 3], pr.I2z / A[3, 2]])
    return A * scale[:, None], T * scale, Bm * scale[:, None]


def printed(pr: Params, s: dict[str, float], u_rear: tuple[float, float] | None = None) -> dict[str, float]:
    """Every coefficient of the appendix, exactly as printed (row 4's "a32" read as a42).

    ``u_rear`` = (F21d, F22d) enters only ``T4_literal`` (t6 as printed includes them).
    """
    v1x, v1y, w1, al, da = s["v1x"], s["v1y"], s["w1"], s["alpha"], s["dalpha"]
    D1, D2, F1cx, F1cy, F2cx, F2cy = s["D1"], s["D2"], s["F1cx"], s["F1cy"], s["F2cx"], s["F2cy"]
    m1, m2, g, es, er = pr.m1, pr.m2, pr.g, pr.eps_s, pr.eps_r
    L1, L2, L1H, L2H, h1c, h2c, hH, B = pr.L1, pr.L2, pr.L1H, pr.L2H, pr.h1c, pr.h2c, pr.hH, pr.B
    c, sn = math.cos(al), math.sin(al)
    s1 = 3 * (4 * D1**2 - L1**2) * hH * es / L1**3
    s2 = L1H + D1 - hH * er
    s3 = D1 * hH * (3 * L1**2 - 4 * D1**2) * es / L1**3
    s4 = 3 * (4 * D2**2 - L2**2) * hH * es / L2**3
    s5 = D2 - L2H - hH * er
    s6 = D2 * es * (3 * L2**2 - 4 * D2**2) * hH / L2**3
    f1 = (w1 - da) ** 2 * L2H + ((v1y + w1 * L1H) * c - v1x * sn) * w1
    f2 = -(v1x * c + (v1y + w1 * L1H) * sn) * w1
    t1 = -m1 * g * er - F1cx - m1 * v1y * w1
    t2 = m1 * v1x * w1 - 2 * m1 * g * D1 * es / L1 + 3 * (4 * D1**2 - L1**2) * h1c * es / L1**3 * F1cx + F1cy
    t3 = (h1c * er - D1) * F1cy + D1 * h1c * es * (3 * L1**2 - 4 * D1**2) * F1cx / L1**3 + (L1 / 4 + D1**2 / L1) * m1 * g * es
    t4 = -m2 * g * er - F2cx - m2 * f1
    t5 = -2 * m2 * g * D2 * es / L2 + 3 * (4 * D2**2 - L2**2) * h2c * es / L2**3 * F2cx + F2cy - m2 * f2
    # t6 as printed also contains the rear thrusts (F21d - F22d) B/2 (inputs, carried again by b43,
    # b44): "T4" here is without them, "T4_literal" below with them
    t6 = h2c * F2cy * er - F2cy * D2 + D2 * h2c * es * (3 * L2**2 - 4 * D2**2) * F2cx / L2**3 + (L2 / 4 + D2**2 / L2) * m2 * g * es
    out = {
        "a11": m1 * (s1 * s2 + s3), "a12": m1 * s2, "a13": pr.I1z, "a14": 0.0,
        "a21": m1 * (c + s1 * sn) + m2 * c, "a22": (m1 + m2) * sn, "a23": m2 * L1H * sn, "a24": 0.0,
        "a31": -m1 * ((1 + s1 * s4) * sn + (s4 - s1) * c) - m2 * sn, "a32": m1 * (s4 * sn - c) + m2 * c,
        "a33": m2 * (L1H * c + L2H), "a34": -m2 * L2H,
        "a41": -m1 * ((s1 * s5 + s6) * c + (s1 * s6 - s5) * sn), "a42": -m1 * (s5 * c + s6 * sn),
        "a43": pr.I2z, "a44": -pr.I2z,
        "T1": (s1 * s2 + s3) * t1 + s2 * t2 + t3,
        "T2": (s1 * sn + c) * t1 + sn * t2 + t4,
        "T3": ((s1 - s4) * c - (1 + s1 * s4) * sn) * t1 + (c - s4 * sn) * t2 + t5,
        "T4": (-(s1 * s5 + s6) * c + (s5 - s1 * s6) * sn) * t1 - (s5 * c + s6 * sn) * t2 + t6,
        "b11": s1 * s2 + s3 + B / 2, "b12": s1 * s2 + s3 - B / 2, "b13": 0.0, "b14": 0.0, "b15": -1.0,
        "b21": s1 * sn + c, "b22": s1 * sn + c, "b23": 1.0, "b24": 1.0, "b25": 0.0,
        "b31": (s1 - s4) * c - (1 + s1 * s4) * sn, "b32": (s1 - s4) * c - (1 + s1 * s4) * sn,
        "b33": 0.0, "b34": 0.0, "b35": 0.0,
        "b41": -(s1 * s5 + s6) * c + (s5 - s1 * s6) * sn, "b42": -(s1 * s5 + s6) * c + (s5 - s1 * s6) * sn,
        "b43": B / 2, "b44": -B / 2, "b45": 1.0,
    }
    out["a32_corrected"] = m1 * (c - s4 * sn) + m2 * c
    thrust = (u_rear[0] - u_rear[1]) * B / 2 if u_rear is not None else 0.0
    out["T4_literal"] = out["T4"] + thrust
    return out


#: Likely reasons for the coefficients found to differ (from the audit's findings, derived by hand).
REASONS: dict[str, str] = {
    "a32": ("sign typo: (30) with F2 from (33) gives m1 (cos a - sigma4 sin a) + m2 cos a; the printed "
            "m1 (sigma4 sin a - cos a) + m2 cos a has the m1 bracket negated. The appendix itself carries the "
            "right factor in T3, whose t2 term is (cos a - sigma4 sin a) t2, and the corrected a32 agrees "
            "(row a32_corrected)"),
    "T4_literal": ("double count: the printed t6 also contains the rear thrust moment (F21d - F22d) B/2, "
                   "which (35) already carries as b43 = B/2, b44 = -B/2; taken literally the rear thrust "
                   "moment enters row 4 twice (T4 without it agrees)"),
}

#: Observations on the printed equations that the audit relies on (see docs/theory.md).
NOTES = (
    "Row 4 of (34) prints 'a41 a32 a43 a44'; the audit reads the second entry as a42, which then agrees.",
    "(24) says the roll term of F1jr takes the plus sign for the inside track j = 1, while (21) gives the inside "
    "track the minus sign; the appendix follows (21) (t3 carries + h1c eps_r F1cy, sigma2 carries - hH eps_r), "
    "and so does the audit.",
    "The soft-ground lateral forces F1js1, F1js2 are not printed; the audit takes them as in (19): the integral of "
    "eps_s times the pressure (21) ahead of and behind the ICR offset D1. The appendix's t2, sigma1 and sigma3 "
    "agree with that reading.",
    "The appendix treats the centrifugal components F_icx, F_icy and the offsets D_i as known quantities; the "
    "audit draws them at random, independent of the state.",
    "The unknowns' coefficient of ddalpha in (5) (the -ddalpha L2H of f2) is moved into a34 = -m2 L2H; the "
    "appendix's f2 omits it accordingly.",
)


def random_state(rng: np.random.Generator, pr: Params) -> dict[str, float]:
    """A random state and random given quantities (D_i inside the contact, centrifugal components)."""
    return {"v1x": rng.uniform(0.3, 3), "v1y": rng.uniform(-0.3, 0.3), "w1": rng.uniform(-1, 1),
            "alpha": rng.uniform(-0.8, 0.8), "dalpha": rng.uniform(-0.5, 0.5),
            "D1": rng.uniform(-0.4, 0.4) * pr.L1, "D2": rng.uniform(-0.4, 0.4) * pr.L2,
            "F1cx": rng.normal(0, 50), "F1cy": rng.normal(0, 100), "F2cx": rng.normal(0, 50),
            "F2cy": rng.normal(0, 100)}


def audit(vehicle: Vehicle, terrain: SoftGround | None = None, *, n: int = 200, seed: int = 0) -> pd.DataFrame:
    """Compare every printed coefficient with the assembled one at ``n`` random states.

    Returns
    -------
    pandas.DataFrame
        Columns ``coefficient``, ``verdict`` (``agrees`` / ``differs``), ``max_abs_diff``,
        ``max_rel_diff`` (relative to the largest assembled magnitude), ``reason``.
    """
    n = v.integer("n", n, ge=1, le=100_000)
    seed = v.integer("seed", seed, ge=0, le=2**63 - 1)
    pr = Params.of(vehicle, terrain or SoftGround(eps_steer=0.6, eps_long=0.06))
    rng = np.random.default_rng(seed)
    names = [f"a{i}{j}" for i in range(1, 5) for j in range(1, 5)] + ["a32_corrected"] + \
        [f"T{i}" for i in range(1, 5)] + ["T4_literal"] + [f"b{i}{j}" for i in range(1, 5) for j in range(1, 6)]
    diffs: dict[str, list[float]] = {k: [] for k in names}
    mags: dict[str, list[float]] = {k: [] for k in names}
    for _ in range(n):
        s = random_state(rng, pr)
        A, T, Bm = assembled(pr, s)
        rear = (rng.normal(0, 80), rng.normal(0, 80))
        pv = printed(pr, s, rear)
        ref: dict[str, float] = {}
        for i in range(4):
            for j in range(4):
                ref[f"a{i + 1}{j + 1}"] = A[i, j]
            ref[f"T{i + 1}"] = T[i]
            for j in range(5):
                ref[f"b{i + 1}{j + 1}"] = Bm[i, j]
        ref["a32_corrected"] = ref["a32"]
        ref["T4_literal"] = ref["T4"]  # the assembled row 4 has no rear-thrust term in T
        for k in names:
            diffs[k].append(abs(pv[k] - ref[k]))
            mags[k].append(abs(ref[k]))
    rows = []
    for k in names:
        dmax = max(diffs[k])
        scale = max(max(mags[k]), 1e-12)
        rel = dmax / scale
        verdict = "agrees" if rel < 1e-9 else "differs"
        rows.append({"coefficient": k, "verdict": verdict, "max_abs_diff": dmax, "max_rel_diff": rel,
                     "reason": REASONS.get(k, "") if verdict == "differs" else ""})
    return pd.DataFrame(rows)


def audit_markdown(table: pd.DataFrame) -> str:
    """The audit as Markdown: the table, then the readings it relies on."""
    n_ok = int((table.verdict == "agrees").sum())
    lines = [f"{n_ok} of {len(table)} entries agree.", "",
             "| coefficient | verdict | max abs diff | max rel diff | likely reason |", "|---|---|---|---|---|"]
    for _, r in table.iterrows():
        lines.append(f"| {r.coefficient} | {r.verdict} | {r.max_abs_diff:.3g} | {r.max_rel_diff:.3g} | {r.reason} |")
    lines += ["", "Readings:", ""] + [f"- {n}" for n in NOTES]
    return "\n".join(lines) + "\n"
