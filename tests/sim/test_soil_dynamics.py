"""Terramechanics in the dynamics: belt-driven tracks on soil (SoilGround, belt and torque drives, steady turns).

References independent of the code under test: Wong's closed form of the Janosi-Hanamoto
thrust and Bekker's sinkage and compaction resistance (written out here), scipy root finding,
the soft-ground Coulomb model of `atvsim.core.ground` (K -> 0 limit), conservation of energy
(kinetic energy from the states against the integrated powers), mirror symmetry, and the
steady-state solver against the time integration (and back).
"""

import math

import numpy as np
import pandas as pd
import pytest
from scipy import integrate, optimize

from atvsim import (ConfigError, FirmGround, Model, PrescribedSteer, Ramp, Slope, SoftGround, SoilGround, SpeedHold,
                    SprocketTorqueDrive, Table, ThrustDrive, TrackSpeedDrive, preset, simulate)
from atvsim.analysis.drawbar import drawbar_curve
from atvsim.analysis.steadybelt import BeltRule, parse_belt_rule
from atvsim.analysis.steady import SOIL_STEADY_COLUMNS, STEADY_COLUMNS, skid_comparison, steady_sweep, steady_turn
from atvsim.core import dynamics as cd
from atvsim.core import outputs as co
from atvsim.core import params as P
from atvsim.core import state as S
from atvsim.model.soil import Soil, load_soil
from atvsim.model.assembly import model_array

VEH = preset("paper-fig5")
G = 9.80665
SAND = SoilGround(soil="dry-sand")
SOILS3 = ("dry-sand", "lete-sand", "clayey-soil")
TAGS = ("1L", "1R", "2L", "2R")


def wong_thrust(soil, W, i, b, L):
    """Janosi-Hanamoto thrust of one track, uniform pressure (Wong, Theory of Ground Vehicles, ch. 2)."""
    si = soil.si()
    return (b * L * si.c + W * si.tan_phi) * (1 - si.K / (i * L) * (1 - math.exp(-i * L / si.K)))


def bekker(soil, W, b, L):
    """(sinkage z0, compaction resistance R_c) of one track, Bekker: p = k z^n, R_c = b k z0^(n+1) / (n+1)."""
    si = soil.si()
    k = si.k_c / b + si.k_phi
    z0 = (W / (b * L) / k) ** (1 / si.n)
    return z0, b * k * z0 ** (si.n + 1) / (si.n + 1)


# ------------------------------------------------------------------------------------------ straight running
@pytest.mark.parametrize("name", SOILS3)
def test_straight_steady_running_settles_on_the_closed_form_slip(name):
    """Free straight running: each track's thrust balances its own compaction resistance (Wong, Bekker)."""
    soil = load_soil(name)
    b, L, W = VEH.b1, VEH.L1, 0.5 * VEH.m1 * G
    z0, rc = bekker(soil, W, b, L)
    i_ref = optimize.brentq(lambda i: wong_thrust(soil, W, i, b, L) - rc, 1e-9, 0.99, xtol=1e-15)
    st = steady_turn(VEH, SoilGround(soil=name, ruts="fresh"), 0.0, 1.0)  # every track on fresh soil
    assert st.converged and st.reason == ""
    for k in range(4):
        assert st.slips[k] == pytest.approx(i_ref, rel=1e-7)
        assert st.thrusts[k] == pytest.approx(rc, rel=1e-7)
        assert st.sinkages[k] == pytest.approx(z0, rel=1e-9)
        assert st.belt_speeds[k] == pytest.approx(1.0 / (1.0 - i_ref), rel=1e-7)
        assert st.sprocket_torques[k] == pytest.approx(VEH.rs1 * rc, rel=1e-7)
    assert st.power == pytest.approx(4 * rc / (1 - i_ref), rel=1e-7)  # sum F vt
    assert st.compaction_power == pytest.approx(4 * rc * 1.0, rel=1e-9)


