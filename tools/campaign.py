"""A fuzz and fault campaign against the CLI and the API, as a hostile user would run it.

Four classes of cases, each drawn from a seeded generator:

* ``files``  — mutated scenario files (text and TOML-tree mutations), run by ``simulate``;
* ``flags``  — argument lists of ``design``, ``stability``, ``simulate``, ``compare``, ``clean``;
* ``api``    — odd calls of the Python API (validation bypassed with ``model_copy``, extreme
  references, wrong types);
* ``faults`` — kills at random times, read-only and full output folders (a tmpfs, as
  root), two concurrent writers, Ctrl-C to ``reproduce``.

Each case is judged by the contract of ``docs/reliability.md``: exit status 0, 1 or 2; no
traceback on stderr; nothing ``RuntimeWarning`` on stderr; done within the bound; a
successful run writes only finite numbers (``null`` where documented) and the output
folder is the complete old or the complete new one; an input the constructors refuse is
refused at the kernel's door too. It prints the counts per class::

    python tools/campaign.py --seed 7 --files 200 --flags 100 --api 100 --faults 20

The CLI cases run in this process (``typer.testing.CliRunner``), the fault cases in
subprocesses. Exit status 0 when nothing was found, 1 otherwise.
"""

from __future__ import annotations

import argparse
import json
import os
import random
import shutil
import signal
import sys
import tempfile
import time
import traceback
import warnings
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
FRICTIONLAB = [str(Path(sys.executable).parent / "frictionlab")]

BASE_FILES = {
    "lugre": """name = "fz-lugre"
[plant]
J = 3.8623e-4
[friction]
model = "lugre"
Fc = 0.285
Fs = 0.335
ws = 0.01
Fv = 0.018
sigma0 = 3.5e4
sigma1 = 0.1
[controller]
kind = "itae"
wn = 62.8
[compensator]
kind = "adaptive"
K = 72.0
L = 1296.0
[reference]
kind = "square"
amplitude = 0.02
frequency = 100.0
[settings]
t_end = 0.004
dt = 1e-5
""",
    "stribeck": """name = "fz-stribeck"
[plant]
J = 2.0e-3
[friction]
model = "stribeck"
Fc = 0.5
Fs = 0.6
ws = 0.02
Fv = 0.01
[controller]
kind = "pid"
Kp = 20.0
Ki = 300.0
Kd = 0.5
prefilter = false
[compensator]
kind = "fixed"
[compensator.friction]
model = "coulomb"
Fc = 0.45
[reference]
kind = "sine"
amplitude = 0.1
frequency = 50.0
[settings]
t_end = 0.01
dt = 1e-4
""",
    "coulomb": """name = "fz-coulomb"
[plant]
J = 3.8623e-4
[friction]
model = "coulomb"
Fc = 0.285
[controller]
kind = "itae"
wn = 62.8
[compensator]
kind = "friedland-park"
k = 10.0
mu = 2.0
[reference]
kind = "sampled"
t = [0.0, 0.005, 0.01]
r = [0.0, 0.01, 0.0]
[settings]
t_end = 0.01
dt = 1e-4
""",
}

ODD_NUMBERS = [
    "0",
    "-0.0",
    "-1",
    "1e308",
    "-1e308",
    "1e-320",
    "5e-324",
    "nan",
    "inf",
    "-inf",
    "1e20",
    "1e-20",
    '"1"',
    "true",
    "[1, 2]",
    "{ a = 1 }",
    "9" * 400,
    "1_000",
    "0x10",
    "1e6",
    "1.7e308",
]
ODD_STRINGS = ["", "x" * 10, "x" * 2000, "x" * 100_000, "é/\\:*?", "\u202e", "a\nb", "../../x"]


