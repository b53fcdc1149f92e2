"""Time profiles for inputs: articulation angle alpha(t), speed v(t), ...

Every profile is a small frozen, keyword-only dataclass with vectorised
``value(t)``, ``rate(t)`` and ``acceleration(t)`` and the ``breakpoints`` at
which its derivative is discontinuous (integrators stop there). A jump in the
value itself (a `Step`, or a repeated time in a `Table`) is
reported by `Profile.jumps`.

``parse_profile`` reads the compact command-line form, e.g.
``ramp:0.2618:0.7854:10`` or ``table:steer.csv``.
"""

from __future__ import annotations

import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from .. import _validate as v
from ..core import controls as _cc
from ..core._jit import as_readonly, as_writable
from ..errors import ConfigError

__all__ = [
    "Profile",
    "Constant",
    "Ramp",
    "Step",
    "Sine",
    "Table",
    "parse_profile",
    "profile_from_dict",
    "check_range",
]


#: Largest number of rows of a `Table` profile.
MAX_TABLE_ROWS = 100_000
#: Shortest ramp duration, sine period or gap between two table times, s (rates stay finite).
MIN_DURATION = 1e-6
#: Latest time a profile may name, s (as the longest run, t_end <= 1e7 s).
MAX_TIME = 1e7


class Profile:
    """Base class of the input profiles (see the module docstring).

    A profile describes its law and packs it (`pack`); the law is
    evaluated by the compiled core (``atvsim.core.controls.profile_at``), from
    Python as inside the compiled integrators, so both see the same numbers.
    """

    def pack(self) -> list[float]:
        """The profile in the core's encoding (``atvsim.core.controls``: kind, then its data).

        A profile class that the core cannot evaluate (one that only overrides
        ``value`` in Python) is refused: the laws are evaluated in the core.
        """
        raise ConfigError(f"profile {type(self).__name__} has no core form; use Constant, Ramp, Step, Sine or "
                          "Table (a Table can sample any function of time)")

    def _packed(self) -> np.ndarray:
        arr = self.__dict__.get("_packed_array")
        if arr is None:
            arr = np.asarray(self.pack(), dtype=float)
            self.__dict__["_packed_array"] = arr
        return arr

    def _eval(self, t: Any, k: int) -> Any:
        scalar = isinstance(t, (float, int)) or np.ndim(t) == 0
        tt = as_writable(np.atleast_1d(np.asarray(t, dtype=float)).ravel())
        out = np.empty((tt.size, 3))
        _cc.eval_profile(as_readonly(self._packed()), 0, tt, out)
        if scalar:
            return float(out[0, k])
        return out[:, k].reshape(np.shape(t))

    def value(self, t: Any) -> Any:
        """Value at time ``t`` (s; a number or an array); right-continuous at jumps."""
        return self._eval(t, 0)

    def rate(self, t: Any) -> Any:
        """First time derivative at ``t`` (one-sided, from the right at breakpoints)."""
        return self._eval(t, 1)

    def acceleration(self, t: Any) -> Any:
        """Second time derivative at ``t`` (zero for piecewise-linear profiles)."""
        return self._eval(t, 2)

    @property
    def breakpoints(self) -> tuple[float, ...]:
        """Times (s) where the profile or its rate is discontinuous."""
        return ()

    def jumps(self) -> list[tuple[float, float, float]]:
        """Discontinuities of the value: ``(time, value_before, value_after)``."""
        return []

    def bounds(self) -> tuple[float, float]:
        """Smallest and largest value the profile takes."""
        raise NotImplementedError  # pragma: no cover - interface

    def spec(self) -> str:
        """The compact command-line form of this profile (see `parse_profile`)."""
        raise NotImplementedError  # pragma: no cover - interface


@dataclass(frozen=True, kw_only=True)
class _PiecewiseLinear(Profile):
    """Piecewise-linear through knots; held constant before the first and after the last."""

    times: tuple[float, ...] = field(default=())
    values: tuple[float, ...] = field(default=())

    def pack(self) -> list[float]:
        return [float(_cc.PROFILE_PWL), float(len(self.times)), *map(float, self.times), *map(float, self.values)]

    @property
    def breakpoints(self) -> tuple[float, ...]:
        return tuple(sorted(set(float(x) for x in self.times)))

    def jumps(self) -> list[tuple[float, float, float]]:
        out = []
        for k in range(len(self.times) - 1):
            if self.times[k] == self.times[k + 1] and self.values[k] != self.values[k + 1]:
                out.append((float(self.times[k]), float(self.values[k]), float(self.values[k + 1])))
        return out

    def bounds(self) -> tuple[float, float]:
        return float(min(self.values)), float(max(self.values))