def test_uphill_time_run_settles_on_the_closed_form_slip_and_efficiency():
    """Climbing a grade at constant belt speed: 4 F(i) = (m1 + m2) g sin(a) + 4 R_c(m g cos(a) / 2).

    The weight's downhill part is the drawbar load: the tractive efficiency is (DP / F) (1 - i).
    """
    soil = load_soil("dry-sand")
    a = 0.15
    b, L = VEH.b1, VEH.L1
    W = 0.5 * VEH.m1 * G * math.cos(a)
    _, rc = bekker(soil, W, b, L)
    load = 0.25 * (VEH.m1 + VEH.m2) * G * math.sin(a)
    i_ref = optimize.brentq(lambda i: wong_thrust(soil, W, i, b, L) - rc - load, 1e-9, 0.99, xtol=1e-15)
    model = Model(VEH, SoilGround(soil="dry-sand", ruts="fresh"), TrackSpeedDrive.equal(1.2),
                  PrescribedSteer(alpha=0.0), slope=Slope(angle=a, fall_heading=math.pi))
    res = simulate(model, 15.0, method="ros4", dt=5.0, rtol=1e-10, atol=1e-12, x0={"v1x": 1.0})
    assert res.status == "completed"
    for t in TAGS:
        assert res[f"slip_{t}"][-1] == pytest.approx(i_ref, rel=1e-6)
        assert res[f"thrust_{t}"][-1] == pytest.approx(rc + load, rel=1e-6)
        assert res[f"compaction_{t}"][-1] == pytest.approx(rc, rel=1e-9)
    assert res["v1x"][-1] == pytest.approx(1.2 * (1 - i_ref), rel=1e-6)
    assert res["drawbar_pull"][-1] == pytest.approx(4 * load, rel=1e-6)
    assert res["tractive_efficiency"][-1] == pytest.approx(load / (rc + load) * (1 - i_ref), rel=1e-6)


def test_zero_slip_gives_zero_thrust_and_a_vehicle_at_rest_no_nan():
    m = Model(VEH, SAND, TrackSpeedDrive.equal(1.0), PrescribedSteer(alpha=0.0))
    out = m.output_table(np.zeros(1), m.initial_state({"v1x": 1.0}).reshape(1, -1))
    o = dict(zip((*co.OUTPUT_NAMES, *m.extra_outputs), out["outputs"][0]))
    for t in TAGS:
        assert o[f"slip_{t}"] == 0.0 and o[f"thrust_{t}"] == 0.0
    assert o["sliding_power"] == 0.0
    rest = Model(VEH, SAND, TrackSpeedDrive.equal(0.0), PrescribedSteer(alpha=0.3))
    res = simulate(rest, 1.0, method="ros4", dt=0.5)
    assert res.status == "completed" and np.isfinite(res.states).all()
    soil_cols = [res.output_labels.index(n) for n in rest.extra_outputs]
    assert np.isfinite(res.outputs[:, soil_cols]).all()  # (R1, R2 are infinite at rest by convention)
    assert np.allclose(res["v1x"], 0.0) and np.allclose(res["slip_1L"], 0.0)


