"""One result family for time responses (modelled on python-control's ``TimeResponseData``).

`TimeResponse` holds the output times and, as arrays, the named states,
inputs and outputs of one run, or of many runs (a batch) with a leading trace
axis: ``(runs, time, variable)``. Every variable has a label (``x1``,
``R1``, ``F1L``...) and a unit; as a table column it is named
``<label>_<unit>`` (``x1_m``, ``R1_m``, ``M_Nm``, ``load_margin``), the names
the command line prints. Kinematic paths use the same type.
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from ..errors import ConfigError
from ..core.layout import TRACK_TAGS
from ..core.slots import units as layout_units
from ..io import atomic_write, parquet_bytes, write_bytes_atomic

if TYPE_CHECKING:
    import pandas as pd

__all__ = ["TimeResponse", "EventRecord", "UNITS", "column_name"]

#: Unit of every label: (unit as written, column suffix, description).
UNITS: dict[str, tuple[str, str, str]] = {}


def _unit(labels: Sequence[str], unit: str, tag: str, what: str) -> None:
    for lab in labels:
        UNITS[lab] = (unit, tag, what)


def unit_tag(unit: str) -> str:
    """The column suffix of a unit: ``m/s`` -> ``m_s``, ``N m`` -> ``Nm``, ``m/s^2`` -> ``m_s2``; none for ``1``."""
    return "" if unit in ("1", "") else unit.replace(" ", "").replace("/", "_").replace("^", "")


for _lab, (_u, _what) in layout_units().items():  # states, plant inputs and outputs (atvsim.core.layout)
    _unit((_lab,), _u, unit_tag(_u), _what)
_unit(("v1", "v2"), "m/s", "m_s", "CG speed")
_unit(("yaw_rate1", "yaw_rate2"), "rad/s", "rad_s", "yaw rate")
# hydraulic steering and path following (atvsim.core.artsteer)
_unit(("path_s_hat",), "m", "m", "arc-length state of the path follower")
for _t in TRACK_TAGS:  # the belt states of a torque drive (atvsim.model.drives.BELT_STATES)
    _unit((f"vt_{_t}",), "m/s", "m_s", "belt speed relative to the body")
for _k in (1, 2):
    for _s in ("L", "R"):
        _unit((f"res{_k}{_s}_Fx", f"res{_k}{_s}_Fy"), "N", "N", "ground force on the track, body frame")
        _unit((f"res{_k}{_s}_Mz",), "N m", "Nm", "yaw moment of the ground force about the CG")
        _unit((f"p{_k}{_s}_front", f"p{_k}{_s}_rear"), "N/m", "N_m", "soft-ground pressure at the track end")
        for _w in range(1, 33):
            _unit((f"N{_k}{_s}_k{_w}",), "N", "N", "load under a road wheel (k = 1 in front)")


def column_name(label: str) -> str:
    """The table column of a label: ``<label>_<unit suffix>`` (``x1_m``), or the label if it has no unit."""
    tag = UNITS[label][1] if label in UNITS else ""
    return f"{label}_{tag}" if tag else label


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
class TimeResponse:
    """Named time series of one run or of many runs (traces).

    Attributes
    ----------
    time : numpy.ndarray
        Output times, s, shape (nt,).
    states, inputs, outputs : numpy.ndarray
        Shape (nt, n) for one run, (runs, nt, n) for a batch (rows after a run
        stopped are NaN).
    state_labels, input_labels, output_labels : tuple of str
        Names of the columns of ``states``, ``inputs``, ``outputs``.
    status : str or tuple of str
        ``"completed"``, ``"event"`` (a terminal event stopped the run), ``"failed"``
        (or ``"invalid"`` for a batch run whose parameters failed validation).
    message : str or tuple of str
        What happened, in words.
    success : bool or tuple of bool
        False if the integrator failed.
    events : tuple of EventRecord (or one tuple per run)
    nfev : int or tuple of int
        Right-hand-side evaluations.
    model : Model or None
        The model that was run.
    summary : pandas.DataFrame or None
        One row per run (batches).
    kind : str
        ``"dynamics"`` or ``"path"`` (chooses the plot).
    title : str
        A short description for figures.
    """

    time: np.ndarray
    states: np.ndarray
    inputs: np.ndarray
    outputs: np.ndarray
    state_labels: tuple[str, ...]
    input_labels: tuple[str, ...]
    output_labels: tuple[str, ...]
    status: Any = "completed"
    message: Any = "completed"
    success: Any = True
    events: Any = ()
    nfev: Any = 0
    model: Any = None
    summary: pd.DataFrame | None = None
    kind: str = "dynamics"
    title: str = ""
    _index: dict[str, tuple[int, int]] = field(default_factory=dict, repr=False)

    def __post_init__(self) -> None:
        idx: dict[str, tuple[int, int]] = {}
        for group, labels in enumerate((self.state_labels, self.input_labels, self.output_labels)):
            arr = (self.states, self.inputs, self.outputs)[group]
            if arr.shape[-1] != len(labels):
                raise ValueError(f"{len(labels)} labels for {arr.shape[-1]} columns")
            for k, lab in enumerate(labels):
                idx[lab] = (group, k)
                idx[column_name(lab)] = (group, k)
        self._index.update(idx)

    # ------------------------------------------------------------------ access
    @property
    def ntraces(self) -> int:
        """Number of runs: 0 for a single run, else the length of the trace axis."""
        return 0 if self.states.ndim == 2 else int(self.states.shape[0])

    @property
    def labels(self) -> tuple[str, ...]:
        """Every variable's label: states, inputs, outputs."""
        return (*self.state_labels, *self.input_labels, *self.output_labels)

    @property
    def columns(self) -> list[str]:
        """The table columns: ``t_s`` and every variable's ``<label>_<unit>``."""
        return ["t_s", *(column_name(lab) for lab in self.labels)]

    def unit(self, label: str) -> str:
        """The unit of a variable (``"m"``, ``"m/s"``, ``"1"`` for ratios)."""
        return UNITS[label][0] if label in UNITS else ""

    def __getitem__(self, name: str) -> np.ndarray:
        """A variable by label or column name (``res["R1"]`` or ``res["R1_m"]``); ``"t_s"`` is the time."""
        if name in ("t_s", "time"):
            return self.time
        try:
            group, k = self._index[name]
        except KeyError:
            raise KeyError(f"no variable {name!r}; variables are {', '.join(self.labels)}") from None
        return (self.states, self.inputs, self.outputs)[group][..., k]

    def __getattr__(self, name: str) -> np.ndarray:
        """A variable by its exact label as an attribute (``res.R1``); nothing else is guessed."""
        if name.startswith("_"):
            raise AttributeError(name)
        index = self.__dict__.get("_index", {})
        if name in index and name in (*self.state_labels, *self.input_labels, *self.output_labels):
            return self[name]
        raise AttributeError(f"{type(self).__name__} has no attribute or variable {name!r}")

    def __contains__(self, name: object) -> bool:
        return name in ("t_s", "time") or name in self._index

    def trace(self, run: int) -> TimeResponse:
        """One run of a batch as a single-run response (rows after it stopped dropped)."""
        if self.ntraces == 0:
            raise ConfigError("trace(): this response is a single run")
        if not 0 <= run < self.ntraces:
            raise ConfigError(f"trace({run}): runs are 0..{self.ntraces - 1}")
        keep = ~np.all(np.isnan(self.states[run]), axis=1)

        def pick(x: Any) -> Any:
            return x[run] if isinstance(x, (tuple, list)) else x

        return TimeResponse(time=self.time[keep], states=self.states[run][keep], inputs=self.inputs[run][keep],
                            outputs=self.outputs[run][keep], state_labels=self.state_labels,
                            input_labels=self.input_labels, output_labels=self.output_labels,
                            status=pick(self.status), message=pick(self.message), success=pick(self.success),
                            events=pick(self.events), nfev=pick(self.nfev), model=pick(self.model),
                            kind=self.kind, title=self.title)

    # ------------------------------------------------------------------ export
    def to_pandas(self) -> pd.DataFrame:
        """A table: one row per output time (a batch: per run and time, with a ``run`` column)."""
        import pandas as pd  # imported when needed: pandas takes 0.25 s to import

        if self.ntraces == 0:
            data: dict[str, np.ndarray] = {"t_s": self.time}
            for lab in self.labels:
                data[column_name(lab)] = self[lab]
            return pd.DataFrame(data)
        nr, nt = self.ntraces, self.time.size
        data = {"run": np.repeat(np.arange(nr), nt), "t_s": np.tile(self.time, nr)}
        for lab in self.labels:
            data[column_name(lab)] = self[lab].reshape(nr * nt)
        return pd.DataFrame(data)

    def to_xarray(self) -> Any:
        """An ``xarray.Dataset``: one variable per label (with its unit), dimensions ``time`` (and ``run``)."""
        import xarray as xr

        dims = ("time",) if self.ntraces == 0 else ("run", "time")
        coords: dict[str, Any] = {"time": ("time", self.time, {"units": "s"})}
        if self.ntraces:
            coords["run"] = ("run", np.arange(self.ntraces))
        data = {lab: (dims, self[lab], {"units": self.unit(lab), "long_name": UNITS.get(lab, ("", "", lab))[2]})
                for lab in self.labels}
        attrs = {"title": self.title, "kind": self.kind}
        if self.ntraces == 0:
            attrs.update(status=str(self.status), message=str(self.message))
        return xr.Dataset(data, coords=coords, attrs=attrs)

    def to_csv(self, path: str | os.PathLike[str], *, force: bool = True) -> Path:
        """Write `to_pandas` as CSV atomically (``force=False`` refuses to overwrite)."""
        df = self.to_pandas()
        return atomic_write(path, lambda fh: df.to_csv(fh, index=False, float_format="%.10g"), force=force)

    def to_parquet(self, path: str | os.PathLike[str], *, force: bool = True) -> Path:
        """Write `to_pandas` as Parquet (pyarrow) atomically."""
        return write_bytes_atomic(path, parquet_bytes(self.to_pandas()), force=force)

    def save(self, path: str | os.PathLike[str], *, force: bool = True) -> Path:
        """Write CSV or Parquet by the file's suffix (``.csv``, ``.parquet``)."""
        suffix = Path(path).suffix.lower()
        if suffix == ".csv":
            return self.to_csv(path, force=force)
        if suffix in (".parquet", ".pq"):
            return self.to_parquet(path, force=force)
        raise ConfigError(f"output {str(path)!r}: unknown format {suffix!r}; use .csv or .parquet")

    def animate(self, path: str | os.PathLike[str], **kw: Any) -> Any:
        """Write an animation of one dynamic run (GIF, or MP4 where ffmpeg is available); see `atvsim.animate.animate`."""
        from .. import animate as an

        return an.animate(self, path, **kw)

    def plot(self, ax: Any = None, **kw: Any) -> Any:
        """Plot the response (a path: the CG paths; dynamics: four panels; a batch: the front-CG paths).

        Parameters
        ----------
        ax : matplotlib Axes (a sequence of 4 for the dynamics panels), optional
            Drawn on if given; otherwise a new figure. ``axes=`` is accepted too.
        **kw
            Passed to the plot function (``label`` for a path, ``title`` for a dynamic run).

        Returns
        -------
        The axes drawn on.
        """
        from .. import plot as pl

        if ax is None:
            ax = kw.pop("axes", None)
        if self.ntraces:
            return pl.plot_traces(self, ax=ax, **kw)
        if self.kind == "path":
            return pl.plot_path(self, ax=ax, **kw)
        return pl.plot_simulation(self, axes=ax, **kw)

