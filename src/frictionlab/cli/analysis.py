"""CLI commands of the analysis module (observer design, switching stability).

``frictionlab design`` and ``frictionlab stability`` only parse, call
``frictionlab.analysis`` and print. Errors go to stderr with exit code 2.
"""

from __future__ import annotations

import contextlib
import json
import math
from pathlib import Path
from typing import Annotated, Any, NoReturn

import typer

# A lazy package (frictionlab._lazy): its modules, numpy and scipy load when a command
# calls into them, not when ``--help`` is shown.
from frictionlab import analysis as an
from frictionlab.cli._errors import check_out, fail, staged_out

__all__ = ["register"]

# Library parameter name -> CLI option, so an error message names what the user typed.
_OPTION = {
    "zeta": "--zeta",
    "wn": "--wn",
    "settling_time": "--settling-time",
    "overshoot_percent": "--overshoot",
    "K": "--K",
    "L": "--L",
}


def _fail(message: str) -> NoReturn:
    raise fail(message)


def _finite(x: Any) -> Any:
    """JSON-safe: NaN and infinities become ``None``, numpy scalars plain floats."""
    if isinstance(x, dict):
        return {k: _finite(v) for k, v in x.items()}
    if isinstance(x, list | tuple):
        return [_finite(v) for v in x]
    if isinstance(x, bool) or x is None or isinstance(x, str):
        return x
    if isinstance(x, int):
        return x
    x = float(x)
    return x if math.isfinite(x) else None


def _design_dict(d: an.ObserverDesign) -> dict[str, Any]:
    return {
        "K": d.K,
        "L": d.L,
        "zeta": d.zeta,
        "wn": d.wn,
        "settling_time": d.settling_time,
        "overshoot_percent": d.overshoot_percent,
        "settling_time_rule": d.settling_time_rule,
        "exact_settling_time": d.exact_settling_time,
    }


MAX_N_TAU = 1000
"""Most dwell times in a decay-rate curve (about 15 s with --out on one core)."""
MAX_SEED = 2**64 - 1

_QUANTILES = (0.0, 0.1, 0.25, 0.5, 0.75, 0.9, 1.0)


def _distribution(stats: an.DwellTimeStatistics) -> dict[str, Any]:
    """Quantiles (keys ``"q0"`` … ``"q100"``, s) and the histogram of the intervals."""
    import numpy as np

    if stats.intervals.size:
        values = np.quantile(stats.intervals, _QUANTILES)
        quantiles = {
            f"q{round(100 * p)}": float(v) for p, v in zip(_QUANTILES, values, strict=True)
        }
    else:
        quantiles = {}
    return {
        "quantiles": quantiles,
        "histogram_edges": stats.histogram_edges.tolist(),
        "histogram_counts": stats.histogram_counts.tolist(),
    }


def _edge(stats: an.DwellTimeStatistics, k: int) -> str:
    return f"{stats.histogram_edges[k]:.4g}" if stats.histogram_edges.size else "–"


def _print_table(title: str, rows: list[tuple[str, str]]) -> None:
    from rich.console import Console
    from rich.table import Table

    table = Table(title=title, show_header=True)
    table.add_column("quantity")
    table.add_column("value", justify="right")
    for name, value in rows:
        table.add_row(name, value)
    Console(width=110).print(table)


def _design(zeta, wn, settling_time, overshoot, K, L) -> an.ObserverDesign:
    modes = {
        "--zeta/--wn": (zeta, wn),
        "--settling-time/--overshoot": (settling_time, overshoot),
        "--K/--L": (K, L),
    }
    given = [name for name, pair in modes.items() if any(v is not None for v in pair)]
    if len(given) != 1:
        _fail(
            "give exactly one pair of options: --zeta and --wn, "
            "--settling-time and --overshoot, or --K and --L"
            + (f" (got {' and '.join(given)})" if given else "")
        )
    name = given[0]
    pair = modes[name]
    if any(v is None for v in pair):
        missing = name.split("/")[pair.index(None)]
        _fail(f"{missing} is required together with {name.replace('/', ' and ')}")
    try:
        if name == "--zeta/--wn":
            return an.design_from_damping(zeta, wn)
        if name == "--settling-time/--overshoot":
            return an.design_from_specs(settling_time, overshoot)
        return an.design_from_gains(K, L)
    except an.DesignSpecificationError as exc:
        option = _OPTION.get(exc.parameter, exc.parameter)
        _fail(f"{option} must be a finite number in {exc.allowed}; got {exc.value!r}")
    raise AssertionError("unreachable")


