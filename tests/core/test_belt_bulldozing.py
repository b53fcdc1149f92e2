"""Shear at the belt (track surfaces) and Bekker's bulldozing resistance (issue 22).

References independent of the code under test, written out here: the Janosi-Hanamoto thrust
with the belt-soil strength, ``(A c_a + W tan(delta)) (1 - K / (i L) (1 - exp(-i L / K)))``
(Wong, Theory of Ground Vehicles, 4th ed., ch. 2); Bekker's thrust of a grousered track,
``(A c (1 + 2h/b) + W tan(phi) (1 + 0.64 (h/b) arccot(h/b)))`` times the same slip factor;
Bekker's bulldozing resistance ``b (0.67 c z K_pc + 0.5 gamma z^2 K_pgamma)`` with Terzaghi's
bearing-capacity factors, and Terzaghi's tabulated factors (N_c, N_q as printed in Das,
Principles of Foundation Engineering, Table 3.1; N_gamma of Kumbhojkar 1993 in the same table).
"""

import dataclasses
import math

import numpy as np
import pytest

import atvsim
from atvsim import ConfigError, SoilGround
from atvsim.analysis.drawbar import COLUMNS, drawbar_curve
from atvsim.analysis.steadybelt import SoilProblem, soil_fields
from atvsim.analysis.steadystate import turn_state
from atvsim.core import belt as cb
from atvsim.model.soil import Soil, load_soil, soil_from_dict
from atvsim.model.vehicle import Unit, load_vehicle

VEH = atvsim.preset("paper-fig5")
G = 9.80665
SLIPS = (0.02, 0.1, 0.3, 0.7)


def with_surface(veh, **fields):
    """The vehicle with both units' track surface fields changed."""
    return veh.replace(front=dataclasses.replace(veh.front, **fields), rear=dataclasses.replace(veh.rear, **fields))


def slip_factor(K, i, L):
    """Janosi-Hanamoto over a uniform contact: 1 - K / (i L) (1 - exp(-i L / K))."""
    return 1.0 - K / (i * L) * (1.0 - math.exp(-i * L / K))


def terzaghi(phi_deg):
    """Terzaghi's N_c, N_q (closed forms) and N_gamma (Coduto's fit to Terzaghi's chart)."""
    phi = math.radians(phi_deg)
    nq = math.exp(2.0 * (0.75 * math.pi - phi / 2.0) * math.tan(phi)) / (2.0 * math.cos(math.pi / 4 + phi / 2) ** 2)
    nc = (nq - 1.0) / math.tan(phi)
    ng = 2.0 * (nq + 1.0) * math.tan(phi) / (1.0 + 0.4 * math.sin(4.0 * phi))
    return nc, nq, ng


def bekker_bulldozing(b, z, c_kpa, phi_deg, gamma_kn):
    """Bekker (1969): R_b = b (0.67 c z K_pc + 0.5 gamma z^2 K_pgamma), SI."""
    nc, _, ng = terzaghi(phi_deg)
    phi = math.radians(phi_deg)
    kpc = (nc - math.tan(phi)) * math.cos(phi) ** 2
    kpg = (2.0 * ng / math.tan(phi) + 1.0) * math.cos(phi) ** 2
    return b * (0.67 * c_kpa * 1e3 * z * kpc + 0.5 * gamma_kn * 1e3 * z * z * kpg)


def bekker_sinkage(soil, W, b, L):
    k = (soil.k_c / b + soil.k_phi) * 1e3
    return (W / (b * L) / k) ** (1.0 / soil.n)


# ------------------------------------------------------------------------------------------ shear at the belt
@pytest.mark.parametrize("name", ("heavy-clay", "dry-sand", "clayey-soil"))
def test_rubber_belt_thrust_is_adhesion_limited(name):
    """(A c_a + W tan(delta)) (1 - K/(iL)(1 - e^(-iL/K))) per track: the belt's weaker strength governs."""
    soil = load_soil(name)
    veh = with_surface(VEH, track_surface="rubber-belt")
    df = drawbar_curve(veh, soil, SLIPS, order=24)  # order 24: heavy clay's K / L = 0.012 (docs, Quadrature)
    b, L, W = VEH.b1, VEH.L1, 0.5 * VEH.m1 * G
    ca, td = soil.belt_adhesion * 1e3, math.tan(math.radians(soil.belt_friction_angle))
    for i, thrust in zip(SLIPS, df.thrust_N, strict=True):
        ref = 4.0 * (b * L * ca + W * td) * slip_factor(soil.K, i, L)
        assert thrust == pytest.approx(ref, rel=1e-7)
    # the soil's own strength is larger: the belt lowers the thrust
    assert (df.thrust_N < drawbar_curve(VEH, soil, SLIPS, order=24).thrust_N).all()


