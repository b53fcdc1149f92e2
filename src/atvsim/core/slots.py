"""Reading `atvsim.core.layout`'s declaration: the offset of every slot, the labels and units of a layout.

`atvsim.core.layoutgen` writes these offsets into the core modules as integer
constants; the outer layers read labels and units here (``atvsim.sim.results.UNITS``).
"""

from __future__ import annotations

if __package__:
    from .layout import LAYOUTS, TRACK_TAGS, Item, Layout, Mark, Reserve, Slot
else:  # imported by layoutgen run as a file (python src/atvsim/core/layoutgen.py)
    from layout import LAYOUTS, TRACK_TAGS, Item, Layout, Mark, Reserve, Slot  # type: ignore[no-redef]


def positions(layout: Layout) -> list[tuple[Item, int]]:
    """Every item of ``layout`` with its offset (the first slot it names, or the offset a mark names)."""
    out, at = [], layout.start
    for item in layout.items:
        if isinstance(item, Reserve):
            if item.until < at:
                raise ValueError(f"{layout.key}: reserve to {item.until} is behind slot {at}")
        out.append((item, at))
        if isinstance(item, Slot):
            at += size_of(item, layout)
        elif isinstance(item, Reserve):
            at = item.until
    return out


def size_of(slot: Slot, layout: Layout) -> int:
    """The number of slots of ``slot``: its count, or the value of the constant it names in another layout."""
    if isinstance(slot.size, int):
        return slot.size
    for other in LAYOUTS:
        if other is not layout and slot.size in (names := constants(other)):
            return names[slot.size]
    raise ValueError(f"{layout.key}.{slot.name}: size {slot.size!r} is no constant of another layout")


def constants(layout: Layout) -> dict[str, int]:
    """The integer constants of ``layout``: each slot's and mark's name and offset."""
    return {it.name: at for it, at in positions(layout) if isinstance(it, Slot | Mark) and it.name}


def labels(layout: Layout) -> tuple[str, ...]:
    """The labels of ``layout``'s slots in slot order (a per-track slot ``q_*`` gives ``q_1L`` ... ``q_2R``)."""
    out: list[str] = []
    for it, _ in positions(layout):
        if isinstance(it, Slot) and it.label:
            out += [it.label.replace("*", t) for t in TRACK_TAGS] if it.label.endswith("*") else [it.label]
    return tuple(out)


def units() -> dict[str, tuple[str, str]]:
    """``{label: (unit, description)}`` of every labelled slot (states, plant inputs, outputs)."""
    out: dict[str, tuple[str, str]] = {}
    for layout in LAYOUTS:
        for it, _ in positions(layout):
            if isinstance(it, Slot) and it.label:
                for lab in labels(Layout("", "", "", (it,))):
                    out.setdefault(lab, (it.unit, it.description))
    return out
