"""Mutation trial (on demand, not in CI): does the test suite notice plausible one-line bugs?

Each mutation is data: (id, area, file relative to src/atvsim, exact original snippet,
replacement, the tests that should catch it). The repository is copied once to a temporary
folder; for each mutation the snippet is replaced there (it must occur exactly once: a stale list
fails loudly instead of scoring), the mapped tests run with ``pytest -x`` and a per-test timeout,
and the file is restored. Outcomes:

- ``killed``: a test failed;
- ``timeout``: a test ran past the per-test timeout (pytest-timeout turned a hang into a failure);
- ``error``: pytest could not run the tests (collection or import error: also a detection);
- ``survived``: every mapped test passed.

Score = (killed + timeout + error) / (total - equivalent). An *equivalent* mutation changes the
text but not the behaviour (no test can kill it); it stays in the list with ``equivalent="the
reason"``, is not run, and is reported apart.

Two stages per mutation. The first runs the few tests that should catch it (test functions or
single parametrised cases: ``file::test`` or ``file::test[id]``); only a survivor of the first
stage runs the second, broader stage (whole test files), and it counts as survived only if that
passes too.

Cost on a shared 2-core machine. Every core function is also plain Python
(``ATVSIM_DISABLE_JIT=1`` runs the same source uncompiled), and a mutated core needs a fresh
numba compile of every entry point a test touches (about 35 s of CPU for four integrators, more
than the pointed tests of a first stage cost uncompiled). So the first stage runs with
``ATVSIM_DISABLE_JIT=1`` (unless the mutation asks for numba, ``jit=True``; the tests that need
numba itself or take minutes uncompiled are deselected then, `NOJIT_DESELECT`), and the second,
broad stage runs compiled: one numba compile per mutation of the core, none for the outer layers.
The compiled stages share one cache folder for the whole trial, so outer-layer mutations reuse
the unmutated core's compiled code (restored files keep their time stamps) and the copy of the
old package that ``tests/sim/test_before_the_rewrite.py`` runs compiles once.

Before a stage runs on a mutation, its tests must have passed once unmutated in the same mode
(a failing baseline is an error of the trial, not a kill); the baselines run once per test.

Every result is appended to a log file as it comes (``--log``, JSON lines); ``--resume`` skips
the mutations already in the log with the same snippet, so a cut-off run loses nothing;
``--retry`` (with ``--resume``) runs again those whose last record is ``survived`` or ``timeout``
(after a test was added for them).

Usage::

    python benchmarks/mutation.py --list                     # check every snippet, print the list
    python benchmarks/mutation.py --log /tmp/mut.jsonl        # every mutation
    python benchmarks/mutation.py --log /tmp/mut.jsonl --resume
    python benchmarks/mutation.py --log /tmp/mut.jsonl --resume --retry   # survivors again
    python benchmarks/mutation.py G1 D5 --verbose             # some of them, with pytest's output on survival
    python benchmarks/mutation.py --area events
    python benchmarks/mutation.py --report /tmp/mut.jsonl     # the score of a log

A full run takes one to two hours on two shared cores (run it under ``nice -n 10``; 1 h 50 min on 2026-12-22
with the uncompiled baselines of the simulation tests taking 3-13 min each on the loaded machine); each mutation
costs 2-10 s uncompiled, 30-60 s when its first stage needs numba, 1-2 min more for a survivor's
second stage.

Score (2026-12-22, ``--report`` of the logs joined, four processes over disjoint parts of the list with
``--timeout 900`` on a loaded machine): 201 mutations, one of them equivalent (A11, not run); of the
other 200, 199 are killed and none times out; the survivor, P15 (the paper formulation's load terms
switched by its centrifugal flag instead of its centrifugal-loads flag), needs a run with only one of
the two departures on: 99.5 % (2026-12-14: 175 of 176, 99.4 %).
"""

from __future__ import annotations

import argparse
import hashlib
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass, field
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PKG = "src/atvsim"

#: per-test timeout (s) in the mutated runs: the project's (pyproject.toml), enough for the slowest
#: pointed test run uncompiled on a loaded machine
TEST_TIMEOUT = 300
#: wall-clock limit of one mutated stage (s)
RUN_TIMEOUT = 1200
#: tests that need numba itself (or take minutes uncompiled): left out of the uncompiled stages
NOJIT_DESELECT = (
    "tests/core/test_compiled.py::test_compiled_entry_points_load_from_the_disk_cache",
    "tests/core/test_compiled.py::test_workspace_rhs_equals_allocating_rhs",
    "tests/sim/test_before_the_rewrite.py::test_every_example_scenario_equals_the_code_before_the_rewrite",
    "tests/core/test_belt_bulldozing.py::test_power_balance_with_bulldozing_in_a_turn",
)


@dataclass(frozen=True)
class Mutation:
    id: str
    area: str
    file: str  # relative to src/atvsim
    old: str
    new: str
    tests: tuple[str, ...]  # first stage: the tests that should catch it
    fallback: tuple[str, ...] = ()  # second stage, only on survival of the first
    jit: bool = False  # first stage with numba (else ATVSIM_DISABLE_JIT=1); the second stage always uses numba
    why: str = field(default="", compare=False)
    equivalent: str = field(default="", compare=False)  # why no test can kill it (then it is not run)

    def describe(self) -> str:
        o = " ".join(self.old.split())
        n = " ".join(self.new.split())
        return f"{self.file}: {o[:70]!r} -> {n[:70]!r}"

    def key(self) -> str:
        """Identity of the mutation in a log (a changed snippet is a new mutation)."""
        return hashlib.sha256(f"{self.file}\0{self.old}\0{self.new}".encode()).hexdigest()[:16]


def _t(path: str, *names: str) -> tuple[str, ...]:
    """Test node ids ``tests/<path>::<name>`` (a name may carry a parametrisation ``[id]``)."""
    return tuple(f"tests/{path}::{n}" for n in names) if names else (f"tests/{path}",)


# Second-stage test files per kind of mutation (whole files, the fastest first).
F_GROUND = ("tests/core/test_load_transfer.py", "tests/core/test_core_ground.py", "tests/analysis/test_steady.py", "tests/core/test_dynamics.py")
F_DYN = ("tests/core/test_load_transfer.py", "tests/core/test_dynamics.py", "tests/paper/test_formulations.py", "tests/analysis/test_steady.py")
F_KIN = ("tests/core/test_core_kinematics.py", "tests/analysis/test_path.py", "tests/paper/test_paper_figures.py", "tests/core/test_dynamics.py")
F_DRIVERS = ("tests/model/test_drivers.py", "tests/core/test_compiled.py", "tests/model/test_profiles.py", "tests/core/test_dynamics.py",
             "tests/sim/test_before_the_rewrite.py")
F_EVENTS = ("tests/sim/test_events.py", "tests/model/test_drivers.py", "tests/core/test_compiled.py", "tests/sim/test_batch.py")
F_INTEG = ("tests/core/test_compiled.py", "tests/sim/test_events.py", "tests/model/test_drivers.py", "tests/sim/test_batch.py",
           "tests/sim/test_before_the_rewrite.py")
F_PAPER = ("tests/core/test_load_transfer.py", "tests/paper/test_formulations.py", "tests/paper/test_appendix.py",
           "tests/analysis/test_steady.py")
F_OUT = ("tests/sim/test_outputs.py", "tests/core/test_load_transfer.py", "tests/core/test_dynamics.py", "tests/sim/test_batch.py")
F_SLOPE = ("tests/core/test_slopes.py", "tests/analysis/test_linearize.py")
F_HYD = ("tests/core/test_hydraulics.py", "tests/model/test_drivers.py")
F_PF = ("tests/core/test_pathfollow.py", "tests/model/test_drivers.py")
F_PROF = ("tests/model/test_profiles.py", "tests/analysis/test_path.py", "tests/core/test_compiled.py", "tests/model/test_drivers.py")
F_PATH = ("tests/analysis/test_path.py", "tests/paper/test_paper_figures.py", "tests/cli/test_cli.py")
F_STEADY = ("tests/analysis/test_steady.py",)
F_VAL = ("tests/model/test_profiles.py", "tests/cli/test_bad_inputs.py", "tests/model/test_vehicle.py", "tests/sim/test_scenario.py")
F_BATCH = ("tests/sim/test_batch.py", "tests/sim/test_sweep.py")
F_SOIL = ("tests/core/test_terra.py", "tests/analysis/test_ruts.py", "tests/core/test_belt_bulldozing.py",
          "tests/analysis/test_rutmap.py", "tests/sim/test_soil_dynamics.py")
F_IO = ("tests/model/test_vehicle.py", "tests/model/test_terrain.py", "tests/sim/test_outputs.py", "tests/sim/test_scenario.py",
        "tests/cli/test_cli.py", "tests/core/test_dynamics.py")

# First-stage tests used by many mutations
AFFINE = _t("core/test_load_transfer.py", "test_affine_ground_force_equals_the_direct_one")
NE = _t("core/test_load_transfer.py", "test_solved_state_satisfies_newton_euler_by_hand")
NE_PAPER = _t("core/test_load_transfer.py", "test_paper_formulation_satisfies_its_equations_by_hand")
KANE = _t("core/test_dynamics.py", "test_rigid_body_part_against_kanes_method")
TRACKS = _t("core/test_load_transfer.py", "test_per_track_columns_left_and_right")
MARGIN = _t("sim/test_outputs.py", "test_load_margin_is_the_smallest_load_over_its_mean")
CENTRIF = _t("core/test_load_transfer.py", "test_all_four_centrifugal_components_are_minus_m_a_n")
DEPARTURES = _t("paper/test_formulations.py", "test_paper_without_its_departures_is_the_consistent_formulation")
BITWISE = _t("core/test_compiled.py", "test_python_and_compiled_paths_give_the_same_inputs_bit_for_bit")
PROFILES = _t("core/test_compiled.py", "test_profiles_evaluate_the_core_law") + _t("model/test_profiles.py")
ORDERS = _t("core/test_compiled.py", "test_fixed_step_convergence_order")
DEFAULTS = _t("model/test_drivers.py", "test_documented_defaults")
SERVO = _t("model/test_drivers.py", "test_servo_law_by_hand")
RADIUS = _t("sim/test_outputs.py", "test_turning_radius_is_speed_over_course_rate")
SLOPE3D = _t("core/test_slopes.py", "test_loads_balance_in_three_dimensions_at_random_states_on_a_slope")
HYD_GEOM = _t("core/test_hydraulics.py", "test_length_and_arm_by_law_of_cosines_and_heron")
PROF = _t("model/test_profiles.py")
STEADY = _t("analysis/test_steady.py", "test_steady_kinematic_outputs_mean_what_they_say",
            "test_steady_state_stays_steady_under_constant_inputs", "test_mirror_symmetry",
            "test_skid_turn_hits_its_radius_and_costs_more_power")
