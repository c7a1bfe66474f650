"""The regressor of the multi-parameter observer, one definition for both of its forms.

``phi(w) = (sgn(w), [w > 0], -[w < 0], w, 1)`` in :data:`REGRESSOR_TERMS` order (coulomb,
coulomb_positive, coulomb_negative, viscous, offset), and the friction estimate
``phi(w)'theta`` it gives with the five parameter slots ``theta`` (parameters divided
by ``J``, acceleration units). Plain Python marked as block functions
(:func:`frictionlab._block.block_function`): the streaming kernels
(:mod:`frictionlab.observers._streaming_kernels`) compile them with numba, and the
closed-loop block :class:`frictionlab.observers.multi_parameter.MultiParameterObserver`
hands them to the engine, which copies them into its generated loop. So the regressor
that estimates friction from a log and the one that compensates it in the loop are the
same lines. This module imports no numba.
"""

from __future__ import annotations

from frictionlab._block import block_function

__all__ = ["REGRESSOR_TERMS", "regressor_friction", "regressors", "terms_problem"]

REGRESSOR_TERMS = ("coulomb", "coulomb_positive", "coulomb_negative", "viscous", "offset")
"""Regressor terms: ``sgn(w)``, ``[w > 0]``, ``-[w < 0]``, ``w``, ``1``."""


@block_function
def regressors(w):
    """The three direction-dependent regressors ``(sgn(w), [w > 0], -[w < 0])``.

    ``sgn(0) = 0`` and both indicators are 0 at ``w = 0``; the other two regressors,
    viscous and offset, are ``w`` and ``1`` themselves.

    Parameters
    ----------
    w : float
        Velocity, rad/s or m/s.

    Returns
    -------
    tuple of 3 float
        ``(sgn(w), [w > 0], -[w < 0])``.

    References
    ----------
    ``docs/multi-parameter-observer.md`` section 1 (the table of terms).

    Examples
    --------
    >>> regressors(-0.3)
    (-1.0, 0.0, -1.0)
    """
    if w > 0.0:
        return 1.0, 1.0, 0.0
    if w < 0.0:
        return -1.0, 0.0, -1.0
    return 0.0, 0.0, 0.0


@block_function
def regressor_friction(th, sg, pos, neg, w):
    """``phi(w)'theta`` over the five slots: the friction estimate divided by ``J``.

    Takes the regressors of :func:`regressors` as arguments (the callers need them for
    the adaptive law too, and a jitted caller cannot call this module's plain functions).

    Parameters
    ----------
    th : tuple of 5 float
        Parameter slots in :data:`REGRESSOR_TERMS` order, divided by ``J`` (a term that
        is not estimated holds 0).
    sg, pos, neg : float
        ``regressors(w)``.
    w : float
        Velocity, rad/s or m/s.

    Returns
    -------
    float
        ``sgn(w) th0 + [w > 0] th1 - [w < 0] th2 + w th3 + th4``, rad/s² or m/s².

    References
    ----------
    ``docs/multi-parameter-observer.md`` section 1, ``F(w) = J phi(w)'theta``.

    Examples
    --------
    >>> regressor_friction((2.0, 0.0, 0.0, 0.5, 0.25), *regressors(-1.0), -1.0)
    -2.25
    """
    return (th[0] * sg + th[1] * pos) + (th[2] * neg + th[3] * w) + th[4]


def terms_problem(terms: tuple[str, ...]) -> str | None:
    """Why ``terms`` is not a valid choice of regressor terms, or None when it is.

    Each term at most once, from :data:`REGRESSOR_TERMS`; ``coulomb`` excludes the
    per-direction levels, and ``offset`` excludes having both of them (while ``w != 0``,
    ``[w > 0] + [w < 0] = 1``: the offset is the difference of the two per-direction
    regressors, so no motion separates the three).

    Parameters
    ----------
    terms : tuple of str
        The chosen terms.

    Returns
    -------
    str or None
        ``"terms: ..."`` with the allowed set, for a ParameterError.

    References
    ----------
    ``docs/multi-parameter-observer.md`` section 1.

    Examples
    --------
    >>> terms_problem(("coulomb", "viscous")) is None
    True
    """
    allowed = ", ".join(REGRESSOR_TERMS)
    unknown = [t for t in terms if t not in REGRESSOR_TERMS]
    if not terms or unknown or len(set(terms)) != len(terms):
        why = "unknown " + ", ".join(unknown) if unknown else "empty or repeated"
        return f"terms: {why} (got {terms!r}); allowed, each once: {allowed}"
    if "coulomb" in terms and ({"coulomb_positive", "coulomb_negative"} & set(terms)):
        return (
            f"terms: coulomb cannot be combined with coulomb_positive/coulomb_negative, "
            f"they are not separable (got {terms!r}); allowed, each once: {allowed}"
        )
    if {"coulomb_positive", "coulomb_negative", "offset"} <= set(terms):
        return (
            f"terms: offset cannot be combined with both coulomb_positive and "
            f"coulomb_negative, they are not separable (the levels absorb the offset; "
            f"got {terms!r}); allowed, each once: {allowed}"
        )
    return None