def test_the_weaker_strength_governs_a_rubber_belt():
    """A belt stronger than the soil (c_a > c, delta > phi) leaves the soil's own strength, c + p tan(phi)."""
    soil = load_soil("dry-sand").replace(belt_adhesion=5.0, belt_friction_angle=40.0)
    a = drawbar_curve(with_surface(VEH, track_surface="rubber-belt"), soil, SLIPS)
    b = drawbar_curve(VEH, soil, SLIPS)
    np.testing.assert_allclose(a.thrust_N, b.thrust_N, rtol=1e-12)
    # crossover: the belt governs below p* = (c - c_a) / (tan(delta) - tan(phi)) when c_a < c, delta > phi
    s2 = load_soil("heavy-clay").replace(belt_adhesion=10.0, belt_friction_angle=60.0)
    p0 = 0.5 * VEH.m1 * G / (VEH.b1 * VEH.L1)
    pstar = (68.95e3 - 10e3) / (math.tan(math.radians(60)) - math.tan(math.radians(34)))
    assert p0 < pstar  # the belt governs at the static pressure
    c, t = cb.shear_strength(cb.SURFACE_RUBBER, 68.95e3, math.tan(math.radians(34)), 10e3,
                             math.tan(math.radians(60)), 0.0, VEH.b1, p0)
    assert (c, t) == (10e3, math.tan(math.radians(60)))
    c, t = cb.shear_strength(cb.SURFACE_RUBBER, 68.95e3, math.tan(math.radians(34)), 10e3,
                             math.tan(math.radians(60)), 0.0, VEH.b1, 1.01 * pstar)
    assert c == 68.95e3
    assert s2.belt_adhesion == 10.0


@pytest.mark.parametrize("h", (0.01, 0.03, 0.1))
def test_grouser_thrust_is_bekkers(h):
    """Bekker: (A c (1 + 2h/b) + W tan(phi) (1 + 0.64 (h/b) arccot(h/b))) times the slip factor."""
    soil = load_soil("sandy-loam")
    df = drawbar_curve(with_surface(VEH, track_surface="steel-grousers", grouser_height=h), soil, SLIPS)
    b, L, W = VEH.b1, VEH.L1, 0.5 * VEH.m1 * G
    arccot = math.pi / 2 - math.atan(h / b)
    fmax = b * L * soil.c * 1e3 * (1 + 2 * h / b) + W * math.tan(math.radians(soil.phi)) * (1 + 0.64 * h / b * arccot)
    for i, thrust in zip(SLIPS, df.thrust_N, strict=True):
        assert thrust == pytest.approx(4.0 * fmax * slip_factor(soil.K, i, L), rel=1e-7)
    assert df.attrs["notes"] and "grouser height" in df.attrs["notes"][0]  # 1.8 mm sinkage < h


def test_default_surface_keeps_the_soil_strength():
    soil = load_soil("lete-sand")
    a = drawbar_curve(VEH, soil, SLIPS)
    b, L, W = VEH.b1, VEH.L1, 0.5 * VEH.m1 * G
    for i, thrust in zip(SLIPS, a.thrust_N, strict=True):
        ref = 4.0 * (b * L * soil.c * 1e3 + W * math.tan(math.radians(soil.phi))) * slip_factor(soil.K, i, L)
        assert thrust == pytest.approx(ref, rel=1e-7)
    assert VEH.front.track_surface == "soil" and "track_surface" not in VEH.to_dict()["front"]


