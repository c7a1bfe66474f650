"""The catalogue of blocks a scenario can name: every friction model and compensator.

Built from the registries (:data:`~frictionlab.friction.FRICTION_MODELS`,
:data:`~frictionlab.observers.COMPENSATORS`) and from what each class already declares —
its pydantic fields (description ``"what, unit (range)"``, ``ge``/``gt``/``le``/``lt``
bounds, default), its states (``block_states()``, ``docs/blocks.md``) and the References
section of its docstring — so a newly registered class is listed without an edit here.
``frictionlab models [--json]`` prints it.
"""

from __future__ import annotations

import ast
import dataclasses
import inspect
import math
import textwrap
import types
import typing
from typing import Any

import annotated_types
from pydantic import BaseModel

# The scenario holds every block type a scenario file can name: importing it registers
# them all (the friction and observer packages import their modules).
import frictionlab.sim.scenario  # noqa: F401
from frictionlab._block import capabilities
from frictionlab.friction.models import FRICTION_MODELS
from frictionlab.observers.compensators import COMPENSATORS
from frictionlab.sim.series import compensator_column

__all__ = ["ROLES", "block_catalogue", "declared_state_units", "describe_block",
           "docstring_section"]  # fmt: skip

ROLES = {"friction": ("model", FRICTION_MODELS), "compensator": ("kind", COMPENSATORS)}
"""Role -> (the TOML key that names a block of that role, the registry)."""

_BOUNDS = (
    (annotated_types.Ge, "ge", ">="),
    (annotated_types.Gt, "gt", ">"),
    (annotated_types.Le, "le", "<="),
    (annotated_types.Lt, "lt", "<"),
)


def block_catalogue(roles: tuple[str, ...] = ("friction", "compensator")) -> list[dict]:
    """Every registered block of ``roles``, in registration order, as plain data.

    Parameters
    ----------
    roles : tuple of str
        Keys of :data:`ROLES`: ``"friction"``, ``"compensator"``.

    Returns
    -------
    list of dict
        One :func:`describe_block` dict per registered name, JSON-serialisable (bounds
        may be ``inf``).

    Examples
    --------
    >>> from frictionlab.sim.catalogue import block_catalogue
    >>> lugre = next(b for b in block_catalogue() if b["name"] == "lugre")
    >>> lugre["key"], [p["name"] for p in lugre["parameters"]][:2]
    ('model', ['Fc', 'Fs'])
    """
    blocks = []
    for role in roles:
        _, registry = ROLES[role]
        for name in registry:
            blocks.append(describe_block(role, name, registry.get(name)))
    return blocks


def describe_block(role: str, name: str, cls: type[BaseModel]) -> dict:
    """What a user needs to name and configure one block class in a scenario file.

    Parameters
    ----------
    role : str
        ``"friction"`` or ``"compensator"`` (a key of :data:`ROLES`).
    name : str
        The name it is registered under (the value of ``model =`` or ``kind =``).
    cls : type
        The block's parameter class (a :class:`frictionlab._params.Params` subclass).

    Returns
    -------
    dict
        ``role``, ``key`` (``model`` or ``kind``), ``name``, ``class`` (its qualified
        name), ``summary`` (the docstring's first line), ``parameters`` (one dict per
        field: ``name``, ``type``, ``unit``, ``range`` (text), ``bounds``
        (``{"ge": 0.0}``-style, from the field's metadata), ``required``, ``default``,
        ``description``), ``states`` (``name``, ``unit``, ``description`` each; ``None``
        where the class declares none or they cannot be listed without parameters),
        ``states_vary`` (their number depends on the instance's parameters),
        ``states_note``, ``exact_stick`` (a friction model with a ``stick`` function:
        the velocity is held at zero below breakaway), ``roles`` (the compiled roles it
        defines; a role it lacks is absent), ``capabilities`` (its declared
        :class:`~frictionlab._block.Capabilities` as a dict) and ``source`` (the
        docstring's References section).

    References
    ----------
    ``docs/blocks.md`` (the block contract: ``block_states``); numpydoc's section format.
    """
    key = ROLES[role][0]
    doc = inspect.cleandoc(cls.__doc__ or "")
    parameters = [
        _describe_field(field_name, field)
        for field_name, field in cls.model_fields.items()
        if field_name != key
    ]
    instance = _default_instance(cls)
    states, varies, note = _states(cls, instance)
    return {
        "role": role,
        "key": key,
        "name": name,
        "class": f"{cls.__module__}.{cls.__qualname__}",
        "summary": doc.splitlines()[0] if doc else "",
        "parameters": parameters,
        "states": states,
        "states_vary": varies,
        "states_note": note,
        "exact_stick": _has_stick(cls, instance),
        "roles": sorted(_kernel(cls, instance).roles) if _kernel(cls, instance) else [],
        "capabilities": dataclasses.asdict(capabilities(cls)),
        "source": docstring_section(doc, "References"),
    }


