"""Speed of one trajectory and of batches, against a plain reference measured in the same run.

Scenario (the issue's): Fig. 7-type ramp of alpha from pi/12 to pi/4 in 10 s, then hold, 50 s,
PI speed hold at 1 m/s, firm ground, 5 road wheels per side, consistent formulation.

Paths timed (medians of repeated runs; the machine is noisy, so compare ratios):

- reference: scipy solve_ivp (RK45) with the plain Python/numpy right-hand side: the same
  code run uncompiled (a child interpreter with ``ATVSIM_DISABLE_JIT=1``);
- solve_ivp (LSODA, the default of ``atvsim.simulate``) with the compiled right-hand side;
- compiled single trajectory: the whole loop in compiled code (``atvsim.compiled.run``), methods
  ros23 and dopri5, and ``atvsim.simulate(method=...)`` end to end (with its output table);
- batch: ``atvsim.batch.simulate_batch`` on all cores, runs per second;
- cold start: a fresh interpreter importing atvsim and running one compiled trajectory, with an
  empty numba cache (compile) and with the cache filled.

Every path's accuracy is printed too: the largest position error over the run against a
tight reference (dopri5, rtol 1e-12), so speed is compared at known accuracy.

Run:  python benchmarks/bench_simulate.py [--quick]
"""

from __future__ import annotations

import argparse
import math
import os
import statistics
import subprocess
import sys
import tempfile
import time

import numpy as np
from scipy.integrate import solve_ivp

from atvsim import FirmGround, LiftOff, Model, PrescribedSteer, Ramp, SpeedHold, preset, simulate, simulate_batch
from atvsim.core import state as S
from atvsim.sim import compiled as cp

VEH = preset("paper-fig5")
#: The friction band of these measurements: 0.02 m/s (the former default), so that the explicit reference
#: (RK45 in plain Python) stays affordable and the numbers in docs/performance.md compare across versions.
#: At the converged default (2e-5 m/s) the explicit methods are far slower: docs/theory.md, "Cost".
TER = FirmGround(regularisation_speed=0.02)
DRIVE = SpeedHold(speed=1.0)
STEER = PrescribedSteer(alpha=Ramp(start=math.pi / 12, stop=math.pi / 4, duration=10.0))
T_END = 50.0
T_OUT = np.linspace(0.0, T_END, 1001)
RTOL, ATOL = 1e-6, 1e-8


def median_time(fn, repeat):
    ts = []
    out = None
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = fn()
        ts.append(time.perf_counter() - t0)
    return statistics.median(ts), out


def reference_rhs(model, compiled):
    """The model's right-hand side (plain Python under ATVSIM_DISABLE_JIT=1, compiled otherwise)."""
    return model.rhs


def solve_ivp_run(method, compiled):
    model = Model(VEH, TER, DRIVE, STEER, events=(LiftOff(),))
    x0 = model.initial_state()
    f = reference_rhs(model, compiled)
    ys = []
    for ta, tb in ((0.0, 10.0), (10.0, T_END)):  # stop at the ramp's kink, as atvsim.simulate does
        te = T_OUT[(T_OUT >= ta) & (T_OUT <= tb)]
        sol = solve_ivp(f, (ta, tb), x0, method=method, t_eval=te, rtol=RTOL, atol=ATOL)
        x0 = sol.y[:, -1]
        ys.append(sol.y[:, :-1] if tb < T_END else sol.y)
    return np.hstack(ys).T, sol.nfev


def compiled_run(method, rtol=RTOL, atol=ATOL):
    model = Model(VEH, TER, DRIVE, STEER, events=(LiftOff(),))
    x0 = model.initial_state()
    br = np.asarray(model.breakpoints)
    return lambda: cp.run(model.params, model.controls, x0, T_END, T_OUT, br, method, rtol, atol, 0.0, 1e300, 10**7)


def plain_reference(repeat):
    """Median time, RHS evaluations and states of the uncompiled reference, run in a child interpreter."""
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "y.npy")
        env = dict(os.environ, ATVSIM_DISABLE_JIT="1")
        r = subprocess.run([sys.executable, __file__, "--plain-reference", out, "--repeat", str(repeat)],
                           capture_output=True, text=True, env=env, check=True)
        t, nfev = r.stdout.split()
        return float(t), int(nfev), np.load(out)


def pos_error(y, exact):
    return float(np.max(np.hypot(y[:, S.X1] - exact[:, S.X1], y[:, S.Y1] - exact[:, S.Y1])))


