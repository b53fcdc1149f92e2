"""The rut record of a time simulation on soil (`atvsim.analysis.rutmap`).

Expected values are independent of the record's grid: Bekker's static sinkage in closed form, the
track width and gauge of the vehicle, the closed-form off-tracking cover of a steady turn from R1, R2
and the track widths, and the exact area a footprint sweeps in steady circular motion (an annulus about
the turn centre, sampled here point by point).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from figure_check import problems

from atvsim import FirmGround, Model, PrescribedSteer, SoilGround, SpeedHold, TrackSpeedDrive, preset, simulate
from atvsim.analysis.rutmap import COVER_TOLERANCE, rut_figure, rut_record, rut_volume
from atvsim.core import params as P
from atvsim.errors import ConfigError

G = 9.80665
VEH = preset("paper-fig5")


def _bekker(unit, soil) -> float:
    """Static Bekker sinkage z = (W / (b L) / (k_c / b + k_phi))^(1/n) of one track (W = m g / 2), m."""
    b, L = unit.track_width, unit.contact_length
    k = 1e3 * soil.k_c / b + 1e3 * soil.k_phi
    return (0.5 * unit.mass * G / (b * L) / k) ** (1.0 / soil.n)


@pytest.fixture(scope="module")
def straight():
    """A straight run on dry sand, the rear unit heavier (its ruts deeper than the front's)."""
    veh = VEH.replace(m2=100.0)
    model = Model(veh, SoilGround(soil="dry-sand"), TrackSpeedDrive.equal(1.0), PrescribedSteer(alpha=0.0))
    res = simulate(model, 3.0, dt=0.05, x0={"v1x": 1.0})
    return veh, model, res, rut_record(res)


def test_straight_ruts_are_bekker_deep_track_wide_and_a_gauge_apart(straight):
    veh, model, res, rec = straight
    soil = model.terrain.soil
    zf, zr = _bekker(veh.front, soil), _bekker(veh.rear, soil)
    assert zr > 1.1 * zf
    x, y, d, tr = rec["x"].values, rec["y"].values, rec["depth"].values, rec["track_index"].values
    c = rec.attrs["cell_m"]
    x_rear_end = res["x2"][-1] - 0.5 * veh.rear.contact_length  # behind it the rear has passed
    x_front_end = res["x1"][-1] + 0.5 * veh.front.contact_length
    for xs, z, tracks in ((0.5 * x_rear_end, zr, {2, 3}), (0.5 * (res["x2"][-1] + x_front_end) + 0.3, zf, {0, 1})):
        col, ids = d[:, np.searchsorted(x, xs)], tr[:, np.searchsorted(x, xs)]
        assert col.max() == pytest.approx(z, rel=1e-9)
        assert set(ids[col > 0.5 * z]) == tracks
        for side in (1, -1):
            rut = col * (side * y > 0)
            assert rut.sum() * c / z == pytest.approx(veh.rear.track_width, rel=1e-9)  # the rut's width
            centre = (rut * y).sum() / rut.sum()
            assert centre == pytest.approx(side * 0.5 * veh.gauge, abs=1e-9)  # two ruts B apart


def test_straight_run_share_is_one_and_no_note(straight):
    _, _, _, rec = straight
    assert np.all(rec["share_2L"].values == pytest.approx(1.0, abs=1e-9))
    assert np.all(rec["share_2R"].values == pytest.approx(1.0, abs=1e-9))
    assert np.all(rec["cover_2L"].values == 1.0)
    assert rec.attrs["notes"] == ""
    assert rec.attrs["max_cover_difference"] < 1e-9


def _annulus_share(O, front, rear, n=(1500, 300)) -> float:
    """Share of the rear rectangle inside the annulus the front rectangle sweeps about O (point samples)."""
    (cf, tf, hlf, hwf), (cr, tr, hlr, hwr) = front, rear
    nf = np.array([-tf[1], tf[0]])
    d = O - cf
    u, w = d @ tf, d @ nf
    rmin = math.hypot(u - np.clip(u, -hlf, hlf), w - np.clip(w, -hwf, hwf))
    rmax = max(math.hypot(u - a * hlf, w - b * hwf) for a in (-1, 1) for b in (-1, 1))
    uu = ((np.arange(n[0]) + 0.5) / n[0] * 2 - 1) * hlr
    ww = ((np.arange(n[1]) + 0.5) / n[1] * 2 - 1) * hwr
    U, W = np.meshgrid(uu, ww)
    nr = np.array([-tr[1], tr[0]])
    X, Y = cr[0] + U * tr[0] + W * nr[0], cr[1] + U * tr[1] + W * nr[1]
    r = np.hypot(X - O[0], Y - O[1])
    return float(np.mean((r >= rmin) & (r <= rmax)))


@pytest.mark.slow
def test_steady_turn_share_against_the_swept_annulus_and_the_forces_cover():
    alpha = 0.6
    model = Model(VEH, SoilGround(soil="dry-sand"), TrackSpeedDrive.equal(1.05), PrescribedSteer(alpha=alpha))
    res = simulate(model, 5.0, dt=0.05)  # from rest: settled in the turn after about 2 s
    rec = rut_record(res)
    p = model.params
    x1, y1, th1, vx, vy, w = (res[k][-1] for k in ("x1", "y1", "theta1", "v1x", "v1y", "w1"))
    assert abs(res["w1"][-1] - res["w1"][-20]) < 1e-6  # steady
    b1, b2 = VEH.front.track_width, VEH.rear.track_width
    e = res["R1"][-1] - res["R2"][-1]  # closed-form off-tracking of the rear unit's centre
    closed = (min(b1 / 2, e + b2 / 2) - max(-b1 / 2, e - b2 / 2)) / b2
    ix, iy = -vy / w, vx / w  # the turn centre in the front unit's axes
    O = np.array([x1 + math.cos(th1) * ix - math.sin(th1) * iy, y1 + math.sin(th1) * ix + math.cos(th1) * iy])
    th2 = th1 - alpha
    x2 = x1 - VEH.front.joint_distance * math.cos(th1) - VEH.rear.joint_distance * math.cos(th2)
    y2 = y1 - VEH.front.joint_distance * math.sin(th1) - VEH.rear.joint_distance * math.sin(th2)
    hb = 0.5 * VEH.gauge
    for side, name in ((1, "L"), (-1, "R")):
        front = (np.array([x1 - side * hb * math.sin(th1), y1 + side * hb * math.cos(th1)]),
                 np.array([math.cos(th1), math.sin(th1)]), p[P.L1] / 2, b1 / 2)
        rear = (np.array([x2 - side * hb * math.sin(th2), y2 + side * hb * math.cos(th2)]),
                np.array([math.cos(th2), math.sin(th2)]), p[P.L2] / 2, b2 / 2)
        share = rec[f"share_2{name}"].values[-1]
        assert share == pytest.approx(_annulus_share(O, front, rear), abs=2e-3)
        cover = rec[f"cover_2{name}"].values[-1]
        # the front rut is wider than the track (swept at a side-slip angle and along a curve), so more of
        # the rear track lies in it than parallel strips of the track width offset by R1 - R2 give; the
        # forces' cover takes the swept band (atvsim.core.compaction.swept_band) and agrees with the record
        assert share > closed + COVER_TOLERANCE
        assert cover == pytest.approx(share, abs=0.01)
    # from rest no front rut lies behind the front tracks: the rear tracks meet fresh soil until they have
    # run the gap from the front tracks' rear ends to their own rear ends, (L1H + L2H) + (L2 - L1) / 2, while
    # the forces' cover (from the current motion) already puts them in the ruts; the check reports that
    # start, and nothing after it
    gap = p[P.L1H] + p[P.L2H] + 0.5 * (p[P.L2] - p[P.L1])
    th2s = res["theta1"] - alpha  # the rear unit's path, which runs inside the front's and slower
    x2s = res["x1"] - VEH.front.joint_distance * np.cos(res["theta1"]) - VEH.rear.joint_distance * np.cos(th2s)
    y2s = res["y1"] - VEH.front.joint_distance * np.sin(res["theta1"]) - VEH.rear.joint_distance * np.sin(th2s)
    run = np.concatenate(([0.0], np.cumsum(np.hypot(np.diff(x2s), np.diff(y2s)))))
    reached = float(res.time[np.argmax(run >= gap)])
    assert rec.attrs["notes"].startswith("rear cover:")
    # within two rows (0.1 s) of that: the corners of the rear footprint, yawed in the turn, and the record's
    # one-cell ramp at a rut's edge
    assert 0.5 * reached < rec.attrs["cover_difference_duration_s"] <= reached + 0.1
    late = res.time > reached + 0.1
    for name in ("L", "R"):
        d = np.abs(rec[f"share_2{name}"].values - rec[f"cover_2{name}"].values)
        assert np.all(d[late] <= COVER_TOLERANCE)


def test_rut_map_figure_reads_cleanly(straight):
    _, _, _, rec = straight
    fig = rut_figure(rec)
    axes = fig.axes
    assert axes[0].get_xlabel() == "x / m" and axes[0].get_ylabel() == "y / m"
    assert axes[0].get_aspect() == 1.0
    assert problems(fig) == []


def test_volume_is_the_depth_sum_and_bad_inputs_are_refused(straight):
    veh, model, res, rec = straight
    assert rut_volume(rec) == pytest.approx(rec.attrs["rut_volume_m3"], rel=1e-12)
    with pytest.raises(ConfigError, match="cell"):
        rut_record(res, cell=-0.01)
    with pytest.raises(ConfigError, match="substep"):
        rut_record(res, substep=0.0)
    firm = Model(VEH, FirmGround(), SpeedHold(speed=1.0), PrescribedSteer(alpha=0.0))
    with pytest.raises(ConfigError, match="SoilGround"):
        rut_record(simulate(firm, 0.5, dt=0.05))


def test_fresh_ruts_are_recorded_but_not_checked():
    model = Model(VEH, SoilGround(soil="dry-sand", ruts="fresh"), TrackSpeedDrive.equal(1.0),
                  PrescribedSteer(alpha=0.0))
    rec = rut_record(simulate(model, 1.0, dt=0.05, x0={"v1x": 1.0}))
    assert np.all(rec["cover_2L"].values == 0.0) and np.all(rec["share_2L"].values == pytest.approx(1.0))
    assert rec.attrs["notes"].startswith("rear cover not checked") and "'fresh'" in rec.attrs["notes"]