LOADS = _t("core/test_load_transfer.py", "test_wheel_loads_and_track_pressures_carry_the_weight_and_the_moments")
MODES = _t("sim/test_steering_modes.py")
SLIP = _t("sim/test_outputs.py", "test_icr_offset_and_track_slip_angles_mean_what_they_say")


def ev(name: str, *cases: str) -> tuple[str, ...]:
    """test_events.py cases: ``ev("test_stall_time", "rk4-at-a-segment-end")``."""
    return tuple(f"tests/sim/test_events.py::{name}[{c}]" for c in cases) if cases else (f"tests/sim/test_events.py::{name}",)


M = Mutation

MUTATIONS: list[Mutation] = [
    # ------------------------------------------------------------------ core: ground forces and loads
    M("G1", "core", "core/ground.py", "side / (n * B), x / (2.0", "-side / (n * B), x / (2.0", AFFINE, F_GROUND,
      why="firm roll term of the affine force"),
    M("G2", "core", "core/ground.py", "(n * B), x / (2.0 * firm_sum_x2(L, n))",
      "(n * B), -x / (2.0 * firm_sum_x2(L, n))", AFFINE, F_GROUND),
    M("G3", "core", "core/ground.py", "qx = side / (L * B)", "qx = -side / (L * B)", AFFINE, F_GROUND),
    M("G4", "core", "core/ground.py", "qy = 6.0 / (L * L * L)", "qy = -6.0 / (L * L * L)", AFFINE, F_GROUND),
    M("G5", "core", "core/ground.py", "return m * g / (2.0 * n) + side * Mx / (n * B)",
      "return m * g / (2.0 * n) - side * Mx / (n * B)",
      _t("core/test_core_ground.py", "test_firm_loads_satisfy_the_three_identities") + AFFINE, F_GROUND),
    M("G6", "core", "core/ground.py", "side * Mx / (L * B), 6.0 * My / (L * L * L)",
      "side * Mx / (L * B), -6.0 * My / (L * L * L)",
      _t("core/test_core_ground.py", "test_soft_pressure_satisfies_the_three_identities") + AFFINE, F_GROUND),
    M("G7", "core", "core/ground.py", "        u = s / eps\n", "        u = s / (2.0 * eps)\n", NE, F_GROUND),
    M("G8", "core", "core/ground.py", "lx = -c_lon * lon", "lx = -c_lon * abs(lon)", AFFINE, F_GROUND),
    M("G9", "core", "core/ground.py", "e0x, e0y, e0z = fx0, -c_lat * i0, -c_lat * i1 - y * fx0",
      "e0x, e0y, e0z = fx0, -c_lat * i0, -c_lat * i1 + y * fx0", AFFINE, F_GROUND),
    M("G10", "core", "core/ground.py", "    r = -c / w\n", "    r = c / w\n",
      _t("core/test_core_ground.py", "test_sign_moments_equal_quadrature"), F_GROUND),
    M("G11", "core", "core/ground.py", "lx, ly, x * ly - y * lx)", "lx, ly, x * ly + y * lx)", AFFINE, F_GROUND),
    M("G12", "core", "core/ground.py", "for k in (0, int(n + 0.5) - 1):", "for k in (0, 1):",
      _t("core/test_core_ground.py", "test_lift_off_margin") + MARGIN, F_GROUND),
    M("G13", "core", "core/ground.py", "fx = -c_lon * p0 * L * lon", "fx = -c_lon * p1 * L * lon",
      TRACKS, F_GROUND, why="the direct soft force (output columns only)"),
    # ------------------------------------------------------------------ core: dynamics (consistent)
    M("D1", "core", "core/residual.py", "my1 = h1 * q1x + hH * fx", "my1 = h1 * q1x - hH * fx", NE, F_DYN),
    M("D2", "core", "core/residual.py", "        mx2 = h2 * q2y + hH * f2y\n        my2 = h2 * q2x + hH * f2x\n        g1x",
      "        mx2 = h2 * q2y - hH * f2y\n        my2 = h2 * q2x + hH * f2x\n        g1x", NE, F_DYN,
      why="the joint force's roll moment on the rear unit, in the closed-form system matrix"),
    M("D3", "core", "core/residual.py", "ahx = a1x + w1 * w1 * L1H", "ahx = a1x - w1 * w1 * L1H", NE + KANE, F_DYN),
    M("D4", "core", "core/residual.py", "a2y = ahx * sa + ahy * ca - (dw1 - ddalpha) * L2H",
      "a2y = ahx * sa + ahy * ca - (dw1 + ddalpha) * L2H", NE + KANE, F_DYN),
    M("D5", "core", "core/residual.py", "hb * (u[S.T2R] - u[S.T2L])", "hb * (u[S.T2L] - u[S.T2R])", NE, F_DYN),
    M("D6", "core", "core/residual.py", "- (L1H + d1) * fy", "+ (L1H + d1) * fy", NE, F_DYN),
    M("D7", "core", "core/residual.py",
      "    f2y = -(sa * fx + ca * fy)\n    g1x", "    f2y = -(sa * fx - ca * fy)\n    g1x", NE, F_DYN),
    M("D8", "core", "core/dynamics.py", "side = 1.0 if j == 0 else -1.0", "side = -1.0 if j == 0 else 1.0",
      TRACKS, F_OUT),
    M("D9", "core", "core/dynamics.py", "loads[i, unit, j, 0] = p0 + p1 * L / 2",
      "loads[i, unit, j, 0] = p0 - p1 * L / 2", MARGIN + TRACKS, F_OUT),
    M("D10", "core", "core/dynamics.py",
      '"""\n    if mode == S.MODE_PRESCRIBED:\n        ddalpha = u[S.DDALPHA]\n    else:\n        ddalpha = z[S.DDALPHA_OR_M]\n    mx1',
      '"""\n    if mode != S.MODE_PRESCRIBED:\n        ddalpha = u[S.DDALPHA]\n    else:\n        ddalpha = z[S.DDALPHA_OR_M]\n    mx1',
      MARGIN, F_OUT),
    M("D11", "core", "core/residual.py", "- d2 * c2y - msteer - d2 * w2y", "- d2 * c2y + msteer - d2 * w2y",
      NE, F_DYN, why="the steer moment on the rear unit"),
    M("D12", "core", "core/dynamics.py", "ground_basis(p, 1, v2x, v2y, w2, vl2, vr2, c2l, c2r, basis, BASIS_REAR)",
      "ground_basis(p, 1, v2x, v2y, w1, vl2, vr2, c2l, c2r, basis, BASIS_REAR)", NE, F_DYN),
    M("D13", "core", "core/dynamics.py", "b = unit_min_load_margin(kind, m2, gn, L2, n2, p[P.B], mx2, my2)",
      "b = unit_min_load_margin(kind, m2, gn, L1, n1, p[P.B], mx2, my2)", MARGIN, F_OUT),
    M("D14", "core", "core/residual.py", "mx1 = h1 * q1y + hH * fy", "mx1 = h2 * q1y + hH * fy", NE, F_DYN),
    # ------------------------------------------------------------------ core: kinematics
    M("K1", "core", "core/kinematics.py", "v2y = v1x * s + vhy * c - w2 * L2H", "v2y = v1x * s + vhy * c + w2 * L2H",
      _t("core/test_core_kinematics.py"), F_KIN),
    M("K2", "core", "core/kinematics.py", "(v * np.sin(alpha) + dalpha * L2H)", "(v * np.sin(alpha) - dalpha * L2H)",
      _t("core/test_core_kinematics.py") + _t("analysis/test_path.py"), F_KIN),
    M("K3", "core", "core/kinematics.py", "v2 = v * np.cos(alpha) + w * L1H * np.sin(alpha)",
      "v2 = v * np.cos(alpha) - w * L1H * np.sin(alpha)", _t("core/test_core_kinematics.py"), F_KIN),
    M("K4", "core", "core/kinematics.py", "a2y = ahx * s + ahy * c - dw2 * L2H", "a2y = ahx * s + ahy * c + dw2 * L2H",
      _t("core/test_core_kinematics.py", "test_rear_acceleration_against_numerical_differentiation"), F_KIN),
    # ------------------------------------------------------------------ core: integrators, LU, summaries
    M("I1", "core", "core/steppers.py", "A41, A42, A43 = 44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0",
      "A41, A42, A43 = 44.0 / 45.0, -56.0 / 15.0, 32.0 / 8.0", ORDERS, F_INTEG, jit=True,
      why="a wrong Dormand-Prince coefficient (compiled: uncompiled, the rtol-1e-13 reference of the order test "
          "then takes longer than the per-test timeout)"),
    M("I2", "core", "core/summary.py", "acc[ACC_ENERGY] += 0.5 * (acc[ACC_POWER] + pw) * dt",
      "acc[ACC_ENERGY] += pw * dt", _t("model/test_drivers.py", "test_energy_with_unequal_thrusts"), F_INTEG),
    M("I3", "core", "core/steppers.py", "b=(1.0, 2.0, 2.0, 1.0), b_div=6.0", "b=(1.0, 2.0, 1.0, 1.0), b_div=6.0",
      ORDERS, F_INTEG, why="a wrong weight in rk4's tableau"),
    M("I4", "core", "core/steppers.py", "dense[2, i] = 3.0 * dy - 2.0 * h * f0[i] - h * f1[i]",
      "dense[2, i] = 3.0 * dy - h * f0[i] - 2.0 * h * f1[i]", ev("test_lift_off_time", "rk4-between-outputs"),
      F_INTEG, why="the cubic Hermite output of rk4"),
    M("I4b", "core", "core/steppers.py", "G4_M2 = (-65.0 / 9.0, -2.0 / 3.0, 25.0 / 18.0, 0.0, -1.5)",
      "G4_M2 = (-65.0 / 9.0, -2.0 / 3.0, 25.0 / 18.0, 0.0, -1.4)",
      _t("core/test_compiled.py", "test_dense_output_between_steps_converges_at_the_methods_order")
      + ev("test_lift_off_time", "ros4-between-outputs"), F_INTEG, jit=True,
      why="a wrong weight of ros4's stage-based dense output"),
    M("I4c", "core", "core/steppers.py", "        if xe0[i] != xe1[i]:", "        if False and xe0[i] != xe1[i]:",
      _t("core/test_compiled.py", "test_jacobian_skips_df_dt_only_where_the_right_hand_side_does_not_move"), F_INTEG,
      why="df/dt skipped while a prescribed alpha still moves"),
    M("I5", "core", "core/steppers.py", "if mode == S.MODE_PRESCRIBED and (jj == S.ALPHA or jj == S.DALPHA):",
      "if mode == S.MODE_MOMENT and (jj == S.ALPHA or jj == S.DALPHA):", ORDERS, F_INTEG, jit=True,
      why="ros4's Jacobian misses the alpha columns in moment mode"),
    M("I6", "core", "core/steppers.py", "dense[1, i] = h * (k1[i] - 2.0 * RD * k2[i]) * q",
      "dense[1, i] = h * (k1[i] - RD * k2[i]) * q", ev("test_stall_time", "ros23-between-outputs"), F_INTEG,
      why="ros23's continuous extension"),
    M("I7", "core", "core/linalg.py", "            if v > big:\n", "            if v < big:\n",
      _t("core/test_compiled.py", "test_lu_solves_like_lapack_and_reports_singular_matrices"), F_INTEG,
      why="partial pivoting picks the smallest pivot"),
    M("I8", "core", "core/linalg.py", "    for r in range(1, n):\n        rr = o + r * n\n        acc = b[r]\n",
      "    for r in range(2, n):\n        rr = o + r * n\n        acc = b[r]\n",
      _t("core/test_compiled.py", "test_lu_solves_like_lapack_and_reports_singular_matrices"), F_INTEG),
    M("I9", "core", "core/summary.py",
      "acc[ACC_MIN_MARGIN] = min(acc[ACC_MIN_MARGIN], C.load_margin(p, c, xe, u, z))\n    acc[ACC_POWER] = C.drive_power",
      "acc[ACC_MIN_MARGIN] = acc[ACC_MIN_MARGIN]\n    acc[ACC_POWER] = C.drive_power",
      ev("test_batch_rows_report_the_jump_event"), F_INTEG, why="a breakpoint's right limit left out of the minimum"),
    M("I10", "core", "core/steppers.py", "G4_B1, G4_B2, G4_B3, G4_B4 = 19.0 / 9.0, 0.5, 25.0 / 108.0, 125.0 / 108.0",
      "G4_B1, G4_B2, G4_B3, G4_B4 = 19.0 / 9.0, 0.5, 25.0 / 108.0, 125.0 / 180.0", ORDERS, F_INTEG, jit=True),
    M("I11", "core", "core/summary.py", "    acc[ACC_POWER] = C.drive_power(p, c, xe, u, z)\n\n\n@jit\ndef summary_advance",
      "\n\n@jit\ndef summary_advance", _t("model/test_drivers.py", "test_energy_with_unequal_thrusts"), F_INTEG,
      why="the power does not restart from a breakpoint's right limit"),
    M("I12", "core", "core/integrate.py", "over = over + 1 if need > max_steps else 0",
      "over = over + 1 if need > 0 else 0",
      _t("sim/test_step_budget.py", "test_the_budget_rule_changes_no_run_that_can_finish"), F_INTEG, jit=True,
      why="the step budget stops runs that can finish"),
    M("I13", "core", "core/integrate.py", "    if over >= 2:\n", "    if over >= 200:\n",
      _t("sim/test_step_budget.py", "test_a_run_that_cannot_finish_stops_early_and_says_why"), F_INTEG, jit=True,
      why="the step budget never stops a run early"),
    # ------------------------------------------------------------------ drivers: the one law in core/controls.py
    M("C1", "drivers", "core/controls.py", "return f * (1.0 - d) / 2.0, f * (1.0 + d) / 2.0, r",
      "return f * (1.0 + d) / 2.0, f * (1.0 - d) / 2.0, r", BITWISE, F_DRIVERS, why="front left/right swapped"),
    M("C2", "drivers", "core/controls.py", "r * (1.0 - d) / 2.0, r * (1.0 + d) / 2.0",
      "r * (1.0 + d) / 2.0, r * (1.0 - d) / 2.0", BITWISE, F_DRIVERS, why="rear left/right swapped"),
    M("C3", "drivers", "core/controls.py", "c[KP] * e + c[KI] * xe[S.SPEED_ERROR_INTEGRAL]",
      "c[KP] * e - c[KI] * xe[S.SPEED_ERROR_INTEGRAL]", BITWISE, F_DRIVERS),
    M("C4", "drivers", "core/controls.py", "c[SERVO_KD] * (dref - xe[S.DALPHA])", "c[SERVO_KD] * (dref + xe[S.DALPHA])",
      BITWISE, F_DRIVERS),
    M("C5", "drivers", "core/controls.py", "        if t < c[ot + mid]:\n", "        if t <= c[ot + mid]:\n",
      PROFILES, F_DRIVERS, why="profiles left-continuous at a knot"),
    M("C6", "drivers", "core/controls.py", "if abs(ref) >= lim:", "if abs(ref) >= 2.0 * lim:", BITWISE, F_DRIVERS),
    M("C7", "drivers", "core/controls.py", "u[S.T1L] * (v1x - w1 * hb) + u[S.T1R] * (v1x + w1 * hb)",
      "u[S.T1L] * (v1x + w1 * hb) + u[S.T1R] * (v1x - w1 * hb)",
      _t("model/test_drivers.py", "test_energy_with_unequal_thrusts"), F_INTEG, why="track power left/right"),
    M("C8", "drivers", "core/controls.py", "    r = total - f\n", "    r = f - total\n", BITWISE, F_DRIVERS),
    M("C9", "drivers", "core/controls.py", "        rate = e\n", "        rate = -e\n",
      _t("model/test_drivers.py", "test_default_speed_hold_is_critically_damped[LSODA-accelerating]"), F_DRIVERS,
      why="the speed-error integral integrates -e"),
    M("C10", "drivers", "core/controls.py", "mt = c[MAX_THRUST]\n            total = rmin(rmax(total, -mt), mt)",
      "mt = c[MAX_THRUST]\n            total = rmin(rmax(total, 0.0), mt)",
      BITWISE + _t("model/test_drivers.py", "test_default_speed_hold_is_critically_damped[LSODA-braking]"), F_DRIVERS,
      why="the speed hold never brakes"),
    M("C11", "drivers", "core/controls.py", "total = rmin(power / rmax(xe[S.V1X], c[MIN_SPEED]), c[MAX_THRUST])",
      "total = rmin(power / rmin(xe[S.V1X], c[MIN_SPEED]), c[MAX_THRUST])", BITWISE, F_DRIVERS),
    M("C12", "drivers", "core/controls.py", "    if i >= n - 1:\n", "    if i >= n:\n", PROFILES, F_DRIVERS,
      why="off by one: the last knot is not held"),
    M("C13", "drivers", "core/controls.py", "-amp * w * w * math.sin(arg)", "amp * w * w * math.sin(arg)",
      PROFILES, F_DRIVERS),
    M("C14", "drivers", "core/controls.py", "u[S.DDALPHA] = profile_at(c, int(c[OFF_STEER]), t)[2]",
      "u[S.DDALPHA] = profile_at(c, int(c[OFF_STEER]), t)[1]", BITWISE, F_DRIVERS),
    M("C15", "drivers", "core/controls.py", "u[S.T1R] = profile_at(c, int(c[OFF_FR]), t)[0]",
      "u[S.T1R] = profile_at(c, int(c[OFF_FL]), t)[0]", BITWISE, F_DRIVERS),
    M("C16", "drivers", "core/controls.py", "if int(c[STEER_KIND]) == STEER_PRESCRIBED:\n        a, da, _",
      "if int(c[STEER_KIND]) != STEER_MOMENT:\n        a, da, _", SERVO + BITWISE, F_DRIVERS,
      why="the servo's alpha taken from its reference"),
    M("C17", "drivers", "core/controls.py", "        dref = 0.0\n", "        pass\n", BITWISE + SERVO, F_DRIVERS,
      why="a clipped servo reference keeps its rate"),
    M("C18", "drivers", "core/controls.py", "return rmin(rmax(m, -mm), mm)", "return rmin(m, mm)",
      BITWISE + SERVO, F_DRIVERS),
    M("C19", "drivers", "core/controls.py", "    if mode_of(c) == S.MODE_PRESCRIBED:\n        return z[S.DDALPHA_OR_M]",
      "    if mode_of(c) != S.MODE_PRESCRIBED:\n        return z[S.DDALPHA_OR_M]",
      _t("core/test_dynamics.py", "test_recorded_moment_reproduces_the_prescribed_run"), F_DRIVERS,
      why="the reported steer moment"),
    M("C20", "drivers", "core/controls.py", "return c[ov + i] + slope * (t - c[ot + i]), slope, 0.0",
      "return c[ov + i] + slope * (t - c[ot + i + 1]), slope, 0.0", PROFILES, F_DRIVERS),
    # ------------------------------------------------------------------ drivers: description and packing
    M("R2", "drivers", "model/drives.py", "            dkp = dki = 4.0 * mass\n",
      "            dkp = dki = 2.0 * mass\n", _t("model/test_drivers.py", "test_speed_hold_gains_and_limit"), F_DRIVERS),
    M("R3", "drivers", "model/drives.py", "return float(terrain.coefficients[1] * (vehicle.m1 + vehicle.m2) * gravity)",
      "return float(terrain.coefficients[0] * (vehicle.m1 + vehicle.m2) * gravity)",
      _t("model/test_drivers.py", "test_speed_hold_gains_and_limit"), F_DRIVERS, why="feed-forward from c_lat"),
    M("R4", "drivers", "model/steering.py", "    kp: float = 2000.0\n", "    kp: float = 1000.0\n", DEFAULTS, F_DRIVERS),
    M("R6", "drivers", "model/steering.py", "    max_angle: float = 1.2\n", "    max_angle: float = 1.0\n", DEFAULTS,
      F_DRIVERS),
    M("R7", "drivers", "model/drives.py",
      "pk.set(C.MAX_THRUST, self.max_thrust)\n        pk.set(C.FRONT_SHARE, self.split.front_share)\n"
      "        pk.set(C.DIFFERENTIAL, self.split.differential)\n        pk.set(C.ACTUATOR",
      "pk.set(C.MAX_THRUST, self.max_thrust)\n        pk.set(C.FRONT_SHARE, self.split.front_share)\n"
      "        pk.set(C.DIFFERENTIAL, -self.split.differential)\n        pk.set(C.ACTUATOR",
      BITWISE, F_DRIVERS, why="the speed hold packs the differential with the wrong sign"),
    M("R8", "drivers", "model/drives.py", "pk.set(C.KP, kp)\n        pk.set(C.KI, ki)",
      "pk.set(C.KP, ki)\n        pk.set(C.KI, kp)", BITWISE, F_DRIVERS),
    M("R9", "drivers", "model/drives.py",
      "pk.set(C.FRONT_SHARE, self.split.front_share)\n        pk.set(C.DIFFERENTIAL, self.split.differential)\n"
      "        pk.profile(C.OFF_POWER",
      "pk.set(C.FRONT_SHARE, 1.0 - self.split.front_share)\n        pk.set(C.DIFFERENTIAL, self.split.differential)\n"
      "        pk.profile(C.OFF_POWER", BITWISE, F_DRIVERS),
    M("R10", "drivers", "model/drives.py", '(C.OFF_FR, "front_right"), (C.OFF_RL, "rear_left")',
      '(C.OFF_FR, "rear_left"), (C.OFF_RL, "front_right")', BITWISE, F_DRIVERS),
    M("R11", "drivers", "model/steering.py", "return max(-self.max_angle, min(self.max_angle, a0)), 0.0",
      "return a0, 0.0", SERVO, F_DRIVERS, why="the servo starts beyond its angle limit"),
    M("R12", "drivers", "model/steering.py", "return float(self.alpha.value(0.0)), float(self.alpha.rate(0.0))",
      "return float(self.alpha.value(0.0)), 0.0",
      _t("core/test_dynamics.py", "test_stiff_lateral_law_tends_to_the_kinematic_path"), F_DRIVERS,
      why="a prescribed ramp starts with zero articulation rate"),
    M("R13", "drivers", "model/drives.py",
      "parts = C.split_thrust(float(total), self.front_share, self.differential)",
      "parts = C.split_thrust(float(total), self.front_share, -self.differential)",
      _t("model/test_drivers.py", "test_thrust_split_by_hand"), F_DRIVERS),
    # ------------------------------------------------------------------ events: values (core/controls.py), packing
    M("E3", "events", "model/events.py", "    speed: float = 0.01\n", "    speed: float = 0.05\n", DEFAULTS, F_EVENTS),
    M("E4", "events", "core/events.py", "return c[C.EV_ART_LIMIT] - abs(xe[S.ALPHA])",
      "return c[C.EV_ART_LIMIT] - xe[S.ALPHA]",
      _t("model/test_drivers.py", "test_articulation_limit_on_the_negative_side[LSODA]") + BITWISE, F_EVENTS),
    M("E5", "events", "core/events.py", "    if t < c[C.EV_STALL_AFTER]:\n", "    if t < 0.0:\n",
      _t("model/test_drivers.py", "test_stall_waits_for_its_delay[LSODA]") + BITWISE, F_EVENTS),
    M("E6", "events", "core/events.py", "return C.load_margin(p, c, xe, u, z) - c[C.EV_LIFT_THRESHOLD]",
      "return C.load_margin(p, c, xe, u, z) + c[C.EV_LIFT_THRESHOLD]", BITWISE, F_EVENTS),
    M("E7", "events", "model/events.py", "pk.set(base + C.EVENT_DIRECTION, self.direction)",
      "pk.set(base + C.EVENT_DIRECTION, -self.direction)",
      ev("test_non_terminal_events_in_each_direction", "dopri5-jumps-falling"), F_EVENTS,
      why="the compiled methods watch the opposite direction"),
    M("E25", "events", "model/events.py", "return (self.speed, self.after)", "return (self.after, self.speed)",
      _t("model/test_drivers.py", "test_stall_waits_for_its_delay[LSODA]"), F_EVENTS),
    M("E20", "events", "core/events.py", "return c[C.EVENT_BASE[k] + C.EVENT_ON] > 0.5",
      "return c[C.EVENT_BASE[k] + C.EVENT_TERMINAL] > 0.5",
      ev("test_non_terminal_events_in_each_direction", "LSODA-jumps-falling"), F_EVENTS,
      why="index off by one: 'terminal' read as 'on'"),
    # ------------------------------------------------------------------ events: the rule and the locator
    M("E8", "events", "core/events.py",
      "        if crossed(ga[k], gb[k], direction):\n            s = locate",
      "        if crossed(ga[k], gb[k], direction) and h < t_stop - t:\n            s = locate",
      ev("test_articulation_limit_time", "dopri5-just-before-a-segment-end", "rk4-just-before-a-segment-end"),
      F_EVENTS, why="the locator ignores the last step of a segment"),
    M("E9", "events", "core/events.py", "    if direction > 0:\n        return ga < 0.0 and gb >= 0.0\n",
      "    if direction > 0:\n        return ga > 0.0 and gb <= 0.0\n",
      ev("test_non_terminal_events_in_each_direction", "LSODA-jumps-rising"), F_EVENTS),
    M("E10", "events", "core/events.py", "            te = t + s * h\n", "            te = t + h\n",
      ev("test_articulation_limit_time", "dopri5-inside-a-segment"), F_EVENTS, why="event at the step's end"),
    M("E11", "events", "core/steppers.py", "        return t_stop - 1e-12 * max(1.0, abs(t_stop))\n",
      "        return t_stop\n", ev("test_lift_off_on_a_jump_at_a_breakpoint", "LSODA", "dopri5"), F_EVENTS,
      why="no left limit at a segment's end"),
    M("E12", "events", "core/events.py", "    if direction < 0:\n        return math.inf\n",
      "    if direction < 0:\n        return g0\n", ev("test_articulation_limit_time", "LSODA-starts-beyond"), F_EVENTS,
      why="no event at t0 for a value that starts on its event side"),
    M("E13", "events", "core/events.py", "return (ga > 0.0) != (gb > 0.0)", "return (ga >= 0.0) != (gb >= 0.0)",
      ev("test_non_terminal_events_in_each_direction", "LSODA-exact-zero-either", "dopri5-exact-zero-either"), F_EVENTS,
      why="direction 0: an exact zero on the wrong side"),
    M("E14", "events", "core/events.py", "while j > 0 and times[j - 1] > te:", "while j > 0 and times[j - 1] < te:",
      ev("test_events_of_one_step_are_recorded_in_time_order", "dopri5"), F_EVENTS,
      why="events of one step out of time order"),
    M("E15", "events", "core/events.py", "        if w < 1e-13:\n", "        if w < 1e-6:\n",
      ev("test_stall_time", "dopri5-jump-inside-a-step"), F_EVENTS,
      why="a loose locator tolerance (a jump inside a step is located by bisection)"),
    M("E16", "events", "core/integrate.py", "k_term = point_events(c, g, gn, t, ev_out, info)",
      "k_term = point_events(c, gn, g, t, ev_out, info)", ev("test_articulation_limit_time", "dopri5-jump-at-a-breakpoint"),
      F_EVENTS, why="a breakpoint's left and right limits swapped"),
    M("E18", "events", "core/integrate.py", "not last or seg == nb, tn, y_out)", "True, tn, y_out)",
      ev("test_articulation_limit_time", "dopri5-at-a-segment-end"), F_EVENTS,
      why="a segment end's output written before the restart's events"),
    M("E19", "events", "core/events.py", "return c[C.EVENT_BASE[k] + C.EVENT_TERMINAL] > 0.5",
      "return c[C.EVENT_BASE[k] + C.EVENT_DIRECTION] > 0.5",
      ev("test_articulation_limit_time", "dopri5-inside-a-segment"), F_EVENTS,
      why="index off by one: 'direction' read as 'terminal'"),
    M("E21", "events", "sim/ivp.py", "return math.ulp(0.0) if ev.direction > 0 else -math.ulp(0.0)",
      "return -math.ulp(0.0) if ev.direction > 0 else math.ulp(0.0)",
      ev("test_non_terminal_events_in_each_direction", "LSODA-exact-zero-falling", "LSODA-exact-zero-either"), F_EVENTS,
      why="solve_ivp path: an exact zero moved off the event side"),
    M("E22", "events", "sim/ivp.py", "hit = point_events(g_left, values(ta, x), ta)",
      "hit = point_events(values(ta, x), g_left, ta)", ev("test_articulation_limit_time", "LSODA-jump-at-a-breakpoint"),
      F_EVENTS),
    M("E23", "events", "sim/ivp.py", "g_left = values(float(stage_time(tb, tb)), x)", "g_left = values(tb, x)",
      ev("test_articulation_limit_time", "LSODA-jump-at-a-breakpoint"), F_EVENTS),
    M("E24", "events", "sim/ivp.py", "return values(float(stage_time(t, tb)), y)[j]", "return values(t, y)[j]",
      ev("test_non_terminal_events_in_each_direction", "LSODA-jumps-falling"), F_EVENTS),
    M("E26", "events", "model/assembly.py",
      "out[C.EVENT_LIFT_OFF] = margin - self.controls[C.EV_LIFT_THRESHOLD]",
      "out[C.EVENT_LIFT_OFF] = margin + self.controls[C.EV_LIFT_THRESHOLD]", _t("model/test_drivers.py", "test_lift_off_threshold_of_a_user_terrain"), F_EVENTS,
      why="lift-off threshold of a user terrain model"),
    # ------------------------------------------------------------------ the paper formulation
    M("P1", "paper", "core/residual.py", "m2 * phi2 * v2y, -m2 * phi2 * v2x", "-m2 * phi2 * v2y, m2 * phi2 * v2x",
      CENTRIF, F_PAPER),
    M("P2", "paper", "core/residual.py", "phi1 = w1 + ((dv1y * v1x - v1y * dv1x) / s1",
      "phi1 = w1 - ((dv1y * v1x - v1y * dv1x) / s1", CENTRIF, F_PAPER),
    M("P3", "paper", "core/residual.py", "f2x + c2x + w2x)", "f2x - c2x + w2x)", NE_PAPER, F_PAPER),
    M("P4", "paper", "core/residual.py", "    d = -vy / w\n", "    d = vy / w\n", NE_PAPER, F_PAPER),
    M("P5", "paper", "core/residual.py", "    return rmin(rmax(d, -0.5 * L), 0.5 * L)\n", "    return d\n", NE_PAPER,
      F_PAPER, why="the ICR offset not kept within the contact"),
    M("P6", "paper", "core/residual.py", "d2 = icr_offset(v2y, w2, p[P.L2])\n    # weight terms", "d2 = icr_offset(v2y, w2, p[P.L1])\n    # weight terms",
      NE_PAPER, F_PAPER),
    M("P7", "paper", "model/assembly.py", 'p[P.PAPER_CENTRIFUGAL_LOADS] = float(opts["centrifugal_loads"])',
      'p[P.PAPER_CENTRIFUGAL_LOADS] = float(opts["centrifugal"])', DEPARTURES, F_PAPER),
    M("P8", "paper", "paper/appendix.py", "F2y = F1x * sn - F1y * c", "F2y = F1x * sn + F1y * c",
      _t("paper/test_appendix.py"), F_PAPER),
    M("P9", "paper", "core/residual.py", "phi2 = w2 + ((dv2y * v2x - v2y * dv2x) / s2",
      "phi2 = w1 + ((dv2y * v2x - v2y * dv2x) / s2", CENTRIF, F_PAPER),
    M("P10", "paper", "core/residual.py", "g1z - d1 * g1y + hb", "g1z + d1 * g1y + hb", NE_PAPER, F_PAPER),
    M("P11", "paper", "core/residual.py", "(L2H - d2) * f2y - d2 * c2y - e_ms)", "(L2H + d2) * f2y - d2 * c2y - e_ms)",
      NE_PAPER, F_PAPER, why="the joint force's ICR moment arm, in the closed-form system matrix"),
    M("P12", "paper", "core/residual.py", "v2y = v1x * sa + (v1y - w1 * L1H) * ca - w2 * L2H",
      "v2y = v1x * sa + (v1y - w1 * L1H) * ca + w2 * L2H", NE_PAPER, F_PAPER),
    M("P13", "paper", "model/assembly.py", 'p[P.PAPER_ICR_MOMENTS] = float(opts["icr_moments"])',
      'p[P.PAPER_ICR_MOMENTS] = float(opts["centrifugal"])', DEPARTURES, F_PAPER),
    M("P14", "paper", "paper/appendix.py", "p1 = -6.0 / L**3 * (cx * h - Fx * pr.hH)",
      "p1 = -6.0 / L**3 * (cx * h + Fx * pr.hH)", _t("paper/test_appendix.py"), F_PAPER),
    M("P15", "paper", "core/residual.py", "if p[P.PAPER_CENTRIFUGAL_LOADS] > 0.5:", "if p[P.PAPER_CENTRIFUGAL] > 0.5:",
      DEPARTURES, F_PAPER),
    M("P16", "paper", "analysis/kinematics.py", '"v11_m_s": np.where(left_inside, s["v1_left"], s["v1_right"])',
      '"v11_m_s": np.where(left_inside, s["v1_right"], s["v1_left"])', _t("paper/test_paper_figures.py"), F_KIN,
      why="Fig. 6: inside and outside front track swapped"),
    # ------------------------------------------------------------------ outputs (core/outputs.py, sim/runs.py)
    M("O1", "io", "sim/runs.py", 'for tag in ("L", "R"):\n                outs += [f"res{k}{tag}_Fx"',
      'for tag in ("R", "L"):\n                outs += [f"res{k}{tag}_Fx"', TRACKS, F_OUT,
      why="per-track force columns labelled right for left"),
    M("O2", "io", "core/outputs.py", "dphi = w + ((dvy * vx - vy * dvx) / v2 if v2 > 0.0 else 0.0)", "dphi = w",
      RADIUS, F_OUT),
    M("O3", "io", "core/outputs.py", "row[OUT_Y2] = xe[S.Y1] - L1H * math.sin(th1) - L2H * math.sin(th2)",
      "row[OUT_Y2] = xe[S.Y1] - L1H * math.sin(th1) - L2H * math.sin(th1)",
      _t("sim/test_outputs.py", "test_rear_position_moves_with_the_rear_velocity"), F_OUT),
    M("O12", "io", "core/outputs.py", "row[o + UO_D] = -vy / w", "row[o + UO_D] = vy / w", SLIP, F_OUT,
      why="ICR offset D"),
    M("O13", "io", "core/outputs.py", "y = hb if j == 0 else -hb", "y = -hb if j == 0 else hb", SLIP,
      F_OUT, why="track slip angles left/right"),
    M("O14", "io", "core/outputs.py", "dv2x = a2x + w2 * v2y", "dv2x = a2x - w2 * v2y", RADIUS, F_OUT),
    M("O15", "io", "core/outputs.py", "row[o + UO_BETA] = math.atan2(vy, vx) if speed > 0.0 else 0.0",
      "row[o + UO_BETA] = math.atan2(vx, vy) if speed > 0.0 else 0.0", RADIUS, F_OUT),
    M("O16", "io", "sim/results.py", '"t_s": np.tile(self.time, nr)}', '"t_s": np.repeat(self.time, nr)}',
      _t("sim/test_batch.py"), F_OUT, why="a batch table's time column"),
    M("O17", "io", "sim/runs.py", 'for tag in ("L", "R"):\n                outs += ([f"N{k}{tag}',
      'for tag in ("R", "L"):\n                outs += ([f"N{k}{tag}', TRACKS, F_OUT,
      why="per-track load columns labelled right for left"),
    M("O18", "io", "core/outputs.py", "row[OUT_DW2] = z[S.DW1] - dda", "row[OUT_DW2] = z[S.DW1] + dda", _t("sim/test_outputs.py"),
      F_OUT, why="the rear yaw acceleration"),
    M("O19", "io", "model/assembly.py",
      'dda = O[:, co.OUTPUT_NAMES.index("alpha_acc")].copy()',
      'dda = O[:, co.OUTPUT_NAMES.index("dw1")].copy()', MARGIN, F_OUT,
      why="the per-wheel loads with the wrong articulation acceleration"),
    # ------------------------------------------------------------------ files, scenarios, command line, packing
    M("O4", "io", "sim/results.py", 'float_format="%.10g"', 'float_format="%.5g"',
      _t("sim/test_outputs.py", "test_files_hold_the_numbers"), F_IO),
    M("O5", "io", "io.py", "    p = check_writable(path, force=force)\n", "    p = check_writable(path)\n",
      _t("sim/test_outputs.py", "test_an_existing_output_is_refused_before_any_work"), F_IO,
      why="an existing output overwritten without force"),
    M("O6", "io", "model/vehicle.py", r""".replace('"', '\\"') + '"'""", """ + '"'""",
      _t("model/test_vehicle.py", "test_toml_round_trip"), F_IO),
    M("O7", "io", "sim/scenario.py", 'init = {k: v.real(f"{where}: initial.{k}", val) for k, val in initial.items()}',
      "init = {}", _t("sim/test_scenario.py", "test_scenario_parsing", "test_straight_example_matches_closed_form"), F_IO, why="the [initial] table ignored"),
    M("O8", "io", "sim/options.py", "    dt: float = 0.05\n", "    dt: float = 0.1\n", DEFAULTS, F_IO),
    M("O9", "io", "model/events.py", "    watched_by_default: ClassVar[bool] = True\n",
      "    watched_by_default: ClassVar[bool] = False\n",
      _t("sim/test_scenario.py", "test_scenario_parsing", "test_lift_off_is_reported_on_the_cli"), F_IO),
    M("O10", "io", "cli/_common.py", "    return load_vehicle(name)\n", '    return load_vehicle("paper-fig5")\n',
      _t("cli/test_cli.py", "test_kinematics_from_toml"), F_IO),
    M("O11", "io", "model/vehicle.py", "lines.append(f\"{fname} = {value!r}  # {sym}\")",
      "lines.append(f\"{fname} = {value!r:.4}  # {sym}\")", _t("model/test_vehicle.py", "test_toml_round_trip"), F_IO),
    M("O20", "io", "model/vehicle.py", "p[P.H2C], p[P.N2] = self.h2c, self.n2", "p[P.H2C], p[P.N2] = self.h1c, self.n2",
      NE, F_IO, why="the rear CG height packed from the front unit"),
    M("O21", "io", "model/assembly.py",
      "x[S.W1] = no_slip_yaw_rate(x[S.V1X], a0, da0, self.vehicle.L1H, self.vehicle.L2H)",
      "x[S.W1] = no_slip_yaw_rate(x[S.V1X], a0, da0, self.vehicle.L2H, self.vehicle.L1H)",
      _t("model/test_drivers.py", "test_default_initial_state_rolls_without_slip"), F_IO,
      why="the default initial yaw rate"),
    # ------------------------------------------------------------------ core: slopes (core/slope.py)
    M("S1", "core", "core/slope.py", "return g1x, g1y, g1x * ca - g1y * sa, g1x * sa + g1y * ca",
      "return g1x, g1y, g1x * ca + g1y * sa, -g1x * sa + g1y * ca", SLOPE3D, F_SLOPE,
      why="gravity turned into the rear frame the wrong way"),
    M("S2", "core", "core/slope.py", "    d = fall_heading - theta\n", "    d = theta - fall_heading\n",
      _t("core/test_slopes.py", "test_grade_cross_round_trip_and_gravity_components") + SLOPE3D, F_SLOPE),
    M("S3", "core", "core/slope.py", "grade = math.asin(min(1.0, max(-1.0, sx)))", "grade = math.asin(min(1.0, max(-1.0, -sx)))",
      _t("core/test_slopes.py", "test_grade_cross_round_trip_and_gravity_components"), F_SLOPE),
    M("S4", "core", "core/slope.py", "psi = theta + math.atan2(gy, gx)", "psi = theta - math.atan2(gy, gx)",
      _t("core/test_slopes.py", "test_grade_cross_round_trip_and_gravity_components"), F_SLOPE),
    M("S5", "core", "core/slope.py", "return p[P.G] * math.cos(p[P.SLOPE_ANGLE])", "return p[P.G]",
      _t("core/test_slopes.py", "test_at_rest_on_a_grade_loads_balance_mg_cos_and_mg_sin"), F_SLOPE,
      why="the tracks carry all of g on a slope"),
    # ------------------------------------------------------------------ drivers: hydraulic steering (core/hydraulics.py)
    M("H1", "drivers", "core/hydraulics.py", "return bx * c + y * s, -bx * s + y * c", "return bx * c - y * s, bx * s + y * c",
      HYD_GEOM, F_HYD, why="the rear mount turned the wrong way"),
    M("H2", "drivers", "core/hydraulics.py", "return ap * rr - ar * rl, ar * rr - ap * rl",
      "return ap * rr - ar * rl, ar * rl - ap * rr", _t("core/test_hydraulics.py"), F_HYD),
    M("H3", "drivers", "core/hydraulics.py", "return q / d1, -q / d2", "return q / d1, q / d2", _t("core/test_hydraulics.py"),
      F_HYD, why="the largest rate turning right"),
    M("H4", "drivers", "core/hydraulics.py", "beta / v2 * (q2 + dalpha * d2)", "beta / v2 * (q2 - dalpha * d2)",
      _t("core/test_hydraulics.py"), F_HYD, why="the second line's volume change"),
    M("H5", "drivers", "core/hydraulics.py", "        q1 -= k_relief * (p1 - p_relief)\n",
      "        q1 += k_relief * (p1 - p_relief)\n", _t("core/test_hydraulics.py"), F_HYD, why="the relief valve feeds the line"),
    M("H6", "drivers", "core/hydraulics.py", "return min(1.0, max(-1.0, gain * (alpha_ref - alpha)))",
      "return min(1.0, max(-1.0, gain * (alpha - alpha_ref)))", _t("core/test_hydraulics.py"), F_HYD),
    M("H7", "drivers", "core/hydraulics.py", "return v_dead + ap * er - ar * el, v_dead + ap * el - ar * er",
      "return v_dead + ap * el - ar * er, v_dead + ap * er - ar * el", _t("core/test_hydraulics.py"), F_HYD,
      why="the two lines' volumes swapped"),
    # ------------------------------------------------------------------ drivers: the steering modes' law (core/artsteer.py)
    M("AS1", "drivers", "core/artsteer.py", "return xe[k + HS_P1] * ps * d1 - xe[k + HS_P2] * ps * d2",
      "return xe[k + HS_P1] * ps * d1 + xe[k + HS_P2] * ps * d2", MODES, F_HYD, jit=True,
      why="line 2's pressure turns the vehicle left"),
    M("AS2", "drivers", "core/artsteer.py", "u = min(u, k * (amax - alpha))", "u = min(u, k * (amax + alpha))", MODES,
      F_HYD, jit=True, why="the stroke-end cushion on the wrong side"),
    M("AS3", "drivers", "core/artsteer.py", "p2 = -moment / d2 if moment < 0.0 else 0.0",
      "p2 = moment / d2 if moment < 0.0 else 0.0", MODES, F_HYD, jit=True,
      why="the incompressible model reports a negative line-2 pressure"),
    M("AS4", "drivers", "core/artsteer.py", "return p1, p2, xe[S.DALPHA] * d1, -xe[S.DALPHA] * d2",
      "return p1, p2, xe[S.DALPHA] * d1, xe[S.DALPHA] * d2", MODES, F_HYD, jit=True,
      why="the incompressible line-2 flow"),
    M("AS5", "drivers", "core/artsteer.py", "vt = vx * math.cos(ph) + vy * math.sin(ph)",
      "vt = vx * math.cos(ph) - vy * math.sin(ph)", MODES, F_PF, jit=True,
      why="the path-following arc-length estimate runs at the wrong speed"),
    M("AS6", "drivers", "core/artsteer.py", "cap = min(pf.value_at(s, vl, sp), pf.value_at(s, vl, sp + c[PF_PREVIEW]))",
      "cap = pf.value_at(s, vl, sp)", MODES, F_PF, jit=True, why="the speed cap without its preview"),
    M("AS7", "drivers", "core/artsteer.py", "    out[o + HO_F_CYL_LEFT] = fl\n    out[o + HO_F_CYL_RIGHT] = fr\n",
      "    out[o + HO_F_CYL_LEFT] = fr\n    out[o + HO_F_CYL_RIGHT] = fl\n", MODES, F_HYD, jit=True, why="cylinder force outputs left/right"),
    # ------------------------------------------------------------------ drivers: path following (core/pathfollow.py)
    M("F1", "drivers", "core/pathfollow.py", "yl = -s * dx + c * dy", "yl = s * dx + c * dy", _t("core/test_pathfollow.py"),
      F_PF, why="the lookahead point in the body frame"),
    M("F2", "drivers", "core/pathfollow.py", "return math.atan(lk) + math.asin(arg)", "return math.atan(lk) - math.asin(arg)",
      _t("core/test_pathfollow.py"), F_PF),
    M("F3", "drivers", "core/pathfollow.py", "e = tx * (py - qy) - ty * (px - qx)", "e = tx * (py - qy) + ty * (px - qx)",
      _t("core/test_pathfollow.py"), F_PF, why="the cross-track error"),
    M("F4", "drivers", "core/pathfollow.py", "return max(minimum, time_ahead * abs(speed))",
      "return min(minimum, time_ahead * abs(speed))", _t("core/test_pathfollow.py"), F_PF,
      why="the lookahead distance never below its minimum"),
    M("F5", "drivers", "core/pathfollow.py", "k[j] = 2.0 * (ax * by - ay * bx) / den", "k[j] = 2.0 * (ay * bx - ax * by) / den",
      _t("core/test_pathfollow.py"), F_PF, why="the sign of a path's curvature"),
    M("F6", "drivers", "core/pathfollow.py", "hi = min(hint + window, nseg - 1)", "hi = min(hint + window, nseg - 2)",
      _t("core/test_pathfollow.py"), F_PF, why="the last segment never searched"),
    M("F7", "drivers", "core/pathfollow.py", "if ak * v_max * v_max <= a_lat:", "if ak * v_max <= a_lat:",
      _t("core/test_pathfollow.py"), F_PF, why="the curvature speed limit"),
    # ------------------------------------------------------------------ drivers: profiles (model/profiles.py)
    M("PR1", "drivers", "model/profiles.py", "return self.offset - a, self.offset + a", "return -a, a", PROF, F_PROF,
      why="a sine's range ignores its offset (the articulation check)"),
    M("PR2", "drivers", "model/profiles.py", "return float(min(self.values)), float(max(self.values))",
      "return float(self.values[0]), float(self.values[-1])", PROF, F_PROF, why="a table's range from its ends"),
    M("PR3", "drivers", "model/profiles.py", 'object.__setattr__(self, "times", (t0, t0 + dur))',
      'object.__setattr__(self, "times", (t0, dur))', PROF, F_PROF, why="a delayed ramp ends at its duration"),
    M("PR4", "drivers", "model/profiles.py",
      "out.append((float(self.times[k]), float(self.values[k]), float(self.values[k + 1])))",
      "out.append((float(self.times[k]), float(self.values[k + 1]), float(self.values[k])))", PROF + _t("analysis/test_path.py"),
      F_PROF, why="a jump's before and after swapped"),
    # ------------------------------------------------------------------ analysis: kinematic paths, steady turning
    M("A1", "analysis", "analysis/path.py", "    th2 = th1 - alpha\n", "    th2 = th1 + alpha\n", _t("analysis/test_path.py"), F_PATH),
    M("A2", "analysis", "analysis/path.py", "state[2] += swing(before, after)", "state[2] -= swing(before, after)",
      _t("analysis/test_path.py"), F_PATH, why="the heading swing of a steering jump"),
    M("A3", "analysis", "analysis/path.py", "R2 = ck.turning_radius(np.abs(v2x), w2)", "R2 = ck.turning_radius(np.abs(v2x), w1)",
      _t("analysis/test_path.py"), F_PATH),
    M("A4", "analysis", "analysis/path.py", "quad(lambda a: L2H / (L1H * np.cos(a) + L2H)",
      "quad(lambda a: L1H / (L1H * np.cos(a) + L2H)", _t("analysis/test_path.py"), F_PATH),
    M("A5", "analysis", "analysis/steadystate.py", "line = (speed - w * half, speed + w * half, v2x - w * half, v2x + w * half)",
      "line = (speed + w * half, speed - w * half, v2x - w * half, v2x + w * half)", STEADY, F_STEADY,
      why="front track-line speeds left/right"),
    M("A6", "analysis", "analysis/steadystate.py", "D1=ratio(-v1y, w) if w else 0.0", "D1=ratio(v1y, w) if w else 0.0", STEADY,
      F_STEADY, why="the steady ICR offset"),
    M("A7", "analysis", "analysis/steadystate.py", "beta2=math.atan2(v2y, v2x)", "beta2=math.atan2(v1y, v2x)", STEADY, F_STEADY),
    M("A8", "analysis", "analysis/loads.py", "out[j] = (p0 + p1 * u.contact_length / 2, p0 - p1 * u.contact_length / 2)",
      "out[j] = (p0 - p1 * u.contact_length / 2, p0 + p1 * u.contact_length / 2)", LOADS, F_GROUND,
      why="track-end pressures front/rear swapped"),
    M("A9", "analysis", "analysis/loads.py", "    for j, side in enumerate((1.0, -1.0)):\n        for k in range(n):",
      "    for j, side in enumerate((-1.0, 1.0)):\n        for k in range(n):", LOADS, F_GROUND,
      why="road-wheel load rows right for left"),
    M("A10", "analysis", "analysis/loads.py", "u = vehicle.front if unit == 0 else vehicle.rear\n    out = np.empty((2, 2))",
      "u = vehicle.front\n    out = np.empty((2, 2))", LOADS, F_GROUND, why="the rear unit's pressures from the front unit"),
    M("A11", "analysis", "analysis/linearize.py", "B[:, j] = _f(p, xc, uj, mode).imag / h",
      "B[:, j] = _f(p, xj, uj, mode).imag / h", _t("analysis/test_linearize.py", "test_plant_jacobian_of_linearize_core_is_the_open_loop_model"),
      ("tests/analysis/test_linearize.py",), why="the input Jacobian taken at the last perturbed state",
      equivalent="the last perturbed state is the speed-error integral, which the dynamics (core.dynamics.rhs) "
                 "never read: with the inputs given its imaginary part changes nothing, bit for bit"),
    M("A12", "analysis", "analysis/linearize.py", "            uj[j] += 1j * h\n", "            uj[j] += h\n",
      _t("analysis/test_linearize.py", "test_plant_jacobian_of_linearize_core_is_the_open_loop_model"), ("tests/analysis/test_linearize.py",),
      why="a real step in the complex-step input Jacobian"),
    # ------------------------------------------------------------------ input checks, batches
    M("V1", "io", "_validate.py", "(gt is not None and not x > gt)", "(gt is not None and not x >= gt)",
      _t("cli/test_bad_inputs.py", "test_strict_bounds_exclude_their_limit_and_inclusive_ones_include_it"), F_VAL,
      why="a strict bound admits its limit"),
    M("B1", "io", "sim/batch.py", "key = tuple(values.items())", "key = ()", _t("sim/test_batch.py"), F_BATCH,
      why="every run reuses the first run's model"),
    # ------------------------------------------------------------------ soil: Bekker, memory, ruts, belt, bulldozing
    M("T1", "soil", "core/compaction.py", "z0 ** (n + 1.0) / (n + 1.0), z0", "z0 ** (n + 1.0) / n, z0",
      _t("core/test_terra.py", "test_drawbar_curve_equals_the_closed_forms"), F_SOIL, why="Bekker's compaction work"),
    M("T2", "soil", "core/compaction.py", "return rc, z0 / (n * L), z0", "return rc, z0 / L, z0",
      _t("core/test_terra.py") + _t("analysis/test_ruts.py", "test_heavier_rear_unit"), F_SOIL,
      why="the load slope of the linearised compaction"),
    M("T3", "soil", "core/compaction.py", "return p * p / (2.0 * ku), zm - (pm - p) / ku, p / ku",
      "return p * p / (2.0 * ku), zm + (pm - p) / ku, p / ku", _t("analysis/test_ruts.py", "test_reload_work_closed_forms"),
      F_SOIL, why="the sinkage on the reloading line"),
    M("T4", "soil", "core/compaction.py", "k * (z ** (n + 1.0) - zm ** (n + 1.0)) / (n + 1.0), z, z / n",
      "k * (z ** (n + 1.0)) / (n + 1.0), z, z / n", _t("analysis/test_ruts.py", "test_heavier_rear_unit"), F_SOIL,
      why="above p_m the work from the surface instead of from the rut's depth"),
    M("T5", "soil", "core/compaction.py", "for _ in range(int(nw + 0.5) - 1):", "for _ in range(int(nw + 0.5)):",
      _t("analysis/test_ruts.py", "test_second_road_wheel_in_its_own_rut_follows_the_reloading_line"), F_SOIL,
      why="one road-wheel reloading too many"),
    M("T6", "soil", "core/compaction.py", "rc = b * (cover * wr + (1.0 - cover) * wf)",
      "rc = b * (cover * wf + (1.0 - cover) * wr)",
      _t("analysis/test_ruts.py", "test_equal_pressures_rigid_line_halve_the_compaction"), F_SOIL,
      why="the covered and fresh parts of the width swapped"),
    M("T7", "soil", "core/compaction.py", "c = -rx * ty + ry * tx", "c = rx * ty + ry * tx",
      _t("analysis/test_ruts.py", "test_no_slip_turn_cover_is_the_share_in_the_swept_annulus"), F_SOIL,
      why="the lateral offset from the leading track's path"),
    M("T8", "soil", "core/compaction.py", "cy = min(max(vx / w - 0.5 * side * B, -0.5 * b), 0.5 * b)",
      "cy = min(max(vx / w + 0.5 * side * B, -0.5 * b), 0.5 * b)",
      _t("analysis/test_ruts.py", "test_swept_band_is_the_footprints_radial_extent"), F_SOIL,
      why="the footprint point nearest the turn centre"),
    M("T9", "soil", "core/compaction.py", "- _ramp(e - h - lo) + _ramp(e - h - hi)", "- _ramp(e - h - lo) - _ramp(e - h - hi)",
      _t("analysis/test_ruts.py", "test_segment_cover_is_the_mean_overlap"), F_SOIL, why="the strip-band overlap"),
    M("T10", "soil", "core/compaction.py", "s = (k / RUT_SEGMENTS - 0.5) * L", "s = (k / RUT_SEGMENTS) * L",
      _t("analysis/test_ruts.py", "test_no_slip_turn_cover_is_the_share_in_the_swept_annulus"), F_SOIL,
      why="the following track's sample points shifted by half its length"),
    M("T11", "soil", "core/terradyn.py", "if unit == 0 or v1x <= 0.0:", "if v1x <= 0.0:",
      _t("analysis/test_ruts.py", "test_simulation_straight_rear_compaction_zero"), F_SOIL,
      why="the front tracks in ruts of their own"),
    M("T12", "soil", "core/belt.py", "if ca + p0 * tandelta < c + p0 * tanphi:", "if ca + p0 * tandelta > c + p0 * tanphi:",
      _t("core/test_belt_bulldozing.py", "test_the_weaker_strength_governs_a_rubber_belt"), F_SOIL,
      why="the stronger of the belt and the soil governs"),
    M("T13", "soil", "core/belt.py", "return 1.0 + 2.0 * r, 1.0 + 0.64 * r * math.atan(1.0 / r)",
      "return 1.0 + r, 1.0 + 0.64 * r * math.atan(1.0 / r)", _t("core/test_belt_bulldozing.py", "test_grouser_thrust_is_bekkers"),
      F_SOIL, why="one side of the sheared block"),
    M("T14", "soil", "core/belt.py", "nq = math.exp((1.5 * math.pi - phi) * tanphi) / (2.0 * cp * cp)",
      "nq = math.exp((1.5 * math.pi - phi) * tanphi) / (cp * cp)",
      _t("core/test_belt_bulldozing.py", "test_terzaghi_factors_against_the_table"), F_SOIL, why="Terzaghi's N_q"),
    M("T15", "soil", "core/belt.py", "    dz = z0 - zm\n", "    dz = z0\n",
      _t("core/test_belt_bulldozing.py", "test_bulldozing_in_a_rut_linearisation", "test_drawbar_bulldozing_in_the_front_ruts"),
      F_SOIL, why="in a rut the whole depth pushed again"),
    M("T16", "soil", "core/belt.py", "return b * (0.67 * c * z * kpc + 0.5 * gamma * z * z * kpg)",
      "return b * (0.5 * c * z * kpc + 0.5 * gamma * z * z * kpg)",
      _t("core/test_belt_bulldozing.py", "test_drawbar_bulldozing_is_bekkers_formula"), F_SOIL, why="Bekker's cohesion term"),
    M("T17", "soil", "core/terradyn.py", "rb += cover * (p[q + P.BULLDOZING_RUT_R0_1] - rb)",
      "rb += cover * p[q + P.BULLDOZING_RUT_R0_1]",
      _t("core/test_belt_bulldozing.py", "test_bulldozing_in_the_dynamics_resists_like_compaction"), F_SOIL,
      why="the rut's bulldozing added to the fresh soil's"),
    M("T18", "soil", "core/terra.py", "a = abs(i) * L / K\n", "a = abs(i) * K / L\n",
      _t("core/test_terra.py", "test_straight_thrust_equals_the_closed_form"), F_SOIL, why="Janosi-Hanamoto's slip factor"),
    M("T19", "soil", "core/terra.py", "g = 1.0 - exp_neg(j * iK)", "g = 1.0 - exp_neg(0.5 * j * iK)",
      _t("core/test_terra.py", "test_straight_thrust_equals_the_closed_form", "test_ground_fixed_shear_matches_rigid_body_kinematics"),
      F_SOIL, why="the shear displacement at half its length"),
    M("T20", "soil", "core/terradyn.py", "for u in range(2 if p[P.SOIL_RUTS] >= 2.0 else 1):", "for u in range(2):",
      _t("analysis/test_ruts.py", "test_heavier_rear_unit", "test_passes"), F_SOIL,
      why="the first pass's ruts remember the rear unit's pressure too"),
]


