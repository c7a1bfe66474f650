"""What a 1 kHz controller's sensors do to the paper's LuGre case (issue 19, item 2).

The paper's LuGre plant with the adaptive observer (``paper-lugre-62.8-adaptive``: ITAE
PID wn = 62.8 rad/s, K = 72, L = 1296, square wave 0.02 rad at 0.1 Hz), sampled at
``Ts = 1 ms`` (controller and observer, zero-order hold on u), run with each sensor
effect of ``[sensor]`` alone as it grows:

* encoder counts per revolution, velocity by backward difference (resolution q/Ts);
* Gaussian velocity noise (the plant's velocity plus noise, seeded);
* a measurement delay of whole samples;
* the same delays with the predictor (the plant model and the observer's estimate).

Writes ``sensor-effects.png``/``.svg`` (the estimate and the tracking error against
time, one column per effect), ``sensor-effects.csv`` and ``sensor-effects.md`` (ITAE,
final estimate, its error against Fc/J, RMS error) into ``--out`` (one atomic folder),
and prints the table. ``docs/sensor-effects.md`` shows and discusses them.

Run: ``python examples/sensor_effects.py --out sensor-effects [--t-end 20] [--dt 1e-6]``
(one run after the other; a run whose loop the effect destabilises is reported as
diverged, with the time). ``--quick`` runs 10 s at dt = 2 µs.
"""

from __future__ import annotations

import argparse
import csv
import io
import math
import re
import time
from pathlib import Path

from frictionlab.errors import SimulationError
from frictionlab.io.atomic import atomic_directory
from frictionlab.plotting.sensors import plot_sensor_effects
from frictionlab.sim import get_scenario, simulate

BASE = "paper-lugre-62.8-adaptive"
TS = 1e-3
"""Sample time of the controller and the observer, s (1 kHz)."""
SEED = 1

#: (effect, [(label, [sensor] table or None)]), weakest first.
EFFECTS = (
    (
        "encoder, velocity by difference",
        [("ideal sensor", None)]
        + [
            (
                f"2^{b} counts/rev (q/Ts = {2 * math.pi / 2**b / TS:.3g} rad/s)",
                {"counts_per_rev": 2**b, "velocity": "difference"},
            )
            for b in (22, 20, 18, 16)
        ],  # fmt: skip
    ),
    (
        "velocity noise",
        [("ideal sensor", None)]
        + [
            (f"std {s:g} rad/s", {"velocity_noise": s, "seed": SEED})
            for s in (1e-3, 3e-3, 1e-2, 3e-2)
        ],
    ),
    (
        "measurement delay",
        [("ideal sensor", None)] + [(f"{d:g} ms", {"delay": d * 1e-3}) for d in (1, 2, 5, 10)],
    ),
    (
        "delay, with the predictor",
        [("ideal sensor", None)]
        + [(f"{d:g} ms, predicted", {"delay": d * 1e-3, "predictor": True}) for d in (1, 2, 5, 10)],
    ),
)


def scenarios(t_end: float, dt: float):
    """Every run of :data:`EFFECTS` as ``(effect, label, scenario)``."""
    base = get_scenario(BASE).with_values(
        {"controller.sample_time": TS, "settings.t_end": t_end, "settings.dt": dt}
    )
    runs = []
    for effect, levels in EFFECTS:
        for label, sensor in levels:
            values = {"name": f"{BASE}-{effect}-{label}"[:120]}
            if sensor is not None:
                values["sensor"] = sensor
            runs.append((effect, label, base.with_values(values)))
    return runs


