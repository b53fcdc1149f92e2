"""Every figure the package writes, read as a reviewer would (`figure_check.problems`): no text over
another text, nothing cut off, every axis ``quantity / unit``, no ``2x10^0`` ticks or offset texts,
legends off the data and every line keyed.

The figures are caught where the package writes them: `Figure.savefig` is wrapped for the test, and
the commands and reproductions run as a user runs them, on small runs (short manoeuvre files, few
angles) so that the whole file stays within about a minute. `test_every_figure_writer_is_rendered`
fails when a module starts writing figures that no test here renders.
"""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from figure_check import label_problem, problems
from matplotlib.figure import Figure

import atvsim
from atvsim.cli import main

SRC = Path(atvsim.__file__).parent
EXAMPLES = Path(__file__).parents[1] / "examples"
FIT_INPUTS = Path(__file__).resolve().parent / "fit_inputs"
VEH = atvsim.preset("paper-fig5")

#: The modules that write figures (a call of `atvsim.plot.save_png`), and the test that renders each.
WRITERS = {"cli/maneuver.py": "test_maneuver_figures", "cli/path.py": "test_path_and_simulate_figures",
           "cli/simulate.py": "test_path_and_simulate_figures", "cli/steady.py": "test_steady_figure",
           "cli/stability.py": "test_root_locus_figures", "paper/figures.py": "test_reproduce_figures_and_report",
           "paper/soils.py": "test_soil_figures_and_report", "animate.py": "test_animation_frames_to_scale_with_a_key",
           "cli/_fitting.py": "test_fit_figures", "paper/snow.py": "test_snow_figures"}


@pytest.fixture
def saved(monkeypatch):
    """The problems of every figure saved while the test runs: a list of (file name, problems)."""
    found: list[tuple[str, list[str]]] = []
    original = Figure.savefig

    def savefig(self, fname, *args, **kw):
        name = getattr(fname, "name", None) or str(fname)
        found.append((name, problems(self)))
        return original(self, fname, *args, **{**kw, "dpi": 30})  # still written, but cheaply

    monkeypatch.setattr(Figure, "savefig", savefig)
    return found


def _clean(found, expected: int) -> None:
    assert len(found) == expected, [n for n, _ in found]
    bad = {name: p for name, p in found if p}
    assert not bad, "\n".join(f"{n}:\n  " + "\n  ".join(p) for n, p in bad.items())


# ------------------------------------------------------------------------------------------ the checker
def test_the_checker_finds_what_a_reviewer_finds():
    """Each check fails on a figure built with the fault (so a clean result means something)."""
    from atvsim.plot import new_figure

    assert label_problem("steer moment M / (N m)") is None and label_problem("slip / 1") is None
    assert label_problem("steer moment M / N m")  # a unit with a space needs parentheses
    assert label_problem("min. load / mean load")  # 'mean load' is no unit
    assert label_problem("tractive efficiency")
    x = np.linspace(1.5, 13.0, 50)  # less than a decade on a log axis: minor ticks labelled 2x10^0 ...
    fig, axes = new_figure(1, 2, figsize=(6, 3))
    for k in range(12):
        axes[0].plot(x, x + k, label=f"a long legend entry number {k}")
    axes[0].legend()  # inside, over the lines
    axes[0].set_xscale("log")  # ticks 2x10^0, 3x10^0, ... that collide
    axes[0].set_ylabel("sprocket power / W")
    axes[1].plot(x, 1e5 + 1e-3 * x)  # an offset text
    axes[1].set_xlabel("x / m")
    axes[1].text(5, 1e5 + 0.005, "a note over the line")
    found = "\n".join(problems(fig))
    for what in ("overlaps", "lies over the data", "takes", "mixed form", "offset text", "is not 'quantity / unit'"):
        assert what in found, what
    fig, ax = new_figure()
    ax.plot(x, x, "-")
    ax.plot(x, 2 * x, "--")  # two styles and no legend
    ax.set_xlabel("x / m")
    ax.set_ylabel("y / m")
    assert any("in no legend" in p for p in problems(fig))


def test_every_figure_writer_is_rendered():
    """Every module that saves a figure is in `WRITERS`, with a test of this file that renders it."""
    writers = {str(p.relative_to(SRC)) for p in SRC.rglob("*.py")
               if re.search(r"(?<!def )\bsave_png\(|\.savefig\(|buffer_rgba\(", p.read_text()) and p.name != "plot.py"}
    assert writers == set(WRITERS)
    for test in WRITERS.values():
        assert callable(globals()[test])


