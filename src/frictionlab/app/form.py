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
import typing
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path

from frictionlab._params import ParameterError
from frictionlab.analysis import DesignSpecificationError, design_from_damping
from frictionlab.io.results import save_result
from frictionlab.sim import defaults
from frictionlab.sim.catalogue import ROLES, block_catalogue
from frictionlab.sim.result import SimulationResult
from frictionlab.sim.scenario import Scenario, SimulationSettings

__all__ = [
    "BLOCK_CONTROLS",
    "COMPENSATOR_CONTROLS",
    "COMPENSATOR_FIELDS",
    "DEFAULTS",
    "FRICTION_CONTROLS",
    "FRICTION_FIELDS",
    "INTERACTIVE_DT",
    "MAX_PAGE_STEPS",
    "PAPER_DT",
    "STEP_CHOICES",
    "BlockControl",
    "FormCheck",
    "check_form",
    "scenario_table",
    "scenario_toml",
    "shown_controls",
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
    "integrator": "rk4",
    "rtol": SimulationSettings.model_fields["rtol"].default,
    "atol": SimulationSettings.model_fields["atol"].default,
}

GAINS_BY = ("K, L", "ζ, ωn")


@dataclass(frozen=True)
class BlockControl:
    """A control for one parameter of a registered friction model or compensator.

    Attributes
    ----------
    name : str
        The control's key in the form's values (and :data:`DEFAULTS`).
    label, unit : str
        From the parameter's description (:func:`frictionlab.sim.catalogue.describe_block`).
    kind : str
        ``"number"``, ``"numbers"`` (a list, typed as ``2e4, 1e4``), ``"words"`` (a list of
        names, ``coulomb, viscous``) or ``"choice"`` (one of :attr:`choices`).
    choices : tuple
        The allowed values of a ``"choice"`` control.
    """

    name: str
    label: str
    unit: str
    kind: str
    choices: tuple = ()


# Parameters that have a control of their own on the page rather than one per block: the
# Table 2 levels and the other friction parameters are one control each, shared by every
# model that has them (a parameter of one name means one thing across the catalogue);
# the paper observer's K and L, and Friedland–Park's k and mu, keep their names.
_SHARED_COMPENSATOR = {"K": "K", "L": "L", "friedland-park.k": "fp_k", "friedland-park.mu": "fp_mu"}
# Starting values of friction parameters the classes require without a default: the
# closed-loop set-ups of tests/friction/test_closed_loop.py (Table 2 levels). The
# compensators' start from frictionlab.sim.defaults on the page's starting set-up (the
# paper's LuGre case at the page's step), the rules compare and the API use.
_STARTING = {
    "Fc_pos": 0.3,
    "Fc_neg": 0.25,
    "dv": 1e-3,
    "z_ba": 4e-6,
    "gms_k": (2e4, 1e4),
    "gms_alpha": (0.6, 0.4),
    "C": 20.0,
    "Fbrk": 0.335,
    "w_brk": 0.01,
}
# A compensator's table parameter filled from other controls: the fixed compensation's
# static model (fixed_Fc, fixed_Fs, below) and the LuGre observer's model of the plant
# (the friction controls' LuGre parameters).
_TABLE_FIELDS = {("fixed", "friction"), ("lugre-observer", "friction")}


def _control_kind(annotation: object) -> tuple[str, tuple] | None:
    """``(kind, choices)`` of a field's type, None for one the page has no control for."""
    origin = typing.get_origin(annotation)
    if origin is typing.Annotated:
        return _control_kind(typing.get_args(annotation)[0])
    if origin is typing.Literal:
        return "choice", typing.get_args(annotation)
    if annotation in (float, int):
        return "number", ()
    if origin is tuple:
        item = typing.get_args(annotation)[0]
        if typing.get_origin(item) is typing.Annotated:
            item = typing.get_args(item)[0]
        return ("numbers", ()) if item in (float, int) else ("words", ())
    return None


