"""numba decorators, with a switch to run the core as plain Python.

Set ``ATVSIM_DISABLE_JIT=1`` to run everything uncompiled (debugging, coverage).
``inline`` marks helpers that are plain Python functions when called from
Python (broadcasting over numpy arrays) and compiled inline when called from
compiled code (numba's ``register_jitable``).
"""

from __future__ import annotations

import os
from collections.abc import Callable
from typing import Any, TypeVar

F = TypeVar("F", bound=Callable[..., Any])

DISABLED = os.environ.get("ATVSIM_DISABLE_JIT", "") not in ("", "0")

if DISABLED:  # pragma: no cover - exercised by setting the variable

    def jit(func: F) -> F:
        return func

    def jit_parallel(func: F) -> F:
        return func

    def inline(func: F) -> F:
        return func

    prange = range

else:
    import numba
    from numba.extending import register_jitable

    def jit(func: F) -> F:
        """Compile ``func`` in nopython mode with an on-disk cache; ``.py_func`` is the original."""
        return numba.njit(cache=True, fastmath=False)(func)  # type: ignore[no-any-return]

    def jit_parallel(func: F) -> F:
        """:func:`jit` with ``parallel=True``: ``prange`` loops run on all threads."""
        return numba.njit(cache=True, parallel=True)(func)  # type: ignore[no-any-return]

    def inline(func: F) -> F:
        return register_jitable(func)  # type: ignore[no-any-return]

    prange = numba.prange