class Outcome:
    def __init__(self) -> None:
        self.cases = 0
        self.tracebacks: list[str] = []
        self.hangs: list[str] = []
        self.wrong: list[str] = []
        self.notes: list[str] = []

    def line(self, name: str) -> str:
        return (
            f"{name:7s} cases {self.cases:4d}  tracebacks {len(self.tracebacks):3d}  "
            f"hangs {len(self.hangs):3d}  silent wrong answers {len(self.wrong):3d}"
        )


# ----------------------------------------------------------------------------- files
def mutate_text(rng: random.Random, text: str) -> bytes:
    """Text-level mutations: encodings, byte noise, truncation, nesting, long values."""
    choice = rng.randrange(12)
    if choice == 0:
        return text.encode("utf-16")
    if choice == 1:
        return b"\xff\xfe" + text.encode("utf-8")
    if choice == 2:
        data = bytearray(text.encode())
        for _ in range(rng.randint(1, 5)):
            data[rng.randrange(len(data))] = rng.randrange(256)
        return bytes(data)
    if choice == 3:
        return text.encode()[: rng.randrange(len(text))]
    if choice == 4:
        depth = rng.choice([50, 500, 3000, 20000])
        return (text + f"\nx = {'[' * depth}{']' * depth}\n").encode()
    if choice == 5:
        depth = rng.choice([50, 500, 3000])
        return (text + "\ny = " + "{ a = " * depth + "1" + " }" * depth + "\n").encode()
    if choice == 6:
        return os.urandom(rng.randrange(1, 400))
    if choice == 7:
        return text.replace('name = "', 'name = "' + rng.choice(ODD_STRINGS)).encode()
    if choice == 8:  # duplicate a table
        return (text + "\n[plant]\nJ = 1.0\n").encode()
    if choice == 9:
        return ("\ufeff" + text).encode("utf-8")
    if choice == 10:
        return text.encode("latin-1", "replace") + b'\ndescription = "\xe9\xe8"\n'
    return (text + "\n" + "#" * rng.randrange(1, 10_000) + "\n").encode()


def mutate_tree(rng: random.Random, text: str) -> str:
    """Replace one value (not of [settings]) by an odd one, or drop/rename a line."""
    lines = text.splitlines()
    section = ""
    candidates = []
    for i, line in enumerate(lines):
        if line.startswith("["):
            section = line
        elif "=" in line and section != "[settings]":
            candidates.append(i)
    i = rng.choice(candidates)
    key = lines[i].split("=")[0].strip()
    choice = rng.randrange(5)
    if choice == 0:
        lines[i] = f"{key} = {rng.choice(ODD_NUMBERS)}"
    elif choice == 1:
        del lines[i]
    elif choice == 2:
        lines[i] = f"{key}_typo = 1.0"
    elif choice == 3:
        lines[i] = f"{key} = {rng.choice(['1e6', '1e9', '1.7e308', '0.5e5', '1e-9'])}"
    else:
        lines.insert(i, rng.choice(['kind = "nonsense"', 'model = "lugre"', "extra = 1"]))
    return "\n".join(lines) + "\n"


def settings_variant(rng: random.Random, text: str) -> str:
    """Small settings only (the fuzz bounds the work); some invalid on purpose."""
    head, _, _ = text.partition("[settings]")
    t_end, dt = rng.choice(
        [
            (0.004, 1e-5),
            (0.01, 1e-4),
            (0.01, 3e-4),
            (0.0, 1e-5),
            (1e-3, 1e-2),
            (-1, 1e-5),
            (0.002, 7e-6),
            (0.01, "nan"),
            (0.005, 5e-6),
        ]
    )
    rate = rng.choice(["", "output_rate = 10.0", "output_rate = 1e9", "output_rate = 0.001"])
    return f"{head}[settings]\nt_end = {t_end}\ndt = {dt}\n{rate}\n"