# ------------------------------------------------------------------------------------------ the paper
@pytest.mark.slow
def test_reproduce_figures_and_report(saved, tmp_path, monkeypatch):
    from atvsim.paper import figures as F

    small = {"fig7": lambda v: F.fig7_data(v, t_alpha=(1.0, 10.0)), "steady": lambda v: F.steady_data(v, n=4),
             "skid": lambda v: F.skid_data(v, n=4)}
    for name, data in small.items():
        monkeypatch.setitem(F.FIGURES, name, (data, F.FIGURES[name][1]))
    F.reproduce(tmp_path, list(F.FIGURES))
    _clean(saved, len(F.FIGURES))
    report = (tmp_path / "REPORT.md").read_text()
    # the units of the parameter table, by hand (track inertias were once written in m)
    for sym, unit in {"m1": "kg", "I1z": "kg m^2", "Jt1": "kg m^2", "Jt2": "kg m^2", "n1": "-", "L1H": "m",
                      "b1": "m", "rs1": "m"}.items():
        assert re.search(rf"^\| {sym} \| [-0-9.e+]+ \| {re.escape(unit)} \|$", report, re.M), sym
    _no_value_for_a_state_that_does_not_exist(pd.read_csv(tmp_path / "formulations.csv"), F._plot_formulations)


def _no_value_for_a_state_that_does_not_exist(df, plot):
    """The formulations figure marks the speeds without a steady turn on the axis, at no value."""
    st = df[df.case == "steady"]
    bad = st[~st.converged.astype(bool)]
    assert len(bad) > 0  # the consistent formulation has no steady turn at 3 m/s (lift-off): the case checked
    fig = plot(df, VEH)
    for ax, col in zip(fig.axes[:3], ("R1_m", "M_Nm", "load_margin")):
        marks = [ln for ln in ax.lines if not ln.get_transform().contains_branch(ax.transData)]
        assert sorted(x for ln in marks for x in ln.get_xdata()) == sorted(bad.speed_m_s)  # each speed marked
        for line in ax.lines:
            if line in marks:
                continue
            pts = {(round(float(a), 9), round(float(b), 9)) for a, b in line.get_xydata()}
            for _, r in bad.iterrows():
                assert (round(r.speed_m_s, 9), round(float(r[col]), 9)) not in pts, (col, r.speed_m_s)


@pytest.mark.slow
def test_soil_figures_and_report(saved, tmp_path, monkeypatch):
    from atvsim.paper import soils as S

    two = ("dry-sand", "snow-us")  # the soil with the largest slips and the one with the smallest
    small = {"drawbar": lambda v: S.drawbar_data(v, two), "steady": lambda v: S.steady_data(v, two),
             "skid": lambda v: S.skid_data(v, two), "fig7_soil": lambda v: S.fig7_soil_data(v, t_end=15.0)}
    outputs = tuple((n, small[n], p) for n, _, p in S.OUTPUTS)
    monkeypatch.setattr(S, "OUTPUTS", outputs)
    S.reproduce_soils(tmp_path)
    _clean(saved, len(outputs))
    report = (tmp_path / "REPORT.md").read_text()
    assert re.search(r"^\| Jt1 \| [-0-9.e+]+ \| kg m\^2 \|$", report, re.M)


@pytest.mark.slow
def test_snow_figures(saved, tmp_path, monkeypatch):
    from atvsim.paper import snow as S

    monkeypatch.setattr(S, "SOILS", ("snow-us", "lete-sand"))  # the deepest sinkage and the shallowest
    S.reproduce_snow(tmp_path)
    _clean(saved, len(S.OUTPUTS))


# ------------------------------------------------------------------------------------------ the commands
@pytest.mark.slow
def test_root_locus_figures(saved, tmp_path, capsys):
    for extra in ([], ["--alpha", "0.4"]):
        out = tmp_path / f"locus{len(extra)}.png"
        assert main(["stability", "--speed", "0.5,2,4", *extra, "--plot", str(out)]) == 0
    _clean(saved, 2)
    capsys.readouterr()


def test_root_locus_zooms_on_the_slow_modes():
    """Straight running: the three friction modes near -3e5 1/s are left out and counted, the slow ones shown."""
    from atvsim.analysis.linearize import plot_eigen_locus
    from atvsim.plot import new_figure

    rows = [{"speed_m_s": s, "real_1_s": re_, "imag_1_s": im, "converged": True}
            for s in (1.0, 2.0) for re_, im in ((-2.9e5, 0), (-2.4e5, 0), (-0.1 * s, 0), (-0.3, 0.5), (-0.3, -0.5))]
    fig, ax = new_figure()
    plot_eigen_locus(pd.DataFrame(rows), ax)
    lo, hi = ax.get_xlim()
    assert -1.0 < lo < -0.3 and 0.0 < hi < 0.2  # the slow modes fill the axes
    legend = " ".join(t.get_text() for t in ax.get_legend().get_texts())
    assert "4 fast poles (2 per speed)" in legend and "-290" in legend
    assert len(ax.collections[0].get_offsets()) == 6  # the slow ones, both speeds
    assert not problems(fig)


@pytest.mark.slow
def test_steady_figure(saved, tmp_path, capsys):
    assert main(["steady", "--alpha", "0.2:0.8:3", "--speed", "1,2", "--plot", str(tmp_path / "s.png")]) == 0
    _clean(saved, 1)
    capsys.readouterr()


