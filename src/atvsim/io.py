"""File helpers shared by the outer layers: safe reading, atomic writes, folder locks.

Inputs are read only from regular files of bounded size (a FIFO, a device
such as ``/dev/zero`` or a huge file is refused with one line, never read).

Outputs are written to a temporary file ``.NAME.XXXXXXXX.part`` in the
destination folder, held under an OS lock while it is written, and renamed
into place, so an interrupted write never leaves a half-written file and never
destroys the previous version. A temporary file left by a killed writer (its
lock is gone with the process) is removed by the next write into that folder.
Without ``force`` the destination is created exclusively: of two writers of
one new file, the second refuses instead of replacing the first one's result.
"""

from __future__ import annotations

import errno
import os
import re
import stat
import tempfile
import tomllib
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from typing import Any, BinaryIO

from .errors import ConfigError, OutputExistsError

try:  # POSIX
    import fcntl
except ImportError:  # pragma: no cover - Windows
    fcntl = None  # type: ignore[assignment]

__all__ = ["atomic_write", "check_writable", "clean_stale_parts", "FolderLock", "MAX_INPUT_BYTES", "parquet_bytes",
           "path_exists", "file_reference", "is_path", "read_input", "read_text", "read_toml", "resolve_input",
           "show_path", "write_bytes_atomic", "write_text_atomic"]

#: Largest input file (TOML, CSV) read, bytes.
MAX_INPUT_BYTES = 64 * 2**20
#: Names of the temporary files of atomic writes: ``.NAME.`` + 8 characters of mkstemp + ``.part``.
_PART = re.compile(r"^\..+\.[A-Za-z0-9_]{8}\.part$")


def show_path(path: str | os.PathLike[str], limit: int = 200) -> str:
    """A path as messages show it: quoted, control characters escaped (one line), a long one cut."""
    text = repr(os.fspath(path)) if isinstance(path, (str, os.PathLike)) else repr(path)
    return text if len(text) <= limit else f"{text[: limit - 25]}... ({len(text)} characters)"


def path_exists(path: str | os.PathLike[str]) -> bool:
    """Whether ``path`` exists; False for a name the system cannot even look up (too long, invalid)."""
    try:
        return os.path.exists(path)
    except (OSError, ValueError):
        return False


# ------------------------------------------------------------------------------------------ names and paths


def is_path(ref: str | os.PathLike[str]) -> bool:
    """Whether a reference to an input names a file rather than a shipped preset.

    The one rule of every input that can be either (vehicles, terrains, soils, steering data, manoeuvres):
    a path-like object is a file; a string is a file when it contains a path separator or ends in
    ``.toml`` (``./paper-fig5``, ``cars/v.toml``, ``v.toml``); any other string is a shipped name, and the
    working folder is never looked at for it (a file or folder there called ``paper-fig5`` or ``firm``
    changes nothing).
    """
    if isinstance(ref, os.PathLike):
        return True
    s = str(ref)
    return "/" in s or os.sep in s or bool(os.altsep and os.altsep in s) or s.lower().endswith(".toml")


def file_reference(ref: Any, base: str | os.PathLike[str] | None) -> Any:
    """A reference written in a file in the folder ``base``: a relative path (`is_path`) joined to ``base``;
    anything else (a shipped name, a table, an absolute path) as it is."""
    if base is None or not isinstance(ref, (str, os.PathLike)) or not is_path(ref):
        return ref
    p = Path(ref)
    return ref if p.is_absolute() else str(Path(base) / p)