def apply(text: str, m: Mutation) -> str:
    n = text.count(m.old)
    if n != 1:
        raise SystemExit(f"mutation {m.id}: the snippet occurs {n} times in {m.file} (expected once): {m.old!r}")
    return text.replace(m.old, m.new)


def check_all(mutations: list[Mutation]) -> None:
    seen = set()
    for m in mutations:
        if m.id in seen:
            raise SystemExit(f"mutation id {m.id} given twice")
        seen.add(m.id)
        path = ROOT / PKG / m.file
        if not path.exists():
            raise SystemExit(f"mutation {m.id}: no file {path}")
        apply(path.read_text(), m)
        if m.old == m.new:
            raise SystemExit(f"mutation {m.id}: replacement equals the original")
        for t in (*m.tests, *m.fallback):
            if not (ROOT / t.split("::")[0]).exists():
                raise SystemExit(f"mutation {m.id}: no test file {t.split('::')[0]}")


def copy_repo(dest: Path) -> None:
    ignore = shutil.ignore_patterns(".git", ".venv*", "__pycache__", "*.egg-info", "site", ".hypothesis", "*.pyc",
                                    "_compiled")  # a mutant's core compiles into the trial's own cache
    for name in ("src", "tests", "examples", "docs", "benchmarks"):
        if (ROOT / name).exists():
            shutil.copytree(ROOT / name, dest / name, ignore=ignore)
    for name in ("pyproject.toml", "mkdocs.yml", "README.md", "LICENSE"):
        if (ROOT / name).exists():
            shutil.copy2(ROOT / name, dest / name)
    # git history for tests/sim/test_before_the_rewrite.py (git archive of an old commit; read only)
    git = ROOT / ".git"
    if git.is_file():
        shutil.copy2(git, dest / ".git")
    elif git.is_dir():
        (dest / ".git").write_text(f"gitdir: {git}\n")


