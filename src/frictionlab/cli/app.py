"""CLI command ``app``: the tuning page in the browser."""

from __future__ import annotations

import sys
from typing import Annotated

import typer

from frictionlab.cli._errors import fail

__all__ = ["register"]


def _check_port(port: int) -> None:
    """Refuse a port another program listens on, as the server's own bind would (it
    sets ``SO_REUSEADDR`` too, so a port left in TIME_WAIT is free)."""
    import socket

    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as probe:
        probe.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        try:
            probe.bind(("127.0.0.1", port))
        except OSError as exc:
            raise fail(
                f"--port {port}: cannot listen on 127.0.0.1:{port} ({exc.strerror or exc}); "
                "another program uses it: choose another --port"
            ) from None


def register(app: typer.Typer) -> None:
    """Add ``app`` to ``app``."""

    @app.command(name="app")
    def tuning_page(
        port: Annotated[int, typer.Option(min=1, max=65535, help="TCP port on 127.0.0.1.")] = 5006,
        no_browser: Annotated[
            bool, typer.Option("--no-browser", help="Do not open a browser.")
        ] = False,
    ) -> None:
        """Serve the tuning page on http://127.0.0.1:PORT/ (local only) until Ctrl-C.

        Controls for the plant, friction model, PID, observer and compensation; each
        change reruns the simulation at a coarse RK4 step (shown on the page) and
        redraws position, error and estimate. Exports the set-up as a scenario TOML and
        the traces as CSV. Exit status 2 when the port is taken or the app extra is
        missing.
        """
        _check_port(port)  # before the slow imports and the kernel
        try:
            from frictionlab.app.page import serve
        except ImportError as exc:
            raise fail(
                f"the tuning page needs the app extra (pip install 'frictionlab[app]'): {exc}"
            ) from None

        def ready(url: str) -> None:
            typer.echo(f"frictionlab app: serving {url} (Ctrl-C stops it)")
            sys.stdout.flush()

        typer.echo("frictionlab app: loading the simulation kernel ...")
        try:
            serve(port, open_browser=not no_browser, ready=ready)
        except OSError as exc:
            raise fail(f"--port {port}: {exc}") from None
        except KeyboardInterrupt:
            typer.echo("frictionlab app: stopped")
