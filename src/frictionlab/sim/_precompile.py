"""Compile a new combination's loop where Ctrl-C and the other cores reach it.

numba compiles a generated loop module (:mod:`frictionlab.sim._codegen`) on its first
call, 3–5 s for a new combination of blocks, and nothing interrupts it: a Ctrl-C was
answered only after the compile (2.9 s measured). The compile writes numba's on-disk
cache beside the module, which every process then loads (the module's file is named by
the hash of its text). So a compile can run anywhere:

* :func:`compile_apart`: ``simulate`` in the main process compiles a combination whose
  cache is missing in a forked child (a two-step run, :func:`warm_run`) and waits for it;
  a Ctrl-C kills the child at once and is raised, and the parent then only loads the
  cache. Not in a worker process, another thread, or a process with other threads (a
  fork there could copy a held lock): there it compiles in place as before.
* ``run_batch`` compiles each missing combination once, in its pool's workers, side by
  side, and starts a combination's runs when its compile is done
  (:func:`frictionlab.sim.batch.run_batch`).

:func:`is_compiled` tells which combinations need it: numba's cache index of the loop's
entry function exists.
"""

from __future__ import annotations

import multiprocessing
import os
import signal
import threading
import warnings

from frictionlab.sim._interrupts import interrupts_held

__all__ = ["compile_apart", "is_compiled", "layout_key", "two_step_scenario", "warm_run"]

ENTRY = {"rk4": "run_rk4", "dopri5": "run_dopri5"}
"""The generated module's entry function of each integrator (the one numba compiles)."""


def layout_key(scenario) -> tuple:
    """What decides the compiled code of a run: the combination and the integrator."""
    from frictionlab.sim.engine import loop_inputs

    return (loop_inputs(scenario).layout, scenario.settings.integrator)


def is_compiled(scenario) -> bool:
    """Whether numba's disk cache holds the loop of ``scenario``'s combination.

    True as well where there is nothing to find out or to share: no writable numba cache
    (the loop then compiles where it runs), or a numba whose cache object does not say
    where its index is.
    """
    from frictionlab.sim import kernel
    from frictionlab.sim.engine import loop_inputs

    if not kernel.cache_available():
        return True
    layout = loop_inputs(scenario).layout
    key = (layout, scenario.settings.integrator)
    if key in _COMPILED:
        return True
    with interrupts_held():  # generating and importing the module is not cut in half
        module = kernel.compiled_loop(layout)
    entry = getattr(module, ENTRY[scenario.settings.integrator])
    cache_file = getattr(getattr(entry, "_cache", None), "_cache_file", None)
    index = getattr(cache_file, "_index_path", None)
    # a plain function (NUMBA_DISABLE_JIT) has no signatures and nothing to compile
    signatures = getattr(entry, "signatures", True)
    found = bool(signatures) or index is None or os.path.exists(index)
    if found:
        _COMPILED.add(key)
    return found


_COMPILED: set[tuple] = set()
"""Combinations found compiled in this process (a cache does not go away)."""


def two_step_scenario(scenario):
    """``scenario`` as a two-step compile run takes it: with the ideal sensor.

    A sensor's numbers never change the loop's layout (``docs/sensor-effects.md``), and its
    delay is checked against the real run's ``t_end``, which two steps would fail.
    """
    return scenario if scenario.sensor.is_ideal else scenario.with_values({"sensor": {}})


def warm_run(scenario) -> None:
    """Compile (or load) ``scenario``'s loop by a two-step run; numba writes its cache."""
    from frictionlab.sim.engine import simulate

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # the real run says what there is to say
        simulate(two_step_scenario(scenario), t_end=2 * scenario.settings.dt)


def _child(scenario) -> None:
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # the parent decides, and kills
    warm_run(scenario)


def _may_fork() -> bool:
    return (
        multiprocessing.parent_process() is None
        and threading.current_thread() is threading.main_thread()
        and threading.active_count() == 1
    )


def compile_apart(scenario) -> bool:
    """Compile ``scenario``'s loop in a child process when it is not cached yet.

    Returns
    -------
    bool
        Whether a child compiled it (False: cached already, or compiling in place, see the
        module docstring; a child that failed leaves the error to the run itself).

    Raises
    ------
    KeyboardInterrupt
        Ctrl-C while the child compiles: the child is killed first.
    """
    if not _may_fork() or is_compiled(scenario):
        return False
    child = multiprocessing.get_context("fork").Process(target=_child, args=(scenario,))
    child.start()
    try:
        child.join()
    except BaseException:
        child.kill()
        child.join()
        raise
    return child.exitcode == 0