def resolve_input(ref: str | os.PathLike[str], *, names: Sequence[str], what: str,
                  aliases: Mapping[str, str] | None = None,
                  base: str | os.PathLike[str] | None = None) -> str | Path:
    """Resolve a reference to an input: a shipped name (returned as ``str``) or a file (returned as `Path`).

    Parameters
    ----------
    ref : str or path-like
        What the user wrote. A file if `is_path` says so, else a shipped name.
    names : sequence of str
        The shipped names.
    what : str
        What is named, for the message (``"vehicle preset"``, ``"soil"``...).
    aliases : mapping of str to str, optional
        Other names of shipped items (``"loose sand"`` -> ``"dry-sand"``); matched after
        normalising case, spaces and underscores to ``-``.
    base : path-like, optional
        The folder of the file the reference was written in: a relative path is relative to it
        (a reference typed on the command line is relative to the working folder).

    Raises
    ------
    ConfigError
        An unknown name (with the shipped names, and the form a file needs).
    """
    if is_path(ref):
        return Path(file_reference(ref, base))
    if not isinstance(ref, str):
        raise ConfigError(f"{what} {ref!r}: expected a name or a TOML file path")
    if ref in names:
        return ref
    key = re.sub(r"[\s_-]+", "-", ref.strip().lower())
    table = {re.sub(r"[\s_-]+", "-", k.lower()): val for k, val in (aliases or {}).items()}
    table.update({n.lower(): n for n in names})
    if key in table:
        return table[key]
    hint = f"./{ref}" if ref and len(ref) <= 100 else "./NAME"
    raise ConfigError(f"unknown {what} {show_path(ref, 120)}; available: {', '.join(names)}, or a TOML file "
                      f"(a file needs a path separator or the .toml suffix, e.g. {hint})")


# ------------------------------------------------------------------------------------------ reading


def read_input(path: str | os.PathLike[str], *, what: str = "file", max_bytes: int = MAX_INPUT_BYTES) -> bytes:
    """The bytes of a regular input file of at most ``max_bytes``; every failure is one `ConfigError`.

    A FIFO, a socket or a device is refused without being opened for a
    blocking read (so it cannot hang), and a larger file without being read.

    Parameters
    ----------
    path : path-like
        The file.
    what : str, optional
        What the file is (for the message).
    max_bytes : int, optional
        Size limit, bytes (default `MAX_INPUT_BYTES`).
    """
    p = Path(path)
    name = show_path(p)
    try:
        st = os.stat(p)
    except FileNotFoundError:
        raise ConfigError(f"{name}: no such file") from None
    except OSError as exc:
        raise ConfigError(f"{name}: cannot be read ({exc.strerror})") from None
    _check_regular(name, st, what, max_bytes)
    try:
        fd = os.open(p, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0) | getattr(os, "O_CLOEXEC", 0))
    except OSError as exc:
        raise ConfigError(f"{name}: cannot be read ({exc.strerror})") from None
    try:
        st = os.fstat(fd)  # the file opened is the one checked (no swap in between)
        _check_regular(name, st, what, max_bytes)
        chunks = []
        left = max_bytes + 1
        while left > 0:
            b = os.read(fd, min(left, 1 << 20))
            if not b:
                break
            chunks.append(b)
            left -= len(b)
    except OSError as exc:
        raise ConfigError(f"{name}: cannot be read ({exc.strerror})") from None
    finally:
        os.close(fd)
    data = b"".join(chunks)
    if len(data) > max_bytes:
        raise ConfigError(f"{name}: larger than {max_bytes // 2**20} MiB; a {what} may be at most that size")
    return data


def _check_regular(name: str, st: os.stat_result, what: str, max_bytes: int) -> None:
    if stat.S_ISDIR(st.st_mode):
        raise ConfigError(f"{name}: is a directory, expected a {what}")
    if not stat.S_ISREG(st.st_mode):
        kind = ("a FIFO" if stat.S_ISFIFO(st.st_mode) else "a socket" if stat.S_ISSOCK(st.st_mode)
                else "a device" if (stat.S_ISCHR(st.st_mode) or stat.S_ISBLK(st.st_mode)) else "not a regular file")
        raise ConfigError(f"{name}: is {kind}; expected a regular {what}")
    if st.st_size > max_bytes:
        raise ConfigError(f"{name}: {st.st_size / 2**20:.0f} MiB; a {what} may be at most {max_bytes // 2**20} MiB")


