"""Small dense linear systems: one Gaussian elimination (LU, partial pivoting), in place.

The one elimination of the core: the dynamics solve one 6x6 system per
right-hand-side evaluation (`solve_small`, used by
`atvsim.core.dynamics.solve_unknowns_ws`), the Rosenbrock steppers factor
``I - gamma h J`` once per step and solve with it several times
(`lu_factor`, `lu_solve`, used by `atvsim.core.steppers`). All three run
the same kernel, `eliminate`; a single solve applies the row operations to
its right-hand side as it goes, so it costs what a plain elimination costs.
Scalar loops, no allocation; pivot rows are stored in a caller-owned array
(floats or integers).
"""

from __future__ import annotations

import math
import types

from ._jit import inline, inline_ir


@inline
def eliminate(A, piv, b, n, with_b):
    """Gaussian elimination with partial pivoting, in place; False if singular.

    ``U`` overwrites the upper triangle of ``A``. With ``with_b`` the row
    operations are applied to ``b`` as they go (``b := L^-1 P b``, ready for
    `back_substitute`; ``piv`` untouched); without, the multipliers ``L``
    (unit diagonal) overwrite the lower triangle and ``piv[k]`` is the row
    swapped with row ``k``, for `lu_solve`. A pivot that is zero or not
    finite means a singular matrix.
    """
    for k in range(n):
        p = k
        big = abs(A[k, k])
        for r in range(k + 1, n):
            a = abs(A[r, k])
            if a > big:
                big = a
                p = r
        if big == 0.0 or not big < math.inf:
            return False
        if p != k:
            for j in range(n):
                A[k, j], A[p, j] = A[p, j], A[k, j]
        if with_b:
            b[k], b[p] = b[p], b[k]
        else:
            piv[k] = p
        for r in range(k + 1, n):
            f = A[r, k] / A[k, k]
            if f != 0.0:
                for j in range(k + 1, n):
                    A[r, j] -= f * A[k, j]
            if with_b:
                b[r] -= f * b[k]
            else:
                A[r, k] = f
    return True


@inline
def back_substitute(A, b, n):
    """Solve ``U y = b`` with the upper triangle of ``A``; ``b`` holds ``y``."""
    for r in range(n - 1, -1, -1):
        acc = b[r]
        for j in range(r + 1, n):
            acc -= A[r, j] * b[j]
        b[r] = acc / A[r, r]


@inline
def lu_factor(A, piv, n):
    """Factor ``A`` in place for `lu_solve` (see `eliminate`); False if singular."""
    return eliminate(A, piv, piv, n, False)


@inline
def lu_solve(A, piv, b, n):
    """Solve ``A y = b`` with the factors of `lu_factor`; ``b`` holds ``y`` on return."""
    for k in range(n):
        p = int(piv[k].real)  # .real: the pivots may sit in a complex scratch array (complex step)
        if p != k:
            b[k], b[p] = b[p], b[k]
    for r in range(1, n):
        acc = b[r]
        for j in range(r):
            acc -= A[r, j] * b[j]
        b[r] = acc
    back_substitute(A, b, n)


def _same_code(func, name):
    """A second function object with ``func``'s code, so numba can compile it a second way."""
    return types.FunctionType(func.__code__, func.__globals__, name, func.__defaults__, func.__closure__)


# the same kernels, inlined by numba into `solve_small` (the right-hand side's hot path: no calls left)
_eliminate_inlined = inline_ir(_same_code(eliminate, "_eliminate_inlined"))
_back_substitute_inlined = inline_ir(_same_code(back_substitute, "_back_substitute_inlined"))


@inline
def solve_small(A, b, n, piv):
    """Solve ``A y = b`` in place (one elimination, then back substitution); ``b`` holds ``y``.

    ``A`` is overwritten by its factors and ``piv`` by the pivot rows. Returns
    False if the matrix is singular.
    """
    if not _eliminate_inlined(A, piv, b, n, True):
        return False
    _back_substitute_inlined(A, b, n)
    return True