def cold_start(cache_dir):
    code = ("import time; t=time.perf_counter(); import math, atvsim; from atvsim import PrescribedSteer, "
            "SpeedHold, FirmGround, Model; "
            "atvsim.simulate(Model(atvsim.preset('paper-fig5'), FirmGround(regularisation_speed=0.02), "
            "SpeedHold(speed=1.0), "
            "PrescribedSteer(alpha=atvsim.Ramp(start=math.pi/12, stop=math.pi/4, duration=10.0))), 50.0, "
            "method='ros4'); print(time.perf_counter()-t)")
    env = dict(os.environ)
    if cache_dir:
        env["NUMBA_CACHE_DIR"] = cache_dir
    t0 = time.perf_counter()
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env, check=True)
    return time.perf_counter() - t0, float(r.stdout.strip().splitlines()[-1])


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="fewer repetitions and runs")
    ap.add_argument("--plain-reference", metavar="NPY", help=argparse.SUPPRESS)
    ap.add_argument("--repeat", type=int, default=1, help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.plain_reference:  # child: the uncompiled reference (ATVSIM_DISABLE_JIT=1)
        t, (y, nfev) = median_time(lambda: solve_ivp_run("RK45", compiled=True), args.repeat)
        np.save(args.plain_reference, y)
        print(t, nfev)
        return
    rep_ref, rep_c, n_batch = (1, 5, 500) if args.quick else (3, 21, 4000)
    print(f"# atvsim benchmark: Fig. 7 ramp, 50 s, firm ground, 5 road wheels, rtol {RTOL:g}, atol {ATOL:g}")
    print(f"# machine: {os.cpu_count()} cores; numba threads {__import__('numba').config.NUMBA_NUM_THREADS}")
    exact = compiled_run("dopri5", 1e-12, 1e-14)()["y"]
    compiled_run("ros23")()  # compile / load
    compiled_run("ros4")()
    MODEL = Model(VEH, TER, DRIVE, STEER)
    simulate_batch(MODEL, 1.0, vary={"steer.alpha.stop": [0.7, 0.8]})

    rows = []
    t_ref, nfev_ref, y_ref = plain_reference(rep_ref)
    rows.append(("reference: solve_ivp RK45 + plain Python/numpy RHS", t_ref, nfev_ref, pos_error(y_ref, exact)))
    t, (y, nfev) = median_time(lambda: solve_ivp_run("RK45", compiled=True), rep_ref)
    rows.append(("solve_ivp RK45 + compiled RHS", t, nfev, pos_error(y, exact)))
    t, (y, nfev) = median_time(lambda: solve_ivp_run("LSODA", compiled=True), rep_ref)
    rows.append(("solve_ivp LSODA + compiled RHS", t, nfev, pos_error(y, exact)))
    for method, rtol in (("ros4", 1e-4), ("ros4", 1e-5), ("ros4", RTOL), ("ros23", 1e-4), ("ros23", RTOL),
                         ("dopri5", RTOL)):
        t, r = median_time(compiled_run(method, rtol, rtol * 1e-2), rep_c)
        rows.append((f"compiled loop, {method} rtol {rtol:g}", t, int(r["info"][5]), pos_error(r["y"], exact)))
    t, res = median_time(lambda: simulate(MODEL, T_END, dt=T_END / 1000, method="ros4", rtol=1e-5, atol=1e-7), 3)
    y_res = np.zeros((res.time.size, S.N_STATE))
    y_res[:, S.X1], y_res[:, S.Y1] = res["x1_m"], res["y1_m"]
    rows.append(("atvsim.simulate(method='ros4', rtol 1e-5), output table", t, res.nfev, pos_error(y_res, exact)))
    print(f"{'path':58s} {'median':>11s} {'speed-up':>9s} {'RHS evals':>10s} {'max pos. error':>15s}")
    for name, t, nfev, err in rows:
        print(f"{name:58s} {t * 1e3:9.2f} ms {t_ref / t:8.0f}x {nfev:10d} {err:13.2e} m")

    rng = np.random.default_rng(0)
    vary = {"steer.alpha.stop": rng.uniform(0.5, math.pi / 4, n_batch), "terrain.mu": rng.uniform(0.4, 0.8, n_batch)}
    for method, rtol in (("ros4", 1e-4), ("ros4", 1e-5), ("ros4", RTOL), ("ros23", 1e-4), ("dopri5", RTOL)):
        t, b = median_time(lambda: simulate_batch(MODEL, T_END, vary=vary, method=method, rtol=rtol,
                                                  atol=rtol * 1e-2), 3)
        ok = int((b.summary.status == "completed").sum())
        print(f"batch {method} rtol {rtol:g}: {n_batch} runs in {t:.2f} s (median of 3) = {n_batch / t:.0f} "
              f"trajectories/s ({ok} completed); {t_ref * n_batch / t:.0f}x the reference's rate")
    with tempfile.TemporaryDirectory() as tmp:
        cold_wall, cold_in = cold_start(tmp)
        warm_wall, warm_in = cold_start(tmp)
    print(f"cold start (fresh interpreter, empty numba cache): {cold_wall:.1f} s wall, {cold_in:.1f} s import+compile+run")
    print(f"warm start (numba cache filled):                   {warm_wall:.1f} s wall, {warm_in:.1f} s import+run")


if __name__ == "__main__":
    main()
