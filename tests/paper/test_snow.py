"""The snow case (`atvsim.paper.snow`): Bekker's closed forms at static loads, fresh soil against followed
ruts, the power balance of the steady turns, the files, the figures and SNOW.md."""

from __future__ import annotations

import re

import numpy as np
import pandas as pd
import pytest
from figure_check import problems

from atvsim import ConfigError, load_soil, preset
from atvsim.model.assembly import STANDARD_GRAVITY
from atvsim.paper import snow as S


@pytest.fixture(scope="module")
def us_snow():
    """The three tables on U.S. snow for both vehicles (a quarter of the case: about 2 s)."""
    return S.snow_data(soils=("snow-us",))


def _bekker(weight, b, L, soil):
    """Sinkage (m) and the integral ``b k z^(n+1) / (n+1)`` (N) of one track on fresh soil, mean pressure."""
    si = load_soil(soil).si()
    k = si.k_c / b + si.k_phi
    z = (weight / (b * L) / k) ** (1.0 / si.n)
    return z, b * k * z ** (si.n + 1) / (si.n + 1)


@pytest.mark.parametrize("vehicle", S.VEHICLES)
def test_static_compaction_against_bekker_closed_form(us_snow, vehicle):
    """Fresh: every track pays b k z^(n+1) / (n+1); followed, the rigid reloading line (k_u = inf) leaves the
    rear track only the sinkage beyond the front rut: b k (z_r^(n+1) - z_f^(n+1)) / (n+1), 0 when z_r = z_f."""
    veh = preset(vehicle)
    assert load_soil("snow-us").k_u == float("inf")
    zf, rf = _bekker(veh.m1 * STANDARD_GRAVITY / 2, veh.front.track_width, veh.front.contact_length, "snow-us")
    zr, rr = _bekker(veh.m2 * STANDARD_GRAVITY / 2, veh.rear.track_width, veh.rear.contact_length, "snow-us")
    assert veh.front.track_width == veh.rear.track_width  # the rut covers the whole rear track
    db = us_snow["drawbar"]
    fresh = db[(db.vehicle == vehicle) & (db.ruts == "fresh")]
    follow = db[(db.vehicle == vehicle) & (db.ruts == "follow")]
    for t in (fresh, follow):
        assert np.allclose(t.compaction_resistance_front_N, 2 * rf, rtol=1e-9)
        assert np.allclose(t.sinkage_front_m, zf, rtol=1e-9)
    assert np.allclose(fresh.compaction_resistance_rear_N, 2 * rr, rtol=1e-9)
    assert np.allclose(fresh.sinkage_rear_m, zr, rtol=1e-9)
    # rr - rf is b k (z_r^(n+1) - z_f^(n+1)) / (n+1): the same k (equal widths) for both units
    rear_in_rut = rr - rf if zr > zf else 0.0
    assert np.allclose(follow.compaction_resistance_rear_N, 2 * rear_in_rut, rtol=1e-8, atol=1e-9)
    assert np.allclose(follow.sinkage_rear_m, max(zr, zf), rtol=1e-9)
    if veh.m1 == veh.m2:  # the seed paper's vehicle: the rear adds nothing, the resistance halves
        assert np.allclose(follow.compaction_resistance_N, 0.5 * fresh.compaction_resistance_N.to_numpy(), rtol=1e-9)
    else:  # the Bv 206's rear unit is heavier: it still sinks further
        assert zr > zf and (follow.compaction_resistance_rear_N > 0).all()


def test_followed_ruts_change_the_drawbar_pull_by_the_rear_compaction_alone(us_snow):
    """The shear law does not know the ruts: the thrust is the same, and DP gains what the rear unit saves."""
    db = us_snow["drawbar"]
    for vehicle in S.VEHICLES:
        fr = db[(db.vehicle == vehicle) & (db.ruts == "fresh")].reset_index(drop=True)
        fo = db[(db.vehicle == vehicle) & (db.ruts == "follow")].reset_index(drop=True)
        assert np.array_equal(fr.slip, fo.slip)
        assert np.allclose(fr.thrust_N, fo.thrust_N, rtol=1e-12)
        gain = fr.compaction_resistance_rear_N - fo.compaction_resistance_rear_N
        assert (gain > 0).all()
        assert np.allclose(fo.drawbar_pull_N - fr.drawbar_pull_N, gain, rtol=1e-9, atol=1e-9)
        # DP = thrust - compaction (bulldozing off)
        assert np.allclose(fo.drawbar_pull_N, fo.thrust_N - fo.compaction_resistance_N, rtol=1e-12, atol=1e-9)


