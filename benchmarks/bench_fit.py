"""A 5-parameter fit to a 50 s, 1001-row log (target: within 10 s), and the error of the fit's defaults.

The log: the seed paper's Fig. 7 manoeuvre (alpha ramps from pi/12 to pi/4 in 10 s, then holds; PI
speed hold at 1 m/s; paper-fig5 vehicle on firm ground), 1001 rows, with Gaussian noise of known
standard deviation on x1, y1, theta1, v1x, w1 and F1L, started at 1 m/s heading 0.1 rad. The fit
starts 10 % away from the truth for mu, f_r, h1c and the initial speed and heading.

``--defaults`` also refits the same log with the forward-difference step and the run tolerances
halved and prints how far the estimates move (relative, and in standard errors) and the standard
errors (relative).

Run:  python benchmarks/bench_fit.py [--repeat N] [--defaults]
"""

from __future__ import annotations

import argparse
import math
import time

import numpy as np

import atvsim
from atvsim import FirmGround, Model, PrescribedSteer, Ramp, SolverOptions, SpeedHold
from atvsim.analysis.fit import DEFAULT_REL_STEP, FIT_OPTIONS, parameter_value

VEH = atvsim.preset("paper-fig5")
TRUTH = Model(VEH, FirmGround(mu=0.6, f_r=0.06), SpeedHold(speed=1.0),
              PrescribedSteer(alpha=Ramp(start=math.pi / 12, stop=math.pi / 4, duration=10.0)))
PARAMS = ["terrain.mu", "terrain.f_r", "vehicle.h1c", "x0.v1x", "x0.theta1"]
SIGMA = {"x1_m": 0.02, "y1_m": 0.02, "theta1_rad": 0.005, "v1x_m_s": 0.01, "w1_rad_s": 0.005, "F1L_N": 1.0}
X0 = {"v1x": 1.0, "theta1": 0.1}


def log() -> object:
    res = atvsim.simulate(TRUTH, 50.0, x0=X0, dt=0.05, **FIT_OPTIONS)
    df = res.to_pandas()
    rng = np.random.default_rng(24)
    for c, s in SIGMA.items():
        df[c] += rng.normal(0.0, s, len(df))
    return df[["t_s", *SIGMA]]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--defaults", action="store_true", help="also halve the step and the tolerances")
    args = ap.parse_args()
    data = log()
    truth = np.array([parameter_value(TRUTH, p, X0) for p in PARAMS])
    start = {p: v * 1.1 for p, v in zip(PARAMS, truth)}  # start values 10 % off (x0.* too)
    print(f"log: {len(data)} rows x {len(SIGMA)} columns; {len(PARAMS)} parameters")
    times, res = [], None
    for _ in range(args.repeat):
        t0 = time.perf_counter()
        res = atvsim.fit(TRUTH, data, start, x0=X0, sigma=SIGMA)
        times.append(time.perf_counter() - t0)
    assert res is not None
    print(f"fit: median {np.median(times):.2f} s (of {', '.join(f'{t:.2f}' for t in times)} s), {res.nfev} runs, "
          f"{res.message}")
    print(res.to_pandas().assign(truth=truth).to_string(index=False))
    print(res.statement)
    if args.defaults:
        half = atvsim.fit(TRUTH, data, start, x0=X0, sigma=SIGMA, rel_step=DEFAULT_REL_STEP / 2,
                          options=SolverOptions(rtol=FIT_OPTIONS["rtol"] / 2, atol=FIT_OPTIONS["atol"] / 2))
        with np.errstate(invalid="ignore", divide="ignore"):
            dr = np.abs(half.estimate / res.estimate - 1.0)
            de = np.abs(half.estimate - res.estimate) / res.std_error
            ds = np.abs(half.std_error / res.std_error - 1.0)
        print("halving rel_step and the tolerances moves the estimates by " + ", ".join(f"{x:.1e}" for x in dr)
              + " (relative), " + ", ".join(f"{x:.1e}" for x in de) + " standard errors; the standard errors by "
              + ", ".join(f"{x:.1e}" for x in ds) + " (relative)")


if __name__ == "__main__":
    main()
