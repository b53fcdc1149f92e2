"""Result objects of time simulations: named time series with table, file and plot export."""

from __future__ import annotations

import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from .errors import ConfigError
from .io import atomic_write, parquet_bytes, write_bytes_atomic

__all__ = ["SimulationResult", "EventRecord"]


@dataclass(frozen=True)
class EventRecord:
    """An event that occurred during a run.

    Attributes
    ----------
    name : str
        E.g. ``"lift-off"``, ``"articulation-limit"``, ``"stall"``.
    time : float
        s.
    terminal : bool
        Whether it stopped the run.
    message : str
        What happened, in words.
    """

    name: str
    time: float
    terminal: bool
    message: str


@dataclass(frozen=True, eq=False)
class SimulationResult:
    """Time series of a dynamic simulation (:func:`atvsim.simulate`).

    Columns carry their units in their names (``t_s``, ``x1_m``, ``M_Nm``,
    ``N1L_k1_N``...); :attr:`columns` lists them and ``result["R1_m"]`` returns
    one. Attribute access works for the column stem too (``result.x1``).

    Attributes
    ----------
    data : dict of str to numpy.ndarray
        Every time series.
    success : bool
        False if the integrator failed (only with ``raise_on_failure=False``).
    status : str
        ``"completed"``, ``"event"`` (a terminal event stopped the run) or ``"failed"``.
    message : str
        Human-readable summary.
    events : list of EventRecord
    vehicle, terrain, drive, steer
        The inputs of the run.
    """

    data: dict[str, np.ndarray]
    success: bool
    status: str
    message: str
    events: list[EventRecord] = field(default_factory=list)
    vehicle: Any = None
    terrain: Any = None
    drive: Any = None
    steer: Any = None
    nfev: int = 0

    @property
    def columns(self) -> list[str]:
        """Names of all time series."""
        return list(self.data)

    @property
    def time(self) -> np.ndarray:
        """Output times, s."""
        return self.data["t_s"]

    def __getitem__(self, name: str) -> np.ndarray:
        try:
            return self.data[name]
        except KeyError:
            raise KeyError(f"no column {name!r}; columns are {', '.join(self.data)}") from None

    def __getattr__(self, name: str) -> np.ndarray:
        data = object.__getattribute__(self, "data")
        for col in data:
            if col == name or col.rsplit("_", 1)[0] == name or _stem(col) == name:
                return data[col]  # type: ignore[no-any-return]
        raise AttributeError(name)

    def to_pandas(self) -> pd.DataFrame:
        """All time series as a DataFrame (one row per output time)."""
        return pd.DataFrame(self.data)

    def to_csv(self, path: str | os.PathLike[str], *, force: bool = True) -> Path:
        """Write the table as CSV atomically (``force=False`` refuses to overwrite)."""
        df = self.to_pandas()
        return atomic_write(path, lambda fh: df.to_csv(fh, index=False, float_format="%.10g"), force=force)

    def to_parquet(self, path: str | os.PathLike[str], *, force: bool = True) -> Path:
        """Write the table as Parquet (pyarrow) atomically."""
        return write_bytes_atomic(path, parquet_bytes(self.to_pandas()), force=force)

    def save(self, path: str | os.PathLike[str], *, force: bool = True) -> Path:
        """Write CSV or Parquet by the file's suffix (``.csv``, ``.parquet``)."""
        suffix = Path(path).suffix.lower()
        if suffix == ".csv":
            return self.to_csv(path, force=force)
        if suffix in (".parquet", ".pq"):
            return self.to_parquet(path, force=force)
        raise ConfigError(f"output {str(path)!r}: unknown format {suffix!r}; use .csv or .parquet")

    def plot(self, axes: Any = None) -> Any:
        """Four panels: path, speeds, alpha and steer moment, load margin.

        Parameters
        ----------
        axes : sequence of 4 matplotlib Axes, optional
            Drawn on if given; otherwise a new figure.

        Returns
        -------
        numpy.ndarray of matplotlib.axes.Axes
        """
        from .plot import plot_simulation

        return plot_simulation(self, axes=axes)


def _stem(col: str) -> str:
    for unit in ("_m_s2", "_rad_s2", "_m_s", "_rad_s", "_rad", "_Nm", "_N_m", "_N", "_m", "_s"):
        if col.endswith(unit):
            return col[: -len(unit)]
    return col
