"""The compiled integrators: agreement with the solve_ivp reference on every example
scenario, convergence orders, dense output, events and failures."""

import math
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from atvsim import ConfigError, LiftOff, PowerDrive, Ramp, Sine, Step, ThrustSplit, preset
from atvsim.model.profiles import Table
from atvsim.sim import compiled as cp
from atvsim.core import controls as C
from atvsim.core import events as ce
from atvsim.core import dynamics as cd
from atvsim.core import integrate as ci
from atvsim.core import state as S
from atvsim.model.drives import SpeedHold, ThrustDrive
from atvsim.model.steering import PrescribedSteer, SteerMoment, SteerServo
from atvsim.model.assembly import model_array
from atvsim.sim.options import DEFAULT_METHOD, FALLBACK_METHOD, METHODS
from atvsim.sim.scenario import load_scenario
from atvsim import ArticulationLimit, Model, SimulationError, Stall, simulate
from atvsim.model.terrain import FirmGround, SoftGround, Terrain, UnitContact

VEH = preset("paper-fig5")
EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
SCENARIOS = sorted(p for p in EXAMPLES.glob("*.toml") if not p.name.startswith("sweep"))
STATES = ("x1_m", "y1_m", "theta1_rad", "alpha_rad", "v1x_m_s", "v1y_m_s", "w1_rad_s")
#: These tests compare integrators, not the friction limit: a wide smoothing band (the former default) keeps
#: the explicit methods at tight tolerances affordable; the converged default (2e-5 m/s) makes the viscous band
#: far stiffer (docs/theory.md, "Convergence of the friction smoothing").
EPS = 0.02
FIRM, SOFT = FirmGround(regularisation_speed=EPS), SoftGround(regularisation_speed=EPS)


def rel_diff(a, b):
    """Largest difference relative to the size of the reference series (at least 1)."""
    return np.max(np.abs(a - b)) / max(1.0, np.max(np.abs(b)))


def test_every_example_scenario_is_covered():
    names = {p.stem for p in SCENARIOS}
    assert {"fig7-ramp-firm", "fig7-ramp-soft", "lane-change-servo", "straight-constant-thrust"} <= names


@pytest.mark.slow
@pytest.mark.parametrize("path", SCENARIOS, ids=lambda p: p.stem)
@pytest.mark.parametrize("method,tol", [("dopri5", 1e-11), ("ros23", 1e-10), ("ros4", 1e-10)])
def test_compiled_agrees_with_solve_ivp_on_examples(path, method, tol):
    import dataclasses

    sc = load_scenario(path)
    model = sc.model(terrain=dataclasses.replace(sc.terrain, regularisation_speed=EPS))
    kw = dict(x0=sc.initial or None, options=sc.options)
    ref = simulate(model, sc.t_end, method="LSODA", rtol=1e-11, atol=1e-12, **kw)
    run = simulate(model, sc.t_end, method=method, rtol=tol, atol=tol * 1e-2, **kw)
    assert run.status == ref.status
    assert run.time.shape == ref.time.shape and np.allclose(run.time, ref.time, atol=1e-9)
    for name in STATES:
        assert rel_diff(run[name], ref[name]) <= 1e-6, (name, rel_diff(run[name], ref[name]))
    assert rel_diff(run["M_Nm"], ref["M_Nm"]) <= 1e-5


@pytest.mark.parametrize("terrain", [FIRM, SOFT], ids=["firm", "soft"])
def test_steer_moment_mode_and_thrust_drive_agree(terrain):
    drive = ThrustDrive(front_left=60.0, front_right=70.0, rear_left=55.0, rear_right=65.0)
    steer = SteerMoment(moment=Sine(amplitude=30.0, period=4.0))
    kw = dict(x0={"v1x": 1.0}, dt=0.1)
    model = Model(VEH, terrain, drive, steer, events=())
    ref = simulate(model, 8.0, method="LSODA", rtol=1e-11, atol=1e-12, **kw)
    run = simulate(model, 8.0, method="dopri5", rtol=1e-11, atol=1e-13, **kw)
    for name in STATES:
        assert rel_diff(run[name], ref[name]) <= 1e-6, name


# ---------------------------------------------------------------- orders of convergence


