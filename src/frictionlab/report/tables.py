"""The reproduction's tables: PID gains (72)–(73) against (78)–(81), metrics, design table.

A :class:`Table` holds formatted cells; :mod:`frictionlab.report.render` turns it into
Markdown or HTML, :func:`write_csv` into a CSV file with full-precision numbers.
"""

from __future__ import annotations

import csv
import io
import math
from dataclasses import dataclass
from pathlib import Path

from frictionlab.control.itae import itae_pid_gains
from frictionlab.io.atomic import write_text_atomic
from frictionlab.report.runs import CASES, MODES, Reproduction
from frictionlab.sim.paper import PAPER_PLANT

__all__ = [
    "PRINTED_PID",
    "Table",
    "design_table",
    "friedland_park_table",
    "metrics_table",
    "pid_table",
    "printed_gain_differences",
    "write_csv",
]

#: The paper's printed PID coefficients: (78)–(79) for ωn = 62.8, (80)–(81) for 220 rad/s.
PRINTED_PID: dict[float, dict[str, float]] = {
    62.8: {"Kp": 3.28, "Kd": 0.04, "Ki": 95.66},
    220.0: {"Kp": 40.16, "Kd": 0.15, "Ki": 4107.53},
}


@dataclass(frozen=True)
class Table:
    """A table: a title, column headers, rows of values (float, int, str or None).

    Attributes
    ----------
    title : str
    header : list of str
    rows : list of list
        Raw values; :meth:`cells` formats them.
    digits : int
        Significant digits of floats in :meth:`cells`.
    """

    title: str
    header: list[str]
    rows: list[list[float | int | str | None]]
    digits: int = 4

    def cells(self) -> list[list[str]]:
        """The rows as strings (floats to ``digits`` significant digits, None as "—")."""
        return [[_fmt(v, self.digits) for v in row] for row in self.rows]


def _fmt(value: float | int | str | None, digits: int) -> str:
    if value is None:
        return "—"
    if isinstance(value, bool | str):
        return str(value)
    if isinstance(value, int):
        return str(value)
    if not math.isfinite(value):
        return str(value)
    return f"{value:.{digits}g}"


def write_csv(table: Table, path: str | Path) -> Path:
    """Write ``table`` to ``path`` as CSV (raw values, ``repr`` precision), atomically."""
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(table.header)
    for row in table.rows:
        writer.writerow(["" if v is None else v for v in row])
    return write_text_atomic(path, buffer.getvalue())


def printed_gain_differences(
    wn: float, printed: dict[str, float]
) -> dict[str, tuple[float, float, float]]:
    """Per gain, ``(derived by (72) at wn, printed, printed − derived in % of derived)``."""
    Kp, Ki, Kd = itae_pid_gains(PAPER_PLANT.J, wn)
    derived = {"Kp": Kp, "Kd": Kd, "Ki": Ki}
    return {
        name: (
            derived[name],
            printed[name],
            (printed[name] - derived[name]) / derived[name] * 100.0,
        )
        for name in ("Kp", "Kd", "Ki")
    }


def pid_table() -> Table:
    """PID and pre-filter coefficients by (72)–(73) beside the printed (78)–(81).

    The pre-filter (73) ``H(s) = Ki / (Kd s² + Kp s + Ki)`` has the same coefficients.
    """
    rows: list[list] = []
    for wn, printed in PRINTED_PID.items():
        for name, (value, paper, off) in printed_gain_differences(wn, printed).items():
            rows.append([wn, name, value, paper, off])
    return Table(
        title="PID and pre-filter coefficients: derived by (72)–(73) against printed (78)–(81)",
        header=["ωn (rad/s)", "gain", "derived (72)", "printed", "printed − derived (%)"],
        rows=rows,
    )


def metrics_table(rep: Reproduction) -> Table:
    """ITAE, IAE, RMS, max error, final â_c and the ITAE improvement over no compensation."""
    rows: list[list] = []
    for case in CASES:
        none = rep.results[(case, "none")].metrics.itae
        for mode in MODES:
            m = rep.results[(case, mode)].metrics
            rows.append(
                [
                    case,
                    mode,
                    m.itae,
                    m.iae,
                    m.rms_error * 1e3,
                    m.max_abs_error * 1e3,
                    m.final_a_c_hat,
                    none / m.itae,
                ]
            )
    return Table(
        title="Tracking metrics over 20 s, every case and mode",
        header=[
            "case",
            "mode",
            "ITAE (rad·s²)",
            "IAE (rad·s)",
            "RMS e (mrad)",
            "max |e| (mrad)",
            "final â_c (rad/s²)",
            "ITAE(none)/ITAE",
        ],
        rows=rows,
    )


def design_table(rep: Reproduction) -> Table:
    """Figure 3: each design's K, L, ζ, ωn, theoretical and simulated Ts and PO.

    Theory: (64) for ζ < 1, (66) at ζ = 1, the exact over-damped settling time for
    ζ > 1 (the paper gives no rule there); (65) for the overshoot. Simulated Ts*, PO*:
    2 % settling time and percent overshoot of â_c(t) towards Fc/J from t = 0.
    """
    rows: list[list] = []
    for design, result in rep.designs:
        ts_sim = result.metrics.a_c_hat_settling_time
        po_sim = result.metrics.a_c_hat_overshoot_percent
        rows.append(
            [
                design.zeta,
                design.wn,
                design.K,
                design.L,
                design.settling_time,
                design.settling_time_rule,
                design.exact_settling_time,
                ts_sim,
                None if ts_sim is None else ts_sim - design.settling_time,
                design.overshoot_percent,
                po_sim,
                None if po_sim is None else po_sim - design.overshoot_percent,
            ]
        )
    return Table(
        title="Observer designs (62)–(66) against simulation (figure 3)",
        header=[
            "ζ",
            "ωn (rad/s)",
            "K (1/s)",
            "L (1/s²)",
            "Ts theory (s)",
            "rule",
            "Ts exact 2nd order (s)",
            "Ts* simulated (s)",
            "Ts* − Ts (s)",
            "PO theory (%)",
            "PO* simulated (%)",
            "PO* − PO (%)",
        ],
        rows=rows,
    )


def friedland_park_table(rep: Reproduction) -> Table:
    """The adaptive observer beside the Friedland–Park observer (Remark 2.6), every case."""
    rows: list[list] = []
    for case in CASES:
        for mode in ("adaptive", "friedland-park"):
            res = rep.results[(case, mode)]
            m = res.metrics
            rows.append(
                [
                    case,
                    mode,
                    m.itae,
                    m.rms_error * 1e3,
                    m.final_a_c_hat,
                    res.coulomb_target,
                    m.a_c_hat_settling_time,
                    m.a_c_hat_overshoot_percent,
                ]
            )
    return Table(
        title="Adaptive observer (K = 72, L = 1296) against Friedland–Park (g = 36|w|)",
        header=[
            "case",
            "observer",
            "ITAE (rad·s²)",
            "RMS e (mrad)",
            "final â_c (rad/s²)",
            "Fc/J (rad/s²)",
            "â_c 2 % settling (s)",
            "â_c overshoot (%)",
        ],
        rows=rows,
    )
