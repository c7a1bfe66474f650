"""The tuning page: Panel controls, Bokeh plots, one simulation per change.

Each browser session gets its own :class:`TuningPage`. A change of any control
validates the whole form (:func:`frictionlab.app.form.check_form`), shows each error
next to its control, and, when the form is valid, runs :func:`frictionlab.simulate` at
the page's step and replaces the plots' data. Nothing a control can hold stops the page:
a failed run is reported in the status line and the last good plots stay.
"""

from __future__ import annotations

import functools
import html
import io
import logging
import time
import traceback
from collections.abc import Callable

import numpy as np
import panel as pn
from bokeh.models import ColumnDataSource, Range1d
from bokeh.plotting import figure

from frictionlab.app.form import (
    BLOCK_CONTROLS,
    COMPENSATOR_CONTROLS,
    COMPENSATOR_FIELDS,
    DEFAULTS,
    FRICTION_CONTROLS,
    FRICTION_FIELDS,
    GAINS_BY,
    PAPER_DT,
    STEP_CHOICES,
    FormCheck,
    check_form,
    scenario_toml,
    shown_controls,
    trace_csv,
)
from frictionlab.plotting._style import angle_unit, axis_label
from frictionlab.sim.engine import SimulationError, simulate
from frictionlab.sim.result import SimulationResult
from frictionlab.sim.scenario import INTEGRATORS, Scenario

__all__ = ["TuningPage", "serve", "warm_kernel"]

log = logging.getLogger("frictionlab.app")

# (label, unit) of the numeric controls; sliders for the tuning gains, boxes for the rest.
_NUMBERS = {
    "J": ("J, inertia", "kg·m²"),
    "Fc": ("Fc, Coulomb torque", "N·m"),
    "Fs": ("Fs, stiction torque", "N·m"),
    "ws": ("ws, Stribeck velocity", "rad/s"),
    "Fv": ("Fv, viscous coefficient", "N·m·s/rad"),
    "sigma0": ("σ0, bristle stiffness", "N·m/rad"),
    "sigma1": ("σ1, bristle damping", "N·m·s/rad"),
    "fixed_Fc": ("F̂c of the fixed model", "N·m"),
    "fixed_Fs": ("F̂s of the fixed model", "N·m"),
    "fp_k": ("k of g(w) = k|w|^μ", "rad/s²"),
    "fp_mu": ("μ of g(w) = k|w|^μ", "1"),
    "amplitude": ("square-wave amplitude", "rad"),
    "frequency": ("square-wave frequency", "Hz"),
    "t_end": ("simulated time", "s"),
    "rtol": ("dopri5 relative tolerance", "1"),
    "atol": ("dopri5 absolute tolerance", "state units"),
}
_SLIDERS = {
    "pid_wn": ("PID ωn, ITAE (72)", "rad/s", 5.0, 400.0, 0.1),
    "K": ("observer K (2)", "1/s", 1.0, 400.0, 1.0),
    "L": ("observer L (12)", "1/s²", 10.0, 20000.0, 1.0),
    "zeta": ("observer ζ (63)", "1", 0.1, 3.0, 0.05),
    "observer_wn": ("observer ωn (62)", "rad/s", 2.0, 200.0, 0.5),
}


@functools.lru_cache(maxsize=32)
def _run(scenario: Scenario) -> tuple[SimulationResult, float]:
    """``simulate(scenario)`` and its wall time, s. Results are immutable, so the recent
    ones are shared by every session (going back to a setting costs no run)."""
    start = time.perf_counter()
    result = simulate(scenario)
    return result, time.perf_counter() - start


def warm_kernel() -> None:
    """Load (or compile, the first time: about 10 s) the simulation kernel, and run the
    page's starting set-up (the paper's LuGre case) once for every session to share."""
    scenario = check_form(DEFAULTS).scenario
    simulate(scenario, t_end=1e-3, dt=1e-5)
    _run(scenario)