def smooth_problem():
    """All contact points inside the viscous zone (regularisation speed 5 m/s > every sliding speed):
    the right-hand side is smooth, so the integrators show their classical orders."""
    terrain = FirmGround(regularisation_speed=5.0)
    drive = ThrustDrive(front_left=40.0, front_right=45.0, rear_left=40.0, rear_right=42.0)
    steer = SteerMoment(moment=Sine(amplitude=20.0, period=2.0))
    m = Model(VEH, terrain, drive, steer, events=())
    x0 = m.initial_state({"v1x": 1.0})
    return m.params, m.controls, x0, np.asarray(m.breakpoints)


def final_state(method, h, t_out=None, fixed=True, rtol=1e-6):
    p, c, x0, br = smooth_problem()
    t_out = np.array([2.0]) if t_out is None else t_out
    r = cp.run(p, c, x0, 2.0, t_out, br, method, rtol, rtol * 1e-3, h, 1e300, 10**7, fixed_step=fixed)
    assert int(r["info"][ci.INFO_STATUS]) == ci.STATUS_COMPLETED
    return r["y"]


T_GRID = np.linspace(0.1, 2.0, 20)  # multiples of every step below: outputs fall on step ends


@pytest.mark.parametrize("method,order,hs", [("rk4", 4, (0.02, 0.01, 0.005)), ("dopri5", 5, (0.025, 0.0125)),
                                             ("ros23", 2, (0.01, 0.005, 0.0025)), ("ros4", 4, (0.02, 0.01, 0.005))])
def test_fixed_step_convergence_order(method, order, hs):
    """Slope of log(largest error over 0.1..2 s) against log(step), in each method's asymptotic
    range: larger steps are limited by the fast modes of the viscous contact; dopri5's error
    reaches ~1e-9 at h = 0.0125 s, below which the comparison is no longer clean."""
    exact = final_state("dopri5", 0.0, t_out=T_GRID, fixed=False, rtol=1e-13)
    hs = np.array(hs)
    errs = [np.max(np.abs(final_state(method, h, t_out=T_GRID) - exact)) for h in hs]
    slope = np.polyfit(np.log(hs), np.log(errs), 1)[0]
    assert abs(slope - order) < 0.5, (errs, slope)


@pytest.mark.parametrize("method,hs,least", [("dopri5", (0.2, 0.1, 0.05), 3.8), ("ros4", (0.05, 0.025, 0.0125), 3.3)])
def test_dense_output_between_steps_converges_at_the_methods_order(method, hs, least):
    """Rows between the steps (fixed steps, rows 0.3 or less of a step past a step's end): dopri5's output is of order 4,
    ros4's stage-based extension of order 3 (local error h^4), so both rows' global errors fall as h^4;
    a wrong weight of the extension would show order 1 or 2."""
    exact_t = np.arange(79) * 0.025 + 0.0037  # between the steps of every h below (0.0037 / 0.0125 = 0.3)
    exact = final_state("dopri5", 0.0, t_out=exact_t, fixed=False, rtol=1e-13)
    errs = []
    hs = np.array(hs)
    for h in hs:
        y = final_state(method, h, t_out=exact_t)
        errs.append(np.max(np.abs(y - exact)))
    slope = np.polyfit(np.log(hs), np.log(errs), 1)[0]
    assert slope > least, (errs, slope)