def test_rubber_belt_in_the_compiled_dynamics():
    """The time model's shear law sees the belt: thrust outputs at a straight running state, each track."""
    soil = load_soil("heavy-clay")
    veh = with_surface(VEH, track_surface="rubber-belt")
    prob = SoilProblem(veh, SoilGround(soil=soil, order=24))  # K / L = 0.012: order 24 (docs, Quadrature)
    i = 0.1
    out = prob.outputs(turn_state(0.0, 1.0 - i, 0.0, 0.0), [1.0] * 4)
    b, L, W = VEH.b1, VEH.L1, 0.5 * VEH.m1 * G
    ref = (b * L * soil.belt_adhesion * 1e3 + W * math.tan(math.radians(soil.belt_friction_angle))) \
        * slip_factor(soil.K, i, L)
    for t in ("1L", "1R", "2L", "2R"):
        assert out[f"thrust_{t}"] == pytest.approx(ref, rel=1e-7)


# ------------------------------------------------------------------------------------------ bulldozing
@pytest.mark.parametrize("phi, nc, nq, ng", ((20, 17.69, 7.44, 3.64), (30, 37.16, 22.46, 19.13),
                                             (35, 57.75, 41.44, 45.41), (40, 95.66, 81.27, 115.31)))
def test_terzaghi_factors_against_the_table(phi, nc, nq, ng):
    """N_c, N_q to the table's 4 digits; N_gamma (Coduto's fit) within 6 % above 30 deg, 25 % at 20 deg."""
    Nc, Nq, Ng = cb.terzaghi_factors(math.tan(math.radians(phi)))
    assert Nc == pytest.approx(nc, rel=5e-4) and Nq == pytest.approx(nq, rel=5e-4)
    assert Ng == pytest.approx(ng, rel=0.25 if phi < 30 else 0.06)
    assert cb.terzaghi_factors(0.0)[0] == pytest.approx(1.5 * math.pi + 1.0)  # Terzaghi's 5.7 at phi = 0


@pytest.mark.parametrize("name", ("dry-sand", "snow-us", "sandy-loam"))
def test_drawbar_bulldozing_is_bekkers_formula(name):
    """On fresh soil every track pushes soil to its full sinkage."""
    soil = load_soil(name)
    df = drawbar_curve(VEH, soil, SLIPS, bulldozing=True, ruts="fresh")
    off = drawbar_curve(VEH, soil, SLIPS, ruts="fresh")
    b, L, W = VEH.b1, VEH.L1, 0.5 * VEH.m1 * G
    z = bekker_sinkage(soil, W, b, L)
    rb = bekker_bulldozing(b, z, soil.c, soil.phi, soil.unit_weight)
    np.testing.assert_allclose(df.sinkage_front_m, z, rtol=1e-12)
    np.testing.assert_allclose(df.bulldozing_resistance_N, 4.0 * rb, rtol=1e-9)
    np.testing.assert_allclose(df.drawbar_pull_N, df.thrust_N - df.compaction_resistance_N - 4.0 * rb, rtol=1e-9)
    assert (off.bulldozing_resistance_N == 0.0).all()
    np.testing.assert_allclose(off.drawbar_pull_N - df.drawbar_pull_N, 4.0 * rb, rtol=1e-9)
    assert tuple(df.columns) == COLUMNS and COLUMNS[:7] == ("slip", "thrust_N", "compaction_resistance_N",
                                                            "drawbar_pull_N", "sinkage_front_m", "sinkage_rear_m",
                                                            "tractive_efficiency")


@pytest.mark.parametrize("rear_mass", (1.0, 1.6))
def test_drawbar_bulldozing_in_the_front_ruts(rear_mass):
    """Straight running, rear tracks in the front ruts (rigid reloading line): a rear track pushes only the
    layer between the front rut's depth z_f and its own sinkage z_r, R_b(max(0, z_r - z_f))."""
    soil = load_soil("dry-sand")
    veh = VEH.replace(m2=rear_mass * VEH.m1)
    df = drawbar_curve(veh, soil, SLIPS, bulldozing=True)
    b, L = VEH.b1, VEH.L1
    zf = bekker_sinkage(soil, 0.5 * veh.m1 * G, b, L)
    zr = bekker_sinkage(soil, 0.5 * veh.m2 * G, b, L)
    front = bekker_bulldozing(b, zf, soil.c, soil.phi, soil.unit_weight)
    rear = bekker_bulldozing(b, zr - zf, soil.c, soil.phi, soil.unit_weight) if zr > zf else 0.0
    np.testing.assert_allclose(df.bulldozing_resistance_N, 2.0 * (front + rear), rtol=1e-9)
    if rear_mass == 1.0:
        assert rear == 0.0
    fresh = drawbar_curve(veh, soil, SLIPS, bulldozing=True, ruts="fresh")
    assert (fresh.bulldozing_resistance_N > df.bulldozing_resistance_N).all()


