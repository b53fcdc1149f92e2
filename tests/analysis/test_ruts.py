"""Soil with memory: the unloading-reloading law, rear tracks in the front ruts, repeated passes.

Expected values are closed forms written here (Bekker's law and the straight unloading-reloading
line, docs "Terramechanics", soil memory and ruts), geometry from the turn centre, or, for
``ruts="fresh"``, the output of the code before soil memory existed (see `MAIN_*`).
"""

from __future__ import annotations

import math
import subprocess
import sys

import numpy as np
import pytest

from atvsim import Model, PrescribedSteer, Ramp, SoilGround, TrackSpeedDrive, preset, simulate
from atvsim.analysis.drawbar import COLUMNS, drawbar_curve, track_drawbar_curve
from atvsim.core import compaction as cc
from atvsim.core import params as P
from atvsim.core import terradyn as td
from atvsim.core.kinematics import steady_radii
from atvsim.errors import ConfigError
from atvsim.model.soil import load_soil

G = 9.80665

# Reference values of the code before soil memory (main at d375e92), made by
#   PYTHONPATH=/work/main/src python ref.py
# with ref.py:
#   for soil, pressure in (("snow-us", "uniform"), ("dry-sand", "road-wheels"), ("heavy-clay", "linear")):
#       df = drawbar_curve("paper-fig5", soil, [0.05, 0.2], pressure=pressure)
#       print(soil, pressure, [list(map(float, r)) for r in df.to_numpy()])
#   m = Model(preset("paper-fig5"), SoilGround(soil="dry-sand"), TrackSpeedDrive.equal(1.05),
#             PrescribedSteer(alpha=Ramp(start=math.pi / 12, stop=math.pi / 4, duration=10.0)))
#   r = simulate(m, t_end=3.0, times=np.linspace(0, 3.0, 4))
#   print([float(r[c][-1]) for c in MAIN_SIM_COLUMNS])
MAIN_DRAWBAR = {
    ("snow-us", "uniform"): [
        [0.05, 235.57399322274884, 127.98989231540158, 107.58410090734726, 0.11311158585247229,
         0.11311158585247229, 0.43385474968512017],
        [0.2, 520.7267797631014, 127.98989231540158, 392.7368874476998, 0.11311158585247229, 0.11311158585247229,
         0.6033672977239557]],
    ("dry-sand", "road-wheels"): [
        [0.05, 354.0894479900411, 10.886960877306105, 343.202487112735, 0.007771127361651814,
         0.007771127361651814, 0.9207909600465369],
        [0.2, 693.296595028534, 10.886960877306105, 682.4096341512279, 0.007771127361651814,
         0.007771127361651814, 0.7874374564013451]],
    ("heavy-clay", "linear"): [
        [0.05, 11289.475716524234, 1.8435120947964347e-15, 11289.475716524234, 7.08080288076615e-19,
         7.08080288076615e-19, 0.95],
        [0.2, 13895.26837957637, 1.8435120947964347e-15, 13895.26837957637, 7.08080288076615e-19,
         7.08080288076615e-19, 0.8]],
}
MAIN_SIM_COLUMNS = ("x1_m", "y1_m", "v1x_m_s", "w1_rad_s", "compaction_2L_N", "compaction_2R_N", "sinkage_2L_m",
                    "drawbar_pull_N")
MAIN_SIM = [2.749873924010588, 1.0386525260249273, 1.0333714339429267, 0.345514342295914, 3.356409605703295,
            2.087070832949758, 0.008629446832748588, 45.85797426310232]


def bekker(W, L, b, soil):
    """Closed form: sinkage z = (p / k)^(1/n) and R_c = b k z^(n+1) / (n+1), k = k_c / b + k_phi (SI)."""
    si = soil.si()
    k = si.k_c / b + si.k_phi
    z = (W / (b * L) / k) ** (1.0 / si.n)
    return z, b * k * z ** (si.n + 1.0) / (si.n + 1.0), k


