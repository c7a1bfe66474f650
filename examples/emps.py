"""Friction of a real axis: every frictionlab estimator on the EMPS record.

Reads ``../shared/data/emps/DATA_EMPS.mat`` (the EMPS benchmark of Janot, Gautier and
Brunot, 2019: a ball-screw axis, position from the motor encoder, force = gtau·vir),
identifies its friction by inverse-model least squares (Butterworth and Savitzky–Golay
derivatives) and by the three streaming observers run offline, and prints each method
against the authors' published symmetric IDIM-LS identification with the relative force
reconstruction error ``‖u − û‖/‖u‖`` of each. With ``--out DIR`` it also writes what
``frictionlab estimate`` writes, the figures with the published values drawn in.

Run: ``python examples/emps.py [--data PATH] [--out DIR] [--markdown]``.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from frictionlab.estimation import OBSERVER_KEYS, estimate_friction
from frictionlab.io import atomic_directory, read_log
from frictionlab.io.estimates import write_estimate_files
from frictionlab.plotting.estimates import save_estimate_figures

DATA = Path(__file__).resolve().parents[1].parent / "shared" / "data" / "emps" / "DATA_EMPS.mat"
PUBLISHED = {"inertia": 95.1089, "viscous": 203.5034, "coulomb": 20.3935, "offset": -3.1648}
"""Symmetric IDIM-LS of the benchmark's authors: M kg, Fv N·s/m, Fc N, offset N."""
GTAU = 35.15065188  # N/V, the record's drive gain (its variable gtau)
TERMS = ("inertia", "coulomb", "viscous", "offset")


def rows(data: Path) -> tuple[list[tuple[str, dict, float]], object]:
    """(label, term -> value, force error) for every method, and the default run."""
    log = read_log(data, "time=t,position=qm,input=vir", input_gain=GTAU, axis="linear")
    main = estimate_friction(log)  # Butterworth 100 Hz + central differences, as the authors
    savgol = estimate_friction(log, method="savgol", observers=())
    asym = estimate_friction(log, terms=("coulomb_positive", "coulomb_negative", "viscous"),
                             observers=())  # fmt: skip
    out = [("published IDIM-LS (Janot et al. 2019)", PUBLISHED, float("nan"))]
    out.append(("least squares, Butterworth", main.least_squares.values,
                main.errors["least_squares"]))  # fmt: skip
    out.append(("least squares, Savitzky–Golay", savgol.least_squares.values,
                savgol.errors["least_squares"]))  # fmt: skip
    J = main.inertia
    for name, label in (("multi-parameter", "multi-parameter observer"),
                        ("adaptive", "adaptive observer (paper)"),
                        ("friedland-park", "Friedland–Park observer")):  # fmt: skip
        values = dict(main.observers[name].values)  # the observers take J, not estimate it
        out.append((f"{label}, J = {J:.4f} kg from LS", values,
                    main.errors[OBSERVER_KEYS[name]]))  # fmt: skip
    a = asym.least_squares.values
    out.append(
        (
            f"least squares, Coulomb per direction: Fc+ {a['coulomb_positive']:.4g}, "
            f"Fc− {a['coulomb_negative']:.4g} N",
            a,
            asym.errors["least_squares"],
        )
    )
    return out, main


def table(results: list[tuple[str, dict, float]], markdown: bool) -> str:
    head = ["method", "M [kg]", "Fc [N]", "Fv [N·s/m]", "offset [N]", "force error"]
    lines = []
    if markdown:
        lines += ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    else:
        lines.append(f"{head[0]:62s}" + "".join(f"{h:>18s}" for h in head[1:]))
    for label, values, error in results:
        cells = []
        for term in TERMS:
            if term not in values:
                cells.append("–")
                continue
            value = values[term]
            deviation = 100 * (value / PUBLISHED[term] - 1)
            cells.append(f"{value:.4f}" if label.startswith("published")
                         else f"{value:.4f} ({deviation:+.1f} %)")  # fmt: skip
        cells.append("–" if error != error else f"{100 * error:.2f} %")
        if markdown:
            lines.append("| " + " | ".join([label, *cells]) + " |")
        else:
            lines.append(f"{label:62s}" + "".join(f"{c:>18s}" for c in cells))
    return "\n".join(lines)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--data", type=Path, default=DATA)
    parser.add_argument("--out", type=Path, default=None, help="write files and figures here")
    parser.add_argument("--markdown", action="store_true", help="print a Markdown table")
    args = parser.parse_args()
    results, main_run = rows(args.data)
    print(table(results, args.markdown))
    print(
        "(deviations from the published values; force error ‖u − û‖/‖u‖ with û = M q'' + "
        "F̂(q'), F̂ the final model, over the samples free of filter transients)"
    )
    if args.out is not None:
        with atomic_directory(args.out) as staging:
            write_estimate_files(main_run, staging)
            reference = {k: v for k, v in PUBLISHED.items() if k != "inertia"}
            save_estimate_figures(main_run, staging, reference=reference)
        print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
