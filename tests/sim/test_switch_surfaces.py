"""Declared switching surfaces (issue 16, item 3): located by dopri5, counted by RK4.

A block may declare functions whose sign change is a discontinuity of its right-hand side
(role ``switch``, ``docs/blocks.md``). dopri5 samples every switching function on the
dense solution of each step, bisects where one could cross zero and come back between two
samples, locates the first sign change with its one root finder and restarts there.
"""

from __future__ import annotations

import math
import sys
from pathlib import Path
from typing import Literal, NamedTuple

import numpy as np
import pytest
from pydantic import Field
from scipy.integrate import solve_ivp

import frictionlab as fl
from frictionlab._block import BlockKernel, State, block_function
from frictionlab.friction.models import FRICTION_MODELS, FrictionModel
from frictionlab.sim._codegen import BlockCompositionError

sys.path.insert(0, str(Path(__file__).resolve().parent))  # pytest's importlib mode
from _dopri_harness import compose, solve  # noqa: E402


def _definitions(derivative: str, *, switches: tuple[str, ...] = ()) -> str:
    """Generated names for a 3-state problem ``(theta, w, q)`` with declared switches."""
    body = "\n".join(f"    g[{i}] = {expr}" for i, expr in enumerate(switches)) or "    return None"
    return f"""
NX = 3
N_SWITCH = {len(switches)}


@njit(**_INLINE)
def switches_into(x, P, g):
{body}


@njit(**_INLINE)
def rhs(x, t, t_mid, P, stuck):
    dx = {derivative}
    return dx, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0


@njit(**_INLINE)
def as_tuple(a):
    return (a[0], a[1], a[2])


@njit(**_INLINE)
def next_jump(P, t):
    return math.inf


@njit(**_INLINE)
def stick_level(P):
    return math.inf


@njit(**_INLINE)
def coulomb_estimate(x, P):
    return np.nan


@njit(**_INLINE)
def record(out, row, x, t, t_mid, P, stuck):
    out[row, 0] = t
    out[row, 1] = x[0]
    out[row, 2] = x[1]
    out[row, 3] = x[2]
"""


SGN_W = "(1.0 if x[1] > 0.0 else -1.0 if x[1] < 0.0 else 0.0)"


def test_a_double_zero_of_w_inside_one_step_is_found():
    # w' = 2t - 0.61 from w(0) = 0.093: w = (t - 0.3)(t - 0.31), two zeros 10 ms apart,
    # and q' = sgn(w), so q(1) = 0.3 - 0.01 + 0.69 = 0.98 (hand solution). Steps of
    # 0.25 s (the solution is a polynomial dopri5 integrates exactly, so the step
    # controller would take them anyway): the step [0.25, 0.5] holds both zeros and w is
    # positive at its midpoint and its end, where a two-point check looks.
    module = compose(_definitions(f"(x[1], 2.0 * t - 0.61, {SGN_W})"))
    r = solve(module, [0.0, 0.093, 0.0], (), 1.0, rtol=1e-10, atol=1e-13, h_init=0.25,
              h_max=0.25)  # fmt: skip
    assert r["stats"]["sign"] == 2
    np.testing.assert_allclose(r["events"][:, 0], [0.3, 0.31], rtol=0, atol=1e-12)
    assert abs(r["x"][2] - 0.98) < 1e-12


def test_a_declared_switch_crossed_twice_inside_one_step_is_found():
    # theta = sin t (theta'' = -theta from (0, 1)); the declared switch theta - 0.999
    # is positive only for t in (asin 0.999, pi - asin 0.999), 89 ms around the peak,
    # and q' = [theta > 0.999] there (hand solution: q(2) is that width). Steps of up
    # to 0.5 s hold both crossings; the switch is negative at the step's quarter points.
    g = "x[0] - 0.999"
    module = compose(_definitions(f"(x[1], -x[0], 1.0 if {g} > 0.0 else 0.0)", switches=(g,)))
    r = solve(module, [0.0, 1.0, 0.0], (), 2.0, rtol=1e-10, atol=1e-13, h_max=0.5)
    lo = math.asin(0.999)
    switch = r["events"][r["events"][:, 1] == 8.0]
    np.testing.assert_allclose(switch[:, 0], [lo, math.pi - lo], rtol=0, atol=1e-9)
    assert r["stats"]["switch"] == 2 and r["stats"]["switch_free"] == 0
    assert abs(r["x"][2] - (math.pi - 2.0 * lo)) < 1e-9


