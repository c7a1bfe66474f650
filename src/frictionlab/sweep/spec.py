"""A sweep file: a base scenario, axes over its parameters, seeded random draws.

The TOML form (``docs/sweeps.md``)::

    base = "paper-lugre-62.8-adaptive"   # a built-in scenario, a paper case or a file
    [settings]                           # optional overrides of the base's settings
    t_end = 2.0
    [[axis]]
    path = "compensator.K"               # any scenario parameter by its dotted TOML path
    values = [36.0, 72.0, 144.0]         # or linspace = [a, b, n], logspace = [a, b, n]
    [[draw]]                             # Monte-Carlo: random parameters, seeded
    path = "friction.Fc"
    distribution = "normal"              # uniform (low, high) | normal | lognormal (mean, std)
    mean = 0.285
    std = 0.03
    [sweep]
    mode = "cross"                       # cross | zip (axes of equal length)
    draws = 0                            # runs per grid point when [[draw]] is given
    seed = 1
    keep = "metrics"                     # metrics | traces

is the same object tree as :class:`Sweep` (``Sweep.from_dict``). Nothing runs until
:func:`frictionlab.sweep.plan.expand` has built every scenario through
:meth:`Scenario.with_values`, the validation of a scenario file, so a value a scenario
refuses is an error naming the axis (its path), the value and the allowed range before
any simulating.
"""

from __future__ import annotations

import hashlib
import json
import math
import tomllib
from pathlib import Path
from typing import Any, Literal

import numpy as np
from pydantic import Field, ValidationError, model_validator

from frictionlab._params import Params, format_validation_error
from frictionlab.errors import ParameterError, SweepError, bounded_repr
from frictionlab.io.scenarios import MAX_FILE_BYTES, load_scenario
from frictionlab.sim.scenario import Scenario

__all__ = [
    "MAX_RUNS",
    "Axis",
    "Draw",
    "Sweep",
    "SweepOptions",
    "load_sweep",
]

MAX_RUNS = 10_000_000
"""Most runs of one sweep (ten million: about 800 MB of metrics)."""

MAX_AXIS_POINTS = 1_000_000
"""Most values of one axis."""

AxisValue = float | int | str | bool


class Axis(Params):
    """One axis of a sweep: a scenario parameter by its dotted path and its values.

    Parameters
    ----------
    path : str
        The parameter's dotted TOML path (``"compensator.K"``, ``"plant.J"``).
    values : list, optional
        The values, in the parameter's SI unit.
    linspace : [start, stop, n], optional
        ``n`` values evenly spaced from ``start`` to ``stop`` (both included).
    logspace : [start, stop, n], optional
        ``n`` values ``10**x``, ``x`` evenly spaced from ``start`` to ``stop``
        (``[2, 4, 9]``: 100 to 10,000).

    Exactly one of ``values``, ``linspace`` and ``logspace``, with at least one value.
    """

    path: str = Field(min_length=1, max_length=200, description="dotted TOML path")
    values: tuple[AxisValue, ...] | None = None
    linspace: tuple[float, float, int] | None = None
    logspace: tuple[float, float, int] | None = None

    @model_validator(mode="after")
    def _one_form(self) -> Axis:
        given = [k for k in ("values", "linspace", "logspace") if getattr(self, k) is not None]
        if len(given) != 1:
            raise ValueError(
                f"axis {self.path}: give exactly one of values, linspace = [a, b, n] or "
                f"logspace = [a, b, n]" + (f"; got {' and '.join(given)}" if given else "")
            )
        spaced = self.linspace or self.logspace
        if spaced is not None and not 1 <= spaced[2] <= MAX_AXIS_POINTS:
            raise ValueError(
                f"axis {self.path}: {given[0]} n = {spaced[2]}: an axis has 1 to "
                f"{MAX_AXIS_POINTS} values (an empty axis would sweep nothing)"
            )
        if self.values is not None and not 1 <= len(self.values) <= MAX_AXIS_POINTS:
            raise ValueError(
                f"axis {self.path}: values has {len(self.values)} entries; an axis has 1 "
                f"to {MAX_AXIS_POINTS} values (an empty axis would sweep nothing)"
            )
        return self

    def points(self) -> list[AxisValue]:
        """The axis's values, in order (floats for ``linspace`` and ``logspace``)."""
        if self.values is not None:
            return list(self.values)
        if self.linspace is not None:
            a, b, n = self.linspace
            return np.linspace(a, b, n).tolist()
        a, b, n = self.logspace
        return np.logspace(a, b, n).tolist()