# ------------------------------------------------------------------------------------------ Coulomb limit
def test_k_to_zero_in_a_turn_converges_to_the_coulomb_model_at_first_order():
    """c = 0, tan(phi) = mu, K -> 0, belts at the track lines' speeds (pure lateral sliding), linear pressure:
    the unit's ground basis (9 numbers, both units) tends to the soft-ground model's lateral Coulomb
    resistance with the same load model; the error halves with K."""
    mu = 0.55
    x = np.zeros(S.N_STATE)
    x[S.ALPHA], x[S.V1X], x[S.V1Y], x[S.W1], x[S.DALPHA] = 0.5, 1.0, -0.04, 0.45, 0.05
    v2x, _, w2 = cd.rear_velocity(1.0, -0.04, 0.45, 0.5, 0.05, VEH.L1H, VEH.L2H)
    hb = 0.5 * VEH.B
    u = np.zeros(S.N_INPUT)
    u[S.VT1L:S.VT1L + 4] = (1.0 - 0.45 * hb, 1.0 + 0.45 * hb, v2x - w2 * hb, v2x + w2 * hb)
    soft = model_array(VEH, SoftGround(eps_steer=mu, eps_long=0.0, regularisation_speed=1e-9))
    ref = np.empty(cd.N_BASIS)
    cd.fill_basis(soft, x, u, ref)
    errs = []
    for K in (4e-4, 2e-4, 1e-4, 5e-5):
        soil = Soil(n=1.0, k_c=0.0, k_phi=1000.0, c=0.0, phi=math.degrees(math.atan(mu)), K=K)
        p = model_array(VEH, SoilGround(soil=soil, pressure="linear", order=32)).copy()
        p[[P.COMPACTION_R0_1, P.COMPACTION_SLOPE1, P.COMPACTION_R0_2, P.COMPACTION_SLOPE2]] = 0.0  # shear only
        got = np.empty(cd.N_BASIS)
        cd.fill_basis(p, x, u, got)
        scale = np.abs(ref[:18]).max()
        errs.append(np.abs(got[:18] - ref[:18]).max() / scale)
    orders = [math.log2(errs[k] / errs[k + 1]) for k in range(3)]
    assert errs[-1] < 5e-3
    for q in orders:
        assert 0.8 < q < 1.2, (errs, orders)


# ------------------------------------------------------------------------------------------ symmetry
def test_mirror_alpha_swaps_left_and_right():
    vt = Table(times=(0.0, 3.0), values=(0.9, 1.15))
    ramp = Ramp(start=0.1, stop=0.6, duration=4.0)
    neg = Ramp(start=-0.1, stop=-0.6, duration=4.0)
    runs = []
    for steer, (l, r) in ((ramp, (vt, 1.05)), (neg, (1.05, vt))):
        m = Model(VEH, SoilGround(soil="lete-sand", pressure="linear"),
                  TrackSpeedDrive(front_left=l, front_right=r, rear_left=l, rear_right=r), PrescribedSteer(alpha=steer))
        runs.append(simulate(m, 6.0, method="ros4", dt=0.5, rtol=1e-10, atol=1e-12, x0={"v1x": 1.0}))
    a, b = runs
    for name in ("x1", "v1x", "x2"):
        assert np.allclose(a[name], b[name], rtol=1e-7, atol=1e-9)
    for name in ("y1", "v1y", "w1", "theta1", "alpha", "M"):
        assert np.allclose(a[name], -b[name], rtol=1e-7, atol=1e-9)
    for q in ("slip", "thrust", "sinkage", "sprocket_power"):
        for k in (1, 2):
            assert np.allclose(a[f"{q}_{k}L"], b[f"{q}_{k}R"], rtol=1e-7, atol=1e-9)
            assert np.allclose(a[f"{q}_{k}R"], b[f"{q}_{k}L"], rtol=1e-7, atol=1e-9)


# ------------------------------------------------------------------------------------------ energy
def _kinetic(res, belts=False):
    e = (0.5 * VEH.m1 * (res["v1x"] ** 2 + res["v1y"] ** 2) + 0.5 * VEH.I1z * res["w1"] ** 2
         + 0.5 * VEH.m2 * (res["v2x"] ** 2 + res["v2y"] ** 2) + 0.5 * VEH.I2z * res["w2"] ** 2)
    if belts:
        e = e + sum(0.5 * VEH.Jt1 / VEH.rs1 ** 2 * res[f"vt_{t}"] ** 2 for t in TAGS)
    return e


def _piecewise_simpson(t, y, cuts):
    edges = [t[0], *cuts, t[-1]]
    total = 0.0
    for a, b in zip(edges[:-1], edges[1:]):
        i, j = np.searchsorted(t, a - 1e-9), np.searchsorted(t, b - 1e-9)
        total += integrate.simpson(y[i:j + 1], x=t[i:j + 1])
    return total


