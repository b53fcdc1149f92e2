"""numba decorators, with a switch to run the core as plain Python.

Set ``ATVSIM_DISABLE_JIT=1`` to run everything uncompiled (debugging, coverage).
Compiled functions are cached on disk (``cache=True``) in the folder that
`atvsim.core._cache` chooses: by default the installed package's own
``core/_compiled``, filled when the package is built
(`atvsim.core.precompile`), so nothing compiles in front of a user. An entry
point that must compile at run time (a cache built for another CPU or numba, a
signature the build did not cover) writes a progress line to stderr naming it
and how long it took (`atvsim.core._cache.COMPILE_NOTICE`).
``inline`` marks helpers that are plain Python functions when called from
Python (broadcasting over numpy arrays) and compiled inline when called from
compiled code (numba's ``register_jitable``). ``stack_array`` gives compiled code scratch
space on the stack (a constant size; from Python, ``np.empty``).
"""

from __future__ import annotations

import os
from collections.abc import Callable
from typing import Any, TypeVar

F = TypeVar("F", bound=Callable[..., Any])

DISABLED = os.environ.get("ATVSIM_DISABLE_JIT", "") not in ("", "0")


def as_readonly(a: Any, dtype: Any = None) -> Any:
    """``a`` as a C-contiguous array typed read-only (float64 unless ``dtype``; a view, no copy where it can).

    Each compiled entry point is compiled, and shipped (`atvsim.core.precompile`), for one type
    of each argument; numba types a read-only array apart from a writable one and a contiguous
    one apart from a strided one. Python callers pass the parameter, control and breakpoint
    arrays through this, and the arrays the core writes or reads per call through `as_writable`.
    """
    import numpy

    a = numpy.ascontiguousarray(a, dtype=numpy.float64 if dtype is None else dtype)
    if a.flags.writeable:
        a = a.view()
        a.flags.writeable = False
    return a


def as_writable(a: Any, dtype: Any = None) -> Any:
    """``a`` as a writable C-contiguous array (float64 unless ``dtype``; a copy only where it is not one)."""
    import numpy

    a = numpy.ascontiguousarray(a, dtype=numpy.float64 if dtype is None else dtype)
    return a if a.flags.writeable else a.copy()


if DISABLED:  # pragma: no cover - exercised by setting the variable
    import cmath
    import math

    def jit(func: F) -> F:
        return func

    def cos(x: Any) -> Any:
        """cos of a float (math.cos, bit for bit the level-only model) or of a complex (complex step)."""
        return cmath.cos(x) if isinstance(x, complex) else math.cos(x)

    def sin(x: Any) -> Any:
        """sin of a float or a complex number (see `cos`)."""
        return cmath.sin(x) if isinstance(x, complex) else math.sin(x)

    def inline(func: F) -> F:
        return func

    def borrow(arr: Any) -> Any:
        """``arr`` itself (compiled: a view that holds no reference)."""
        return arr

    def keep_alive(objs: Any) -> None:
        """Nothing (compiled: keeps ``objs`` alive up to this point)."""

    def numba_threads() -> int:
        """The CPUs (no numba here)."""
        return os.cpu_count() or 1

    def stack_array(n: int) -> Any:
        """``np.empty(n)`` (compiled: ``n`` float64 on the stack, see the compiled `stack_array`)."""
        import numpy

        return numpy.empty(n)

