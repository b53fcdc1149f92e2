"""Field validation shared by the parameter dataclasses and file readers."""

from __future__ import annotations

import math
import numbers
from typing import Any

from .errors import ConfigError

#: Longest quoted value in a message, characters.
SHOW_LIMIT = 60


def show(value: Any, limit: int = SHOW_LIMIT) -> str:
    """``repr(value)`` for a message: one line, at most ``limit`` characters (a long value is cut and sized)."""
    try:
        text = repr(value)
    except Exception:  # noqa: BLE001 - a value whose repr fails is still named
        text = f"<{type(value).__name__}>"
    text = text.replace("\n", "\\n").replace("\r", "\\r")
    if len(text) > limit:
        text = f"{text[: limit - 20]}... ({len(text)} characters)"
    return text


def real(
    field: str,
    value: Any,
    *,
    unit: str = "",
    gt: float | None = None,
    ge: float | None = None,
    lt: float | None = None,
    le: float | None = None,
) -> float:
    """Check that ``value`` is a finite real number within the given bounds.

    Returns it as a float; raises `ConfigError` naming ``field``,
    the value and the allowed range otherwise.
    """
    allowed = _describe(gt=gt, ge=ge, lt=lt, le=le, unit=unit)
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise ConfigError(f"{field} = {show(value)}: expected a number, {allowed}")
    try:
        x = float(value)
    except OverflowError:  # an integer beyond the float range
        raise ConfigError(f"{field} = {show(value)}: too large for a float, {allowed}") from None
    if not math.isfinite(x):
        raise ConfigError(f"{field} = {show(value)}: must be finite, {allowed}")
    if (
        (gt is not None and not x > gt)
        or (ge is not None and not x >= ge)
        or (lt is not None and not x < lt)
        or (le is not None and not x <= le)
    ):
        raise ConfigError(f"{field} = {show(value)}: out of range, {allowed}")
    return x


def integer(field: str, value: Any, *, ge: int, le: int) -> int:
    """Check that ``value`` is an integer in ``[ge, le]`` and return it."""
    if isinstance(value, bool) or not isinstance(value, numbers.Integral):
        if isinstance(value, float) and value.is_integer():
            value = int(value)
        else:
            raise ConfigError(f"{field} = {show(value)}: expected a whole number from {ge} to {le}")
    v = int(value)
    if not ge <= v <= le:
        raise ConfigError(f"{field} = {show(value)}: out of range, allowed a whole number from {ge} to {le}")
    return v


def text(field: str, value: Any) -> str:
    """Check that ``value`` is a string."""
    if not isinstance(value, str):
        raise ConfigError(f"{field} = {show(value)}: expected a string")
    return value


def _describe(*, gt: float | None, ge: float | None, lt: float | None, le: float | None, unit: str) -> str:
    parts = []
    if gt is not None:
        parts.append(f"> {gt:g}")
    if ge is not None:
        parts.append(f">= {ge:g}")
    if lt is not None:
        parts.append(f"< {lt:g}")
    if le is not None:
        parts.append(f"<= {le:g}")
    rng = " and ".join(parts) if parts else "any finite value"
    return f"allowed {rng}" + (f" {unit}" if unit else "")


def check_keys(where: str, table: Any, allowed: set[str], required: set[str] = frozenset()) -> dict[str, Any]:  # type: ignore[assignment]
    """Check that ``table`` is a mapping with only ``allowed`` keys and every ``required`` one."""
    if not isinstance(table, dict):
        raise ConfigError(f"{where}: expected a table, got {type(table).__name__} {show(table)}")
    unknown = sorted(set(table) - allowed, key=str)
    if unknown:
        raise ConfigError(
            f"{where}: unknown key {show(unknown[0])}; allowed keys are {', '.join(sorted(allowed))}"
        )
    missing = sorted(required - set(table))
    if missing:
        raise ConfigError(f"{where}: missing key {missing[0]!r}")
    return table
