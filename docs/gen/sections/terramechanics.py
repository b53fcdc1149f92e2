"""docs/terramechanics.md: drawbar pull on the shipped soils, articulated against skid steering on soils."""

from __future__ import annotations

from generate import Output, Workspace, benchmark, md_table, section

DRAWBAR_SOILS = (("dry-sand", "dry sand"), ("lete-sand", "LETE sand"), ("clayey-soil", "clayey soil"),
                 ("snow-us", "snow (U.S.)"))
DRAWBAR_SLIPS = (0.05, 0.1, 0.2, 0.5)


def _g3(x: float) -> str:
    """Three significant digits, never in exponent form (128, 10.9, 0.3)."""
    return f"{float(f'{x:.3g}'):g}" if abs(x) < 1e5 else f"{x:.0f}"


def _g2(x: float) -> str:
    """Two significant digits, never in exponent form (1.1, 61, 550, 3200)."""
    v = float(f"{x:.2g}")
    return f"{v:.0f}" if abs(v) >= 100 else f"{v:g}"


@section("terra.drawbar", ("terramechanics.md",))
def drawbar(out: Output, ws: Workspace) -> None:
    """drawbar_curve("paper-fig5", SOIL, slips): the drawbar pull and tractive efficiency at four slips."""
    from atvsim.analysis.drawbar import drawbar_curve

    rows = []
    for soil, label in DRAWBAR_SOILS:
        t = drawbar_curve("paper-fig5", soil, list(DRAWBAR_SLIPS))
        cells = []
        for k, (_, r) in enumerate(t.iterrows()):
            dp, eta = r.drawbar_pull_N, r.tractive_efficiency
            cells.append(f"DP {dp:.0f} N, eta {eta:.2f}" if k == 0 and not rows else f"{dp:.0f} N, {eta:.2f}")
        first = t.iloc[0]
        rows.append([label, *cells, f"{_g3(first.compaction_resistance_N)} N", f"{_g3(1e3 * first.sinkage_front_m)} mm"])
    header = ["soil", *[f"slip {s:g}" if k == 0 else f"{s:g}" for k, s in enumerate(DRAWBAR_SLIPS)],
              "compaction resistance", "sinkage"]
    out.snippet("terra-drawbar", md_table(header, rows))


RUTS_SOILS = (("snow-us", "snow (U.S.)"), ("dry-sand", "dry sand"))
RUTS_SLIPS = (0.05, 0.2)


@section("terra.ruts", ("terramechanics.md",))
def ruts(out: Output, ws: Workspace) -> None:
    """drawbar_curve("paper-fig5", SOIL, slips, ruts=..., passes=...): fresh soil, rear in the front ruts, pass 2;
    and the right-hand-side evaluations of benchmarks/bench_ruts.py's ros4 1e-6 run with belt speeds as inputs."""
    from atvsim import Model, SoilGround
    from atvsim.analysis.drawbar import drawbar_curve
    from atvsim.core import runinfo as ci

    bench = benchmark("bench_ruts")
    for what in ("fresh", "follow"):
        model = Model(bench.VEH, SoilGround(soil="dry-sand", ruts=what), bench.DRIVES["belt speeds 1.05 m/s"],
                      bench.STEER)
        out.num(f"nfev_{what}", int(bench.runner(model, "ros4", 1e-6)()["info"][ci.INFO_NFEV]), ".0f")

    rows = []
    for soil, label in RUTS_SOILS:
        for ruts, passes, what in (("fresh", 1, "fresh"), ("follow", 1, "follow"), ("follow", 2, "follow, pass 2")):
            t = drawbar_curve("paper-fig5", soil, list(RUTS_SLIPS), ruts=ruts, passes=passes)
            first = t.iloc[0]
            rows.append([label, what, *[f"{dp:.1f} N" for dp in t.drawbar_pull_N],
                         f"{_g3(first.compaction_resistance_front_N)} N", f"{_g3(first.compaction_resistance_rear_N)} N"])
            if ruts == "fresh" and soil == "snow-us":
                out.num("snow_fresh_dp", t.drawbar_pull_N.iloc[0], ".1f")
            if ruts == "follow" and passes == 1 and soil == "snow-us":
                out.num("snow_follow_dp", t.drawbar_pull_N.iloc[0], ".1f")
    header = ["soil", "ruts", *[f"DP at slip {s:g}" for s in RUTS_SLIPS], "compaction front (2 tracks)",
              "compaction rear (2 tracks)"]
    out.snippet("terra-ruts", md_table(header, rows))


