"""Small dense linear systems: LU factorisation with partial pivoting, in place.

The one Gaussian elimination of the core: the dynamics solve one 6x6 system
per right-hand-side evaluation (`atvsim.core.dynamics.solve_small`), the
Rosenbrock steppers factor ``I - gamma h J`` once per step and solve with it
several times (`atvsim.core.steppers`). Scalar loops, no allocation.

The matrix is stored row by row in a flat array at an offset (``a[o + i n + j]``
is row ``i``, column ``j``), so a caller's scratch array holds it without
creating views; the pivot rows are stored in a caller-owned array of floats
(or integers) at an offset too.
"""

from __future__ import annotations

import math

from ._jit import inline


@inline
def lu_factor(a, o, piv, po, n):
    """Factor ``P A = L U`` in place (partial pivoting); ``piv[po + k]`` is the row swapped with row ``k``.

    ``A`` is the ``n x n`` matrix at ``a[o : o + n * n]``, row-major. ``L``
    (unit diagonal, below) and ``U`` (on and above the diagonal) overwrite it.
    Returns False if a pivot is zero or not finite (singular).
    """
    for k in range(n):
        rk = o + k * n
        p = k
        big = abs(a[rk + k])
        for r in range(k + 1, n):
            v = abs(a[o + r * n + k])
            if v > big:
                big = v
                p = r
        piv[po + k] = p
        if big == 0.0 or not big < math.inf:
            return False
        if p != k:
            rp = o + p * n
            for j in range(n):
                a[rk + j], a[rp + j] = a[rp + j], a[rk + j]
        inv = 1.0 / a[rk + k]
        for r in range(k + 1, n):
            rr = o + r * n
            f = a[rr + k] * inv
            a[rr + k] = f
            if f != 0.0:
                for j in range(k + 1, n):
                    a[rr + j] -= f * a[rk + j]
    return True


@inline
def lu_solve(a, o, piv, po, b, n):
    """Solve ``A y = b`` with the factors of `lu_factor` (same ``a, o, piv, po``); ``b`` holds ``y`` on return."""
    for k in range(n):
        p = int(piv[po + k].real)  # .real: the pivots may sit in a complex scratch array (complex step)
        if p != k:
            b[k], b[p] = b[p], b[k]
    for r in range(1, n):
        rr = o + r * n
        acc = b[r]
        for j in range(r):
            acc -= a[rr + j] * b[j]
        b[r] = acc
    for r in range(n - 1, -1, -1):
        rr = o + r * n
        acc = b[r]
        for j in range(r + 1, n):
            acc -= a[rr + j] * b[j]
        b[r] = acc / a[rr + r]