@dataclass(frozen=True, kw_only=True)
class Constant(_PiecewiseLinear):
    """A constant value.

    Parameters
    ----------
    level : float
        The value (rad for alpha, m/s for a speed, ...).
    """

    level: float = 0.0

    def __post_init__(self) -> None:
        lv = v.real("constant.level", self.level)
        object.__setattr__(self, "level", lv)
        object.__setattr__(self, "times", (0.0,))
        object.__setattr__(self, "values", (lv,))

    @property
    def breakpoints(self) -> tuple[float, ...]:
        return ()

    def spec(self) -> str:
        return f"constant:{self.level!r}"


@dataclass(frozen=True, kw_only=True)
class Ramp(_PiecewiseLinear):
    """Linear ramp from ``start`` to ``stop`` over ``duration`` s, then hold (Fig. 7).

    Parameters
    ----------
    start, stop : float
        Values before ``t0`` and after ``t0 + duration``.
    duration : float
        Ramp time T_alpha, s; from 1e-6 s (`MIN_DURATION`) to 1e7 s.
    t0 : float, optional
        Start time of the ramp, s; >= 0 (default 0).
    """

    start: float = 0.0
    stop: float = 0.0
    duration: float = 1.0
    t0: float = 0.0

    def __post_init__(self) -> None:
        start = v.real("ramp.start", self.start)
        stop = v.real("ramp.stop", self.stop)
        dur = v.real("ramp.duration", self.duration, ge=MIN_DURATION, le=MAX_TIME, unit="s")
        t0 = v.real("ramp.t0", self.t0, ge=0, le=MAX_TIME, unit="s")
        for name, val in (("start", start), ("stop", stop), ("duration", dur), ("t0", t0)):
            object.__setattr__(self, name, val)
        object.__setattr__(self, "times", (t0, t0 + dur))
        object.__setattr__(self, "values", (start, stop))

    def spec(self) -> str:
        s = f"ramp:{self.start!r}:{self.stop!r}:{self.duration!r}"
        return s + (f":{self.t0!r}" if self.t0 else "")


@dataclass(frozen=True, kw_only=True)
class Step(_PiecewiseLinear):
    """A step from ``before`` to ``after`` at ``time`` s (an instantaneous jump).

    Parameters
    ----------
    time : float
        Step time, s; >= 0.
    before, after : float
        Values before and from the step on.
    """

    time: float = 0.0
    before: float = 0.0
    after: float = 0.0

    def __post_init__(self) -> None:
        t = v.real("step.time", self.time, ge=0, le=MAX_TIME, unit="s")
        b = v.real("step.before", self.before)
        a = v.real("step.after", self.after)
        for name, val in (("time", t), ("before", b), ("after", a)):
            object.__setattr__(self, name, val)
        object.__setattr__(self, "times", (t, t))
        object.__setattr__(self, "values", (b, a))

    def spec(self) -> str:
        return f"step:{self.time!r}:{self.before!r}:{self.after!r}"


@dataclass(frozen=True, kw_only=True)
class Sine(Profile):
    """``offset + amplitude * sin(2 pi t / period + phase)``.

    Parameters
    ----------
    amplitude : float
        Amplitude (same unit as the value).
    period : float
        Period, s; from 1e-6 s (`MIN_DURATION`) to 1e7 s.
    offset : float, optional
        Mean value (default 0).
    phase : float, optional
        Phase, rad (default 0).
    """

    amplitude: float = 0.0
    period: float = 1.0
    offset: float = 0.0
    phase: float = 0.0

    def __post_init__(self) -> None:
        object.__setattr__(self, "amplitude", v.real("sine.amplitude", self.amplitude))
        object.__setattr__(self, "period", v.real("sine.period", self.period, ge=MIN_DURATION, le=MAX_TIME, unit="s"))
        object.__setattr__(self, "offset", v.real("sine.offset", self.offset))
        object.__setattr__(self, "phase", v.real("sine.phase", self.phase, unit="rad"))

    def pack(self) -> list[float]:
        return [float(_cc.PROFILE_SINE), self.amplitude, self.period, self.offset, self.phase]

    def bounds(self) -> tuple[float, float]:
        a = abs(self.amplitude)
        return self.offset - a, self.offset + a

    def spec(self) -> str:
        s = f"sine:{self.amplitude!r}:{self.period!r}:{self.offset!r}"
        return s + (f":{self.phase!r}" if self.phase else "")