def _describe_field(name: str, field) -> dict:
    type_name = _type_name(field.annotation)
    what, unit, range_text = _split_description(field.description or "")
    if "number" not in type_name and unit:
        # Only numbers carry units: after the last comma of a list of names ("from
        # coulomb, ..., offset") is a word of the text, not a unit.
        what, unit = f"{what}, {unit}", ""
    bounds = {}
    for meta in field.metadata:
        for kind, key, _ in _BOUNDS:
            if isinstance(meta, kind):
                bounds[key] = float(getattr(meta, key))
    if not range_text and bounds:
        range_text = ", ".join(f"{op} {bounds[key]:g}" for _, key, op in _BOUNDS if key in bounds)
    required = field.is_required()
    return {
        "name": name,
        "type": type_name,
        "unit": unit,
        "range": range_text,
        "bounds": bounds,
        "required": required,
        "default": None if required else _plain(field.get_default(call_default_factory=True)),
        "description": what,
    }


def _split_description(text: str) -> tuple[str, str, str]:
    """``"what, unit (range)"`` -> ``(what, unit, range)``; the parts that are absent are ``""``.

    The range is the last parenthesised group when the text ends with it (it may hold
    parentheses itself: ``(> 0: h(w) of (76) must not vanish)``); the unit is what
    follows the last comma before it.
    """
    text = text.strip()
    range_text = ""
    if text.endswith(")"):
        depth = 0
        for i in range(len(text) - 1, -1, -1):
            depth += {")": 1, "(": -1}.get(text[i], 0)
            if depth == 0:
                # A group glued to a word (``g(w)``) is part of the text, not a range.
                if i == 0 or text[i - 1] == " ":
                    range_text, text = text[i + 1 : -1].strip(), text[:i].strip()
                break
    what, comma, unit = text.rpartition(",")
    if not comma:
        return text, "", range_text
    return what.strip(), unit.strip(), range_text


def _type_name(annotation: Any) -> str:
    """A short name of a field's type: ``number``, ``number or none``, ``table: a | b``."""
    if typing.get_origin(annotation) is typing.Annotated:
        return _type_name(typing.get_args(annotation)[0])
    if isinstance(annotation, types.UnionType) or typing.get_origin(annotation) is typing.Union:
        args = typing.get_args(annotation)
        models = [a for a in args if isinstance(a, type) and issubclass(a, BaseModel)]
        if models and len(models) == len(args):
            return "table: " + " | ".join(_tag(m) for m in models)
        return " or ".join(_type_name(a) for a in args)
    if annotation is type(None):
        return "none"
    if isinstance(annotation, type) and issubclass(annotation, BaseModel):
        return f"table: {_tag(annotation)}"
    if typing.get_origin(annotation) is typing.Literal:
        kinds = {type(a) for a in typing.get_args(annotation)}
        if len(kinds) == 1 and kinds <= {int, str, float}:
            return _type_name(kinds.pop())  # the range says which values
        return "one of " + ", ".join(map(repr, typing.get_args(annotation)))
    if typing.get_origin(annotation) is tuple:
        return "list of " + _type_name(typing.get_args(annotation)[0]) + "s"
    names = {float: "number", int: "integer", bool: "boolean", str: "string"}
    return names.get(annotation, getattr(annotation, "__name__", str(annotation)))


def _tag(model: type[BaseModel]) -> str:
    """The discriminator value (``model``/``kind``) a table of this class carries."""
    for key in ("model", "kind"):
        field = model.model_fields.get(key)
        if field is not None and isinstance(field.default, str):
            return field.default
    return model.__name__


def _plain(value: Any) -> Any:
    """A default as JSON-ready data (a model as its dict, a tuple as a list)."""
    if isinstance(value, BaseModel):
        return value.model_dump(mode="json")
    if isinstance(value, tuple | list):
        return [_plain(v) for v in value]
    if isinstance(value, float) and not math.isfinite(value):
        return str(value)
    return value