def fig7_model(ruts):
    return Model(preset("paper-fig5"), SoilGround(soil="dry-sand", ruts=ruts), TrackSpeedDrive.equal(1.05),
                 PrescribedSteer(alpha=Ramp(start=math.pi / 12, stop=math.pi / 4, duration=10.0)))


# ------------------------------------------------------------------ fresh = the code before memory, bit for bit

@pytest.mark.parametrize("key", list(MAIN_DRAWBAR))
def test_fresh_drawbar_equals_the_code_before_memory(key):
    soil, pressure = key
    df = drawbar_curve("paper-fig5", soil, [0.05, 0.2], pressure=pressure, ruts="fresh")
    assert df[list(COLUMNS[:7])].to_numpy().tolist() == MAIN_DRAWBAR[key]
    assert (df.compaction_resistance_front_N + df.compaction_resistance_rear_N == df.compaction_resistance_N).all()


def test_fresh_simulation_equals_the_code_before_memory():
    r = simulate(fig7_model("fresh"), t_end=3.0, times=np.linspace(0, 3.0, 4))
    assert [float(r[c][-1]) for c in MAIN_SIM_COLUMNS] == MAIN_SIM


# ------------------------------------------------------------------ the law of one soil element

def test_reload_work_closed_forms():
    k, n, ku = 2.5e6, 1.3, 4.0e6
    zm = 0.05
    pm = k * zm ** n
    # fresh soil: Bekker's work k z^(n+1) / (n+1)
    w, z, dw = cc.reload_work(pm, 0.0, 0.0, k, n, ku)
    assert z == pytest.approx(zm, rel=1e-14)
    assert w == pytest.approx(k * zm ** (n + 1) / (n + 1), rel=1e-14)
    assert dw == pytest.approx(zm / n, rel=1e-14)
    # a second pass at the same or a lower pressure follows the unloading-reloading line
    for p in (pm, 0.6 * pm):
        w, z, dw = cc.reload_work(p, pm, zm, k, n, ku)
        assert w == pytest.approx(p * p / (2 * ku), rel=1e-14)
        assert z == pytest.approx(zm - (pm - p) / ku, rel=1e-14)
    # above the memory: the line up to pm, then Bekker
    p = 1.5 * pm
    z2 = (p / k) ** (1 / n)
    w, z, _ = cc.reload_work(p, pm, zm, k, n, ku)
    assert z == pytest.approx(z2, rel=1e-14)
    assert w == pytest.approx(pm * pm / (2 * ku) + k * (z2 ** (n + 1) - zm ** (n + 1)) / (n + 1), rel=1e-14)
    # rigid limit: nothing below the memory
    assert cc.reload_work(0.9 * pm, pm, zm, k, n, math.inf)[:2] == (0.0, zm)


def test_second_road_wheel_in_its_own_rut_follows_the_reloading_line():
    k, n, ku = 2.5e6, 1.3, 4.0e6
    p = 9000.0
    z1 = (p / k) ** (1 / n)
    w, z, _ = cc.wheels_work(2, p, 0.0, 0.0, k, n, ku)
    assert z == pytest.approx(z1, rel=1e-14)
    assert w == pytest.approx(k * z1 ** (n + 1) / (n + 1) + p * p / (2 * ku), rel=1e-14)
    w5, _, _ = cc.wheels_work(5, p, 0.0, 0.0, k, n, ku)
    assert w5 == pytest.approx(k * z1 ** (n + 1) / (n + 1) + 4 * p * p / (2 * ku), rel=1e-14)


def test_track_alone_second_pass():
    soil = load_soil("sandy-loam").replace(k_u=3000.0)  # kN/m^3
    W, L, b = 4000.0, 1.2, 0.3
    z, rc, _ = bekker(W, L, b, soil)
    one = track_drawbar_curve(W, L, b, soil, [0.1])
    two = track_drawbar_curve(W, L, b, soil, [0.1], passes=2)
    p = W / (b * L)
    assert one.compaction_resistance_N[0] == pytest.approx(rc, rel=1e-13)
    assert two.compaction_resistance_N[0] == pytest.approx(b * p * p / (2 * 3.0e6), rel=1e-13)
    assert two.sinkage_m[0] == pytest.approx(z, rel=1e-13)
    assert two.thrust_N[0] == one.thrust_N[0]


