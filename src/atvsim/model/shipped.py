"""The data files shipped with atvsim (``atvsim/presets``): their names, and one reader for a name or a file.

Vehicles sit at the top of ``presets``, soils in ``presets/soils``, terrains in
``presets/terrain``, steering hardware in ``presets/steering``; each reader
(`atvsim.model.vehicle.load_vehicle`, `atvsim.model.soil.load_soil`, ...) is
`load` with its folder, its table name and its ``from_dict``.
"""

from __future__ import annotations

import os
from collections.abc import Callable, Mapping
from importlib import resources
from typing import Any, TypeVar

from ..io import read_toml, resolve_input

__all__ = ["names", "load"]

T = TypeVar("T")


def names(folder: str = "") -> list[str]:
    """Names (file stems) of the TOML files shipped in ``presets/<folder>``, sorted."""
    base = resources.files("atvsim.presets")
    files = (base.joinpath(folder) if folder else base).iterdir()
    return sorted(f.name[: -len(".toml")] for f in files if f.name.endswith(".toml"))


def load(ref: str | os.PathLike[str], *, folder: str, what: str, reader: Callable[[dict[str, Any], str], T],
         table: str | None = None, aliases: Mapping[str, str] | None = None, label: str | None = None) -> T:
    """What ``ref`` names: a shipped file of ``presets/<folder>`` by name, or a TOML file.

    Parameters
    ----------
    ref : str or path-like
        A shipped name (or one of its ``aliases``) or a path (`atvsim.io.resolve_input`).
    folder : str
        The folder below ``presets`` ("" for the top).
    what : str
        What is named, for the messages (``"soil"``, ``"terrain preset"``).
    reader : callable
        ``reader(data, where)`` builds the object from the file's table; ``where`` names the file.
    table : str, optional
        A file may hold the data at its top level or in this one table (``[soil]``).
    aliases : mapping, optional
        Other names of the shipped files.
    label : str, optional
        How a shipped file is named in the messages of ``reader`` (default ``what``).

    Raises
    ------
    ConfigError
        An unknown name, a missing or malformed file, or what ``reader`` rejects.
    """
    found = resolve_input(ref, names=names(folder), what=what, aliases=aliases)
    if isinstance(found, str):
        path = resources.files("atvsim.presets").joinpath(*([folder] if folder else []), f"{found}.toml")
        with resources.as_file(path) as f:
            return reader(read_toml(f), f"{label or what} {found}")
    data = read_toml(found)
    if table is not None and table in data and isinstance(data[table], dict) and len(data) == 1:
        data = data[table]
    return reader(data, str(found))