# --- a toy block with a declared switch, simulated from a dict --------------------------


class ToyBandParams(NamedTuple):
    c_in: float  # N·m·s/rad
    c_out: float  # N·m·s/rad
    wb: float  # rad/s


@block_function
def toy_band_force(p, a, s, w, u):
    """Viscous friction whose coefficient jumps at the band edges ``|w| = wb``."""
    if abs(w) < p.wb:
        return p.c_in * w, ()
    return p.c_out * w, ()


@block_function
def toy_band_switch(p, a, s, w):
    """``(w - wb, w + wb)``."""
    return w - p.wb, w + p.wb


@block_function
def toy_bad_switch(p, a, s, w):
    """Not a tuple: refused when the loop is composed."""
    return w


class ToyBandViscous(FrictionModel):
    """Test-only model: viscous ``c_in w`` inside ``|w| < wb``, ``c_out w`` outside."""

    model: Literal["toy-band-viscous"] = "toy-band-viscous"
    c_in: float = Field(gt=0, description="viscous coefficient inside the band, N·m·s/rad")
    c_out: float = Field(gt=0, description="viscous coefficient outside the band, N·m·s/rad")
    wb: float = Field(gt=0, description="half-width of the band, rad/s")
    bad: bool = Field(default=False, description="declare the malformed switch")

    @property
    def kernel(self) -> BlockKernel:
        switch = "toy_bad_switch" if self.bad else "toy_band_switch"
        return BlockKernel(__name__, {"force": "toy_band_force", "switch": switch})

    @property
    def coulomb_level(self) -> float:
        return 0.0

    def block_states(self) -> tuple[State, ...]:
        return ()

    def block_params(self, plant):
        return ToyBandParams(c_in=self.c_in, c_out=self.c_out, wb=self.wb)


@pytest.fixture(autouse=True, scope="module")
def _registered():
    """The toy block is in the registry for this module's tests only."""
    FRICTION_MODELS.add("toy-band-viscous", ToyBandViscous)
    yield
    FRICTION_MODELS.remove("toy-band-viscous")


J = 3.8623e-4  # Table 2's inertia, kg·m²
PID = fl.PID(Kp=0.5, Ki=5.0, Kd=0.01, prefilter=False)
# The coefficient drops outside the band (c_out < c_in), so neither edge can be a sliding
# surface (that needs c_in wb < |u| < c_out wb): every crossing is transversal.
TOY = {"model": "toy-band-viscous", "c_in": 0.02, "c_out": 0.002, "wb": 0.02}
T_END = 0.3  # s: the step response crosses an edge 6 times (solve_ivp below)


def _toy_scenario(**friction) -> fl.Scenario:
    return fl.Scenario.from_dict(
        {
            "name": "toy-band",
            "plant": {"J": J},
            "friction": {**TOY, **friction},
            "controller": PID.model_dump(),
            "reference": {"kind": "step", "amplitude": 0.01},
            "settings": {"t_end": T_END, "dt": 1e-5, "output_rate": 1000.0,
                         "integrator": "dopri5", "rtol": 1e-10, "atol": 1e-13},
        }  # fmt: skip
    )


def _edge(edge: float, direction: int):
    def g(t, y):
        return y[1] - edge

    g.terminal, g.direction = True, direction
    return g