def register(app: typer.Typer) -> None:
    """Add the analysis commands ``design`` and ``stability`` to ``app``."""

    @app.command()
    def design(
        zeta: Annotated[float | None, typer.Option("--zeta", help="Damping ratio ζ > 0.")] = None,
        wn: Annotated[
            float | None, typer.Option("--wn", help="Natural frequency ωn, rad/s.")
        ] = None,
        settling_time: Annotated[
            float | None, typer.Option("--settling-time", help="2 % settling time Ts, s.")
        ] = None,
        overshoot: Annotated[
            float | None, typer.Option("--overshoot", help="Percent overshoot, in [0, 100).")
        ] = None,
        K: Annotated[float | None, typer.Option("--K", help="Observer gain K, 1/s.")] = None,
        L: Annotated[float | None, typer.Option("--L", help="Adaptation gain L, 1/s².")] = None,
        as_json: Annotated[bool, typer.Option("--json", help="Print one JSON object.")] = False,
    ) -> None:
        """Observer gains K, L from (ζ, ωn) or (Ts, PO), or the inverse, by (62)–(66)."""
        d = _design(zeta, wn, settling_time, overshoot, K, L)
        if as_json:
            typer.echo(json.dumps(_finite(_design_dict(d))))
            return
        rule = {
            "(64)": "(64)",
            "(66)": "(66), 6/ωn",
            "exact": "exact 2 % (ζ > 1)",
        }[d.settling_time_rule]
        _print_table(
            "Observer design, paper (62)–(66)",
            [
                ("K (1/s)", f"{d.K:.6g}"),
                ("L (1/s²)", f"{d.L:.6g}"),
                ("damping ratio ζ", f"{d.zeta:.6g}"),
                ("natural frequency ωn (rad/s)", f"{d.wn:.6g}"),
                ("ωn / 2π (Hz)", f"{d.wn / (2 * math.pi):.6g}"),
                (f"settling time Ts, rule {rule} (s)", f"{d.settling_time:.6g}"),
                ("exact 2 % settling time of the step (s)", f"{d.exact_settling_time:.6g}"),
                ("percent overshoot (65) (%)", f"{d.overshoot_percent:.6g}"),
            ],
        )

    @app.command()
    def stability(
        K: Annotated[float, typer.Option("--K", help="Observer gain K, 1/s.")],
        L: Annotated[float, typer.Option("--L", help="Adaptation gain L, 1/s².")],
        velocity_log: Annotated[
            Path | None,
            typer.Option(
                "--velocity-log",
                help="CSV with columns t, w (e.g. trace.csv) or .mat with t, w.",
            ),
        ] = None,
        deadband: Annotated[
            float, typer.Option("--deadband", help="Ignore sign changes below |w|, rad/s.")
        ] = 0.0,
        out: Annotated[
            Path | None,
            typer.Option(
                "--out",
                help="Folder for the figures (PNG and SVG), replaced whole on success; it "
                "must be missing, empty or an earlier frictionlab output.",
            ),
        ] = None,
        tau_min: Annotated[
            float | None, typer.Option("--tau-min", help="Smallest dwell time, s.")
        ] = None,
        tau_max: Annotated[
            float | None, typer.Option("--tau-max", help="Largest dwell time, s.")
        ] = None,
        n_tau: Annotated[
            int,
            typer.Option("--n-tau", min=2, max=MAX_N_TAU, help="Dwell times in the curve."),
        ] = 25,
        seed: Annotated[
            int, typer.Option("--seed", min=0, max=MAX_SEED, help="Seed of the Monte Carlo.")
        ] = 0,
        as_json: Annotated[bool, typer.Option("--json", help="Print one JSON object.")] = False,
    ) -> None:
        """Switching-system analysis of section 2.2 for gains K, L; figures with --out."""
        import numpy as np


        try:
            # Cheap (well under a second); checks K, L and their ranges first.
            result = an.analyse_stability(K, L)
        except an.DesignSpecificationError as exc:
            option = _OPTION.get(exc.parameter, exc.parameter)
            _fail(f"{option} must be a finite number in {exc.allowed}; got {exc.value!r}")
        if not (math.isfinite(deadband) and deadband >= 0.0):
            _fail(f"--deadband must be a finite number >= 0 rad/s; got {deadband!r}")
        grid = an.default_dwell_grid(K, L, n_tau)
        lo = grid[0] if tau_min is None else tau_min
        hi = grid[-1] if tau_max is None else tau_max
        if not (math.isfinite(lo) and lo > 0.0):
            _fail(f"--tau-min must be a finite number in (0, inf); got {lo!r}")
        if not (math.isfinite(hi) and hi > lo):
            _fail(f"--tau-max must be a finite number greater than --tau-min; got {hi!r}")
        tau = grid if (tau_min is None and tau_max is None) else np.geomspace(lo, hi, n_tau)

        stats = None
        if velocity_log is not None:
            try:
                t, w = an.read_velocity_log(velocity_log)
            except an.VelocityLogError as exc:
                _fail(f"--velocity-log: {exc}")

        if out is not None:
            check_out(out)  # a file, a foreign folder, the current one: refused before computing
        with contextlib.ExitStack() as stack:
            # A failure to write (a full disk, a read-only folder) is one line, exit 2,
            # with --out unchanged (cli._errors.staged_out).
            staging = None if out is None else stack.enter_context(staged_out(out))
            rates = an.periodic_decay_rate(K, L, tau)
            if velocity_log is not None:
                stats = an.dwell_time_statistics(
                    t, w, deadband=deadband, required_dwell_time=result.dwell_time_bound
                )
            names: list[str] = []
            if staging is not None:
                from frictionlab.plotting.analysis import (
                    plot_decay_rate_curve,
                    plot_dwell_time_histogram,
                    plot_exponential_bound_tradeoff,
                )

                curve = an.decay_rate_curve(K, L, tau, seed=seed)
                names += [p.name for p in plot_decay_rate_curve(curve, staging)]
                deltas, M = an.exponential_bound_tradeoff(K, L)
                names += [
                    p.name
                    for p in plot_exponential_bound_tradeoff(deltas, M, result.delta, staging)
                ]
                if stats is not None:
                    names += [p.name for p in plot_dwell_time_histogram(stats, staging)]
        figures = [str(out / name) for name in names]

        payload: dict[str, Any] = {
            "K": result.K,
            "L": result.L,
            "eigenvalues": [[z.real, z.imag] for z in result.eigenvalues],
            "spectral_abscissa": result.spectral_abscissa,
            "common_lyapunov_residual": result.common_lyapunov_residual,
            "observable": result.observable,
            "M": result.M,
            "delta": result.delta,
            "dwell_time_bound": result.dwell_time_bound,
            "decay_rate": [[float(a), float(b)] for a, b in zip(tau, rates, strict=True)],
            "figures": figures,
        }
        if stats is not None:
            payload["dwell_time"] = {
                "file": str(velocity_log),
                "deadband": stats.deadband,
                "switch_count": stats.count,
                "minimum": stats.minimum,
                "median": stats.median,
                "mean": stats.mean,
                "required_dwell_time": stats.required_dwell_time,
                "satisfies_dwell_condition": stats.satisfies_dwell_condition,
                "sample_interval": stats.sample_interval,
                "resolved": stats.resolved,
                "intervals_sorted": stats.intervals.tolist(),
                "distribution": _distribution(stats),
            }
        if as_json:
            typer.echo(json.dumps(_finite(payload)))
            return
        eig = ", ".join(f"{z.real:.6g}{z.imag:+.6g}j" for z in result.eigenvalues)
        rows = [
            ("eigenvalues of A_1, A_2 (1/s)", eig),
            ("time-invariant decay rate α = −max Re λ (1/s)", f"{result.spectral_abscissa:.6g}"),
            ("common Lyapunov residual (21), relative", f"{result.common_lyapunov_residual:.3g}"),
            ("(A_i, C) observable, C = [√(2K), 0] (22)", "yes" if result.observable else "no"),
            ("M of (30), ‖e^{A_i t}‖ ≤ M e^{−δt}", f"{result.M:.6g}"),
            ("δ of (30), minimising ln M/δ (1/s)", f"{result.delta:.6g}"),
            ("dwell-time bound (32) ln M/δ (s)", f"{result.dwell_time_bound:.6g}"),
        ]
        for k in sorted({0, len(tau) // 4, len(tau) // 2, 3 * len(tau) // 4, len(tau) - 1}):
            rows.append((f"periodic decay rate at τ = {tau[k]:.4g} s (1/s)", f"{rates[k]:.6g}"))
        if stats is not None:
            verdict = {
                True: "holds",
                False: "does not hold (only sufficient: stability may still hold)",
                None: "undetermined (< 2 switches)",
            }
            rows += [
                (
                    f"switches in {velocity_log.name} (deadband {deadband:g} rad/s)",
                    str(stats.count),
                ),
                ("minimum interval between switches (s)", f"{stats.minimum:.6g}"),
                ("median interval (s)", f"{stats.median:.6g}"),
                (
                    "interval quantiles 0/10/25/50/75/90/100 % (s)",
                    " / ".join(f"{v:.4g}" for v in _distribution(stats)["quantiles"].values())
                    or "–",
                ),
                (
                    f"histogram, {stats.histogram_counts.size} bins "
                    f"[{_edge(stats, 0)}, {_edge(stats, -1)}] s",
                    " ".join(str(c) for c in stats.histogram_counts) or "–",
                ),
                ("Prop. 2.2 condition τ_D > ln M/δ", verdict[stats.satisfies_dwell_condition]),
            ]
            if stats.resolved is False:
                rows.append(
                    (
                        "resolution",
                        f"the shortest interval is within {stats.RESOLUTION_SAMPLES:g} samples "
                        f"({stats.sample_interval:.4g} s apart): the log may hide faster "
                        "switching; record it at a higher rate",
                    )
                )
        rows += [("figure", f) for f in figures]
        _print_table(f"Switching error system (13), K = {K:g}, L = {L:g}", rows)
