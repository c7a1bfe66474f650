"""What a figure's words say (issue 20, item 6): one unit notation, mathtext instead of raw
TeX, legend entries from what the scenario is. Read from the built Figure objects."""

import ast
import re
from pathlib import Path

import numpy as np

import frictionlab as fl
from frictionlab.analysis import decay_rate_curve, dwell_time_statistics, exponential_bound_tradeoff
from frictionlab.plotting import analysis as stability_figures
from frictionlab.plotting import force_velocity_figure, plot_comparison, presliding_figure
from frictionlab.plotting._style import axis_label, compensation_label

ROOT = Path(__file__).parents[2]
SCENARIO_FILE = ROOT / "scenarios" / "my-axis-stribeck-fixed.toml"
# The one unit notation is the one the user-facing text used most (issue 16, item 7):
# rad/s², N·m, rad·s², kg·m². Its ASCII rival, a caret power after a unit (rad/s^2,
# rad s^2, kg m^2, m/s^2), appears nowhere a user reads: figures, src's strings (CLI
# help, messages, docstrings, declared units), docs, the example scenarios and scripts.
# Exempt: $...$ math (mathtext, MyST), and a line that names UDUNITS (netCDF's ASCII
# spelling, io.units.udunits).
_UNIT = r"(?:rad|m|s|kg|N|Hz|mm|mrad|µrad|µm)"
ASCII_POWER = re.compile(rf"(?<![\w.]){_UNIT}(?:[/ ·*]{_UNIT})*\^-?\d")
# "quantity (unit)": the unit in parentheses at the end, never "[unit]".
UNIT_LABEL = re.compile(r"^.+ \([^()]+\)$")


def _texts(fig):
    """Every text a reader sees: axis labels, titles, legend entries, the suptitle."""
    texts = []
    for ax in fig.axes:
        texts += [ax.get_xlabel(), ax.get_ylabel(), ax.get_title(), ax.get_title("left")]
        legend = ax.get_legend()
        if legend is not None:
            texts += [t.get_text() for t in legend.get_texts()]
    for legend in fig.legends:
        texts += [t.get_text() for t in legend.get_texts()]
    if fig._suptitle is not None:
        texts.append(fig._suptitle.get_text())
    return [t for t in texts if t]


def _outside_math(text):
    """The text with its $...$ (mathtext) segments removed."""
    return re.sub(r"\$[^$]*\$", "", text)


def _stability_figures():
    curve = decay_rate_curve(72.0, 1296.0, np.geomspace(1e-2, 2.0, 6), n_random=0)
    deltas, M = exponential_bound_tradeoff(72.0, 1296.0, n=10)
    # A velocity log with sign changes 0.05 s apart (a 10 Hz sine sampled at 1 kHz).
    t = np.arange(0.0, 1.0, 1e-3)
    stats = dwell_time_statistics(t, np.sin(2 * np.pi * 10 * t), required_dwell_time=0.02)
    return [
        stability_figures.decay_rate_figure(curve),
        stability_figures.exponential_bound_figure(deltas, M, 29.0),
        stability_figures.dwell_time_histogram_figure(stats),
    ]


def test_axis_label_is_the_one_notation():
    assert axis_label("tracking error e", "mrad") == "tracking error e (mrad)"
    assert axis_label("count", "–") == "count (–)"


def test_the_stability_figures_show_no_raw_tex_and_their_mathtext_renders():
    figures = _stability_figures()
    for fig in figures:
        for text in _texts(fig):
            # TeX outside $...$ is printed as typed (the `sup_t ‖e^{A_i t}‖₂` of issue 20).
            assert not re.search(r"[_^{}\\]", _outside_math(text)), text
        fig.canvas.draw()  # a mathtext segment that does not parse raises here
    legend = [t.get_text() for t in figures[1].axes[0].get_legend().get_texts()]
    assert legend[0] == r"$M(\delta) = \sup_t\,\|e^{A_i t}\|_2\,e^{\delta t}$"


def test_every_axis_label_with_a_unit_says_it_in_parentheses(tmp_path):
    figures = _stability_figures()
    result = fl.simulate(fl.get_scenario("paper-coulomb-62.8-adaptive"), t_end=0.05, dt=1e-5)
    figures.append(plot_comparison([result], show_control=True))
    dahl = fl.friction.Dahl(Fc=0.285, sigma0=3.5e4)  # Table 2 level and stiffness
    figures.append(force_velocity_figure({"Dahl": dahl}, samples=101))
    figures.append(presliding_figure({"Dahl": dahl}, sizes=(0.5,), samples=101))
    for fig in figures:
        for ax in fig.axes:
            for label in (ax.get_xlabel(), ax.get_ylabel()):
                if label:
                    assert UNIT_LABEL.match(label), label
                    assert "[" not in label, label
        for text in _texts(fig):
            assert not ASCII_POWER.search(_outside_math(text)), text


