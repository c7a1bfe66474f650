"""The exceptions frictionlab raises: one family, so a caller catches one class.

Every error the package raises on purpose derives from :class:`FrictionLabError`, and
every one is defined here (the modules that raise them import them from here; each is
exported at the top level, ``fl.LogError``)::

    FrictionLabError
    ├── ParameterError (also a ValueError)        a value out of range, of the wrong
    │   │                                         type, or an unknown keyword or name
    │   ├── DesignSpecificationError              an observer design that cannot be met
    │   ├── SweepError                            a sweep file that cannot run, or a
    │   │                                         --resume of another sweep's results
    │   ├── UnknownNameError (also a KeyError)    a name no registry knows (a scenario,
    │   │                                         a friction model, a paper case)
    │   └── ColumnFileError                       a column file (a sampled reference's)
    │                                             missing, unreadable or short of a column
    ├── LogError (also a ValueError)              a measured log that cannot be used as
    │   │                                         it is (frictionlab.io.logs)
    │   └── VelocityLogError                      a velocity log that cannot be read
    │                                             (frictionlab.analysis.velocity_log)
    ├── SimulationError (also a RuntimeError)     the integration went non-finite, or a
    │                                             run outran a block's declared RK4 limit
    ├── BlockCompositionError                     a block's compiled functions break the
    │                                             contract (docs/blocks.md); names the
    │                                             block, the function and the name
    ├── BatchError (also a RuntimeError)          one scenario of a batch failed
    ├── OutputFolderError (also an OSError)       an output folder that may not be
    │   │                                         written or replaced (frictionlab.io.atomic)
    │   ├── OutputNotAFolderError                 it, or the folder to hold it, is a file
    │   │   (also a NotADirectoryError)
    │   ├── OutputNotOursError                    not empty, and not written by frictionlab
    │   │   (also a FileExistsError)
    │   ├── OutputPermissionError                 the folder to hold it is not writable
    │   │   (also a PermissionError)
    │   └── OutputLockedError                     another run holds the folder's lock
    └── TranslationError (also a TypeError)       a kernel construct the C translator
                                                  does not know (frictionlab.codegen)

    FrictionLabWarning (a UserWarning)
    ├── ExcitationWarning                         a term the log does not excite
    │                                             (frictionlab.estimation.least_squares)
    ├── ReferenceResolutionWarning                a trace too slow to show the reference
    │                                             (frictionlab.sim.engine)
    ├── SlidingModeWarning                        dopri5 slides on a switching surface
    │                                             (frictionlab.sim._dopri5)
    └── NumbaCacheWarning                         no writable numba cache
                                                  (frictionlab.sim.kernel)

The second bases keep ``except ValueError``, ``except RuntimeError`` and ``except
OSError`` (``NotADirectoryError``, ...) of older code working: a refused output folder is
the ``OSError`` the file system would give as well, so that ``except OSError`` handles
every file problem in one place. The warnings are defined beside what warns
(``tests/test_errors.py`` checks this tree against the classes).

The command line maps the family to exit codes in one place (``frictionlab.cli._errors``):
1 for a failed simulation (``SimulationError``, ``BatchError``), 2 for every other
``FrictionLabError`` (bad input, a refused output folder).

Examples
--------
>>> import frictionlab as fl
>>> try:
...     fl.Plant(J=-1.0)
... except fl.FrictionLabError as exc:
...     print(type(exc).__name__)
ParameterError
"""

from __future__ import annotations

__all__ = [
    "MAX_ECHO",
    "BatchError",
    "BlockCompositionError",
    "ColumnFileError",
    "DesignSpecificationError",
    "FrictionLabError",
    "FrictionLabWarning",
    "LogError",
    "OutputFolderError",
    "OutputLockedError",
    "OutputNotAFolderError",
    "OutputNotOursError",
    "OutputPermissionError",
    "ParameterError",
    "SimulationError",
    "SweepError",
    "TranslationError",
    "UnknownNameError",
    "VelocityLogError",
    "bounded_repr",
]


MAX_ECHO = 80
"""Most characters of a value echoed in an error message (the rest is elided)."""

def bounded_repr(value: object, limit: int = MAX_ECHO) -> str:
    """``repr(value)``, cut to about ``limit`` characters for an error message.

    A long value (a 100 kB string, an array of a million samples) is shown by its head and
    its length, so that a message stays one readable line whatever the input.

    Examples
    --------
    >>> from frictionlab.errors import bounded_repr
    >>> bounded_repr("x" * 1000, limit=10)
    "'xxxxxxxx… (1000 characters)"
    """
    if isinstance(value, list | tuple | dict) and len(value) > limit:
        # Never build the repr of a huge container: its length says enough.
        return f"a {type(value).__name__} of {len(value)} items"
    try:
        text = repr(value)
    except RecursionError:
        return f"a {type(value).__name__} nested too deeply to show"
    if len(text) <= limit:
        return text
    size = len(value) if isinstance(value, str | bytes) else len(text)
    return f"{text[: limit - 1]}… ({size} characters)"


class FrictionLabError(Exception):
    """Base of every error frictionlab raises on purpose.

    Examples
    --------
    >>> from frictionlab.errors import FrictionLabError, ParameterError
    >>> issubclass(ParameterError, FrictionLabError)
    True
    """


class ParameterError(FrictionLabError, ValueError):
    """A parameter is out of its allowed range, of the wrong type, or unknown.

    Examples
    --------
    >>> from frictionlab.analysis import dwell_time_bound
    >>> dwell_time_bound(0.5, 1.0)
    Traceback (most recent call last):
    ...
    frictionlab.errors.ParameterError: need M >= 1 and delta > 0, got M=0.5, delta=1.0
    """


