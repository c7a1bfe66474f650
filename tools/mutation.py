"""Mutation testing of frictionlab's numerical core with cosmic-ray.

Usage (from the repository root, with the project's virtual environment)::

    .venv/bin/python tools/mutation.py                 # every target below
    .venv/bin/python tools/mutation.py control design  # some of them
    .venv/bin/python tools/mutation.py --list          # the targets and their tests

The script installs cosmic-ray into the running interpreter's environment when it is
missing (``pip install "cosmic-ray>=8.7"``; the test command never needs it), copies the
working tree to a scratch folder (``--work``, default ``/tmp/frictionlab-mutation``) so
that mutants never touch the checkout, and for each target runs cosmic-ray's
``init``/``exec`` with the few test files that cover the module. A mutant is *killed*
when that test command fails (or runs past the timeout), *survives* when it passes.

Each target's summary and its survivors (file, line, operator, diff) are written to
``<work>/<target>.json`` and printed; ``docs/testing.md`` lists them with the reason each
surviving mutant is equivalent.

Operators: cosmic-ray's full set replaces every arithmetic operator by every other one
(eleven mutants per ``+``), most of them bit operations that a float expression cannot
survive; the script keeps the mutations a slip of the pen makes (see ``KEEP``): an
arithmetic operator by its inverse (``+``↔``-``, ``*``↔``/``, ``**``→``*``), a comparison
across its boundary (``<``↔``<=``) or negated (``<``→``>=``, ``==``↔``!=``), a sign
dropped or flipped, ``not`` added, ``and``↔``or``, ``True``↔``False``, a number changed
by ±1, a loop made to run zero times, ``break``↔``continue``, an ``except`` clause
disabled.

The kernel (numba) is mutated only in its right-hand side and metrics and tested with
``NUMBA_DISABLE_JIT=1`` on short problems (``tests/sim/test_kernel_independent.py``), so
that a mutant costs a pure-Python run instead of a recompilation.
"""

from __future__ import annotations

import argparse
import ast
import json
import os
import re
import shutil
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

KEEP = re.compile(
    r"core/("
    r"ReplaceBinaryOperator_(Add_Sub|Sub_Add|Mul_Div|Div_Mul|Pow_Mul|FloorDiv_Mul)"
    r"|ReplaceComparisonOperator_(Lt_LtE|LtE_Lt|Gt_GtE|GtE_Gt|Lt_GtE|LtE_Gt|Gt_LtE|GtE_Lt"
    r"|Eq_NotEq|NotEq_Eq|Is_IsNot|IsNot_Is)"
    r"|ReplaceUnaryOperator_(USub_UAdd|Delete_USub|Delete_Not)"
    r"|AddNot|ReplaceTrueWithFalse|ReplaceFalseWithTrue|ReplaceAndWithOr|ReplaceOrWithAnd"
    r"|ReplaceBreakWithContinue|ZeroIterationForLoop|NumberReplacer|ExceptionReplacer"
    r")$"
)

PYTEST = "{python} -m pytest -x -q -p no:cacheprovider"

