"""atvsim against a speed-minded user's own implementation: numba + numbalsoda LSODA, same process.

The peer is `peer_numbalsoda.py` (the benchmark's model restated independently with numba and
integrated by numbalsoda's LSODA). The scenario is `bench_simulate.py`'s: the Fig. 7 ramp, PI
speed hold, firm ground with the default friction band (2e-5 m/s unless ``--eps``), the
paper-fig5 vehicle, 50 s, 1001 output rows.

Printed:
- the check of the peer: its run at rtol 1e-10 against atvsim's ros4 at rtol 1e-11 (largest
  front-CG position difference over the run);
- atvsim's default ``simulate()`` (end to end: options, integration, output table, result), its
  median time and its largest and final position errors against that ros4 reference;
- the peer at tolerances from 1e-4 to 1e-10 (atol = rtol / 100): median time, evaluations,
  errors; "matched" is the loosest tolerance whose largest and final errors are both no worse
  than atvsim's default (the ratio uses it);
- batches: ``--runs`` runs varying the final articulation angle, summaries only, atvsim's
  ``simulate_batch`` against the peer's ``prange`` batch at the matched tolerance, both on all
  threads, runs per second.

Times are medians of ``--repeat`` runs after a warm-up (the peer compiles at first call; that is
not timed). The machine is shared: read the ratios, measured in the same run.

Run:  python benchmarks/bench_peer.py [--eps EPS] [--runs N] [--repeat K]
(needs numbalsoda: ``pip install numbalsoda``, with gfortran installed).
"""

from __future__ import annotations

import argparse
import math
import os
import sys

import numpy as np

from atvsim import FirmGround, Model, PrescribedSteer, Ramp, SpeedHold, preset, simulate, simulate_batch

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import peer_numbalsoda as pn  # noqa: E402
from timing import median_time  # noqa: E402
from atvsim.sim.options import DEFAULT_METHOD  # noqa: E402

T_END = 50.0
T_OUT = np.linspace(0.0, T_END, 1001)


def model(eps: float, a1: float = math.pi / 4) -> Model:
    return Model(preset("paper-fig5"), FirmGround(regularisation_speed=eps), SpeedHold(speed=1.0),
                 PrescribedSteer(alpha=Ramp(start=math.pi / 12, stop=a1, duration=10.0)))


def errors(xy: np.ndarray, ref: np.ndarray) -> tuple[float, float]:
    """(largest, final) front-CG position error, m."""
    d = np.hypot(xy[:, 0] - ref[:, 0], xy[:, 1] - ref[:, 1])
    return float(d.max()), float(d[-1])


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--eps", type=float, default=2e-5, help="friction band, m/s (default 2e-5)")
    ap.add_argument("--runs", type=int, default=400, help="runs of the batch (default 400)")
    ap.add_argument("--repeat", type=int, default=15, help="timed repeats (default 15)")
    args = ap.parse_args()
    eps = args.eps
    print(f"load average {os.getloadavg()[0]:.2f}; friction band {eps:g} m/s; {os.cpu_count()} CPUs")
    m = model(eps)
    ref = simulate(m, T_END, rtol=1e-11, atol=1e-13).to_pandas()[["x1_m", "y1_m"]].to_numpy()
    d = pn.parameters(eps)
    Y, ok = pn.simulate(d, T_OUT, 1e-10, 1e-12)
    print(f"peer check: numbalsoda rtol 1e-10 against atvsim ros4 rtol 1e-11: largest position difference "
          f"{errors(Y, ref)[0]:.2e} m (success {ok})")

    t_atv, res = median_time(lambda: simulate(m, T_END), args.repeat)
    e_atv = errors(res.to_pandas()[["x1_m", "y1_m"]].to_numpy(), ref)
    print(f"\n{'path':44s} {'median':>10s} {'evals':>8s} {'max pos. err':>13s} {'final err':>10s}")
    print(f"{'atvsim.simulate() default (' + DEFAULT_METHOD + ')':44s} {t_atv * 1e3:8.2f} ms {res.nfev:8d} "
          f"{e_atv[0]:11.2e} m {e_atv[1]:8.2e} m")
    matched = None
    for rtol in (1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10):
        def run(rtol=rtol):
            d[pn.D_NFEV] = 0.0
            return pn.simulate(d, T_OUT, rtol, rtol / 100)
        t_p, (Yp, okp) = median_time(run, max(3, args.repeat // 3))
        e_p = errors(Yp, ref)
        good = okp and e_p[0] <= e_atv[0] and e_p[1] <= e_atv[1]
        if good and matched is None:
            matched = (rtol, t_p)
        print(f"{f'peer numba + numbalsoda LSODA rtol {rtol:g}':44s} {t_p * 1e3:8.2f} ms {int(d[pn.D_NFEV]):8d} "
              f"{e_p[0]:11.2e} m {e_p[1]:8.2e} m" + ("  <- matched" if good and matched[0] == rtol else ""))
    if matched is None:
        print("the peer did not reach atvsim's accuracy at any tolerance tried")
        return
    print(f"atvsim / peer at matched accuracy: {t_atv / matched[1]:.2f} (target <= 0.33)")

    # batches
    a1 = np.linspace(0.5, math.pi / 4, args.runs)
    D = np.vstack([pn.parameters(eps, a) for a in a1])
    t_pb, (XF, OKb) = median_time(lambda: pn.simulate_batch(D, T_OUT, matched[0], matched[0] / 100), 3)
    t_ab, b = median_time(lambda: simulate_batch(m, T_END, vary={"steer.alpha.stop": a1}), 3)
    n_ok = int((b.summary.status == "completed").sum())
    print(f"\nbatch of {args.runs} runs, all threads: atvsim {args.runs / t_ab:.0f} runs/s ({n_ok} completed), "
          f"peer prange at rtol {matched[0]:g}: {args.runs / t_pb:.0f} runs/s ({int(OKb.sum())} succeeded); "
          f"atvsim / peer time {t_ab / t_pb:.2f} (target <= 0.5)")


if __name__ == "__main__":
    main()
