"""FMU export (atvsim.interop.fmu) checked by FMPy, an FMI client this project did not write: its model
description passes FMPy's checker, and the FMU run by FMPy gives what atvsim.simulate gives."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import atvsim
from atvsim.cli import main

fmpy = pytest.importorskip("fmpy")
pytest.importorskip("pythonfmu")

from fmpy import read_model_description, simulate_fmu  # noqa: E402
from fmpy.validation import validate_fmu  # noqa: E402

from atvsim.interop.fmu import export_fmu  # noqa: E402

VEH = atvsim.preset("paper-fig5")
#: A wide friction band, m/s: these tests compare two paths or formulations of one model, not the
#: friction limit; on the converged default band (2e-5 m/s) the in-band sliding speeds make
#: accelerations and forces stiff to the last digits the comparisons need (docs/theory.md).
WIDE = 0.02
SCENARIO = str(Path(__file__).resolve().parents[1] / "examples" / "lane-change-servo.toml")
OPTS = atvsim.SolverOptions(method="ros4", rtol=1e-10, atol=1e-12)
H = 0.05


def _table(steps):
    """A right-continuous step profile through (time, value) pairs."""
    t, vals = [], []
    for k, (tk, val) in enumerate(steps):
        if k:
            t.append(tk)
            vals.append(steps[k - 1][1])
        t.append(tk)
        vals.append(val)
    return atvsim.Table(times=tuple(t), values=tuple(vals))


def _at(steps, t):
    return [val for tk, val in steps if tk <= t + 1e-12][-1]


CASES = {
    # speed hold and servo on soft ground: the inputs are a reference speed and a reference angle
    "servo": (lambda sp, al: atvsim.Model(VEH, atvsim.SoftGround(regularisation_speed=WIDE), atvsim.SpeedHold(speed=sp),
                                          atvsim.SteerServo(alpha=al)),
              {"v_ref": [(0.0, 1.0), (2.0, 1.2)], "alpha_ref": [(0.0, 0.0), (1.0, 0.3), (3.0, -0.2)]}),
    # the open-loop vehicle on firm ground: four track forces and the steer moment
    "thrust": (lambda *f: atvsim.Model(VEH, atvsim.FirmGround(regularisation_speed=WIDE), atvsim.ThrustDrive(
        front_left=f[0], front_right=f[1], rear_left=f[2], rear_right=f[3]), atvsim.SteerMoment(moment=f[4])),
        {"F1L": [(0.0, 25.0)], "F1R": [(0.0, 25.0), (2.0, 40.0)], "F2L": [(0.0, 25.0)], "F2R": [(0.0, 25.0)],
         "M": [(0.0, 0.0), (1.0, 8.0), (3.0, -5.0)]}),
}


def _signals(steps, t_end):
    ts = np.arange(0.0, t_end + 1e-9, H)
    return np.array([(t, *(_at(p, t) for p in steps.values())) for t in ts],
                    dtype=[("time", float)] + [(k, float) for k in steps])


def test_model_description_validates_with_units_and_start_values(tmp_path):
    make, steps = CASES["servo"]
    model = make(1.0, 0.0)
    path = export_fmu(model, tmp_path / "servo.fmu", x0={"v1x": 1.0}, options=OPTS, t_end=6.0, dt=H,
                      name="lane change", description="servo and speed hold")
    assert validate_fmu(str(path)) == []  # FMPy's checker (schema, structure, units, InitialUnknowns)
    md = read_model_description(str(path))
    assert md.fmiVersion == "2.0" and md.coSimulation is not None
    assert md.defaultExperiment.stopTime == "6.0" and md.defaultExperiment.stepSize == "0.05"
    byname = {v.name: v for v in md.modelVariables}
    assert [v.name for v in md.modelVariables if v.causality == "input"] == ["v_ref", "alpha_ref"]
    assert float(byname["v_ref"].start) == 1.0 and float(byname["alpha_ref"].start) == 0.0
    assert float(byname["vehicle.m1"].start) == VEH.m1 and byname["vehicle.m1"].unit == "kg"
    assert float(byname["x0.v1x"].start) == 1.0 and float(byname["terrain.eps_steer"].start) == 0.6
    assert float(byname["drive.kp"].start) == 4 * (VEH.m1 + VEH.m2)  # the speed hold's default gain
    assert {v.variability for v in md.modelVariables if v.causality == "parameter"} == {"fixed"}
    no_unit = [v.name for v in md.modelVariables if not v.unit]
    assert no_unit == ["solver.atol"], no_unit  # an absolute tolerance in the units of each state
    units = {u.name: u.baseUnit for u in md.unitDefinitions}
    m_unit = units[byname["M"].unit]
    assert (m_unit.kg, m_unit.m, m_unit.s) == (1, 2, -2)  # N m
    assert byname["w1"].unit == "rad/s" and byname["dv1x"].unit == "m/s2"
    outputs = {v.name for v in md.modelVariables if v.causality == "output"}
    assert {"x1", "y1", "theta1", "alpha", "v1x", "x2", "y2", "M", "F1L", "beta1", "load_margin"} <= outputs


@pytest.mark.parametrize("case", sorted(CASES))
def test_fmu_in_fmpy_equals_simulate(tmp_path, case):
    """Piecewise-constant inputs changing at communication points: FMPy drives the FMU (inputs set at t_k,
    held to t_k+1); simulate runs the same model with step profiles. FMPy reads the outputs after a step and
    before it sets the next inputs, so at an input jump it records the left limit (old inputs) of outputs
    that depend on the inputs directly; simulate's outputs are compared at the left limits t_k^- for that
    (and at every row: the state is continuous)."""
    t_end = 4.0
    make, steps = CASES[case]
    const = make(*(p[0][1] for p in steps.values()))
    path = export_fmu(const, tmp_path / f"{case}.fmu", x0={"v1x": 1.0}, options=OPTS)
    tab_model = make(*(_table(p) for p in steps.values()))
    res = atvsim.simulate(tab_model, t_end, dt=H, options=OPTS, x0={"v1x": 1.0})
    names = [n for n in (*res.state_labels, *res.input_labels, "x2", "y2", "theta2", "dv1x", "dw1", "alpha_acc",
                         "joint_Fx", "joint_Fy", "beta1", "beta2", "R1", "load_margin") if n not in steps]
    r = simulate_fmu(str(path), stop_time=t_end, output_interval=H, input=_signals(steps, t_end), output=names)
    np.testing.assert_allclose(r["time"], res.time, rtol=0, atol=1e-12)
    Y = np.zeros((res.time.size, tab_model.n_state))
    Y[:, list(tab_model.state_index)] = res.states
    left = tab_model.output_table(np.nextafter(res.time, -np.inf), Y)
    worst, jumped = 0.0, 0.0
    for name in names:
        if name in res.state_labels:
            ref = right = res[name]
        elif name in res.input_labels:
            ref, right = left["inputs"][:, res.input_labels.index(name)], res[name]
        else:
            ref, right = left["outputs"][:, res.output_labels.index(name)], res[name]
        finite = np.isfinite(ref)
        assert np.array_equal(finite, np.isfinite(r[name]))  # R1 is infinite while running straight
        scale = max(1.0, float(np.max(np.abs(ref[finite]))))
        err = float(np.max(np.abs(r[name][finite] - ref[finite]))) / scale
        worst = max(worst, err)
        jumped = max(jumped, float(np.max(np.abs(r[name][finite] - right[finite]))) / scale)
        assert err < 1e-6, (name, err)
    assert worst < 1e-8  # measured 3e-11 (servo, soft ground) and 1e-11 (thrust, firm) at rtol 1e-10
    assert jumped > 1e-2  # the right limits differ at the jumps: the comparison sees the input timing


def test_parameters_and_initial_state_apply(tmp_path):
    """FMI parameters set by FMPy before initialisation equal a model changed by Model.with_parameters."""
    model = atvsim.Model(VEH, atvsim.FirmGround(regularisation_speed=WIDE), atvsim.ThrustDrive.equal(100.0), atvsim.SteerMoment(moment=4.0))
    path = export_fmu(model, tmp_path / "p.fmu", x0={"v1x": 1.0}, options=OPTS)
    start = {"vehicle.m1": 90.0, "vehicle.L2H": 0.7, "terrain.mu": 0.5, "x0.v1x": 1.5, "x0.alpha": 0.1}
    out = ["x1", "y1", "theta1", "alpha", "v1x", "w1", "load_margin"]
    r = simulate_fmu(str(path), stop_time=1.0, output_interval=0.1, start_values=start, output=out)
    changed, _ = model.with_parameters({"vehicle.m1": 90.0, "vehicle.L2H": 0.7, "terrain.mu": 0.5})
    res = atvsim.simulate(changed, 1.0, dt=0.1, options=OPTS, x0={"v1x": 1.5, "alpha": 0.1})
    for name in out:
        np.testing.assert_allclose(r[name], res[name], rtol=0, atol=1e-8)
    base = atvsim.simulate(model, 1.0, dt=0.1, options=OPTS, x0={"v1x": 1.5, "alpha": 0.1})
    assert np.max(np.abs(base["y1"] - res["y1"])) > 1e-3  # the parameters matter


def test_terminal_event_stops_the_fmu_where_simulate_stops(tmp_path):
    """A jump of the reference speed lifts a track end off (the default terminal LiftOff event): simulate
    stops there, and the FMU refuses the next step (FMPy ends the run at the same time)."""
    model = atvsim.Model(VEH, atvsim.SoftGround(regularisation_speed=WIDE), atvsim.SpeedHold(speed=1.0), atvsim.SteerServo(alpha=0.3))
    path = export_fmu(model, tmp_path / "lift.fmu", x0={"v1x": 1.0}, options=OPTS)
    steps = {"v_ref": [(0.0, 1.0), (1.0, 1.5)], "alpha_ref": [(0.0, 0.3)]}
    res = atvsim.simulate(model.replace(drive=atvsim.SpeedHold(speed=_table(steps["v_ref"]))), 2.0, dt=H,
                          options=OPTS, x0={"v1x": 1.0})
    assert res.status == "event" and res.time[-1] == pytest.approx(1.0)
    r = simulate_fmu(str(path), stop_time=2.0, output_interval=H, input=_signals(steps, 2.0), output=["v1x"])
    assert r["time"][-1] == pytest.approx(1.0)


def test_cli_export(tmp_path, capsys):
    out = tmp_path / "lc.fmu"
    assert main(["fmu", "export", SCENARIO, "--out", str(out)]) == 0
    md = read_model_description(str(out))
    assert md.modelName == "lane_change_servo" and md.defaultExperiment.stopTime == "12.0"
    assert "ros4" in capsys.readouterr().err  # the scenario's LSODA replaced by a compiled method
    assert main(["fmu", "export", SCENARIO, "--out", str(out)]) == 2
    assert "--force" in capsys.readouterr().err
    assert main(["fmu", "export", SCENARIO, "--out", str(tmp_path / "x.zip")]) == 2
    assert "ends in .fmu" in capsys.readouterr().err
