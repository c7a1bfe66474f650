"""Benchmark: the blocks engine against the monolithic kernel of v0.1.0, in one command.

Measures (issue 8, performance):

* ns per RK4 step of the paper's LuGre wn = 62.8 adaptive loop (20 s at dt = 1 us, 2e7
  steps, 1 kHz trace; target <= 80 ns on one core) for the engine of this checkout and
  for v0.1.0's monolithic kernel, and their ratio (target <= 1.10). The tag is extracted
  with ``git archive v0.1.0`` into a temporary folder and run with ``PYTHONPATH`` on its
  ``src`` and its own ``NUMBA_CACHE_DIR`` there; both versions run in child processes
  pinned to the same core, alternately (old, new, old, new, ...), best of ``--repeats``
  each, so load on the machine hits both alike. The two ITAE values are printed: the
  same loop must give the same metrics. Without the tag (a clone without tags: ``git
  fetch --tags``) that part is skipped and says so.
* the cost of running the kernel in chunks (progress, Ctrl-C): the same run in one call
  and in chunks, in one process, alternately; the ratio (target <= 1.02).
* compile time of a block combination: cold (fresh ``NUMBA_CACHE_DIR`` and a fresh
  generated-module cache, in a child process) and then cached (the same folders, a new
  child).

Run: ``python benchmarks/bench_blocks.py [--repeats 3] [--t-end 20] [--json F]``.
Nothing here is a test: targets are printed beside the measurements, not asserted.
"""

from __future__ import annotations

import argparse
import io
import json
import os
import subprocess
import sys
import tarfile
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
TAG = "v0.1.0"
SCENARIO = "paper-lugre-62.8-adaptive"

# One child: load (or compile) the loop, then time whole runs through the public API
# that both versions have (fl.get_scenario, fl.simulate). Prints one JSON line.
_RUN = r"""
import json, math, os, sys, time
cpu = int(sys.argv[4])
if cpu >= 0:
    os.sched_setaffinity(0, {cpu})
t0 = time.perf_counter()
import frictionlab as fl
scenario = fl.get_scenario(sys.argv[1]).with_settings(t_end=float(sys.argv[2]))
fl.simulate(scenario, t_end=1e-3)
first = time.perf_counter() - t0
best, result = math.inf, None
for _ in range(int(sys.argv[3])):
    start = time.perf_counter()
    result = fl.simulate(scenario)
    best = min(best, time.perf_counter() - start)
print(json.dumps({
    "file": fl.__file__, "first_call_s": first, "best_s": best,
    "steps": scenario.settings.n_steps, "itae": result.metrics.itae,
}))
"""


# One child: the chunked run (the engine's default) against one call of the compiled
# loop for the whole run (the first chunk made as long as the run), alternately, in the
# same process and on the same core; prints the best of each.
_CHUNKS = r"""
import json, math, os, sys, time
cpu = int(sys.argv[4])
if cpu >= 0:
    os.sched_setaffinity(0, {cpu})
import frictionlab as fl
from frictionlab.sim import engine
scenario = fl.get_scenario(sys.argv[1]).with_settings(t_end=float(sys.argv[2]))
fl.simulate(scenario, t_end=1e-3)
first_chunk = {"chunked": engine.FIRST_CHUNK_STEPS, "one_call": scenario.settings.n_steps}
best = {"chunked": math.inf, "one_call": math.inf}
calls = []
itae = {}
for _ in range(int(sys.argv[3])):
    for mode in ("chunked", "one_call"):
        engine.FIRST_CHUNK_STEPS = first_chunk[mode]
        chunks = []
        start = time.perf_counter()
        result = fl.simulate(scenario, progress=lambda done, total: chunks.append(done))
        best[mode] = min(best[mode], time.perf_counter() - start)
        itae[mode] = result.metrics.itae
        if mode == "chunked":
            calls.append(len(chunks))
print(json.dumps({**best, "chunks": max(calls), "steps": scenario.settings.n_steps,
                  "same_itae": itae["chunked"] == itae["one_call"]}))
"""

# One child: the first call of a block combination (generate the module, numba compiles
# or loads it, a 1 ms run), after the package's import.
_COMPILE = r"""
import json, sys, time
t0 = time.perf_counter()
import frictionlab as fl
scenario = fl.get_scenario(sys.argv[1])
t1 = time.perf_counter()
fl.simulate(scenario, t_end=1e-3)
t2 = time.perf_counter()
print(json.dumps({"import_s": t1 - t0, "first_call_s": t2 - t1}))
"""


def extract_tag(tag: str, into: Path) -> Path | None:
    """``git archive tag src`` unpacked under ``into``; None when the tag is not there."""
    found = subprocess.run(
        ["git", "-C", str(ROOT), "rev-parse", "--verify", "--quiet", f"{tag}^{{commit}}"],
        capture_output=True,
        text=True,
    )
    if found.returncode != 0:
        return None
    archive = subprocess.run(
        ["git", "-C", str(ROOT), "archive", "--format=tar", tag, "src"],
        capture_output=True,
        check=True,
    ).stdout
    with tarfile.open(fileobj=io.BytesIO(archive)) as tar:
        tar.extractall(into, filter="data")
    return into / "src"


def child_env(
    src: Path | None, numba_cache: Path | None, extra: dict[str, str] | None = None
) -> dict:
    """This process's environment with ``PYTHONPATH`` on ``src`` (None: this checkout's
    ``src``, so that a frictionlab installed elsewhere in the environment, another
    checkout's editable install, is not what is measured) and ``NUMBA_CACHE_DIR`` at
    ``numba_cache`` (None: as it is here)."""
    env = dict(os.environ)
    if numba_cache is not None:
        env["NUMBA_CACHE_DIR"] = str(numba_cache)
    env["PYTHONPATH"] = str(src if src is not None else ROOT / "src")
    env.update(extra or {})
    return env


