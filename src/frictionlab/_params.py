"""Base class for validated, immutable parameter objects.

Every parameter object of the package derives from :class:`Params`: it is frozen
(immutable once built), rejects unknown keywords, rejects NaN and infinity, and checks
its ranges where it is built, so a wrong value fails at the line that made it, with
the parameter's name and the allowed range in the message.
"""

from __future__ import annotations

import types
import typing

from pydantic import BaseModel, ConfigDict, ValidationError

__all__ = ["Params", "ParameterError", "format_validation_error"]


class ParameterError(ValueError):
    """A parameter is out of its allowed range, of the wrong type, or unknown."""


class Params(BaseModel):
    """Frozen, validated parameter object (SI units; see each field's description)."""

    model_config = ConfigDict(
        frozen=True,
        extra="forbid",
        allow_inf_nan=False,
        validate_default=True,
        populate_by_name=False,
    )

    def __init__(self, **data: object) -> None:
        try:
            super().__init__(**data)
        except ValidationError as exc:
            raise ParameterError(
                format_validation_error(exc, type(self).__name__, type(self))
            ) from None

    # This __init__ only rewords BaseModel's errors. The marker tells pydantic so, and
    # nested objects (a Plant inside a Scenario read from TOML) are then validated by
    # pydantic's core directly, which reports the full path of an error (plant.J).
    __init__.__pydantic_base_init__ = True  # type: ignore[attr-defined]


def format_validation_error(
    exc: ValidationError, owner: str, model: type[BaseModel] | None = None
) -> str:
    """Turn a pydantic error into one line per problem: ``owner.field: what is wrong``.

    ``model`` is the class that was validated; with it, an unknown key's message lists
    the keys allowed at that place (``plant.mass: unknown parameter; allowed: J``).
    """
    lines = []
    for err in exc.errors(include_url=False):
        loc = ".".join(str(part) for part in err["loc"])
        where = f"{owner}.{loc}" if loc else owner
        msg = err["msg"].removeprefix("Value error, ")
        if err["type"] == "extra_forbidden":
            msg = "unknown parameter"
            allowed = _allowed_keys(model, err["loc"][:-1]) if model is not None else None
            if allowed:
                msg += "; allowed: " + ", ".join(allowed)
        elif err["type"] == "finite_number":
            msg = "must be a finite number (NaN and infinity are not allowed)"
        got = err.get("input")
        detail = f"{where}: {msg}"
        if err["type"] not in ("missing",) and not isinstance(got, dict):
            detail += f" (got {got!r})"
        lines.append(detail)
    return "; ".join(lines)


def _models_in(annotation: object) -> list[type[BaseModel]]:
    """The model classes an annotation can hold (through Annotated, unions, containers)."""
    if isinstance(annotation, type) and issubclass(annotation, BaseModel):
        return [annotation]
    found: list[type[BaseModel]] = []
    if typing.get_origin(annotation) is not None or isinstance(annotation, types.UnionType):
        for arg in typing.get_args(annotation):
            found.extend(_models_in(arg))
    return found


def _allowed_keys(model: type[BaseModel], path: tuple) -> list[str] | None:
    """The field names of the model at ``path`` inside ``model``; None if not one model.

    ``path`` is a pydantic error location without its last part: field names, and the
    tags of discriminated unions (``friction.lugre``) that pick one member.
    """
    candidates = [model]
    for part in path:
        fields = [c for c in candidates if part in c.model_fields]
        if fields:
            candidates = _models_in(fields[0].model_fields[part].annotation)
            continue
        tagged = [
            c
            for c in candidates
            if any(f.default == part for f in c.model_fields.values() if not f.is_required())
        ]
        if len(tagged) != 1:
            return None
        candidates = tagged
    if len(candidates) != 1:
        return None
    return list(candidates[0].model_fields)