class Draw(Params):
    """A randomly drawn parameter of a Monte-Carlo sweep (``[[draw]]``).

    Parameters
    ----------
    path : str
        The parameter's dotted TOML path (``"friction.Fc"``).
    distribution : {"uniform", "normal", "lognormal"}
        ``uniform`` on ``[low, high)``; ``normal`` with ``mean`` and ``std``;
        ``lognormal`` whose values have the given ``mean`` and ``std`` (both > 0; the
        underlying normal has ``s² = ln(1 + std²/mean²)``, ``mu = ln(mean) - s²/2``), for
        a parameter that must stay positive.
    low, high : float, optional
        The uniform distribution's bounds, ``low < high``, in the parameter's unit.
    mean, std : float, optional
        The normal or lognormal distribution's mean and standard deviation (``std > 0``),
        in the parameter's unit.
    """

    path: str = Field(min_length=1, max_length=200, description="dotted TOML path")
    distribution: Literal["uniform", "normal", "lognormal"]
    low: float | None = None
    high: float | None = None
    mean: float | None = None
    std: float | None = None

    @model_validator(mode="after")
    def _parameters(self) -> Draw:
        need = ("low", "high") if self.distribution == "uniform" else ("mean", "std")
        other = ("mean", "std") if self.distribution == "uniform" else ("low", "high")
        missing = [k for k in need if getattr(self, k) is None]
        extra = [k for k in other if getattr(self, k) is not None]
        where = f"draw {self.path} ({self.distribution})"
        if missing or extra:
            raise ValueError(
                f"{where}: takes {' and '.join(need)}"
                + (f"; missing {', '.join(missing)}" if missing else "")
                + (f"; {', '.join(extra)} belong to another distribution" if extra else "")
            )
        if self.distribution == "uniform" and not self.low < self.high:
            raise ValueError(f"{where}: needs low < high; got low = {self.low}, high = {self.high}")
        if self.distribution != "uniform" and not self.std > 0:
            raise ValueError(f"{where}: std must be > 0; got {self.std}")
        if self.distribution == "lognormal" and not self.mean > 0:
            raise ValueError(f"{where}: mean must be > 0 (its values are > 0); got {self.mean}")
        return self

    def sample(self, rng: np.random.Generator, n: int) -> np.ndarray:
        """``n`` values drawn with ``rng``, float64."""
        if self.distribution == "uniform":
            return rng.uniform(self.low, self.high, n)
        if self.distribution == "normal":
            return rng.normal(self.mean, self.std, n)
        s2 = math.log1p((self.std / self.mean) ** 2)
        return rng.lognormal(math.log(self.mean) - 0.5 * s2, math.sqrt(s2), n)


class SweepOptions(Params):
    """The ``[sweep]`` table: how axes combine, draws, seed, what is kept.

    Parameters
    ----------
    mode : {"cross", "zip"}
        ``cross``: every combination of the axes' values (one dimension per axis);
        ``zip``: the i-th values of all axes together (axes of equal length; a ``run``
        dimension).
    draws : int
        Runs per grid point when ``[[draw]]`` is given (``>= 1`` then, 0 without draws).
    seed : int, optional
        Seed of the draws, ``>= 0``; required when ``[[draw]]`` is given. Draw ``k`` uses
        ``numpy.random.default_rng([seed, k])``, so adding a draw leaves the others' values.
    keep : {"metrics", "traces"}
        Keep the metrics only, or also every run's decimated trace (at ``output_rate``).
    chunk : int, optional
        Runs per chunk (one task, one file under ``chunks/``); default: about one second
        of work a chunk (:func:`frictionlab.sweep.run.chunk_size`).
    """

    mode: Literal["cross", "zip"] = "cross"
    draws: int = Field(default=0, ge=0, le=MAX_RUNS)
    seed: int | None = Field(default=None, ge=0, le=2**63 - 1)
    keep: Literal["metrics", "traces"] = "metrics"
    chunk: int | None = Field(default=None, ge=1, le=MAX_RUNS)