@pytest.mark.parametrize("torque", [False, True], ids=["belt-speeds", "sprocket-torques"])
def test_power_balance_over_a_time_run(torque):
    """Sprocket power + steering power = sliding dissipation + compaction + d(kinetic energy)/dt, integrated.

    The kinetic energy comes from the states (hulls, and the belts' J v_t^2 / (2 r^2) for torque
    drives); the powers from the outputs; Simpson's rule between the inputs' kinks, from t = 1 s
    (after the start-up transient of a few ms) to the end of a run through a steering ramp.
    """
    steer = PrescribedSteer(alpha=Ramp(start=math.pi / 12, stop=math.pi / 4, duration=15.0))
    if torque:
        drive = SprocketTorqueDrive(front_left=Table(times=(0.0, 5.0, 12.0), values=(8.0, 3.0, 4.0)), front_right=5.0,
                                    rear_left=6.0, rear_right=Table(times=(0.0, 6.0), values=(2.0, 5.0)))
        cuts = [5.0, 6.0]
    else:
        a = Table(times=(0.0, 4.0, 8.0), values=(0.5, 1.4, 1.1))
        b = Table(times=(0.0, 4.0, 8.0), values=(0.55, 1.3, 1.2))
        drive = TrackSpeedDrive(front_left=a, front_right=b, rear_left=a, rear_right=b)
        cuts = [4.0, 8.0]
    res = simulate(Model(VEH, SAND, drive, steer), 12.0, method="ros4", dt=0.005, rtol=1e-10, atol=1e-12,
                   x0={"v1x": 0.5})
    assert res.status == "completed"
    keep = res.time >= 1.0 - 1e-9
    t = res.time[keep]
    net = (res["sprocket_power"] + res["M"] * res["alpha_rate"] - res["sliding_power"] - res["compaction_power"])[keep]
    e = _kinetic(res, belts=torque)[keep]
    work = _piecewise_simpson(t, net, cuts)
    scale = _piecewise_simpson(t, np.abs(res["sprocket_power"][keep]), cuts)
    assert abs(e[-1] - e[0]) > 0.02 * scale  # the run accelerates: the balance is not trivially 0 = 0
    assert abs(work - (e[-1] - e[0])) < 1e-6 * scale


# ------------------------------------------------------------------------------------------ steady states
@pytest.mark.parametrize("rule", ["equal", "equal-torque"])
def test_steady_state_held_20_s_drifts_less_than_1e_6(rule):
    st = steady_turn(VEH, SAND, 0.5, 1.0, rule=rule)
    assert st.converged
    if rule == "equal":
        vt = st.belt_speeds
        drive = TrackSpeedDrive(front_left=vt[0], front_right=vt[1], rear_left=vt[2], rear_right=vt[3])
        x0 = {"v1x": st.speed, "v1y": st.v1y, "w1": st.yaw_rate}
    else:
        tq = st.sprocket_torques
        assert max(tq) - min(tq) < 1e-9 * max(tq)
        drive = SprocketTorqueDrive(front_left=tq[0], front_right=tq[1], rear_left=tq[2], rear_right=tq[3])
        x0 = {"v1x": st.speed, "v1y": st.v1y, "w1": st.yaw_rate,
              **{f"vt_{t}": v for t, v in zip(TAGS, st.belt_speeds)}}
    res = simulate(Model(VEH, SAND, drive, PrescribedSteer(alpha=0.5)), 20.0, method="ros4", dt=1.0,
                   rtol=1e-12, atol=1e-13, x0=x0)
    assert res.status == "completed"
    drift = max(np.abs(res["v1x"] - st.speed).max(), np.abs(res["v1y"] - st.v1y).max(),
                np.abs(res["w1"] - st.yaw_rate).max())
    assert drift < 1e-6
    if rule == "equal-torque":
        for t, v in zip(TAGS, st.belt_speeds):
            assert np.abs(res[f"vt_{t}"] - v).max() < 1e-6