class DesignSpecificationError(ParameterError):
    """A request that cannot be met; names the parameter and its allowed range.

    Attributes
    ----------
    parameter : str
        Name of the offending argument (``"zeta"``, ``"overshoot_percent"``, ...).
    allowed : str
        The allowed range, e.g. ``"[0, 100)"``.
    value : object
        The value given.

    Examples
    --------
    >>> from frictionlab.analysis import design_from_damping
    >>> design_from_damping(-0.5, 10.0)
    Traceback (most recent call last):
    ...
    frictionlab.errors.DesignSpecificationError: zeta must be a finite number in [...]; got -0.5
    """

    def __init__(self, parameter: str, allowed: str, value: object) -> None:
        self.parameter = parameter
        self.allowed = allowed
        self.value = value
        super().__init__(f"{parameter} must be a finite number in {allowed}; got {value!r}")


class UnknownNameError(ParameterError, KeyError):
    """A name that no registry knows; the message lists the known names.

    Examples
    --------
    >>> import frictionlab as fl
    >>> fl.get_scenario("paper-lugre")
    Traceback (most recent call last):
    ...
    frictionlab.errors.UnknownNameError: unknown scenario 'paper-lugre'; known: ...
    """

    def __str__(self) -> str:
        # KeyError's own str() quotes its message; this one is a sentence.
        return str(self.args[0]) if len(self.args) == 1 else super().__str__()


class SweepError(ParameterError):
    """A sweep file that cannot run: an unknown path, an empty axis, a draw without a
    seed, zipped axes of unequal length, a value the scenario refuses, or results on disk
    (``--resume``) of another sweep. The message names the axis (its path) and the range.

    References
    ----------
    ``docs/sweeps.md``; :mod:`frictionlab.sweep.spec`.
    """


class SimulationError(FrictionLabError, RuntimeError):
    """The integration produced a non-finite state, or a result that would be wrong.

    The message names the scenario, the time and the state, and what to try.

    References
    ----------
    ``docs/architecture.md``, "Why fixed-step RK4 and what it costs" (the LuGre bristle
    mode and RK4's stability limit).
    """


class BlockCompositionError(FrictionLabError):
    """A block's functions cannot be composed into the compiled loop.

    The message names the block, the function and the name at fault (a closure
    variable, a global that is not ``math``, ``np``, a numeric constant or a marked block
    function, a parameter the block does not declare, ...).

    References
    ----------
    ``docs/blocks.md`` (the contract); :mod:`frictionlab.sim._blocksource`.
    """


class BatchError(FrictionLabError, RuntimeError):
    """One scenario of a batch failed; ``scenario_name`` says which.

    The original exception is chained as ``__cause__``.

    References
    ----------
    :func:`frictionlab.sim.batch.run_batch`.
    """

    def __init__(self, scenario_name: str, message: str) -> None:
        # The engine's messages already start with the scenario's name.
        message = message.removeprefix(f"scenario {scenario_name!r}: ")
        super().__init__(f"scenario {scenario_name!r} failed: {message}")
        self.scenario_name = scenario_name


class ColumnFileError(ParameterError):
    """A column file that is missing, unreadable, or lacks or garbles a named column.

    References
    ----------
    :func:`frictionlab.io.columns.read_columns` (a sampled reference's file,
    :func:`frictionlab.io.read_sampled`).
    """


class LogError(FrictionLabError, ValueError):
    """A measured log that cannot be used as it is: the message names the file and the
    line, row or column at fault, and the opt-in repair where there is one.

    References
    ----------
    :func:`frictionlab.io.logs.read_log`; ``docs/measured-data.md``.
    """


class VelocityLogError(LogError):
    """A velocity log that is missing, unreadable or lacks the columns ``t`` and ``w``.

    References
    ----------
    ``docs/analysis.md`` (``stability --velocity-log``); ``frictionlab.io.read_log``.
    """


class OutputFolderError(FrictionLabError, OSError):
    """An output folder that may not be written or replaced; nothing was written.

    Each kind is also the ``OSError`` the file system would give, so ``except OSError``
    handles it with every other file problem.

    References
    ----------
    :func:`frictionlab.io.atomic.atomic_directory`; ``docs/architecture.md``, "Files".
    """


class OutputNotAFolderError(OutputFolderError, NotADirectoryError):
    """The output, or the folder that would hold it, is a file.

    References
    ----------
    :func:`frictionlab.io.atomic.atomic_directory`.
    """


class OutputNotOursError(OutputFolderError, FileExistsError):
    """A non-empty folder that frictionlab did not write (no marker file): not replaced.

    References
    ----------
    :func:`frictionlab.io.atomic.atomic_directory`; ``docs/architecture.md``, "Files".
    """


class OutputPermissionError(OutputFolderError, PermissionError):
    """The folder that would hold the output is not writable by this process.

    References
    ----------
    :func:`frictionlab.io.atomic.atomic_directory`.
    """


class OutputLockedError(OutputFolderError):
    """Another process is writing the same output folder (it holds its lock).

    References
    ----------
    :func:`frictionlab.io.atomic.output_lock`; ``docs/reliability.md``.
    """


class TranslationError(FrictionLabError, TypeError):
    """A kernel uses a construct the C translator does not know (a bug to fix there).

    References
    ----------
    :mod:`frictionlab.codegen._translate`; ``docs/codegen.md``.
    """


class FrictionLabWarning(UserWarning):
    """Base of every warning frictionlab issues, so one filter silences or raises them all.

    Its subclasses are listed in the module's tree (:mod:`frictionlab.errors`), each
    defined beside what warns.

    Examples
    --------
    >>> import warnings
    >>> import frictionlab as fl
    >>> warnings.simplefilter("error", fl.FrictionLabWarning)  # doctest: +SKIP
    """