def test_steady_turns_balance_their_power_and_followed_ruts_cost_less(us_snow):
    """At a steady state on level ground the sprocket power goes into sliding and compaction only; with the
    rear tracks in the front ruts the compaction power, hence the sprocket power, is lower at every angle."""
    tu = us_snow["turns"]
    assert tu.converged.all()
    bal = tu.power_W - tu.sliding_power_W - tu.compaction_power_W
    assert np.allclose(bal, 0.0, atol=1e-6 * tu.power_W.abs().max())
    for vehicle in S.VEHICLES:
        fr = tu[(tu.vehicle == vehicle) & (tu.ruts == "fresh")].reset_index(drop=True)
        fo = tu[(tu.vehicle == vehicle) & (tu.ruts == "follow")].reset_index(drop=True)
        assert list(fr.alpha_rad) == list(S.alphas(vehicle))
        assert (fo.compaction_power_W < fr.compaction_power_W).all()
        assert (fo.power_W < fr.power_W).all()
        # the sprocket powers of the four tracks add up to the vehicle's
        parts = sum(fo[f"sprocket_power_{k}_W"] for k in ("11", "12", "21", "22"))
        assert np.allclose(parts, fo.power_W, rtol=1e-9)


def test_the_us_snow_summary_is_read_at_grid_points(us_snow):
    s = S.us_snow_summary(us_snow)
    assert set(s) == set(S.VEHICLES)
    db = us_snow["drawbar"]
    for vehicle, d in s.items():
        row = db[(db.vehicle == vehicle) & (db.ruts == "follow") & (db.slip == S.SPOT_SLIP)]
        assert len(row) == 1 and d["dp_follow"] == row.drawbar_pull_N.iloc[0]
        assert d["dp_follow"] > d["dp_fresh"] and d["turn_power_follow"] < d["turn_power_fresh"]
    with pytest.raises(ConfigError, match="not a point of the grid"):
        S._at(db, "slip", 0.205)


def test_skid_comparison_on_the_same_soil(us_snow):
    sk = us_snow["skid"]
    tu = us_snow["turns"]
    for vehicle in S.VEHICLES:
        b = sk[sk.vehicle == vehicle]
        assert list(b.alpha_rad) == list(S.alphas(vehicle))
        art = tu[(tu.vehicle == vehicle) & (tu.ruts == "follow")]
        # the articulated side is the steady turn with the ruts followed (the default of SoilGround)
        assert np.allclose(b.power_articulated_W.to_numpy(), art.power_W.to_numpy(), rtol=1e-9)
        assert np.allclose(b.R1_m.to_numpy(), art.R1_m.to_numpy(), rtol=1e-9)


@pytest.mark.slow
def test_reproduce_snow_writes_files_figures_and_report(tmp_path, monkeypatch):
    from matplotlib.figure import Figure

    from atvsim.errors import OutputExistsError

    found = []
    original = Figure.savefig

    def savefig(self, fname, *args, **kw):
        found.append(problems(self))
        axes = [ax for ax in self.axes if ax.has_data()]
        assert all(" / " in ax.get_xlabel() and " / " in ax.get_ylabel() for ax in axes)
        return original(self, fname, *args, **{**kw, "dpi": 30})

    monkeypatch.setattr(Figure, "savefig", savefig)
    monkeypatch.setattr(S, "SOILS", ("snow-us", "dry-sand"))
    out = tmp_path / "snow"
    files = S.reproduce_snow(out, force=False)
    assert [f.name for f in files] == [f.name for f in S.snow_files(out)]
    assert found == [[], [], []]
    text = (out / "SNOW.md").read_text()
    d = S.us_snow_summary({n: pd.read_csv(out / f"{n}.csv") for n in ("drawbar", "turns", "skid")})["paper-fig5"]
    assert f"{d['dp_fresh']:.1f} N on fresh snow, {d['dp_follow']:.1f} N" in text
    assert f"{d['turn_power_fresh']:.1f} W against {d['turn_power_follow']:.1f} W" in text
    assert "Table 2.3" in text and "exceeds the track width" in text and "Bulldozing is off" in text
    assert re.search(r"\| bv206-class \| dry-sand \| [0-9.]+ m \|", text)
    with pytest.raises(OutputExistsError):
        S.reproduce_snow(out, force=False)
    # resumed with one output missing: that one is computed again, the report is the same
    (out / "skid.png").unlink()
    again = S.reproduce_snow(out, force=False, resume=True)
    assert sorted(p.name for p in again) == ["SNOW.md", "skid.csv", "skid.png"]
    assert (out / "SNOW.md").read_text() == text