def read_text(path: str | os.PathLike[str], *, what: str = "file", max_bytes: int = MAX_INPUT_BYTES) -> str:
    """`read_input` decoded as UTF-8 (a leading byte-order mark is dropped)."""
    raw = read_input(path, what=what, max_bytes=max_bytes)
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise ConfigError(f"{show_path(path)}: not valid UTF-8 (byte {exc.start}); {what}s must be UTF-8") from None
    return text[1:] if text.startswith("\ufeff") else text


def read_toml(path: str | os.PathLike[str]) -> dict[str, Any]:
    """Read a TOML file, turning every failure into one clear `ConfigError`.

    The message names the file, the line and the column; it never quotes the
    file's text (the file may not be a TOML file at all).

    Parameters
    ----------
    path : path-like
        The file to read.

    Returns
    -------
    dict
        The parsed table.
    """
    p = Path(path)
    text = read_text(p, what="TOML file")
    if not text.strip():
        raise ConfigError(f"{show_path(p)}: the file is empty")
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ConfigError(f"{show_path(p)}: malformed TOML: {exc}{_toml_key(text, str(exc))}") from None
    except RecursionError:
        raise ConfigError(f"{show_path(p)}: malformed TOML: arrays or tables nested too deeply") from None


def _toml_key(text: str, message: str) -> str:
    """`` (key 'name')`` when the failing line starts with a plain ``key =`` (only a key, never a value)."""
    m = re.search(r"line (\d+)", message)
    if not m:
        return ""
    lines = text.splitlines()
    k = int(m.group(1))
    if not 1 <= k <= len(lines):
        return ""
    km = re.match(r"\s*([A-Za-z0-9_.-]{1,40})\s*=", lines[k - 1])
    return f" (key {km.group(1)!r})" if km else ""


# ------------------------------------------------------------------------------------------ writing


def check_writable(path: str | os.PathLike[str], *, force: bool = True) -> Path:
    """Return ``path`` as a `pathlib.Path` after checking it may be written, before any work is done.

    Parameters
    ----------
    path : path-like
        Destination file.
    force : bool, optional
        If False, an existing file is refused with an `OutputExistsError`.

    Raises
    ------
    ConfigError
        The path is a directory, its folder is a file or is not writable, or
        (without ``force``) the file exists.
    """
    p = Path(path)
    name = show_path(p)
    if p.is_dir():
        raise ConfigError(f"output {name} is a directory; give a file name")
    if p.exists() and not p.is_file():  # a device, a FIFO, a socket: never replaced by a file
        raise ConfigError(f"output {name} exists and is not a regular file; give a file name")
    if (p.exists() or p.is_symlink()) and not force:
        raise OutputExistsError(f"output {name} exists and is kept (allow overwriting it with force)")
    folder = p.parent
    while not folder.exists():  # the folders to be created: the first one that exists must be writable
        if folder.is_symlink():
            raise ConfigError(f"output {name}: folder {show_path(folder)} is a broken link")
        folder = folder.parent
    if not folder.is_dir():
        raise ConfigError(f"output {name}: {show_path(folder)} is a file, not a folder")
    if not os.access(folder, os.W_OK | os.X_OK) or not _can_create(folder, p.name):
        raise ConfigError(f"output {name}: folder {show_path(folder)} is not writable")
    return p


def _can_create(folder: Path, name: str) -> bool:
    """Whether a file can be created in ``folder`` (tried: permissions alone miss read-only mounts for root)."""
    try:
        fd, probe = tempfile.mkstemp(prefix=f".{name}.", suffix=".part", dir=folder)
    except OSError:
        return False
    os.close(fd)
    try:
        os.unlink(probe)
    except OSError:
        pass
    return True