def _default_instance(cls: type[BaseModel]) -> BaseModel:
    """The class with its defaults; with required fields, built without validation
    (``model_construct``), which is enough for what does not read those fields."""
    try:
        return cls()
    except (ValueError, TypeError):  # required fields (ParameterError is a ValueError)
        return cls.model_construct()


def _kernel(cls: type[BaseModel], instance: BaseModel):
    """The block's :class:`~frictionlab._block.BlockKernel`, or None.

    ``kernel`` is a class attribute, or a property of the instance where the functions
    depend on the parameters (read from the default instance, None if it cannot be).
    """
    kernel = cls.__dict__.get("kernel", getattr(cls, "kernel", None))
    if isinstance(kernel, property):
        try:
            kernel = instance.kernel
        except (AttributeError, TypeError, ValueError, KeyError):
            return None
    return kernel if callable(getattr(kernel, "has", None)) else None


def _has_stick(cls: type[BaseModel], instance: BaseModel) -> bool:
    """Whether the block's kernel has a ``stick`` function (an exact stick phase)."""
    kernel = _kernel(cls, instance)
    return bool(kernel.has("stick")) if kernel is not None else False


def declared_state_units() -> dict[str, str]:
    """Trace column -> unit of every registered block's declared states.

    A friction model's state is its own column (``z``), a compensator's is prefixed
    (:func:`~frictionlab.sim.series.compensator_column`). What a CSV trace, which has no
    units row, reads its state columns' units from (:func:`frictionlab.io.read_trace`);
    a name two blocks declare with different units is left out.
    """
    units: dict[str, str] = {}
    clash: set[str] = set()
    for block in block_catalogue():
        for state in block["states"] or ():
            name = state["name"]
            if block["role"] == "compensator":
                name = compensator_column(name)
            if units.setdefault(name, state["unit"]) != state["unit"]:
                clash.add(name)
    return {name: unit for name, unit in units.items() if name not in clash}


def _states(cls: type[BaseModel], instance: BaseModel) -> tuple[list[dict] | None, bool, str]:
    """``(states, vary, note)`` of a block class, from ``block_states()`` of ``instance``
    (:func:`_default_instance`), which is enough for the many classes whose states do
    not read their parameters. Whether the number of states depends on the instance is
    read from the method's source: it does when the method uses ``self``.
    """
    method = getattr(cls, "block_states", None)
    if method is None:
        return None, False, "declares no block_states()"
    varies = _uses_self(method)
    try:
        states = [
            {"name": s.name, "unit": s.unit, "description": s.description}
            for s in instance.block_states()
        ]
    except (AttributeError, TypeError, ValueError, KeyError):
        what = inspect.cleandoc(method.__doc__ or "").split("\n", 1)[0]
        note = "depend on the parameters" + (f": {what}" if what else "")
        return None, True, note
    if varies:
        return states, True, "their number depends on the parameters; shown for the defaults"
    return states, False, ""


def _uses_self(method) -> bool:
    try:
        source = textwrap.dedent(inspect.getsource(method))
    except (OSError, TypeError):
        return False
    tree = ast.parse(source)
    function = tree.body[0]
    if not isinstance(function, ast.FunctionDef | ast.AsyncFunctionDef) or not function.args.args:
        return False
    me = function.args.args[0].arg
    return any(
        isinstance(node, ast.Name) and node.id == me
        for statement in function.body
        for node in ast.walk(statement)
    )


def docstring_section(doc: str, title: str) -> str:
    """The text of numpydoc section ``title`` of a cleaned docstring, joined into one line.

    Parameters
    ----------
    doc : str
        A docstring after :func:`inspect.cleandoc`.
    title : str
        Section title, e.g. ``"References"``.

    Returns
    -------
    str
        The section's lines, whitespace-collapsed, paragraphs joined by ``" "``; ``""``
        when there is no such section.

    Examples
    --------
    >>> docstring_section("Summary.\\n\\nReferences\\n----------\\nPaper eq. (3).", "References")
    'Paper eq. (3).'
    """
    lines = doc.splitlines()
    for i, line in enumerate(lines[:-1]):
        if line.strip() == title and set(lines[i + 1].strip()) == {"-"}:
            body = []
            for j in range(i + 2, len(lines)):
                following = lines[j + 1].strip() if j + 1 < len(lines) else ""
                if lines[j].strip() and following and set(following) == {"-"}:
                    break  # the next section's title
                body.append(lines[j].strip())
            return " ".join(" ".join(body).split())
    return ""
