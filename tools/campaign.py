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
import contextlib
import io
import json
import os
import random
import shutil
import signal
import subprocess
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

    from frictionlab.sim.scenario import load_scenario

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


# ------------------------------------------------------------------------------ flags
FLAG_VALUES = [
    "0",
    "-1",
    "1",
    "2",
    "1e-3",
    "nan",
    "inf",
    "-inf",
    "1e308",
    "abc",
    "",
    "3e7",
    "-0",
    "72",
    "1296",
    "99999999999999999999",
    "0.5",
]


def campaign_flags(rng: random.Random, n: int, work: Path, bound: float) -> Outcome:
    outcome = Outcome()
    for k in range(n):
        out = work / f"flags{k}"
        command = rng.choice(["design", "stability", "simulate", "compare", "clean", "velocity"])
        if command == "design":
            pairs = rng.sample(
                [("--zeta", "--wn"), ("--settling-time", "--overshoot"), ("--K", "--L")],
                rng.randint(0, 2),
            )
            args = ["design"]
            for pair in pairs:
                for flag in pair:
                    args += [flag, rng.choice(FLAG_VALUES)]
            if rng.random() < 0.5:
                args.append("--json")
        elif command == "stability":
            args = [
                "stability",
                "--K",
                rng.choice(["72", "1", "1e4", "0", "nan"]),
                "--L",
                rng.choice(["1296", "1", "1e6", "-1"]),
            ]
            for flag in rng.sample(
                ["--seed", "--n-tau", "--tau-min", "--tau-max", "--deadband"], rng.randint(0, 3)
            ):
                values = {
                    "--seed": ["-1", "0", "7", "4294967296", "-99"],
                    "--n-tau": ["30000000", "1", "0", "-2", "3", "40"],
                }.get(flag, FLAG_VALUES)
                args += [flag, rng.choice(values)]
            if rng.random() < 0.3:
                args += ["--out", str(out)]
            if rng.random() < 0.5:
                args.append("--json")
        elif command == "simulate":
            args = [
                "simulate",
                "--scenario",
                rng.choice(
                    ["paper-coulomb-62.8-none", "paper-lugre-62.8-adaptive", "nope", "x" * 5000]
                ),
            ]
            if rng.random() < 0.3:
                args += ["--scenario", "paper-coulomb-62.8-adaptive"]
            args += ["--t-end", rng.choice(["0.002", "0.01", "0", "-1", "nan", "1e9"])]
            args += ["--dt", rng.choice(["1e-5", "1e-4", "0", "nan", "3e-5", "1e-3"])]
            if rng.random() < 0.5:
                args += ["--output-rate", rng.choice(FLAG_VALUES)]
            args += ["--out", str(out)]
        elif command == "compare":
            args = [
                "compare",
                rng.choice(["coulomb-62.8", "lugre-62.8", "nope"]),
                "--modes",
                rng.choice(["none,adaptive", "none,,x", "fixed", ""]),
                "--t-end",
                rng.choice(["0.002", "0", "nan"]),
                "--dt",
                rng.choice(["1e-5", "0", "inf"]),
                "--jobs",
                rng.choice(["1", "0", "-3", "1000000"]),
                "--out",
                str(out),
            ]
        elif command == "clean":
            args = ["clean", rng.choice([str(out), str(work / "nothing"), "/", ""])]
        else:
            log = work / f"log{k}.csv"
            log.write_bytes(
                rng.choice(
                    [
                        b"",
                        b"t,w\n",
                        b"t,w\n0,1\n1,nan\n2,-1\n",
                        b"t,w\n0,1\n0,-1\n0,1\n",
                        b"t,w\n2,1\n1,-1\n0,1\n",
                        os.urandom(300),
                        "t,w\n".encode("utf-16"),
                        b"x,y\n1,2\n",
                        b"t,w\n" + b"".join(b"%d,%d\n" % (i, (-1) ** i) for i in range(5000)),
                        b"t,w\n0,1e308\n1,-1e308\n2,inf\n",
                    ]
                )
            )
            args = ["stability", "--K", "72", "--L", "1296", "--velocity-log", str(log)]
            args += rng.choice([[], ["--json"], ["--deadband", rng.choice(["0.5", "-1", "nan"])]])
            if rng.random() < 0.3:
                args += ["--out", rng.choice([str(out), str(log), "/proc/x"])]
        judge(outcome, command, args, bound, out)
        shutil.rmtree(out, ignore_errors=True)
    return outcome


