"""Base class for validated, immutable parameter objects.

Every parameter object of the package derives from :class:`Params`: it is frozen
(immutable once built), rejects unknown keywords, rejects NaN and infinity, and checks
its ranges where it is built, so a wrong value fails at the line that made it, with
the parameter's name and the allowed range in the message.
"""

from __future__ import annotations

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
            raise ParameterError(format_validation_error(exc, type(self).__name__)) from None

    # This __init__ only rewords BaseModel's errors. The marker tells pydantic so, and
    # nested objects (a Plant inside a Scenario read from TOML) are then validated by
    # pydantic's core directly, which reports the full path of an error (plant.J).
    __init__.__pydantic_base_init__ = True  # type: ignore[attr-defined]


def format_validation_error(exc: ValidationError, owner: str) -> str:
    """Turn a pydantic error into one line per problem: ``owner.field: what is wrong``."""
    lines = []
    for err in exc.errors(include_url=False):
        loc = ".".join(str(part) for part in err["loc"])
        where = f"{owner}.{loc}" if loc else owner
        msg = err["msg"].removeprefix("Value error, ")
        if err["type"] == "extra_forbidden":
            msg = "unknown parameter"
        elif err["type"] == "finite_number":
            msg = "must be a finite number (NaN and infinity are not allowed)"
        got = err.get("input")
        detail = f"{where}: {msg}"
        if err["type"] not in ("missing",) and not isinstance(got, dict):
            detail += f" (got {got!r})"
        lines.append(detail)
    return "; ".join(lines)