# ------------------------------------------------------------------ rear tracks in the front ruts, straight

def test_equal_pressures_rigid_line_halve_the_compaction():
    veh = preset("paper-fig5")
    soil = load_soil("snow-us")
    assert soil.k_u == math.inf
    assert (veh.m1, veh.L1, veh.front.track_width) == (veh.m2, veh.L2, veh.rear.track_width)
    fresh = drawbar_curve(veh, soil, [0.05, 0.2], ruts="fresh", gravity=G)
    follow = drawbar_curve(veh, soil, [0.05, 0.2], gravity=G)
    _, rc, _ = bekker(0.5 * veh.m1 * G, veh.L1, veh.front.track_width, soil)
    assert fresh.compaction_resistance_N[0] == pytest.approx(4 * rc, rel=1e-13)
    assert (follow.compaction_resistance_rear_N == 0.0).all()
    assert follow.compaction_resistance_N[0] == pytest.approx(0.5 * fresh.compaction_resistance_N[0], rel=1e-13)
    assert (follow.thrust_N == fresh.thrust_N).all()
    assert follow.drawbar_pull_N[0] == pytest.approx(fresh.drawbar_pull_N[0] + 2 * rc, rel=1e-13)


@pytest.mark.parametrize("ku", [math.inf, 5000.0])
def test_heavier_rear_unit(ku):
    veh = preset("paper-fig5")
    veh = veh.replace(m2=1.6 * veh.m1)
    soil = load_soil("snow-us").replace(k_u=ku)
    b, L = veh.front.track_width, veh.L1
    zf, _, k = bekker(0.5 * veh.m1 * G, L, b, soil)
    zr, _, _ = bekker(0.5 * veh.m2 * G, veh.L2, b, soil)
    n = soil.n
    pf = 0.5 * veh.m1 * G / (b * L)
    expect = b * (k * (zr ** (n + 1) - zf ** (n + 1)) / (n + 1) + pf * pf / (2 * ku * 1e3))
    df = drawbar_curve(veh, soil, [0.1], gravity=G)
    assert df.compaction_resistance_rear_N[0] / 2 == pytest.approx(expect, rel=1e-12)
    assert df.sinkage_rear_m[0] == pytest.approx(zr, rel=1e-13)


def test_passes():
    veh = preset("paper-fig5").replace(m2=1.6 * preset("paper-fig5").m1)
    soil = load_soil("snow-us").replace(k_u=5000.0)
    b = veh.front.track_width
    df = drawbar_curve(veh, soil, [0.1], passes=3, gravity=G)
    for unit, m, L in ((0, veh.m1, veh.L1), (1, veh.m2, veh.L2)):
        p = 0.5 * m * G / (b * L)
        part = df.compaction_resistance_front_N[0] if unit == 0 else df.compaction_resistance_rear_N[0]
        assert part / 2 == pytest.approx(b * p * p / (2 * 5.0e6), rel=1e-12)
    with pytest.raises(ConfigError, match="passes"):
        drawbar_curve(veh, soil, [0.1], passes=2, ruts="fresh")
    with pytest.raises(ConfigError, match="ruts"):
        drawbar_curve(veh, soil, [0.1], ruts="deep")


# ------------------------------------------------------------------ off-tracking in a steady turn

def _params(b1=0.10, b2=0.10):
    veh = preset("paper-fig5")
    p = np.zeros(P.MODEL_SIZE)
    p[:P.VEHICLE_SIZE] = veh.to_array()
    p[P.SOIL_RUTS] = 1.0
    p[P.TRACK_WIDTH1], p[P.TRACK_WIDTH2] = b1, b2
    return veh, p


