"""docs/snow.md: the vehicle on snow (atvsim.paper.snow, as `atvsim reproduce soils` writes it into snow/)."""

from __future__ import annotations

from generate import Output, Workspace, section

FIGURES = ("drawbar", "turns", "skid")


@section("snow", ("snow.md",), figures=tuple(f"snow-{n}.png" for n in FIGURES))
def snow(out: Output, ws: Workspace) -> None:
    """reproduce_snow into the workspace (the files of `atvsim reproduce soils --out soils` in soils/snow/), its
    tables and figures, the fresh-against-followed numbers on U.S. snow read back from its CSV files, and
    the drawbar pull at the spot slip with bulldozing on (the model's option that the case leaves off)."""
    import pandas as pd

    from atvsim.analysis.drawbar import drawbar_curve
    from atvsim.paper import snow as S

    folder = ws.path / "soils" / "snow"
    S.reproduce_snow(folder)
    data = {n: pd.read_csv(folder / f"{n}.csv") for n in FIGURES}
    for name, table in S.report_tables(data).items():
        out.snippet(f"snow-{name}", table)
    for n in FIGURES:
        out.figure(f"snow-{n}.png", folder / f"{n}.png")
    out.num("slip", S.SPOT_SLIP, "g")
    out.num("alpha", S.SPOT_ALPHA, "g")
    for vehicle, d in S.us_snow_summary(data).items():
        key = vehicle.split("-")[0]  # paper, bv206
        for ruts in S.RUTS:
            out.num(f"{key}.dp_{ruts}", d[f"dp_{ruts}"], ".0f")
            out.num(f"{key}.compaction_{ruts}", d[f"compaction_{ruts}"], ".0f")
            out.num(f"{key}.compaction_{ruts}_pct", 100 * d[f"compaction_{ruts}"] / d["weight"], ".1f")
            out.num(f"{key}.compaction_rear_{ruts}", d[f"compaction_rear_{ruts}"], ".0f")
            out.num(f"{key}.turn_power_{ruts}", d[f"turn_power_{ruts}"], ".0f")
            out.num(f"{key}.turn_compaction_{ruts}", d[f"turn_compaction_power_{ruts}"], ".0f")
        out.num(f"{key}.dp_gain_pct", 100 * (d["dp_follow"] - d["dp_fresh"]) / d["dp_fresh"], ".0f")
        out.num(f"{key}.turn_saving_pct", 100 * (1 - d["turn_power_follow"] / d["turn_power_fresh"]), ".0f")
        out.num(f"{key}.R1", d["turn_R1_follow"], ".1f")
        out.num(f"{key}.sinkage_front", 1e3 * d["sinkage_front_fresh"], ".0f")
        out.num(f"{key}.sinkage_rear", 1e3 * d["sinkage_rear_fresh"], ".0f")
        on = drawbar_curve(vehicle, "snow-us", [S.SPOT_SLIP], bulldozing=True).iloc[0]
        out.num(f"{key}.dp_bulldozing", on.drawbar_pull_N, ".0f")
    sk = data["skid"]
    ok = sk[sk.converged_articulated & sk.converged_skid]
    ratio = ok.power_skid_W / ok.power_articulated_W
    out.num("skid.pairs", len(ok), ".0f")
    out.num("skid.all", len(sk), ".0f")
    out.num("skid.more", int((ratio > 1).sum()), ".0f")
    out.num("skid.ratio_min", ratio.min(), ".1f")
    out.num("skid.ratio_max", ratio.max(), ".1f")
    out.num("skid.verdict", "holds for both vehicles on every soil here" if (ratio > 1).all() and len(ok) == len(sk)
            else "does not hold everywhere here (the table names the soils)")
    tu = data["turns"]
    out.num("turns.unsolved", int((~tu.converged.astype(bool)).sum()), ".0f")
    out.num("turns.all", len(tu), ".0f")
    ok = tu[tu.converged.astype(bool)]
    balance = float((ok.power_W - ok.sliding_power_W - ok.compaction_power_W).abs().max() / ok.power_W.abs().max())
    out.num("turns.balance", "1e-6" if balance < 1e-6 else f"{balance:.0e}")  # a bound: stable against CSV rounding