@dataclass(frozen=True, kw_only=True)
class Table(_PiecewiseLinear):
    """Piecewise-linear through ``(times, values)``; constant outside.

    Times must not decrease; a time repeated once makes a jump. Read from a
    CSV file with `from_csv`.
    """

    source: str = ""

    def __post_init__(self) -> None:
        where = f"table {self.source!r}" if self.source else "table"
        if len(self.times) > MAX_TABLE_ROWS or len(self.values) > MAX_TABLE_ROWS:
            raise ConfigError(f"{where}: {max(len(self.times), len(self.values))} rows; at most {MAX_TABLE_ROWS} "
                              "are allowed (resample the profile)")
        tk = tuple(v.real(f"{where} time[{k}]", x, ge=0, le=MAX_TIME, unit="s") for k, x in enumerate(self.times))
        vk = tuple(v.real(f"{where} value[{k}]", x) for k, x in enumerate(self.values))
        if len(tk) == 0:
            raise ConfigError(f"{where}: no rows; give at least one (time, value) pair")
        if len(tk) != len(vk):
            raise ConfigError(f"{where}: {len(tk)} times but {len(vk)} values")
        for k in range(len(tk) - 1):
            if tk[k + 1] < tk[k]:
                raise ConfigError(
                    f"{where}: time[{k + 1}] = {tk[k + 1]!r} is before time[{k}] = {tk[k]!r}; "
                    "times must not decrease"
                )
            if 0 < tk[k + 1] - tk[k] < MIN_DURATION:
                raise ConfigError(
                    f"{where}: time[{k + 1}] = {tk[k + 1]!r} is only {tk[k + 1] - tk[k]:.3g} s after time[{k}]; "
                    f"distinct times must be at least {MIN_DURATION:g} s apart (equal times make a jump)"
                )
            if k + 2 < len(tk) and tk[k] == tk[k + 1] == tk[k + 2]:
                raise ConfigError(f"{where}: time {tk[k]!r} appears more than twice")
        object.__setattr__(self, "times", tk)
        object.__setattr__(self, "values", vk)

    @classmethod
    def from_csv(cls, path: str | os.PathLike[str]) -> Table:
        """Read a two-column CSV (time in s, value), with or without a header row.

        Parameters
        ----------
        path : path-like
            The file (UTF-8, a byte-order mark is allowed); lines starting with
            ``#`` are comments. The first row is a header only if none of its
            fields is a number; any other field that is not a number is an
            error naming its line and column.
        """
        from ..io import read_text, show_path

        p = Path(path)
        name = show_path(p)
        text = read_text(p, what="CSV file")
        times: list[float] = []
        values: list[float] = []
        first = True
        for lineno, line in enumerate(text.splitlines(), start=1):
            s = line.strip()
            if not s or s.startswith("#"):
                continue
            cells = [c.strip() for c in s.split(",")]
            nums = [_number(c) for c in cells]
            if first and all(x is None for x in nums):
                first = False
                continue  # a header row: no field is a number
            first = False
            if len(cells) != 2:
                raise ConfigError(f"{name} line {lineno}: expected 2 columns (time, value), got {len(cells)}")
            for col, x in enumerate(nums, start=1):
                if x is None:
                    raise ConfigError(f"{name} line {lineno}, column {col}: not a number "
                                      f"(expected the {('time, s', 'value')[col - 1]})")
            times.append(nums[0])  # type: ignore[arg-type]
            values.append(nums[1])  # type: ignore[arg-type]
        return cls(times=tuple(times), values=tuple(values), source=str(p))

    def spec(self) -> str:
        return f"table:{self.source}" if self.source else "table"


def _number(cell: str) -> float | None:
    """The number written in a CSV cell, or None (words such as ``nan`` or ``inf`` count as numbers)."""
    try:
        return float(cell)
    except ValueError:
        return None


_FORMS = {
    "constant": ("LEVEL", 1, 1),
    "ramp": ("START:STOP:DURATION[:T0]", 3, 4),
    "step": ("TIME:BEFORE:AFTER", 3, 3),
    "sine": ("AMPLITUDE:PERIOD[:OFFSET[:PHASE]]", 2, 4),
    "table": ("FILE.csv", 1, 1),
}