# -------------------------------------------------------------------------------- api
def api_cases(rng: random.Random) -> list[tuple[str, object, str]]:
    """(label, thunk, expectation) with expectation "refuse" (an input the constructors
    refuse must be refused here too) or "any" (any clean outcome)."""
    import numpy as np

    import frictionlab as fl
    from frictionlab.sim.paper import paper_scenario

    base = paper_scenario("lugre-62.8", "adaptive").with_settings(t_end=0.002, dt=1e-5)
    coul = paper_scenario("coulomb-62.8", "adaptive").with_settings(t_end=0.002, dt=1e-5)
    cases: list[tuple[str, object, str]] = []

    def bypass(scn, field, obj_update):
        obj = getattr(scn, field)
        if obj_update is None:
            return scn.model_copy(update={field: None})
        return scn.model_copy(update={field: obj.model_copy(update=obj_update)})

    def constructors_refuse(scn, field, obj_update) -> bool:
        """Whether building the same values through the constructors fails."""
        data = scn.model_dump()
        data[field] = None if obj_update is None else {**data[field], **obj_update}
        try:
            fl.Scenario.from_dict(data)
        except ValueError:
            return True
        return False

    odd = [0.0, -1e-3, -2e-3, 1e308, 1e-320, float("nan"), float("inf"), -0.0]
    for _ in range(rng.randint(30, 40)):
        scn = rng.choice([base, coul])
        field, key = rng.choice(
            [
                ("plant", "J"),
                ("friction", "Fc"),
                ("friction", "Fv"),
                ("compensator", "K"),
                ("compensator", "L"),
                ("settings", "dt"),
                ("settings", "t_end"),
            ]
        )
        if field == "friction" and key not in type(scn.friction).model_fields:
            continue
        value = rng.choice(odd)
        label = f"bypass {field}.{key}={value!r}"
        expect = "refuse" if constructors_refuse(scn, field, {key: value}) else "any"
        cases.append(
            (
                label,
                lambda s=scn, f=field, k=key, v=value: fl.simulate(bypass(s, f, {k: v})),
                expect,
            )
        )
    for ws in (0.0, -1.0):
        cases.append(
            (
                f"bypass lugre ws={ws}",
                lambda w=ws: fl.simulate(bypass(base, "friction", {"ws": w})),
                "refuse",
            )
        )
    for field in ("plant", "friction", "controller", "settings", "reference"):
        cases.append(
            (f"bypass {field}=None", lambda f=field: fl.simulate(bypass(base, f, None)), "refuse")
        )
    empty = fl.Sampled(t=(0.0, 1.0), r=(0.0, 0.0)).model_copy(update={"t": (), "r": ()})
    cases.append(
        (
            "sampled empty",
            lambda: fl.simulate(base.model_copy(update={"reference": empty})),
            "refuse",
        )
    )
    for gain in ("Kd", "Ki"):
        pid = fl.PID(Kp=20.0, Ki=300.0, Kd=0.5).model_copy(update={gain: 0.0})
        cases.append(
            (
                f"prefiltered PID {gain}=0",
                lambda c=pid: fl.simulate(base.model_copy(update={"controller": c})),
                "refuse",
            )
        )
    for freq in (1e6, 1.7e308, 5e4, rng.choice([3e4, 2e5, 7e6])):
        for kind in (fl.SquareWave, fl.Sine):
            ref = kind(amplitude=0.02, frequency=freq)
            cases.append(
                (
                    f"{kind.__name__} {freq:g} Hz at dt 1e-5",
                    lambda r=ref: fl.simulate(base.model_copy(update={"reference": r})),
                    "refuse",
                )
            )
    for value in (np.float32(1e-3), np.int64(3), np.array(2.0), "3e-4", True, [1e-3], None):
        cases.append((f"Plant(J={value!r})", lambda v=value: fl.Plant(J=v), "any"))
    for tree in (
        {},
        {"plant": []},
        {"plant": {"J": {"J": 1}}},
        [],
        "x",
        {"name": 5},
        {"settings": {"dt": 1e-5, "t_end": 1e-4, "output_rate": 1e30}},
    ):
        cases.append(
            (f"from_dict({str(tree)[:30]})", lambda t=tree: fl.Scenario.from_dict(t), "any")
        )
    for args in ((0.0, 0.0), (-1.0, 5.0), (float("nan"), 1.0), (1e308, 1e308), (1e-300, 1e-300)):
        cases.append((f"analyse_stability{args}", lambda a=args: fl.analyse_stability(*a), "any"))
        cases.append((f"design_from_gains{args}", lambda a=args: fl.design_from_gains(*a), "any"))
    nan = float("nan")
    for tau in ([nan], [], [-1.0], [0.0], [1e-300, 1e300], [[0.1, 0.2]]):
        cases.append(
            (
                f"periodic_decay_rate(72, 1296, {tau})",
                lambda t=tau: fl.analysis.periodic_decay_rate(72.0, 1296.0, np.asarray(t)),
                "refuse" if tau and (not np.all(np.isfinite(tau)) or np.min(tau) <= 0) else "any",
            )
        )
    for t, w in (
        ([0.0, 1.0, 0.5], [1.0, -1.0, 1.0]),
        ([0.0, nan, 2.0], [1.0, -1.0, 1.0]),
        ([], []),
        ([0.0, 1.0], [1.0]),
        ([0.0, 1.0, 2.0], [nan, nan, nan]),
    ):
        cases.append(
            (
                f"dwell_time_statistics({t}, {w})",
                lambda a=t, b=w: fl.analysis.dwell_time_statistics(np.asarray(a), np.asarray(b)),
                "refuse"
                if (
                    len(t) != len(w)
                    or not np.all(np.isfinite(t + w))
                    or (len(t) > 1 and np.any(np.diff(t) <= 0))
                )
                else "any",
            )
        )
    fine = fl.paper_scenario("coulomb-62.8", "adaptive").with_settings(t_end=1e-6 * 1000, dt=1e-9)
    for freq in (1e7, 1e8 * rng.uniform(0.5, 1.0)):  # resolved by dt = 1 ns: kernel = Python?
        ref = fl.SquareWave(amplitude=0.02, frequency=freq)
        cases.append(
            (
                f"SquareWave {freq:.4g} Hz at dt 1e-9: trace r = r(t)",
                lambda r=ref: _trace_matches_reference(
                    fl.simulate(fine.model_copy(update={"reference": r}), output_rate=1e9), r
                ),
                "any",
            )
        )
    cases.append(("run_batch jobs=0", lambda: fl.run_batch([base], jobs=0), "any"))
    cases.append(("simulate(dict)", lambda: fl.simulate(base.model_dump()), "any"))
    cases.append(("simulate dt override odd", lambda: fl.simulate(base, dt=3e-5), "any"))
    return cases


