"""Issue 8, item 1: a new friction model is one new file and no edit to the engine.

The model is defined here, in the test module, with the block contract of
``docs/blocks.md``; registering it is all it takes for a scenario (Python or TOML) to
accept it and for ``simulate`` to compile and run it. Its loop is checked against an
independent integration of the same closed loop (scipy's solve_ivp).

Issue 16: its parameters are named (a NamedTuple the function reads as ``p.c``), and so
are those of a toy compensator that declares no capability and no estimate: it runs, its
state is in the trace with its unit, and the metrics that need an estimate are None.
"""

import math
from typing import ClassVar, Literal, NamedTuple

import numpy as np
import pytest
from pydantic import Field
from scipy.integrate import solve_ivp

import frictionlab as fl
from frictionlab._block import BlockKernel, State, block_function
from frictionlab.friction.models import FRICTION_MODELS, FrictionModel
from frictionlab.observers.compensators import COMPENSATORS, Compensator


class ToyParams(NamedTuple):
    c: float  # N·m·s/rad
    inv_tau: float  # 1/s


@block_function
def toy_lagged_viscous_force(p, a, s, w, u):
    """A viscous force through a first-order lag: ``F' = (c w - F) / tau``, state ``F``."""
    (F_lag,) = s
    return F_lag, ((p.c * w - F_lag) * p.inv_tau,)


class ToyLaggedViscous(FrictionModel):
    """Test-only model: viscous friction ``c w`` seen through a lag of time constant ``tau``."""

    model: Literal["toy-lagged-viscous"] = "toy-lagged-viscous"
    c: float = Field(gt=0, description="viscous coefficient, N·m·s/rad (> 0)")
    tau: float = Field(gt=0, description="lag time constant, s (> 0)")

    kernel: ClassVar[BlockKernel] = BlockKernel(__name__, {"force": "toy_lagged_viscous_force"})

    @property
    def coulomb_level(self) -> float:
        return 0.0

    def block_states(self):
        return (State("F_lag", "N m", "lagged viscous torque"),)

    def block_params(self, plant):
        return ToyParams(c=self.c, inv_tau=1.0 / self.tau)


class ToyDampingParams(NamedTuple):
    b: float  # N·m·s/rad
    wc: float  # rad/s


@block_function
def toy_damping_output(p, a, s, w):
    """``F_hat = b w_f``: a damping torque on the filtered velocity."""
    (w_f,) = s
    return p.b * w_f


@block_function
def toy_damping_derivative(p, a, s, w, u, e):
    """``w_f' = wc (w - w_f)``."""
    (w_f,) = s
    return (p.wc * (w - w_f),)


class ToyDamping(Compensator):
    """Test-only compensator: declares no capability, and no estimate or velocity role."""

    kind: Literal["toy-damping"] = "toy-damping"
    b: float = Field(description="damping, N·m·s/rad")
    wc: float = Field(gt=0, description="filter corner, rad/s (> 0)")

    kernel: ClassVar[BlockKernel] = BlockKernel(
        __name__, {"output": "toy_damping_output", "derivative": "toy_damping_derivative"}
    )

    def block_states(self):
        return (State("w_f", "rad/s", "filtered velocity"),)

    def block_initial(self, plant):
        return (0.0,)

    def block_params(self, plant):
        return ToyDampingParams(b=self.b, wc=self.wc)


@pytest.fixture(autouse=True, scope="module")
def _registered():
    """The toy blocks are in the registries for this module's tests only: registered at
    import, they were part of "the whole catalogue" that other modules' tests check."""
    FRICTION_MODELS.add("toy-lagged-viscous", ToyLaggedViscous)
    COMPENSATORS.add("toy-damping", ToyDamping)
    yield
    FRICTION_MODELS.remove("toy-lagged-viscous")
    COMPENSATORS.remove("toy-damping")


J = 3.8623e-4  # Table 2's inertia, kg·m²
PID = fl.PID(Kp=0.5, Ki=5.0, Kd=0.01, prefilter=False)
TOY = {"model": "toy-lagged-viscous", "c": 0.02, "tau": 0.005}


def _scenario():
    return fl.Scenario.from_dict(
        {
            "name": "toy",
            "plant": {"J": J},
            "friction": TOY,
            "controller": PID.model_dump(),
            "reference": {"kind": "step", "amplitude": 0.01},
            "settings": {"t_end": 0.5, "dt": 1e-5, "output_rate": 1000.0},
        }
    )


def test_a_model_defined_in_a_test_is_simulated_and_matches_an_independent_integration():
    result = fl.simulate(_scenario())
    assert "F_lag" in result.series and result.units["F_lag"] == "N m"

    # The same closed loop written out by hand: theta, w, F, integral of e.
    c, tau = TOY["c"], TOY["tau"]

    def rhs(t, y):
        theta, w, F, xi = y
        e = 0.01 - theta
        u = PID.Kp * e + PID.Ki * xi + PID.Kd * (0.0 - w)
        return [w, (u - F) / J, (c * w - F) / tau, e]

    ref = solve_ivp(rhs, (0, 0.5), [0, 0, 0, 0], t_eval=result.t, rtol=1e-11, atol=1e-14)
    # RK4 at 1e-5 s on a smooth linear loop: errors ~1e-12 rad against the 0.01 rad step.
    assert np.max(np.abs(result["theta"] - ref.y[0])) < 1e-9
    assert np.max(np.abs(result["F_lag"] - ref.y[2])) < 1e-9


def test_the_toy_model_is_validated_by_its_own_fields():
    with pytest.raises(fl.ParameterError, match=r"friction\.toy-lagged-viscous\.tau"):
        fl.Scenario.from_dict(
            {**_scenario().model_dump(), "friction": {**TOY, "tau": -1.0}}
        )


def test_a_toy_parameter_that_is_not_finite_is_named():
    scenario = _scenario().model_copy(update={"friction": ToyLaggedViscous(c=0.02, tau=1e-310)})
    with pytest.raises(fl.ParameterError, match=r"the loop parameter 1/friction\.tau is inf"):
        fl.simulate(scenario)


def test_a_compensator_that_declares_no_capability_runs_with_none_metrics():
    # The Coulomb plant of the paper with the toy damping: no estimate, no velocity.
    scenario = fl.Scenario.from_dict(
        {
            **fl.get_scenario("paper-coulomb-62.8-none").model_dump(),
            "compensator": {"kind": "toy-damping", "b": -0.05, "wc": 500.0},
            "settings": {"t_end": 0.05, "dt": 1e-5},
        }
    )
    result = fl.simulate(scenario)
    m = result.metrics
    assert m.final_a_c_hat is None
    assert m.a_c_hat_settling_time is None and m.a_c_hat_overshoot_percent is None
    assert math.isfinite(m.itae) and m.itae > 0
    assert np.isnan(result["a_c_hat"]).all() and np.isnan(result["w_hat"]).all()
    # Its state is in the trace, by name, with its declared unit; F_hat = b w_f.
    assert result.units["compensator_w_f"] == "rad/s"
    np.testing.assert_allclose(result["friction_hat"], -0.05 * result["compensator_w_f"])
    json_metrics = result.metrics.as_dict()
    assert json_metrics["final_a_c_hat"] is None  # null in JSON
