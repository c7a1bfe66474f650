"""Base class for validated, immutable parameter objects.

Every parameter object of the package derives from :class:`Params`: it is frozen
(immutable once built), rejects unknown keywords, rejects NaN and infinity, and checks
its ranges where it is built, so a wrong value fails at the line that made it, with
the parameter's name and the allowed range in the message.
"""

from __future__ import annotations

import functools
import types
import typing

import numpy as np
from pydantic import BaseModel, ConfigDict, ValidationError, model_validator

from frictionlab.errors import MAX_ECHO, ParameterError, bounded_repr

__all__ = ["MAX_ECHO", "Params", "ParameterError", "bounded_repr", "format_validation_error"]

MAX_PROBLEMS = 10
"""Most problems listed in one error message (the count of the others follows)."""


def _join_problems(lines: list[str]) -> str:
    """``"; "``-joined problems, at most :data:`MAX_PROBLEMS` of them and the count of the rest."""
    shown = lines[:MAX_PROBLEMS]
    if len(lines) > MAX_PROBLEMS:
        shown.append(f"and {len(lines) - MAX_PROBLEMS} more problems")
    return "; ".join(shown)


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

    @model_validator(mode="before")
    @classmethod
    def _no_silent_conversion(cls, data: object) -> object:
        """Refuse what pydantic would quietly convert: ``true`` or ``"0.6"`` for a number,
        ``1`` or ``"no"`` for a switch. A number may be any real (int, float, numpy scalar).

        (A model validator, not a field validator on ``"*"``: pydantic allows no before
        validator on the discriminator fields ``model`` and ``kind``.)
        """
        if not isinstance(data, dict):
            return data
        problems = []
        kinds = _field_kinds(cls)
        for name, value in data.items():
            kind = kinds.get(name) if isinstance(name, str) else None
            if kind is None:
                continue
            if kind == "number":
                if type(value) is not float and value is not None:  # the common cases
                    problems += _not_a_number(name, value)
            elif kind == "numbers" and isinstance(value, np.ndarray):
                if value.dtype.kind not in "iuf":
                    problems.append((name, value, f"must be numbers, not {value.dtype} values"))
            elif kind == "numbers" and isinstance(value, list | tuple):
                # The types once, in C (a sampled reference may hold a million numbers);
                # item by item only where one is not a plain float or int.
                if not set(map(type, value)) <= {float, int}:
                    for item in value:
                        problems += _not_a_number(name, item)
            elif kind == "bool" and not isinstance(value, bool | np.bool_):
                problems.append((name, value, f"must be true or false, not {_kind_of(value)}"))
        if problems:
            raise _FieldError(problems)
        return data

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
        parts = [owner] if owner else []
        parts += [str(part) for part in err["loc"]]
        cause = (err.get("ctx") or {}).get("error")
        if isinstance(cause, _FieldError):  # fields' errors, raised by a model validator
            for name, got, why in cause.problems:
                lines.append(f"{'.'.join([*parts, name])}: {why} (got {bounded_repr(got)})")
            continue
        msg = err["msg"].removeprefix("Value error, ")
        got = err.get("input")
        where = ".".join(parts)
        if err["type"] == "extra_forbidden":
            msg = "unknown parameter"
            allowed = _allowed_keys(model, err["loc"][:-1]) if model is not None else None
            if allowed:
                msg += "; allowed: " + ", ".join(allowed)
        elif err["type"] == "finite_number":
            msg = "must be a finite number (NaN and infinity are not allowed)"
        elif err["type"] == "union_tag_invalid":
            # pydantic's own words, with the tag bounded as every echoed value is.
            ctx = err.get("ctx") or {}
            msg = (
                f"Input tag {bounded_repr(str(ctx.get('tag')))} found using "
                f"{ctx.get('discriminator')} does not match any of the expected tags: "
                f"{ctx.get('expected_tags')}"
            )
        detail = f"{where}: {msg}" if where else msg
        if err["type"] not in ("missing",) and not isinstance(got, dict):
            detail += f" (got {bounded_repr(got)})"
        lines.append(detail)
    return _join_problems(lines)


@functools.cache
def _field_kinds(cls: type[BaseModel]) -> dict[str, str]:
    """Field name to :func:`_value_kind` for the fields of ``cls`` that have one.

    Cached per class (its fields are fixed when it is made): asked field by field, it
    was a quarter of a sweep's validation time (1,000 scenarios,
    ``benchmarks/bench_sweep.py``).
    """
    kinds = {name: _value_kind(field.annotation) for name, field in cls.model_fields.items()}
    return {name: kind for name, kind in kinds.items() if kind is not None}


def _value_kind(annotation: object) -> str | None:
    """``"number"``, ``"numbers"`` (a tuple of numbers), ``"bool"`` or None for others."""
    args = [a for a in typing.get_args(annotation) if a is not type(None)]
    if isinstance(annotation, types.UnionType) or typing.get_origin(annotation) is typing.Union:
        return _value_kind(args[0]) if len(args) == 1 else None
    if annotation is bool:
        return "bool"
    if annotation in (float, int):
        return "number"
    if typing.get_origin(annotation) is tuple and args and args[0] in (float, int):
        return "numbers"
    return None


def _kind_of(value: object) -> str:
    if isinstance(value, bool | np.bool_):
        return "a boolean"
    if isinstance(value, str | bytes):
        return "a string"
    name = type(value).__name__
    return f"{'an' if name[0] in 'aeiou' else 'a'} {name}"


def _not_a_number(name: str, value: object) -> list[tuple[str, object, str]]:
    """``[(name, value, why)]`` when ``value`` is a boolean or a string, else ``[]``."""
    if isinstance(value, bool | np.bool_ | str | bytes):
        return [(name, value, f"must be a number, not {_kind_of(value)}")]
    return []


class _FieldError(ValueError):
    """Wrong values of fields, ``[(name, value, why)]``, raised by a model validator
    (where pydantic's location is the model, not the field)."""

    def __init__(self, problems: list[tuple[str, object, str]]) -> None:
        super().__init__("; ".join(f"{name}: {why}" for name, _, why in problems))
        self.problems = problems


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