@pytest.mark.parametrize("actuator,rule", [("belt-speed", "equal"), ("torque", "equal-torque")])
def test_time_run_settles_on_the_steady_solver_state(actuator, rule):
    """From straight running, steer to alpha = 0.6 and hold the speed through the belts: the run ends on the solver's turn."""
    st = steady_turn(VEH, SAND, 0.6, 1.0, rule=rule)
    assert st.converged
    steer = PrescribedSteer(alpha=Ramp(start=0.0, stop=0.6, duration=3.0))
    res = simulate(Model(VEH, SAND, SpeedHold(speed=1.0, actuator=actuator), steer), 40.0, method="ros4", dt=10.0,
                   rtol=1e-10, atol=1e-12)
    assert res.status == "completed"
    assert res["v1x"][-1] == pytest.approx(1.0, abs=1e-7)
    assert res["v1y"][-1] == pytest.approx(st.v1y, abs=1e-6)
    assert res["w1"][-1] == pytest.approx(st.yaw_rate, abs=1e-6)
    for k, t in enumerate(TAGS):
        assert res[f"belt_speed_{t}"][-1] == pytest.approx(st.belt_speeds[k], abs=1e-6)
        assert res[f"slip_{t}"][-1] == pytest.approx(st.slips[k], abs=1e-6)
    assert res["M"][-1] == pytest.approx(st.steer_moment, abs=1e-4)


def test_steady_quadrature_order_converges():
    """Turn radius and sprocket power against the contact rule's order: halving the default moves them < 0.1 %."""
    vals = {}
    for order in (6, 12, 24):
        st = steady_turn(VEH, SoilGround(soil="lete-sand", order=order), 0.7, 1.0)
        assert st.converged
        vals[order] = np.array([st.R1, st.power, *st.slips])
    assert np.abs(vals[6] / vals[24] - 1).max() < 1e-3
    assert np.abs(vals[12] / vals[24] - 1).max() < 1e-5


def test_soil_sweep_table_and_no_steady_state_reasons():
    df = steady_sweep(VEH, SAND, [0.2, 0.5], [1.0], rule="kinematic")
    assert list(df.columns) == list(STEADY_COLUMNS) + list(SOIL_STEADY_COLUMNS)
    assert df.converged.all()
    # the kinematic rule has every track near zero slip
    assert df.max_abs_slip.max() < 0.05
    # inside/outside naming: alpha > 0 turns left, the left belts are inside (slower)
    assert (df.belt_speed_11_m_s < df.belt_speed_12_m_s).all()
    # a soil that cannot carry the turn: traction limit (snow, equal belt speeds, tight turn, 2 m/s)
    weak = SoilGround(soil=Soil(n=1.0, k_c=0.0, k_phi=200.0, c=0.0, phi=3.0, K=0.03, name="slush"))
    st = steady_turn(VEH, weak, 0.7, 1.0)
    assert not st.converged and st.reason == "traction limit"


def test_watanabe_kitano_articulated_needs_less_torque_and_slip_than_skid_steering():
    """Watanabe and Kitano (J. Terramechanics 23(2), 1986): articulated steering needs less sprocket
    torque and track slip than the coupled (skid-steered) vehicle. Checked on three soils at the
    same front-unit radius and speed, with equal belt speeds and with equal sprocket torques."""
    for name in SOILS3:
        for rule in ("equal", "equal-torque"):
            df = skid_comparison(VEH, SoilGround(soil=name), [0.3, 0.6], 1.0, rule=rule)
            assert df.converged_articulated.all() and df.converged_skid.all(), (name, rule)
            assert (df.max_abs_torque_skid_Nm > df.max_abs_torque_articulated_Nm).all()
            assert (df.mean_abs_slip_skid > df.mean_abs_slip_articulated).all()
            assert (df.power_ratio_skid_over_articulated > 1).all()