def test_ros4_dense_output_weights_meet_the_order_conditions():
    """The extension's weights against the Rosenbrock order conditions derived here with sympy from the
    method's own tableau (Shampine 1982, in the transformed form of Numerical Recipes sec. 16.6) and the
    fifth stage ``W g5 = gamma h (f(y1) + gamma h f_t)``: with Gamma from the c_ij, the original
    alpha = A Gamma, beta = alpha + Gamma and b(s) = Gamma^T m(s), the conditions of orders 1-3 must hold
    for every s, and m(1) must be the step's own weights (the output meets the next step's start)."""
    import sympy as sp

    from atvsim.core import steppers as st

    R = sp.Rational
    g = R(1, 2)
    A = sp.zeros(5, 5)
    Cm = sp.zeros(5, 5)
    A[1, 0] = R(2)
    A[2, 0] = A[3, 0] = R(48, 25)
    A[2, 1] = A[3, 1] = R(6, 25)
    Cm[1, 0] = R(-8)
    Cm[2, 0], Cm[2, 1] = R(372, 25), R(12, 5)
    Cm[3, 0], Cm[3, 1], Cm[3, 2] = R(-112, 125), R(-54, 125), R(-2, 5)
    b4 = [R(19, 9), R(1, 2), R(25, 108), R(125, 108)]
    for j in range(4):
        A[4, j] = b4[j]  # the fifth stage is evaluated at y1
    # the tableau in the code is this one
    assert (st.G4, st.G4_A21, st.G4_C21, st.G4_B1, st.G4_B4) == (0.5, 2.0, -8.0, 19.0 / 9.0, 125.0 / 108.0)
    Gam = (sp.eye(5) / g - Cm).inv()
    alpha = A * Gam
    beta = alpha + Gam - g * sp.eye(5)  # strictly lower part
    one = sp.ones(5, 1)
    ai = alpha * one
    bp = beta * one
    s = sp.symbols("s")
    m = sp.Matrix([sp.nsimplify(st.G4_M1[i]) * s + sp.nsimplify(st.G4_M2[i]) * s**2
                   + sp.nsimplify(st.G4_M3[i]) * s**3 for i in range(5)])
    b = Gam.T * m
    conditions = [((b.T * one)[0], s), ((b.T * bp)[0], s**2 / 2 - g * s),
                  (sum(b[i] * ai[i] ** 2 for i in range(5)), s**3 / 3),
                  ((b.T * beta * bp)[0], s**3 / 6 - g * s**2 + g**2 * s)]
    for lhs, rhs in conditions:
        assert sp.expand(lhs - rhs) == 0, (lhs, rhs)
    assert list(m.subs(s, 1)) == b4 + [0]
    # and the fourth-order conditions at s = 1 (the step itself), as a check of the conversion above
    b1 = b.subs(s, 1)
    assert sp.simplify(sum(b1[i] * ai[i] ** 3 for i in range(5)) - R(1, 4)) == 0
    # stability on y' = lam y (z = h lam): the step is A-stable with R(-inf) = 1/3 (not L-stable), and the
    # extension stays bounded by 1 on the stiff limit for every s (it is a combination of solved stages)
    z = sp.symbols("z")
    gs = []
    for i in range(5):
        arg = 1 + sum(A[i, j] * gs[j] for j in range(i))
        gs.append(sp.cancel((z * arg + sum(Cm[i, j] * gs[j] for j in range(i))) / (1 / g - z)))
    r_inf = sp.limit(1 + sum(m[i] * gs[i] for i in range(5)), z, -sp.oo)
    assert sp.simplify(r_inf.subs(s, 1) - R(1, 3)) == 0
    assert max(abs(float(r_inf.subs(s, k / 20))) for k in range(21)) <= 1.0


def test_adaptive_error_falls_with_tolerance():
    exact = final_state("dopri5", 0.0, fixed=False, rtol=1e-13)[-1]
    for method in ("dopri5", "ros23", "ros4"):
        e = [np.max(np.abs(final_state(method, 0.0, fixed=False, rtol=tol)[-1] - exact)) for tol in (1e-4, 1e-8)]
        assert e[1] < e[0] / 100, (method, e)


# ---------------------------------------------------------------- events, failures, workspace


def test_lift_off_event_time_matches_reference():
    top = VEH.replace(h1c=0.6, h2c=0.6, hH=0.6)
    model = Model(top, FirmGround(mu=0.9), SpeedHold(speed=Ramp(start=0.5, stop=4.0, duration=4.0)),
                  PrescribedSteer(alpha=0.7))
    ref = simulate(model, 10.0, x0=dict(v1x=0.5), rtol=1e-10, atol=1e-12)
    for method in ("dopri5", "ros23", "ros4"):
        run = simulate(model, 10.0, x0=dict(v1x=0.5), method=method, rtol=1e-10, atol=1e-12)
        assert run.status == "event" and run.events[0].name == "lift-off"
        assert run.events[0].time == pytest.approx(ref.events[0].time, abs=1e-6)
        assert run["load_margin"][-1] == pytest.approx(0.0, abs=1e-6)