class TuningPage:
    """One session's page: controls, error notes, plots, status and export buttons."""

    def __init__(self) -> None:
        self.widgets: dict[str, pn.widgets.Widget] = {}
        self.notes: dict[str, pn.pane.HTML] = {}
        self.result: SimulationResult | None = None
        self.check: FormCheck | None = None
        self.runs = 0
        self._make_controls()
        self._rows = {name: self._row(name) for name in self.widgets}
        self.status = pn.pane.HTML("", css_classes=["fl-status"], sizing_mode="stretch_width")
        self.general_error = self._note("")
        self.source = ColumnDataSource(
            {k: np.zeros(0) for k in ("t", "r_f", "theta", "e", "a_c_hat", "target")},
            name="trace",
        )
        self.figures = self._make_figures()
        self.toml_button = pn.widgets.FileDownload(
            callback=self._toml_file, filename="frictionlab-app.toml",
            label="Export scenario (TOML)", button_type="primary", css_classes=["fl-toml"],
        )  # fmt: skip
        self.csv_button = pn.widgets.FileDownload(
            callback=self._csv_file, filename="trace.csv", label="Export traces (CSV)",
            css_classes=["fl-csv"],
        )  # fmt: skip
        for widget in self.widgets.values():
            widget.param.watch(self._changed, "value")
        # A slider moves its box when released (value_throttled), not at every pixel of a
        # drag; a typed value within the slider's range moves the slider.
        for name, slider in self.sliders.items():
            slider.param.watch(functools.partial(self._slid, name), "value_throttled")
            self.widgets[name].param.watch(functools.partial(self._typed, name), "value")
        self.update()

    # -- controls ---------------------------------------------------------------------
    def _note(self, name: str) -> pn.pane.HTML:
        css = ["fl-error"] + ([f"fl-error-{name}"] if name else [])
        return pn.pane.HTML(
            "", css_classes=css, visible=False, styles={"color": "#b00020"}, margin=(0, 10)
        )

    def _make_controls(self) -> None:
        w = self.widgets
        for name, (label, unit) in _NUMBERS.items():
            w[name] = pn.widgets.FloatInput(name=f"{label} ({unit})", value=DEFAULTS[name])
        # A slider and a number box per gain (Panel's EditableFloatSlider does the same at
        # several times the cost of building a session). The box holds the value, so a
        # typed value may leave the slider's range and get its error.
        self.sliders: dict[str, pn.widgets.FloatSlider] = {}
        for name, (label, unit, lo, hi, step) in _SLIDERS.items():
            self.sliders[name] = pn.widgets.FloatSlider(
                name=f"{label}, {unit}", start=lo, end=hi, step=step, value=DEFAULTS[name],
                show_value=False, width=210, margin=(5, 5, 5, 10),
            )  # fmt: skip
            w[name] = pn.widgets.FloatInput(value=DEFAULTS[name], width=90, margin=(18, 5, 5, 0))
        # Every other parameter of the registered blocks (frictionlab.app.form.BLOCK_CONTROLS).
        for name, control in BLOCK_CONTROLS.items():
            if name in w:
                continue
            label = f"{control.label} ({control.unit})" if control.unit else control.label
            value = DEFAULTS[name]
            if control.kind == "choice":
                w[name] = pn.widgets.Select(name=label, options=list(control.choices), value=value)
            elif control.kind in ("numbers", "words"):
                w[name] = pn.widgets.TextInput(name=label, value=", ".join(f"{x}" for x in value))
            else:
                w[name] = pn.widgets.FloatInput(name=label, value=value)
        # The whole catalogue, read from the registries (frictionlab models lists it).
        w["friction_model"] = pn.widgets.Select(
            name="friction model", options=list(FRICTION_FIELDS), value=DEFAULTS["friction_model"]
        )
        w["prefilter"] = pn.widgets.Checkbox(name="pre-filter (73)", value=DEFAULTS["prefilter"])
        w["compensator"] = pn.widgets.Select(
            name="compensation", options=list(COMPENSATOR_FIELDS), value=DEFAULTS["compensator"]
        )
        w["gains_by"] = pn.widgets.RadioButtonGroup(
            name="observer gains from", options=list(GAINS_BY), value=DEFAULTS["gains_by"]
        )
        w["integrator"] = pn.widgets.Select(
            name="integrator", options=list(INTEGRATORS), value=DEFAULTS["integrator"]
        )
        w["dt"] = pn.widgets.Select(
            name="RK4 step dt (s)",
            options={f"{dt:g} s": dt for dt in STEP_CHOICES},
            value=DEFAULTS["dt"],
        )
        for name in w:
            self.notes[name] = self._note(name)

    def _row(self, name: str) -> pn.Column:
        control = self.widgets[name]
        if name in self.sliders:
            control = pn.Row(self.sliders[name], control, margin=0)
        return pn.Column(control, self.notes[name], margin=0, css_classes=[f"fl-{name}"])

    def _slid(self, name: str, event: object) -> None:
        self.widgets[name].value = self.sliders[name].value_throttled

    def _typed(self, name: str, event: object) -> None:
        slider, value = self.sliders[name], self.widgets[name].value
        if isinstance(value, int | float) and slider.start <= value <= slider.end:
            if slider.value != value:
                slider.value = value

    def _layout_visibility(self) -> None:
        """Show the controls that the chosen model and compensator use."""
        shown = shown_controls(self.values())
        for name, visible in shown.items():
            self._rows[name].visible = visible

    def values(self) -> dict[str, object]:
        """The controls' current values, keyed as :data:`frictionlab.app.form.DEFAULTS`."""
        return {name: widget.value for name, widget in self.widgets.items()}

    # -- plots ------------------------------------------------------------------------
    def _make_figures(self) -> list:
        common = {"height": 230, "sizing_mode": "stretch_width", "tools": "pan,box_zoom,reset"}
        shared = Range1d(0.0, float(DEFAULTS["t_end"]))  # one time axis for the three plots
        # Position and error in one unit, the figures' (plotting._style.angle_unit), set
        # with the data; mrad for the starting set-up's ±20 mrad.
        pos = figure(title="Position", y_axis_label=axis_label("position θ", "mrad"),
                     name="position", x_range=shared, **common)  # fmt: skip
        pos.line("t", "r_f", source=self.source, color="#999999", legend_label="r_f (73)")
        pos.line("t", "theta", source=self.source, color="#0072B2", legend_label="θ")
        err = figure(title="Tracking error e = r_f − θ",
                     y_axis_label=axis_label("tracking error e", "mrad"), name="error",
                     x_range=shared, **common)  # fmt: skip
        err.line("t", "e", source=self.source, color="#D55E00")
        est = figure(title="Coulomb coefficient estimate â_c",
                     y_axis_label=axis_label("â_c", "rad/s²"),
                     x_axis_label=axis_label("time t", "s"), name="estimate", x_range=shared,
                     **common)  # fmt: skip
        est.line("t", "target", source=self.source, color="#555555", line_dash="dashed",
                 legend_label="plant Fc/J")  # fmt: skip
        est.line("t", "a_c_hat", source=self.source, color="#009E73", legend_label="â_c")
        for fig in (pos, est):
            fig.legend.location = "bottom_right"
            fig.legend.label_text_font_size = "8pt"
        return [pos, err, est]

    # -- running ----------------------------------------------------------------------
    def _changed(self, event: object) -> None:
        self.update()

    def update(self) -> None:
        """Validate, simulate, redraw; never raises (the page must stay usable)."""
        try:
            self._layout_visibility()
            self._update()
        except Exception as exc:  # noqa: BLE001 — the page reports and lives on
            log.error("tuning page: %s", traceback.format_exc())
            self._set_status(f"internal error: {type(exc).__name__}: {exc}", error=True)

    def _update(self) -> None:
        check = check_form(self.values())
        self.check = check
        for name, note in self.notes.items():
            message = check.errors.get(name)
            shown = html.escape(message, quote=False) if message else ""
            note.object = f"<div class='fl-message'>{shown}</div>" if message else ""
            note.visible = bool(message)
        general = check.errors.get("")
        self.general_error.object = (
            f"<div class='fl-message'>{html.escape(general, quote=False)}</div>" if general else ""
        )
        self.general_error.visible = bool(general)
        self.toml_button.disabled = check.scenario is None
        if check.scenario is None:
            self._set_status("not simulated: correct the values marked in red", error=True)
            return
        scenario = check.scenario
        hits = _run.cache_info().hits
        try:
            result, seconds = _run(scenario)
        except SimulationError as exc:
            self._set_status(f"simulation failed: {exc}", error=True)
            return
        took = f"in {seconds:.2f} s"
        if _run.cache_info().hits > hits:
            took += " (an earlier run of this set-up)"
        self.result = result
        self.runs += 1
        s = result.series
        target = np.full(len(s["t"]), scenario.coulomb_target)
        scale, unit = angle_unit(s["r"], s["theta"])
        self.source.data = {
            "t": np.asarray(s["t"]),
            "r_f": scale * np.asarray(s["r_f"]),
            "theta": scale * np.asarray(s["theta"]),
            "e": scale * np.asarray(s["e"]),
            "a_c_hat": np.asarray(s["a_c_hat"]),
            "target": target,
        }
        self._label_angles(unit, prefiltered=scenario.controller.prefilter)
        self.source.tags = [f"run-{self.runs}"]  # which run the plots show (for tests)
        self.figures[0].x_range.end = scenario.settings.t_end
        self.csv_button.disabled = False
        m = result.metrics
        final = "n/a" if m.final_a_c_hat is None else f"{m.final_a_c_hat:.6g} rad/s²"
        settings = scenario.settings
        step = (
            f"dopri5, rtol = {settings.rtol:g}, atol = {settings.atol:g}"
            if settings.integrator == "dopri5"
            else f"RK4 step dt = {settings.dt:g} s (the paper's: {PAPER_DT:g} s)"
        )
        self._set_status(
            f"run {self.runs}: {step}, "
            f"{scenario.settings.t_end:g} s simulated {took}. "
            f"ITAE = <span class='fl-itae'>{m.itae:.9e}</span> rad·s², "
            f"max |e| = {1e3 * m.max_abs_error:.4g} mrad, final â_c = {final} "
            f"(plant Fc/J = {scenario.coulomb_target:.6g} rad/s²)."
        )

    def _label_angles(self, unit: str, *, prefiltered: bool) -> None:
        """Name the unit of position and error, and the reference the PID tracks."""
        pos, err, _ = self.figures
        pos.yaxis.axis_label = axis_label("position θ", unit)
        err.yaxis.axis_label = axis_label("tracking error e", unit)
        # Without the pre-filter (73) the trace's r_f is r itself.
        reference = "r_f (73)" if prefiltered else "r (no pre-filter)"
        pos.legend.items[0].label = {"value": reference}
        err.title.text = "Tracking error e = " + ("r_f" if prefiltered else "r") + " − θ"

    def _set_status(self, text: str, *, error: bool = False) -> None:
        colour = "#b00020" if error else "#222222"
        body = html.escape(text, quote=False) if error else text
        self.status.object = (
            f"<div class='fl-status-text' style='color:{colour}' data-runs='{self.runs}'>"
            f"{body}</div>"
        )

    # -- exports ----------------------------------------------------------------------
    def _toml_file(self) -> io.BytesIO:
        check = self.check
        if check is None or check.table is None:  # the button is disabled then
            return io.BytesIO(b"")
        return io.BytesIO(scenario_toml(check.table).encode("utf-8"))

    def _csv_file(self) -> io.BytesIO:
        return io.BytesIO(trace_csv(self.result) if self.result is not None else b"")

    # -- page -------------------------------------------------------------------------
    def view(self) -> pn.viewable.Viewable:
        """The page's layout."""
        r = self._rows
        sections = [
            ("Plant", ["J"]),
            ("Friction", ["friction_model", *FRICTION_CONTROLS]),
            ("Controller", ["pid_wn", "prefilter"]),
            (
                "Compensation",
                [
                    "compensator",
                    "gains_by",
                    "K",
                    "L",
                    "zeta",
                    "observer_wn",
                    "fixed_Fc",
                    "fixed_Fs",
                    *[n for n in COMPENSATOR_CONTROLS if n not in ("K", "L")],
                ],
            ),  # fmt: skip
            (
                "Reference and run",
                ["amplitude", "frequency", "t_end", "integrator", "dt", "rtol", "atol"],
            ),
        ]
        controls = pn.Column(
            *[pn.Card(*[r[n] for n in names], title=title, collapsible=False, width=330)
              for title, names in sections],
            width=350,
        )  # fmt: skip
        self._layout_visibility()
        plots = pn.Column(
            pn.pane.Markdown(
                "## frictionlab tuning page\nThe paper's adaptive Coulomb-friction observer "
                "(2), (3), (12) in the closed loop; every change reruns the compiled RK4 "
                "simulator at the step shown below."
            ),
            self.status,
            self.general_error,
            *[pn.pane.Bokeh(fig, sizing_mode="stretch_width") for fig in self.figures],
            pn.Row(self.toml_button, self.csv_button),
            sizing_mode="stretch_width",
        )
        return pn.Row(controls, plots, sizing_mode="stretch_width")


def _session() -> pn.viewable.Viewable:
    return TuningPage().view()


def serve(port: int = 5006, *, open_browser: bool = True, ready: Callable | None = None) -> None:
    """Serve the tuning page on ``http://127.0.0.1:PORT/`` until interrupted.

    Parameters
    ----------
    port : int
        TCP port on the loopback interface (the page is not reachable from other hosts).
    open_browser : bool
        Open the page in the default browser.
    ready : callable, optional
        Called with the URL once the kernel is warm and the server listens.
    """
    warm_kernel()
    origins = [f"127.0.0.1:{port}", f"localhost:{port}"]
    server = pn.serve(
        {"/": _session}, port=port, address="127.0.0.1", websocket_origin=origins,
        show=open_browser, start=False, title="frictionlab tuning page", verbose=False,
    )  # fmt: skip
    server.start()
    if ready is not None:
        ready(f"http://127.0.0.1:{port}/")
    server.io_loop.start()
