"""``frictionlab models [--json]``: the catalogue of friction models and compensators."""

import json
import subprocess
import sys
from typing import ClassVar, Literal

import pytest
from pydantic import Field
from typer.testing import CliRunner

from frictionlab._block import BlockKernel, State
from frictionlab._params import Params
from frictionlab.cli import app
from frictionlab.friction.models import FRICTION_MODELS, LuGre
from frictionlab.observers.compensators import COMPENSATORS
from frictionlab.sim.catalogue import _split_description, block_catalogue, docstring_section

runner = CliRunner()


def _json() -> dict:
    result = runner.invoke(app, ["models", "--json"])
    assert result.exit_code == 0, result.output
    return json.loads(result.output)


def test_every_registered_name_is_listed_in_both_forms():
    payload = _json()
    assert [b["name"] for b in payload["friction_models"]] == FRICTION_MODELS.names()
    assert [b["name"] for b in payload["compensators"]] == COMPENSATORS.names()
    text = runner.invoke(app, ["models"], terminal_width=200).output
    for name in FRICTION_MODELS:
        assert f'model = "{name}"' in text
    for name in COMPENSATORS:
        assert f'kind = "{name}"' in text


def test_json_gives_units_ranges_defaults_and_sources():
    payload = _json()
    for block in payload["friction_models"] + payload["compensators"]:
        # The package's own blocks name their source (a test may register a toy without).
        if block["class"].startswith("frictionlab."):
            assert block["source"], f"{block['name']}: no References section in its docstring"
        for p in block["parameters"]:
            assert {"unit", "range", "bounds", "default", "required"} <= set(p)
            # A bound in the field's metadata is always shown as a range.
            assert not p["bounds"] or p["range"], (block["name"], p["name"])
    lugre = next(b for b in payload["friction_models"] if b["name"] == "lugre")
    by_name = {p["name"]: p for p in lugre["parameters"]}
    # LuGre (Canudas de Wit et al. 1995, paper (74)-(76)): sigma0 > 0 in N·m/rad, sigma1
    # >= 0 in N·m·s/rad, both required; z0 defaults to 0 rad (the bristles at rest).
    assert by_name["sigma0"]["unit"] == "N·m/rad" and by_name["sigma0"]["bounds"] == {"gt": 0.0}
    assert by_name["sigma1"]["unit"] == "N·m·s/rad" and by_name["sigma1"]["bounds"] == {"ge": 0}
    assert by_name["sigma0"]["required"] and by_name["sigma0"]["default"] is None
    assert by_name["z0"]["default"] == 0.0 and not by_name["z0"]["required"]
    assert "model" not in by_name  # the discriminator is the name, not a parameter
    assert "Canudas de Wit" in lugre["source"]
    # Only the exact-stick model holds the velocity at zero (docs/blocks.md, "Exact stick").
    stick = [b["name"] for b in payload["friction_models"] if b["exact_stick"]]
    assert "coulomb-stick" in stick and "lugre" not in stick and "coulomb" not in stick
    # The paper's observer: K in 1/s and L in 1/s², both > 0 (eqs. (2), (12)).
    adaptive = next(b for b in payload["compensators"] if b["name"] == "adaptive")
    units = {p["name"]: (p["unit"], p["range"]) for p in adaptive["parameters"]}
    assert units["K"] == ("1/s", "> 0") and units["L"] == ("1/s²", "> 0")


def test_states_come_from_block_states():
    for block in block_catalogue():
        cls = (FRICTION_MODELS if block["role"] == "friction" else COMPENSATORS).get(block["name"])
        if not hasattr(cls, "block_states") or block["states"] is None:
            continue
        for state in block["states"]:
            assert state["name"] and state["unit"], (block["name"], state)
    if hasattr(LuGre, "block_states"):
        lugre = next(b for b in block_catalogue() if b["name"] == "lugre")
        # LuGre has one state, the bristle deflection z in rad (paper eq. (74)).
        assert [(s["name"], s["unit"]) for s in lugre["states"]] == [("z", "rad")]
        assert lugre["states_vary"] is False


class _ToyBristles(Params):
    """A toy model with N bristles, registered only by this test.

    Parameters
    ----------
    n : int
        Number of bristles.
    k : float
        Stiffness, N·m/rad.

    References
    ----------
    Nobody (1900), a toy written for this test.
    """

    model: Literal["toy-bristles"] = "toy-bristles"
    n: int = Field(default=3, ge=1, le=20, description="number of bristles, 1 (1 to 20)")
    k: float = Field(gt=0, description="bristle stiffness, N·m/rad (> 0)")
    kernel: ClassVar[BlockKernel] = BlockKernel(module=__name__, functions={"force": "f"})

    def block_states(self) -> tuple[State, ...]:
        return tuple(State(f"z{i}", "rad", f"bristle {i}") for i in range(self.n))