# target -> module, the tests that cover it, extra environment, functions to mutate (None:
# the whole module), timeout of one test run (s).
TARGETS: dict[str, dict] = {
    "itae": {
        "module": "src/frictionlab/control/itae.py",
        "tests": ["tests/control"],
        "timeout": 60,
    },
    "pid": {
        "module": "src/frictionlab/control/pid.py",
        "tests": ["tests/control", "tests/sim/test_linear_closed_loop.py"],
        "timeout": 120,
    },
    "kernel": {
        "module": "src/frictionlab/sim/kernel.py",
        "tests": ["tests/sim/test_kernel_independent.py"],
        "env": {"NUMBA_DISABLE_JIT": "1"},
        "functions": [
            "sgn",
            "_power",
            "stribeck_torque",
            "friction_torque",
            "compensator_torque",
            "coulomb_estimate",
            "evaluate",
            "_tracking_error",
            "simulate_kernel",
        ],
        "timeout": 120,
    },
    "design": {
        "module": "src/frictionlab/analysis/design.py",
        "tests": [
            "tests/analysis/test_observer_design.py",
            "tests/analysis/test_independent_design.py",
        ],
        # The CLI's subprocess tests (20 s) test the command line, not the design.
        "pytest_args": ["-k", "'not design_cli_refuses_extreme_input'"],
        "timeout": 120,
    },
    "switching": {
        "module": "src/frictionlab/analysis/switching.py",
        "tests": [
            "tests/analysis/test_switching.py",
            "tests/analysis/test_independent_stability.py",
        ],
        "timeout": 120,
    },
}
# Before the split of issue 11 (item 5), analysis/decay.py was one module.
# The two slowest tests (20 s: determinism for a seed, the curve's cost rule) are left out
# of the mutation command; they test reproducibility and cost, not the numbers.
_DECAY_FAST = ["-k", "'not deterministic_for_a_seed and not only_where_affordable'"]
TARGETS["decay"] = {
    "module": "src/frictionlab/analysis/decay.py",
    "tests": ["tests/analysis/test_decay_rate.py"],
    "pytest_args": _DECAY_FAST,
    "timeout": 180,
}
# analysis/decay/ is split by topic (issue 11, item 5); each part is its own target.
for _name in ("periodic", "monte_carlo", "lower_bound", "injection", "dwell_models"):
    TARGETS[f"decay.{_name}"] = {
        "module": f"src/frictionlab/analysis/decay/{_name}.py",
        "tests": ["tests/analysis/test_decay_rate.py", "tests/analysis/test_independent_decay.py"],
        "pytest_args": _DECAY_FAST,
        "timeout": 180,
    }


def ensure_cosmic_ray() -> None:
    """Install cosmic-ray into this interpreter's environment when it is missing."""
    try:
        import cosmic_ray  # noqa: F401
    except ImportError:
        subprocess.run(
            [sys.executable, "-m", "pip", "install", "-q", "cosmic-ray>=8.7"], check=True
        )


def copy_tree(work: Path, rev: str | None) -> Path:
    """Copy the working tree (tracked and untracked, not ignored files) to ``work/tree``.

    With ``rev``, copy that commit's tree instead (to measure an earlier state).
    """
    tree = work / "tree"
    if tree.exists():
        shutil.rmtree(tree)
    if rev is not None:
        tree.mkdir(parents=True)
        archive = subprocess.run(
            ["git", "archive", rev], cwd=ROOT, check=True, capture_output=True
        ).stdout
        subprocess.run(["tar", "-x", "-C", str(tree)], input=archive, check=True)
        return tree
    files = subprocess.run(
        ["git", "ls-files", "-co", "--exclude-standard", "-z"],
        cwd=ROOT,
        check=True,
        capture_output=True,
    ).stdout.split(b"\0")
    for name in files:
        if not name:
            continue
        src = ROOT / os.fsdecode(name)
        if not src.is_file():
            continue
        dst = tree / os.fsdecode(name)
        dst.parent.mkdir(parents=True, exist_ok=True)
        shutil.copy2(src, dst)
    return tree


def function_lines(path: Path, names: list[str]) -> list[tuple[int, int]]:
    """Line ranges (1-based, inclusive) of the top-level functions ``names`` in ``path``."""
    tree = ast.parse(path.read_text())
    ranges = [
        (node.lineno, node.end_lineno)
        for node in tree.body
        if isinstance(node, ast.FunctionDef) and node.name in names
    ]
    missing = set(names) - {node.name for node in tree.body if isinstance(node, ast.FunctionDef)}
    if missing:
        raise SystemExit(f"{path}: no function {sorted(missing)}")
    return ranges