def test_bulldozing_in_a_rut_linearisation():
    """R_b and dR_b/dW in a rut of depth zm against R_b(z(W) - zm) and its central difference."""
    soil = load_soil("snow-sweden")
    si = soil.si()
    b, L, W = 0.3, 1.2, 4000.0
    zm = 0.6 * bekker_sinkage(soil, W, b, L)
    rb, slope = cb.bulldozing_linearised(W, L, b, si.k_c, si.k_phi, si.n, si.c, si.tan_phi, si.unit_weight, zm)
    f = lambda w: bekker_bulldozing(b, bekker_sinkage(soil, w, b, L) - zm, soil.c, soil.phi, soil.unit_weight)  # noqa: E731
    assert rb == pytest.approx(f(W), rel=1e-12)
    assert slope == pytest.approx((f(W * (1 + 1e-5)) - f(W * (1 - 1e-5))) / (2e-5 * W), rel=1e-7)
    assert cb.bulldozing_linearised(W, L, b, si.k_c, si.k_phi, si.n, si.c, si.tan_phi, si.unit_weight,
                                    2.0 * zm) == (0.0, 0.0)


def test_bulldozing_linearisation_slope():
    """dR_b/dW at the static load against a central difference of R_b(z(W))."""
    soil = load_soil("snow-sweden")
    si = soil.si()
    b, L, W = 0.3, 1.2, 4000.0
    rb, slope = cb.bulldozing_linearised(W, L, b, si.k_c, si.k_phi, si.n, si.c, si.tan_phi, si.unit_weight)
    f = lambda w: bekker_bulldozing(b, bekker_sinkage(soil, w, b, L), soil.c, soil.phi, soil.unit_weight)  # noqa: E731
    assert rb == pytest.approx(f(W), rel=1e-12)
    assert slope == pytest.approx((f(W * (1 + 1e-5)) - f(W * (1 - 1e-5))) / (2e-5 * W), rel=1e-7)


def test_bulldozing_in_the_dynamics_resists_like_compaction():
    """Straight running: the drawbar-pull output is thrust - compaction - Bekker's bulldozing, all four tracks."""
    soil = load_soil("dry-sand")
    on = SoilProblem(VEH, SoilGround(soil=soil, bulldozing=True, ruts="fresh"))
    off = SoilProblem(VEH, SoilGround(soil=soil, ruts="fresh"))
    x, vt = turn_state(0.0, 0.9, 0.0, 0.0), [1.0] * 4
    a, c = on.outputs(x, vt), off.outputs(x, vt)
    b, L, W = VEH.b1, VEH.L1, 0.5 * VEH.m1 * G
    rb = bekker_bulldozing(b, bekker_sinkage(soil, W, b, L), soil.c, soil.phi, soil.unit_weight)
    assert c["drawbar_pull"] - a["drawbar_pull"] == pytest.approx(4.0 * rb, rel=1e-7)
    for t in ("1L", "1R", "2L", "2R"):
        assert a[f"thrust_{t}"] == c[f"thrust_{t}"] and a[f"compaction_{t}"] == c[f"compaction_{t}"]
    assert a["compaction_power"] - c["compaction_power"] == pytest.approx(4.0 * rb * 0.9, rel=1e-7)
    # in the front ruts (equal units, rigid reloading): the rear tracks push nothing ahead
    follow_on = SoilProblem(VEH, SoilGround(soil=soil, bulldozing=True)).outputs(x, vt)
    follow_off = SoilProblem(VEH, SoilGround(soil=soil)).outputs(x, vt)
    assert follow_off["drawbar_pull"] - follow_on["drawbar_pull"] == pytest.approx(2.0 * rb, rel=1e-7)


# ------------------------------------------------------------------------------------------ warnings
def test_sinkage_beyond_the_track_width_is_a_note_not_an_error(capsys):
    df = drawbar_curve(VEH, "snow-us", [0.1])
    assert len(df.attrs["notes"]) == 2 and all("exceeds the track width 100 mm" in n for n in df.attrs["notes"])
    assert drawbar_curve(VEH, "dry-sand", [0.1]).attrs["notes"] == ()
    soil = load_soil("dry-sand").replace(max_sinkage=0.005)
    assert any("max_sinkage" in n for n in drawbar_curve(VEH, soil, [0.1]).attrs["notes"])
    from atvsim.cli import main

    assert main(["drawbar", "--soil", "snow-us", "--slip", "0.1", "--bulldozing"]) == 0
    cap = capsys.readouterr()
    assert cap.out.splitlines()[0].endswith(",bulldozing_resistance_N")
    assert cap.err.count("warning: ") == 2 and "Traceback" not in cap.err


