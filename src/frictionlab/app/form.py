"""The tuning page's form, without the page: values -> scenario, errors, exports.

The page (:mod:`frictionlab.app.page`) holds one control per entry of
:data:`DEFAULTS`. Its values are turned into the nested table of a scenario file
(:func:`scenario_table`) and validated by the same code that reads a file
(:meth:`frictionlab.Scenario.from_dict`), so a bad value gets the message a scenario
file with that value would get, and the exported TOML is exactly what was simulated.
Nothing here imports Panel: it is tested on its own.
"""

from __future__ import annotations

import math
import re
import tempfile
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path

from frictionlab._params import ParameterError
from frictionlab.analysis import DesignSpecificationError, design_from_damping
from frictionlab.sim.result import SimulationResult
from frictionlab.sim.scenario import Scenario

__all__ = [
    "DEFAULTS",
    "INTERACTIVE_DT",
    "MAX_PAGE_STEPS",
    "PAPER_DT",
    "STEP_CHOICES",
    "FormCheck",
    "check_form",
    "scenario_table",
    "scenario_toml",
    "trace_csv",
]

#: The page's RK4 step, s: the coarsest at which the paper's LuGre case at ωn = 62.8 rad/s
#: stays inside RK4's stability limit for the bristle mode (see :class:`frictionlab.LuGre`),
#: so a 20 s run takes about 0.2 s. ``docs/app.md`` gives the error it costs against 1 µs.
INTERACTIVE_DT = 1e-5
#: The paper's step, s.
PAPER_DT = 1e-6
#: Steps the page offers, s.
STEP_CHOICES = (1e-5, 5e-6, 2e-6, 1e-6)
#: Most RK4 steps of one run on the page: the paper's 20 s at 1 µs (about 2–4 s of
#: computing). Longer runs block the page; they are for ``frictionlab simulate``.
MAX_PAGE_STEPS = 20_000_000
#: Most trace samples the page draws, about five per pixel of a plot 800 pixels wide
#: (the metrics use every RK4 step regardless).
MAX_PLOT_SAMPLES = 4_000

#: The controls and their starting values: the paper's LuGre case (Table 2, section 4),
#: ITAE PID at ωn = 62.8 rad/s, adaptive observer K = 72 1/s, L = 1296 1/s².
DEFAULTS: dict[str, object] = {
    "J": 3.8623e-4,
    "friction_model": "lugre",
    "Fc": 0.285,
    "Fs": 0.335,
    "ws": 0.01,
    "Fv": 0.018,
    "sigma0": 3.5e4,
    "sigma1": 0.1,
    "pid_wn": 62.8,
    "prefilter": True,
    "compensator": "adaptive",
    "gains_by": "K, L",
    "K": 72.0,
    "L": 1296.0,
    "zeta": 1.0,
    "observer_wn": 36.0,
    "fixed_Fc": 0.299,
    "fixed_Fs": 0.352,
    "fp_k": 36.0,
    "fp_mu": 1.0,
    "amplitude": 0.02,
    "frequency": 0.1,
    "t_end": 20.0,
    "dt": INTERACTIVE_DT,
}

FRICTION_FIELDS = {
    "coulomb": ("Fc", "Fv"),
    "stribeck": ("Fc", "Fs", "ws", "Fv"),
    "lugre": ("Fc", "Fs", "ws", "Fv", "sigma0", "sigma1"),
}
GAINS_BY = ("K, L", "ζ, ωn")


def _number(value: object) -> object:
    """A control's value as a float where it is one; anything else passes through, so
    that the scenario's own validation names what is wrong with it."""
    if isinstance(value, bool):
        return value
    if isinstance(value, int | float):
        return float(value)
    return value


def _observer_gains(values: Mapping[str, object]) -> tuple[object, object]:
    """``(K, L)``: the controls, or (62)–(63) from ζ and ωn."""
    if values["gains_by"] == GAINS_BY[1]:
        design = design_from_damping(values["zeta"], values["observer_wn"])
        return design.K, design.L
    return _number(values["K"]), _number(values["L"])


def scenario_table(values: Mapping[str, object]) -> dict:
    """The scenario-file table (as :func:`tomllib.loads` would return it) of the form.

    Raises
    ------
    DesignSpecificationError
        The observer is set by ζ and ωn and one of them is out of range.
    """
    v = {key: _number(value) for key, value in values.items()}
    model = v["friction_model"]
    friction = {"model": model, **{name: v[name] for name in FRICTION_FIELDS[model]}}
    kind = v["compensator"]
    compensator: dict[str, object] = {"kind": kind}
    if kind == "adaptive":
        compensator["K"], compensator["L"] = _observer_gains(v)
    elif kind == "fixed":
        # The paper's fixed compensation: the plant's static map with misidentified Fc,
        # Fs (a Coulomb plant gets a Coulomb model); see sim/paper.py.
        if model == "coulomb":
            compensator["friction"] = {"model": "coulomb", "Fc": v["fixed_Fc"], "Fv": v["Fv"]}
        else:
            compensator["friction"] = {
                "model": "stribeck",
                "Fc": v["fixed_Fc"],
                "Fs": v["fixed_Fs"],
                "ws": v["ws"],
                "Fv": v["Fv"],
            }
    elif kind == "friedland-park":
        compensator.update(k=v["fp_k"], mu=v["fp_mu"])
    t_end = v["t_end"]
    rate = 1000.0
    if isinstance(t_end, float) and math.isfinite(t_end) and t_end > 0:
        rate = min(rate, MAX_PLOT_SAMPLES / t_end)
    return {
        "name": "frictionlab-app",
        "description": "Set up on the tuning page (frictionlab app).",
        "plant": {"J": v["J"]},
        "friction": friction,
        "controller": {"kind": "itae", "wn": v["pid_wn"], "prefilter": v["prefilter"]},
        "compensator": compensator,
        "reference": {"kind": "square", "amplitude": v["amplitude"], "frequency": v["frequency"]},
        "settings": {"t_end": t_end, "dt": v["dt"], "output_rate": rate},
    }