class WrongAnswer(Exception):
    """A check inside an API case found a wrong number."""


def _trace_matches_reference(result, ref) -> None:
    import numpy as np

    t = np.asarray(result.series["t"])
    dt = result.scenario.settings.dt
    shift = np.full_like(t, dt / 2)
    shift[-1] = -dt / 2
    expected = ref(t + shift)
    bad = expected != np.asarray(result.series["r"])
    if bad.any():
        i = int(np.argmax(bad))
        raise WrongAnswer(f"r({t[i]:.9g}) = {result.series['r'][i]} but r(t) = {expected[i]}")


def campaign_api(rng: random.Random, n: int, bound: float) -> Outcome:
    from frictionlab._params import ParameterError

    allowed: tuple[type[BaseException], ...] = (ParameterError, ValueError, TypeError)
    with contextlib.suppress(ImportError):
        from frictionlab.sim import BatchError, SimulationError

        allowed += (SimulationError, BatchError)
    outcome = Outcome()
    cases = api_cases(rng)
    rng.shuffle(cases)
    for label, thunk, expect in cases[:n]:
        outcome.cases += 1
        start = time.perf_counter()
        stderr = io.StringIO()
        with warnings.catch_warnings(record=True) as caught, contextlib.redirect_stderr(stderr):
            warnings.simplefilter("always")
            try:
                value = thunk()
                error = None
            except WrongAnswer as exc:
                outcome.wrong.append(f"{label} -> {exc}")
                continue
            except allowed as exc:
                error = exc
                value = None
            except BaseException as exc:  # noqa: BLE001 — that is what the campaign counts
                outcome.tracebacks.append(f"{label} -> {type(exc).__name__}: {str(exc)[:150]}")
                continue
        if time.perf_counter() - start > bound:
            outcome.hangs.append(f"{label} -> {time.perf_counter() - start:.0f} s")
        if any(issubclass(w.category, RuntimeWarning) for w in caught):
            outcome.tracebacks.append(f"{label} -> RuntimeWarning leaked")
        if error is not None and len(str(error)) > 2000:
            outcome.tracebacks.append(f"{label} -> {len(str(error))}-character error message")
        if expect == "refuse" and error is None:
            outcome.wrong.append(f"{label} -> accepted: {_summary(value)}")
    return outcome