def _block_controls() -> tuple[dict, dict, dict, dict]:
    """Controls, starting values and the field -> control maps of every registered block.

    Read from the registries through :func:`frictionlab.sim.catalogue.block_catalogue`
    (labels, units, defaults) and the classes' field types; a parameter whose default is
    None (the observer's own ``J``: the plant's) or that is a table keeps its default.
    """
    from frictionlab.sim.paper import get_scenario

    controls: dict[str, BlockControl] = {}
    starting: dict[str, object] = {}
    start = get_scenario("paper-lugre-62.8-none").with_settings(dt=INTERACTIVE_DT)
    fields: dict[str, dict[str, dict[str, str]]] = {"friction": {}, "compensator": {}}
    for block in block_catalogue():
        role, name = block["role"], block["name"]
        cls = ROLES[role][1].get(name)
        mapping: dict[str, str] = {}
        derived = defaults.default_compensator(name, start) if role == "compensator" else {}
        for parameter in block["parameters"]:
            field_name = parameter["name"]
            if (name, field_name) in _TABLE_FIELDS:
                continue
            kind = _control_kind(cls.model_fields[field_name].annotation)
            if kind is None or (not parameter["required"] and parameter["default"] is None):
                continue
            if role == "friction":
                shared = kind[0] == "number"
                control = field_name if shared else f"{name}_{field_name}"
            else:
                control = _SHARED_COMPENSATOR.get(
                    f"{name}.{field_name}", _SHARED_COMPENSATOR.get(field_name)
                )
                control = control or f"{name}_{field_name}"
            control = control.replace("-", "_")
            mapping[field_name] = control
            if control not in controls:
                what, unit = parameter["description"] or field_name, parameter["unit"]
                if kind[0] in ("numbers", "words"):  # typed as text: the whole description
                    what, unit = cls.model_fields[field_name].description or field_name, ""
                controls[control] = BlockControl(control, f"{field_name}, {what}", unit, *kind)
                value = parameter["default"] if not parameter["required"] else None
                value = derived.get(field_name, value)
                value = tuple(value) if isinstance(value, list) else value
                starting[control] = _STARTING.get(control, value)
        fields[role][name] = mapping
    return controls, starting, fields["friction"], fields["compensator"]


BLOCK_CONTROLS, _BLOCK_STARTING, FRICTION_FIELDS, COMPENSATOR_FIELDS = _block_controls()
"""``BLOCK_CONTROLS``: control name -> :class:`BlockControl`, for every parameter of every
registered friction model and compensator; ``FRICTION_FIELDS`` and
``COMPENSATOR_FIELDS``: block name -> {parameter: control name}."""
for _name, _value in _BLOCK_STARTING.items():
    DEFAULTS.setdefault(_name, _value)
#: The block parameters' controls by role, in the catalogue's order (each once).
FRICTION_CONTROLS = tuple(dict.fromkeys(c for f in FRICTION_FIELDS.values() for c in f.values()))
COMPENSATOR_CONTROLS = tuple(
    dict.fromkeys(c for f in COMPENSATOR_FIELDS.values() for c in f.values())
)


def shown_controls(values: Mapping[str, object]) -> dict[str, bool]:
    """Which of the block controls the page shows for the chosen model and compensator.

    Parameters
    ----------
    values : mapping
        The form's values (``friction_model``, ``compensator``, ``gains_by`` are read).

    Returns
    -------
    dict
        Control name -> shown, for every control that depends on the choices (the
        friction and compensator parameters, the observer's gains and their design).
    """
    model_controls = set(FRICTION_FIELDS[values["friction_model"]].values())
    shown = {name: name in model_controls for name in FRICTION_CONTROLS}
    kind = values["compensator"]
    controls = set(COMPENSATOR_FIELDS[kind].values())
    gains = {"K", "L"} <= controls  # the observer's gains, also from ζ, ωn (62)-(63)
    by_damping = gains and values["gains_by"] == GAINS_BY[1]
    shown.update({name: name in controls for name in COMPENSATOR_CONTROLS})
    shown.update(
        gains_by=gains,
        K="K" in controls and not by_damping,
        L="L" in controls and not by_damping,
        zeta=by_damping,
        observer_wn=by_damping,
        fixed_Fc=kind == "fixed",
        fixed_Fs=kind == "fixed" and values["friction_model"] != "coulomb",
    )
    if kind == "lugre-observer" and not _plant_lugre(values):
        # The observer's own LuGre model: the LuGre controls, shown (see scenario_table).
        shown.update({name: True for name in FRICTION_FIELDS["lugre"].values()})
    dopri5 = values.get("integrator") == "dopri5"
    shown.update(dt=not dopri5, rtol=dopri5, atol=dopri5)
    return shown


