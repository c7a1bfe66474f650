"""The command line's one place for errors: messages, exit codes, output folders, warnings.

It maps frictionlab's error family (:mod:`frictionlab.errors`) to exit codes. Exit
status: 0 success; 1 a computation failed (``SimulationError``, ``BatchError``: a
simulation blew up); 2 bad input (every other error: a value out of range, an unknown
name, an unreadable file or log, an output folder that may not be replaced or written, a
repeated option); 130 interrupted (Ctrl-C). Every message is one line, ``error: ...`` on
stderr, with echoed values bounded (:func:`frictionlab.errors.bounded_repr`).
"""

from __future__ import annotations

import contextlib
import sys
import warnings
from collections.abc import Iterator
from pathlib import Path

import typer
from typer.core import TyperGroup

from frictionlab.errors import BatchError, SimulationError

__all__ = [
    "EXIT_BAD_INPUT",
    "EXIT_FAILED_RUN",
    "EXIT_INTERRUPTED",
    "StrictGroup",
    "check_out",
    "exit_code",
    "fail",
    "message",
    "show_warnings",
    "staged_out",
]

EXIT_FAILED_RUN = 1
"""Exit code of a computation that failed (the input was valid)."""
EXIT_BAD_INPUT = 2
"""Exit code of bad input; also typer's code for a bad option."""
EXIT_INTERRUPTED = 130
"""Exit code after a Ctrl-C."""


def fail(text: str, code: int = EXIT_BAD_INPUT) -> typer.Exit:
    """Print ``error: text`` on stderr; return the :class:`typer.Exit` to raise."""
    typer.echo(f"error: {text}", err=True)
    return typer.Exit(code=code)


def message(exc: BaseException) -> str:
    """The text of ``exc``; a KeyError's own quotes around it removed, nothing else."""
    if isinstance(exc, KeyError) and len(exc.args) == 1 and isinstance(exc.args[0], str):
        return exc.args[0]
    return str(exc)


def exit_code(exc: BaseException) -> int:
    """The exit status for an error: 1 for a failed computation, 2 for bad input."""
    return EXIT_FAILED_RUN if isinstance(exc, SimulationError | BatchError) else EXIT_BAD_INPUT


def check_out(out: Path) -> None:
    """Refuse an ``--out`` that may not be replaced, before any computing."""
    from frictionlab.io.atomic import check_output_folder

    try:
        check_output_folder(out)
    except (OSError, ValueError) as exc:
        raise fail(f"--out: {exc}") from None


@contextlib.contextmanager
def staged_out(out: Path) -> Iterator[Path]:
    """``atomic_directory(out)``; any failure to write (a full disk, a read-only folder,
    another run holding the folder) is ``error: --out: ...``, exit 2, with ``out`` unchanged."""
    from frictionlab.io.atomic import atomic_directory

    try:
        with atomic_directory(out) as staging:
            yield staging
    except OSError as exc:
        raise fail(f"--out: writing {out} failed, nothing was changed: {exc}") from None
    except ValueError as exc:  # the current folder, or one above it
        raise fail(f"--out: {exc}") from None


def _one_line_warning(msg, category, filename, lineno, file=None, line=None) -> None:
    print(f"warning: {msg}", file=sys.stderr if file is None else file)


def show_warnings() -> None:
    """Print the package's warnings as one ``warning: ...`` line each, once each."""
    warnings.showwarning = _one_line_warning
    warnings.simplefilter("once", UserWarning)


class StrictGroup(TyperGroup):
    """A command group that refuses an option given twice (click silently keeps the last).

    ``--scenario a --scenario b`` would otherwise run ``b`` without a word.
    """

    def resolve_command(self, ctx, args):
        name, command, rest = super().resolve_command(ctx, args)
        if command is not None:
            _refuse_repeated_options(command, rest)
        return name, command, rest


def _refuse_repeated_options(command, args: list[str]) -> None:
    from typer._click.exceptions import UsageError

    options = {}
    for param in command.params:
        if getattr(param, "multiple", False) or param.param_type_name != "option":
            continue
        for opt in [*param.opts, *param.secondary_opts]:
            options[opt] = param
    seen: dict[str, str] = {}
    i = 0
    while i < len(args):
        token = args[i]
        if token == "--":
            break
        flag = token.split("=", 1)[0] if token.startswith("--") else token
        param = options.get(flag)
        if param is not None:
            if param.name in seen:
                first = "" if seen[param.name] == flag else f" (first as {seen[param.name]})"
                raise UsageError(f"option {flag} given twice{first}; give it once")
            seen[param.name] = flag
            takes_value = not getattr(param, "is_flag", False) and "=" not in token
            i += 2 if takes_value else 1
            continue
        i += 1
