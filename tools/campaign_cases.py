"""The argument lists and odd API calls of ``tools/campaign.py`` (run that, not this)."""

from __future__ import annotations

import contextlib
import io
import os
import random
import shutil
import time
import warnings
from pathlib import Path

from campaign import Outcome, judge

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
                "--compensators",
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
    refuse must be refused here too), "family" (it must raise a FrictionLabError) or
    "any" (any clean outcome)."""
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
    cases += _log_and_observer_cases(base)
    cases.append(("run_batch jobs=0", lambda: fl.run_batch([base], jobs=0), "any"))
    cases.append(("simulate(dict)", lambda: fl.simulate(base.model_dump()), "any"))
    cases.append(("simulate dt override odd", lambda: fl.simulate(base, dt=3e-5), "any"))
    return cases


def _log_and_observer_cases(base) -> list[tuple[str, object, str]]:
    """The API cases of issue 20's campaign: each must raise a FrictionLabError
    (expectation "family"), where a TypeError, AttributeError, OSError or OverflowError
    came out."""
    import tempfile

    import h5py
    import numpy as np

    import frictionlab as fl
    from frictionlab.io.logs import read_log

    def in_folder(make, call):
        with tempfile.TemporaryDirectory() as folder:
            return call(make(Path(folder)))

    def truncated_mat(folder: Path) -> Path:
        path = folder / "cut.mat"
        with h5py.File(path, "w") as fh:
            for name in ("t", "q", "u", "pos"):
                fh[name] = np.arange(3000.0)[None, :]
        path.write_bytes(path.read_bytes()[:5000])
        return path

    def csv(text: str):
        def make(folder: Path) -> Path:
            (folder / "log.csv").write_text(text, encoding="utf-8")
            return folder / "log.csv"

        return make

    rows = "".join(f"{k * 1e-3},{k * 1e-4},1,note\n" for k in range(20))
    columns = "time=t,position=q,input=u"
    return [
        ("with_values(list)", lambda: base.with_values(["plant.J", 2e-3]), "family"),
        ("with_values(str)", lambda: base.with_values("plant.J=2e-3"), "family"),
        (
            "StreamingMultiParameterObserver.step(1e308, 1e308)",
            lambda: fl.StreamingMultiParameterObserver(
                J=0.05, K=72.0, gamma=(25.0, 3000.0, 25.0), Ts=1e-3
            ).step(1e308, 1e308),
            "family",
        ),
        (
            "StreamingFriedlandPark.step(-1e308, 1.0)",
            lambda: fl.StreamingFriedlandPark(J=0.05, k=9.0, mu=3.0, Ts=1e-3).step(-1e308, 1.0),
            "family",
        ),
        (
            "read_log(integer column name)",
            lambda: in_folder(csv("t,q,u,x\n" + rows), lambda p: read_log(p, {"time": 1})),
            "family",
        ),
        (
            "read_log(NUL byte in a column not mapped)",
            lambda: in_folder(csv("t,q,u,x\n" + rows.replace("note", "no\0te", 1)),
                              lambda p: read_log(p, columns)),  # fmt: skip
            "family",
        ),
        (
            "read_log(one column for three roles)",
            lambda: in_folder(csv("t,q,u,x\n" + rows),
                              lambda p: read_log(p, "time=t,position=t,input=t")),  # fmt: skip
            "family",
        ),
        (
            "read_log(truncated .mat v7.3)",
            lambda: in_folder(truncated_mat, lambda p: read_log(p, columns)),
            "family",
        ),
        (
            "io.read_sampled(truncated .mat v7.3)",
            lambda: in_folder(truncated_mat, lambda p: fl.io.read_sampled(p, column="pos")),
            "family",
        ),
    ]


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
    from frictionlab.errors import FrictionLabError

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
        if expect == "family" and not isinstance(error, FrictionLabError):
            got = "accepted" if error is None else f"{type(error).__name__}: {str(error)[:100]}"
            outcome.wrong.append(f"{label} -> {got}, not a FrictionLabError")
    return outcome


def _summary(value: object) -> str:
    metrics = getattr(value, "metrics", None)
    if metrics is None:
        return repr(value)[:100]
    return f"itae={metrics.itae:.3g} max|e|={metrics.max_abs_error:.3g}"
