"""Runs that should be easy (issue 25): their steps, rejected steps and evaluations.

    python benchmarks/study_easy_runs.py            # the two runs and the band widths (about 2 minutes)
    python benchmarks/study_easy_runs.py --long     # also the 4000 s run to its early stop (about 1 minute more)

Prints, for docs/performance.md ("Runs that should be easy"): the belts locked at 1 m/s on dry sand
(0.2 s), the sine-steered bv206-class on firm ground (50 s) at four friction bands, and the state where
its steps are smallest (the road wheels' lateral sliding speeds against the band, the Jacobian's fastest
eigenvalues). Counts, not times, are the result; wall times are printed for orientation only.
"""

from __future__ import annotations

import argparse
import math
import time

import numpy as np

import atvsim
from atvsim import Model, Sine
from atvsim.core import integrate as ci
from atvsim.core import outputs as co
from atvsim.core import state as S
from atvsim.core import steppers as cs
from atvsim.model.drivers import PrescribedSteer, SpeedHold, TrackSpeedDrive
from atvsim.model.terrain import FirmGround, SoilGround
from atvsim.sim import compiled as cp


def counts(model: Model, t_end: float, dt: float, max_steps: int = 10_000_000) -> dict[str, float]:
    """One compiled ros4 run at rtol 1e-6, atol 1e-8: its info and end state."""
    t_out = np.arange(0.0, t_end + 1e-12, dt)
    t0 = time.perf_counter()
    raw = cp.run(model.params, model.controls, model.initial_state(), t_end, t_out, np.asarray(model.breakpoints),
                 "ros4", 1e-6, 1e-8, 0.0, math.inf, max_steps, summaries=False)
    info = raw["info"]
    return {"wall": time.perf_counter() - t0, "t": info[ci.INFO_T], "h": info[ci.INFO_H],
            "steps": info[ci.INFO_NSTEPS], "rejected": info[ci.INFO_NREJECT], "nfev": info[ci.INFO_NFEV],
            "fail": info[ci.INFO_FAIL], "x": raw["x_final"], "y": raw["y"]}


def show(tag: str, r: dict[str, float]) -> None:
    print(f"{tag:52s} t = {r['t']:8.4g} s  steps {int(r['steps']):>9,}  rejected {int(r['rejected']):>7,}  "
          f"evaluations {int(r['nfev']):>10,}  last step {r['h']:.3g} s  ({r['wall']:.2f} s wall)")


def sine(eps: float = 2e-5) -> Model:
    return Model(atvsim.preset("bv206-class"), FirmGround(regularisation_speed=eps), SpeedHold(speed=1.0),
                 PrescribedSteer(alpha=Sine(amplitude=0.3, period=10.0)))


def slips(model: Model, t: float, x: np.ndarray) -> list[str]:
    """The road wheels' lateral sliding speeds over the band's half-width, per unit."""
    table = model.output_table(np.array([t]), x.reshape(1, -1))
    st, out = table["states"][0], table["outputs"][0]
    names = list(co.OUTPUT_NAMES)
    eps = model.terrain.regularisation_speed
    rows = []
    for tag, unit, vy, w in (("front", model.vehicle.front, st[S.V1Y], st[S.W1]),
                             ("rear", model.vehicle.rear, out[names.index("v2y")], out[names.index("w2")])):
        n, L = unit.road_wheels, unit.contact_length
        rows.append(f"{tag}: " + " ".join(f"{(vy + w * (0.5 * L - k * L / (n - 1))) / eps:+.4g}" for k in range(n)))
    return rows


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--long", action="store_true", help="also the 4000 s run to its early stop")
    args = ap.parse_args()
    print("belts locked at 1 m/s on dry sand, paper-fig5, 0.2 s, from rest")
    for alpha in (0.0, 0.3):
        m = Model(atvsim.preset("paper-fig5"), SoilGround(soil="dry-sand"), TrackSpeedDrive.equal(1.0),
                  PrescribedSteer(alpha=alpha))
        counts(m, 0.01, 0.01)  # loads the compiled code
        show(f"  alpha = {alpha}", counts(m, 0.2, 0.01))
    print("bv206-class, speed hold 1 m/s, firm ground, alpha = 0.3 sin(2 pi t / 10 s), 50 s")
    ends = {}
    for eps in (2e-5, 1e-4, 2e-4, 1e-3):
        r = counts(sine(eps), 50.0, 0.5)
        ends[eps] = r["y"][-1, :2]
        show(f"  regularisation_speed = {eps:g} m/s", r)
    for eps in (1e-4, 2e-4, 1e-3):
        d = ends[eps] - ends[2e-5]
        print(f"  end point at {eps:g} m/s against 2e-05 m/s: dx1 = {d[0] * 1e3:+.2f} mm, dy1 = {d[1] * 1e3:+.2f} mm")
    m = sine()
    r = counts(m, 4000.0, 0.5, max_steps=100_000)
    print(f"the state after 100,000 steps (t = {r['t']:.6g} s, step {r['h']:.3g} s); lateral sliding speed / eps "
          "at the road wheels, front to rear:")
    for row in slips(m, r["t"], r["x"]):
        print("  " + row)
    f0 = m.rhs(r["t"], r["x"])
    J = cs.jacobian_at(m.params, m.controls, float(r["t"]), math.inf, r["x"].copy(), f0)
    ev = np.sort(np.linalg.eigvals(J).real)[:3]
    print("  fastest eigenvalues of the Jacobian there, 1/s: " + ", ".join(f"{e:.4g}" for e in ev))
    if args.long:
        r = counts(m, 4000.0, 0.5)
        show("4000 s, default max_steps", r)
        print(f"  failure code {int(r['fail'])} (FAIL_STEP_BUDGET = {ci.FAIL_STEP_BUDGET})")


if __name__ == "__main__":
    main()
