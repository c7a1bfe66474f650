"""Fuzz the command line with hypothesis: scenario files (as TOML trees and as text) and
argument lists, judged by the contract of ``docs/reliability.md``.

The contract, for every input: exit status 0, 1 or 2; no traceback; no RuntimeWarning;
no hang (a watchdog ends a case after ``HANG_BOUND`` s: a failure, not a timing
measurement); after a successful run, only finite numbers in the outputs (a trace column
that does not apply is NaN throughout, as ``sim/result.py`` documents) and ``--out`` the
complete new folder; after a failed one, ``--out`` the complete old folder; never a
staging or set-aside folder left beside it.

The work per case is bounded by the strategies (at most 400 RK4 steps: ``t_end`` from
2 ms to 4 ms at ``dt >= 1e-5``; the settings are never mutated). In the normal suite the
budget is small and fixed (``derandomize=True``); ``tools/fuzz.py --examples N --seed S``
runs the same tests longer, with another seed (through ``FRICTIONLAB_FUZZ_EXAMPLES`` and
``--hypothesis-seed``).
"""

from __future__ import annotations

import contextlib
import json
import math
import os
import signal
import warnings
from pathlib import Path

import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from typer.testing import CliRunner

from frictionlab.cli import app
from frictionlab.io.atomic import OUTPUT_MARKER

HANG_BOUND = 60.0
"""Seconds after which a case counts as hung (a tiny run takes well under one)."""

_LONG = int(os.environ.get("FRICTIONLAB_FUZZ_EXAMPLES", "0"))


def budget(examples: int):
    """The suite's fixed, small budget; or the long one of ``tools/fuzz.py``."""
    common = dict(
        deadline=None,
        database=None,
        suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large],
    )
    if _LONG:
        return settings(max_examples=_LONG, derandomize=False, **common)
    return settings(max_examples=examples, derandomize=True, **common)


# ------------------------------------------------------------------------- strategies
ODD_NUMBERS = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True),
    st.sampled_from([0.0, -0.0, 1e308, -1e308, 5e-324, 1e-320, 1e20, 1e-20, 1e6]),
    st.integers(min_value=-(10**30), max_value=10**30),
)
ODD_VALUES = st.one_of(
    ODD_NUMBERS,
    st.text(max_size=8),
    st.booleans(),
    st.lists(st.floats(allow_nan=False, width=32), max_size=4),
    st.just({"nested": 1.0}),
)

FRICTIONS = {
    "coulomb": {"model": "coulomb", "Fc": 0.285, "Fv": 0.01},
    "stribeck": {"model": "stribeck", "Fc": 0.285, "Fs": 0.335, "ws": 0.01, "Fv": 0.018},
    "lugre": {"model": "lugre", "Fc": 0.285, "Fs": 0.335, "ws": 0.01, "Fv": 0.018,
              "sigma0": 3.5e4, "sigma1": 0.1},
}  # fmt: skip
CONTROLLERS = [
    {"kind": "itae", "wn": 62.8},
    {"kind": "itae", "wn": 220.0, "prefilter": False},
    {"kind": "pid", "Kp": 20.0, "Ki": 300.0, "Kd": 0.5, "prefilter": False},
]
COMPENSATORS = [
    {"kind": "none"},
    {"kind": "adaptive", "K": 72.0, "L": 1296.0},
    {"kind": "friedland-park", "k": 10.0, "mu": 2.0},
    {"kind": "fixed", "friction": {"model": "coulomb", "Fc": 0.3}},
]
REFERENCES = [
    {"kind": "square", "amplitude": 0.02, "frequency": 100.0},
    {"kind": "sine", "amplitude": 0.02, "frequency": 250.0, "phase": 0.3},
    {"kind": "step", "amplitude": 0.01, "time": 0.001},
    {"kind": "sampled", "t": [0.0, 0.001, 0.003], "r": [0.0, 0.01, -0.01]},
]