def run_tests(work: Path, tests: list[str], jit: bool, cache: Path) -> tuple[str, float, str]:
    env = dict(os.environ, PYTHONPATH=str(work / "src"), MPLBACKEND="Agg", ATVSIM_NO_SHOW="1",
               NUMBA_CACHE_DIR=str(cache), PYTHONDONTWRITEBYTECODE="1")  # a folder per core hash
    env.pop("ATVSIM_DISABLE_JIT", None)
    extra: list[str] = []
    if not jit:
        env["ATVSIM_DISABLE_JIT"] = "1"
        for d in NOJIT_DESELECT:
            extra += ["--deselect", d]
    cmd = [sys.executable, "-m", "pytest", "-x", "-q", "-n", "0", "-p", "no:cacheprovider",
           f"--timeout={TEST_TIMEOUT}", "--timeout-method=thread", *extra, *tests]  # one process: -x stops at once
    t0 = time.perf_counter()
    try:
        r = subprocess.run(cmd, cwd=work, env=env, capture_output=True, text=True, timeout=RUN_TIMEOUT)
    except subprocess.TimeoutExpired:
        return "timeout", time.perf_counter() - t0, "run exceeded RUN_TIMEOUT"
    dt = time.perf_counter() - t0
    out = r.stdout + r.stderr
    if "Timeout" in out and "+++++" in out:
        return "timeout", dt, out
    if r.returncode == 0:
        return "survived", dt, out
    if r.returncode == 1:
        return "killed", dt, out
    if r.returncode == 5:  # no test collected: the list names a test that does not exist
        raise SystemExit(f"no tests collected for {tests}: fix the mutation list\n{out[-2000:]}")
    return "error", dt, out


