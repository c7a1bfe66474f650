"""The README's Python example runs as printed (with a shorter horizon)."""

import re
from pathlib import Path

import pytest

README = Path(__file__).resolve().parents[1] / "README.md"


def _python_blocks() -> list[str]:
    return re.findall(r"```python\n(.*?)```", README.read_text(encoding="utf-8"), flags=re.S)


def test_quick_start_has_exactly_two_commands():
    text = README.read_text(encoding="utf-8")
    quick = text.split("## Quick start", 1)[1].split("\n## ", 1)[0]
    commands = re.findall(r"```bash\n(.*?)```", quick, flags=re.S)
    assert len(commands) == 2
    assert all(len(c.strip().splitlines()) == 1 for c in commands)
    assert "<!-- test-command -->" in quick
    assert "pytest" in commands[1]


def test_api_example_runs(tmp_path, monkeypatch):
    example, _ = _python_blocks()
    assert "t_end=20.0" in example
    monkeypatch.chdir(tmp_path)
    namespace: dict = {}
    exec(compile(example.replace("t_end=20.0", "t_end=0.3"), "README.md", "exec"), namespace)
    result = namespace["result"]
    assert result.t[-1] == 0.3
    assert result.metrics.itae > 0
    assert (tmp_path / "lugre-adaptive.png").stat().st_size > 10_000


def test_streaming_observer_example_estimates_what_its_comment_says():
    _, example = _python_blocks()
    namespace: dict = {}
    exec(compile(example, "README.md", "exec"), namespace)
    est = namespace["obs"].estimates
    # The example's log is made with Fc = 20 N, Fv = 200 N·s/m, offset -3 N, and its
    # comment promises them to about 1 %; 0.2 %, 0.03 %, 0.7 % measured when written.
    assert est["coulomb"] == pytest.approx(20.0, rel=0.01)
    assert est["viscous"] == pytest.approx(200.0, rel=0.01)
    assert est["offset"] == pytest.approx(-3.0, rel=0.02)
    trace = namespace["trace"]
    assert trace.F_hat.shape == (namespace["t"].size - 1,)


def test_the_compensator_table_covers_the_catalogue():
    # One row per registered compensator, and every friction model named in the header.
    import frictionlab.sim.scenario  # noqa: F401  (registers every block)
    from frictionlab.friction import FRICTION_MODELS
    from frictionlab.observers import COMPENSATORS

    text = README.read_text(encoding="utf-8")
    section = text.split("## Which compensator for which friction model", 1)[1]
    section = section.split("\n## ", 1)[0]
    rows = [
        line for line in section.splitlines() if line.startswith("| `") and "| `kind`" not in line
    ]
    kinds = [re.match(r"\| `([\w-]+)`", row).group(1) for row in rows]
    assert sorted(kinds) == sorted(COMPENSATORS)
    header = next(line for line in section.splitlines() if line.startswith("| `kind`"))
    assert set(re.findall(r"`([\w-]+)`", header)) - {"kind"} == set(FRICTION_MODELS)
    # Each row has a cell for each column.
    assert all(row.count(" | ") == header.count(" | ") for row in rows)


def test_the_reproduction_times_say_cold_and_warm_and_the_machine():
    text = README.read_text(encoding="utf-8")
    quick = text.split("## Quick start", 1)[1].split("\n## ", 1)[0]
    assert "| `frictionlab reproduce --out DIR` | cold | warm |" in quick
    assert "2-core" in quick and "load average" in quick