BELT_SOILS = (("heavy-clay", "heavy clay"), ("dry-sand", "dry sand"), ("snow-us", "snow (U.S.)"))
BELT_SURFACES = (("soil", {}), ("rubber-belt", {"track_surface": "rubber-belt"}),
                 ("steel-grousers, h = 20 mm", {"track_surface": "steel-grousers", "grouser_height": 0.02}))


@section("terra.belt", ("terramechanics.md",))
def belt(out: Output, ws: Workspace) -> None:
    """drawbar_curve of the paper vehicle at 10 % slip per track surface, with and without bulldozing."""
    import dataclasses

    import atvsim
    from atvsim.analysis.drawbar import drawbar_curve

    veh = atvsim.preset("paper-fig5")
    weight = (veh.m1 + veh.m2) * 9.80665
    rows = []
    for surface, fields in BELT_SURFACES:
        v = veh.replace(front=dataclasses.replace(veh.front, **fields), rear=dataclasses.replace(veh.rear, **fields))
        cells = []
        for soil, _ in BELT_SOILS:
            on = drawbar_curve(v, soil, [0.1], bulldozing=True).iloc[0]
            off = drawbar_curve(v, soil, [0.1]).iloc[0]
            cells.append(f"{off.drawbar_pull_N:.0f} N ({on.drawbar_pull_N:.0f} N)")
            if soil == "heavy-clay" and surface in ("soil", "rubber-belt"):
                out.num(f"{surface}.dp", off.drawbar_pull_N, ".0f")
                out.num(f"{surface}.dp_over_weight", off.drawbar_pull_N / weight, ".1f")
        rows.append([surface, *cells])
    out.snippet("terra-belt", md_table(["track surface", *[f"{label}" for _, label in BELT_SOILS]], rows))
    for soil in ("dry-sand", "snow-us"):
        t = drawbar_curve(veh, soil, [0.1], bulldozing=True).iloc[0]
        out.num(f"bulldozing.{soil}", _g3(t.bulldozing_resistance_N))
        out.num(f"compaction.{soil}", _g3(t.compaction_resistance_N))
    out.num("sinkage_snow", _g3(1e3 * t.sinkage_front_m))
    bv = drawbar_curve("bv206-class", "snow-sweden", [0.1], bulldozing=True).iloc[0]
    out.num("bv206.sinkage", _g3(1e3 * bv.sinkage_front_m))
    out.num("bv206.bulldozing", _g3(1e-3 * bv.bulldozing_resistance_N))
    out.num("bv206.dp_off", _g3(1e-3 * (bv.drawbar_pull_N + bv.bulldozing_resistance_N)))
    out.num("bv206.dp_on", _g3(1e-3 * bv.drawbar_pull_N))
    bv206 = atvsim.preset("bv206-class")
    out.num("bv206.dp_on_pct", 100 * bv.drawbar_pull_N / ((bv206.m1 + bv206.m2) * 9.80665), ".0f")
    # Coduto's fit of N_gamma against Kumbhojkar's values of Terzaghi's table (Das, Table 3.1), as the test
    import math

    from atvsim.core.belt import terzaghi_factors

    dev = {phi: terzaghi_factors(math.tan(math.radians(phi)))[2] / ng - 1.0
           for phi, ng in ((20, 3.64), (30, 19.13), (35, 45.41), (40, 115.31))}
    out.num("ngamma.dev_20", f"{100 * dev[20]:.0f}")
    out.num("ngamma.dev_30_40", f"{100 * max(abs(dev[p]) for p in (30, 35, 40)):.0f}")