# ------------------------------------------------------------------------------ judge
def check_outputs(out: Path) -> str | None:
    """None if every number in a successful run's files is finite (JSON null allowed)."""
    metrics = out / "metrics.json"
    if metrics.exists():
        text = metrics.read_text()
        if any(word in text for word in ("NaN", "Infinity")):
            return "non-finite value in metrics.json"
    trace = out / "trace.csv"
    if trace.exists():
        import numpy as np

        data = np.atleast_2d(np.genfromtxt(trace, delimiter=",", skip_header=1))
        # A column that does not apply is NaN throughout (documented in sim/result.py:
        # w_hat, a_c_hat without an estimating compensator); a partly NaN column is wrong.
        finite = np.isfinite(data)
        partly = finite.any(axis=0) & ~finite.all(axis=0)
        if data.size and (partly.any() or not finite[:, :5].all()):
            return "non-finite value in trace.csv"
    return None


def run_cli(args: list[str], bound: float) -> tuple[int, str, float, BaseException | None]:
    """Run the CLI in this process; returns (exit code, stderr, seconds, exception)."""
    from typer.testing import CliRunner

    from frictionlab.cli import app

    runner = CliRunner()
    start = time.perf_counter()
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        result = runner.invoke(app, args, catch_exceptions=True)
    seconds = time.perf_counter() - start
    exc = result.exception if not isinstance(result.exception, SystemExit) else None
    stderr = result.stderr if hasattr(result, "stderr") else result.output
    # What the installed command would print on stderr for each warning.
    stderr += "".join(f"{w.category.__name__}: {w.message}\n" for w in caught)
    if exc is not None:
        stderr += "".join(traceback.format_exception(exc))
    return result.exit_code, stderr, seconds, exc


def judge(outcome: Outcome, label: str, args: list[str], bound: float, out: Path | None) -> None:
    outcome.cases += 1
    code, stderr, seconds, exc = run_cli(args, bound)
    short = f"{label}: {' '.join(a[:40] for a in args)[:160]}"
    if exc is not None or "Traceback" in stderr or code not in (0, 1, 2):
        last = stderr.strip().splitlines()[-1][:200] if stderr.strip() else ""
        outcome.tracebacks.append(f"{short} -> exit {code}: {last}")
    elif "RuntimeWarning" in stderr or len(stderr) > 20_000:
        noise = [line for line in stderr.splitlines() if "RuntimeWarning" in line][:1]
        outcome.tracebacks.append(f"{short} -> noise on stderr ({len(stderr)} chars): {noise}")
    if seconds > bound:
        outcome.hangs.append(f"{short} -> {seconds:.0f} s")
    repeated = [a for a in args if a.startswith("--") and args.count(a) > 1]
    if code == 0 and repeated:
        outcome.wrong.append(f"{short} -> {repeated[0]} given twice, silently accepted")
    if code == 0 and out is not None and out.exists():
        problem = check_outputs(out)
        if problem:
            outcome.wrong.append(f"{short} -> {problem}")


def campaign_files(rng: random.Random, n: int, work: Path, bound: float) -> Outcome:
    outcome = Outcome()
    for k in range(n):
        base = BASE_FILES[rng.choice(sorted(BASE_FILES))]
        text = settings_variant(rng, base)
        data = (
            mutate_text(rng, text) if rng.random() < 0.5 else mutate_tree(rng, text).encode("utf-8")
        )
        path = work / f"case{k}.toml"
        path.write_bytes(data)
        out = work / f"out{k}"
        args = ["simulate", str(path), "--out", str(out)]
        if rng.random() < 0.3:
            args += rng.choice([["--dt", "1e-5"], ["--t-end", "0.002"], ["--dt", "2e-5"]])
        judge(outcome, "file", args, bound, out)
        if (out / "trace.csv").exists():
            problem = check_reference(path, args, out)
            if problem:
                outcome.wrong.append(f"file case{k}: {problem}")
        shutil.rmtree(out, ignore_errors=True)
    return outcome