def clean_stale_parts(folder: str | os.PathLike[str], name: str | None = None) -> list[Path]:
    """Remove the temporary files of killed atomic writes in ``folder`` (all, or those of ``name``).

    A temporary file is removed only if no process holds its lock, i.e. its
    writer is gone. Returns the files removed.
    """
    d = Path(folder)
    removed: list[Path] = []
    if fcntl is None or not d.is_dir():
        return removed
    prefix = f".{name}." if name is not None else "."
    try:
        entries = list(os.scandir(d))
    except OSError:
        return removed
    for e in entries:
        if not (e.name.startswith(prefix) and _PART.match(e.name)) or not e.is_file(follow_symlinks=False):
            continue
        try:
            fd = os.open(e.path, os.O_RDONLY | getattr(os, "O_CLOEXEC", 0))
        except OSError:
            continue
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:  # a live writer holds it
            os.close(fd)
            continue
        try:
            if os.path.samestat(os.fstat(fd), os.stat(e.path)):
                os.unlink(e.path)
                removed.append(Path(e.path))
        except OSError:
            pass
        finally:
            os.close(fd)
    return removed


def _locked_temp(folder: Path, name: str) -> tuple[int, str]:
    """A new temporary file for ``name`` in ``folder``, locked by this process."""
    for _ in range(100):
        fd, tmp = tempfile.mkstemp(prefix=f".{name}.", suffix=".part", dir=folder)
        if fcntl is None:  # pragma: no cover
            return fd, tmp
        fcntl.flock(fd, fcntl.LOCK_EX)
        try:  # a cleaner may have removed it between mkstemp and flock: then take another
            if os.path.samestat(os.fstat(fd), os.stat(tmp)):
                return fd, tmp
        except FileNotFoundError:
            pass
        os.close(fd)
    raise OSError(errno.EAGAIN, "cannot create a temporary file", str(folder))  # pragma: no cover


def atomic_write(
    path: str | os.PathLike[str],
    writer: Callable[[BinaryIO], Any],
    *,
    force: bool = True,
) -> Path:
    """Write a file atomically: to a locked temporary name in the same folder, then rename.

    Parameters
    ----------
    path : path-like
        Destination file. Missing parent folders are created.
    writer : callable
        Called with an open binary file object; writes the content.
    force : bool, optional
        If False, an existing destination is refused (`OutputExistsError`),
        also one that another process created while this one was writing.

    Returns
    -------
    pathlib.Path
        The destination path.
    """
    p = check_writable(path, force=force)
    p.parent.mkdir(parents=True, exist_ok=True)
    clean_stale_parts(p.parent, p.name)
    fd, tmp = _locked_temp(p.parent, p.name)
    try:
        with os.fdopen(fd, "wb") as fh:
            writer(fh)
            fh.flush()
            os.fsync(fh.fileno())
            os.chmod(tmp, 0o666 & ~_umask())  # mkstemp makes 0600; give the usual permissions
            if force:
                os.replace(tmp, p)
            else:
                _link_exclusive(tmp, p)
    except BaseException:
        try:
            os.unlink(tmp)
        except FileNotFoundError:
            pass
        raise
    return p


def _link_exclusive(tmp: str, p: Path) -> None:
    """Move ``tmp`` to ``p`` only if ``p`` does not exist (atomically where hard links work)."""
    try:
        os.link(tmp, p)
    except FileExistsError:
        raise OutputExistsError(f"output {show_path(p)} exists (written meanwhile by another process) and is kept "
                                "(allow overwriting it with force)") from None
    except OSError as exc:
        if exc.errno not in (errno.EPERM, errno.ENOTSUP, errno.EOPNOTSUPP, errno.EXDEV, errno.EMLINK):
            raise
        try:  # no hard links here: claim the name exclusively, then replace the claim
            os.close(os.open(p, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o644))
        except FileExistsError:
            raise OutputExistsError(f"output {show_path(p)} exists (written meanwhile by another process) and is "
                                    "kept (allow overwriting it with force)") from None
        os.replace(tmp, p)
        return
    os.unlink(tmp)


def write_bytes_atomic(path: str | os.PathLike[str], data: bytes, *, force: bool = True) -> Path:
    """`atomic_write` of ready bytes (a rendered figure, a Parquet table)."""
    return atomic_write(path, lambda fh: fh.write(data), force=force)