@st.composite
def small_settings(draw) -> dict:
    """At most 400 steps (or invalid): the fuzz's work stays bounded."""
    t_end = draw(st.sampled_from([0.002, 0.004, 0.0, -0.002]))
    dt = draw(st.sampled_from([1e-5, 2e-5, 4e-5, 3e-3, -1e-5, 0.0]))
    out = {"t_end": t_end, "dt": dt}
    rate = draw(st.sampled_from([None, 1000.0, 1e5, 1e12, 0.5, -1.0]))
    if rate is not None:
        out["output_rate"] = rate
    return out


@st.composite
def scenario_trees(draw) -> dict:
    """A scenario as a TOML tree: a valid one, then up to three mutations outside
    ``[settings]`` (a value replaced by an odd one, a key removed or added, a table
    replaced by a scalar, a discriminator changed)."""
    tree = {
        "name": draw(st.sampled_from(["fz", "x" * 200, "é ü/\\:*?", ""])),
        "plant": {"J": draw(st.sampled_from([3.8623e-4, 2e-3]))},
        "friction": dict(FRICTIONS[draw(st.sampled_from(sorted(FRICTIONS)))]),
        "controller": dict(draw(st.sampled_from(CONTROLLERS))),
        "compensator": json.loads(json.dumps(draw(st.sampled_from(COMPENSATORS)))),
        "reference": json.loads(json.dumps(draw(st.sampled_from(REFERENCES)))),
        "settings": draw(small_settings()),
    }
    for _ in range(draw(st.integers(0, 3))):
        table = draw(st.sampled_from(["plant", "friction", "controller", "compensator",
                                      "reference", "name"]))  # fmt: skip
        action = draw(st.sampled_from(["value", "remove", "add", "scalar", "kind"]))
        if table == "name" or action == "scalar":
            tree[table] = draw(ODD_VALUES)
            continue
        if not isinstance(tree[table], dict) or not tree[table]:
            continue
        key = draw(st.sampled_from(sorted(tree[table])))
        if action == "value":
            tree[table][key] = draw(ODD_VALUES)
        elif action == "remove":
            del tree[table][key]
        elif action == "add":
            tree[table][draw(st.sampled_from(["extra", "J", "Fc", "kind", "model"]))] = 1.0
        else:
            tree[table][draw(st.sampled_from(["kind", "model"]))] = draw(
                st.sampled_from(["coulomb", "lugre", "pid", "itae", "sampled", "nope", ""])
            )
    return tree


def _toml_value(value) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        if math.isnan(value):
            return "nan"
        if math.isinf(value):
            return "inf" if value > 0 else "-inf"
        return repr(value)
    if isinstance(value, int):
        return str(value)
    if isinstance(value, str):
        return json.dumps(value)  # a TOML basic string (a lone surrogate makes it invalid)
    if isinstance(value, list):
        return "[" + ", ".join(_toml_value(v) for v in value) + "]"
    if isinstance(value, dict):
        return "{" + ", ".join(f"{k} = {_toml_value(v)}" for k, v in value.items()) + "}"
    raise TypeError(type(value))


def to_toml(tree: dict) -> str:
    """Serialise a tree of tables and values (``tomllib`` reads, it does not write)."""
    lines = [f"{k} = {_toml_value(v)}" for k, v in tree.items() if not isinstance(v, dict)]
    for key, table in tree.items():
        if isinstance(table, dict):
            lines.append(f"[{key}]")
            lines += [f"{k} = {_toml_value(v)}" for k, v in table.items()]
    return "\n".join(lines) + "\n"


