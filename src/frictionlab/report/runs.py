"""Which runs reproduce the paper's section 4, and running them all in parallel.

* Figures 2, 4, 5 and the Friedland–Park comparison: the three paper cases
  (``coulomb-62.8``, ``lugre-62.8``, ``lugre-220``) × the four compensation modes
  (``none``, ``fixed``, ``adaptive``, ``friedland-park``), 20 s each.
* Figure 3: the Coulomb plant at ωn = 62.8 rad/s with the adaptive observer for the
  designs of :data:`FIG3_DESIGNS`, over the first ``design_horizon`` seconds (the
  estimate converges within the first hold, before the first direction change).
* A step-size check: the two runs whose hold behaviour is most sensitive to the step
  (the Coulomb plant without compensation, the LuGre plant with the adaptive observer)
  again at ``dt / 2``.
* Beyond the paper (:data:`EXTRA_RUNS`, in ``Reproduction.extra``): one long hold of the
  LuGre plant with the adaptive observer (where the estimate's drift ends); the Coulomb
  plant with an exact stick phase (``coulomb-stick``) without compensation at ``dt``
  and ``dt / 2``; the chatter-free compensation (:data:`CHATTER_FREE_KINDS`) on the
  LuGre plant at ωn = 62.8 rad/s, at ``dt`` and ``dt / 2``. The last two only where
  their block is registered.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

from frictionlab.analysis.design import ObserverDesign, design_from_damping
from frictionlab.errors import ParameterError
from frictionlab.friction.models import FRICTION_MODELS
from frictionlab.observers.compensators import COMPENSATORS, AdaptiveObserver
from frictionlab.sim.batch import run_batch
from frictionlab.sim.paper import PAPER_ADAPTIVE, PAPER_COULOMB, paper_scenario
from frictionlab.sim.reference import Step
from frictionlab.sim.result import SimulationResult
from frictionlab.sim.scenario import Scenario

__all__ = [
    "CASES",
    "CHATTER_FREE_KINDS",
    "EXTRA_RUNS",
    "FIG3_DESIGNS",
    "GAIN_RUN",
    "GAIN_RUNS",
    "LONG_HOLD",
    "MODES",
    "QUICK_DT",
    "REFINED_RUNS",
    "STICK_MODEL",
    "Reproduction",
    "ReproductionSettings",
    "chatter_free_kind",
    "extra_scenarios",
    "plan_runs",
    "run_reproduction",
]

CASES = ("coulomb-62.8", "lugre-62.8", "lugre-220")
MODES = ("none", "fixed", "adaptive", "friedland-park")

#: (ζ, ωn in rad/s) of the figure-3 observer designs, turned into (K, L) by (62)–(63).
#: ζ = 1, ωn = 36 rad/s is the paper's K = 72, L = 1296.
FIG3_DESIGNS: tuple[tuple[float, float], ...] = (
    (0.3, 36.0),
    (0.5, 36.0),
    (0.7, 36.0),
    (1.0, 36.0),
    (1.5, 36.0),
    (2.0, 36.0),
    (1.0, 18.0),
    (1.0, 72.0),
)

#: Runs repeated at half the step, for the step-size check.
REFINED_RUNS = (("coulomb-62.8", "none"), ("lugre-62.8", "adaptive"))

#: Length of the long-hold run, s: one step of the paper's amplitude held this long (the
#: estimate's drift in a LuGre hold ends there, at â_c ≈ 0, within about 15 s).
LONG_HOLD = 15.0

#: Trace rate of the long-hold run, Hz (only its estimate is used).
LONG_HOLD_RATE = 1000.0

#: Length of the gain-scaling runs, s: the first hold of the LuGre adaptive loop with K
#: doubled and with L halved, long enough for the drift from 1 s on (the report's
#: oscillation window) to be measured over 2 s.
GAIN_RUN = 3.0

#: The gain-scaling runs: key of ``Reproduction.extra`` -> (K, L).
GAIN_RUNS = {"gain-2K": (144.0, 1296.0), "gain-half-L": (72.0, 648.0)}

#: The exact-stick Coulomb model's ``model =`` name.
STICK_MODEL = "coulomb-stick"

#: ``kind =`` names of the chatter-free form of the paper's compensation (first registered
#: wins) with the parameters it takes beside the paper's K, L: ``adaptive-smooth``
#: (branch i8-comp) has a boundary layer ``epsilon`` on ŵ, 0.01 rad/s (Table 2's ws) the
#: measured choice its docstring gives for the paper's scenarios.
CHATTER_FREE_KINDS: dict[str, dict[str, float]] = {"adaptive-smooth": {"epsilon": 0.01}}

#: Keys of ``Reproduction.extra`` (those whose block is not registered are left out).
EXTRA_RUNS = (
    "long-hold",
    "gain-2K",
    "gain-half-L",
    "stick",
    "stick-half-dt",
    "chatter-free",
    "chatter-free-half-dt",
)

#: Step of ``--quick``, s. The LuGre plant at ωn = 220 rad/s diverges with RK4 at
#: 1e-5 s (the bristle state's rate σ0|w|/h(w) reaches ~3e5 1/s at the reversals).
QUICK_DT = 5e-6


@dataclass(frozen=True)
class ReproductionSettings:
    """How the reproduction runs.

    Attributes
    ----------
    dt : float
        RK4 step, s. The paper's is 1e-6 (0.001 ms).
    t_end : float
        Length of the figure 2, 4, 5 runs, s (the paper's figures span 20 s).
    design_horizon : float
        Length of the figure-3 runs, s.
    output_rate : float
        Rate of the recorded traces, Hz; the claims count velocity reversals on them.
    quick : bool
        Whether this is the coarse ``--quick`` pass.
    jobs : int or None
        Worker processes (None: one per core).
    """

    dt: float = 1e-6
    t_end: float = 20.0
    design_horizon: float = 2.0
    output_rate: float = 10_000.0
    quick: bool = False
    jobs: int | None = None

    @classmethod
    def make(
        cls, *, dt: float | None = None, quick: bool = False, jobs: int | None = None
    ) -> ReproductionSettings:
        """Default settings, or the ``--quick`` ones (dt = :data:`QUICK_DT`); ``dt`` wins."""
        if dt is None:
            dt = QUICK_DT if quick else 1e-6
        if not (math.isfinite(dt) and dt > 0):
            raise ParameterError(f"dt must be a finite number > 0 s, got {dt!r}")
        return cls(dt=dt, quick=quick, jobs=jobs)


@dataclass(frozen=True)
class Reproduction:
    """Every run of one reproduction.

    Attributes
    ----------
    settings : ReproductionSettings
    results : dict
        ``(case, mode) -> SimulationResult``.
    designs : list of (ObserverDesign, SimulationResult)
        Figure 3, in the order of :data:`FIG3_DESIGNS`.
    refined : dict
        ``(case, mode) -> SimulationResult`` at ``dt / 2`` (:data:`REFINED_RUNS`).
    simulation_seconds : float
        Wall time of all simulations, s.
    extra : dict
        ``key -> SimulationResult`` for the keys of :data:`EXTRA_RUNS` that ran.
    """

    settings: ReproductionSettings
    results: dict[tuple[str, str], SimulationResult]
    designs: list[tuple[ObserverDesign, SimulationResult]]
    refined: dict[tuple[str, str], SimulationResult]
    simulation_seconds: float = field(default=0.0)
    extra: dict[str, SimulationResult] = field(default_factory=dict)


def design_scenario(design: ObserverDesign, settings: ReproductionSettings) -> Scenario:
    """The figure-3 run of ``design``: Coulomb plant, ωn = 62.8 rad/s, adaptive observer."""
    base = paper_scenario("coulomb-62.8", "adaptive")
    return base.model_copy(
        update={
            "compensator": AdaptiveObserver(K=design.K, L=design.L),
            "name": f"fig3-zeta{design.zeta:g}-wn{design.wn:g}",
        }
    ).with_settings(dt=settings.dt, t_end=settings.design_horizon, output_rate=settings.output_rate)


def chatter_free_kind() -> str | None:
    """The first of :data:`CHATTER_FREE_KINDS` that is a registered compensator, or None."""
    return next((k for k in CHATTER_FREE_KINDS if k in COMPENSATORS), None)


def extra_scenarios(settings: ReproductionSettings) -> dict[str, Scenario]:
    """The runs beyond the paper (:data:`EXTRA_RUNS`) whose blocks are registered.

    * ``long-hold``: LuGre plant, ωn = 62.8 rad/s, adaptive observer, one step of the
      paper's amplitude held :data:`LONG_HOLD` s;
    * ``gain-2K``, ``gain-half-L``: the same loop with K = 144 (L = 1296) and with
      L = 648 (K = 72), square-wave reference, the first :data:`GAIN_RUN` s;
    * ``stick``, ``stick-half-dt``: the Coulomb plant of figure 2 with an exact stick
      phase (``Fc = Fs = 0.285`` N·m, the paper's Coulomb level as breakaway, no viscous
      term), no compensation, at ``dt`` and ``dt / 2``;
    * ``chatter-free``, ``chatter-free-half-dt``: the LuGre plant at ωn = 62.8 rad/s with
      the chatter-free compensation, gains K = 72, L = 1296 and the parameters of
      :data:`CHATTER_FREE_KINDS`, at ``dt`` and ``dt / 2`` (its hold peak-to-peak
      depends on when a slip falls, which depends on the step).

    References
    ----------
    Issue 8, item 6; paper section 4 and Table 2.
    """
    runs: dict[str, Scenario] = {}
    base = paper_scenario("lugre-62.8", "adaptive")
    amplitude = base.reference.amplitude
    runs["long-hold"] = base.model_copy(
        update={"reference": Step(amplitude=amplitude), "name": f"{base.name}-long-hold"}
    ).with_settings(dt=settings.dt, t_end=LONG_HOLD, output_rate=LONG_HOLD_RATE)
    for key, (K, L) in GAIN_RUNS.items():
        runs[key] = base.model_copy(
            update={"compensator": AdaptiveObserver(K=K, L=L), "name": f"{base.name}-{key}"}
        ).with_settings(dt=settings.dt, t_end=GAIN_RUN, output_rate=settings.output_rate)
    if STICK_MODEL in FRICTION_MODELS:
        stick = FRICTION_MODELS.get(STICK_MODEL)(Fc=PAPER_COULOMB.Fc, Fs=PAPER_COULOMB.Fc, Fv=0.0)
        none = paper_scenario("coulomb-62.8", "none")
        for key, dt in (("stick", settings.dt), ("stick-half-dt", settings.dt / 2)):
            runs[key] = none.model_copy(
                update={"friction": stick, "name": f"coulomb-stick-62.8-none-{key}"}
            ).with_settings(dt=dt, t_end=settings.t_end, output_rate=settings.output_rate)
    kind = chatter_free_kind()
    if kind is not None:
        comp = COMPENSATORS.get(kind)(
            K=PAPER_ADAPTIVE.K, L=PAPER_ADAPTIVE.L, **CHATTER_FREE_KINDS[kind]
        )
        for key, dt in (("chatter-free", settings.dt), ("chatter-free-half-dt", settings.dt / 2)):
            suffix = "" if key == "chatter-free" else "-half-dt"
            runs[key] = base.model_copy(
                update={"compensator": comp, "name": f"lugre-62.8-{kind}{suffix}"}
            ).with_settings(dt=dt, t_end=settings.t_end, output_rate=settings.output_rate)
    return runs


def plan_runs(settings: ReproductionSettings) -> tuple[list[str], list[Scenario]]:
    """Keys and scenarios of every run, in a fixed order (see the module docstring).

    Keys: ``"main/<case>/<mode>"``, ``"design/<i>"``, ``"refined/<case>/<mode>"``,
    ``"extra/<key>"``.
    """
    keys: list[str] = []
    scenarios: list[Scenario] = []
    for case in CASES:
        for mode in MODES:
            keys.append(f"main/{case}/{mode}")
            scenarios.append(
                paper_scenario(case, mode).with_settings(
                    dt=settings.dt, t_end=settings.t_end, output_rate=settings.output_rate
                )
            )
    for i, (zeta, wn) in enumerate(FIG3_DESIGNS):
        keys.append(f"design/{i}")
        scenarios.append(design_scenario(design_from_damping(zeta, wn), settings))
    for case, mode in REFINED_RUNS:
        keys.append(f"refined/{case}/{mode}")
        base = paper_scenario(case, mode)
        scenarios.append(
            base.model_copy(update={"name": f"{base.name}-half-dt"}).with_settings(
                dt=settings.dt / 2, t_end=settings.t_end, output_rate=settings.output_rate
            )
        )
    for key, scenario in extra_scenarios(settings).items():
        keys.append(f"extra/{key}")
        scenarios.append(scenario)
    return keys, scenarios


def run_reproduction(settings: ReproductionSettings, *, progress: bool = True) -> Reproduction:
    """Run every simulation of the reproduction in parallel and collect the results."""
    keys, scenarios = plan_runs(settings)
    # A friction model with states (LuGre's bristle) costs about twice a static one.
    cost = [s.settings.n_steps * (2 if s.friction.block_states() else 1) for s in scenarios]
    # Longest runs first, so that the pool's last jobs are short ones.
    order = sorted(range(len(scenarios)), key=lambda i: -cost[i])
    start = time.perf_counter()
    ran = run_batch([scenarios[i] for i in order], jobs=settings.jobs, progress=progress)
    seconds = time.perf_counter() - start
    by_key = {keys[i]: result for i, result in zip(order, ran, strict=True)}
    results = {(c, m): by_key[f"main/{c}/{m}"] for c in CASES for m in MODES}
    designs = [
        (design_from_damping(zeta, wn), by_key[f"design/{i}"])
        for i, (zeta, wn) in enumerate(FIG3_DESIGNS)
    ]
    refined = {(c, m): by_key[f"refined/{c}/{m}"] for c, m in REFINED_RUNS}
    extra = {k: by_key[f"extra/{k}"] for k in EXTRA_RUNS if f"extra/{k}" in by_key}
    return Reproduction(
        settings=settings,
        results=results,
        designs=designs,
        refined=refined,
        simulation_seconds=seconds,
        extra=extra,
    )