# Where a scenario's error lands on the page: its key path (``friction.lugre.Fc``, tags of
# the discriminated unions included) -> the control. A whole-table error (``settings``,
# ``friction.lugre``: Fs < Fc) goes to the control named here.
_PATHS = {
    "plant.J": "J",
    "controller.itae.wn": "pid_wn",
    "controller": "pid_wn",
    "compensator.adaptive.K": "K",
    "compensator.adaptive.L": "L",
    "compensator.friedland-park.k": "fp_k",
    "compensator.friedland-park.mu": "fp_mu",
    "reference.square.amplitude": "amplitude",
    "reference.square.frequency": "frequency",
    "settings.t_end": "t_end",
    "settings.dt": "dt",
    "settings": "t_end",
}
for _model in FRICTION_FIELDS:
    for _name in FRICTION_FIELDS[_model]:
        _PATHS[f"friction.{_model}.{_name}"] = _name
    _PATHS[f"friction.{_model}"] = "Fs"
for _model in ("coulomb", "stribeck"):  # the static models a fixed compensation takes
    for _name in FRICTION_FIELDS[_model]:
        _PATHS[f"compensator.fixed.friction.{_model}.{_name}"] = {
            "Fc": "fixed_Fc",
            "Fs": "fixed_Fs",
        }.get(_name, _name)
    _PATHS[f"compensator.fixed.friction.{_model}"] = "fixed_Fs"

# One problem of a joined message starts with its key path and a colon.
_PROBLEM = re.compile(r"; (?=[\w-]+(?:\.[\w-]+)*: )")
_PATH = re.compile(r"^([\w-]+(?:\.[\w-]+)*): ")
_SOURCE = "scenario"


def _control_of(problem: str) -> str | None:
    match = _PATH.match(problem)
    return _PATHS.get(match.group(1)) if match else None


@dataclass(frozen=True)
class FormCheck:
    """The form validated: a scenario, or the errors of each control.

    Attributes
    ----------
    scenario : Scenario or None
        The validated scenario; None when any control is wrong.
    table : dict or None
        Its scenario-file table (what the TOML export writes).
    errors : dict
        Control name -> message, the text a scenario file with that value gets after
        its ``FILE:`` prefix (``compensator.adaptive.K: Input should be greater than 0
        (got -72.0)``). Key ``""`` holds a problem that belongs to no single control.
    """

    scenario: Scenario | None
    table: dict | None
    errors: dict[str, str] = field(default_factory=dict)


def check_form(values: Mapping[str, object]) -> FormCheck:
    """Validate the form's ``values`` (keys of :data:`DEFAULTS`) as a scenario file is.

    Parameters
    ----------
    values : mapping
        Control name -> value (numbers, the choice strings, ``prefilter`` a bool).

    Returns
    -------
    FormCheck
    """
    try:
        table = scenario_table(values)
    except DesignSpecificationError as exc:
        control = {"zeta": "zeta", "wn": "observer_wn"}.get(exc.parameter, "")
        return FormCheck(None, None, {control: f"compensator: {exc}"})
    try:
        scenario = Scenario.from_dict(table, source=_SOURCE)
    except ParameterError as exc:
        errors: dict[str, str] = {}
        text = str(exc).removeprefix(f"{_SOURCE}: ")
        for problem in _PROBLEM.split(text):
            control = _control_of(problem) or ""
            errors[control] = f"{errors[control]}; {problem}" if control in errors else problem
        return FormCheck(None, None, errors)
    steps = scenario.settings.n_steps
    if steps > MAX_PAGE_STEPS:
        message = (
            f"settings: t_end / dt = {steps:.3g} RK4 steps; the page runs at most "
            f"{MAX_PAGE_STEPS:.0e} (export the scenario and run it with frictionlab simulate)"
        )
        return FormCheck(None, None, {"t_end": message})
    return FormCheck(scenario, table, {})


def scenario_toml(table: Mapping) -> str:
    """The scenario file of ``table`` (from :func:`check_form`), for ``frictionlab simulate``."""
    import tomli_w

    header = (
        "# Exported by the frictionlab tuning page (frictionlab app).\n"
        f"# Run it: frictionlab simulate {table['name']}.toml --out out/\n"
        "# settings.dt is the page's interactive step; the paper's is 1e-6 s.\n"
    )
    return header + tomli_w.dumps(dict(table))


def trace_csv(result: SimulationResult) -> bytes:
    """The trace as ``trace.csv`` of ``frictionlab simulate`` (same writer, same columns)."""
    with tempfile.TemporaryDirectory(prefix="frictionlab-app-") as folder:
        path = result.save(Path(folder) / "trace.csv")
        return path.read_bytes()
