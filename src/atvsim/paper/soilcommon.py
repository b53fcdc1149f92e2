"""What the soil study (`atvsim.paper.soils`) and the snow case (`atvsim.paper.snow`) share: the speed of
their turns, a colour per soil with one legend for colours and curve kinds, and the table of soil values."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from ..model.soil import load_soil
from ..plot import legend_outside

__all__ = ["SPEED", "soil_colours", "soil_key", "soil_table"]

#: Front CG speed, m/s (the seed paper's).
SPEED = 1.0


def soil_colours(names: Any) -> dict[str, str]:
    """A matplotlib colour cycle entry per distinct soil name, in order of first appearance."""
    return {str(n): f"C{k}" for k, n in enumerate(dict.fromkeys(str(x) for x in names))}


def soil_key(ax: Any, colours: dict[str, str], styles: Sequence[tuple[str, dict[str, Any]]], title: str) -> None:
    """One legend right of ``ax``: a colour per soil, then a style per curve kind (not every pair)."""
    from matplotlib.lines import Line2D

    handles = [Line2D([], [], color=c, lw=2, label=n) for n, c in colours.items()]
    handles += [Line2D([], [], label=lab, **{"color": "0.25", **kw}) for lab, kw in styles]
    legend_outside(ax, handles, title=title)


def soil_table(soils: Sequence[str]) -> str:
    """The Bekker and Janosi-Hanamoto values of ``soils`` (shipped names) with their sources, Markdown."""
    lines = ["| soil | n | k_c (kN/m^(n+1)) | k_phi (kN/m^(n+2)) | c (kPa) | phi (deg) | K (m) | source |",
             "|---|---|---|---|---|---|---|---|"]
    for name in soils:
        s = load_soil(name)
        k = f"{s.K:g} (assumed)" if "K" in s.assumptions else f"{s.K:g}"
        lines.append(f"| {name} | {s.n:g} | {s.k_c:g} | {s.k_phi:g} | {s.c:g} | {s.phi:g} | {k} | {s.source} |")
    notes = [f"- {name}, K: {load_soil(name).assumptions['K']}" for name in soils if "K" in load_soil(name).assumptions]
    return "\n".join(lines) + "\n\nAssumed values:\n\n" + "\n".join(notes) + "\n"