def test_articulation_limit_and_stall_in_compiled_path():
    res = simulate(Model(VEH, FIRM, SpeedHold(speed=1.0), SteerMoment(moment=40.0), events=(ArticulationLimit(limit=0.5),)), 10.0, method="dopri5")
    ref = simulate(Model(VEH, FIRM, SpeedHold(speed=1.0), SteerMoment(moment=40.0), events=(ArticulationLimit(limit=0.5),)), 10.0, rtol=1e-9, atol=1e-11)
    assert res.status == "event" and res.events[0].name == "articulation-limit"
    assert abs(res["alpha_rad"][-1]) == pytest.approx(0.5, abs=1e-6)
    assert res.events[0].time == pytest.approx(ref.events[0].time, abs=1e-4)
    stall = simulate(Model(VEH, FirmGround(), ThrustDrive.equal(0.0), PrescribedSteer(alpha=0.2), events=(Stall(speed=0.05),)), 10.0, method="ros23", x0=dict(v1x=1.0))
    assert stall.status == "event" and stall.events[0].name == "stall"
    # a non-terminal event is recorded and the run goes on
    go = simulate(Model(VEH, FIRM, SpeedHold(speed=1.0), SteerMoment(moment=40.0), events=(ArticulationLimit(limit=0.5, terminal=False),)), 3.0, method="dopri5")
    assert go.status == "completed" and go.events and not go.events[0].terminal


def test_failures_name_the_time_and_step():
    with pytest.raises(SimulationError, match=r"failed at t = .* \(step .* s\): too many steps"):
        simulate(Model(VEH, FIRM, SpeedHold(speed=1.0), PrescribedSteer(alpha=0.3)), 5.0, method="dopri5", max_steps=5)
    res = simulate(Model(VEH, FIRM, SpeedHold(speed=1.0), PrescribedSteer(alpha=0.3)), 5.0, method="dopri5", max_steps=5, raise_on_failure=False)
    assert not res.success and res.status == "failed" and res.time[-1] < 5.0


def test_compiled_methods_reject_user_terrain_and_bad_settings():
    class Viscous(Terrain):
        def unit_forces(self, contact: UnitContact, vx, vy, w, Mx, My):
            return -10 * vx, -10 * vy, -1 * w

    with pytest.raises(ConfigError, match="built-in terrain"):
        simulate(Model(VEH, Viscous(), SpeedHold(speed=1.0), PrescribedSteer(alpha=0.3)), 1.0, method="ros23")
    with pytest.raises(ConfigError, match="built-in terrain"):
        simulate(Model(VEH, Viscous(), SpeedHold(speed=1.0), PrescribedSteer(alpha=0.3)), 1.0, method=DEFAULT_METHOD)
    # without a method named, such a model runs on the fallback: the same run as LSODA named
    user = Model(VEH, Viscous(), SpeedHold(speed=1.0), PrescribedSteer(alpha=0.3))
    assert METHODS[DEFAULT_METHOD].backend == "compiled" and FALLBACK_METHOD == "LSODA"
    default, lsoda = simulate(user, 1.0), simulate(user, 1.0, method="LSODA")
    assert default.nfev == lsoda.nfev and np.array_equal(default["v1x"], lsoda["v1x"])
    with pytest.raises(ConfigError, match="method = 'rk5'"):
        simulate(Model(VEH, FirmGround(), SpeedHold(speed=1.0), PrescribedSteer(alpha=0.3)), 1.0, method="rk5")
    with pytest.raises(ConfigError, match="max_steps"):
        simulate(Model(VEH, FirmGround(), SpeedHold(speed=1.0), PrescribedSteer(alpha=0.3)), 1.0, method="rk4", max_steps=0)


def test_workspace_rhs_equals_allocating_rhs():
    """The allocation-free right-hand side of the compiled loop is the same function as
    :func:`atvsim.core.dynamics.rhs` (which the Kane's-method test checks)."""
    rng = np.random.default_rng(3)
    for terrain in (FirmGround(), SoftGround()):
        p = model_array(VEH, terrain)
        for _ in range(50):
            x = np.zeros(S.N_STATE)
            x[S.ALPHA], x[S.V1X], x[S.V1Y] = rng.uniform(-0.8, 0.8), rng.uniform(-1, 3), rng.uniform(-0.3, 0.3)
            x[S.W1], x[S.DALPHA] = rng.uniform(-1, 1), rng.uniform(-0.5, 0.5)
            u = rng.normal(0, 80, S.N_INPUT)
            for mode in (S.MODE_MOMENT, S.MODE_PRESCRIBED):
                dx1, z1 = np.zeros(S.N_STATE), np.zeros(S.N_UNKNOWN)
                dx2, z2 = np.zeros(S.N_STATE), np.zeros(S.N_UNKNOWN)
                cd.rhs.py_func(p, x, u, mode, dx1, z1)
                cd.rhs_ws(p, x, u, mode, dx2, z2, np.empty(C.RHS_WORKSPACE))
                assert np.allclose(dx1, dx2, rtol=1e-12, atol=1e-12)
                assert np.allclose(z1, z2, rtol=1e-12, atol=1e-9)


