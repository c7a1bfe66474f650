"""CLI command ``sweep``: a sweep file's runs, locally or on a Dask cluster, resumable."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from frictionlab.cli._errors import EXIT_INTERRUPTED, exit_code
from frictionlab.cli._errors import check_out as _check_out
from frictionlab.cli._errors import fail as _fail
from frictionlab.cli._errors import message as _message

__all__ = ["register"]

_FORMATS = ("netcdf", "zarr")


def _best(ds, metric: str = "itae") -> dict | None:
    """The run of least ``metric`` among those that succeeded: its values and coordinates."""
    import numpy as np

    values = np.where(ds["status"].values == "ok", ds[metric].values, np.nan)
    if not np.isfinite(values).any():
        return None
    index = np.unravel_index(int(np.nanargmin(values)), values.shape)
    point = ds[metric][dict(zip(ds[metric].dims, index, strict=True))]
    coords = {name: point[name].item() for name in point.coords if point[name].ndim == 0}
    return {metric: float(point.item()), "at": coords}


def register(app: typer.Typer) -> None:
    """Add ``sweep`` to ``app``."""

    @app.command()
    def sweep(
        sweep_file: Annotated[
            Path, typer.Argument(metavar="SWEEP.toml", help="The sweep file (docs/sweeps.md).")
        ],
        out: Annotated[Path, typer.Option(help="Output folder (chunks/, results, figure).")] = Path(
            "frictionlab-sweep"
        ),
        scheduler: Annotated[
            str | None,
            typer.Option(
                metavar="ADDRESS",
                help="Run on the running Dask cluster whose scheduler is at ADDRESS "
                "(tcp://host:8786).",
            ),
        ] = None,
        cluster: Annotated[
            str | None,
            typer.Option(
                metavar="local", help="Start a Dask LocalCluster of --jobs worker processes."
            ),
        ] = None,
        jobs: Annotated[
            int | None,
            typer.Option(
                min=1,
                help="Cores of the local run, or the LocalCluster's workers "
                "(default: one per core).",
            ),  # fmt: skip
        ] = None,
        resume: Annotated[
            bool,
            typer.Option(
                "--resume",
                help="Take up the interrupted sweep in --out: compute only its missing chunks "
                "(the sweep must be the same).",
            ),
        ] = False,
        fmt: Annotated[
            str, typer.Option("--format", metavar="netcdf|zarr", help="The results' format.")
        ] = "netcdf",
        as_json: Annotated[
            bool, typer.Option("--json", help="Print one JSON object (the summary, the files).")
        ] = False,
    ) -> None:
        """Run every run of a sweep file: axes over any scenario parameter, seeded draws.

        Every run's scenario is built and validated before anything runs. The runs are
        cut into chunks (about a second of work each); each finished chunk is written to
        OUT/chunks/ at once, so an interrupted sweep (Ctrl-C, a killed worker or node)
        continues with --resume. OUT gets results.nc (an xarray Dataset: a dimension
        per crossed axis, or a run dimension for zipped axes and draws; a variable per
        metric; status and reason; --format zarr: results.zarr) and figure.png/.svg
        (a metric against the parameter, a heat map of ITAE for two axes, a histogram
        and the failure rate for draws).
        """
        from frictionlab.errors import FrictionLabError
        from frictionlab.sweep.plan import expand
        from frictionlab.sweep.spec import load_sweep

        name = fmt.lower()
        if name not in _FORMATS:
            raise _fail(f"--format must be one of {', '.join(_FORMATS)}; got {fmt!r}")
        if name == "zarr":
            import importlib.util

            if importlib.util.find_spec("zarr") is None:
                raise _fail("--format zarr needs zarr (pip install 'frictionlab[zarr]')")
        if scheduler is not None and cluster is not None:
            raise _fail("give --scheduler ADDRESS or --cluster local, not both")
        if scheduler is not None and jobs is not None:
            raise _fail(
                "--jobs is the cores of a local sweep or the workers of --cluster local; the "
                "cluster at --scheduler has its own workers, so it would be ignored: drop --jobs"
            )
        if cluster is not None and cluster != "local":
            raise _fail(
                f"--cluster: only 'local' is built in, not {cluster!r}; for SLURM or "
                "Kubernetes start a Dask cluster there and give --scheduler ADDRESS "
                "(docs/sweeps.md)"
            )
        if not sweep_file.is_file():
            raise _fail(f"sweep file {sweep_file} does not exist")
        try:
            source = sweep_file.read_text(encoding="utf-8")
            plan = expand(load_sweep(sweep_file))
        except (FrictionLabError, OSError, UnicodeDecodeError) as exc:
            raise _fail(_message(exc)) from None
        if not resume:
            _check_out(out)
        from frictionlab.cli._progress import SweepProgress
        from frictionlab.sweep.run import chunk_size, run_sweep

        def dashboard(client) -> None:
            link = getattr(client, "dashboard_link", None)
            workers = len(client.scheduler_info().get("workers", {}))
            typer.echo(f"dask: {workers} workers, dashboard {link}", err=True)

        try:
            with SweepProgress() as progress:
                ds = run_sweep(
                    plan,
                    out,
                    jobs=jobs,
                    scheduler=scheduler,
                    cluster=cluster,
                    resume=resume,
                    fmt=name,
                    progress=progress,
                    on_client=dashboard,
                    source=source,
                )
        except KeyboardInterrupt:
            typer.echo(
                f"interrupted: the finished chunks are in {out / 'chunks'}; "
                f"frictionlab sweep {sweep_file} --out {out} --resume computes the rest",
                err=True,
            )
            raise typer.Exit(EXIT_INTERRUPTED) from None
        except (FrictionLabError, OSError, ValueError) as exc:
            raise _fail(f"{_message(exc)}", exit_code(exc)) from None
        from frictionlab.plotting._style import save_formats
        from frictionlab.plotting.sweep import plot_sweep
        from frictionlab.sweep.dataset import FORMATS

        written = [out / FORMATS[name]]
        fig = plot_sweep(ds)
        if fig is not None:
            written += save_formats(fig, out / "figure", ("png", "svg"))
        summary = {
            "sweep": str(sweep_file),
            "digest": plan.digest,
            "runs": int(ds.attrs["runs"]),
            "failed": int(ds.attrs["failed"]),
            "dims": {d: int(n) for d, n in ds.sizes.items() if d != "t"},
            "chunk_runs": chunk_size(plan),
            "best": _best(ds),
            "files": [str(p) for p in written],
        }
        if as_json:
            from frictionlab.cli.simulate import _print_json

            _print_json(summary)
            return
        typer.echo(
            f"{summary['runs']} runs ({' x '.join(f'{d} {n}' for d, n in summary['dims'].items())}"
            f"), {summary['failed']} failed"
        )
        best = summary["best"]
        if best is not None:
            at = ", ".join(f"{k} = {v:.6g}" for k, v in best["at"].items() if k != "t")
            typer.echo(f"least ITAE {best['itae']:.6g} rad·s² at {at}")
        typer.echo(f"wrote {', '.join(map(str, written))}")