# ------------------------------------------------------------------------------------------ both paths
def test_solve_ivp_path_agrees_with_the_compiled_path():
    m = Model(VEH, SAND, SprocketTorqueDrive.equal(20.0), PrescribedSteer(alpha=Ramp(start=0.0, stop=0.4, duration=2.0)))
    a = simulate(m, 3.0, method="ros4", dt=0.5, rtol=1e-9, atol=1e-11, x0={"v1x": 0.8})
    b = simulate(m, 3.0, method="Radau", dt=0.5, rtol=1e-9, atol=1e-11, x0={"v1x": 0.8})
    assert a.status == b.status == "completed"
    for name in ("x1", "y1", "v1x", "w1", "vt_1L", "vt_2R", "thrust_1L", "sprocket_power"):
        assert np.allclose(a[name], b[name], rtol=1e-5, atol=1e-6), name


def test_belt_state_equation():
    """J dv_t/dt = r (T - r F_x): the belt states' derivative against the thrust output."""
    m = Model(VEH, SAND, SprocketTorqueDrive(front_left=3.0, front_right=9.0, rear_left=-2.0, rear_right=0.0),
              PrescribedSteer(alpha=0.3))
    x = m.initial_state({"v1x": 1.0, "v1y": 0.01, "vt_1L": 1.1, "vt_1R": 0.9, "vt_2L": 1.3, "vt_2R": 1.0})
    sol = m.evaluate(0.0, x)
    o = m.output_table(np.zeros(1), x.reshape(1, -1))
    names = list(co.OUTPUT_NAMES) + list(m.extra_outputs)
    for k, (t, T) in enumerate(zip(TAGS, (3.0, 9.0, -2.0, 0.0))):
        fx = o["outputs"][0, names.index(f"thrust_{t}")]
        assert sol.derivative[S.N_STATE + k] == pytest.approx(VEH.rs1 * (T - VEH.rs1 * fx) / VEH.Jt1, rel=1e-12)


# ------------------------------------------------------------------------------------------ drawbar, inputs, errors
def test_drawbar_curve_takes_the_vehicle_track_widths():
    a = drawbar_curve("paper-fig5", "dry-sand", "0.05:0.5:4")
    b = drawbar_curve("paper-fig5", "dry-sand", "0.05:0.5:4", track_width=0.10)
    pd.testing.assert_frame_equal(a, b)
    bare = VEH.replace(b1=None)
    with pytest.raises(ConfigError, match=r"vehicle front\.track_width: not given"):
        drawbar_curve(bare, "dry-sand", [0.1])


def test_belt_rules_parse_and_reject():
    assert parse_belt_rule("equal") == BeltRule()
    assert parse_belt_rule("ratio=1:1.1:1:1.1").ratios == (1.0, 1.1, 1.0, 1.1)
    assert parse_belt_rule("equal-torque").kind == "equal-torque"
    for bad in ("ratio=1:2", "ratio=1:1:1:-1", "fast", ""):
        with pytest.raises(ConfigError, match="track-speed rule"):
            parse_belt_rule(bad)
    with pytest.raises(ConfigError, match="belt-speed rule"):
        steady_turn(VEH, SAND, 0.3, 1.0, rule=3)
    with pytest.raises(ConfigError, match="thrust split"):
        steady_turn(VEH, FirmGround(), 0.3, 1.0, rule=BeltRule())