def _footprint(centre, forward, length, width, n):
    """Midpoint samples (x, y) of a rectangle (centre, forward unit vector, length, width; n = (along, across))."""
    f = np.asarray(forward, float)
    lat = np.array([-f[1], f[0]])
    u = ((np.arange(n[0]) + 0.5) / n[0] - 0.5) * length
    v = ((np.arange(n[1]) + 0.5) / n[1] - 0.5) * width
    U, V = np.meshgrid(u, v)
    return centre[0] + U * f[0] + V * lat[0], centre[1] + U * f[1] + V * lat[1]


def _swept_radii(centre, length, width, icr):
    """Nearest and farthest distance (m) of the front footprint (axis-aligned) from the turn centre, exactly."""
    dx, dy = icr[0] - centre[0], icr[1] - centre[1]
    near = math.hypot(dx - np.clip(dx, -length / 2, length / 2), dy - np.clip(dy, -width / 2, width / 2))
    far = max(math.hypot(dx - a * length / 2, dy - b * width / 2) for a in (-1, 1) for b in (-1, 1))
    return near, far


def _area_share(p, veh, side, v1x, v1y, w, alpha, n=(4000, 200)):
    """Share of the rear track's area inside the annulus the front track's footprint sweeps about the turn
    centre (the front unit turning at (v1x, v1y, w)), by point samples: independent of the core's formula."""
    icr = (-v1y / w, v1x / w)
    hb = 0.5 * side * veh.B
    near, far = _swept_radii((0.0, hb), p[P.L1], p[P.TRACK_WIDTH1], icr)
    ca, sa = math.cos(alpha), math.sin(alpha)
    rear = np.array([-veh.L1H - veh.L2H * ca, veh.L2H * sa]) + hb * np.array([sa, ca])
    X, Y = _footprint(rear, (ca, -sa), p[P.L2], p[P.TRACK_WIDTH2], n)
    r = np.hypot(X - icr[0], Y - icr[1])
    return float(np.mean((r >= near) & (r <= far)))


#: Largest difference of the core's cover from the exact area share (docs "Terramechanics", soil memory and
#: ruts): the cover takes each cross-section of the rear track as a strip across its offset from the front
#: path, so it leaves out the cross-section's tilt to the radius (measured up to 2.4e-3 at alpha = 0.8 rad).
AREA_TOLERANCE = 3e-3


@pytest.mark.parametrize("alpha", [0.05, 0.2, 0.5, 0.8])
@pytest.mark.parametrize("widths", [(0.10, 0.10), (0.12, 0.08)])
def test_no_slip_turn_cover_is_the_share_in_the_swept_annulus(alpha, widths):
    veh, p = _params(*widths)
    R1, _ = steady_radii(alpha, veh.L1H, veh.L2H)
    w = 0.4
    for side in (1.0, -1.0):
        got = td.track_cover(p, 1, side, w * R1, 0.0, w, alpha)
        assert got == pytest.approx(_area_share(p, veh, side, w * R1, 0.0, w, alpha), abs=AREA_TOLERANCE)
        assert td.track_cover(p, 0, side, w * R1, 0.0, w, alpha) == 0.0
    # the front rut is wider than the track: the cover exceeds the parallel-strip closed form from R1, R2
    # and the track widths wherever the strips overlap only in part
    R1, R2 = steady_radii(alpha, veh.L1H, veh.L2H)
    e = R1 - R2
    strips = max(min(widths[0] / 2, e + widths[1] / 2) - max(-widths[0] / 2, e - widths[1] / 2), 0.0) / widths[1]
    if 0.0 < strips < 1.0:
        assert td.track_cover(p, 1, 1.0, w * R1, 0.0, w, alpha) > strips


