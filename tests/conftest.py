"""Shared fixtures: the paper's plant and scenarios (Table 2, section 4)."""

import os
import subprocess
from pathlib import Path

import matplotlib
import numpy as np
import pytest

matplotlib.use("Agg")

import frictionlab as fl  # noqa: E402


@pytest.fixture(scope="session")
def paper_coulomb_adaptive_5s():
    """The paper's Coulomb plant with the adaptive observer, first 5 s at dt = 1 us."""
    return fl.simulate(fl.get_scenario("paper-coulomb-62.8-adaptive"), t_end=5.0)


# --- measured data (issue 7) -----------------------------------------------------------

EMPS_PATH = (
    Path(__file__).resolve().parents[1].parent / "shared" / "data" / "emps" / "DATA_EMPS.mat"
)


@pytest.fixture(scope="session")
def emps_path():
    """The EMPS estimation record beside the repository (``../shared/data/emps``).

    Absent: skipped with the reason on a developer's machine, a failure under CI
    (``CI=true``), where the data are always present.
    """
    if not EMPS_PATH.is_file():
        if os.environ.get("CI", "").lower() == "true":
            pytest.fail(f"CI=true but the EMPS record is missing: {EMPS_PATH}")
        pytest.skip(f"EMPS record not found at {EMPS_PATH} (CI unset)")
    return EMPS_PATH


SYNTHETIC_AXIS = {"J": 0.05, "Fc": 0.5, "Fv": 0.2, "offset": 0.05}
"""Known parameters of the synthetic measured axis: kg·m², N·m, N·m·s/rad, N·m."""
SYNTHETIC_COUNT = 2 * np.pi / 2**16  # a 16-bit encoder, rad per count
SYNTHETIC_NOISE = 0.01  # N·m, standard deviation of the noise on the recorded input


@pytest.fixture(scope="session")
def synthetic_axis_log():
    """A 20 s log of a simulated PID-controlled Coulomb + viscous axis (fl.simulate), at
    1 kHz, moving both ways at many speeds (reference: two sines, 0.4 and 1.1 Hz). The
    recorded position is quantised to a 16-bit encoder; the recorded input is the
    controller's output plus a constant measurement offset and seeded white noise.

    Returns a dict with ``t``, ``position``, ``input`` (arrays), the true ``w`` and the
    true parameters ``truth`` (:data:`SYNTHETIC_AXIS`).
    """
    p = SYNTHETIC_AXIS
    t_ref = np.linspace(0.0, 20.0, 4001)
    r = 1.5 * np.sin(2 * np.pi * 0.4 * t_ref) + 0.8 * np.sin(2 * np.pi * 1.1 * t_ref)
    scenario = fl.Scenario(
        plant=fl.Plant(J=p["J"]),
        friction=fl.Coulomb(Fc=p["Fc"], Fv=p["Fv"]),
        controller=fl.PID.itae(J=p["J"], wn=60.0),
        reference=fl.Sampled(t=tuple(t_ref), r=tuple(r)),
        settings=fl.SimulationSettings(t_end=20.0, dt=1e-5, output_rate=1000.0),
    )
    s = fl.simulate(scenario).series
    rng = np.random.default_rng(20261216)
    position = np.round(s["theta"] / SYNTHETIC_COUNT) * SYNTHETIC_COUNT
    u = s["u"] + p["offset"] + SYNTHETIC_NOISE * rng.standard_normal(s["u"].size)
    return {
        "t": np.array(s["t"]),
        "position": position,
        "input": u,
        "w": np.array(s["w"]),
        "truth": dict(p),
    }


# --- fault injection (issue 12) ---------------------------------------------------------


@pytest.fixture
def tmpfs():
    """``mount(where, options)``: a tmpfs at ``where`` (``size=64k``, ``size=64k,ro``, ...),
    unmounted after the test; the test is skipped, saying why, where none can be mounted
    (not root, or no mount permission). Returns ``where``."""
    mounted: list[Path] = []

    def mount(where: Path, options: str) -> Path:
        where.mkdir(parents=True, exist_ok=True)
        if os.geteuid() != 0:
            pytest.skip("mounting a tmpfs needs root")
        proc = subprocess.run(["mount", "-t", "tmpfs", "-o", options, "tmpfs", str(where)],
                              capture_output=True, text=True)  # fmt: skip
        if proc.returncode != 0:
            pytest.skip(f"cannot mount a tmpfs here: {proc.stderr.strip()}")
        mounted.append(where)
        return where

    yield mount
    for where in reversed(mounted):
        subprocess.run(["umount", str(where)], check=False, capture_output=True)
