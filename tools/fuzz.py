"""Run the fuzz suite (``tests/fuzz``) with a longer budget and a chosen seed.

The normal test suite runs each fuzz test with a small fixed budget
(``derandomize=True``). This runs the same strategies and the same contract with
``--examples`` cases per test and hypothesis seeded with ``--seed``::

    python tools/fuzz.py --examples 500 --seed 7

A failure prints hypothesis's shrunk example and the command line that broke the
contract; exit status is pytest's (0 when every case kept the contract).
"""

from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--examples", type=int, default=500, help="cases per fuzz test")
    parser.add_argument("--seed", type=int, default=0, help="hypothesis seed")
    parser.add_argument("pytest_args", nargs="*", help="more pytest arguments, after --")
    opts = parser.parse_args()
    if opts.examples < 1:
        parser.error("--examples must be >= 1")
    os.environ["FRICTIONLAB_FUZZ_EXAMPLES"] = str(opts.examples)
    return pytest.main(
        [
            str(ROOT / "tests" / "fuzz"),
            f"--hypothesis-seed={opts.seed}",
            "--hypothesis-show-statistics",
            "-q",
            *opts.pytest_args,
        ]
    )


if __name__ == "__main__":
    sys.exit(main())