def test_steady_state_carries_the_sinkage_note():
    prob = SoilProblem(VEH, SoilGround(soil="snow-us"))
    f = soil_fields(prob, turn_state(0.0, 0.9, 0.0, 0.0), [1.0] * 4)
    assert "front tracks on snow-us" in f["note"] and "rear tracks" in f["note"]
    assert soil_fields(SoilProblem(VEH, SoilGround(soil="dry-sand")), turn_state(0.0, 0.9, 0.0, 0.0), [1.0] * 4)["note"] == ""


# ------------------------------------------------------------------------------------------ input checks
def test_bad_surface_inputs_name_the_field():
    u = dict(mass=75.0, contact_length=0.5, cg_height=0.25, joint_distance=0.5)
    with pytest.raises(ConfigError, match="track_surface = 'rubber'"):
        Unit(**u, track_surface="rubber")
    with pytest.raises(ConfigError, match="grouser_height = None"):
        Unit(**u, track_surface="steel-grousers")
    with pytest.raises(ConfigError, match="grouser_height = 0.02: only with"):
        Unit(**u, track_surface="rubber-belt", grouser_height=0.02)
    with pytest.raises(ConfigError, match="grouser_height"):
        Unit(**u, track_surface="steel-grousers", grouser_height=-0.01)
    bare = Soil(n=1.1, k_c=0.99, k_phi=1528.43, c=1.04, phi=28.0, K=0.025, name="bare")
    with pytest.raises(ConfigError, match="belt_adhesion not given"):
        drawbar_curve(with_surface(VEH, track_surface="rubber-belt"), bare, [0.1])
    with pytest.raises(ConfigError, match="unit_weight not given"):
        SoilGround(soil=bare, bulldozing=True)
    with pytest.raises(ConfigError, match="unit_weight not given"):
        drawbar_curve(VEH, bare, [0.1], bulldozing=True)
    with pytest.raises(ConfigError, match="belt_friction_angle"):
        bare.replace(belt_friction_angle=95.0)
    with pytest.raises(ConfigError, match="assumed.gamma"):
        bare.replace(assumed={"gamma": "x"})


def test_files_round_trip(tmp_path):
    veh = with_surface(VEH, track_surface="steel-grousers", grouser_height=0.025)
    veh.save(tmp_path / "v.toml")
    assert load_vehicle(tmp_path / "v.toml") == veh
    soil = load_soil("heavy-clay").replace(max_sinkage=0.08)
    import tomllib

    assert soil_from_dict(tomllib.loads(soil.to_toml())) == soil
    assert "belt_adhesion" in soil.assumptions and "unit_weight" in soil.describe()
    t = SoilGround(soil="dry-sand", bulldozing=True)
    assert t.to_dict()["bulldozing"] is True and "bulldozing" not in SoilGround(soil="dry-sand").to_dict()


# ------------------------------------------------------------------------------------------ walls in a turn
def test_wall_coefficient_is_bekkers_formula_over_the_side():
    """The side wall bulldozes like the front with the contact length in place of the width (static load)."""
    from atvsim.core import params as P
    from atvsim.model.assembly import model_array

    soil = load_soil("dry-sand")
    p = model_array(VEH, SoilGround(soil=soil, bulldozing=True))
    W = 0.5 * VEH.m1 * G
    z = bekker_sinkage(soil, W, VEH.b1, VEH.L1)
    assert p[P.WALL1] * W == pytest.approx(bekker_bulldozing(VEH.L1, z, soil.c, soil.phi, soil.unit_weight), rel=1e-12)
    assert model_array(VEH, SoilGround(soil=soil))[P.WALL1] == 0.0


