"""``atvsim reproduce``: the paper's figures, tables and REPORT.md."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Any

from ..errors import ConfigError
from ..paper.figures import FIGURES
from ._common import PAPER_VEHICLE, VEHICLE_HELP, vehicle

#: The record of a reproduction in progress, in its output folder (removed when it is finished): a run
#: killed midway leaves it, and the same command then finishes what is missing and keeps what is done.
MARKER = ".atvsim-reproduce.json"


def register(sub: Any) -> None:
    """Add the command's parser to ``sub``."""
    r = sub.add_parser("reproduce", help="reproduce the paper's figures (PNG, CSV, REPORT.md); soils: the soil "
                       "study and the snow case",
                       description="Writes the seed paper's figures (fig5, fig6, fig7) and the studies beyond it "
                       "(steady, skid, formulations) with a REPORT.md; 'soils' writes the terramechanics study "
                       "(drawbar pull, steady turns, articulated vs skid steering on soils, Fig. 7 on dry sand) "
                       "with its own REPORT.md, and in OUT/snow the snow case (the paper vehicle and bv206-class "
                       "on the shipped snows and sands, fresh soil against followed ruts, straight and turning, "
                       "articulated vs skid steering; its SNOW.md; always these two presets, whatever --vehicle); "
                       "'all' writes every figure and the soil study into OUT/soils (the snow case into "
                       "OUT/soils/snow). "
                       "An interrupted run is finished by the same command: the figures already written are "
                       "kept, the missing ones computed.")
    r.add_argument("figure", nargs="?", default="all", choices=(*FIGURES, "soils", "all"))
    r.add_argument("--out", required=True, help="output folder")
    r.add_argument("--vehicle", help=VEHICLE_HELP)
    r.add_argument("--force", action="store_true", help="overwrite existing outputs")
    r.set_defaults(func=cmd_reproduce)


def _targets(figure: str, out: Path) -> list[Path]:
    from ..paper.figures import FIGURES
    from ..paper.snow import snow_files
    from ..paper.soils import OUTPUTS

    soils = [out / f"{n}.{e}" for n, _, _ in OUTPUTS for e in ("csv", "png")] + [out / "REPORT.md"]
    soils += snow_files(out / "snow")
    if figure == "soils":
        return soils
    which = list(FIGURES) if figure == "all" else [figure]
    files = [out / f"{n}.{e}" for n in which for e in ("csv", "png")] + [out / "REPORT.md"]
    return files + ([out / "soils" / f.relative_to(out) for f in soils] if figure == "all" else [])


def _resume(args: argparse.Namespace, request: dict[str, Any], out: Path) -> bool:
    """Whether ``out`` holds an unfinished run of this very request (then it is finished, not refused)."""
    from ..io import check_writable, read_text

    marker = out / MARKER
    if marker.is_file() and not args.force:
        try:
            old = json.loads(read_text(marker, what="record"))
        except (ConfigError, ValueError):
            old = None
        if old == request:
            return True
        what = (f"of {old.get('figure')!r} with vehicle {old.get('vehicle_name')!r}" if isinstance(old, dict)
                else "of another request")
        raise ConfigError(f"--out {str(out)!r}: holds an unfinished reproduction {what}; run that command again "
                          "to finish it, or pass --force to replace it")
    if not args.force:
        for t in _targets(args.figure, out):  # refuse before writing anything
            check_writable(t, force=False)
    return False


def cmd_reproduce(args: argparse.Namespace) -> int:
    from .. import __version__
    from ..io import write_text_atomic
    from ..paper.figures import FIGURES, reproduce
    from ..paper.soils import reproduce_soils

    veh = vehicle(args.vehicle) if args.vehicle else None
    out = Path(args.out)
    if out.exists() and not out.is_dir():
        raise ConfigError(f"--out {str(out)!r}: exists and is not a directory")
    used = veh if veh is not None else vehicle(PAPER_VEHICLE)
    request = {"figure": args.figure, "vehicle_name": used.name, "vehicle": used.to_toml(), "version": __version__}
    resume = _resume(args, request, out)
    write_text_atomic(out / MARKER, json.dumps(request, indent=1) + "\n", force=True)
    if args.figure == "soils":
        files = reproduce_soils(out, vehicle=veh, force=args.force, resume=resume, snow=True)
    else:
        which = list(FIGURES) if args.figure == "all" else [args.figure]
        files = reproduce(out, which, vehicle=veh, force=args.force, resume=resume)
        if args.figure == "all":
            files += reproduce_soils(out / "soils", vehicle=veh, force=args.force, resume=resume, snow=True)
    (out / MARKER).unlink(missing_ok=True)
    if resume:
        print(f"finished the interrupted reproduction in {out}: kept the files already there", file=sys.stderr)
    for f in files:
        print(f"wrote {f}", file=sys.stderr)
    return 0