class Sweep(Params):
    """A sweep: a base scenario, its settings, axes, draws and options.

    Parameters
    ----------
    base : str or Scenario
        A built-in scenario (``frictionlab scenarios``), a paper case (``lugre-62.8``:
        no compensation) or a scenario TOML file (relative to the sweep file's folder),
        or, in Python, a :class:`Scenario`.
    settings : dict
        Values that replace the base's ``[settings]`` (``t_end``, ``dt``, ...).
    axis : list of Axis
        The swept parameters (``[[axis]]``); none for a Monte-Carlo of draws only.
    draw : list of Draw
        The drawn parameters (``[[draw]]``).
    sweep : SweepOptions
        The ``[sweep]`` table.

    Examples
    --------
    >>> import frictionlab as fl
    >>> s = fl.Sweep.from_dict({"base": "paper-lugre-62.8-adaptive",
    ...     "axis": [{"path": "compensator.K", "values": [36.0, 72.0]}]})
    >>> s.axis[0].points()
    [36.0, 72.0]
    """

    base: str | Scenario
    settings: dict[str, float | int | str] = Field(default_factory=dict)
    axis: tuple[Axis, ...] = ()
    draw: tuple[Draw, ...] = ()
    sweep: SweepOptions = SweepOptions()

    @model_validator(mode="after")
    def _consistent(self) -> Sweep:
        options = self.sweep
        paths = [a.path for a in self.axis] + [d.path for d in self.draw]
        twice = sorted({p for p in paths if paths.count(p) > 1})
        if twice:
            raise ValueError(f"path {twice[0]} is swept twice; give each parameter once")
        if not self.axis and not self.draw:
            raise ValueError("a sweep needs at least one [[axis]] or [[draw]]")
        if self.draw and options.seed is None:
            raise ValueError(
                f"draw {self.draw[0].path}: a draw needs a seed ([sweep] seed = 1, say), so "
                "the sweep gives the same runs every time"
            )
        if self.draw and options.draws < 1:
            raise ValueError(
                f"sweep.draws: must be >= 1 when [[draw]] is given (runs per grid point); "
                f"got {options.draws}"
            )
        if options.draws and not self.draw:
            raise ValueError(f"sweep.draws = {options.draws} but no [[draw]] is given")
        if options.mode == "zip" and self.axis:
            lengths = {a.path: len(a.points()) for a in self.axis}
            if len(set(lengths.values())) > 1:
                shown = ", ".join(f"{p} has {n}" for p, n in lengths.items())
                raise ValueError(f"sweep.mode = zip needs axes of equal length; {shown} values")
        if options.keep == "traces":
            timing = [p for p in paths if p.split(".")[0] == "settings"]
            if timing:
                raise ValueError(
                    f"axis {timing[0]}: keep = traces needs one set of settings for every run "
                    "(one trace length); sweep settings with keep = metrics"
                )
        n = self.n_runs
        if n > MAX_RUNS:
            raise ValueError(f"the sweep has {n:.3g} runs; at most {MAX_RUNS:.0e}")
        return self

    @property
    def n_runs(self) -> int:
        """The number of runs: grid points (or zipped points) times draws."""
        grid = 1
        if self.axis and self.sweep.mode == "cross":
            grid = math.prod(len(a.points()) for a in self.axis)
        elif self.axis:
            grid = len(self.axis[0].points())
        return grid * max(1, self.sweep.draws)

    @classmethod
    def from_dict(cls, data: Any, *, source: str = "sweep") -> Sweep:
        """Validate a nested dict (as parsed from TOML); errors name the offending key."""
        if not isinstance(data, dict):
            raise SweepError(f"{source}: a sweep is a table, not {bounded_repr(data)}")
        try:
            return cls.model_validate(data)
        except ValidationError as exc:
            raise SweepError(f"{source}: {format_validation_error(exc, '', cls)}") from None

    @classmethod
    def from_toml(cls, path: str | Path) -> Sweep:
        """Read a sweep TOML file (:func:`load_sweep`)."""
        return load_sweep(path)

    def base_scenario(self) -> Scenario:
        """The base scenario with ``settings`` applied, validated."""
        base = self.base if isinstance(self.base, Scenario) else _named_base(self.base)
        if not self.settings:
            return base
        try:
            return base.with_values({f"settings.{k}": v for k, v in self.settings.items()})
        except ParameterError as exc:
            raise SweepError(f"[settings]: {_strip(exc)}") from None

    def digest(self, base: Scenario | None = None) -> str:
        """SHA-256 of the sweep with its base scenario resolved (what ``--resume`` checks).

        Two sweeps with the same digest run the same scenarios: the text of the file
        (comments, the base's name or path) does not count, the resolved values do.
        """
        base = self.base_scenario() if base is None else base
        data = self.model_dump(mode="json", exclude={"base", "settings"})
        data["base"] = base.model_dump(mode="json")
        text = json.dumps(data, sort_keys=True, separators=(",", ":"), allow_nan=False)
        return hashlib.sha256(text.encode()).hexdigest()


