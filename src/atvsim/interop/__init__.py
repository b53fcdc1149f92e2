"""Exchange with other tools: FMI 2.0 co-simulation units (`atvsim.interop.fmu`).

Needs the ``interop`` extra (pythonfmu); the FMU runs in any FMI host whose
Python environment has atvsim installed (FMPy, or a host that embeds that
interpreter).
"""
