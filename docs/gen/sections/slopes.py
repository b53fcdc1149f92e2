"""docs/slopes-hydraulics.md: the ISO 3888-2 lanes of the bv206-class and its steering's limits."""

from __future__ import annotations

from generate import Output, Workspace, section


@section("slopes.hardware", ("slopes-hydraulics.md", "maneuvers.md"))
def hardware(out: Output, ws: Workspace) -> None:
    """lane_change_geometry for the bv206-class outline width; the steering preset's rate and moment limits."""
    import atvsim
    from atvsim.analysis.maneuvers import lane_change_geometry, load_maneuver, vehicle_data

    vd = vehicle_data(atvsim.preset("bv206-class"))
    spec = load_maneuver("double-lane-change")
    as_max = lane_change_geometry(spec, vd.outline_width)
    as_min = lane_change_geometry(dict(spec, exit_lane_max=1e9), vd.outline_width)
    w1, w3, w5 = as_max["widths"]
    out.num("lane1", w1, ".2f")
    out.num("lane3", w3, ".2f")
    out.num("lane5_max", w5, ".2f")
    out.num("lane5_min", max(as_min["widths"][2], 3.0), ".2f")
    out.num("offset", as_max["centres"][1] - as_max["centres"][0], ".2f")
    cyl = vd.cylinders
    out.num("rate", cyl.max_rate(0.0)[0], ".2f")
    out.num("moment_kNm", cyl.moment_limits(0.0)[1] / 1e3, ".0f")
    veh = atvsim.preset("bv206-class")
    r1 = float(atvsim.kinematics_table(veh, [cyl.articulation_limit], 1.0).R1_m.iloc[0])
    out.num("limit_radius", r1, ".1f")
