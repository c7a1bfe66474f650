"""Sweep files: parsing, expansion into validated scenarios, each bad file's own error."""

import numpy as np
import pytest

import frictionlab as fl
from frictionlab.errors import SweepError
from frictionlab.sweep import expand, load_sweep

BASE = "paper-lugre-62.8-adaptive"
SHORT = {"t_end": 0.05, "dt": 1e-4}


def _sweep(**parts) -> fl.Sweep:
    return fl.Sweep.from_dict({"base": BASE, "settings": SHORT, **parts})


def test_cross_layout_one_dimension_per_axis_in_c_order():
    plan = expand(_sweep(axis=[
        {"path": "compensator.K", "values": [36.0, 72.0]},
        {"path": "compensator.L", "logspace": [2.0, 4.0, 3]},
    ]))  # fmt: skip
    assert plan.dims == ("compensator.K", "compensator.L")
    assert plan.shape == (2, 3)
    np.testing.assert_array_equal(plan.coords["compensator.L"][1], [100.0, 1000.0, 10000.0])
    # C order: the last axis varies fastest.
    got = [(s.compensator.K, s.compensator.L) for s in plan.scenarios]
    assert got == [(k, L) for k in (36.0, 72.0) for L in (100.0, 1000.0, 10000.0)]
    assert all(s.settings.t_end == 0.05 and s.settings.dt == 1e-4 for s in plan.scenarios)


def test_zip_layout_is_a_run_dimension_with_each_path_a_coordinate():
    plan = expand(_sweep(
        axis=[{"path": "compensator.K", "values": [36.0, 72.0, 144.0]},
              {"path": "compensator.L", "linspace": [100.0, 300.0, 3]}],
        sweep={"mode": "zip"},
    ))  # fmt: skip
    assert plan.dims == ("run",) and plan.shape == (3,)
    assert [(s.compensator.K, s.compensator.L) for s in plan.scenarios] == [
        (36.0, 100.0), (72.0, 200.0), (144.0, 300.0)
    ]  # fmt: skip
    assert plan.coords["compensator.L"][0] == ("run",)


def test_draws_are_seeded_and_a_run_coordinate_per_grid_point():
    parts = {
        "axis": [{"path": "compensator.K", "values": [36.0, 72.0]}],
        "draw": [{"path": "friction.Fc", "distribution": "uniform", "low": 0.2, "high": 0.3},
                 {"path": "friction.Fv", "distribution": "lognormal", "mean": 0.018,
                  "std": 0.002}],
        "sweep": {"draws": 3, "seed": 7},
    }  # fmt: skip
    plan = expand(_sweep(**parts))
    assert plan.dims == ("run",) and plan.shape == (6,)
    np.testing.assert_array_equal(plan.coords["compensator.K"][1], [36.0] * 3 + [72.0] * 3)
    fc = plan.coords["friction.Fc"][1]
    assert ((fc >= 0.2) & (fc < 0.3)).all() and len(set(fc)) == 6
    assert [s.friction.Fc for s in plan.scenarios] == fc.tolist()
    again = expand(_sweep(**parts))  # same seed: same draws
    np.testing.assert_array_equal(again.coords["friction.Fc"][1], fc)
    # Draw k uses default_rng([seed, k]): the first draw's values do not depend on others.
    expected = np.random.default_rng([7, 0]).uniform(0.2, 0.3, 6)
    np.testing.assert_array_equal(fc, expected)
    other = expand(_sweep(**{**parts, "sweep": {"draws": 3, "seed": 8}}))
    assert not np.array_equal(other.coords["friction.Fc"][1], fc)


def test_lognormal_draws_have_the_mean_and_std_asked():
    draw = fl.sweep.Draw(path="friction.Fc", distribution="lognormal", mean=0.3, std=0.05)
    values = draw.sample(np.random.default_rng(1), 200_000)
    # 200,000 samples: the standard error of the mean is 0.05/sqrt(2e5) = 1.1e-4.
    assert abs(values.mean() - 0.3) < 6e-4
    assert abs(values.std() - 0.05) < 1e-3
    assert values.min() > 0