def filter_session(
    db_path: Path, ranges: list[tuple[int, int]] | None, sample: int | None, seed: int
) -> tuple[int, int, int]:
    """Mark every mutant outside ``KEEP`` or outside ``ranges`` as skipped.

    With ``sample``, keep only that many of the rest, drawn uniformly with ``seed`` (the
    kill rate is then an estimate; ``docs/testing.md`` gives its binomial interval).
    """
    import random

    from cosmic_ray.work_db import WorkDB, use_db
    from cosmic_ray.work_item import WorkerOutcome, WorkResult

    kept = skipped = 0
    with use_db(str(db_path), WorkDB.Mode.open) as db:
        items = sorted(db.pending_work_items, key=lambda item: item.job_id)
        eligible = [
            item.job_id
            for item in items
            if all(KEEP.match(m.operator_name) for m in item.mutations)
            and (
                ranges is None
                or all(any(lo <= m.start_pos[0] <= hi for lo, hi in ranges) for m in item.mutations)
            )
        ]
        chosen = set(eligible)
        if sample is not None and sample < len(eligible):
            # Drawn by the mutation's place and operator, not cosmic-ray's random job id,
            # so the same source and seed give the same sample on every run.
            where = {
                item.job_id: [(m.start_pos, m.operator_name, m.occurrence) for m in item.mutations]
                for item in items
            }
            ordered = sorted(eligible, key=lambda job: where[job])
            chosen = set(random.Random(seed).sample(ordered, sample))
        for item in items:
            reason = None if item.job_id in chosen else "not sampled"
            for mutation in item.mutations:
                if not KEEP.match(mutation.operator_name):
                    reason = "operator not in KEEP"
                elif ranges is not None and not any(
                    lo <= mutation.start_pos[0] <= hi for lo, hi in ranges
                ):
                    reason = "outside the mutated functions"
            if reason:
                skipped += 1
                db.set_result(
                    item.job_id,
                    WorkResult(output=reason, worker_outcome=WorkerOutcome.SKIPPED),
                )
            else:
                kept += 1
    return kept, skipped, len(eligible)


def summarise(db_path: Path, tree: Path) -> dict:
    """Counts and survivors of a finished session."""
    from cosmic_ray.work_db import WorkDB, use_db
    from cosmic_ray.work_item import TestOutcome, WorkerOutcome

    killed = survived = incompetent = 0
    survivors = []
    with use_db(str(db_path), WorkDB.Mode.open) as db:
        for item, result in db.completed_work_items:
            if result.worker_outcome == WorkerOutcome.SKIPPED:
                continue
            if result.worker_outcome != WorkerOutcome.NORMAL:
                incompetent += 1  # the mutant could not even be imported or run
                continue
            if result.test_outcome == TestOutcome.SURVIVED:
                survived += 1
                mutation = item.mutations[0]
                survivors.append(
                    {
                        "line": mutation.start_pos[0],
                        "operator": mutation.operator_name,
                        "occurrence": mutation.occurrence,
                        "diff": result.diff,
                    }
                )
            else:
                killed += 1
    total = killed + survived
    return {
        "killed": killed,
        "survived": survived,
        "incompetent": incompetent,
        "kill_rate": killed / total if total else None,
        "survivors": sorted(survivors, key=lambda s: s["line"]),
    }


