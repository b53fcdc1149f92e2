"""Where the compiled core is cached, and the progress line of whatever compiles at run time.

The core's entry points are numba functions with ``cache=True``. Their
machine code is kept in one folder, chosen once per process (`cache_folder`):

1. ``$ATVSIM_CACHE_DIR`` if set (used as given; nothing is copied into it);
2. else ``$NUMBA_CACHE_DIR/numba-<version>-<digest>`` if ``NUMBA_CACHE_DIR`` is set;
3. else the package's own ``atvsim/core/_compiled``: the folder that building the
   package fills (`atvsim.core.precompile`), so that an installed atvsim compiles
   nothing in front of its user;
4. ``~/.cache/atvsim/numba-<version>-<digest>`` (``$XDG_CACHE_HOME`` if set), then
   ``<temporary folder>/atvsim-<uid>/numba-<version>-<digest>``.

The first of these that can be written is taken (a compilation must be able to
save). Folders 2 and 4 are seeded once with the files built into the package,
so a read-only installation starts warm too. ``<digest>`` is a hash of every core
source file, and it is also each cached function's source stamp: numba checks
a cached function only against its own file, while the core's integrators
inline functions from every other core file, so any change to the core makes
every cached entry stale (it is then compiled again, once).

A cached entry also records numba's version and the CPU it was compiled for:
a package built on another CPU, or run with another numba, compiles at first
use. Whenever an atvsim entry point compiles, one line on stderr says which
one and, when it is done, how long it took (on a terminal a counter runs in
between); `COMPILED` lists them for the process.
"""

from __future__ import annotations

import hashlib
import os
import shutil
import sys
import tempfile
import threading
import time
import uuid
from pathlib import Path
from typing import Any

import numba
from numba.core import caching, event

__all__ = ["COMPILE_NOTICE", "COMPILE_DONE", "COMPILED", "SHIPPED_DIR", "cache_folder", "source_digest",
           "install"]

#: This folder: the core's sources.
CORE_DIR = Path(__file__).resolve().parent
#: The folder that building the package fills with the compiled core.
SHIPPED_DIR = CORE_DIR / "_compiled"

#: The line written to stderr when an atvsim entry point starts compiling.
COMPILE_NOTICE = "atvsim: compiling {name} (not in the compiled cache {folder}: {why}) ..."
#: The line written when it is done.
COMPILE_DONE = "atvsim: compiled {name} in {seconds:.1f} s"

#: (function name, signature, seconds) of every atvsim entry point compiled in this process.
COMPILED: list[tuple[str, str, float]] = []

_FOLDER: str | None = None
_DIGEST: str | None = None
#: Write the progress lines (`atvsim.core.precompile` prints its own and turns them off).
NOTICES = True


def source_digest() -> str:
    """A SHA-256 over the names and bytes of every core source file (hex, 16 characters)."""
    global _DIGEST
    if _DIGEST is None:
        digest = hashlib.sha256()
        for f in sorted(CORE_DIR.glob("*.py")):
            digest.update(f.name.encode())
            digest.update(f.read_bytes())
        _DIGEST = digest.hexdigest()[:16]
    return _DIGEST


def _writable(folder: Path) -> bool:
    try:
        folder.mkdir(parents=True, exist_ok=True)
        probe = folder / f".probe-{uuid.uuid4().hex}"
        probe.write_bytes(b"")
        probe.unlink()
    except OSError:
        return False
    return True


def _seed(folder: Path) -> None:
    """Copy the package's built cache into ``folder`` once (files already there are kept).

    Data files go before index files, each written under a unique name and renamed (atomic), so a
    process reading the folder meanwhile sees an index only once its data is there."""
    marker = folder / f".seeded-{source_digest()}"
    if marker.exists() or not SHIPPED_DIR.is_dir():
        return
    files = sorted((f for f in SHIPPED_DIR.iterdir() if f.suffix in (".nbc", ".nbi")), key=lambda f: f.suffix)
    for f in files:  # .nbc before .nbi
        target = folder / f.name
        if not target.exists():
            tmp = folder / f".{f.name}.{uuid.uuid4().hex}.tmp"
            shutil.copyfile(f, tmp)
            os.replace(tmp, target)
    marker.write_bytes(b"")


def _candidates() -> list[tuple[Path, bool]]:
    """(folder, seed it) in the order of the module docstring; the last, a temporary folder, always works."""
    keyed = f"numba-{numba.__version__}-{source_digest()}"
    if os.environ.get("ATVSIM_CACHE_DIR"):
        first = [(Path(os.environ["ATVSIM_CACHE_DIR"]), False)]
    elif os.environ.get("NUMBA_CACHE_DIR"):
        first = [(Path(os.environ["NUMBA_CACHE_DIR"]) / keyed, True), (SHIPPED_DIR, False)]
    else:
        first = [(SHIPPED_DIR, False)]
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    user = f"atvsim-{os.getuid()}" if hasattr(os, "getuid") else "atvsim"
    return [*first, (Path(base) / "atvsim" / keyed, True), (Path(tempfile.gettempdir()) / user / keyed, True)]


