"""Write files completely or not at all.

A file is written to a temporary name in its destination folder and moved into place
with :func:`os.replace`, which is atomic on POSIX and Windows: a reader sees the old
file or the new one, never half of one. A folder of results is built beside its
destination and swapped in whole, under a per-folder lock; what a killed run leaves
beside it is restored or removed by the next run (or ``frictionlab clean``).

The lock is POSIX ``fcntl.flock``; where it does not exist (Windows) runs into the same
folder are not serialised, everything else holds.
"""

from __future__ import annotations

import contextlib
import glob
import os
import shutil
import tempfile
import time
from collections.abc import Callable, Iterator
from pathlib import Path

try:
    import fcntl
except ImportError:  # pragma: no cover - Windows: no flock; runs are not serialised
    fcntl = None
from frictionlab.errors import (
    OutputLockedError,
    OutputNotAFolderError,
    OutputNotOursError,
    OutputPermissionError,
    ParameterError,
)

__all__ = [
    "LOCK_WAIT",
    "OUTPUT_MARKER",
    "OutputLockedError",
    "atomic_directory",
    "atomic_path",
    "check_output_folder",
    "clean_output",
    "output_lock",
    "recover_output",
    "write_text_atomic",
]


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def _usual_mode(path: Path, *, directory: bool) -> None:
    # mkstemp and mkdtemp create 0600 / 0700; give the result the modes a plain
    # open() or mkdir() would have.
    os.chmod(path, (0o777 if directory else 0o666) & ~_umask())


@contextlib.contextmanager
def atomic_path(path: str | Path) -> Iterator[Path]:
    """Yield a temporary path to write; on success it replaces ``path``, else it is removed.

    Examples
    --------
    >>> with atomic_path("out.csv") as tmp:  # doctest: +SKIP
    ...     frame.to_csv(tmp)
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp_name = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    os.close(fd)
    tmp = Path(tmp_name)
    try:
        yield tmp
        _usual_mode(tmp, directory=False)
        _fsync(tmp)
        os.replace(tmp, path)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise


def _fsync(path: Path) -> None:
    """Flush ``path``'s data to disk, so that the rename cannot expose an empty file."""
    fd = os.open(path, os.O_RDONLY)
    try:
        os.fsync(fd)
    finally:
        os.close(fd)


def write_text_atomic(path: str | Path, text: str) -> Path:
    """Write ``text`` (UTF-8) to ``path`` atomically."""
    with atomic_path(path) as tmp:
        tmp.write_text(text, encoding="utf-8")
    return Path(path)


OUTPUT_MARKER = ".frictionlab-output"
"""File that marks a folder written by :func:`atomic_directory` (and so replaceable)."""


def check_output_folder(path: str | Path, *, marker: str = OUTPUT_MARKER) -> Path:
    """Check before any work that :func:`atomic_directory` may replace ``path``.

    Returns the resolved path. Raises as :func:`atomic_directory` would, so that a
    command can refuse a wrong ``--out`` before it spends time computing.
    """
    path = Path(path).resolve()
    _check_replaceable(path, marker)
    _check_creatable(path.parent)
    return path


def _check_creatable(folder: Path) -> None:
    """Refuse when ``folder`` (which holds the output and its staging copy) cannot be made
    or written: its nearest existing ancestor must be a folder this process may write."""
    existing = folder
    while not existing.exists():
        existing = existing.parent
    if not existing.is_dir():
        raise OutputNotAFolderError(f"cannot create {folder}: {existing} is not a folder")
    if not os.access(existing, os.W_OK | os.X_OK):
        raise OutputPermissionError(f"cannot write in {existing}")


def _check_replaceable(path: Path, marker: str) -> None:
    """Refuse to replace a folder that is not an earlier output, or that holds the caller."""
    if path.exists() and not path.is_dir():
        raise OutputNotAFolderError(f"{path} exists and is not a folder")
    cwd = Path.cwd().resolve()
    if path == cwd or path in cwd.parents:
        raise ParameterError(
            f"refusing to replace {path}: it is the current folder or one above it; "
            "choose an output folder of its own"
        )
    if path.is_dir() and any(path.iterdir()) and not (path / marker).is_file():
        raise OutputNotOursError(
            f"refusing to replace {path}: it is not empty and was not written by frictionlab "
            f"(no {marker} in it); choose another output folder or empty it"
        )