def run_child(env: dict, t_end: float, repeats: int, cpu: int, script: str = _RUN) -> dict:
    out = subprocess.run(
        [sys.executable, "-c", script, SCENARIO, str(t_end), str(repeats), str(cpu)],
        env=env,
        capture_output=True,
        text=True,
        check=False,
    )
    if out.returncode != 0:
        raise RuntimeError(f"child failed ({out.returncode}):\n{out.stderr[-3000:]}")
    return json.loads(out.stdout.splitlines()[-1])


def per_step_ns(run: dict) -> float:
    return run["best_s"] / run["steps"] * 1e9


def compare_with_tag(args, work: Path, cpu: int) -> dict:
    """ns/step of this checkout and of the tag, alternately, best of ``args.rounds``."""
    numbers: dict = {}
    old_src = extract_tag(args.tag, work / "old")
    new_env = child_env(None, Path(args.cache) if args.cache else None)
    if old_src is None:
        print(f"  {args.tag}: SKIPPED, the tag is not in this clone (git fetch --tags)")
        numbers["tag"] = None
    else:
        numbers["tag"] = args.tag
        old_env = child_env(old_src, old_src.parent / "numba-cache")
    best = {"old": None, "new": None}
    for _ in range(args.rounds):
        pairs = [("new", new_env)] if old_src is None else [("old", old_env), ("new", new_env)]
        for which, env in pairs:
            run = run_child(env, args.t_end, args.repeats, cpu)
            if best[which] is None or run["best_s"] < best[which]["best_s"]:
                best[which] = run
    for which, run in best.items():
        if run is None:
            continue
        numbers[which] = {**run, "ns_per_step": per_step_ns(run)}
        label = (
            f"{args.tag} monolithic kernel" if which == "old" else "blocks engine (this checkout)"
        )
        print(f"  {label:32s} {per_step_ns(run):7.1f} ns/step  (best of "
              f"{args.rounds}x{args.repeats}, {run['steps']:.3g} steps; first call "
              f"{run['first_call_s']:.2f} s; ITAE {run['itae']:.12e}; {run['file']})")  # fmt: skip
    if best["old"] is not None:
        ratio = best["new"]["best_s"] / best["old"]["best_s"]
        itae = abs(best["new"]["itae"] / best["old"]["itae"] - 1)
        numbers["ratio_new_over_old"] = ratio
        numbers["itae_relative_difference"] = itae
        print(f"  ratio new / old                  {ratio:7.3f}      (target <= 1.10); "
              f"ITAE relative difference {itae:.1e}")  # fmt: skip
    print(f"  blocks engine per step           {per_step_ns(best['new']):7.1f} ns (target <= 80)")
    return numbers


def chunk_cost(args, cpu: int) -> dict:
    """Wall time of the chunked run over one call of the loop, same process."""
    run = run_child(child_env(None, None), args.t_end, 2 * args.repeats, cpu, _CHUNKS)
    ratio = run["chunked"] / run["one_call"]
    print(f"  chunked {run['chunked']:.3f} s ({run['chunks']} chunks) / one call "
          f"{run['one_call']:.3f} s = {ratio:.4f}  (target <= 1.02; the same ITAE: "
          f"{run['same_itae']})")  # fmt: skip
    return {**run, "ratio_chunked_over_one_call": ratio}


def compile_times(work: Path) -> dict:
    """The first call of the combination: cold (fresh caches), then cached, in children."""
    extra = {"FRICTIONLAB_KERNEL_DIR": str(work / "loops")}
    env = child_env(None, work / "numba-cold", extra)
    numbers = {}
    for label in ("cold", "cached"):
        out = subprocess.run(
            [sys.executable, "-c", _COMPILE, SCENARIO], env=env, capture_output=True, text=True
        )
        if out.returncode != 0:
            raise RuntimeError(f"compile child failed:\n{out.stderr[-3000:]}")
        numbers[label] = json.loads(out.stdout.splitlines()[-1])
        print(f"  first call, {label:6s} {numbers[label]['first_call_s']:7.2f} s  "
              f"(import {numbers[label]['import_s']:.2f} s before it)")  # fmt: skip
    return numbers


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--tag", default=TAG, help="the version to compare with")
    parser.add_argument("--repeats", type=int, default=2, help="timed runs per child")
    parser.add_argument("--rounds", type=int, default=2, help="children per version")
    parser.add_argument("--t-end", type=float, default=20.0)
    parser.add_argument("--cpu", type=int, default=None, help="core to pin children to")
    parser.add_argument("--cache", help="NUMBA_CACHE_DIR of this checkout's children")
    parser.add_argument("--json", help="also write the numbers to this file")
    args = parser.parse_args()
    cpu = args.cpu if args.cpu is not None else max(os.sched_getaffinity(0))
    numbers: dict = {"scenario": SCENARIO, "t_end": args.t_end, "cpu": cpu}
    print(f"{SCENARIO}: {args.t_end:g} s at dt = 1 us, children pinned to core {cpu}")
    with tempfile.TemporaryDirectory(prefix="bench-blocks-") as tmp:
        work = Path(tmp)
        numbers["per_step"] = compare_with_tag(args, work, cpu)
        print("chunking (item 7): the same run chunked and in one call, one process")
        numbers["chunks"] = chunk_cost(args, cpu)
        print(f"compile time of the combination ({SCENARIO}'s blocks), fresh caches")
        numbers["compile"] = compile_times(work)
    if args.json:
        Path(args.json).write_text(json.dumps(numbers, indent=2) + "\n", encoding="utf-8")


if __name__ == "__main__":
    main()