def _strip(exc: Exception) -> str:
    return str(exc).removeprefix("with_values: ")


def _named_base(base: str) -> Scenario:
    """The scenario ``base`` names: a file, a built-in scenario or a paper case."""
    from frictionlab.sim.paper import PAPER_CASES, SCENARIOS, get_scenario, paper_scenario

    if base in SCENARIOS:
        return get_scenario(base)
    if base in PAPER_CASES:
        return paper_scenario(base, "none")
    path = Path(base).expanduser()
    if path.is_file():
        return load_scenario(path)
    raise SweepError(
        f"base: {bounded_repr(base)} is neither a scenario file nor a built-in scenario "
        f"(frictionlab scenarios) nor a paper case ({', '.join(PAPER_CASES)})"
    )


def load_sweep(path: str | Path) -> Sweep:
    """Read and validate a sweep TOML file.

    A ``base`` that names a file is found relative to the sweep file's folder.

    Raises
    ------
    FileNotFoundError
        The file does not exist.
    SweepError
        Not UTF-8, invalid TOML, an unknown key, a value of the wrong type or out of
        range; the message names the file and the key.

    References
    ----------
    ``docs/sweeps.md`` (the file); ``examples/observer-gain-sweep.toml``.
    """
    path = Path(path)
    if path.is_file() and path.stat().st_size > MAX_FILE_BYTES:
        raise SweepError(f"{path}: {path.stat().st_size} bytes; at most {MAX_FILE_BYTES}")
    raw = path.read_bytes()
    try:
        data = tomllib.loads(raw.decode("utf-8").removeprefix("\ufeff"))
    except UnicodeDecodeError as exc:
        raise SweepError(f"{path}: not UTF-8 text (byte {exc.start}); save it as UTF-8") from None
    except tomllib.TOMLDecodeError as exc:
        raise SweepError(f"{path}: invalid TOML: {exc}") from None
    base = data.get("base")
    if isinstance(base, str) and base.endswith(".toml"):
        relative = Path(base).expanduser()
        data["base"] = str(relative if relative.is_absolute() else path.parent / relative)
        if not Path(data["base"]).is_file():
            raise SweepError(f"{path}: base: scenario file {data['base']} does not exist")
    return Sweep.from_dict(data, source=str(path))
