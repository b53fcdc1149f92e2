import os

import matplotlib

matplotlib.use("Agg")
os.environ.setdefault("MPLBACKEND", "Agg")


def pytest_terminal_summary(terminalreporter, exitstatus, config):
    """List the core entry points this test process compiled (the installed package ships them
    compiled, `atvsim.core.precompile`; a compile here is a test calling the core with other types)."""
    try:
        from atvsim.core import _cache
    except ImportError:  # ATVSIM_DISABLE_JIT or an import failure the tests report themselves
        return
    if _cache.COMPILED:
        terminalreporter.section("core entry points compiled during the tests")
        for name, sig, seconds in _cache.COMPILED:
            terminalreporter.line(f"{seconds:6.1f} s  {name}{sig}")