LOCK_WAIT = 30.0
"""Seconds a run waits for another run writing the same output folder before refusing."""

SWAP_STEPS = (
    "locked",
    "recovered",
    "staging-created",
    "marker-written",
    "written",
    "old-moved",
    "new-moved",
    "old-removed",
)
"""The steps of :func:`atomic_directory`, in order (see :data:`_step_hook`)."""

_step_hook: Callable[[str], None] | None = None
"""Called with each step's name as :func:`atomic_directory` passes it; ``None`` in normal
use. The fault-injection tests set it to end the process at a chosen step."""


def _step(name: str) -> None:
    if _step_hook is not None:
        _step_hook(name)


def _lock_path(path: Path) -> Path:
    return path.parent / f".{path.name}.lock"


@contextlib.contextmanager
def output_lock(path: str | Path, *, wait: float = LOCK_WAIT) -> Iterator[None]:
    """Hold the per-folder lock of the output folder ``path`` (``.NAME.lock`` beside it).

    An advisory ``flock`` on a file beside the folder (the folder itself is swapped): it
    is released by the kernel when the holder ends, however it ends, so a killed run never
    leaves a folder locked. The holder removes the file when it is done; a waiter that
    locked a file meanwhile removed tries again.

    Raises
    ------
    OutputLockedError
        Still held by another process after ``wait`` seconds.
    OSError
        The lock file cannot be created (a read-only or missing parent folder).
    """
    path = Path(path)
    if fcntl is None:  # pragma: no cover - Windows
        yield
        return
    lock_path = _lock_path(path)
    deadline = time.monotonic() + wait
    while True:
        fd = os.open(lock_path, os.O_RDWR | os.O_CREAT, 0o666)  # os.open applies the umask
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            holder = os.pread(fd, 32, 0).decode(errors="replace").strip()
            os.close(fd)
            if time.monotonic() >= deadline:
                raise OutputLockedError(
                    f"{path} is being written by another frictionlab run"
                    + (f" (process {holder})" if holder.isdigit() else "")
                    + f"; waited {wait:g} s. Run again when it has finished, or choose "
                    "another output folder"
                ) from None
            time.sleep(0.05)
            continue
        try:
            same = os.stat(lock_path).st_ino == os.fstat(fd).st_ino
        except FileNotFoundError:
            same = False
        if same:
            break
        os.close(fd)  # the holder removed this file as we locked it: lock the new one
    try:
        os.ftruncate(fd, 0)
        os.pwrite(fd, f"{os.getpid()}\n".encode(), 0)
        yield
    finally:
        lock_path.unlink(missing_ok=True)  # still held: waiters see the new file's inode
        os.close(fd)


def _leftovers(path: Path, kind: str) -> list[Path]:
    """The ``.NAME.new.*`` or ``.NAME.old.*`` folders beside ``path``, newest first."""
    found = [p for p in path.parent.glob(f".{glob.escape(path.name)}.{kind}.*") if p.is_dir()]
    return sorted(found, key=lambda p: p.stat().st_mtime, reverse=True)


def _ours(folder: Path, marker: str) -> bool:
    """A staging or set-aside folder of ours: it holds the marker, or nothing yet."""
    return (folder / marker).is_file() or not any(folder.iterdir())


