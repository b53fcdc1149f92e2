"""``atvsim simulate --rut-map FILE.png --ruts-out FILE.nc|.csv``: the rut record of a soil scenario."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from helpers import run_main

ROOT = Path(__file__).resolve().parents[2]


def _scenario(tmp_path: Path, name: str, t_end: float) -> Path:
    """A copy of a shipped example, shortened to ``t_end`` seconds."""
    text = (ROOT / "examples" / name).read_text()
    lines = [f"t_end = {t_end}" if ln.startswith("t_end =") else ln for ln in text.splitlines()]
    path = tmp_path / name
    path.write_text("\n".join(lines) + "\n")
    return path


def test_simulate_writes_the_rut_map_and_record(tmp_path, capsys):
    import xarray as xr

    sc = _scenario(tmp_path, "fig7-ramp-dry-sand.toml", 1.5)
    out, png, nc, csv = (tmp_path / f for f in ("run.csv", "ruts.png", "ruts.nc", "ruts.csv"))
    code, _, err = run_main(["simulate", str(sc), "--out", str(out), "--rut-map", str(png), "--ruts-out", str(nc)],
                            capsys)
    assert code == 0, err
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    with xr.open_dataset(nc, engine="scipy") as rec:
        assert {"depth", "track_index", "share_2L", "cover_2R"} <= set(rec.variables)
        assert rec["depth"].max() > 0
        notes = rec.attrs["notes"]
    assert "note: rear cover" in err and notes  # the rear unit starts off the ruts the current motion assumes
    code, _, err = run_main(["simulate", str(sc), "--out", str(tmp_path / "b.csv"), "--ruts-out", str(csv)], capsys)
    assert code == 0, err
    table = pd.read_csv(csv)
    assert list(table.columns) == ["x_m", "y_m", "depth_m", "track"]
    assert set(table.track) <= {"1L", "1R", "2L", "2R"} and np.all(table.depth_m > 0)


def test_simulate_rut_outputs_refused_cleanly(tmp_path, capsys):
    firm = _scenario(tmp_path, "fig7-ramp-firm.toml", 0.5)
    code, _, err = run_main(["simulate", str(firm), "--out", str(tmp_path / "f.csv"), "--rut-map",
                             str(tmp_path / "r.png")], capsys)
    assert code == 2 and "soil terrain" in err and "\n" not in err
    assert not (tmp_path / "f.csv").exists()  # refused before the run
    sand = _scenario(tmp_path, "fig7-ramp-dry-sand.toml", 0.5)
    code, _, err = run_main(["simulate", str(sand), "--out", str(tmp_path / "s.csv"), "--ruts-out",
                             str(tmp_path / "r.txt")], capsys)
    assert code == 2 and "--ruts-out" in err and ".nc or .csv" in err
    kept = tmp_path / "kept.nc"
    kept.write_text("mine")
    code, _, err = run_main(["simulate", str(sand), "--out", str(tmp_path / "s.csv"), "--ruts-out", str(kept)],
                            capsys)
    assert code == 2 and "exists" in err and kept.read_text() == "mine"
    code, _, err = run_main(["simulate", str(sand), "--out", str(tmp_path / "s.csv"), "--ruts-out",
                             str(tmp_path / "s.csv")], capsys)
    assert code == 2 and "same file" in err


@pytest.mark.parametrize("flag", ["--rut-map", "--ruts-out"])
def test_simulate_help_names_the_rut_flags(flag, capsys):
    code, out, _ = run_main(["simulate", "--help"], capsys)
    assert code == 0 and flag in out


@pytest.mark.slow
def test_the_terramechanics_page_rut_command_runs_as_written(tmp_path, capsys):
    import re
    import shutil

    page = (ROOT / "docs" / "terramechanics.md").read_text()
    (cmd,) = [c for c in re.findall(r"^atvsim simulate .*$", page, re.M) if "--rut-map" in c]
    shutil.copytree(ROOT / "examples", tmp_path / "examples")
    argv = cmd.split()[1:]
    argv = [str(tmp_path / a) if a.startswith("examples/") or a.startswith("fig7-") else a for a in argv]
    code, _, err = run_main(argv, capsys)
    assert code == 0, err
    assert (tmp_path / "fig7-ruts.png").stat().st_size > 0 and (tmp_path / "fig7-ruts.nc").stat().st_size > 0