def _summary(value: object) -> str:
    metrics = getattr(value, "metrics", None)
    if metrics is None:
        return repr(value)[:100]
    return f"itae={metrics.itae:.3g} max|e|={metrics.max_abs_error:.3g}"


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


def campaign_faults(rng: random.Random, n: int, work: Path, bound: float) -> Outcome:
    outcome = Outcome()

    def record(label: str, proc: subprocess.CompletedProcess | None, problem: str | None = None):
        outcome.cases += 1
        if proc is not None and ("Traceback" in proc.stderr or "Exception ignored" in proc.stderr):
            outcome.tracebacks.append(f"{label}: {proc.stderr.strip().splitlines()[-1][:200]}")
        if problem:
            outcome.wrong.append(f"{label}: {problem}")

    for k in range(n):
        kind = ["kill", "term", "kill", "full", "readonly", "race", "sigint"][k % 7]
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
                )
                time.sleep(rng.uniform(1.5, 8.0))
                proc.send_signal(signal.SIGINT)  # the parent only
                start = time.perf_counter()
                try:
                    proc.wait(timeout=15)
                except subprocess.TimeoutExpired:
                    outcome.hangs.append(f"{label}: no exit 15 s after SIGINT")
                time.sleep(0.5)
                with contextlib.suppress(ProcessLookupError):
                    os.killpg(proc.pid, 0)  # raises when nothing of the group is left
                    outcome.hangs.append(f"{label}: workers still running after the parent")
                with contextlib.suppress(ProcessLookupError):
                    os.killpg(proc.pid, signal.SIGKILL)
                _, err = proc.communicate()
                seconds = time.perf_counter() - start
                problem = None
                if "Exception ignored" in err or "Bad file descriptor" in err:
                    problem = "Exception ignored / Bad file descriptor on stderr"
                outcome.cases += 1
                if "Traceback" in err and "importlib._bootstrap" in err:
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


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seed", type=int, default=2026)
    parser.add_argument("--files", type=int, default=150)
    parser.add_argument("--flags", type=int, default=80)
    parser.add_argument("--api", type=int, default=100)
    parser.add_argument("--faults", type=int, default=14)
    parser.add_argument("--bound", type=float, default=30.0, help="seconds before a hang")
    parser.add_argument("--verbose", action="store_true", help="list every finding")
    opts = parser.parse_args()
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
            outcomes["faults"] = campaign_faults(rng, opts.faults, work, opts.bound)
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