@st.composite
def scenario_files(draw) -> bytes:
    """A scenario file's bytes: a tree's TOML, then one text-level mutation."""
    text = to_toml(draw(scenario_trees()))
    how = draw(st.sampled_from(["none", "truncate", "insert", "utf16", "ff-fe", "utf8-bom",
                                "deep", "duplicate", "bytes"]))  # fmt: skip
    if how == "truncate":
        return text[: draw(st.integers(0, len(text)))].encode()
    if how == "insert":
        at = draw(st.integers(0, len(text)))
        return (text[:at] + draw(st.text(max_size=20)) + text[at:]).encode("utf-8", "replace")
    if how == "utf16":
        return text.encode("utf-16")
    if how == "ff-fe":
        return b"\xff\xfe" + text.encode()
    if how == "utf8-bom":
        return b"\xef\xbb\xbf" + text.encode()
    if how == "deep":
        depth = draw(st.sampled_from([10, 400, 3000]))
        return (text + f"deep = {'[' * depth}{']' * depth}\n").encode()
    if how == "duplicate":
        return (text + "[plant]\nJ = 1.0\n").encode()
    if how == "bytes":
        return draw(st.binary(max_size=200))
    return text.encode()


FLAG_VALUES = st.one_of(
    st.sampled_from(
        [
            "0",
            "-1",
            "1",
            "2",
            "nan",
            "inf",
            "-inf",
            "1e308",
            "abc",
            "",
            "3e7",
            "72",
            "1296",
            "1e-3",
            "99999999999999999999",
            "0.17",
            "5",
        ]
    ),  # fmt: skip
    st.floats(allow_nan=True, allow_infinity=True).map(repr),
)


@st.composite
def cli_arguments(draw, out: str) -> list[str]:
    """Argument lists of the commands; any simulation they start is tiny."""
    command = draw(st.sampled_from(["design", "stability", "simulate", "clean", "reproduce"]))
    if command == "design":
        args = ["design"]
        for flag in draw(st.lists(st.sampled_from(["--zeta", "--wn", "--settling-time",
                                                   "--overshoot", "--K", "--L"]),
                                  max_size=4)):  # fmt: skip
            args += [flag, draw(FLAG_VALUES)]
        return args + draw(st.sampled_from([[], ["--json"]]))
    if command == "stability":
        args = ["stability", "--K", draw(FLAG_VALUES), "--L", draw(FLAG_VALUES)]
        for flag in draw(st.lists(st.sampled_from(["--seed", "--n-tau", "--tau-min",
                                                   "--tau-max", "--deadband"]),
                                  max_size=3)):  # fmt: skip
            value = draw(FLAG_VALUES)
            if flag == "--n-tau":  # the curve's cost grows with it; its range is its own test
                value = draw(st.sampled_from(["1", "2", "5", "-3", "x", "30000000"]))
            args += [flag, value]
        if draw(st.booleans()):
            args += ["--out", out]
        return args + draw(st.sampled_from([[], ["--json"]]))
    if command == "simulate":
        name = draw(st.sampled_from(["paper-coulomb-62.8-adaptive", "paper-lugre-62.8-none",
                                     "nope", "x" * 3000]))  # fmt: skip
        args = ["simulate", "--scenario", name]
        if draw(st.booleans()):
            args += ["--scenario", name]
        args += ["--t-end", draw(st.sampled_from(["0.002", "0.004", "0", "-1", "nan", "abc"]))]
        args += ["--dt", draw(st.sampled_from(["1e-5", "2e-5", "0", "nan", "3e-5", "-1e-5"]))]
        if draw(st.booleans()):
            args += ["--output-rate", draw(FLAG_VALUES)]
        return args + ["--out", out]
    if command == "clean":
        return ["clean", draw(st.sampled_from([out, out + "/x/y", ""]))]
    # reproduce: only flags refused before any work (a whole reproduction is no fuzz case)
    bad = draw(st.sampled_from([["--dt", "0"], ["--dt", "nan"], ["--dt", "-1e-6"],
                                ["--jobs", "0"], ["--dt", "abc"]]))  # fmt: skip
    return ["reproduce", *bad, "--out", out]


# --------------------------------------------------------------------------- contract
class Hang(Exception):
    """The watchdog ended a case that ran past HANG_BOUND."""