@pytest.mark.parametrize(
    ("parts", "expected"),
    [
        # unknown path: the last key, and a table on the way
        ({"axis": [{"path": "compensator.X", "values": [1.0]}]},
         r"axis compensator\.X: unknown path: .*allowed: sample_time, kind, K, L"),
        ({"axis": [{"path": "compensatr.K", "values": [1.0]}]},
         r"axis compensatr\.K: unknown path: compensatr: unknown parameter"),
        # empty axis, given as values or as a space of n = 0
        ({"axis": [{"path": "compensator.K", "values": []}]},
         r"axis compensator\.K: values has 0 entries; an axis has 1 to"),
        ({"axis": [{"path": "compensator.K", "linspace": [1.0, 2.0, 0]}]},
         r"axis compensator\.K: linspace n = 0"),
        # a draw without a seed
        ({"draw": [{"path": "friction.Fc", "distribution": "normal", "mean": 0.3, "std": 0.01}],
          "sweep": {"draws": 4}},
         r"draw friction\.Fc: a draw needs a seed"),
        # zip of unequal lengths
        ({"axis": [{"path": "compensator.K", "values": [1.0, 2.0]},
                   {"path": "compensator.L", "values": [1.0]}], "sweep": {"mode": "zip"}},
         r"zip needs axes of equal length; compensator\.K has 2, compensator\.L has 1"),
        # a value the scenario refuses: the axis, the value and the range
        ({"axis": [{"path": "compensator.K", "values": [36.0, -2.0]}]},
         r"axis compensator\.K: value -2\.0 \(run 1\) is refused: "
         r"compensator\.adaptive\.K: Input should be greater than 0"),
        # two values refused together: a cross-check names the combination
        ({"axis": [{"path": "friction.Fc", "values": [0.3]},
                   {"path": "friction.Fs", "values": [0.29]}]},
         r"run 0 \(friction\.Fc = 0\.3, friction\.Fs = 0\.29\) is refused: .*Fs .* must be >= Fc"),
        ({"axis": [{"path": "compensator.K", "values": [1.0], "linspace": [1, 2, 3]}]},
         r"give exactly one of values, linspace"),
        ({"axis": [{"path": "compensator.K", "values": [1.0]}], "sweep": {"draws": 3}},
         r"sweep\.draws = 3 but no \[\[draw\]\] is given"),
        ({"draw": [{"path": "friction.Fc", "distribution": "normal", "mean": 0.3}],
          "sweep": {"draws": 2, "seed": 1}},
         r"draw friction\.Fc \(normal\): takes mean and std; missing std"),
        ({"axis": [{"path": "compensator.K", "values": [1.0]},
                   {"path": "compensator.K", "values": [2.0]}]},
         r"path compensator\.K is swept twice"),
        ({}, r"at least one \[\[axis\]\] or \[\[draw\]\]"),
        ({"axis": [{"path": "settings.t_end", "values": [0.05]}], "sweep": {"keep": "traces"}},
         r"keep = traces needs one set of settings"),
    ],
)  # fmt: skip
def test_each_bad_sweep_has_its_own_error(parts, expected):
    with pytest.raises(SweepError, match=expected):
        expand(_sweep(**parts))


def test_an_unknown_base_and_setting_are_named():
    with pytest.raises(SweepError, match=r"base: 'nope' is neither a scenario file"):
        expand(fl.Sweep.from_dict({"base": "nope", "axis": [{"path": "plant.J", "values": [1.0]}]}))
    with pytest.raises(SweepError, match=r"\[settings\]: settings\.t_ed: unknown parameter"):
        expand(_sweep(settings={"t_ed": 1.0}, axis=[{"path": "plant.J", "values": [1e-3]}]))


def test_toml_file_with_a_base_file_beside_it(tmp_path):
    scenario = tmp_path / "axis.toml"
    scenario.write_text(
        'name = "mine"\n[plant]\nJ = 4e-4\n[friction]\nmodel = "coulomb"\nFc = 0.3\n'
        '[controller]\nkind = "itae"\nwn = 62.8\n[compensator]\nkind = "adaptive"\n'
        "K = 72.0\nL = 1296.0\n[settings]\nt_end = 0.05\ndt = 1e-4\n",
        encoding="utf-8",
    )
    sweep = tmp_path / "sweep.toml"
    sweep.write_text(
        'base = "axis.toml"\n[[axis]]\npath = "plant.J"\nvalues = [3e-4, 5e-4]\n',
        encoding="utf-8",
    )
    plan = expand(load_sweep(sweep))
    assert [s.plant.J for s in plan.scenarios] == [3e-4, 5e-4]
    assert plan.base.name == "mine"
    # The digest is of the resolved values: an edit of the base file changes it.
    before = plan.digest
    scenario.write_text(scenario.read_text().replace("Fc = 0.3", "Fc = 0.31"), encoding="utf-8")
    assert expand(load_sweep(sweep)).digest != before
    sweep.write_text("base = \n", encoding="utf-8")
    with pytest.raises(SweepError, match="invalid TOML"):
        load_sweep(sweep)


@pytest.mark.parametrize("name", ["observer-gain-sweep.toml", "friction-drift-montecarlo.toml"])
def test_the_shipped_examples_expand(name):
    from pathlib import Path

    path = Path(__file__).resolve().parents[2] / "examples" / name
    plan = expand(load_sweep(path))
    assert plan.base.name == BASE and plan.base.settings.dt == 1e-5
    if name.startswith("observer"):
        # around the paper's design K = 72, L = 1296 (section 4; (62)-(63), zeta = 1)
        k, L = plan.coords["compensator.K"][1], plan.coords["compensator.L"][1]
        assert k.min() < 72 < k.max() and L.min() < 1296 < L.max()
    else:
        assert plan.n_runs == 400
