"""Units-free compiled core of atvsim.

Everything here works on SI floats and flat float64 arrays, never on the
friendly objects of the outer layers (an import-linter contract enforces that
this package imports nothing from them). Functions are written so that numba
can compile them (no Python objects, no allocation in the hot scalar paths).
"""