@section("terra.skid", ("terramechanics.md",))
def skid(out: Output, ws: Workspace) -> None:
    """The soil study's articulated-vs-skid pairs (atvsim.paper.soils.skid_data, as atvsim reproduce soils)."""
    import numpy as np

    import atvsim
    from atvsim.paper.soils import skid_data

    df = skid_data(atvsim.preset("paper-fig5"))
    ok = df[df.converged_articulated & df.converged_skid]
    tq = ok.max_abs_torque_skid_Nm / ok.max_abs_torque_articulated_Nm
    sl = ok.mean_abs_slip_skid / ok.mean_abs_slip_articulated
    pw = ok.power_skid_W / ok.power_articulated_W
    every = bool((tq > 1).all() and (sl > 1).all() and (pw > 1).all())
    out.num("verdict", f"in all {len(ok)} pairs" if every and len(ok) == len(df) else
            f"in {int(((tq > 1) & (sl > 1) & (pw > 1)).sum())} of the {len(df)} pairs")
    out.num("R1_min", ok.R1_m.min(), ".1f")
    out.num("R1_max", ok.R1_m.max(), ".1f")

    def rng(x: object) -> str:
        lo, hi = float(np.min(x)), float(np.max(x))
        return f"{_g2(lo)} - {_g2(hi)}"

    rows = []
    for rule, label in (("equal", "equal belt speeds"), ("equal-torque", "equal sprocket torques")):
        m = ok.rule == rule
        rows.append([label, rng(tq[m]), rng(sl[m]), rng(pw[m])])
    out.snippet("terra-skid", md_table(["articulated rule", "largest torque, skid / articulated",
                                        "mean slip, skid / articulated", "sprocket power, skid / articulated"], rows))
    r = ok[(ok.soil == "dry-sand") & (ok.rule == "equal")]
    r = r.iloc[int(np.argmin(np.abs(r.alpha_rad - 0.3)))]
    out.num("example.R1", r.R1_m, ".1f")
    out.num("example.power_art", r.power_articulated_W, ".0f")
    out.num("example.torque_art", r.max_abs_torque_articulated_Nm, ".1f")
    out.num("example.slip_art", r.mean_abs_slip_articulated, ".3f")
    out.num("example.power_skid", r.power_skid_W, ".0f")
    out.num("example.torque_skid", r.max_abs_torque_skid_Nm, ".1f")
    out.num("example.slip_skid", r.mean_abs_slip_skid, ".2f")


COMPACTION_SOILS = (("snow-us", "snow (U.S.)"), ("snow-sweden", "snow (Sweden)"), ("dry-sand", "dry sand"),
                    ("lete-sand", "LETE sand"), ("sandy-loam", "sandy loam"), ("clayey-soil", "clayey soil"),
                    ("heavy-clay", "heavy clay"))


@section("terra.compaction", ("terramechanics.md",))
def compaction(out: Output, ws: Workspace) -> None:
    """The lateral transfer ratio e = Mx / (B W0) of paper-fig5's tightest steady turn (alpha 0.8 rad at
    1 m/s on firm ground, simulated to steady state) and the error of the affine compaction resistance at
    that e on each shipped soil: the exact two-track sum against the linearised one, from the core's laws."""
    import numpy as np

    import atvsim
    from atvsim.core import terra as ct

    veh = atvsim.preset("paper-fig5")
    model = atvsim.Model(veh, atvsim.FirmGround(), atvsim.SpeedHold(speed=1.0),
                         atvsim.PrescribedSteer(alpha=atvsim.Ramp(start=0, stop=0.8, duration=5)))
    res = atvsim.simulate(model, 40.0, method="ros4")
    t = np.asarray(res.time)
    late = t >= 30.0
    es = []
    for unit, k in ((veh.front, "1"), (veh.rear, "2")):
        mx = np.asarray(res["Mx" + k])[late]
        if np.ptp(mx) > 1e-6 * max(abs(mx[-1]), 1.0):
            raise RuntimeError(f"Mx{k} is not steady over 30-40 s: it varies by {np.ptp(mx):.3g} N m")
        W0 = 0.5 * unit.mass * 9.81
        es.append(abs(mx[-1]) / (veh.gauge * W0))
    out.num("R1", float(np.asarray(res["R1"])[-1]), ".2f")
    out.num("e_front", es[0], ".3f")
    out.num("e_rear", es[1], ".3f")
    e, unit = max(es), veh.front if es[0] >= es[1] else veh.rear
    W0 = 0.5 * unit.mass * 9.81
    L, b = unit.contact_length, unit.track_width
    for soil, _ in COMPACTION_SOILS:
        si = atvsim.load_soil(soil).si()
        r0, rp, _ = ct.compaction_linearised(W0, L, b, si.k_c, si.k_phi, si.n)
        exact = sum(ct.compaction_resistance(W0 * (1 + s * e), L, b, si.k_c, si.k_phi, si.n)[0] for s in (1, -1))
        pct = 100 * (exact - 2 * r0) / (2 * r0)
        out.num(f"err.{soil}", pct, ".0f" if pct >= 99.5 else ".2g")