@pytest.mark.parametrize("alpha", [0.2, 0.5, 0.8])
@pytest.mark.parametrize("widths", [(0.10, 0.10), (0.12, 0.08)])
def test_short_footprints_turn_cover_is_the_strip_closed_form(alpha, widths):
    """With footprints short against the turn (L1, L2 -> 0) the front rut is a strip of the track width on the
    circle of radius R1 - B/2 and the rear track's centre runs on R2 - B/2 (no-slip turn): the cover is the
    overlap of two strips offset by R1 - R2, ``(min(b1/2, e + b2/2) - max(-b1/2, e - b2/2)) / b2``."""
    veh, p = _params(*widths)
    p[P.L1] = p[P.L2] = 1e-5
    R1, R2 = steady_radii(alpha, veh.L1H, veh.L2H)
    e = R1 - R2
    b1, b2 = widths
    strips = max(min(b1 / 2, e + b2 / 2) - max(-b1 / 2, e - b2 / 2), 0.0) / b2
    w = 0.4
    assert 0.0 < strips < 1.0 or alpha == 0.2
    for side in (1.0, -1.0):
        assert td.track_cover(p, 1, side, w * R1, 0.0, w, alpha) == pytest.approx(strips, abs=1e-4)


def test_turn_cover_with_side_slip_from_the_turn_centre():
    veh, p = _params(0.11, 0.09)
    v1x, v1y, w, alpha = 1.1, -0.15, 0.35, 0.3
    for side in (1.0, -1.0):
        got = td.track_cover(p, 1, side, v1x, v1y, w, alpha)
        assert got == pytest.approx(_area_share(p, veh, side, v1x, v1y, w, alpha), abs=AREA_TOLERANCE)


# the last two: a tight turn whose centre lies within the left track's width (0.25 m to the left of the
# unit's centre, the left track's centre line at 0.225 m), so that the footprint's nearest point to it is inside
@pytest.mark.parametrize("motion", [(1.0, 0.0, 0.4), (1.1, -0.15, 0.35), (0.8, 0.2, -0.6), (1.0, 0.05, 0.0),
                                    (0.1, 0.0, 0.4), (0.1, 0.02, 0.4)])
def test_swept_band_is_the_footprints_radial_extent(motion):
    vx, vy, w = motion
    L, b, B = 0.6, 0.1, 0.45
    for side in (1.0, -1.0):
        lo, hi = cc.swept_band(vx, vy, w, L, b, side, B)
        hb = 0.5 * side * B
        if w == 0.0:  # straight: the band across the path, from the corners' distances to the path line
            t = np.array([vx, vy]) / math.hypot(vx, vy)
            X, Y = np.array([-L / 2, L / 2, -L / 2, L / 2]), np.array([hb - b / 2] * 2 + [hb + b / 2] * 2)
            off = -X * t[1] + (Y - hb) * t[0]
            assert (lo, hi) == pytest.approx((off.min(), off.max()), abs=1e-12)
            continue
        icr = (-vy / w, vx / w)
        rq = math.hypot(icr[0], icr[1] - hb)
        near, far = _swept_radii((0.0, hb), L, b, icr)
        band = sorted((math.copysign(1.0, w) * (rq - near), math.copysign(1.0, w) * (rq - far)))
        assert (lo, hi) == pytest.approx(tuple(band), abs=1e-12)


def test_segment_cover_is_the_mean_overlap():
    lo, hi, b = -0.06, 0.05, 0.09
    # the flat segments (ea = eb, within 1e-7 b) take the strip at one offset: inside, across an edge, beyond
    # either edge of the band
    for ea, eb in ((-0.1, 0.12), (0.02, 0.021), (0.03, 0.03), (0.2, -0.2), (0.0, 1e-10), (0.2, 0.2), (-0.2, -0.2),
                   (0.09, 0.09), (-0.1, -0.1)):
        s = (np.arange(200001) + 0.5) / 200001
        e = ea + s * (eb - ea)
        mean = np.mean(np.clip(np.minimum(hi, e + b / 2) - np.maximum(lo, e - b / 2), 0.0, None)) / b
        assert cc.segment_cover(ea, eb, lo, hi, b) == pytest.approx(mean, abs=1e-9)


