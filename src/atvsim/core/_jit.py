"""numba decorators, with a switch to run the core as plain Python.

Set ``ATVSIM_DISABLE_JIT=1`` to run everything uncompiled (debugging, coverage).
Compiled functions are cached on disk (``cache=True``) under
``$NUMBA_CACHE_DIR`` or ``~/.cache/atvsim``, in a folder named after a hash of
the core's sources. The first compilation in a process writes one line to
stderr (`COMPILE_NOTICE`); a run from a filled cache is silent.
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

    def jit_parallel(func: F) -> F:
        return func

    def inline(func: F) -> F:
        return func

    def borrow(arr: Any) -> Any:
        """``arr`` itself (compiled: a view that holds no reference)."""
        return arr

    def keep_alive(objs: Any) -> None:
        """Nothing (compiled: keeps ``objs`` alive up to this point)."""

    def stack_array(n: int) -> Any:
        """``np.empty(n)`` (compiled: ``n`` float64 on the stack, see the compiled `stack_array`)."""
        import numpy

        return numpy.empty(n)

    prange = range

else:
    import hashlib
    from pathlib import Path

    import numba
    from numba.extending import register_jitable

    def _cache_dir() -> str:
        """A numba cache folder keyed by a hash of every core source file.

        numba invalidates a cached function only when its own file changes, not
        when a function it inlines from another file does; keying the folder on
        all of ``atvsim/core`` makes a stale compiled integrator impossible.
        """
        src = Path(__file__).resolve().parent
        digest = hashlib.sha256()
        for f in sorted(src.glob("*.py")):
            digest.update(f.name.encode())
            digest.update(f.read_bytes())
        base = os.environ.get("NUMBA_CACHE_DIR") or os.path.join(
            os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache"), "atvsim")
        return os.path.join(base, f"numba-{numba.__version__}-{digest.hexdigest()[:16]}")

    numba.config.CACHE_DIR = _cache_dir()

    import llvmlite.binding as _llvm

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

    import sys

    from numba.core import event as _event

    #: The line written to stderr when the core starts compiling (an empty or stale cache).
    COMPILE_NOTICE = "atvsim: compiling (first run only): the numerical core is compiled once and cached in {}"

    class _CompileNotice(_event.Listener):  # type: ignore[misc]
        """Writes `COMPILE_NOTICE` once per process, at the first compilation of a core function.

        numba raises the "numba:compile" event only on a cache miss (a cached
        function is loaded without it), so a warm cache stays silent.
        """

        shown = False

        def on_start(self, event: Any) -> None:
            if _CompileNotice.shown:
                return
            func = getattr(event.data.get("dispatcher"), "py_func", None)
            if getattr(func, "__module__", "").startswith(__package__ or "atvsim.core"):
                _CompileNotice.shown = True
                print(COMPILE_NOTICE.format(numba.config.CACHE_DIR), file=sys.stderr, flush=True)

        def on_end(self, event: Any) -> None:
            pass

    if not getattr(_event, "_atvsim_compile_notice", None):  # once per process, as the LLVM option
        _event.register("numba:compile", _CompileNotice())
        _event._atvsim_compile_notice = True  # type: ignore[attr-defined]

    def jit(func: F) -> F:
        """Compile ``func`` in nopython mode with an on-disk cache; ``.py_func`` is the original."""
        return numba.njit(cache=True, fastmath=False)(func)  # type: ignore[no-any-return]

    def jit_parallel(func: F) -> F:
        """`jit` with ``parallel=True``: ``prange`` loops run on all threads."""
        return numba.njit(cache=True, parallel=True)(func)  # type: ignore[no-any-return]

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

    prange = numba.prange