@pytest.mark.slow
def test_fit_figures(saved, tmp_path, capsys):
    """`atvsim fit --plot` (measured against fitted, residuals) and `atvsim fit-drawbar --plot`."""
    assert main(["fit", str(FIT_INPUTS / "log.csv"), "--scenario", str(FIT_INPUTS / "scenario.toml"),
                 "--params", "terrain.mu,terrain.f_r", "--plot", str(tmp_path / "fit.png")]) == 0
    assert main(["fit-drawbar", str(FIT_INPUTS / "pull.csv"), "--vehicle", "paper-fig5", "--soil", "dry-sand",
                 "--params", "phi,K", "--plot", str(tmp_path / "pull.png")]) == 0
    _clean(saved, 2)
    capsys.readouterr()


@pytest.mark.slow
def test_path_and_simulate_figures(saved, tmp_path, capsys):
    assert main(["path", "--steer", "ramp:0.2618:0.7854:10", "--t-end", "30", "--out", str(tmp_path / "p.csv"),
                 "--plot", str(tmp_path / "p.png")]) == 0
    scenario = (EXAMPLES / "fig7-ramp-soft.toml").read_text().replace("t_end = 50.0", "t_end = 15.0")
    (tmp_path / "short.toml").write_text(scenario)
    assert main(["simulate", str(tmp_path / "short.toml"), "--out", str(tmp_path / "s.csv"),
                 "--plot", str(tmp_path / "s.png")]) == 0
    _clean(saved, 2)
    capsys.readouterr()


MANEUVERS = {
    "steady-circle": "settle_time = 3.0\nlaps = 0.25\ndt = 0.1\n",
    "double-lane-change": "lead_in = 5.0\nlead_out = 8.0\ndt = 0.05\n",
    "side-slope": "distance = 4.0\ntolerance = 0.05\ndt = 0.2\n",
    "grade-climb": "distance = 3.0\ntolerance = 0.05\ndt = 0.2\n",
}


@pytest.mark.slow
@pytest.mark.parametrize("kind", MANEUVERS)
def test_maneuver_figures(kind, saved, tmp_path, capsys):
    spec = tmp_path / f"{kind}.toml"
    spec.write_text(f'kind = "{kind}"\n' + MANEUVERS[kind])
    assert main(["maneuver", str(spec), "--out", str(tmp_path)]) == 0
    _clean(saved, 1)
    capsys.readouterr()


# ------------------------------------------------------------------------------------------ the library
@pytest.mark.slow
def test_time_response_plots():
    from atvsim.plot import new_figure

    steer = atvsim.PrescribedSteer(alpha=atvsim.Ramp(start=0.3, stop=0.5, duration=4.0))
    model = atvsim.Model(VEH, atvsim.FirmGround(), atvsim.SpeedHold(speed=1.0), steer)
    run = atvsim.simulate(model, 6.0, method="ros4", dt=0.1)
    fig, axes = new_figure(2, 2, figsize=(10, 8.5))
    run.plot(axes=axes)
    assert not problems(fig)
    path = atvsim.simulate_path(VEH, atvsim.Ramp(start=0.3, stop=0.6, duration=5.0), 1.0, 20.0, dt=0.1)
    fig, ax = new_figure()
    path.plot(ax=ax)
    assert not problems(fig)
    batch = atvsim.simulate_batch(model, 4.0, vary={"vehicle.L2H": [0.5, 0.6, 0.7]}, dt=0.1, trajectories=True)
    fig, ax = new_figure()
    batch.plot(ax=ax)
    assert not problems(fig)


@pytest.mark.slow
def test_animation_frames_to_scale_with_a_key():
    from atvsim.animate import snapshot

    steer = atvsim.PrescribedSteer(alpha=atvsim.Ramp(start=0.3, stop=0.5, duration=4.0))
    run = atvsim.simulate(atvsim.Model(VEH, atvsim.FirmGround(), atvsim.SpeedHold(speed=1.0), steer), 5.0,
                          method="ros4", dt=0.1)
    for kw in ({}, {"view": "fit"}, {"size": (320, 240)}, {"time": 1.0}):
        fig = snapshot(run, **kw)
        assert not problems(fig), kw
        key = " ".join(t.get_text() for t in fig.legends[0].get_texts())
        assert "tracks, 0.1 m wide" in key and "front unit" in key and "grid" in key  # b1 = b2 = 0.10 m
    bare = VEH.replace(b1=None, b2=None)  # no track widths: drawn as a fraction of the gauge, and the key says so
    run2 = atvsim.simulate(atvsim.Model(bare, atvsim.FirmGround(), atvsim.SpeedHold(speed=1.0), steer), 1.0,
                           method="ros4", dt=0.1)
    fig = snapshot(run2)
    assert "m wide (assumed)" in " ".join(t.get_text() for t in fig.legends[0].get_texts())
    assert not problems(fig)