def parquet_bytes(table: Any, metadata: dict[str, str] | None = None) -> bytes:
    """A pandas DataFrame as Parquet bytes (pyarrow), without its index, with optional key-value metadata."""
    import io

    if not metadata:
        buf = io.BytesIO()
        table.to_parquet(buf, index=False)
        return buf.getvalue()
    import pyarrow as pa
    import pyarrow.parquet as pq

    t = pa.Table.from_pandas(table, preserve_index=False)
    t = t.replace_schema_metadata({**(t.schema.metadata or {}), **{k.encode(): v.encode() for k, v in metadata.items()}})
    sink = pa.BufferOutputStream()
    pq.write_table(t, sink)
    return sink.getvalue().to_pybytes()


def write_text_atomic(path: str | os.PathLike[str], text: str, *, force: bool = True) -> Path:
    """Write ``text`` (UTF-8) to ``path`` atomically; see `atomic_write`."""
    data = text.encode("utf-8")
    return atomic_write(path, lambda fh: fh.write(data), force=force)


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


# ------------------------------------------------------------------------------------------ locks


class FolderLock:
    """An exclusive OS lock (``flock``) on ``folder/.lock``, held while the context is open.

    A second process (or a second lock in this one) that asks for it gets a
    `ConfigError` at once instead of waiting; the lock is released when the
    holder closes it or dies. The holder removes ``.lock`` when it is done (a
    finished folder holds only its results); a process killed while holding it
    leaves it, unlocked, and the next holder takes it over.

    Parameters
    ----------
    folder : path-like
        The folder (created if missing).
    what : str, optional
        What the folder is (for the message).
    """

    def __init__(self, folder: str | os.PathLike[str], what: str = "folder") -> None:
        self.folder = Path(folder)
        self.what = what
        self.fd: int | None = None

    @staticmethod
    def _busy(folder: Path, what: str) -> ConfigError:
        return ConfigError(f"{show_path(folder)}: in use by another run (it holds the {what}'s lock "
                           f"{show_path(folder / '.lock')}); wait for it to finish or use another output folder")

    @classmethod
    def check_free(cls, folder: str | os.PathLike[str], what: str = "folder") -> None:
        """Raise the "in use" `ConfigError` if another holder has ``folder``'s lock now (nothing is created)."""
        path = Path(folder) / ".lock"
        if fcntl is None or not path.is_file():
            return
        try:
            fd = os.open(path, os.O_RDONLY | getattr(os, "O_CLOEXEC", 0))
        except OSError:
            return
        try:
            fcntl.flock(fd, fcntl.LOCK_SH | fcntl.LOCK_NB)
        except OSError:
            raise cls._busy(Path(folder), what) from None
        finally:
            os.close(fd)

    def __enter__(self) -> FolderLock:
        import time

        self.folder.mkdir(parents=True, exist_ok=True)
        path = self.folder / ".lock"
        deadline = time.monotonic() + 0.5  # a `check_free` probe holds the lock for microseconds only
        while True:
            fd = os.open(path, os.O_RDWR | os.O_CREAT | getattr(os, "O_CLOEXEC", 0), 0o644)
            if fcntl is None:
                break
            try:
                fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
            except OSError:
                os.close(fd)
                if time.monotonic() > deadline:
                    raise self._busy(self.folder, self.what) from None
                time.sleep(0.01)
                continue
            if _same_file(fd, path):  # not a file its last holder removed after we opened it
                break
            os.close(fd)
        os.ftruncate(fd, 0)
        os.write(fd, f"{os.getpid()}\n".encode())
        self.fd = fd
        return self

    def __exit__(self, *exc: Any) -> None:
        if self.fd is not None:
            # removed while still held: a locker that opened it meanwhile sees it gone (`_same_file`) and retries
            try:
                if _same_file(self.fd, self.folder / ".lock"):
                    os.unlink(self.folder / ".lock")
            except OSError:
                pass
            os.close(self.fd)  # releases the lock
            self.fd = None


def _same_file(fd: int, path: Path) -> bool:
    """Whether the open file ``fd`` is the file at ``path`` now."""
    try:
        a, b = os.fstat(fd), os.stat(path)
    except OSError:
        return False
    return (a.st_dev, a.st_ino) == (b.st_dev, b.st_ino)