def check_reference(path: Path, args: list[str], out: Path) -> str | None:
    """The trace's ``r`` must be the scenario's Python reference ``r(t)``.

    Jumps are held over a step and sampled at its midpoint (``sim/reference.py``): the
    sample at ``t_k`` is the reference of the step that starts there, ``r(t_k + dt/2)``,
    and the last one that of the step ending there.
    """
    import numpy as np

    from frictionlab.io.scenarios import load_scenario

    overrides = {}
    for flag, key in (("--dt", "dt"), ("--t-end", "t_end")):
        if flag in args:
            overrides[key] = float(args[args.index(flag) + 1])
    try:
        scenario = load_scenario(path, settings=overrides)
    except Exception:  # noqa: BLE001 — an older version without the keyword
        return None
    data = np.atleast_2d(np.genfromtxt(out / "trace.csv", delimiter=",", skip_header=1))
    t, r = data[:, 0], data[:, 1]
    ref = scenario.reference
    dt = scenario.settings.dt
    if ref.kind in ("square", "step"):
        shift = np.full_like(t, dt / 2)
        shift[-1] = -dt / 2
        expected = ref(t + shift)
        close = expected == r
    else:
        expected = ref(t)
        close = np.isclose(expected, r, rtol=1e-9, atol=1e-12 * (1 + abs(expected).max()))
    if not close.all():
        i = int(np.argmin(close))
        return f"trace r({t[i]:.6g}) = {r[i]:.6g} but the reference says {expected[i]:.6g}"
    return None


def main() -> int:
    from campaign_cases import campaign_api, campaign_flags
    from campaign_faults import campaign_faults

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seed", type=int, default=2026)
    parser.add_argument("--files", type=int, default=150)
    parser.add_argument("--flags", type=int, default=80)
    parser.add_argument("--api", type=int, default=100)
    parser.add_argument("--faults", type=int, default=14)
    parser.add_argument(
        "--fault-kinds", default=None, help="comma-separated: kill,term,full,readonly,race,sigint"
    )
    parser.add_argument("--bound", type=float, default=30.0, help="seconds before a hang")
    parser.add_argument("--verbose", action="store_true", help="list every finding")
    opts = parser.parse_args()
    # A command started in the background (``cmd &``) ignores SIGINT, and its children
    # inherit that: the Ctrl-C cases would then test nothing. Handle it as usual again.
    signal.signal(signal.SIGINT, signal.default_int_handler)
    rng = random.Random(opts.seed)
    outcomes = {}
    with tempfile.TemporaryDirectory(prefix="frictionlab-campaign-") as tmp:
        work = Path(tmp)
        cwd = os.getcwd()
        os.chdir(work)
        try:
            outcomes["files"] = campaign_files(rng, opts.files, work, opts.bound)
            outcomes["flags"] = campaign_flags(rng, opts.flags, work, opts.bound)
            outcomes["api"] = campaign_api(rng, opts.api, opts.bound)
            kinds = (
                {} if opts.fault_kinds is None else {"kinds": tuple(opts.fault_kinds.split(","))}
            )
            outcomes["faults"] = campaign_faults(rng, opts.faults, work, opts.bound, **kinds)
        finally:
            os.chdir(cwd)
    found = 0
    print(f"campaign seed {opts.seed}")
    for name, outcome in outcomes.items():
        print(outcome.line(name))
        for kind in ("tracebacks", "hangs", "wrong"):
            items = getattr(outcome, kind)
            found += len(items)
            for item in items if opts.verbose else items[:5]:
                print(f"    {kind}: {item}")
        for note in outcome.notes:
            print(f"    not counted: {note}")
    total = {
        k: sum(len(getattr(o, k)) for o in outcomes.values())
        for k in ("tracebacks", "hangs", "wrong")
    }
    print(json.dumps({"cases": sum(o.cases for o in outcomes.values()), **total}))
    return 1 if found else 0


if __name__ == "__main__":
    sys.exit(main())
