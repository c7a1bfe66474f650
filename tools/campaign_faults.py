"""The fault cases of ``tools/campaign.py`` (run that, not this): kills, full and
read-only disks, concurrent writers, Ctrl-C."""

from __future__ import annotations

import contextlib
import os
import random
import signal
import subprocess
import sys
import time
from pathlib import Path

from campaign import Outcome

FRICTIONLAB = [str(Path(sys.executable).parent / "frictionlab")]


# ----------------------------------------------------------------------------- faults
def _sim_args(out: Path, name: str = "paper-coulomb-62.8-none") -> list[str]:
    return ["simulate", "--scenario", name, "--t-end", "0.05", "--dt", "1e-5", "--out", str(out)]


def _cli(args: list[str], timeout: float, **kw) -> subprocess.CompletedProcess:
    return subprocess.run(
        [*FRICTIONLAB, *args], capture_output=True, text=True, timeout=timeout, **kw
    )


def _folder_state(out: Path) -> str:
    """ "missing", "complete" (marker + metrics + trace + figure) or "partial"."""
    if not out.exists():
        return "missing"
    names = {p.name for p in out.iterdir()}
    need = {".frictionlab-output", "metrics.json", "trace.csv", "figure.png"}
    return "complete" if need <= names else f"partial {sorted(names)}"


def _leftovers(out: Path) -> list[str]:
    return sorted(
        p.name for p in out.parent.glob(f".{out.name}.*") if p.name != f".{out.name}.lock"
    )


def _mount(kind: str, where: Path, size: str) -> bool:
    where.mkdir(parents=True, exist_ok=True)
    if os.geteuid() != 0:
        return False
    opts = f"size={size}" + (",ro" if kind == "ro" else "")
    return (
        subprocess.run(
            ["mount", "-t", "tmpfs", "-o", opts, "tmpfs", str(where)], capture_output=True
        ).returncode
        == 0
    )


FAULT_KINDS = ("kill", "term", "kill", "full", "readonly", "race", "sigint")