@pytest.mark.parametrize("make,match", [
    (lambda: Model(VEH, SAND, ThrustDrive(), PrescribedSteer()), "on SoilGround: on soil the thrust comes from"),
    (lambda: Model(VEH, SAND, SpeedHold(speed=1.0), PrescribedSteer()), "SpeedHold on SoilGround"),
    (lambda: Model(VEH, FirmGround(), TrackSpeedDrive.equal(1.0), PrescribedSteer()), "needs a SoilGround"),
    (lambda: Model(VEH, SoftGround(), SpeedHold(actuator="torque"), PrescribedSteer()), "needs a SoilGround"),
    (lambda: Model(VEH.replace(b2=None), SAND, TrackSpeedDrive(), PrescribedSteer()), r"rear\.track_width: not given"),
    (lambda: Model(VEH.replace(rs1=None), SAND, TrackSpeedDrive(), PrescribedSteer()),
     r"front\.sprocket_radius: not given"),
    (lambda: Model(VEH.replace(Jt1=None), SAND, SprocketTorqueDrive(), PrescribedSteer()),
     r"front\.track_inertia: not given"),
    (lambda: SoilGround(soil="dry-sand", order=40), r"order = 40"),
    (lambda: SoilGround(soil="dry-sand", pressure="wheels"), r"pressure = 'wheels'"),
    (lambda: SoilGround(soil="dry-sand", shear="world"), r"shear = 'world'"),
    (lambda: SoilGround(soil="peat"), r"unknown soil 'peat'"),
    (lambda: SpeedHold(actuator="engine"), r"drive\.actuator = 'engine'"),
    (lambda: SpeedHold(actuator="belt-speed", belt_ratios=(1.0, 1.0)), r"drive\.belt_ratios"),
    (lambda: VEH.replace(b1=0.5), r"front\.track_width = 0\.5 m is wider than the gauge"),
])
def test_bad_input_is_one_line_naming_the_field(make, match):
    with pytest.raises(ConfigError, match=match) as err:
        make()
    assert "\n" not in str(err.value)


def test_soil_terrain_toml_round_trip(tmp_path):
    from atvsim.model.terrain import load_terrain

    for ter in (SoilGround(soil="snow-us", pressure="road-wheels", order=16),
                SoilGround(soil=Soil(n=0.8, k_c=3.0, k_phi=900.0, c=2.0, phi=25.0, K=0.015, name="mine",
                                     assumed={"K": "a guess"}), shear="ground")):
        path = ter.save(tmp_path / f"{ter.soil.name}.toml")
        assert load_terrain(path) == ter


def test_scenario_with_soil_and_belt_states(tmp_path):
    from atvsim.sim.scenario import load_scenario

    (tmp_path / "my.toml").write_text(load_soil("dry-sand").replace(name="mine").to_toml())
    (tmp_path / "s.toml").write_text(
        'vehicle = "paper-fig5"\nt_end = 2.0\ndt = 1.0\nmethod = "ros4"\n'
        '[terrain]\nkind = "soil"\nsoil = "my.toml"\npressure = "linear"\n'
        '[drive]\nkind = "torque"\ntotal = 4.0\n'
        '[steer]\nmode = "prescribed"\nalpha = 0.3\n'
        '[initial]\nv1x = 1.0\nvt_1L = 1.02\n')
    sc = load_scenario(tmp_path / "s.toml")
    assert sc.terrain.soil.name == "mine" and sc.terrain.pressure == "linear"
    res = sc.run()
    assert res.status == "completed" and res["vt_1L"][0] == 1.02
    assert res["vt_1R"][0] == pytest.approx(1.0 + 0.5 * VEH.B * res["w1"][0])  # zero slip where not named
    (tmp_path / "bad.toml").write_text((tmp_path / "s.toml").read_text().replace("vt_1L", "vt_9X"))
    with pytest.raises(ConfigError, match="vt_9X"):
        load_scenario(tmp_path / "bad.toml")


