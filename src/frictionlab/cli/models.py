"""CLI command ``models``: the catalogue of friction models and compensators."""

from __future__ import annotations

from typing import Annotated

import typer

__all__ = ["register"]


def _default_text(parameter: dict) -> str:
    if parameter["required"]:
        return "required"
    value = parameter["default"]
    if value is None:
        return "none"
    if isinstance(value, dict):
        return ", ".join(f"{k} = {v}" for k, v in value.items())
    return f"{value:g}" if isinstance(value, float) else str(value)


def _print_block(console, block: dict) -> None:
    from rich.markup import escape
    from rich.table import Table

    title = f'{block["key"]} = "{block["name"]}"  ({block["class"].rsplit(".", 1)[-1]})'
    table = Table(title=escape(title), title_justify="left", show_header=True, expand=False)
    for column in ("parameter", "unit", "range", "default", "what"):
        table.add_column(column)
    for p in block["parameters"]:
        number = p["type"] in ("number", "integer")
        unit = p["unit"] or ("–" if number else p["type"])
        limits = p["range"] or ("any" if number else "–")
        cells = (p["name"], unit, limits, _default_text(p), p["description"])
        table.add_row(*(escape(text) for text in cells))
    if not block["parameters"]:
        table.add_row("(none)", "", "", "", "")
    console.print(table)
    console.print(f"  {escape(block['summary'])}", highlight=False)
    console.print(f"  states: {escape(_states_text(block))}", highlight=False)
    if block["exact_stick"]:
        console.print("  exact stick phase: w held at 0 while |u| stays below breakaway")
    if block["role"] == "compensator":
        console.print(f"  {escape(_estimates_text(block))}", highlight=False)
    source = block["source"] or "(no References section)"
    console.print(f"  source: {escape(source)}", highlight=False)
    console.print()


def _estimates_text(block: dict) -> str:
    """What a compensator estimates, from its declared roles and capabilities."""
    roles, caps = set(block["roles"]), block["capabilities"]
    parts = []
    if "estimate" in roles:
        adapting = " (adapting: settling time and overshoot apply)"
        text = "the Coulomb coefficient a_c_hat"
        parts.append(text + adapting if caps["adapts_coulomb"] else text)
    if "velocity" in roles:
        parts.append("the velocity w_hat")
    if caps["friction_state"]:
        parts.append(f"the friction state {caps['friction_state']}")
    return "estimates: " + ("; ".join(parts) if parts else "nothing (a_c_hat and w_hat are n/a)")


def _states_text(block: dict) -> str:
    states = block["states"]
    if states is None:
        return block["states_note"]
    text = ", ".join(f"{s['name']} [{s['unit']}]" for s in states) or "none"
    return f"{text} ({block['states_note']})" if block["states_note"] else text


def register(app: typer.Typer) -> None:
    """Add ``models`` to ``app``."""

    @app.command()
    def models(
        as_json: Annotated[
            bool, typer.Option("--json", help="Print one JSON object instead of tables.")
        ] = False,
    ) -> None:
        """List every friction model and compensator a scenario can name.

        Each by the name its TOML `model =` (friction) or `kind =` (compensator) takes,
        with every parameter's unit, range and default, its states and its source.
        """
        from frictionlab.sim.catalogue import block_catalogue

        blocks = block_catalogue()
        if as_json:
            from frictionlab.cli.simulate import _print_json

            payload = {
                "friction_models": [b for b in blocks if b["role"] == "friction"],
                "compensators": [b for b in blocks if b["role"] == "compensator"],
            }
            _print_json(payload)
            return
        from rich.console import Console
        from rich.markup import escape

        console = Console(width=110, highlight=False)
        for role, heading in (("friction", "Friction models"), ("compensator", "Compensators")):
            console.rule(escape(f"{heading}: the [{role}] table of a scenario file"))
            for block in blocks:
                if block["role"] == role:
                    _print_block(console, block)