else:
    import llvmlite.binding as _llvm
    import numba
    from numba.extending import register_jitable

    from . import _cache

    _cache.install()

    #: LLVM's inlining threshold for the core (LLVM's default at -O3 is 250). The core is written as
    #: many small functions that pass flat arrays; numba compiles each as a separate LLVM function,
    #: and at the default threshold most calls stay calls (with every array passed as seven words).
    #: At this threshold LLVM inlines them: the compiled integrators run about a fifth faster.
    #: (An LLVM command-line option is process-wide and may be given once: the flag on the
    #: llvmlite module keeps a re-import from giving it twice.)
    INLINE_THRESHOLD = 3000
    if not getattr(_llvm, "_atvsim_inline_threshold", None):
        _llvm.set_option("atvsim", f"-inline-threshold={INLINE_THRESHOLD}")
        _llvm._atvsim_inline_threshold = INLINE_THRESHOLD  # type: ignore[attr-defined]

    def jit(func: F) -> F:
        """Compile ``func`` in nopython mode with an on-disk cache; ``.py_func`` is the original.

        Compiled functions release the GIL while they run (``nogil``): batches run the single-run
        integrators on Python threads (`atvsim.core.integrate.integrate_batch`).
        """
        return numba.njit(cache=True, fastmath=False, nogil=True)(func)  # type: ignore[no-any-return]

    def numba_threads() -> int:
        """``NUMBA_NUM_THREADS`` (default: the CPUs): the threads of a batch."""
        return int(numba.config.NUMBA_NUM_THREADS)

    def inline(func: F) -> F:
        return register_jitable(func)  # type: ignore[no-any-return]

    import numpy as _np

    @register_jitable
    def cos(x: Any) -> Any:
        """cos of a float or of a complex number (the complex step of the linearisation)."""
        return _np.cos(x)

    @register_jitable
    def sin(x: Any) -> Any:
        """sin of a float or of a complex number."""
        return _np.sin(x)

    from numba.core import cgutils, types
    from numba.extending import intrinsic

    @intrinsic
    def borrow(typingctx: Any, arr: Any) -> Any:
        """A view of the array ``arr`` that holds no reference to its memory (a NULL meminfo).

        numba counts references on every array passed to a compiled function
        that is not inlined (an atomic increment and decrement per array and
        call); on a view without meminfo these do nothing. The compiled
        drivers borrow their arguments and scratch arrays once, so the
        integrator's inner calls pay no reference counting. The caller must
        keep the owner alive while the view is used (`keep_alive`): the view
        neither frees nor protects the memory.
        """
        if not isinstance(arr, types.Array):
            return None

        def codegen(context: Any, builder: Any, signature: Any, args: Any) -> Any:
            view = context.make_array(arr)(context, builder, value=args[0])
            view.meminfo = cgutils.get_null_value(view.meminfo.type)
            return view._getvalue()

        return arr(arr), codegen

    @register_jitable
    def keep_alive(objs: Any) -> None:
        """A use of ``objs`` (a tuple of arrays): numba releases a variable after its last use, so
        owners of `borrow`ed views are passed here at the end of the function that borrows them."""
        return None

    from numba.core.errors import TypingError
    from numba.extending import overload

    def stack_array(n: int) -> Any:
        """A scratch array of ``n`` float64, uninitialised: called from Python, ``np.empty(n)``.

        In compiled code the array lives on the stack of the calling function (no
        allocation, no reference counting), so ``n`` must be a compile-time constant (an
        integer literal or a module-level integer constant, not an expression) and the array
        must not outlive the function that makes it (return or store it nowhere).
        """
        return _np.empty(n)

    @intrinsic
    def _stack_f64(typingctx: Any, n: Any) -> Any:
        """``n`` (a literal) float64 allocated at the entry of the current function, as a C array without meminfo."""
        if not isinstance(n, types.IntegerLiteral):
            return None
        size = int(n.literal_value)
        arrty = types.Array(types.float64, 1, "C")

        def codegen(context: Any, builder: Any, signature: Any, args: Any) -> Any:
            ary = context.make_array(arrty)(context, builder)
            data = cgutils.alloca_once(builder, context.get_value_type(types.float64), size=size)
            intp = context.get_value_type(types.intp)
            context.populate_array(ary, data=data, shape=cgutils.pack_array(builder, [intp(size)]),
                                   strides=cgutils.pack_array(builder, [intp(8)]), itemsize=intp(8),
                                   meminfo=None)
            return ary._getvalue()

        return arrty(n), codegen

    @overload(stack_array, inline="always", prefer_literal=True)
    def _stack_array_compiled(n: Any) -> Any:
        # inlined in numba's IR, so that the stack memory belongs to the caller's frame
        if not isinstance(n, types.IntegerLiteral) or n.literal_value < 1:
            raise TypingError("stack_array(n): n must be a positive compile-time integer constant")

        def impl(n: Any) -> Any:  # the same signature as the overload, annotations included
            return _stack_f64(n)

        return impl

