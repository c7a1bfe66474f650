"""Fault injection for the output swap (io.atomic.atomic_directory).

A writer process ends itself (``os._exit``) at a chosen step of the swap through the
module's step hook, not by timing luck; then the folder must be the complete old or the
complete new one, and the next run into it (or ``clean_output``) must restore or remove
what the kill left. Full disk and read-only targets use a small tmpfs (as root);
elsewhere those tests are skipped with the reason.
"""

from __future__ import annotations

import os
import subprocess
import sys
import textwrap
import threading
import time
from pathlib import Path

import pytest

from frictionlab.io import atomic
from frictionlab.io.atomic import (
    OUTPUT_MARKER,
    SWAP_STEPS,
    OutputLockedError,
    atomic_directory,
    clean_output,
    output_lock,
)

# The writer: fills the staging folder with files that name their run, and, with a step
# given, ends the process there (exit status 9) as a kill would. It loads io/atomic.py
# alone (standard library only), so that a process starts in milliseconds, not in the
# second the whole package takes.
WRITER = textwrap.dedent(
    """
    import importlib.util, os, sys
    spec = importlib.util.spec_from_file_location("atomic", sys.argv[4])
    atomic = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(atomic)
    out, run, step = sys.argv[1], sys.argv[2], sys.argv[3]
    if step != "-":
        def hook(name):
            if name == step:
                os._exit(9)
        atomic._step_hook = hook
    with atomic.atomic_directory(out) as staging:
        for name in ("a.txt", "b.txt", "c.txt"):
            (staging / name).write_text(run * 1000)
    """
)
FILES = {"a.txt", "b.txt", "c.txt"}


