"""The generator: writes `atvsim.core.layout`'s declaration into the core modules as integer constants.

Each layout's constants sit in its module between two marker lines
(`begin_marker`, `end_marker`); `write` rewrites those blocks, `stale` lists the
files whose blocks differ from what it would write. Run it as
``python -m atvsim.core.layoutgen --write`` (or ``--check``); while a block is
missing, so that the package cannot import, as ``python src/atvsim/core/layoutgen.py --write``.
"""

from __future__ import annotations

import sys
from pathlib import Path

if __package__:
    from .layout import LAYOUTS, Layout, Mark, Note, Reserve, Slot
    from .slots import labels, positions
else:  # run as a file (python src/atvsim/core/layoutgen.py): works while the package cannot import
    from layout import LAYOUTS, Layout, Mark, Note, Reserve, Slot  # type: ignore[no-redef]
    from slots import labels, positions  # type: ignore[no-redef]


def _comment(it: Slot | Mark) -> str:
    if isinstance(it, Mark):
        return it.description
    text = it.description
    if isinstance(it.size, str):
        text = f"{text} ({it.size} slots)"
    elif it.size > 1:
        text = f"{text} ({it.size} slots{', one per track 1L 1R 2L 2R' if it.label.endswith('*') else ''})"
    return f"{text}, {it.unit}" if it.unit else text


def block(layout: Layout) -> list[str]:
    """The generated lines of ``layout`` (between its markers)."""
    lines = [f"# {layout.title} (declared in atvsim.core.layout.{layout.key.upper()})"]
    for it, at in positions(layout):
        if isinstance(it, Note):
            lines.append(f"# {it.text}")
        elif isinstance(it, Reserve):
            lines.append(f"# slots {at}-{it.until - 1}: {it.description}" if it.until > at else "")
        elif it.name:
            lines.append(f"{it.name} = {at}  #: {_comment(it)}")
    if layout.names:
        lines.append(f"{layout.names} = (")
        row = "   "
        for lab in labels(layout):
            item = f' "{lab}",'
            if len(row) + len(item) > 110:
                lines.append(row)
                row = "   "
            row += item
        lines += [row, ")"]
    return [ln for ln in lines if ln]


def begin_marker(layout: Layout) -> str:
    return f"# <generated layout {layout.key}: python -m atvsim.core.layoutgen --write; do not edit>"


def end_marker(layout: Layout) -> str:
    return f"# </generated layout {layout.key}>"


CORE_DIR = Path(__file__).resolve().parent


def rendered(text: str, layouts: list[Layout], where: str) -> str:
    """``text`` (a module's source) with the generated blocks of ``layouts`` rewritten."""
    lines = text.split("\n")
    for layout in layouts:
        begin, end = begin_marker(layout), end_marker(layout)
        if lines.count(begin) != 1 or lines.count(end) != 1:
            raise ValueError(f"{where}: needs exactly one line {begin!r} and one {end!r}")
        i, j = lines.index(begin), lines.index(end)
        lines[i + 1 : j] = block(layout)
    return "\n".join(lines)


def modules() -> dict[Path, list[Layout]]:
    """The module files with generated blocks, and their layouts."""
    out: dict[Path, list[Layout]] = {}
    for layout in LAYOUTS:
        out.setdefault(CORE_DIR / f"{layout.module}.py", []).append(layout)
    return out


def stale() -> list[Path]:
    """The module files whose generated blocks are not what `block` writes now."""
    return [f for f, lays in modules().items() if rendered(f.read_text(), lays, f.name) != f.read_text()]


def write() -> list[Path]:
    """Rewrite the generated blocks; returns the files that changed."""
    changed = stale()
    for f in changed:
        f.write_text(rendered(f.read_text(), modules()[f], f.name))
    return changed


def main(argv: list[str] | None = None) -> int:
    args = sys.argv[1:] if argv is None else argv
    if args == ["--write"]:
        for f in write():
            print(f"rewrote {f.name}")
        return 0
    if args == ["--check"]:
        bad = stale()
        for f in bad:
            print(f"{f.name}: generated layout blocks are stale; run python -m atvsim.core.layoutgen --write")
        return 1 if bad else 0
    print("usage: python -m atvsim.core.layoutgen --write | --check", file=sys.stderr)
    return 2



if __name__ == "__main__":
    raise SystemExit(main())