DRIVES = [
    ThrustDrive(front_left=Table(times=(0.0, 2.0, 2.0, 5.0), values=(10.0, 30.0, 20.0, 40.0)), front_right=15.0,
                rear_left=Sine(amplitude=5.0, period=2.0, offset=20.0), rear_right=Ramp(start=0.0, stop=9.0, duration=4.0)),
    SpeedHold(speed=Table(times=(0.0, 2.0, 2.0, 5.0), values=(0.5, 1.5, 1.0, 2.0)), kp=300.0, ki=50.0,
              max_thrust=400.0, split=ThrustSplit(front_share=0.7, differential=0.3)),
    PowerDrive(power=Ramp(start=10.0, stop=80.0, duration=3.0), min_speed=0.2, max_thrust=150.0,
               split=ThrustSplit(front_share=0.4, differential=-0.2)),
]
STEERS = [PrescribedSteer(alpha=Sine(amplitude=0.3, period=3.0, offset=0.1)),
          SteerServo(alpha=Ramp(start=0.0, stop=0.9, duration=3.0), max_moment=250.0, max_angle=0.5),
          SteerMoment(moment=Ramp(start=-5.0, stop=20.0, duration=2.0, t0=1.0))]
EVENTS = (LiftOff(threshold=0.1), ArticulationLimit(limit=0.6), Stall(speed=0.2, after=1.0))


def _expected_inputs(drive, steer, t, x):
    """The laws written out by hand from the docstrings (an independent statement of each)."""
    if isinstance(drive, ThrustDrive):
        thrusts = [float(getattr(drive, k).value(t)) for k in ("front_left", "front_right", "rear_left", "rear_right")]
    else:
        if isinstance(drive, SpeedHold):
            kp, ki = drive.gains(VEH)
            total = kp * (drive.speed.value(t) - x[S.V1X]) + ki * x[S.SPEED_ERROR_INTEGRAL]
            total += drive.feedforward_thrust(VEH, FirmGround(), 9.80665)
            total = min(max(total, -drive.max_thrust), drive.max_thrust)
        else:
            total = min(drive.power.value(t) / max(x[S.V1X], drive.min_speed), drive.max_thrust)
        f, d = total * drive.split.front_share, drive.split.differential
        r = total - f
        thrusts = [f * (1 - d) / 2, f * (1 + d) / 2, r * (1 - d) / 2, r * (1 + d) / 2]
    if isinstance(steer, SteerServo):
        ref, dref = steer.alpha.value(t), steer.alpha.rate(t)
        if abs(ref) >= steer.max_angle:
            ref, dref = math.copysign(steer.max_angle, ref), 0.0
        m = steer.kp * (ref - x[S.ALPHA]) + steer.kd * (dref - x[S.DALPHA])
        return thrusts, min(max(m, -steer.max_moment), steer.max_moment), 0.0
    if isinstance(steer, SteerMoment):
        return thrusts, steer.moment.value(t), 0.0
    return thrusts, 0.0, steer.alpha.acceleration(t)