def cache_folder() -> str:
    """The folder of the compiled core for this process (see the module docstring).

    The first writable one of the candidates: a folder that cannot be written (a read-only
    installation, a read-only home) is passed over, since a compilation must be able to save."""
    global _FOLDER
    if _FOLDER is not None:
        return _FOLDER
    for folder, seed in _candidates():
        if _writable(folder):
            if seed:
                try:
                    _seed(folder)
                except OSError:  # a partly seeded folder still works: what is missing compiles
                    pass
            _FOLDER = str(folder)
            return _FOLDER
    raise OSError("atvsim: no writable folder for the compiled core (ATVSIM_CACHE_DIR, the package, "
                  "~/.cache and the temporary folder are all read-only)")


def build_note() -> str:
    """What the package's compiled core was built for, against this process (for the progress line)."""
    try:
        built = dict(kv.split("=", 1) for kv in (SHIPPED_DIR / "BUILD").read_text().split())
    except (OSError, ValueError):
        return "the package was built without its compiled core"
    here = build_info()
    diff = [f"{k} {built.get(k)} (here {v})" for k, v in here.items() if built.get(k) != v]
    return ("built for " + ", ".join(diff)) if diff else "a signature or entry point the build did not compile"


def build_info() -> dict[str, str]:
    """numba's version, the CPU numba compiles for and the core's source hash."""
    import llvmlite.binding as llvm

    return {"numba": numba.__version__, "cpu": llvm.get_host_cpu_name(), "core": source_digest()}


class CoreCacheLocator(caching._CacheLocator):  # type: ignore[misc]
    """numba's cache locator for the functions of ``atvsim/core`` (other functions: not handled)."""

    def __init__(self, py_func: Any, py_file: str) -> None:
        self._lineno = py_func.__code__.co_firstlineno
        self._path = cache_folder()

    def ensure_cache_path(self) -> None:
        os.makedirs(self._path, exist_ok=True)

    def get_cache_path(self) -> str:
        return self._path

    def get_source_stamp(self) -> str:
        return source_digest()

    def get_disambiguator(self) -> str:
        return str(self._lineno)

    @classmethod
    def from_function(cls, py_func: Any, py_file: str) -> CoreCacheLocator | None:
        try:
            if Path(py_file).resolve().parent != CORE_DIR:
                return None
        except (OSError, TypeError):
            return None
        return cls(py_func, py_file)


def _name(data: Any) -> tuple[str, str] | None:
    """(qualified name, signature) of an atvsim core function being compiled, else None."""
    func = getattr(data.get("dispatcher"), "py_func", None)
    module = getattr(func, "__module__", None) or ""  # None for some numba internals (jitclass properties)
    if not module.startswith("atvsim."):
        return None
    name = f"{module.rsplit('.', 1)[-1]}.{getattr(func, '__qualname__', '?')}"
    args = data.get("args")
    return name, str(args)


class _Progress(event.Listener):  # type: ignore[misc]
    """One line on stderr for each atvsim entry point that compiles (the outermost compilation only)."""

    def __init__(self) -> None:
        self.depth = 0
        self.current: tuple[str, str, float] | None = None
        self.stop: threading.Event | None = None

    def on_start(self, ev: Any) -> None:
        self.depth += 1
        if self.depth != 1:
            return
        named = _name(ev.data)
        if named is None:
            return
        self.current = (named[0], named[1], time.perf_counter())
        if not NOTICES:
            return
        line = COMPILE_NOTICE.format(name=named[0], folder=cache_folder(), why=build_note())
        print(line, file=sys.stderr, flush=True)
        if sys.stderr.isatty():
            self.stop = threading.Event()
            threading.Thread(target=self._tick, args=(named[0], self.stop), daemon=True).start()

    def _tick(self, name: str, stop: threading.Event) -> None:
        start = time.perf_counter()
        while not stop.wait(1.0):
            print(f"\ratvsim: compiling {name}: {time.perf_counter() - start:.0f} s", end="", file=sys.stderr,
                  flush=True)

    def on_end(self, ev: Any) -> None:
        self.depth -= 1
        if self.depth != 0 or self.current is None:
            return
        name, sig, t0 = self.current
        self.current = None
        if self.stop is not None:
            self.stop.set()
            self.stop = None
            print("\r", end="", file=sys.stderr)
        seconds = time.perf_counter() - t0
        failed = bool(getattr(ev, "exc_details", None)) and ev.exc_details[0] is not None
        if not failed:
            COMPILED.append((name, sig, seconds))
        if NOTICES:
            line = f"atvsim: compiling {name} failed" if failed else COMPILE_DONE.format(name=name, seconds=seconds)
            print(line, file=sys.stderr, flush=True)


def install() -> None:
    """Put `CoreCacheLocator` first in numba's locators and listen for compilations (once per process)."""
    if getattr(caching, "_atvsim_installed", False):
        return
    caching.CacheImpl._locator_classes.insert(0, CoreCacheLocator)
    event.register("numba:compile", _Progress())
    caching._atvsim_installed = True