def test_cover_converged_in_its_segments():
    """Halving the segments' length (RUT_SEGMENTS to twice) moves the cover by less than 0.1 %."""
    veh, p = _params(0.10, 0.10)
    R1, _ = steady_radii(0.8, veh.L1H, veh.L2H)
    n = cc.RUT_SEGMENTS
    here = td.track_cover(p, 1, 1.0, 0.4 * R1, 0.0, 0.4, 0.8)
    lo, hi = cc.swept_band(0.4 * R1, 0.0, 0.4, p[P.L1], p[P.TRACK_WIDTH1], 1.0, veh.B)
    ca, sa = math.cos(0.8), math.sin(0.8)

    def cover(segments):
        total, ea = 0.0, None
        xs = (np.arange(segments + 1) / segments - 0.5) * p[P.L2]
        es = [cc.rut_offset(0.4 * R1, 0.0, 0.4, -veh.L1H - veh.L2H * ca + x * ca, veh.L2H * sa - x * sa, sa, ca,
                            1.0, veh.B) for x in xs]
        return sum(cc.segment_cover(es[k], es[k + 1], lo, hi, p[P.TRACK_WIDTH2]) for k in range(segments)) / segments

    assert cover(n) == pytest.approx(here, abs=1e-12)
    assert abs(cover(2 * n) - cover(n)) < 1e-3 * cover(n)


def test_straight_running_full_cover_and_offset_limit():
    veh, p = _params(0.10, 0.08)
    assert td.track_cover(p, 1, 1.0, 1.0, 0.0, 0.0, 0.0) == 1.0
    # a nearly straight turn: the offset tends to its straight value without cancellation
    e = cc.rut_offset(1.0, 0.0, 1e-12, -1.0, 0.02, 0.0, 1.0, 1.0, 0.45)
    assert e == pytest.approx(0.02, abs=1e-12)
    assert td.track_cover(p, 1, 1.0, -1.0, 0.0, 0.0, 0.0) == 0.0  # backing: no front rut ahead of the rear unit


# ------------------------------------------------------------------ time simulation and steady turns

def test_simulation_straight_rear_compaction_zero():
    veh = preset("paper-fig5")
    m = Model(veh, SoilGround(soil="snow-us"), TrackSpeedDrive.equal(1.0), PrescribedSteer(alpha=0.0))
    r = simulate(m, t_end=2.0, times=np.linspace(0, 2.0, 5))
    # at rest (t = 0) no front rut lies ahead of the rear tracks; once moving they run in it
    assert np.all(r["compaction_2L_N"][1:] == 0.0) and np.all(r["compaction_2R_N"][1:] == 0.0)
    assert r["compaction_2L_N"][0] == pytest.approx(r["compaction_1L_N"][0], rel=1e-12)
    assert np.all(r["compaction_1L_N"][1:] > 1.0)


def test_simulation_turn_partial_cover():
    follow = simulate(fig7_model("follow"), t_end=3.0, times=np.linspace(0, 3.0, 4))
    fresh = simulate(fig7_model("fresh"), t_end=3.0, times=np.linspace(0, 3.0, 4))
    for c in ("compaction_2L_N", "compaction_2R_N"):
        assert 0.0 <= follow[c][-1] < fresh[c][-1]


def test_soilground_fields():
    assert SoilGround(soil="snow-us").ruts == "follow"
    with pytest.raises(ConfigError, match="ruts"):
        SoilGround(soil="snow-us", ruts="old")
    with pytest.raises(ConfigError, match="passes"):
        SoilGround(soil="snow-us", passes=0)
    d = SoilGround(soil="snow-us", passes=2).to_dict()
    assert (d["ruts"], d["passes"]) == ("follow", 2)


# ------------------------------------------------------------------ command line

def _cli(*args):
    return subprocess.run([sys.executable, "-m", "atvsim.cli", *args], capture_output=True, text=True)