def _ascii_powers(text: str, where: str) -> list[str]:
    return [
        f"{where}:{n}: {line.strip()}"
        for n, line in enumerate(text.splitlines(), 1)
        if "UDUNITS" not in line and ASCII_POWER.search(_outside_math(line))
    ]


def test_the_ascii_notation_is_caught_where_it_would_be_written():
    assert ASCII_POWER.search("rad/s^2") and ASCII_POWER.search("itae [rad s^2]")
    assert ASCII_POWER.search("J, kg m^2") and ASCII_POWER.search("m/s^2 between")
    for fine in ("rad/s²", "rad·s²", "kg·m²", "(w/ws)^2", "x**2", "$s^2 + Ks + L$"):
        assert not ASCII_POWER.search(_outside_math(fine)), fine


def test_one_unit_notation_in_the_source_and_the_docs():
    found = []
    for path in sorted((ROOT / "src" / "frictionlab").rglob("*.py")):
        if path.relative_to(ROOT).as_posix() == "src/frictionlab/io/units.py":
            continue  # udunits / from_udunits: the one converter spells UDUNITS by definition
        tree = ast.parse(path.read_text(encoding="utf-8"))
        for node in ast.walk(tree):
            if isinstance(node, ast.Constant) and isinstance(node.value, str):
                found += _ascii_powers(node.value, f"{path.name}@{node.lineno}")
    docs = ROOT / "docs"
    pages = [ROOT / "README.md", *docs.rglob("*.md"), *docs.rglob("*.rst")]
    pages += [*(ROOT / "scenarios").glob("*.toml"), *(ROOT / "examples").rglob("*.py")]
    for path in sorted(pages):
        found += _ascii_powers(path.read_text(encoding="utf-8"), path.name)
    assert found == []
    # The declared units are in it too: every series, metric and block state.
    from frictionlab.sim.catalogue import declared_state_units
    from frictionlab.sim.series import METRIC_UNITS, UNITS

    units = {**UNITS, **METRIC_UNITS, **declared_state_units()}
    assert units["a_c_hat"] == "rad/s²" and units["itae"] == "rad·s²" and units["u"] == "N·m"
    assert [u for u in units.values() if ASCII_POWER.search(u) or " " in u] == []

def test_a_fixed_compensation_is_misidentified_only_when_its_map_differs():
    paper = fl.paper_scenario("lugre-62.8", "fixed")  # Fc 0.299 against the plant's 0.285
    assert compensation_label(paper) == "fixed, misidentified"
    plant = paper.friction
    exact = fl.FixedCompensation(
        friction=fl.StribeckViscous(Fc=plant.Fc, Fs=plant.Fs, ws=plant.ws, Fv=plant.Fv)
    )
    # The LuGre plant's steady state is the static map (77): the same map, exactly.
    assert compensation_label(paper.with_values({"compensator": exact.model_dump()})) == (
        "fixed, exact static map"
    )
    assert compensation_label(fl.paper_scenario("lugre-62.8", "adaptive")) == ("adaptive observer")


def test_a_user_scenario_without_prefilter_lists_no_prefiltered_reference():
    scenario = fl.load_scenario(SCENARIO_FILE)  # Coulomb model on a Stribeck plant, no (73)
    assert scenario.controller.prefilter is False
    fig = plot_comparison([fl.simulate(scenario, t_end=0.1)])
    (legend,) = fig.legends
    names = [t.get_text() for t in legend.get_texts()]
    assert names[0] == "fixed, misidentified"
    assert "reference r" in names
    assert not any("r_f" in name for name in names)
    assert fig.axes[1].get_title("left") == "B: tracking error $e = r - θ$"


def test_a_prefiltered_run_lists_the_prefiltered_reference():
    result = fl.simulate(fl.get_scenario("paper-coulomb-62.8-adaptive"), t_end=0.05, dt=1e-5)
    fig = plot_comparison([result])
    names = [t.get_text() for t in fig.legends[0].get_texts()]
    assert "pre-filtered $r_f$" in names
    assert fig.axes[1].get_title("left") == "B: tracking error $e = r_f - θ$"


def test_no_figure_module_writes_a_bracketed_unit():
    # The figures added with issue 17 (static map, experiments, output error) once wrote
    # "torque [N·m]"; every axis label goes through axis_label, "quantity (unit)".
    package = Path(fl.__file__).parent / "plotting"
    bracketed = re.compile(r"""set_[xy]label\(\s*f?["'][^"']*\[""")
    found = [f"{path.name}:{n}" for path in sorted(package.glob("*.py"))
             for n, line in enumerate(path.read_text(encoding="utf-8").splitlines(), 1)
             if bracketed.search(line)]  # fmt: skip
    assert found == []