@pytest.mark.parametrize("drive", DRIVES, ids=["thrust", "speed-hold", "power"])
@pytest.mark.parametrize("steer", STEERS, ids=["prescribed", "servo", "moment"])
def test_python_and_compiled_paths_give_the_same_inputs_bit_for_bit(drive, steer):
    """The Python path (compiled entry points called from Python) and the compiled code (the same
    functions run as plain Python here, inlined in the integrators there) give identical inputs,
    effective states and event values; both equal the laws written out by hand."""
    model = Model(VEH, FirmGround(), drive, steer, events=EVENTS)
    p, c = model.params, model.controls
    rng = np.random.default_rng(5)
    for t in [0.0, 1.0, 2.0, 2.5, 4.99, 7.0, *rng.uniform(0, 6, 10)]:
        x = rng.normal(0, 0.5, S.N_STATE)
        x[S.V1X] = abs(x[S.V1X]) + 0.05
        xe, u = np.empty(S.N_STATE), np.empty(S.N_INPUT)
        rate = C.eval_inputs(p, c, float(t), x, xe, u)  # compiled
        xe_py, u_py = np.empty(S.N_STATE), np.empty(S.N_INPUT)
        C.effective_state(c, float(t), x, xe_py)  # the same source, as plain Python
        rate_py = C.inputs(p, c, float(t), xe_py, u_py)
        assert np.array_equal(xe, xe_py) and np.array_equal(u, u_py) and rate == rate_py
        thrusts, moment, ddalpha = _expected_inputs(drive, steer, float(t), xe)
        assert u[[S.T1L, S.T1R, S.T2L, S.T2R]] == pytest.approx(thrusts, rel=1e-13, abs=1e-12)
        assert u[S.STEER_MOMENT] == pytest.approx(moment, rel=1e-13, abs=1e-12)
        assert u[S.DDALPHA] == pytest.approx(ddalpha, rel=1e-13, abs=1e-12)
        z, dx = np.empty(S.N_UNKNOWN), np.empty(S.N_STATE)
        assert C.eval_rhs(p, c, float(t), x, xe, u, z, dx)
        ev = np.full(C.N_EVENTS, np.nan)
        ce.event_values(p, c, float(t), xe, u, z, ev)  # compiled
        ev_py = [ce.event_value(p, c, k, float(t), xe, u, z) for k in range(C.N_EVENTS)]
        assert np.array_equal(ev, ev_py)
        # the events written out by hand
        assert ev[C.EVENT_ARTICULATION_LIMIT] == 0.6 - abs(xe[S.ALPHA])
        assert ev[C.EVENT_STALL] == (1.0 if t < 1.0 else xe[S.V1X] - 0.2)
        assert ev[C.EVENT_LIFT_OFF] == pytest.approx(model.evaluate(float(t), x).load_margin - 0.1, abs=1e-12)
    if isinstance(steer, PrescribedSteer):  # alpha and its rate come from the profile
        assert xe[S.ALPHA] == steer.alpha.value(float(t)) and xe[S.DALPHA] == steer.alpha.rate(float(t))


def test_profiles_evaluate_the_core_law():
    """Profile.value/rate/acceleration from Python are the core's profile_at; checked against closed forms."""
    t = np.array([-1.0, 0.0, 0.5, 1.0, 2.0, 2.5, 3.0, 10.0])
    ramp = Ramp(start=1.0, stop=3.0, duration=2.0, t0=1.0)
    assert ramp.value(t) == pytest.approx(np.clip(1.0 + (t - 1.0), 1.0, 3.0))
    assert ramp.rate(t) == pytest.approx(np.where((t >= 1.0) & (t < 3.0), 1.0, 0.0))
    sine = Sine(amplitude=2.0, period=4.0, offset=0.5, phase=0.3)
    w = 2 * np.pi / 4.0
    assert sine.value(t) == pytest.approx(0.5 + 2.0 * np.sin(w * t + 0.3), rel=1e-14)
    assert sine.rate(t) == pytest.approx(2.0 * w * np.cos(w * t + 0.3), rel=1e-14)
    assert sine.acceleration(t) == pytest.approx(-2.0 * w * w * np.sin(w * t + 0.3), rel=1e-14)
    step = Step(time=2.0, before=-1.0, after=4.0)
    assert step.value(t).tolist() == [-1.0, -1.0, -1.0, -1.0, 4.0, 4.0, 4.0, 4.0]  # right-continuous
    assert isinstance(step.value(2.0), float) and step.value(2.0) == 4.0


def test_lu_solves_like_lapack_and_reports_singular_matrices():
    """The one LU of the core (dynamics and Rosenbrock steppers) against numpy's LAPACK solve."""
    from atvsim.core.linalg import lu_factor, lu_solve

    rng = np.random.default_rng(11)
    for n in (2, 3, 6, 9):
        for _ in range(20):
            A = rng.normal(size=(n, n))
            A[0, 0] = 0.0  # forces a row exchange
            b = rng.normal(size=n)
            o = int(rng.integers(0, 4))  # the matrix at an offset in a flat scratch array
            LU, piv, y = np.concatenate([rng.normal(size=o), A.ravel()]), np.zeros(n + 2), b.copy()
            assert lu_factor(LU, o, piv, 2, n)
            lu_solve(LU, o, piv, 2, y, n)
            assert np.allclose(y, np.linalg.solve(A, b), rtol=1e-10, atol=1e-12)
    S2 = np.array([1.0, 2.0, 2.0, 4.0])
    assert not lu_factor(S2.copy(), 0, np.zeros(2), 0, 2)
    assert not lu_factor(np.array([np.nan, 1.0, 1.0, 1.0]), 0, np.zeros(2), 0, 2)