class _ToyGain(Params):
    """A toy compensator registered only by this test.

    References
    ----------
    Nobody (1901).
    """

    kind: Literal["toy-gain"] = "toy-gain"
    g: float = Field(default=2.0, ge=0, le=5, description="gain, 1/s (0 to 5)")

    def block_states(self) -> tuple[State, ...]:
        return (State("q", "rad/s", "toy state"),)


def test_a_class_registered_here_appears_with_no_other_edit(monkeypatch):
    monkeypatch.setitem(FRICTION_MODELS._items, "toy-bristles", _ToyBristles)
    monkeypatch.setitem(COMPENSATORS._items, "toy-gain", _ToyGain)
    payload = _json()
    toy = next(b for b in payload["friction_models"] if b["name"] == "toy-bristles")
    params = {p["name"]: p for p in toy["parameters"]}
    # The field definitions above: n in [1, 20], default 3; k > 0 in N·m/rad, required.
    assert params["n"]["bounds"] == {"ge": 1.0, "le": 20.0} and params["n"]["default"] == 3
    assert params["n"]["type"] == "integer" and params["n"]["range"] == "1 to 20"
    assert params["k"] == {
        "name": "k", "type": "number", "unit": "N·m/rad", "range": "> 0",
        "bounds": {"gt": 0.0}, "required": True, "default": None,
        "description": "bristle stiffness",
    }  # fmt: skip
    # k is required, so the states come from an unvalidated instance with n = 3; their
    # number reads self.n, so it is flagged as depending on the instance.
    assert [s["name"] for s in toy["states"]] == ["z0", "z1", "z2"]
    assert toy["states_vary"] is True and "depends on the parameters" in toy["states_note"]
    assert toy["source"] == "Nobody (1900), a toy written for this test."
    gain = next(b for b in payload["compensators"] if b["name"] == "toy-gain")
    assert gain["states"] == [{"name": "q", "unit": "rad/s", "description": "toy state"}]
    assert gain["states_vary"] is False
    text = runner.invoke(app, ["models"], terminal_width=200).output
    assert 'model = "toy-bristles"' in text and 'kind = "toy-gain"' in text
    assert "z0 [rad], z1 [rad], z2 [rad]" in text


@pytest.mark.parametrize(
    ("text", "parts"),
    [
        # The conventions of the package's fields (frictionlab.friction.models).
        ("Coulomb torque, N·m (>= 0)", ("Coulomb torque", "N·m", ">= 0")),
        (
            "Coulomb torque, N·m (> 0: h(w) of (76) must not vanish)",
            ("Coulomb torque", "N·m", "> 0: h(w) of (76) must not vanish"),
        ),
        (
            "stiction (break-away) torque, N·m (>= Fc)",
            ("stiction (break-away) torque", "N·m", ">= Fc"),
        ),  # noqa: E501
        ("initial velocity estimate, rad/s", ("initial velocity estimate", "rad/s", "")),
        ("gain of g(w) = k|w|^mu (> 0)", ("gain of g(w) = k|w|^mu", "", "> 0")),
        ("gain of g(w)", ("gain of g(w)", "", "")),
        ("", ("", "", "")),
    ],
)
def test_description_is_split_into_what_unit_and_range(text, parts):
    assert _split_description(text) == parts


def test_docstring_section_stops_at_the_next_section():
    doc = "Summary.\n\nReferences\n----------\nA (2000),\n  B.\n\nNotes\n-----\nNot this."
    assert docstring_section(doc, "References") == "A (2000), B."
    assert docstring_section(doc, "Examples") == ""


def test_models_loads_no_kernel_compiler_or_plots():
    probe = (
        "import sys, json\nfrom frictionlab.cli import app\n"
        "try:\n    app(['models', '--json'], prog_name='frictionlab')\n"
        "except SystemExit:\n    pass\nprint(json.dumps(sorted(sys.modules)))"
    )
    out = subprocess.run(
        [sys.executable, "-c", probe], capture_output=True, text=True, check=True
    ).stdout
    loaded = set(json.loads(out.splitlines()[-1]))
    assert not loaded & {"numba", "matplotlib", "scipy", "xarray", "pandas"}


def test_only_numbers_have_a_unit_column_entry():
    # Issue 20: after the last comma of "from coulomb, ..., offset" came out as the unit of
    # `terms`, and `order` (Literal[1, 2]) showed its Python type.
    blocks = {b["name"]: b for b in _json()["compensators"]}
    params = {p["name"]: p for p in blocks["multi-parameter"]["parameters"]}
    assert params["terms"]["unit"] == "" and params["terms"]["description"].endswith(
        "viscous, offset"
    )
    dob = {p["name"]: p for p in blocks["dob"]["parameters"]}
    assert dob["order"]["type"] == "integer" and dob["order"]["range"] == "1 or 2"
    table = runner.invoke(app, ["models"]).output
    row = next(line for line in table.splitlines() if line.startswith("│ order"))
    assert [cell.strip() for cell in row.split("│")[1:4]] == ["order", "–", "1 or 2"]
    assert "Literal" not in table