# ------------------------------------------------------------------------------------------ command line
def test_cli_drawbar_prints_exactly_the_columns(capsys):
    from atvsim.cli import main

    assert main(["drawbar", "--vehicle", "paper-fig5", "--soil", "lete-sand", "--slip", "0.01:0.9:5",
                 "--ruts", "fresh"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines[0] == ("slip,thrust_N,compaction_resistance_N,drawbar_pull_N,sinkage_front_m,sinkage_rear_m,"
                        "tractive_efficiency,compaction_resistance_front_N,compaction_resistance_rear_N,bulldozing_resistance_N")
    assert len(lines) == 6
    soil = load_soil("lete-sand")
    W = 0.5 * VEH.m1 * G
    _, rc = bekker(soil, W, VEH.b1, VEH.L1)
    slip, thrust, comp, dp = (float(x) for x in lines[3].split(",")[:4])
    assert thrust == pytest.approx(4 * wong_thrust(soil, W, slip, VEH.b1, VEH.L1), rel=1e-7)
    assert comp == pytest.approx(4 * rc, rel=1e-9) and dp == pytest.approx(thrust - comp, rel=1e-9)
    assert main(["drawbar", "--soil", "dry-sand", "--slip", "0.1:0.2:2", "--pressure", "road-wheels",
                 "--format", "json"]) == 0
    assert len(__import__("json").loads(capsys.readouterr().out)["rows"]) == 2


def test_cli_soils_and_steady_on_soil(capsys):
    from atvsim.cli import main

    assert main(["soils"]) == 0
    out = capsys.readouterr().out
    # the assumed column names every assumed parameter: K, k_u and the belt-interface and unit-weight values
    assert "dry-sand\t1.1\t0.99\t1528.43\t1.04\t28\t0.025\tK,k_u,belt_adhesion,belt_friction_angle,unit_weight\t" in out
    assert main(["soils", "--show", "snow-us"]) == 0
    out = capsys.readouterr().out
    assert "source: J. Y. Wong" in out and "(assumed)" in out
    assert main(["steady", "--soil", "dry-sand", "--alpha", "0.3:0.6:2", "--track-speed-rule", "equal-torque"]) == 0
    captured = capsys.readouterr()
    head = captured.out.splitlines()[0].split(",")
    assert head == list(STEADY_COLUMNS) + list(SOIL_STEADY_COLUMNS)
    assert len(captured.out.splitlines()) == 3


@pytest.mark.parametrize("args,match", [
    (["drawbar", "--soil", "mud", "--slip", "0:1:3"], "unknown soil 'mud'"),
    (["drawbar", "--soil", "dry-sand", "--slip", "0:1"], "expected START:STOP:N"),
    (["drawbar", "--soil", "dry-sand", "--slip", "0:1.5:3"], "slip = 1.5"),
    (["steady", "--soil", "dry-sand", "--alpha", "0.3", "--track-speed-rule", "fast"], "track-speed rule = 'fast'"),
    (["steady", "--alpha", "0.3", "--track-speed-rule", "equal-torque"], "--track-speed-rule 'equal-torque': only"),
    (["soils", "--show", "quicksand"], "unknown soil 'quicksand'"),
])
def test_cli_errors_are_one_line_with_status_2(args, match, capsys):
    from atvsim.cli import main

    assert main(args) == 2
    err = capsys.readouterr().err.strip()
    assert match in err and "\n" not in err


@pytest.mark.slow
def test_reproduce_soils_writes_figures_and_a_report(tmp_path, monkeypatch):
    from atvsim.paper import soils as ps

    monkeypatch.setattr(ps, "SOILS", ("lete-sand",))
    monkeypatch.setattr(ps, "ALPHAS", (0.3, 0.6))
    files = ps.reproduce_soils(tmp_path / "out", force=False)
    names = {f.name for f in files}
    assert names == {f"{n}.{e}" for n in ("drawbar", "steady", "skid", "fig7_soil") for e in ("csv", "png")} | {
        "REPORT.md"}
    text = (tmp_path / "out" / "REPORT.md").read_text()
    assert "Journal of Terramechanics 23(2)" in text and "Table 2.3" in text and "(assumed)" in text
    import re

    for m in re.finditer(r"(\d+) turns solved both ways .*? needs the larger largest sprocket torque in (\d+), "
                         r"the larger mean \|slip\| in (\d+)", text):
        assert int(m.group(1)) >= 1 and m.group(1) == m.group(2) == m.group(3)
    assert text.count("turns solved both ways") == 2
    from atvsim.errors import OutputExistsError

    with pytest.raises(OutputExistsError):
        ps.reproduce_soils(tmp_path / "out", force=False)
