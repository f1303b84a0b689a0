"""Every file rotorlab writes is written atomically: a temporary file in the target's folder, flushed
to disk (fsync), then renamed over the target (``os.replace``). A save that fails part-way (disk
full, a file-size limit, Ctrl-C, an error in the writer) leaves the old file byte for byte as it was
and no temporary file behind, and raises :class:`~rotorlab.errors.SaveError` naming the path
(a KeyboardInterrupt is re-raised as it is, after the clean-up).

Use :func:`atomic_path` for writers that take a path (NetCDF, matplotlib), :func:`atomic_open` for
writers that take a file object, :func:`write_text` for a string.
"""

from __future__ import annotations

import contextlib
import os
import signal
import tempfile
import threading
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import IO, Union

from .errors import SaveError

__all__ = ["atomic_path", "atomic_open", "write_text", "deferred_interrupt", "FileExistsSaveError"]

PathLike = Union[str, os.PathLike]


def _target(path: PathLike) -> Path:
    """The file to replace: a symbolic link is followed (the link stays, its target is replaced)."""
    p = Path(path)
    return Path(os.path.realpath(p)) if p.is_symlink() else p


def _mode_for(target: Path) -> int:
    """Permissions of the new file: the old file's, or 0o666 less the umask for a new one."""
    try:
        return target.stat().st_mode & 0o7777
    except OSError:
        umask = os.umask(0)
        os.umask(umask)
        return 0o666 & ~umask


def _fsync_file(path: Path) -> None:
    fd = os.open(path, os.O_RDONLY)
    try:
        os.fsync(fd)
    finally:
        os.close(fd)


def _fsync_dir(folder: Path) -> None:
    with contextlib.suppress(OSError):          # not every file system lets a directory be fsynced
        fd = os.open(folder, os.O_RDONLY)
        try:
            os.fsync(fd)
        finally:
            os.close(fd)


class FileExistsSaveError(SaveError, FileExistsError):
    """A file that must be new (``replace=False``) exists already; nothing was written."""


def _place(tmp: Path, target: Path, replace: bool) -> None:
    """Move the finished temporary file onto ``target``: ``os.replace``, or with ``replace`` False a
    hard link that fails if ``target`` exists (no clobbering of a file made in the meantime)."""
    if replace:
        os.replace(tmp, target)
        return
    try:
        os.link(tmp, target)
    except FileExistsError:
        raise FileExistsSaveError(f"{target}: the file exists; choose another name or remove it") from None
    except OSError:                              # a file system without hard links
        if target.exists():
            raise FileExistsSaveError(f"{target}: the file exists; choose another name or remove it") from None
        os.replace(tmp, target)


@contextlib.contextmanager
def atomic_path(path: PathLike, *, replace: bool = True) -> Iterator[Path]:
    """Yield a temporary path next to ``path`` with the same suffix (so format-by-suffix writers
    such as ``savefig`` and ``to_netcdf`` work); when the block ends without an exception the
    temporary file is fsynced and replaces ``path`` (with ``replace`` False: becomes ``path``, which
    must not exist; :class:`FileExistsSaveError` otherwise). The folder is created if missing."""
    target = _target(path)
    folder = target.parent
    try:
        folder.mkdir(parents=True, exist_ok=True)
        fd, name = tempfile.mkstemp(dir=folder, prefix=f".{target.name}.", suffix=f".tmp{target.suffix}")
        os.close(fd)
    except OSError as err:
        raise SaveError(f"cannot write {path}: {err.strerror or err}") from None
    tmp = Path(name)
    try:
        yield tmp
        os.chmod(tmp, _mode_for(target))
        _fsync_file(tmp)
        _place(tmp, target, replace)
        _fsync_dir(folder)
    except KeyboardInterrupt:
        tmp.unlink(missing_ok=True)
        raise
    except SaveError:
        tmp.unlink(missing_ok=True)
        raise
    except Exception as err:
        tmp.unlink(missing_ok=True)
        reason = err.strerror if isinstance(err, OSError) and err.strerror else f"{type(err).__name__}: {err}"
        raise SaveError(f"could not write {path} ({reason}); the existing file, if any, is unchanged") from err
    finally:
        tmp.unlink(missing_ok=True)             # also after a GeneratorExit or an interrupt in the clean-up


@contextlib.contextmanager
def atomic_open(path: PathLike, mode: str = "w", *, encoding: str | None = "utf-8",
                newline: str | None = None, replace: bool = True) -> Iterator[IO]:
    """``open(path, mode)`` onto a temporary file that replaces ``path`` when the block succeeds."""
    if mode not in ("w", "wb", "wt"):
        raise ValueError(f"atomic_open: mode must be 'w', 'wt' or 'wb', got {mode!r}")
    with atomic_path(path, replace=replace) as tmp:
        kwargs = {} if "b" in mode else {"encoding": encoding, "newline": newline}
        with open(tmp, mode, **kwargs) as fh:
            yield fh
            fh.flush()


def write_text(path: PathLike, text: str, encoding: str = "utf-8", *, replace: bool = True) -> Path:
    """Write ``text`` to ``path`` atomically (``replace`` False: only as a new file); returns the path."""
    with atomic_open(path, "w", encoding=encoding, replace=replace) as fh:
        fh.write(text)
    return Path(path)


@contextlib.contextmanager
def deferred_interrupt() -> Iterator[Callable[[], None]]:
    """Hold back Ctrl-C (SIGINT) while the block runs and raise the KeyboardInterrupt after it.

    Used where being cut short loses work: a save that must complete (a sweep's last checkpoint),
    or a pool of tasks whose shutdown can hang when the interrupt lands inside concurrent.futures'
    queue and lock handling (measured: a hang in 1 of 15 interrupts on a loaded machine). The
    context yields a ``check()`` that raises the held-back interrupt at a safe point of the block
    (between tasks). A second Ctrl-C interrupts at once. Off the main thread, or under a user's own
    SIGINT handler, nothing changes."""
    if threading.current_thread() is not threading.main_thread() \
            or signal.getsignal(signal.SIGINT) is not signal.default_int_handler:
        yield lambda: None
        return
    pressed: list[bool] = []

    def on_sigint(signum, frame):
        if pressed:
            raise KeyboardInterrupt
        pressed.append(True)

    def check() -> None:
        if pressed:
            raise KeyboardInterrupt

    previous = signal.signal(signal.SIGINT, on_sigint)
    try:
        yield check
    finally:
        signal.signal(signal.SIGINT, previous)
    check()
