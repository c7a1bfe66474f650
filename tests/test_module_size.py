"""No module of the package is over 500 lines without a reason written at its top."""

from pathlib import Path

PACKAGE = Path(__file__).resolve().parents[1] / "src" / "frictionlab"
LIMIT = 500


def test_modules_are_short_or_say_why():
    long = []
    for path in sorted(PACKAGE.rglob("*.py")):
        lines = path.read_text(encoding="utf-8").splitlines()
        # The reason is a sentence "Over 500 lines: ..." in the module docstring's first
        # 40 lines, where a reader opening the file sees it.
        if len(lines) > LIMIT and not any(
            line.startswith("Over 500 lines:") for line in lines[:40]
        ):
            long.append(f"{path.relative_to(PACKAGE)} ({len(lines)} lines)")
    assert long == []