def run_target(
    name: str, spec: dict, tree: Path, work: Path, sample: int | None = None, seed: int = 0
) -> dict:
    module = tree / spec["module"]
    if not module.exists():
        print(f"{name}: {spec['module']} is not in this tree; skipped", flush=True)
        return {}
    present = [t for t in spec["tests"] if (tree / t).exists()]
    if not present:
        print(f"{name}: none of its tests {spec['tests']} is in this tree; skipped")
        return {}
    tests = " ".join(present + spec.get("pytest_args", []))
    config = work / f"{name}.toml"
    db_path = work / f"{name}.sqlite"
    config.write_text(
        "[cosmic-ray]\n"
        f'module-path = "{spec["module"]}"\n'
        f"timeout = {spec['timeout']}\n"
        "excluded-modules = []\n"
        f'test-command = "{PYTEST.format(python=sys.executable)} {tests}"\n'
        '[cosmic-ray.distributor]\nname = "local"\n'
    )
    env = dict(os.environ, PYTHONPATH=str(tree / "src"), **spec.get("env", {}))
    cr = [sys.executable, "-m", "cosmic_ray.cli"]
    if db_path.exists():
        db_path.unlink()
    subprocess.run([*cr, "init", str(config), str(db_path)], cwd=tree, env=env, check=True)
    ranges = function_lines(module, spec["functions"]) if "functions" in spec else None
    kept, skipped, eligible = filter_session(db_path, ranges, sample, seed)
    print(f"{name}: {kept} of {eligible} mutants ({skipped} skipped)", flush=True)
    # No stale bytecode: cosmic-ray runs the tests with PYTHONDONTWRITEBYTECODE=1, and a
    # .pyc of the original written in the same second as a same-size mutant would hide it.
    for pyc in (tree / "src").rglob("*.pyc"):
        pyc.unlink()
    start = time.monotonic()
    subprocess.run([*cr, "exec", str(config), str(db_path)], cwd=tree, env=env, check=True)
    summary = summarise(db_path, tree)
    summary.update(
        target=name,
        module=spec["module"],
        tests=present,
        mutants=kept,
        eligible=eligible,
        sample=sample,
        seed=seed,
        seconds=round(time.monotonic() - start),
    )
    (work / f"{name}.json").write_text(json.dumps(summary, indent=2))
    rate = summary["kill_rate"]
    print(
        f"{name}: killed {summary['killed']} / {summary['killed'] + summary['survived']}"
        f" = {100 * rate:.1f} %  (incompetent {summary['incompetent']},"
        f" {summary['seconds']} s)"
        if rate is not None
        else f"{name}: no mutants",
        flush=True,
    )
    for s in summary["survivors"]:
        print(f"  survived line {s['line']} {s['operator']}", flush=True)
    return summary


def report(work: Path) -> int:
    """Print each session's kill rate so far and its survivors' diffs."""
    from cosmic_ray.work_db import WorkDB, use_db

    for db_path in sorted(work.glob("*.sqlite")):
        with use_db(str(db_path), WorkDB.Mode.open) as db:
            pending = sum(1 for _ in db.pending_work_items)
        summary = summarise(db_path, work)
        done = summary["killed"] + summary["survived"]
        rate = f"{100 * summary['kill_rate']:.1f} %" if done else "n/a"
        print(f"{db_path.stem}: killed {summary['killed']} / {done} = {rate}, {pending} pending")
        for s in summary["survivors"]:
            changed = [
                line
                for line in s["diff"].splitlines()
                if line[:1] in "+-" and not line.startswith(("+++", "---"))
            ]
            print(f"  line {s['line']} {s['operator']}: " + " | ".join(changed))
    return 0


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("targets", nargs="*", help=f"some of {', '.join(TARGETS)}")
    parser.add_argument("--work", type=Path, default=Path("/tmp/frictionlab-mutation"))
    parser.add_argument(
        "--sample", type=int, help="mutate a random sample of this many mutants per target"
    )
    parser.add_argument("--seed", type=int, default=0, help="seed of --sample")
    parser.add_argument("--rev", help="mutate this commit's tree instead of the checkout")
    parser.add_argument("--list", action="store_true", help="print the targets and exit")
    parser.add_argument(
        "--report",
        action="store_true",
        help="summarise the sessions in --work (finished or not: the mutants done so far)",
    )
    args = parser.parse_args(argv)
    if args.report:
        return report(args.work)
    if args.list:
        for name, spec in TARGETS.items():
            print(f"{name:24s} {spec['module']:45s} {' '.join(spec['tests'])}")
        return 0
    unknown = set(args.targets) - set(TARGETS)
    if unknown:
        parser.error(f"unknown targets {sorted(unknown)}; choose from {', '.join(TARGETS)}")
    ensure_cosmic_ray()
    args.work.mkdir(parents=True, exist_ok=True)
    tree = copy_tree(args.work, args.rev)
    for name in args.targets or list(TARGETS):
        run_target(name, TARGETS[name], tree, args.work, args.sample, args.seed)
    return 0


if __name__ == "__main__":
    sys.exit(main())
