"""Issue 19, item 2: ``examples/sampled_control.py`` writes its figure and its table.

Run short and coarse (0.3 s at 10 µs, the coarsest step the LuGre bristles allow); the
docs' table is its full run (20 s at 1 µs).
"""

import subprocess
import sys
from pathlib import Path

EXAMPLE = Path(__file__).resolve().parents[2] / "examples" / "sampled_control.py"


def test_the_example_writes_the_figure_and_the_table_of_three_loops(tmp_path):
    out = tmp_path / "sampled"
    run = subprocess.run(
        [sys.executable, str(EXAMPLE), "--out", str(out), "--t-end", "0.3", "--dt", "1e-5"],
        capture_output=True, text=True, check=False, timeout=600,
    )  # fmt: skip
    assert run.returncode == 0, run.stderr
    rows = (out / "sampled.csv").read_text(encoding="utf-8").splitlines()
    assert [row.split(",")[0] for row in rows[1:]] == [
        "continuous", "10 kHz sampled", "1 kHz sampled",
    ]  # fmt: skip
    itae = [float(row.split(",")[1]) for row in rows[1:]]
    assert len(set(itae)) == 3 and all(v > 0 for v in itae)  # three different loops
    assert (out / "sampled.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert (out / "sampled.svg").is_file() and (out / "sampled.md").is_file()