def test_a_toy_block_with_a_declared_switch_matches_solve_ivp_with_events():
    result = fl.simulate(_toy_scenario())

    # The same loop written out by hand (theta, w, integral of e), integrated by scipy's
    # DOP853 one band region at a time: each edge crossing is a terminal event (only in
    # the direction that leaves the region, so a restart on the edge is not re-detected)
    # and the run restarts there with the other coefficient.
    c_in, c_out, wb = TOY["c_in"], TOY["c_out"], TOY["wb"]
    leaving = {"in": ((wb, 1, "above"), (-wb, -1, "below")),
               "above": ((wb, -1, "in"),), "below": ((-wb, 1, "in"),)}  # fmt: skip
    region = "in"

    def rhs(t, y):
        theta, w, xi = y
        e = 0.01 - theta
        u = PID.Kp * e + PID.Ki * xi + PID.Kd * (0.0 - w)
        F = (c_in if region == "in" else c_out) * w
        return [w, (u - F) / J, e]

    t0, y, crossings, pieces = 0.0, [0.0, 0.0, 0.0], [], []
    while t0 < T_END:
        exits = leaving[region]
        sol = solve_ivp(rhs, (t0, T_END), y, method="DOP853", rtol=1e-12, atol=1e-15,
                        events=[_edge(v, d) for v, d, _ in exits], dense_output=True)  # fmt: skip
        pieces.append(sol)
        t0, y = sol.t[-1], sol.y[:, -1]
        if sol.status == 1:
            crossings.append(t0)
            region = next(to for (_, _, to), te in zip(exits, sol.t_events, strict=True)
                          if len(te))  # fmt: skip
    assert len(crossings) == 6  # the step response leaves and re-enters the band
    ends = np.array([p.t[-1] for p in pieces])
    which = np.minimum(np.searchsorted(ends, result.t), len(pieces) - 1)
    theta = np.array([pieces[i].sol(t)[0] for i, t in zip(which, result.t, strict=True)])
    # dopri5 at rtol 1e-10 against DOP853 at 1e-12, both restarted at each crossing:
    # theta ~ 0.01 rad, both errors ~1e-12 rad (measured 1.6e-12 rad).
    assert np.max(np.abs(result["theta"] - theta)) < 1e-10
    # dopri5 locates every crossing, each within 1e-9 s of scipy's (DOP853's event
    # located to rounding; dopri5's root on a solution 1e-12 rad off, at w' ~ 10 rad/s²:
    # ~1e-13 s). Before issue 16's closing fix, 2 of these 6 were "freed" (left to the
    # error control): the Euler step across a root was bounded by 1e-6 of the step redone
    # to it (1e-12 s), too short to cross the gap of a few tolerance units (d5_cross).
    from frictionlab.sim import _dopri5, engine, kernel

    s = _toy_scenario()
    inputs = engine.loop_inputs(s)
    run = _dopri5.integrate(kernel.compiled_loop(inputs.layout), inputs.x0, inputs.P,
                            s.settings, n_columns=inputs.trace_columns)  # fmt: skip
    assert run.stats["switch"] == len(crossings) and run.stats["switch_free"] == 0
    located = run.events[run.events[:, 1] == 8.0, 0]
    np.testing.assert_allclose(located, crossings, rtol=0, atol=1e-9)
    assert result.dwell.switch_crossings == run.stats["switch"]

    # RK4 at 1e-5 s steps across each edge and counts it on the step grid.
    rk4 = fl.simulate(_toy_scenario(), integrator="rk4")
    assert rk4.dwell.switch_crossings == len(crossings)


def test_a_switch_that_returns_no_tuple_is_refused_by_block_and_name():
    with pytest.raises(BlockCompositionError, match=r"ToyBandViscous.*toy_bad_switch.*tuple"):
        fl.simulate(_toy_scenario(bad=True))


@block_function
def toy_jump(p, a, s, w, k):
    """A jump with nothing to say where: refused without a switch."""
    return s


def test_a_jump_without_a_switch_is_refused_by_block_and_name(monkeypatch):
    kernel = BlockKernel(__name__, {"force": "toy_band_force", "jump": "toy_jump"})
    monkeypatch.setattr(ToyBandViscous, "kernel", property(lambda self: kernel))
    with pytest.raises(BlockCompositionError, match=r"ToyBandViscous.*toy_jump.*switch"):
        fl.simulate(_toy_scenario())


# --- the catalogue's loops over 2 s --------------------------------------------------------

# The GMS axis of tests/friction/test_closed_loop.py (Table 2's levels, two elements).
GMS = {"model": "gms", "k": [2e4, 1e4], "alpha": [0.6, 0.4], "sigma": [1e-3, 1e-3],
       "Fc": 0.285, "Fs": 0.335, "ws": 0.01, "C": 20.0, "Fv": 0.018}  # fmt: skip

LOOPS = {
    # Rejected steps at the default tolerances (rtol 1e-8, atol 1e-11) over 2 s of the
    # paper's LuGre adaptive scenario with this friction or compensator, measured before
    # the declared switches (main at b02852a; GMS at 2684d57; benchmarks/bench_switches.py)
    # and with them (accepted/rejected): Karnopp 2042/1036 -> 1989/660; adaptive-smooth
    # 16974/3672 -> 16962/3647 (most of its rejections are the LuGre plant's); GMS
    # 1885891/2084700 (its state-only stick/slip rule chattered on a sliding surface) ->
    # 24859/4697 (the published discrete modes, jumping at located switches).
    "karnopp": ({"friction": {"model": "karnopp", "Fc": 0.285, "Fs": 0.335, "Fv": 0.018,
                              "dv": 1e-3}}, 1036),
    "adaptive-smooth": ({"compensator": {"kind": "adaptive-smooth", "K": 72.0, "L": 1296.0,
                                         "epsilon": 0.01}}, 3672),
    "gms": ({"friction": GMS}, 2084700),
}  # fmt: skip