def recover_output(path: str | Path, *, marker: str = OUTPUT_MARKER) -> list[str]:
    """Restore or remove what an interrupted :func:`atomic_directory` left beside ``path``.

    Call it holding :func:`output_lock` (so that no live run owns the leftovers).

    * ``path`` missing and a set-aside ``.NAME.old.*`` present (a crash between the two
      renames of the swap): the newest one is renamed back to ``path``, the previous
      complete results;
    * every other ``.NAME.old.*`` and every staging folder ``.NAME.new.*`` is removed.

    Only folders holding ``marker`` (or nothing) are touched.

    Returns
    -------
    list of str
        What was done, one line each (empty when nothing was left).
    """
    path = Path(path)
    actions: list[str] = []
    olds = [p for p in _leftovers(path, "old") if _ours(p, marker)]
    if olds and not path.exists():
        os.replace(olds[0], path)
        actions.append(f"restored {path} from {olds[0].name} (an interrupted run's swap)")
        olds = olds[1:]
    for folder in olds + [p for p in _leftovers(path, "new") if _ours(p, marker)]:
        shutil.rmtree(folder, ignore_errors=True)
        actions.append(f"removed {folder.name} (left by an interrupted run)")
    return actions


def clean_output(
    path: str | Path, *, marker: str = OUTPUT_MARKER, wait: float = LOCK_WAIT
) -> list[str]:
    """Under the folder's lock, :func:`recover_output`; the lines of what was done.

    A folder whose parent does not exist has nothing to clean.
    """
    path = Path(path).resolve()
    if not path.parent.is_dir():
        return []
    with output_lock(path, wait=wait):
        return recover_output(path, marker=marker)


@contextlib.contextmanager
def atomic_directory(
    path: str | Path, *, marker: str = OUTPUT_MARKER, wait: float = LOCK_WAIT
) -> Iterator[Path]:
    """Yield an empty staging folder; on success it replaces the folder ``path`` whole.

    If the block raises, the staging folder is deleted and ``path`` keeps its previous
    complete contents. The swap renames the old folder aside, renames the new one into
    place, then deletes the old one, so ``path`` is never a mix of two runs (between the
    two renames it is briefly absent; if the second fails, the old folder is put back).

    The whole call holds the folder's :func:`output_lock`: a second run into the same
    folder waits for it (up to ``wait`` s, then :class:`OutputLockedError`). First, under
    the lock, :func:`recover_output` restores or removes what a killed run left, so a
    crash between the two renames costs nothing but the interrupted run.

    Only a missing or empty folder, or one an earlier call wrote (it holds the file
    ``marker``), is replaced; the staging folder gets that file too. Anything else, and
    the current working folder or one above it, is refused before any work is done.

    Raises
    ------
    NotADirectoryError, FileExistsError, ValueError
        ``path`` is a file; a foreign non-empty folder; the current folder or an
        ancestor of it.
    OutputLockedError
        Another run kept the folder locked for ``wait`` seconds.
    """
    path = check_output_folder(path, marker=marker)
    path.parent.mkdir(parents=True, exist_ok=True)
    with output_lock(path, wait=wait):
        _step("locked")
        recover_output(path, marker=marker)
        _step("recovered")
        _check_replaceable(path, marker)
        staging = Path(tempfile.mkdtemp(prefix=f".{path.name}.new.", dir=path.parent))
        _step("staging-created")
        try:
            _usual_mode(staging, directory=True)
            (staging / marker).write_text(
                "Written by frictionlab. The next run into this folder replaces it whole.\n",
                encoding="utf-8",
            )
            _step("marker-written")
            yield staging
            _step("written")
            _check_replaceable(path, marker)  # nothing foreign appeared meanwhile
        except BaseException:
            shutil.rmtree(staging, ignore_errors=True)
            raise
        _swap(staging, path)


def _swap(staging: Path, path: Path) -> None:
    old = None
    if path.exists():
        old = Path(tempfile.mkdtemp(prefix=f".{path.name}.old.", dir=path.parent))
        old.rmdir()
        os.replace(path, old)
        _step("old-moved")
    try:
        os.replace(staging, path)
    except BaseException:
        if old is not None:
            os.replace(old, path)  # put the previous results back
        shutil.rmtree(staging, ignore_errors=True)
        raise
    _step("new-moved")
    if old is not None:
        shutil.rmtree(old, ignore_errors=True)
    _step("old-removed")
