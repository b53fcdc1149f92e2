"""First use of every feature, each in a fresh interpreter: wall time and any compilation.

Each case runs as a new process of the installed atvsim (``pip install .`` compiles the core
into the package, `atvsim.core.precompile`), so it starts as a user's first command does. For
each it prints the wall time, the number of core entry points that compiled and the longest of
those compilations (from atvsim's progress lines on stderr: "atvsim: compiled NAME in S s").
The target (issue "the compiled core"): every case finishes within 5 s plus its own run time,
with no compile stretch longer than 2 s.

With ``--cold`` every case instead gets an empty cache folder (``ATVSIM_CACHE_DIR``), which
measures what each would wait without the shipped cache (the state before it).

Run:  python benchmarks/bench_first_use.py [--cold] [--only NAME,...]
"""

from __future__ import annotations

import argparse
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

EXAMPLES = Path(__file__).resolve().parent.parent / "examples"

SIMULATE = """
import atvsim
from atvsim import Model, FirmGround, SpeedHold, PrescribedSteer, Ramp
m = Model(atvsim.preset("paper-fig5"), FirmGround(), SpeedHold(speed=1.0),
          PrescribedSteer(alpha=Ramp(start=0.2618, stop=0.7854, duration=10.0)))
r = atvsim.simulate(m, 50.0)
print(r.outputs.shape)
"""

BATCH = """
import atvsim
from atvsim import Model, FirmGround, SpeedHold, PrescribedSteer, Ramp
m = Model(atvsim.preset("paper-fig5"), FirmGround(), SpeedHold(speed=1.0),
          PrescribedSteer(alpha=Ramp(start=0.2618, stop=0.7854, duration=10.0)))
b = atvsim.simulate_batch(m, 20.0, vary={"vehicle.L2H": [0.5, 0.6, 0.7]})
print(b.summary.shape)
"""

FMPY_RUN = """
import sys
from fmpy import simulate_fmu
r = simulate_fmu(sys.argv[1], stop_time=5.0, output_interval=0.1)
print(len(r))
"""


def cases(work: Path) -> list[tuple[str, list[list[str]]]]:
    """(name, commands run one after the other) of each feature."""
    py = sys.executable
    atv = [str(Path(py).parent / "atvsim")]  # the console script of this environment
    fmu = str(work / "fig7.fmu")
    return [
        ("simulate()", [[py, "-c", SIMULATE]]),
        ("atvsim drawbar", [[*atv, "drawbar", "--soil", "dry-sand", "--slip", "0.01:0.9:30"]]),
        ("atvsim steady", [[*atv, "steady", "--alpha", "0.1:0.8:8", "--speed", "1"]]),
        ("atvsim stability", [[*atv, "stability", "--speed", "0.5:3:6", "--plot", str(work / "stability.png")]]),
        ("atvsim maneuver steady-circle", [[*atv, "maneuver", "steady-circle", "--out", str(work / "circle")]]),
        ("atvsim fmu export + FMPy run", [[*atv, "fmu", "export", str(EXAMPLES / "fig7-ramp-firm.toml"),
                                           "--out", fmu], [py, "-c", FMPY_RUN, fmu]]),
        ("simulate_batch", [[py, "-c", BATCH]]),
        ("atvsim sweep (12 runs)", [[*atv, "sweep", str(EXAMPLES / "sweep-grid.toml"), "--out",
                                     str(work / "sweep")]]),
    ]


DONE = re.compile(r"atvsim: compiled (\S+) in ([0-9.]+) s")


def run_case(commands: list[list[str]], env: dict[str, str], cwd: Path) -> tuple[float, list[tuple[str, float]], str]:
    """Wall time of the commands, the compilations they reported, and the first failure's stderr."""
    start = time.perf_counter()
    compiled: list[tuple[str, float]] = []
    for cmd in commands:
        r = subprocess.run(cmd, capture_output=True, text=True, env=env, cwd=cwd, timeout=3600)
        compiled += [(m.group(1), float(m.group(2))) for m in DONE.finditer(r.stderr)]
        if r.returncode != 0:
            return time.perf_counter() - start, compiled, r.stderr.strip().splitlines()[-1] if r.stderr else "failed"
    return time.perf_counter() - start, compiled, ""


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--cold", action="store_true", help="an empty cache folder for every case")
    parser.add_argument("--only", default="", help="comma-separated case names (prefixes)")
    args = parser.parse_args()
    import atvsim
    from atvsim.core import _cache

    print(f"atvsim {atvsim.__version__} from {Path(atvsim.__file__).parent}; cache {_cache.cache_folder()}; "
          f"load average {os.getloadavg()[0]:.2f}")
    print(f"{'case':32s} {'wall':>8s} {'compiled':>9s} {'longest':>8s}")
    with tempfile.TemporaryDirectory() as tmp:
        work = Path(tmp)
        for name, commands in cases(work):
            if args.only and not any(name.startswith(o) for o in args.only.split(",")):
                continue
            env = dict(os.environ, MPLBACKEND="Agg")
            env.pop("ATVSIM_DISABLE_JIT", None)
            if args.cold:
                cache = work / f"cache-{len(os.listdir(work))}"
                cache.mkdir()
                env["ATVSIM_CACHE_DIR"] = str(cache)
            wall, compiled, failure = run_case(commands, env, work)
            longest = max((s for _, s in compiled), default=0.0)
            print(f"{name:32s} {wall:7.1f}s {len(compiled):9d} {longest:7.1f}s"
                  + (f"  FAILED: {failure}" if failure else ""), flush=True)
            for entry in ("stability", "circle", "sweep"):
                shutil.rmtree(work / entry, ignore_errors=True)


if __name__ == "__main__":
    main()