def first_failure(out: str) -> str:
    for line in out.splitlines():
        if line.startswith(("FAILED", "ERROR")):
            return line[:160]
    return out.strip().splitlines()[-1][:160] if out.strip() else ""


def read_log(path: Path | None) -> dict[str, dict]:
    """The last record of every mutation key in a log."""
    done: dict[str, dict] = {}
    if path is not None and path.exists():
        for line in path.read_text().splitlines():
            if line.strip():
                rec = json.loads(line)
                if "key" in rec:
                    done[rec["key"]] = rec
    return done


def report(records: list[dict]) -> None:
    print()
    equiv = [m for m in MUTATIONS if m.equivalent]
    for m in equiv:
        print(f"equivalent {m.id}: {m.equivalent}")
    for area in sorted({r["area"] for r in records}):
        sub = [r for r in records if r["area"] == area]
        k = sum(r["status"] != "survived" for r in sub)
        print(f"{area:8} {k}/{len(sub)} killed")
    counts = {s: sum(1 for r in records if r["status"] == s) for s in ("killed", "timeout", "error", "survived")}
    det = len(records) - counts["survived"]
    print(f"score: {det}/{len(records)} = {100 * det / max(1, len(records)):.1f} % "
          f"(killed {counts['killed']}, timeout {counts['timeout']}, error {counts['error']}, "
          f"survived {counts['survived']}; {len(equiv)} equivalent mutations not run)")
    surv = [r["id"] for r in records if r["status"] == "survived"]
    if surv:
        print("survived: " + ", ".join(surv))
    hung = [r["id"] for r in records if r["status"] == "timeout"]
    if hung:
        print("timed out: " + ", ".join(hung))


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("ids", nargs="*", help="mutation ids (default: all)")
    ap.add_argument("--area", help="only this area (core, drivers, events, paper, io, soil, analysis)")
    ap.add_argument("--list", action="store_true", help="check every snippet and print the list")
    ap.add_argument("--verbose", action="store_true", help="print pytest's output of survivors and errors")
    ap.add_argument("--log", type=Path, help="append every result to this file (JSON lines)")
    ap.add_argument("--resume", action="store_true", help="skip the mutations already in --log")
    ap.add_argument("--retry", action="store_true", help="with --resume: run again those that survived or timed out")
    ap.add_argument("--report", type=Path, metavar="LOG", help="print the score of a log and stop")
    ap.add_argument("--timeout", type=float, default=TEST_TIMEOUT,
                    help=f"per-test timeout, s (default {TEST_TIMEOUT}; more on a loaded machine: the uncompiled "
                         "baselines of the simulation tests take minutes)")
    ap.add_argument("--first-stage-only", action="store_true", help="no second stage for survivors")
    args = ap.parse_args(argv)
    globals()["TEST_TIMEOUT"] = args.timeout

    check_all(MUTATIONS)
    if args.report:
        recs = read_log(args.report)
        keys = {m.key(): m for m in MUTATIONS}
        current = [r for k, r in recs.items() if k in keys and not keys[k].equivalent]
        stale = len(recs) - len(current)
        print(f"{len(current)} of {len(MUTATIONS)} current mutations in the log" + (f" ({stale} stale)" if stale else ""))
        report(current)
        return 0
    todo = [m for m in MUTATIONS if (not args.ids or m.id in args.ids) and (not args.area or m.area == args.area)]
    if args.ids and len(todo) != len(set(args.ids)):
        raise SystemExit(f"unknown mutation ids: {sorted(set(args.ids) - {m.id for m in MUTATIONS})}")
    if args.list:
        for m in todo:
            kind = "equiv" if m.equivalent else "jit" if m.jit else "nojit"
            print(f"{m.id:4} {m.area:8} {kind:6} {m.describe()}")
        areas = sorted({m.area for m in MUTATIONS})
        print(f"{len(MUTATIONS)} mutations: " + ", ".join(f"{a} {sum(m.area == a for m in MUTATIONS)}" for a in areas))
        return 0
    todo = [m for m in todo if not m.equivalent]
    done = read_log(args.log) if args.resume else {}
    if args.retry:
        done = {k: r for k, r in done.items() if r["status"] not in ("survived", "timeout")}
    records = [done[m.key()] for m in todo if m.key() in done]
    todo = [m for m in todo if m.key() not in done]
    if records:
        print(f"resuming: {len(records)} mutations already in {args.log}")

    def log(rec: dict) -> None:
        if args.log is not None:
            with args.log.open("a") as fh:
                fh.write(json.dumps(rec) + "\n")

    with tempfile.TemporaryDirectory(prefix="atvsim-mutation-") as tmp:
        work = Path(tmp) / "repo"
        cache = Path(tmp) / "numba-cache"
        copy_repo(work)
        passed: set[tuple[str, bool]] = set()  # (test, jit) that passed unmutated

        def baseline(tests: list[str], jit: bool) -> None:
            missing = [t for t in tests if (t, jit) not in passed]
            if not missing:
                return
            status, dt, out = run_tests(work, missing, jit, cache)
            print(f"baseline {'jit' if jit else 'nojit':5} {dt:6.1f} s {status:8} {' '.join(missing)}", flush=True)
            if status != "survived":
                print(out[-3000:])
                raise SystemExit("baseline failed: the unmutated tests must pass before a score means anything")
            passed.update((t, jit) for t in missing)
            log({"baseline": missing, "jit": jit, "seconds": round(dt, 1)})

        keep = set(cache.rglob("numba-*"))
        for m in todo:
            stages = [(list(m.tests), m.jit)]
            if m.fallback and not args.first_stage_only:
                stages.append(([t for t in m.fallback if t not in m.tests], True))
            path = work / PKG / m.file
            original = path.read_text()
            stat = path.stat()
            status, total, out, stage_no = "survived", 0.0, "", 0
            for stage_no, (tests, jit) in enumerate(stages, start=1):
                baseline(tests, jit)
                keep |= set(cache.rglob("numba-*"))
                path.write_text(apply(original, m))
                try:
                    status, dt, out = run_tests(work, tests, jit, cache)
                finally:
                    path.write_text(original)
                    os.utime(path, ns=(stat.st_atime_ns, stat.st_mtime_ns))  # the numba cache stays valid
                total += dt
                for d in cache.rglob("numba-*"):  # drop the compiled copies of mutated cores
                    if d.is_dir() and d not in keep:
                        shutil.rmtree(d, ignore_errors=True)
                if status != "survived":
                    break
            detail = first_failure(out) if status in ("killed", "error") else ""
            rec = {"id": m.id, "key": m.key(), "area": m.area, "status": status, "stage": stage_no,
                   "seconds": round(total, 1), "detail": detail, "mutation": m.describe()}
            log(rec)
            records.append(rec)
            print(f"{m.id:4} {m.area:8} {status:8} stage {stage_no} {total:6.1f} s  {m.describe()}", flush=True)
            if detail:
                print(f"       {detail}")
            if args.verbose and status in ("survived", "error"):
                print(out[-4000:])

    report(records)
    return 0


if __name__ == "__main__":
    sys.exit(main())