QUAD_ORDERS = (3, 4, 6, 8, 10, 12, 16, 24)


def _e1(x: float) -> str:
    """Two significant digits in exponent form without a padded exponent (3.5e-2, 1.5e-11)."""
    mant, exp = f"{x:.1e}".split("e")
    return f"{mant}e{int(exp)}"



@section("terra.quadrature", ("terramechanics.md",))
def quadrature(out: Output, ws: Workspace) -> None:
    """The quadrature error table (as benchmarks/study_terra.py): the largest error over 400 states of the
    body-axes shear moments at each order against order 64, F_x, F_y relative to L and M_z to L^2 / 2."""
    import numpy as np

    from atvsim.core import terra as ct

    study = benchmark("study_terra")
    scale = np.array([study.L, study.L, study.L * study.L / 2])

    def moments(states, n):  # type: ignore[no-untyped-def]
        s, w8 = study.rule(n)
        return np.array([ct.shear_moments(ct.SHEAR_BODY, study.L, *row, s, w8)[:3] for row in states])

    rows = []
    for kind, label in (("atv", "seed paper's unit, shipped soils' K (6-30 mm), R >= 1.4 m"),
                        ("stress", "stress set: K/L 0.005-0.2, yaw to 2 rad/s")):
        st = study.state_set(kind)
        ref = moments(st, 64)
        res = {n: moments(st, n) for n in QUAD_ORDERS}
        err = {n: float(np.max(np.abs(r - ref) / scale)) for n, r in res.items()}
        rows.append([label, *(_e1(err[n]) for n in QUAD_ORDERS)])
        if kind == "atv":
            out.num("atv.halving", float(np.max(np.abs(res[12] - res[6]) / scale)), ".1e")
            out.num("atv.doubling", float(np.max(np.abs(res[24] - res[12]) / scale)), ".1e")
        else:
            out.num("stress.halving_16", float(np.max(np.abs(res[16] - res[8]) / scale)), ".1e")
    out.snippet("terra-quadrature", md_table(["order", *(str(n) for n in QUAD_ORDERS)], rows))


@section("terra.shear_axes", ("terramechanics.md",))
def shear_axes(out: Output, ws: Workspace) -> None:
    """Body-axes against ground-fixed shear for paper-fig5's front unit in steady turns at 1 m/s (as
    benchmarks/study_terra.py): the largest difference over both tracks, the three components and two slip
    pairs, relative to the track's largest shear force."""
    import math

    import numpy as np

    import atvsim
    from atvsim.core import terra as ct

    study = benchmark("study_terra")
    L, B = study.L, study.B
    veh = atvsim.preset("paper-fig5")
    s, w8 = study.rule(ct.DEFAULT_ORDER)
    m, g, nw, bw = veh.m1, 9.80665, float(veh.n1), 0.10
    soils = ("dry-sand", "lete-sand", "clayey-soil")
    rows = []
    for alpha in (0.2, 0.5, 0.8):
        r1 = (veh.L1H * math.cos(alpha) + veh.L2H) / math.sin(alpha)  # no side slip, steady
        w = 1.0 / r1
        cells, turn = [], 0.0
        for name in soils:
            si = atvsim.load_soil(name).si()
            fmax = bw * L * si.c + 0.5 * m * g * si.tan_phi
            worst = 0.0
            for slips in ((0.05, -0.05), (0.3, 0.0)):
                for side, i in ((-1.0, slips[0]), (1.0, slips[1])):  # right = outside in a left turn
                    vt = (1.0 - w * side * B / 2) / (1 - i)
                    f = [ct.track_shear_affine(ct.PRESSURE_UNIFORM, form, m, g, L, nw, B, bw, si.c, si.tan_phi,
                                               si.K, vt, 1.0, 0.0, w, side, s, w8) for form in (ct.SHEAR_BODY, ct.SHEAR_GROUND)]
                    d = np.abs(np.array(f[0][:3]) - np.array(f[1][:3])) / np.array([fmax, fmax, fmax * L / 2])
                    worst = max(worst, float(d.max()))
                    turn = max(turn, abs(w * L / vt))
            cells.append(f"{100 * worst:#.2g} %")
        rows.append([f"{alpha:g}", f"{r1:.2f}", f"{turn:.2f}", *cells])
    out.snippet("terra-shear-axes", md_table(["alpha (rad)", "R1 (m)", "w L / v_t", "dry sand", "LETE sand",
                                              "clayey soil"], rows))