@contextlib.contextmanager
def watchdog(seconds: float):
    def expire(signum, frame):
        raise Hang(f"no answer within {seconds:g} s")

    previous = signal.signal(signal.SIGALRM, expire)
    signal.setitimer(signal.ITIMER_REAL, seconds)
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, previous)


PREVIOUS = "previous.txt"
NEW_FILES = {"simulate": {"metrics.json", "trace.csv", "figure.png"}}


def previous_output(out: Path) -> None:
    """A complete earlier output in ``out`` (what a failed run must leave alone)."""
    out.mkdir(parents=True, exist_ok=True)
    (out / OUTPUT_MARKER).write_text("earlier run\n")
    (out / PREVIOUS).write_text("old")


def check_contract(args: list[str], out: Path) -> None:
    runner = CliRunner()
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        with watchdog(HANG_BOUND):
            result = runner.invoke(app, args)
    described = f"frictionlab {' '.join(a[:60] for a in args)}\n{result.output[-2000:]}"
    assert not isinstance(result.exception, Hang), described
    assert result.exception is None or isinstance(result.exception, SystemExit), (
        f"{described}\n{result.exception!r:.2000}"
    )
    assert result.exit_code in (0, 1, 2), described
    assert "Traceback" not in result.output, described
    assert len(result.output) < 20_000, described  # messages are bounded
    leaked = [str(w.message) for w in caught if issubclass(w.category, RuntimeWarning)]
    assert not leaked, f"{described}\nRuntimeWarning: {leaked}"
    assert not list(out.parent.glob(f".{out.name}.new.*")), described
    assert not list(out.parent.glob(f".{out.name}.old.*")), described
    if not out.exists():
        return
    names = {p.name for p in out.iterdir()}
    if result.exit_code == 0 and args[0] in NEW_FILES and "--out" in args:
        assert names == NEW_FILES[args[0]] | {OUTPUT_MARKER}, described  # complete new
        check_finite(out)
    elif PREVIOUS in names:
        assert names == {OUTPUT_MARKER, PREVIOUS}, described  # complete old


def check_finite(out: Path) -> None:
    text = (out / "metrics.json").read_text()
    assert "NaN" not in text and "Infinity" not in text  # JSON null where n/a
    data = np.atleast_2d(np.genfromtxt(out / "trace.csv", delimiter=",", skip_header=1))
    finite = np.isfinite(data)
    # A column that does not apply is NaN throughout (w_hat without an observer).
    assert (finite.all(axis=0) | ~finite.any(axis=0)).all()
    assert finite[:, :5].all()  # t, r, r_f, theta, w always


# ------------------------------------------------------------------------------ tests
@budget(30)
@given(tree=scenario_trees(), extra=st.sampled_from([[], ["--dt", "2e-5"], ["--t-end", "0.002"]]))
def test_scenario_trees_keep_the_contract(tmp_path_factory, tree, extra):
    work = tmp_path_factory.mktemp("tree")
    path = work / "scenario.toml"
    path.write_text(to_toml(tree), encoding="utf-8", errors="surrogatepass")
    out = work / "out"
    previous_output(out)
    check_contract(["simulate", str(path), "--out", str(out), *extra], out)


@budget(30)
@given(data=scenario_files())
def test_scenario_file_bytes_keep_the_contract(tmp_path_factory, data):
    work = tmp_path_factory.mktemp("text")
    path = work / "scenario.toml"
    path.write_bytes(data)
    out = work / "out"
    previous_output(out)
    check_contract(["simulate", str(path), "--out", str(out)], out)


@budget(40)
@given(data=st.data())
def test_argument_lists_keep_the_contract(tmp_path_factory, data):
    work = tmp_path_factory.mktemp("args")
    out = work / "out"
    previous_output(out)
    args = data.draw(cli_arguments(str(out)))
    check_contract(args, out)