def _plant_lugre(values: Mapping[str, object]) -> dict | None:
    """The chosen model's LuGre parameters from the controls (``lugre``, ``elasto-plastic``),
    else None (:func:`frictionlab.sim.defaults.lugre_parameters`)."""
    model = values["friction_model"]
    table = {name: values.get(control) for name, control in FRICTION_FIELDS[model].items()}
    return defaults.lugre_parameters(table)


def _number(value: object) -> object:
    """A control's value as a float where it is one; anything else passes through, so
    that the scenario's own validation names what is wrong with it."""
    if isinstance(value, bool):
        return value
    if isinstance(value, int | float):
        return float(value)
    return value


def _list_value(value: object, kind: str) -> object:
    """A list control's text (``"2e4, 1e4"``) as a list; text that is not a list of
    numbers passes through, so that the scenario's validation names the parameter."""
    if isinstance(value, tuple | list):
        return list(value)
    if not isinstance(value, str):
        return value
    items = [item for item in re.split(r"[,\s]+", value.strip()) if item]
    if kind == "words":
        return items
    try:
        return [float(item) for item in items]
    except ValueError:
        return value


def _block_values(v: Mapping[str, object], fields: Mapping[str, str]) -> dict[str, object]:
    """``{parameter: value}`` of one block from the controls named in ``fields``."""
    table = {}
    for name, control in fields.items():
        kind = BLOCK_CONTROLS[control].kind if control in BLOCK_CONTROLS else "number"
        value = v.get(control)
        if kind in ("numbers", "words"):
            value = _list_value(value, kind)
        elif kind == "choice":  # the choice itself (order = 2, not the float 2.0)
            value = next((c for c in BLOCK_CONTROLS[control].choices if c == value), value)
        table[name] = value
    return table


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
    friction = {"model": model, **_block_values(v, FRICTION_FIELDS.get(model, {}))}
    kind = v["compensator"]
    fields = COMPENSATOR_FIELDS.get(kind, {})
    compensator: dict[str, object] = {"kind": kind, **_block_values(v, fields)}
    if "K" in fields and "L" in fields:
        compensator["K"], compensator["L"] = _observer_gains(v)
    if kind == "fixed":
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
    elif kind == "lugre-observer":
        # The plant's own LuGre parameters where its model declares them (sim.defaults),
        # else the LuGre controls, which the page then shows as the observer's model.
        lugre = {"model": "lugre", **_block_values(v, FRICTION_FIELDS["lugre"])}
        compensator["friction"] = defaults.lugre_parameters(friction) or lugre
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
        "settings": {"t_end": t_end, "dt": v["dt"], "output_rate": rate}
        | {key: v.get(key, DEFAULTS[key]) for key in ("integrator", "rtol", "atol")},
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
    **{f"settings.{key}": key for key in ("integrator", "rtol", "atol")},
    "settings": "t_end",
}
for _model, _fields in FRICTION_FIELDS.items():
    for _name, _control in _fields.items():
        _PATHS[f"friction.{_model}.{_name}"] = _control
        _PATHS[f"compensator.lugre-observer.friction.{_model}.{_name}"] = _control
    if _fields:
        _PATHS[f"friction.{_model}"] = "Fs" if "Fs" in _fields else next(iter(_fields.values()))
for _kind, _fields in COMPENSATOR_FIELDS.items():
    for _name, _control in _fields.items():
        _PATHS.setdefault(f"compensator.{_kind}.{_name}", _control)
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
    """The control of a problem's key path, or of its nearest enclosing table
    (``friction.gms.k.1``, an item of a list, lands at ``gms_k``)."""
    match = _PATH.match(problem)
    if not match:
        return None
    parts = match.group(1).split(".")
    while parts:
        control = _PATHS.get(".".join(parts))
        if control is not None:
            return control
        parts.pop()
    return None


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
    if scenario.settings.integrator == "rk4" and steps > MAX_PAGE_STEPS:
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
        return save_result(result, Path(folder) / "trace.csv").read_bytes()
