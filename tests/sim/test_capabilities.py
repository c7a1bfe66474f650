"""Issue 16, item 2: capabilities are declared, and the metrics follow the declaration.

Every compensator of the catalogue runs from ``simulate`` and from the command line; a
metric that needs a capability the compensator does not declare is None (``null`` in
JSON), decided before the run, never an error after it.
"""

import json
import math

import pytest
from typer.testing import CliRunner

import frictionlab as fl
from frictionlab._block import capabilities
from frictionlab.cli import app
from frictionlab.observers.compensators import COMPENSATORS

_LUGRE = {"model": "lugre", "Fc": 0.285, "Fs": 0.335, "ws": 0.01, "Fv": 0.018,
          "sigma0": 3.5e4, "sigma1": 0.1}  # fmt: skip  # Table 2
# Every built-in compensator, with the paper's gains where it has them.
GAINS = {
    "none": {},
    "fixed": {"friction": {"model": "coulomb", "Fc": 0.299}},
    "adaptive": {"K": 72.0, "L": 1296.0},
    "friedland-park": {"k": 36.0, "mu": 1.0},
    "adaptive-smooth": {"K": 72.0, "L": 1296.0, "epsilon": 0.01},
    "dob": {"bandwidth": 200.0},
    "lugre-observer": {"friction": _LUGRE, "k": 1e-3},
    "multi-parameter": {"terms": ("coulomb",), "K": 72.0, "gamma": (1296.0,)},
}
BUILT_IN = [name for name in COMPENSATORS if COMPENSATORS.get(name).__module__.startswith(
    "frictionlab.")]  # fmt: skip


def _scenario(kind: str, t_end: float = 0.05):
    base = fl.get_scenario("paper-lugre-62.8-none" if kind == "lugre-observer"
                           else "paper-coulomb-62.8-none").model_dump()  # fmt: skip
    base["compensator"] = {"kind": kind, **GAINS[kind]}
    base["settings"] = {**base["settings"], "t_end": t_end, "dt": 1e-5 if kind != "dob"
                        else 1e-6}  # fmt: skip
    return fl.Scenario.from_dict(base)


def test_every_built_in_compensator_has_gains_here():
    assert set(BUILT_IN) <= set(GAINS)


@pytest.mark.parametrize("kind", sorted(GAINS))
def test_every_compensator_runs_and_its_metrics_follow_its_declaration(kind):
    result = fl.simulate(_scenario(kind))
    compensator = result.scenario.compensator
    m = result.metrics
    assert math.isfinite(m.itae)
    estimates = compensator.kernel.has("estimate")
    assert (m.final_a_c_hat is not None) == estimates
    if not capabilities(compensator).adapts_coulomb:
        assert m.a_c_hat_settling_time is None and m.a_c_hat_overshoot_percent is None
    else:
        assert m.a_c_hat_overshoot_percent is not None  # measured, whatever its value
    for state in compensator.block_states():
        assert f"compensator_{state.name}" in result.series
        assert result.units[f"compensator_{state.name}"] == state.unit


def test_the_chatter_free_observer_gets_its_settling_time_as_the_paper_observer_does():
    # Issue 16: adaptive-smooth had a_c_hat_settling_time = null on the Coulomb case
    # where adaptive got 0.340 s; both declare an adapting Coulomb estimate now.
    adaptive = fl.simulate(_scenario("adaptive", t_end=1.0)).metrics
    smooth = fl.simulate(_scenario("adaptive-smooth", t_end=1.0)).metrics
    assert adaptive.a_c_hat_settling_time is not None
    assert smooth.a_c_hat_settling_time is not None
    # Outside the layer |w_hat| <= epsilon the two laws are the same: similar settling.
    assert smooth.a_c_hat_settling_time == pytest.approx(adaptive.a_c_hat_settling_time, rel=0.5)


@pytest.mark.parametrize("kind", ["dob", "lugre-observer"])
def test_simulate_on_the_command_line_writes_null_for_what_does_not_apply(kind, tmp_path):
    # Issue 16: "error: --out: metric 'final_a_c_hat' is not finite (nan)", exit 2.
    friction = (
        "\n".join(f"{k} = {v!r}".replace("'", '"') for k, v in _LUGRE.items())
        if kind == "lugre-observer"
        else 'model = "coulomb"\nFc = 0.285'
    )
    compensator = (
        "bandwidth = 200.0" if kind == "dob" else "k = 1e-3\n[compensator.friction]\n" + friction
    )
    scenario = tmp_path / "s.toml"
    scenario.write_text(
        f'name = "{kind}"\n[plant]\nJ = 3.8623e-4\n[friction]\n{friction}\n'
        '[controller]\nkind = "itae"\nwn = 62.8\n'
        f'[compensator]\nkind = "{kind}"\n{compensator}\n'
        '[reference]\nkind = "square"\namplitude = 0.02\nfrequency = 0.1\n'
        "[settings]\nt_end = 0.02\ndt = 1e-6\n"
    )
    out = tmp_path / "o"
    result = CliRunner().invoke(app, ["simulate", str(scenario), "--out", str(out)])
    assert result.exit_code == 0, result.output
    metrics = json.loads((out / "metrics.json").read_text())
    assert metrics["final_a_c_hat"] is None
    assert metrics["a_c_hat_settling_time"] is None
    assert "n/a" in result.output


def test_the_lugre_observer_declares_the_friction_state_it_estimates():
    # Capabilities are read from the declaration, never from the type.
    observer = COMPENSATORS.get("lugre-observer")
    assert capabilities(observer).friction_state == "z"
    assert capabilities(COMPENSATORS.get("adaptive")).lyapunov
    assert not capabilities(COMPENSATORS.get("adaptive-smooth")).lyapunov


def test_the_catalogue_lists_roles_and_capabilities_from_the_declarations():
    # `frictionlab models --json`: what each block defines is read from its kernel and
    # its Capabilities, so the DOB shows no estimate and the paper observer adapts one.
    from frictionlab.sim.catalogue import block_catalogue

    blocks = {b["name"]: b for b in block_catalogue(("compensator",))}
    assert blocks["dob"]["roles"] == ["derivative", "output"]
    assert blocks["none"]["roles"] == ["output"]
    assert blocks["adaptive"]["capabilities"] == {
        "adapts_coulomb": True, "friction_state": None, "lyapunov": True,
    }  # fmt: skip
    assert blocks["lugre-observer"]["capabilities"]["friction_state"] == "z"
    text = CliRunner().invoke(app, ["models"], terminal_width=200).output
    assert "estimates: nothing (a_c_hat and w_hat are n/a)" in text  # none, dob
    assert "estimates: the friction state z" in text  # lugre-observer
