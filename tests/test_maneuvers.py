"""The standard manoeuvres against independent references: the steady circle against the steady-turn
solver and the geometry of its outline corners, the ISO 3888-2 lane widths by hand, the grade climb's
bisection against the closed-form lift-off grade, the side-slope search against the static limits;
and the command line (files written, one-line errors)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from atvsim import FirmGround, preset, steady_turn
from atvsim.analysis import maneuvers as mv
from atvsim.cli import main

BV = preset("bv206-class")
#: A wide friction band, m/s: these tests compare two paths or formulations of one model, not the
#: friction limit; on the converged default band (2e-5 m/s) the in-band sliding speeds make
#: accelerations and forces stiff to the last digits the comparisons need (docs/theory.md).
WIDE = 0.02


def test_steady_circle_against_the_steady_solver_and_the_corner_geometry():
    res = mv.run_maneuver("steady-circle", BV, FirmGround(regularisation_speed=WIDE))
    vd = mv.vehicle_data(BV)
    amax = vd.cylinders.articulation_limit
    st = steady_turn(BV, FirmGround(regularisation_speed=WIDE), amax, vd.speeds["circle_speed"])
    assert res.value("front_cg_radius") == pytest.approx(st.R1, rel=1e-4)
    assert res.value("rear_cg_radius") == pytest.approx(st.R2, rel=1e-4)
    assert res.value("circle_fit_rms") < 1e-3
    # outermost points of a steady turn: each unit's corners about the centre, which lies R_i to the left
    # of the CG's velocity (direction beta_i in the body frame)

    def farthest(R, beta, half_width, length):
        c = np.array([-R * math.sin(beta), R * math.cos(beta)])
        pts = [np.array([sx * length / 2, sy * half_width]) for sx in (1, -1) for sy in (1, -1)]
        return max(np.linalg.norm(p - c) for p in pts)

    d_t = 2 * max(farthest(st.R1, st.beta1, 0.5 * (BV.B + vd.track_width), BV.L1),
                  farthest(st.R2, st.beta2, 0.5 * (BV.B + vd.track_width), BV.L2))
    d_w = 2 * max(farthest(st.R1, st.beta1, 0.5 * vd.outline_width, vd.outline_length),
                  farthest(st.R2, st.beta2, 0.5 * vd.outline_width, vd.outline_length), d_t / 2)
    assert res.value("turning_diameter_track_to_track") == pytest.approx(d_t, rel=1e-4)
    assert res.value("turning_diameter_wall_to_wall") == pytest.approx(d_w, rel=1e-4)
    assert res.value("front_cg_radius") > res.value("front_cg_radius_kinematic")  # the tracks slip outwards


def test_iso_3888_2_lane_geometry_by_hand():
    spec = mv.load_maneuver("double-lane-change")
    geo = mv.lane_change_geometry(spec, 1.87)
    # docs/slopes-hydraulics.md section 4: 2.31 m, 2.87 m, 2.68 m (the 3 m bound as a maximum), 3.59 m
    assert geo["widths"] == pytest.approx((1.1 * 1.87 + 0.25, 1.87 + 1.0, 1.3 * 1.87 + 0.25))
    assert geo["centres"][1] == pytest.approx(2.307 / 2 + 1.0 + 2.87 / 2, abs=1e-3)
    assert list(geo["edges"]) == pytest.approx([0, 12, 25.5, 36.5, 49, 61])
    assert mv.lane_change_geometry(spec, 3.0)["widths"][2] == 3.0  # the exit lane's 3 m bound
    path = mv.lane_change_path(geo, 25.0, 30.0)
    for k, yc in ((0, geo["centres"][0]), (2, geo["centres"][1]), (4, geo["centres"][2])):
        sel = (path.x >= geo["edges"][k]) & (path.x <= geo["edges"][k + 1])
        assert path.y[sel] == pytest.approx(yc, abs=1e-12)  # straight through each lane's centre
    # half-cosine transition: largest curvature (dy/2) (pi/L)^2 (small slopes), above the limit radius
    kmax = np.max(np.abs(path.curvature()))
    y0, y1, y2 = geo["centres"]
    assert kmax == pytest.approx(max(abs(y1 - y0) / 2 * (math.pi / 13.5) ** 2, abs(y2 - y1) / 2 * (math.pi / 12.5) ** 2),
                                 rel=1e-3)


def test_grade_climb_search_finds_the_closed_form_lift_off_grade():
    res = mv.run_maneuver("grade-climb", BV, FirmGround())
    tol = mv.load_maneuver("grade-climb")["tolerance"]
    assert res.value("limited_by") == "pitch lift-off"
    # the bisection's bracket is tol; the held grade lies within it below the closed form
    b, ref = res.value("largest_grade"), res.value("closed_form_pitch_lift_off_joint")
    assert ref - tol <= b <= ref + 1e-9
    assert res.trials[0]["held"] and not any(t["held"] for t in res.trials if t["grade_rad"] > ref + 1e-9)


def test_side_slope_search_stays_below_the_static_limits():
    res = mv.run_maneuver("side-slope", BV, FirmGround())
    c = res.value("largest_cross_slope")
    c_slide, c_lift = res.value("closed_form_sliding"), res.value("closed_form_lift_off")
    assert c <= min(c_slide, c_lift) + 1e-9
    # near the sliding limit the crab angle the path follower needs grows until the drift exceeds
    # the limit: measured 0.015 rad below atan(mu)
    assert c > c_slide - 0.03
    assert c > math.atan(0.40)  # above the Bv 206's rated 40 % side slope (military-today.com)


def test_maneuver_command_writes_table_run_and_figure_on_both_presets_and_a_slope(tmp_path, capsys):
    out = tmp_path / "o"
    assert main(["maneuver", "double-lane-change", "--vehicle", "paper-fig5", "--cross", "0.1", "--out",
                 str(out)]) == 0
    for name in ("double-lane-change.csv", "double-lane-change-run.csv", "double-lane-change.png"):
        assert (out / name).stat().st_size > 0
    table = (out / "double-lane-change.csv").read_text()
    assert "peak_cylinder_pressure" in table and "cross 0.1 rad" in table
    assert main(["maneuver", "double-lane-change", "--vehicle", "paper-fig5", "--out", str(out)]) == 2
    assert "--force" in capsys.readouterr().err
    capsys.readouterr()
    assert main(["maneuver", "grade-climb", "--grade", "0.1", "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "searches the slope itself" in err[0]
    assert main(["maneuver", "nope", "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "maneuver 'nope'" in err[0]