@pytest.mark.parametrize("method", ["LSODA", "ros4"])
def test_last_output_row_is_at_t_end(method):
    """3 x 1.3 s rounds above 3.9 s: the last output time is still t_end."""
    res = simulate(Model(VEH, FirmGround(), SpeedHold(speed=1.0), PrescribedSteer(alpha=0.3), events=()), 3.9, dt=1.3,
                   method=method)
    assert res.time[-1] == 3.9 and np.allclose(res.time, [0.0, 1.3, 2.6, 3.9], rtol=0, atol=1e-12)


def test_compiled_entry_points_load_from_the_disk_cache():
    """A fresh interpreter runs every method and a batch without compiling (numba ``cache=True``)."""
    import subprocess
    import sys

    code = """
import numpy as np
from atvsim import FirmGround, METHODS, Model, PrescribedSteer, SpeedHold, preset, simulate_batch
from atvsim.core import integrate as ci
from atvsim.sim import compiled as cp
veh, drive, steer = preset("paper-fig5"), SpeedHold(speed=1.0), PrescribedSteer(alpha=0.3)
m = Model(veh, FirmGround(regularisation_speed=0.02), drive, steer, events=())
for method in (name for name, info in METHODS.items() if info.backend == "compiled"):
    cp.run(m.params, m.controls, m.initial_state(), 0.5, np.array([0.5]), np.zeros(0), method, 1e-6, 1e-8,
           1e-3 if method == "rk4" else 0.0, 1e300, 10**6)
simulate_batch(m, 0.5, vary={"vehicle.m1": [veh.m1]}, method="ros4")
fns = [ci.integrate_rk4, ci.integrate_dopri5, ci.integrate_ros23, ci.integrate_ros4]
print(sum(len(f.stats.cache_misses) for f in fns), sum(len(f.stats.cache_hits) for f in fns))
"""
    exec(code, {})  # here first: fills the cache if this session has not yet
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr
    assert r.stdout.split() == ["0", "4"], r.stdout + r.stderr  # no miss, four entry points loaded (the batch
    # runs ros4's single-run entry point on threads)
    assert "Cannot cache" not in r.stderr, r.stderr


@pytest.mark.slow
def test_compile_progress_lines_on_a_cache_miss_and_silent_on_a_hit(tmp_path):
    """The progress lines on stderr: an entry point that compiles (an empty cache folder) says so
    when it starts, naming itself and the folder, and when it is done, with its time; a run that
    loads it from the cache prints nothing. (A small core function, compiled for two signatures:
    two entry-point compilations, so two pairs of lines.)"""
    from atvsim.core._cache import COMPILE_DONE, COMPILE_NOTICE

    code = ("import numpy as np\nfrom atvsim.core import outputs as co\n"
            "row = np.zeros(7)\nco._unit_outputs(row, 0, 1.0, 0.1, 0.2, 0.0, 0.0, 3.0, 4.0, 0.5)\n"
            "co._unit_outputs(np.zeros(9), 1, 1, 0.1, 0.2, 0.0, 0.0, 3.0, 4.0, 0.5)\nprint(row[0], row[1])\n")
    env = dict(os.environ, ATVSIM_CACHE_DIR=str(tmp_path))
    env.pop("ATVSIM_DISABLE_JIT", None)
    start = COMPILE_NOTICE.split("{folder}")[0].format(name="outputs._unit_outputs") + str(tmp_path) + ": "
    done = COMPILE_DONE.split("{seconds")[0].format(name="outputs._unit_outputs")
    cold = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env, timeout=600)
    assert cold.returncode == 0, cold.stderr
    assert cold.stdout.split() == ["3.0", "4.0"]
    lines = cold.stderr.splitlines()
    assert sum(ln.startswith(start) and ln.endswith(") ...") for ln in lines) == 2, cold.stderr
    ends = [ln for ln in lines if ln.startswith(done)]
    assert len(ends) == 2 and all(float(ln[len(done):].split()[0]) > 0 for ln in ends), cold.stderr
    assert any(f.suffix == ".nbi" for f in tmp_path.iterdir())  # cached in the folder named
    warm = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env, timeout=600)
    assert warm.returncode == 0 and warm.stdout == cold.stdout
    assert "atvsim: compil" not in warm.stderr, warm.stderr


