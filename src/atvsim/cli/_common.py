"""Helpers shared by the command modules: one-line argparse errors, grids, presets, progress."""

from __future__ import annotations

import argparse
import math
from typing import Any, NoReturn

import numpy as np

from ..errors import ConfigError

__all__ = ["Parser", "alpha_grid", "vehicle", "speed_value", "Progress", "user_path", "wrote", "one_line"]


class Parser(argparse.ArgumentParser):
    """An ArgumentParser whose errors are one line (no usage dump) and exit 2."""

    def error(self, message: str) -> NoReturn:
        self.exit(2, f"{self.prog}: error: {message} (see {self.prog} --help)\n")


def user_path(text: str | None) -> str | None:
    """A path typed on the command line, with ``~`` expanded (files never expand it)."""
    import os

    return None if text is None else os.path.expanduser(text)


#: Longest message printed, characters (a message is cut beyond it).
MAX_MESSAGE = 2000


def one_line(text: str) -> str:
    """A message as one line: line breaks and other control characters escaped, cut at `MAX_MESSAGE`."""
    out = "".join(ch if ch.isprintable() else repr(ch)[1:-1] for ch in str(text))
    return out if len(out) <= MAX_MESSAGE else f"{out[:MAX_MESSAGE]}... (message cut)"


def wrote(path: Any, detail: str = "") -> None:
    """Report one written file on stderr: one line per file."""
    import sys

    print(one_line(f"wrote {path}" + (f" ({detail})" if detail else "")), file=sys.stderr)


def alpha_grid(text: str) -> np.ndarray:
    parts = text.split(":")
    try:
        if len(parts) == 1:
            return np.array([float(parts[0])])
        if len(parts) == 3:
            start, stop, n = float(parts[0]), float(parts[1]), parts[2]
            count = int(n)
            if count < 1 or count > 1_000_000:
                raise ConfigError(f"--alpha {text!r}: N = {count} must be from 1 to 1000000")
            return np.linspace(start, stop, count)
    except ValueError:
        pass
    raise ConfigError(f"--alpha {text!r}: expected START:STOP:N (rad, rad, count) or one angle in rad")


def vehicle(name: str) -> Any:
    from ..model.vehicle import load_vehicle

    return load_vehicle(name)


def speed_value(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise ConfigError(f"--speed {text!r}: expected a number in m/s") from None
    if not math.isfinite(value) or value < 0:
        raise ConfigError(f"--speed {text!r}: must be a finite speed >= 0 m/s")
    return value


class Progress:
    """A tqdm bar over simulated time that appears only for runs longer than a second."""

    def __init__(self, t_end: float) -> None:
        self.t_end = t_end
        self.bar: Any = None
        self.done = 0.0

    def __enter__(self) -> Progress:
        from tqdm import tqdm

        self.bar = tqdm(total=self.t_end, unit="s", desc="simulating", delay=1.0, leave=False,
                        bar_format="{desc}: {percentage:3.0f}%|{bar}| {n:.1f}/{total:.1f} s simulated [{elapsed}]")
        return self

    def __call__(self, t: float) -> None:
        step = min(t, self.t_end) - self.done
        if step > 0:
            self.bar.update(step)
            self.done += step

    def __exit__(self, *exc: Any) -> None:
        self.bar.close()