def run_all(runs) -> tuple[list, list[str]]:
    """Each run's result, or None and the time it diverged at (a delay can destabilise
    the loop: the state becomes non-finite and the engine stops it)."""
    results, notes = [], []
    for _, _, scenario in runs:
        try:
            results.append(simulate(scenario))
            notes.append("")
        except SimulationError as exc:
            # Non-finite, or so fast that the LuGre bristle mode outran RK4's limit.
            at = re.search(r"step from t = ([0-9.e+-]+) s", str(exc))
            peak = re.search(r"peak speed \|w\| = ([0-9.e+-]+) rad/s", str(exc))
            results.append(None)
            if at:
                notes.append(f"diverged at t = {float(at.group(1)):.3g} s")
            elif peak:
                notes.append(f"diverged (speed reached {float(peak.group(1)):.3g} rad/s)")
            else:
                notes.append(f"failed: {exc}")
    return results, notes


def table(runs, results, notes) -> list[dict]:
    """One row per run: ITAE, final estimate and its error against Fc/J, RMS error."""
    rows = []
    for (effect, label, scenario), result, note in zip(runs, results, notes, strict=True):
        row = {"effect": effect, "level": label, "note": note}
        if result is None:
            rows.append(row)
            continue
        m = result.metrics
        target = scenario.coulomb_target
        row.update(
            itae_rad_s2=m.itae,
            final_a_c_hat_rad_s2=m.final_a_c_hat,
            a_c_hat_error_percent=100.0 * (m.final_a_c_hat - target) / target,
            rms_error_rad=m.rms_error,
        )
        rows.append(row)
    return rows


def markdown(rows: list[dict]) -> str:
    lines = [
        "| effect | level | ITAE (rad·s²) | final â_c (rad/s²) | â_c − Fc/J (%) | RMS e (mrad) |",
        "|---|---|---|---|---|---|",
    ]
    for r in rows:
        if r["note"]:
            lines.append(f"| {r['effect']} | {r['level']} | {r['note']} | – | – | – |")
            continue
        lines.append(
            f"| {r['effect']} | {r['level']} | {r['itae_rad_s2']:.4g} | "
            f"{r['final_a_c_hat_rad_s2']:.1f} | {r['a_c_hat_error_percent']:+.2f} | "
            f"{1e3 * r['rms_error_rad']:.4f} |"
        )
    return "\n".join(lines) + "\n"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--out", type=Path, required=True, help="output folder (replaced)")
    parser.add_argument("--t-end", type=float, default=20.0, help="simulated time, s")
    parser.add_argument("--dt", type=float, default=1e-6, help="RK4 step, s")
    parser.add_argument("--quick", action="store_true", help="10 s at dt = 2 µs")
    args = parser.parse_args()
    t_end, dt = (10.0, 2e-6) if args.quick else (args.t_end, args.dt)
    runs = scenarios(t_end, dt)
    start = time.process_time()
    results, notes = run_all(runs)
    cpu = time.process_time() - start
    rows = table(runs, results, notes)
    groups, i = [], 0
    for effect, levels in EFFECTS:
        column = []
        for j, (label, _) in enumerate(levels):
            note = notes[i + j]
            column.append((f"{label}: {note}" if note else label, results[i + j]))
        groups.append((effect, column))
        i += len(levels)
    text = markdown(rows)
    with atomic_directory(args.out) as stage:
        plot_sensor_effects(
            groups,
            stage / "sensor-effects.png",
            title=f"Paper LuGre case, adaptive observer, controller and observer at "
            f"{1 / TS:g} Hz (t_end = {t_end:g} s, RK4 dt = {dt:g} s)",
        )
        buffer = io.StringIO()
        fields = ["effect", "level", "note", "itae_rad_s2", "final_a_c_hat_rad_s2",
                  "a_c_hat_error_percent", "rms_error_rad"]  # fmt: skip
        writer = csv.DictWriter(buffer, fieldnames=fields)
        writer.writeheader()
        writer.writerows(rows)
        (stage / "sensor-effects.csv").write_text(buffer.getvalue(), encoding="utf-8")
        (stage / "sensor-effects.md").write_text(text, encoding="utf-8")
    print(text, end="")
    print(f"{len(runs)} runs, {cpu:.1f} CPU s")


if __name__ == "__main__":
    main()