@pytest.mark.slow
def test_other_numba_code_compiles_after_importing_atvsim():
    """The compile listener of atvsim ignores functions it does not own, including those numba
    makes without a module (a jitclass property's getter has ``__module__`` None); it used to raise
    AttributeError there, breaking numba code such as numbalsoda's in the same process."""
    code = """
import atvsim
import numba
from numba.experimental import jitclass

@jitclass([("a", numba.float64)])
class Box:
    def __init__(self, a):
        self.a = a

    @property
    def twice(self):
        return 2.0 * self.a

@numba.njit
def use(b):
    return b.twice

print(use(Box(1.5)))
"""
    env = dict(os.environ)
    env.pop("ATVSIM_DISABLE_JIT", None)
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env, timeout=600)
    assert r.returncode == 0, r.stderr
    assert r.stdout.strip() == "3.0"
    assert "atvsim: compil" not in r.stderr  # none of atvsim's own entry points compiled for it


def test_stack_array_is_scratch_of_a_constant_size_and_rejects_a_variable_one():
    numba = pytest.importorskip("numba")
    from atvsim.core._jit import DISABLED, stack_array

    if DISABLED:
        pytest.skip("ATVSIM_DISABLE_JIT is set")

    @numba.njit
    def squares(m):
        buf = stack_array(40)
        for i in range(m):
            buf[i] = i * i
        t = 0.0
        for i in range(m):
            t += buf[i]
        return t, buf.shape[0]

    assert squares(40) == (sum(i * i for i in range(40)), 40)
    assert stack_array(7).shape == (7,)  # from Python: np.empty

    @numba.njit
    def variable(m):
        return stack_array(m)[0]

    with pytest.raises(numba.core.errors.TypingError, match="compile-time integer constant"):
        variable(3)


def test_jacobian_skips_df_dt_only_where_the_right_hand_side_does_not_move():
    """`steppers.same_inputs` lets the Jacobian set df/dt = 0 without an evaluation. Where it says so,
    the two evaluations it replaces are equal bit for bit (checked here with the full right-hand side);
    during a ramp, with a sine, or with steering states (hydraulic) it must not say so."""
    from atvsim import Cylinders, HydraulicSteer
    from atvsim.core import steppers as st

    def rhs(m, t, x):
        n = x.shape[0]
        xe, u, z, dx = np.empty(n), np.empty(S.N_INPUT), np.empty(S.N_UNKNOWN), np.empty(n)
        C.eval_rhs(m.params, m.controls, t, x, xe, u, z, dx)
        return dx

    ramp = Model(VEH, FIRM, SpeedHold(speed=1.0), PrescribedSteer(alpha=Ramp(start=0.2, stop=0.6, duration=4.0)))
    sine = Model(VEH, FIRM, SpeedHold(speed=1.0), PrescribedSteer(alpha=Sine(amplitude=0.2, period=4.0)))
    hyd = Model(VEH, FIRM, SpeedHold(speed=1.0),
                HydraulicSteer(cylinders=Cylinders.preset("bv206-class"), opening=0.0))
    cases = [(ramp, 6.0, True), (ramp, 2.0, False), (sine, 6.0, False), (hyd, 6.0, False)]
    for m, t, expect in cases:
        x = m.initial_state({"v1x": 1.0, "v1y": 0.05, "w1": 0.3})
        n = x.shape[0]
        dt = 1e-7 * max(1.0, t)
        got = st.same_inputs(m.params, m.controls, t, t + dt, math.inf, x, np.empty(n), np.empty(n))
        assert got is expect, (m.steer, t)
        same = np.array_equal(rhs(m, t, x), rhs(m, t + dt, x))
        assert same or not got  # never claimed where the evaluations differ
        if m is ramp:
            assert same is expect  # and, for the ramp, claimed exactly where they are equal
