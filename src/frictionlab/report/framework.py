"""One claim framework for the paper's claims and those beyond it.

A claim is a declaration (:class:`ClaimSpec`): the statement it checks, its figure, its
thresholds (chosen before looking at verdicts), the criterion sentence written from
them, and a ``decide`` function that measures the quantities on a
:class:`~frictionlab.report.context.ClaimContext` and returns a :class:`Decision` — a
short table of rows (quantity with its unit, value, criterion, met) and one sentence of
conclusion drawn from it. :meth:`ClaimSpec.evaluate` turns a declaration into a
:class:`Claim`, which the report renders as that table and sentence.

Degenerate input is an error, never a verdict: :func:`finite` and :func:`undecidable`
raise :class:`~frictionlab.errors.ParameterError` naming the claim and the measure, so
that a broken run cannot read as "supported" (nor as "not supported").
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

from frictionlab.errors import ParameterError

if TYPE_CHECKING:
    from frictionlab.report.context import ClaimContext

__all__ = [
    "NOT_SUPPORTED",
    "PARTLY",
    "SUPPORTED",
    "Claim",
    "ClaimSpec",
    "Decision",
    "Row",
    "evaluate_specs",
    "finite",
    "mrad",
    "span",
    "times",
    "undecidable",
    "verdict_all_or_one_short",
    "verdict_both",
]

SUPPORTED = "supported"
PARTLY = "partly supported"
NOT_SUPPORTED = "not supported"


@dataclass(frozen=True)
class Row:
    """One measured quantity of a claim's table.

    Attributes
    ----------
    quantity : str
        What is measured, with its unit or "ratio" in words ("ITAE, fixed / none").
    value : str
        The measured value, formatted with its unit.
    criterion : str
        What it is compared with ("> 2"), empty for a quantity reported beside the
        verdict.
    met : bool or None
        Whether the criterion holds; None where the row is not part of the verdict.
    """

    quantity: str
    value: str
    criterion: str = ""
    met: bool | None = None

    def __post_init__(self) -> None:
        # A numpy comparison gives numpy.bool_, which JSON does not take: a plain bool.
        if self.met is not None:
            object.__setattr__(self, "met", bool(self.met))


@dataclass(frozen=True)
class Decision:
    """What a claim's ``decide`` returns: its table, verdict, conclusion and numbers."""

    rows: list[Row]
    verdict: str
    conclusion: str
    numbers: dict = field(default_factory=dict)
    caveat: str = ""


@dataclass(frozen=True)
class Claim:
    """A claim and what this reproduction's numbers say about it.

    Attributes
    ----------
    key : str
        Short identifier.
    figure : str
        The figure the claim refers to.
    paper : str
        The statement checked (the paper's, paraphrased, with where it stands; or, for a
        claim beyond the paper, the question).
    criterion : str
        The quantitative criterion, in words, written from the thresholds used.
    verdict : str
        ``"supported"``, ``"partly supported"`` or ``"not supported"``.
    rows : list of Row
        The table: each measured quantity, its value and criterion.
    conclusion : str
        One sentence drawn from the table.
    numbers : dict
        The numbers, machine-readable (SI units, rad, s, 1/s; ratios plain).
    caveat : str
        What the verdict stands on that is fragile, in a few words, shown with the
        verdict wherever it is shown ("" where nothing is).
    """

    key: str
    figure: str
    paper: str
    criterion: str
    verdict: str
    rows: list[Row]
    conclusion: str
    numbers: dict[str, float | list[float] | bool] = field(default_factory=dict)
    caveat: str = ""

    @property
    def evidence(self) -> str:
        """The table and the conclusion as one text ("quantity: value; …. conclusion")."""
        table = "; ".join(f"{r.quantity}: {r.value}" for r in self.rows)
        return f"{table}. {self.conclusion}" if table else self.conclusion