def write(out: Path, run: str, step: str = "-") -> int:
    proc = subprocess.run(
        [sys.executable, "-c", WRITER, str(out), run, step, atomic.__file__],
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert "Traceback" not in proc.stderr, proc.stderr
    return proc.returncode


def state(out: Path) -> str | None:
    """The run whose complete output ``out`` holds; None if missing; "mixed" otherwise."""
    if not out.exists():
        return None
    names = {p.name for p in out.iterdir()}
    if names != FILES | {OUTPUT_MARKER}:
        return f"mixed {sorted(names)}"
    runs = {(out / name).read_text() for name in FILES}
    return runs.pop()[0] if len(runs) == 1 else "mixed"


def leftovers(out: Path) -> list[str]:
    return sorted(p.name for p in out.parent.iterdir() if p.name.startswith(f".{out.name}."))


@pytest.mark.parametrize("recovery", ["next run", "clean"])
@pytest.mark.parametrize("step", SWAP_STEPS)
def test_a_kill_at_each_step_leaves_old_or_new_and_is_recovered(tmp_path, step, recovery):
    out = tmp_path / "out"
    assert write(out, "O") == 0
    assert write(out, "N", step) == 9  # ended at the step
    # Before the second rename the old run is in place (or, between the two renames,
    # set aside as .out.old.*); after it the new one.
    after_rename = SWAP_STEPS.index(step) >= SWAP_STEPS.index("new-moved")
    if step == "old-moved":
        assert state(out) is None and any(".old." in n for n in leftovers(out))
    else:
        assert state(out) == ("N" if after_rename else "O")
    if recovery == "next run":
        assert write(out, "R") == 0
        assert state(out) == "R"
    else:
        actions = clean_output(out)
        assert state(out) == ("N" if after_rename else "O")
        if step == "old-moved":
            assert any(line.startswith("restored") for line in actions)
    assert leftovers(out) == []


def test_a_crash_between_the_renames_is_restored_by_the_next_pre_check(tmp_path):
    out = tmp_path / "out"
    assert write(out, "O") == 0
    assert write(out, "N", "old-moved") == 9
    # The next run's swap restores the old results before it checks the folder, so it
    # also works when the restored folder is what it replaces.
    with atomic_directory(out) as staging:
        assert state(out) == "O"
        for name in FILES:
            (staging / name).write_text("R")
    assert state(out) == "R" and leftovers(out) == []


def test_clean_leaves_foreign_files_beside_the_folder_alone(tmp_path):
    out = tmp_path / "out"
    foreign = tmp_path / ".out.new.mine"
    foreign.mkdir()
    (foreign / "notes.txt").write_text("not frictionlab's")  # no marker: not ours
    assert write(out, "O") == 0
    assert clean_output(out) == []
    assert (foreign / "notes.txt").exists()


def test_a_second_writer_waits_for_the_first(tmp_path):
    out = tmp_path / "out"
    order = []

    def first():
        with atomic_directory(out) as staging:
            order.append("first in")
            time.sleep(0.5)
            for name in FILES:
                (staging / name).write_text("F")
            order.append("first done")  # still holding the lock

    thread = threading.Thread(target=first)
    thread.start()
    while not order:
        time.sleep(0.01)
    with atomic_directory(out) as staging:  # waits for the lock
        order.append("second in")
        assert state(out) == "F"
        for name in FILES:
            (staging / name).write_text("S")
    thread.join()
    assert order == ["first in", "first done", "second in"]
    assert state(out) == "S" and leftovers(out) == []


def test_a_writer_refuses_clearly_when_the_lock_stays_held(tmp_path):
    out = tmp_path / "out"
    with output_lock(out):
        with pytest.raises(OutputLockedError, match=rf"process {os.getpid()}.*waited 0.2 s"):
            with atomic_directory(out, wait=0.2):
                pytest.fail("entered while another holder had the lock")  # pragma: no cover
    assert not out.exists() and leftovers(out) == []


def test_concurrent_processes_leave_one_complete_output(tmp_path):
    out = tmp_path / "out"
    assert write(out, "O") == 0
    procs = [
        subprocess.Popen(
            [sys.executable, "-c", WRITER, str(out), run, "-", atomic.__file__],
            stderr=subprocess.PIPE,
        )
        for run in "XYZ"
    ]
    codes = [p.wait(timeout=60) for p in procs]
    assert codes == [0, 0, 0]  # each waited its turn; none was told "nothing changed"
    assert state(out) in {"X", "Y", "Z"} and leftovers(out) == []


def test_the_lock_is_released_when_its_holder_is_killed(tmp_path):
    out = tmp_path / "out"
    assert write(out, "O") == 0
    assert write(out, "N", "written") == 9  # killed holding the lock
    with atomic_directory(out, wait=0.5) as staging:  # not blocked by the dead holder
        for name in FILES:
            (staging / name).write_text("R")
    assert state(out) == "R" and leftovers(out) == []


@pytest.fixture
def small_disk(tmp_path, tmpfs):
    return tmpfs(tmp_path / "disk", "size=64k")


@pytest.fixture
def read_only_disk(tmp_path, tmpfs):
    return tmpfs(tmp_path / "ro", "size=64k,ro")


def test_a_full_disk_keeps_the_old_output_and_leaves_nothing(small_disk):
    out = small_disk / "out"
    with atomic_directory(out) as staging:
        (staging / "a.txt").write_text("old")
    with pytest.raises(OSError, match="No space left"):
        with atomic_directory(out) as staging:
            (staging / "big.bin").write_bytes(b"\0" * 200_000)  # the tmpfs holds 64 KiB
    assert (out / "a.txt").read_text() == "old"
    assert leftovers(out) == []


def test_a_read_only_target_is_refused_before_any_work(read_only_disk):
    out = read_only_disk / "out"
    entered = False
    with pytest.raises(PermissionError, match="cannot write"):
        with atomic_directory(out):
            entered = True  # pragma: no cover
    assert not entered and not out.exists()


def test_step_names_are_the_ones_the_swap_passes(tmp_path, monkeypatch):
    seen = []
    monkeypatch.setattr(atomic, "_step_hook", seen.append)
    out = tmp_path / "out"
    with atomic_directory(out):
        pass
    with atomic_directory(out):  # a second run also sets the old folder aside
        pass
    assert seen == [s for s in SWAP_STEPS if s not in ("old-moved",)] + list(SWAP_STEPS)