def campaign_faults(
    rng: random.Random, n: int, work: Path, bound: float, kinds: tuple[str, ...] = FAULT_KINDS
) -> Outcome:
    outcome = Outcome()

    def record(label: str, proc: subprocess.CompletedProcess | None, problem: str | None = None):
        outcome.cases += 1
        if proc is not None and ("Traceback" in proc.stderr or "Exception ignored" in proc.stderr):
            outcome.tracebacks.append(f"{label}: {proc.stderr.strip().splitlines()[-1][:200]}")
        if problem:
            outcome.wrong.append(f"{label}: {problem}")

    for k in range(n):
        kind = kinds[k % len(kinds)]
        out = work / f"fault{k}" / "out"
        out.parent.mkdir(parents=True, exist_ok=True)
        label = f"fault {kind} #{k}"
        try:
            if kind in ("kill", "term"):
                first = _cli(_sim_args(out), bound)
                proc = subprocess.Popen(
                    [*FRICTIONLAB, *_sim_args(out, "paper-coulomb-62.8-fixed")],
                    stdout=subprocess.DEVNULL,
                    stderr=subprocess.PIPE,
                )
                time.sleep(rng.uniform(0.5, 4.0))
                proc.send_signal(signal.SIGKILL if kind == "kill" else signal.SIGTERM)
                proc.wait()
                state = _folder_state(out)
                after = _cli(_sim_args(out), bound)
                left = _leftovers(out)
                problem = None
                if first.returncode != 0:
                    problem = f"first run failed: {first.stderr[-200:]}"
                elif state != "complete":
                    problem = f"after the kill the folder is {state}"
                elif after.returncode != 0 or _folder_state(out) != "complete":
                    problem = f"next run: exit {after.returncode}, folder {_folder_state(out)}"
                elif left:
                    problem = f"next run left {left}"
                record(label, after, problem)
            elif kind == "full":
                if not _mount("rw", out.parent, "200k"):
                    continue
                try:
                    first = _cli(
                        ["stability", "--K", "72", "--L", "1296", "--out", str(out)], bound
                    )
                    sim = _cli(_sim_args(out), bound)
                    problem = None
                    if first.returncode not in (0, 2) or sim.returncode not in (0, 2):
                        problem = f"exit {first.returncode}/{sim.returncode}"
                    elif _leftovers(out):
                        problem = f"left {_leftovers(out)}"
                    record(label, first, problem)
                    record(label + " simulate", sim, None)
                finally:
                    subprocess.run(["umount", str(out.parent)], check=False)
            elif kind == "readonly":
                if not _mount("ro", out.parent, "1m"):
                    continue
                try:
                    proc = _cli(_sim_args(out), bound)
                    problem = None if proc.returncode == 2 else f"exit {proc.returncode}"
                    record(label, proc, problem)
                finally:
                    subprocess.run(["umount", str(out.parent)], check=False)
            elif kind == "race":
                _cli(_sim_args(out), bound)
                procs = [
                    subprocess.Popen(
                        [*FRICTIONLAB, *_sim_args(out, name)],
                        stdout=subprocess.PIPE,
                        stderr=subprocess.PIPE,
                        text=True,
                    )
                    for name in ("paper-coulomb-62.8-fixed", "paper-coulomb-62.8-adaptive")
                ]
                results = [(p.wait(timeout=bound), *p.communicate()) for p in procs]
                problem = None
                for code, _, err in results:
                    if (
                        code != 0
                        and "nothing was changed" in err
                        and _folder_state(out) != "complete"
                    ):
                        problem = (
                            "the loser says nothing was changed, but the folder is not complete"
                        )
                    if code not in (0, 1, 2):
                        problem = f"exit {code}"
                if _folder_state(out) != "complete":
                    problem = f"folder {_folder_state(out)}"
                if _leftovers(out):
                    problem = f"left {_leftovers(out)}"
                record(label, None, problem)
                for _code, _, err in results:
                    if "Traceback" in err:
                        outcome.tracebacks.append(f"{label}: {err.strip().splitlines()[-1]}")
            else:
                proc = subprocess.Popen(
                    [
                        *FRICTIONLAB,
                        "reproduce",
                        "--quick",
                        "--jobs",
                        "2",
                        "--out",
                        str(out),
                    ],
                    stdout=subprocess.PIPE,
                    stderr=subprocess.PIPE,
                    text=True,
                    start_new_session=True,  # its own group, to find workers left behind
                    env={**os.environ, "PYTHONFAULTHANDLER": "1"},  # SIGABRT dumps stacks
                )
                time.sleep(rng.uniform(1.5, 8.0))
                proc.send_signal(signal.SIGINT)  # the parent only
                start = time.perf_counter()
                hung = False
                try:
                    proc.wait(timeout=15)
                except subprocess.TimeoutExpired:
                    hung = True
                    proc.send_signal(signal.SIGABRT)  # faulthandler: every thread's stack
                    time.sleep(1.0)
                time.sleep(0.5)
                with contextlib.suppress(ProcessLookupError):
                    if not hung:  # a hung parent is one hang, counted below
                        os.killpg(proc.pid, 0)  # raises when nothing of the group is left
                        outcome.hangs.append(f"{label}: workers still running after the parent")
                with contextlib.suppress(ProcessLookupError):
                    os.killpg(proc.pid, signal.SIGKILL)
                _, err = proc.communicate()
                seconds = time.perf_counter() - start
                if hung:
                    main_stack = err.split("Current thread", 1)[-1].split("Extension modules")[0]
                    stacks = " | ".join(main_stack.strip().splitlines()[:25])
                    outcome.hangs.append(f"{label}: no exit 15 s after SIGINT; {stacks}")
                problem = None
                if "Exception ignored" in err or "Bad file descriptor" in err:
                    problem = "Exception ignored / Bad file descriptor on stderr"
                outcome.cases += 1
                interrupted_import = "KeyboardInterrupt" in err and "in main" not in err
                if hung:
                    pass
                elif "Traceback" in err and interrupted_import:
                    # Ctrl-C while Python imports the package: the interpreter's report.
                    outcome.notes.append(f"{label}: interrupted during the imports")
                elif "Traceback" in err:
                    outcome.tracebacks.append(
                        f"{label}: {err.strip().splitlines()[-1][:200]} ({seconds:.1f} s)"
                    )
                if problem:
                    outcome.wrong.append(f"{label}: {problem}")
        except subprocess.TimeoutExpired as exc:
            outcome.cases += 1
            outcome.hangs.append(f"{label}: {exc}")
    return outcome