@section("terra.k_to_zero", ("terramechanics.md",))
def k_to_zero(out: Output, ws: Workspace) -> None:
    """K -> 0 with c = 0, tan(phi) = mu, belts at the track lines' speeds: the ground basis of the soil model
    against the soft-ground Coulomb model (the state of tests/sim/test_soil_dynamics.py), error and order."""
    import math

    import numpy as np

    import atvsim
    from atvsim.core import dynamics as cd
    from atvsim.core import params as P
    from atvsim.core import state as S
    from atvsim.model.soil import Soil
    from atvsim.model.assembly import model_array

    veh = atvsim.preset("paper-fig5")
    mu = 0.55
    x = np.zeros(S.N_STATE)
    x[S.ALPHA], x[S.V1X], x[S.V1Y], x[S.W1], x[S.DALPHA] = 0.5, 1.0, -0.04, 0.45, 0.05
    v2x, _, w2 = cd.rear_velocity(1.0, -0.04, 0.45, 0.5, 0.05, veh.L1H, veh.L2H)
    hb = 0.5 * veh.B
    u = np.zeros(S.N_INPUT)
    u[S.VT1L:S.VT1L + 4] = (1.0 - 0.45 * hb, 1.0 + 0.45 * hb, v2x - w2 * hb, v2x + w2 * hb)
    ref = np.empty(cd.N_BASIS)
    cd.fill_basis(model_array(veh, atvsim.SoftGround(eps_steer=mu, eps_long=0.0, regularisation_speed=1e-9)),
                  x, u, ref)
    errs = []
    for K in (4e-4, 2e-4, 1e-4, 5e-5):
        soil = Soil(n=1.0, k_c=0.0, k_phi=1000.0, c=0.0, phi=math.degrees(math.atan(mu)), K=K)
        p = model_array(veh, atvsim.SoilGround(soil=soil, pressure="linear", order=32)).copy()
        p[[P.COMPACTION_R0_1, P.COMPACTION_SLOPE1, P.COMPACTION_R0_2, P.COMPACTION_SLOPE2]] = 0.0  # shear only
        got = np.empty(cd.N_BASIS)
        cd.fill_basis(p, x, u, got)
        errs.append(float(np.abs(got[:18] - ref[:18]).max() / np.abs(ref[:18]).max()))
    orders = [math.log2(errs[k] / errs[k + 1]) for k in range(3)]
    out.num("errors", ", ".join(f"{100 * e:#.2g}" for e in errs))
    out.num("order_min", min(orders), ".2f")
    out.num("order_max", max(orders), ".2f")


@section("terra.cost", ("terramechanics.md",))
def cost(out: Output, ws: Workspace) -> None:
    """Right-hand-side evaluations and steps of the Fig. 7 manoeuvre per ground model, method and tolerance
    (benchmarks/bench_terra_sim.py's cases and runs, untimed); the mean number of contact pieces over
    benchmarks/study_terra.py's "atv" states; heavy clay's sinkage under 7 kPa with 0.10 m tracks."""
    bench = benchmark("bench_terra_sim")
    rows = []
    for method, rtol in bench.RUNS:
        cells = []
        for model in bench.CASES.values():
            nfev, steps = bench.counts(model, method, rtol)
            cells.append(f"{nfev}, {steps}")
        rows.append([f"{method}, {rtol:.0e}".replace("e-0", "e-"), *cells])
    out.snippet("terra-cost", md_table(["method, rtol", *bench.CASES], rows))
    import numpy as np

    import atvsim
    from atvsim.core import terra as ct

    study = benchmark("study_terra")
    pieces = [1 + sum(1 for b in ct.contact_breaks(study.L, *row)[3:] if 0.0 < b < study.L)
              for row in study.state_set("atv")]
    out.num("pieces", float(np.mean(pieces)), ".1f")
    clay = atvsim.load_soil("heavy-clay").si()
    out.num("clay_sinkage", ct.sinkage(7000.0, clay.k_c, clay.k_phi, clay.n, 0.10), ".0e")
    unit = atvsim.preset("paper-fig5").front
    out.num("belt_pitch_pct", 100 * 2 * unit.track_inertia / unit.sprocket_radius / (unit.mass * unit.cg_height), ".0f")
    sand = atvsim.load_soil("dry-sand").si()
    W, L = unit.mass * 9.80665 / 2, unit.contact_length
    slip, h = 0.05, 1e-6

    def thrust(i: float) -> float:
        return ct.thrust_closed_form(L * unit.track_width, sand.c, W, sand.tan_phi, sand.K, L, i)

    # at a fixed ground speed v = 1 m/s: v_t = v / (1 - i), so dF/dv_t = dF/di (1 - i)^2 / v
    dF_dvt = (thrust(slip + h) - thrust(slip - h)) / (2 * h) * (1 - slip) ** 2
    out.num("belt_tau_ms", 1e3 * unit.track_inertia / (unit.sprocket_radius ** 2 * dF_dvt), ".0f")