def parse_profile(spec: str, *, name: str = "profile") -> Profile:
    """Parse the compact form of a profile.

    Forms: ``constant:LEVEL`` (or a bare number), ``ramp:START:STOP:DURATION[:T0]``,
    ``step:TIME:BEFORE:AFTER``, ``sine:AMPLITUDE:PERIOD[:OFFSET[:PHASE]]``,
    ``table:FILE.csv``.

    Parameters
    ----------
    spec : str
        The text.
    name : str, optional
        What the profile is for (used in error messages, e.g. ``--steer``).
    """
    s = spec.strip()
    try:
        return Constant(level=float(s))
    except ValueError:
        pass
    kind, _, rest = s.partition(":")
    kind = kind.lower()
    if not isinstance(kind, str) or kind not in _FORMS:
        raise ConfigError(
            f"{name} = {spec!r}: unknown profile {kind!r}; use one of "
            + ", ".join(f"{k}:{f}" for k, (f, _, _) in _FORMS.items())
        )
    form, nmin, nmax = _FORMS[kind]
    if kind == "table":
        if not rest:
            raise ConfigError(f"{name} = {spec!r}: expected table:FILE.csv")
        return Table.from_csv(rest)
    parts = rest.split(":") if rest else []
    if not nmin <= len(parts) <= nmax:
        raise ConfigError(f"{name} = {spec!r}: expected {kind}:{form}")
    try:
        nums = [float(x) for x in parts]
    except ValueError:
        raise ConfigError(f"{name} = {spec!r}: expected numbers in {kind}:{form}") from None
    try:
        if kind == "constant":
            return Constant(level=nums[0])
        if kind == "ramp":
            return Ramp(start=nums[0], stop=nums[1], duration=nums[2], t0=nums[3] if len(nums) > 3 else 0.0)
        if kind == "step":
            return Step(time=nums[0], before=nums[1], after=nums[2])
        keys = ["amplitude", "period", "offset", "phase"]
        return Sine(**dict(zip(keys, nums)))
    except ConfigError as exc:
        raise ConfigError(f"{name} = {spec!r}: {exc}") from None


_DICT_KINDS: dict[str, tuple[type[Profile], set[str]]] = {
    "constant": (Constant, {"level"}),
    "ramp": (Ramp, {"start", "stop", "duration", "t0"}),
    "step": (Step, {"time", "before", "after"}),
    "sine": (Sine, {"amplitude", "period", "offset", "phase"}),
}


def profile_from_dict(data: Any, *, where: str = "profile") -> Profile:
    """Build a profile from a TOML table such as ``{kind = "ramp", start = 0.26, ...}``.

    ``kind = "table"`` takes ``file`` (a CSV path) or ``times`` and ``values`` arrays.
    """
    if not isinstance(data, dict):
        raise ConfigError(f"{where}: expected a table with a 'kind' key, got {data!r}")
    kind = data.get("kind")
    if kind == "table":
        v.check_keys(where, data, {"kind", "file", "times", "values"})
        if "file" in data:
            return Table.from_csv(v.text(f"{where}.file", data["file"]))
        try:
            return Table(times=tuple(data.get("times", ())), values=tuple(data.get("values", ())))
        except (ConfigError, TypeError) as exc:
            raise ConfigError(f"{where}: {exc}") from None
    if not isinstance(kind, str) or kind not in _DICT_KINDS:
        raise ConfigError(
            f"{where}.kind = {kind!r}: expected one of {', '.join([*_DICT_KINDS, 'table'])}"
        )
    cls, keys = _DICT_KINDS[kind]
    v.check_keys(where, data, keys | {"kind"})
    args = {k: data[k] for k in keys if k in data}
    try:
        return cls(**args)
    except ConfigError as exc:
        raise ConfigError(f"{where}: {exc}") from None


def check_range(
    profile: Profile,
    name: str,
    *,
    gt: float | None = None,
    ge: float | None = None,
    lt: float | None = None,
    le: float | None = None,
    unit: str = "",
) -> Profile:
    """Check that every value of ``profile`` lies within the bounds; return it."""
    lo, hi = profile.bounds()
    for bound, val in (("lowest", lo), ("highest", hi)):
        try:
            v.real(name, val, gt=gt, ge=ge, lt=lt, le=le, unit=unit)
        except ConfigError as exc:
            raise ConfigError(f"{name} {profile.spec()!r}: its {bound} value {val:g} is {str(exc).split(': ', 1)[1]}") from None
    return profile