@pytest.mark.parametrize("pressure", ("uniform", "linear"))
def test_wall_force_against_quadrature(pressure):
    """Fy, Mz of the walls: -c_w p_l(x) sat((vy + w x) / eps) integrated along the track (scipy.quad)."""
    from scipy import integrate

    from atvsim.core import params as P
    from atvsim.core import terradyn as td
    from atvsim.model.assembly import model_array

    p = model_array(VEH, SoilGround(soil="dry-sand", bulldozing=True, pressure=pressure, regularisation_speed=0.01))
    cw, eps, L, B, m = p[P.WALL1], 0.01, VEH.L1, VEH.B, VEH.m1
    vx, vy, w, Mx, My = 0.9, 0.05, 0.3, 12.0, -30.0
    for side in (1.0, -1.0):
        f = td.wall_affine(p, 0, m, G, L, float(VEH.n1), B, eps, vx, vy, w, side)
        fy = f[1] + Mx * f[4] + My * f[7]
        mz = f[2] + Mx * f[5] + My * f[8]
        q = 6.0 * My / L**3 if pressure == "linear" else 0.0

        def load(x, side=side, q=q):
            return m * G / (2 * L) + side * Mx / (L * B) + q * x

        def stress(x, load=load):
            return -cw * load(x) * max(-1.0, min(1.0, (vy + w * x) / eps))

        ref_fy = integrate.quad(stress, -L / 2, L / 2, points=[-vy / w], epsabs=1e-12)[0]
        ref_mz = integrate.quad(lambda x, s=stress: x * s(x), -L / 2, L / 2, points=[-vy / w], epsabs=1e-12)[0]
        assert fy == pytest.approx(ref_fy, rel=1e-9) and mz == pytest.approx(ref_mz, rel=1e-9)
        assert f[0] == f[3] == f[6] == 0.0  # no longitudinal part


def _kinetic(res):
    return (0.5 * VEH.m1 * (res["v1x"] ** 2 + res["v1y"] ** 2) + 0.5 * VEH.I1z * res["w1"] ** 2
            + 0.5 * VEH.m2 * (res["v2x"] ** 2 + res["v2y"] ** 2) + 0.5 * VEH.I2z * res["w2"] ** 2)


def test_power_balance_with_bulldozing_in_a_turn():
    """Sprocket + steering power = sliding + compaction-and-bulldozing power + d(kinetic energy)/dt, integrated.

    The run of tests/sim/test_soil_dynamics.py's power balance (belt speeds as inputs, steering ramp) with
    bulldozing on: the walls' lateral resistance and the front bulldozing must appear in compaction_power.
    """
    from scipy import integrate

    steer = atvsim.PrescribedSteer(alpha=atvsim.Ramp(start=math.pi / 12, stop=math.pi / 4, duration=15.0))
    a = atvsim.Table(times=(0.0, 4.0, 8.0), values=(0.5, 1.4, 1.1))
    b = atvsim.Table(times=(0.0, 4.0, 8.0), values=(0.55, 1.3, 1.2))
    drive = atvsim.TrackSpeedDrive(front_left=a, front_right=b, rear_left=a, rear_right=b)
    model = atvsim.Model(VEH, SoilGround(soil="dry-sand", bulldozing=True), drive, steer)
    res = atvsim.simulate(model, 12.0, method="ros4", dt=0.005, rtol=1e-10, atol=1e-12, x0={"v1x": 0.5})
    assert res.status == "completed"
    net = res["sprocket_power"] + res["M"] * res["alpha_rate"] - res["sliding_power"] - res["compaction_power"]
    work = 0.0
    for lo, hi in ((1.0, 4.0), (4.0, 8.0), (8.0, 12.0)):
        k = (res.time >= lo - 1e-9) & (res.time <= hi + 1e-9)
        work += integrate.simpson(net[k], x=res.time[k])
    keep = res.time >= 1.0 - 1e-9
    e = _kinetic(res)[keep]
    scale = float(integrate.trapezoid(np.abs(res["sprocket_power"][keep]), x=res.time[keep]))
    assert abs(e[-1] - e[0]) > 0.02 * scale
    assert abs(work - (e[-1] - e[0])) < 1e-6 * scale
    # bulldozing (ahead and by the walls) costs power: more of it goes into the soil for the same belt speeds
    off = atvsim.simulate(model.replace(terrain=SoilGround(soil="dry-sand")), 12.0, method="ros4", dt=0.005,
                          rtol=1e-10, atol=1e-12, x0={"v1x": 0.5})
    assert float(np.mean(res["compaction_power"])) > float(np.mean(off["compaction_power"]))
