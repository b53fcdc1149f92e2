"""Build hook: compile the numerical core into the package while it is built.

``pip install .`` builds a wheel; after setuptools has copied the sources
(``build_py``), this runs ``python -m atvsim.core.precompile`` on the copy, which
compiles every compiled entry point of the core into
``atvsim/core/_compiled`` (`atvsim.core._cache`). The installed package then
runs without compiling anything (docs/performance.md, "How the compiled core
reaches a user"). Set ``ATVSIM_SKIP_PRECOMPILE=1`` to build without it (the
core then compiles at first use, with a progress line). An editable install
does not precompile: run ``python -m atvsim.core.precompile`` in the checkout.
"""

from __future__ import annotations

import importlib.util
import os
import shutil
import subprocess
import sys
from pathlib import Path

from setuptools import setup
from setuptools.command.build_py import build_py
from setuptools.dist import Distribution


class BuildPyPrecompile(build_py):  # type: ignore[misc]
    """`build_py`, then the core compiled into the built package."""

    def run(self) -> None:
        super().run()
        if getattr(self, "editable_mode", False) or os.environ.get("ATVSIM_SKIP_PRECOMPILE", "") not in ("", "0"):
            return
        build_lib = str(Path(self.build_lib).resolve())
        # a build folder kept from an earlier build (or a checkout's own run-time cache) must not ship
        shutil.rmtree(Path(build_lib, "atvsim", "core", "_compiled"), ignore_errors=True)
        env = dict(os.environ)
        env["PYTHONPATH"] = os.pathsep.join([build_lib, *(p for p in sys.path if p)])
        for name in ("ATVSIM_CACHE_DIR", "NUMBA_CACHE_DIR", "ATVSIM_DISABLE_JIT", "NUMBA_DISABLE_JIT"):
            env.pop(name, None)  # compile into the package, compiled
        # the module alone, not the package: the build environment has only numpy and numba
        spec = importlib.util.spec_from_file_location("_atvsim_precompile",
                                                      Path(build_lib, "atvsim", "core", "precompile.py"))
        module = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(module)
        subprocess.run([sys.executable, "-c", module.core_only_command([])], check=True, env=env, cwd=build_lib)


class CompiledDistribution(Distribution):  # type: ignore[misc]
    """A wheel tagged for this Python and platform: it carries machine code (numba's cache)."""

    def has_ext_modules(self) -> bool:
        return True


setup(cmdclass={"build_py": BuildPyPrecompile}, distclass=CompiledDistribution)