RUTMAP_T_END = 6.0  # s of the Fig. 7 ramp on dry sand: the rear unit is in the front ruts after about 1.5 s


@section("terra.rutmap", ("terramechanics.md",), ("terra-rut-map.png",))
def rutmap(out: Output, ws: Workspace) -> None:
    """rut_record of the Fig. 7 ramp on dry sand (examples/fig7-ramp-dry-sand.toml, 6 s): the map, its
    numbers, the cover check, the rut volume with the cell and the sub-step halved; a steady turn's check."""
    import math

    from atvsim import Model, PrescribedSteer, SoilGround, TrackSpeedDrive, preset, simulate
    from atvsim.analysis.rutmap import DEFAULT_SUBSTEP, rut_figure, rut_record, rut_volume
    from atvsim.plot import save_png
    from atvsim.sim.scenario import load_scenario

    sc = load_scenario(ws.path / "examples" / "fig7-ramp-dry-sand.toml")
    res = simulate(sc.model(), RUTMAP_T_END, x0=sc.initial or None, options=sc.options)
    rec = rut_record(res)
    cell = rec.attrs["cell_m"]
    out.num("t_end", RUTMAP_T_END, "g")
    out.num("cell_mm", 1e3 * cell, "g")
    out.num("substep", DEFAULT_SUBSTEP, "g")
    depth, track = rec["depth"].values, rec["track_index"].values
    out.num("depth_front_mm", 1e3 * depth[track <= 1].max(), ".2f")
    out.num("depth_rear_mm", 1e3 * depth[track >= 2].max(), ".2f")
    veh = preset("paper-fig5")
    soil = sc.terrain.soil
    k = 1e3 * soil.k_c / veh.front.track_width + 1e3 * soil.k_phi
    w = 0.5 * veh.front.mass * 9.80665 / (veh.front.track_width * veh.front.contact_length)
    out.num("bekker_mm", 1e3 * (w / k) ** (1.0 / soil.n), ".2f")
    volume = rut_volume(rec)
    out.num("volume_l", 1e3 * volume, ".2f")
    d_cell = abs(rut_volume(rut_record(res, cell=cell / 2)) / volume - 1.0)
    d_sub = abs(rut_volume(rut_record(res, substep=DEFAULT_SUBSTEP / 2)) / volume - 1.0)
    out.num("d_cell_pct", 100 * d_cell, ".2g")
    out.num("d_sub_pct", 100 * d_sub, ".2g")
    late = rec["time"].values >= 3.0
    out.num("late_share", min(rec["share_2L"].values[late].min(), rec["share_2R"].values[late].min()), ".2f")
    out.num("late_cover", max(rec["cover_2L"].values[late].max(), rec["cover_2R"].values[late].max()), ".2f")
    out.snippet("terra-rutmap-note", f"```\nnote: {rec.attrs['notes']}\n```")
    if ws.figures:
        save_png(rut_figure(rec), ws.path / "terra-rut-map.png", dpi=150)
        out.figure("terra-rut-map.png", ws.path / "terra-rut-map.png")

    model = Model(veh, SoilGround(soil="dry-sand"), TrackSpeedDrive.equal(1.05), PrescribedSteer(alpha=0.6))
    turn = simulate(model, 5.0, dt=0.05)
    trec = rut_record(turn)
    e = turn["R1"][-1] - turn["R2"][-1]
    b = veh.front.track_width
    out.num("turn_offset_mm", 1e3 * e, ".1f")
    out.num("turn_closed", (min(b / 2, e + b / 2) - max(-b / 2, e - b / 2)) / b, ".2f")
    out.num("turn_cover", trec["cover_2L"].values[-1], ".2f")
    out.num("turn_share", trec["share_2L"].values[-1], ".2f")
    out.num("turn_beta_deg", math.degrees(abs(turn["beta1"][-1])), ".1f")
