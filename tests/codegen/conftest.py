"""Shared pieces of the code-generation tests: the C compiler, the observers, a sequence.

The generated C is built with the issue's flags, ``-std=c99 -Wall -Wextra -Werror
-pedantic``, and, stricter still, ``-Wshadow -Wconversion`` (and ``-Wdouble-promotion``
in single precision, so no operation silently runs in double). Without a C compiler the
tests that need one are skipped with that reason, except under ``CI=true`` (CI installs
gcc: ``.ci/run``), where they fail.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import types
from pathlib import Path

import numpy as np
import pytest

from frictionlab.codegen import generate_observer_c, observer_from_gains

FLAGS = ["-std=c99", "-O2", "-Wall", "-Wextra", "-Werror", "-pedantic", "-Wshadow", "-Wconversion"]
FLOAT_FLAGS = ["-Wdouble-promotion", "-Wfloat-conversion"]

# The paper's observer gains K = 72, L = 1296 ((62)-(63): zeta = 1, omega_n = 36 rad/s) and
# plant inertia J = 3.8623e-4 kg m^2 (Table 2), at the 1 kHz of the example. The
# multi-parameter gains put the Coulomb level at the paper's L, the viscous one at
# L / (0.5 rad/s)^2 (the sequence's speed scale, docs/multi-parameter-observer.md), the
# offset lower; Friedland-Park's k = 50 with mu = 2 exercises pow and a speed limit
# (k mu |w| Ts <= 2: |w| <= 20 rad/s), and k = 100, mu = 1 the paper's linear g(w).
# The "-fast" cases sit near the discretisation's limits (K Ts = 1.8 or 1.5 of 2, L Ts^2 =
# 3.5 of 4, (gamma_coulomb + gamma_offset) Ts^2 = 3 of 4, k Ts = 1.9 of 2), where the
# propagation of rounding errors is the least damped.
J_PAPER, TS = 3.8623e-4, 1e-3
OBSERVER_GAINS = {
    "adaptive": ("adaptive", {"K": 72.0, "L": 1296.0}),
    "multi-parameter": (
        "multi-parameter",
        {"K": 72.0, "gamma": {"coulomb": 1296.0, "viscous": 1296.0 / 0.5**2, "offset": 100.0}},
    ),
    "friedland-park-mu2": ("friedland-park", {"k": 50.0, "mu": 2.0}),
    "friedland-park-mu1": ("friedland-park", {"k": 100.0, "mu": 1.0}),
    "adaptive-fast": ("adaptive", {"K": 1800.0, "L": 3.5e6}),
    "multi-parameter-fast": (
        "multi-parameter",
        {"K": 1500.0, "gamma": {"coulomb": 2e6, "viscous": 1.5e6, "offset": 1e6}},
    ),
    "friedland-park-fast": ("friedland-park", {"k": 1900.0, "mu": 1.0}),
}


def make_observer(case: str):
    kind, gains = OBSERVER_GAINS[case]
    return observer_from_gains(kind, J=J_PAPER, Ts=TS, **gains)


@pytest.fixture(scope="session")
def cc() -> str:
    """The C compiler: gcc (or cc); skipped without one, failed under CI=true."""
    found = shutil.which("gcc") or shutil.which("cc")
    if found is None:
        if os.environ.get("CI", "").lower() == "true":
            pytest.fail("CI=true but no C compiler (gcc) is installed; .ci/run installs it")
        pytest.skip("no C compiler (gcc or cc) on PATH: the generated C cannot be built")
    return found


def write_and_build(cc: str, generated, folder: Path, *, shared: bool = False) -> Path:
    """Write ``generated`` into ``folder`` and build the harness (or a shared library)."""
    generated.write_into(folder)
    flags = FLAGS + (FLOAT_FLAGS if generated.precision == "float" else [])
    if shared:
        target = folder / "libfrictionlab_observer.so"
        sources = [folder / "frictionlab_observer.c"]
        flags = [*flags, "-shared", "-fPIC"]
    else:
        target = folder / "harness"
        sources = [folder / "harness.c", folder / "frictionlab_observer.c"]
    run = subprocess.run(
        [cc, *flags, "-o", str(target), *map(str, sources), "-lm"],
        capture_output=True, text=True, check=False,
    )  # fmt: skip
    assert run.returncode == 0, f"gcc failed:\n{run.stderr}"
    assert run.stderr == "", f"gcc warned:\n{run.stderr}"
    return target


@pytest.fixture(scope="session")
def built(cc, tmp_path_factory):
    """``built(case, precision)`` -> (generated, harness path), built once per session."""
    cache = {}

    def build(case: str, precision: str):
        if (case, precision) not in cache:
            generated = generate_observer_c(make_observer(case), precision)
            folder = tmp_path_factory.mktemp(f"{case}-{precision}")
            cache[case, precision] = generated, write_and_build(cc, generated, folder)
        return cache[case, precision]

    return build


def reversing_sequence(n: int = 2000, seed: int = 19) -> tuple[np.ndarray, np.ndarray]:
    """A seeded synthetic record at Ts: a 2 Hz velocity sine of 0.5 rad/s with noise (so
    eight reversals in 2 s, and no sample that float holds exactly), and the input of a
    Coulomb plant, ``u = J w' + Fc sgn(w)`` (Fc = 0.0218 N m, Table 2), with noise."""
    rng = np.random.default_rng(seed)
    t = TS * np.arange(n)
    w = 0.5 * np.sin(2 * np.pi * 2.0 * t) + 0.01 * rng.standard_normal(n)
    u = J_PAPER * np.gradient(w, TS) + 0.0218 * np.sign(w) + 1e-3 * rng.standard_normal(n)
    return w, u


def run_harness(harness: Path, w: np.ndarray, u: np.ndarray) -> np.ndarray:
    """The harness's output over ``w, u``: shape (n, 1 + state fields)."""
    text = "".join(f"{a!r},{b!r}\n" for a, b in zip(w.tolist(), u.tolist(), strict=True))
    run = subprocess.run([str(harness)], input=text, capture_output=True, text=True, check=False)
    assert run.returncode == 0, run.stderr
    return np.array([[float(v) for v in line.split(",")] for line in run.stdout.splitlines()])


def python_reference(case: str, w: np.ndarray, u: np.ndarray) -> np.ndarray:
    """The Python streaming observer's estimate and kernel state after each sample."""
    obs = make_observer(case)
    rows = []
    for a, b in zip(w.tolist(), u.tolist(), strict=True):
        F = obs.step(a, b)
        rows.append([F, *obs._state])  # the kernel's state array: the C struct's fields
    return np.array(rows)


@pytest.fixture(scope="session")
def tools():
    """The helpers above, for the test modules (conftest is not importable under
    ``--import-mode=importlib``)."""
    return types.SimpleNamespace(
        OBSERVER_GAINS=OBSERVER_GAINS,
        make_observer=make_observer,
        write_and_build=write_and_build,
        reversing_sequence=reversing_sequence,
        run_harness=run_harness,
        python_reference=python_reference,
    )