@pytest.mark.slow
@pytest.mark.parametrize("name", sorted(LOOPS))
def test_default_tolerances_converge_across_the_declared_switches(name):
    from frictionlab.sim import _dopri5, engine, kernel

    change, rejected_before = LOOPS[name]
    data = fl.get_scenario("paper-lugre-62.8-adaptive").model_dump(mode="json")
    data.update(change)
    data["settings"]["t_end"] = 2.0
    base = fl.Scenario.from_dict(data)
    runs = {}
    for rtol, atol in ((1e-8, 1e-11), (1e-11, 1e-14)):
        s = base.with_settings(integrator="dopri5", rtol=rtol, atol=atol)
        inputs = engine.loop_inputs(s)
        module = kernel.compiled_loop(inputs.layout)
        runs[rtol] = _dopri5.integrate(module, inputs.x0, inputs.P, s.settings,
                                       n_columns=inputs.trace_columns)  # fmt: skip
    default, tight = runs[1e-8], runs[1e-11]
    assert default.stats["switch"] > 0
    # Measured: Karnopp 5.4e-9 rad, adaptive-smooth 9.3e-12 rad, GMS 9.4e-9 rad.
    assert np.max(np.abs(default.out[:, 3] - tight.out[:, 3])) < 1e-6
    assert default.stats["rejected"] < rejected_before


# --- GMS: the published discrete mode per element, jumping at located switches ---------


def _gms_scenario(t_end: float = 0.2) -> fl.Scenario:
    data = fl.get_scenario("paper-lugre-62.8-adaptive").model_dump(mode="json")
    data["friction"] = GMS
    data["settings"]["t_end"] = t_end
    return fl.Scenario.from_dict(data)


def test_gms_modes_jump_at_located_switches_and_are_in_the_trace():
    from frictionlab.sim import _dopri5, engine, kernel

    s = _gms_scenario().with_settings(integrator="dopri5")
    inputs = engine.loop_inputs(s)
    run = _dopri5.integrate(kernel.compiled_loop(inputs.layout), inputs.x0, inputs.P,
                            s.settings, n_columns=inputs.trace_columns)  # fmt: skip
    # Measured over these 0.2 s: each element slips (0.0957 s, 0.1026 s), both stick at
    # the reversal of w (0.1655 s), both slip back (0.1657 s): 6 jumps, none freed.
    assert run.stats["switch"] == 6 and run.stats["switch_free"] == 0
    jumps = run.events[run.events[:, 1] == 8.0]
    reversal = run.events[run.events[:, 1] == 1.0, 0]
    assert reversal.size == 1
    # Both elements stick exactly at the located reversal (the slip switch is m w).
    assert np.sum(jumps[:, 0] == reversal[0]) == 2

    result = fl.simulate(s)
    assert result.units["mode_0"] == "1" and result.units["mode_1"] == "1"
    modes = np.concatenate([result["mode_0"], result["mode_1"]])
    assert set(np.unique(modes)) == {-1.0, 0.0, 1.0}
    # While an element slips forward its force tends to alpha_i s(w) (never above the
    # stiction share), so the deflection stays below alpha_i Fs / k_i.
    for i in range(2):
        bound = GMS["alpha"][i] * GMS["Fs"] / GMS["k"][i]
        assert np.max(np.abs(result[f"z_{i}"])) < bound

    # RK4 (the scenario's dt = 1e-6 s) jumps at the end of the step where a switch
    # changed sign: the same 6 mode changes, first order there (an element that slips a
    # step late is past its curve by w dt and relaxes at C/h ~ 67 1/s). Measured against
    # dopri5 at rtol 1e-11: 2.0e-4 rad at dt 1e-6, 8.4e-5 at 5e-7, 1.0e-4 at 2.5e-7 s,
    # of a 0.05 rad swing (the stick-slip reversal at 0.166 s amplifies the difference).
    rk4 = fl.simulate(s, integrator="rk4")
    assert rk4.dwell.switch_crossings == 6
    assert np.max(np.abs(rk4["theta"] - result["theta"])) < 1e-3
