"""A sweep's folder: its manifest, one file per finished chunk, what ``--resume`` reads.

::

    DIR/.frictionlab-output       the marker of a folder frictionlab may replace
    DIR/sweep.json                digest of the sweep, runs, runs per chunk, version
    DIR/chunks/chunk-000007.npz   runs [7 c, 8 c): metrics, ok, reason (traces)

Every file is written atomically (:mod:`frictionlab.io.atomic`) as its chunk lands, so
a sweep killed at any moment leaves only whole chunks; ``--resume`` checks the stored
digest against the sweep's and computes only the chunks that are missing. The folder
is held under its :func:`~frictionlab.io.atomic.output_lock` while a sweep writes it.
"""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import numpy as np

from frictionlab.errors import SweepError
from frictionlab.io.atomic import (
    OUTPUT_MARKER,
    atomic_path,
    check_output_folder,
    write_text_atomic,
)
from frictionlab.sim.many import METRIC_NAMES, BatchRuns

__all__ = ["MANIFEST", "SweepStore", "join_runs"]

MANIFEST = "sweep.json"
"""The manifest's file name in the sweep's folder."""

_FORMAT = 1
"""Version of the chunk files' layout."""


class SweepStore:
    """The chunk files of one sweep in ``folder``.

    Parameters
    ----------
    folder : Path
        The sweep's output folder.
    digest : str
        The sweep's :meth:`~frictionlab.sweep.spec.Sweep.digest`.
    n_runs, chunk : int
        Runs of the sweep, runs per chunk.
    """

    def __init__(self, folder: Path, digest: str, n_runs: int, chunk: int) -> None:
        self.folder = Path(folder)
        self.digest = digest
        self.n_runs = n_runs
        self.chunk = chunk

    @property
    def n_chunks(self) -> int:
        """Number of chunks, ``ceil(n_runs / chunk)``."""
        return -(-self.n_runs // self.chunk)

    def bounds(self, index: int) -> tuple[int, int]:
        """The runs ``[start, stop)`` of chunk ``index``."""
        start = index * self.chunk
        return start, min(start + self.chunk, self.n_runs)

    def _path(self, index: int) -> Path:
        return self.folder / "chunks" / f"chunk-{index:06d}.npz"

    @classmethod
    def open(
        cls, folder: str | Path, digest: str, n_runs: int, chunk: int, *, resume: bool
    ) -> SweepStore:
        """Start a sweep in ``folder``, or (``resume``) take up the one stored there.

        Without ``resume`` the folder must be missing, empty or one frictionlab wrote
        (its marker); its contents are removed. With ``resume`` its manifest must be of
        the same sweep (digest and runs); the stored runs per chunk are kept.

        Raises
        ------
        SweepError
            ``resume`` and no sweep, or another sweep, stored in ``folder``.
        OSError, ValueError
            A foreign folder, a file, or the current folder (as ``--out`` refuses them).
        """
        folder = check_output_folder(folder)
        manifest = folder / MANIFEST
        if resume:
            if not manifest.is_file():
                raise SweepError(f"--resume: {folder} holds no sweep ({MANIFEST} is missing)")
            try:
                stored = json.loads(manifest.read_text(encoding="utf-8"))
                same = stored["digest"] == digest and stored["runs"] == n_runs
                chunk = int(stored["chunk"])
            except (ValueError, KeyError, TypeError) as exc:
                raise SweepError(f"--resume: {manifest} is unreadable: {exc}") from None
            if not same:
                raise SweepError(
                    f"--resume: {folder} holds another sweep (its digest "
                    f"{str(stored.get('digest'))[:12]}…, {stored.get('runs')} runs; this sweep "
                    f"{digest[:12]}…, {n_runs} runs); run it without --resume into another "
                    "folder, or with the sweep file that made it"
                )
            for partial in (folder / "chunks").glob(".chunk-*.tmp"):
                partial.unlink(missing_ok=True)  # a chunk's file being written when killed
            return cls(folder, digest, n_runs, chunk)
        if folder.exists():
            shutil.rmtree(folder)  # ours (the check above), or empty
        (folder / "chunks").mkdir(parents=True)
        write_text_atomic(
            folder / OUTPUT_MARKER,
            "Written by frictionlab. The next run into this folder replaces it whole.\n",
        )
        from frictionlab import __version__

        text = json.dumps(
            {"digest": digest, "runs": n_runs, "chunk": chunk, "format": _FORMAT,
             "frictionlab_version": __version__},
            indent=2,
        )  # fmt: skip
        write_text_atomic(manifest, text + "\n")
        return cls(folder, digest, n_runs, chunk)

    def done(self) -> list[int]:
        """The chunks on disk, whole, of this sweep."""
        found = []
        for index in range(self.n_chunks):
            path = self._path(index)
            if path.is_file() and self._whole(index):
                found.append(index)
        return found

    def _whole(self, index: int) -> bool:
        """Chunk ``index``'s file is of this sweep and readable (else it is computed again)."""
        start, stop = self.bounds(index)
        try:
            with np.load(self._path(index), allow_pickle=False) as data:
                return (
                    str(data["digest"]) == self.digest
                    and int(data["start"]) == start
                    and data["ok"].size == stop - start
                )
        except (OSError, ValueError, KeyError, EOFError):
            return False

    def missing(self) -> list[int]:
        """The chunks still to compute."""
        done = set(self.done())
        return [i for i in range(self.n_chunks) if i not in done]

    def write(self, index: int, runs: BatchRuns) -> Path:
        """Write chunk ``index`` (atomically)."""
        start, stop = self.bounds(index)
        if len(runs) != stop - start:
            raise SweepError(f"chunk {index}: {len(runs)} runs, expected {stop - start}")
        arrays = {f"metric_{name}": runs.metrics[name] for name in METRIC_NAMES}
        arrays.update(ok=runs.ok, reason=np.asarray(runs.reason, dtype=str),
                      digest=np.asarray(self.digest), start=np.asarray(start))  # fmt: skip
        if runs.traces is not None:
            arrays.update(traces=runs.traces, time=runs.time, columns=np.asarray(runs.columns))
        path = self._path(index)
        with atomic_path(path) as tmp, open(tmp, "wb") as handle:
            np.savez(handle, **arrays)
        return path

    def read(self, index: int) -> BatchRuns:
        """Chunk ``index`` as written."""
        with np.load(self._path(index), allow_pickle=False) as data:
            start, stop = self.bounds(index)
            if str(data["digest"]) != self.digest or int(data["start"]) != start:
                raise SweepError(f"chunk {index} is of another sweep")
            ok = data["ok"].astype(bool)
            if ok.size != stop - start:
                raise SweepError(f"chunk {index}: {ok.size} runs, expected {stop - start}")
            traces = data["traces"] if "traces" in data else None
            return BatchRuns(
                metrics={name: data[f"metric_{name}"] for name in METRIC_NAMES},
                ok=ok,
                reason=tuple(str(r) for r in data["reason"]),
                traces=traces,
                columns=tuple(str(c) for c in data["columns"]) if traces is not None else (),
                time=data["time"] if traces is not None else None,
            )

    def read_all(self) -> BatchRuns:
        """Every chunk, joined in run order."""
        return join_runs([self.read(i) for i in range(self.n_chunks)])


def join_runs(parts: list[BatchRuns]) -> BatchRuns:
    """Chunks of runs joined in order into one :class:`BatchRuns`."""
    traced = [p for p in parts if p.traces is not None]
    traces = None
    if traced:  # a chunk whose every run failed has no trace: NaN rows of the same shape
        rows = traced[0].traces.shape[1:]
        traces = np.concatenate(
            [p.traces if p.traces is not None else np.full((len(p), *rows), np.nan) for p in parts]
        )
    return BatchRuns(
        metrics={name: np.concatenate([p.metrics[name] for p in parts]) for name in METRIC_NAMES},
        ok=np.concatenate([p.ok for p in parts]),
        reason=tuple(r for p in parts for r in p.reason),
        traces=traces,
        columns=traced[0].columns if traced else (),
        time=traced[0].time if traced else None,
    )