def test_cli_drawbar_ruts_and_track():
    out = _cli("drawbar", "--soil", "snow", "--slip", "0.05", "--ruts", "fresh", "--format", "json")
    assert out.returncode == 0, out.stderr
    assert "compaction_resistance_rear_N" in out.stdout
    bad = _cli("drawbar", "--soil", "snow", "--slip", "0.05", "--ruts", "fresh", "--passes", "2")
    assert bad.returncode == 2 and "passes" in bad.stderr and "Traceback" not in bad.stderr
    tr = _cli("drawbar", "--soil", "snow", "--slip", "0.1", "--track", "--load", "400", "--length", "0.5",
              "--width", "0.1")
    assert tr.returncode == 0, tr.stderr
    assert tr.stdout.splitlines()[0] == "slip,thrust_N,compaction_resistance_N,drawbar_pull_N,sinkage_m,tractive_efficiency"
    miss = _cli("drawbar", "--soil", "snow", "--slip", "0.1", "--track", "--load", "400")
    assert miss.returncode == 2 and "--length" in miss.stderr


def test_straight_steady_running_in_the_ruts_closed_form():
    """Free straight running, equal belts: 4 F(i) = 2 R_c (the rear tracks add no compaction), F Wong's thrust."""
    from scipy import optimize

    from atvsim.analysis.steady import steady_turn

    veh = preset("paper-fig5")
    soil = load_soil("dry-sand")
    si = soil.si()
    b, L, W = veh.front.track_width, veh.L1, 0.5 * veh.m1 * G
    _, rc, _ = bekker(W, L, b, soil)

    def thrust(i):
        return (b * L * si.c + W * si.tan_phi) * (1 - si.K / (i * L) * (1 - math.exp(-i * L / si.K)))

    i_ref = optimize.brentq(lambda i: 4 * thrust(i) - 2 * rc, 1e-12, 0.99, xtol=1e-16)
    st = steady_turn(veh, SoilGround(soil="dry-sand"), 0.0, 1.0)
    assert st.converged
    for k in range(4):
        assert st.slips[k] == pytest.approx(i_ref, rel=1e-6)
    assert st.compaction_power == pytest.approx(2 * rc * 1.0, rel=1e-9)


# Made by main (d375e92): steady_turn(preset("paper-fig5"), SoilGround(soil="dry-sand"), 0.4, 1.0), printing
# [float(x) for x in st.slips], st.power, st.compaction_power, st.R1.
MAIN_STEADY = ([0.07609394292004873, -0.05095221944384504, 0.08191389984084348, -0.04568111811870094],
               54.507189701425645, 10.910529978011139, 3.4315046596927212)


def test_fresh_steady_turn_equals_the_code_before_memory_and_follow_differs():
    from atvsim.analysis.steady import steady_turn

    st = steady_turn(preset("paper-fig5"), SoilGround(soil="dry-sand", ruts="fresh"), 0.4, 1.0)
    assert ([float(x) for x in st.slips], float(st.power), float(st.compaction_power), float(st.R1)) == MAIN_STEADY
    ruts = steady_turn(preset("paper-fig5"), SoilGround(soil="dry-sand"), 0.4, 1.0)
    assert ruts.converged
    # off-tracking in this turn leaves the rear tracks partly on fresh soil: less compaction, not half or none
    assert 0.5 * MAIN_STEADY[2] < ruts.compaction_power < MAIN_STEADY[2]


def test_k_u_field():
    soil = load_soil("dry-sand")
    assert soil.k_u == math.inf and "k_u" in soil.assumptions
    assert soil.replace(k_u=2000.0).si().k_u == 2.0e6
    with pytest.raises(ConfigError, match="k_u"):
        soil.replace(k_u=-1.0)
    with pytest.raises(ConfigError, match="k_u"):
        soil.replace(k_u="stiff")
    again = load_soil(soil.replace(k_u=2000.0, name="mine"))
    assert again.to_dict()["k_u"] == 2000.0
