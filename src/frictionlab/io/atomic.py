"""Write files completely or not at all.

A file is written to a temporary name in its destination folder and moved into place
with :func:`os.replace`, which is atomic on POSIX and Windows: a reader sees the old
file or the new one, never half of one. A folder of results is built beside its
destination and swapped in whole.
"""

from __future__ import annotations

import contextlib
import os
import shutil
import tempfile
from collections.abc import Iterator
from pathlib import Path

from frictionlab.errors import ParameterError

__all__ = [
    "OUTPUT_MARKER",
    "atomic_directory",
    "atomic_path",
    "check_output_folder",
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
        raise NotADirectoryError(f"cannot create {folder}: {existing} is not a folder")
    if not os.access(existing, os.W_OK | os.X_OK):
        raise PermissionError(f"cannot write in {existing}")


def _check_replaceable(path: Path, marker: str) -> None:
    """Refuse to replace a folder that is not an earlier output, or that holds the caller."""
    if path.exists() and not path.is_dir():
        raise NotADirectoryError(f"{path} exists and is not a folder")
    cwd = Path.cwd().resolve()
    if path == cwd or path in cwd.parents:
        raise ParameterError(
            f"refusing to replace {path}: it is the current folder or one above it; "
            "choose an output folder of its own"
        )
    if path.is_dir() and any(path.iterdir()) and not (path / marker).is_file():
        raise FileExistsError(
            f"refusing to replace {path}: it is not empty and was not written by frictionlab "
            f"(no {marker} in it); choose another output folder or empty it"
        )


@contextlib.contextmanager
def atomic_directory(path: str | Path, *, marker: str = OUTPUT_MARKER) -> Iterator[Path]:
    """Yield an empty staging folder; on success it replaces the folder ``path`` whole.

    If the block raises, the staging folder is deleted and ``path`` keeps its previous
    complete contents. The swap renames the old folder aside, renames the new one into
    place, then deletes the old one, so ``path`` is never a mix of two runs (between the
    two renames it is briefly absent; if the second fails, the old folder is put back).

    Only a missing or empty folder, or one an earlier call wrote (it holds the file
    ``marker``), is replaced; the staging folder gets that file too. Anything else, and
    the current working folder or one above it, is refused before any work is done.

    Raises
    ------
    NotADirectoryError, FileExistsError, ValueError
        ``path`` is a file; a foreign non-empty folder; the current folder or an
        ancestor of it.
    """
    path = check_output_folder(path, marker=marker)
    path.parent.mkdir(parents=True, exist_ok=True)
    staging = Path(tempfile.mkdtemp(prefix=f".{path.name}.new.", dir=path.parent))
    _usual_mode(staging, directory=True)
    try:
        (staging / marker).write_text(
            "Written by frictionlab. The next run into this folder replaces it whole.\n",
            encoding="utf-8",
        )
        yield staging
        _check_replaceable(path, marker)  # nothing foreign appeared meanwhile
    except BaseException:
        shutil.rmtree(staging, ignore_errors=True)
        raise
    old = None
    if path.exists():
        old = Path(tempfile.mkdtemp(prefix=f".{path.name}.old.", dir=path.parent))
        old.rmdir()
        os.replace(path, old)
    try:
        os.replace(staging, path)
    except BaseException:
        if old is not None:
            os.replace(old, path)  # put the previous results back
        shutil.rmtree(staging, ignore_errors=True)
        raise
    if old is not None:
        shutil.rmtree(old, ignore_errors=True)