@dataclass(frozen=True)
class ClaimSpec:
    """The declaration of a claim.

    Attributes
    ----------
    key, figure : str
        As in :class:`Claim`.
    statement : str or callable
        The statement checked; a callable ``(ctx) -> str`` where it names something of
        the runs (the chatter-free compensator's ``kind``).
    thresholds : mapping
        ``{name: value}`` of the numbers the criterion compares against.
    criterion : callable
        ``(thresholds, ctx) -> str``: the criterion sentence.
    decide : callable
        ``(ctx, thresholds) -> Decision``.
    available : callable
        ``(ctx) -> bool``: whether the claim's runs are in the reproduction (a claim
        whose block is not registered is left out, never decided on nothing).
    """

    key: str
    figure: str
    statement: str | Callable[[ClaimContext], str]
    thresholds: Mapping[str, float]
    criterion: Callable[[Mapping[str, float], ClaimContext], str]
    decide: Callable[[ClaimContext, Mapping[str, float]], Decision]
    available: Callable[[ClaimContext], bool] = field(default=lambda ctx: True)

    def thresholds_with(self, overrides: Mapping[str, float] | None) -> dict[str, float]:
        """:attr:`thresholds` with ``overrides``; an unknown name is a ParameterError."""
        values = dict(self.thresholds)
        unknown = set(overrides or {}) - set(values)
        if unknown:
            raise ParameterError(
                f"claim {self.key!r} has no threshold {sorted(unknown)}; it has {sorted(values)}"
            )
        values.update(overrides or {})
        return values

    def evaluate(
        self, ctx: ClaimContext, overrides: Mapping[str, float] | None = None
    ) -> Claim | None:
        """Decide the claim on ``ctx``; None when its runs are not there."""
        t = self.thresholds_with(overrides)
        if not self.available(ctx):
            return None
        decision = self.decide(ctx, t)
        statement = self.statement(ctx) if callable(self.statement) else self.statement
        return Claim(
            key=self.key,
            figure=self.figure,
            paper=statement,
            criterion=self.criterion(t, ctx),
            verdict=decision.verdict,
            rows=list(decision.rows),
            conclusion=decision.conclusion,
            numbers=decision.numbers,
            caveat=decision.caveat,
        )


def evaluate_specs(
    specs: Iterable[ClaimSpec],
    ctx: ClaimContext,
    thresholds: Mapping[str, Mapping[str, float]] | None = None,
) -> list[Claim]:
    """Every claim of ``specs`` that can be decided on ``ctx``, in their order.

    ``thresholds`` is ``{claim key: {threshold name: value}}``; an unknown claim or
    threshold name is a :class:`~frictionlab.errors.ParameterError`.
    """
    specs = list(specs)
    given = dict(thresholds or {})
    unknown = set(given) - {s.key for s in specs}
    if unknown:
        raise ParameterError(f"no claim {sorted(unknown)}; the claims are {[s.key for s in specs]}")
    claims = [s.evaluate(ctx, given.get(s.key)) for s in specs]
    return [c for c in claims if c is not None]


def undecidable(claim: str, what: str, detail: str) -> ParameterError:
    """The error of a claim that cannot be decided: ``what`` (a measure) ``detail``."""
    return ParameterError(f"claim {claim!r} cannot be decided: {what} {detail}")


def finite(claim: str, what: str, value: float | None, *, positive: bool = False) -> float:
    """``value`` as a float; ParameterError (naming ``claim`` and ``what``) if unusable."""
    if value is None or not math.isfinite(value):
        raise undecidable(claim, what, f"is {value!r}")
    if positive and not value > 0:
        raise undecidable(claim, what, f"is {value!r}, not > 0")
    return float(value)


def verdict_both(main: bool, secondary: bool) -> str:
    """Both: supported; the main one only: partly supported; else not supported."""
    return SUPPORTED if main and secondary else PARTLY if main else NOT_SUPPORTED


def verdict_all_or_one_short(passed: list[bool]) -> str:
    """All checks passed: supported; all but one: partly; else not supported."""
    n = sum(passed)
    return SUPPORTED if n == len(passed) else PARTLY if n == len(passed) - 1 else NOT_SUPPORTED


def mrad(x: float) -> str:
    """An angle in rad as "0.156 mrad"."""
    return f"{x * 1e3:.3g} mrad"


def span(values: Iterable, fmt: Callable = str) -> str:
    """``"lo–hi"`` of ``values`` formatted by ``fmt``; one value where both read the same."""
    values = list(values)
    lo, hi = fmt(min(values)), fmt(max(values))
    return lo if lo == hi else f"{lo}–{hi}"


def times(x: float) -> str:
    """``x`` as a multiple in words: "half of" for 0.5, else "0.3 ×"."""
    return "half of" if x == 0.5 else f"{x:g} ×"
