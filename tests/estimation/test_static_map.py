"""The steady-state map: fits, standard deviations, selection by BIC, the twins, the table."""

import math
import tomllib
from pathlib import Path

import numpy as np
import pytest

from frictionlab.errors import ParameterError, UnknownNameError
from frictionlab.estimation import STATIC_MAPS, STEADY_STATE_OF, Plateau, fit_static_map
from frictionlab.friction import FRICTION_MODELS, LuGre, friction_response
from frictionlab.sim import Scenario

ROOT = Path(__file__).resolve().parents[2]
# The paper's Table 2 Stribeck values (N·m, rad/s, N·m·s/rad), as in friction/models.py.
FC, FS, WS, FV = 0.285, 0.335, 0.01, 0.018
NOISE = 0.002  # N·m, the plateau levels' scatter in these tests
SPEEDS = np.geomspace(0.002, 1.0, 12)  # rad/s, log-spaced through the dip at ws


def points(dip=FS - FC, *, noise=NOISE, seed=0, offset=0.0):
    """Plateau points of the Stribeck map (77) with ``Fs - Fc = dip``, both directions."""
    rng = np.random.default_rng(seed)
    v = np.concatenate([-SPEEDS[::-1], SPEEDS])
    F = (FC + dip * np.exp(-((v / WS) ** 2))) * np.sign(v) + FV * v + offset
    F = F + rng.normal(0.0, noise, v.size) if noise else F
    return [Plateau(Path("run.csv"), 0.0, 1.0, a, 1e-5, b, noise or 1e-3, 400, 0, (), 0)
            for a, b in zip(v, F, strict=True)]  # fmt: skip


def test_stribeck_is_selected_on_data_with_a_dip_and_recovered_within_its_std():
    fit = fit_static_map(points())
    assert fit.selected == "stribeck"
    assert fit.selection.evidence == "very strong" and not fit.selection.marginal
    p = fit.models["stribeck"].parameters
    for name, true in (("Fc", FC), ("Fs", FS), ("ws", WS), ("Fv", FV)):
        # within 4 std: the std comes from the Jacobian and the residual variance
        assert abs(p[name].value - true) < 4 * p[name].std, (name, p[name])
    assert p["ws"].unit == "rad/s" and p["Fv"].unit == "N·m·s/rad" and p["Fc"].unit == "N·m"


def test_coulomb_viscous_is_selected_on_data_without_a_dip():
    fit = fit_static_map(points(dip=0.0))
    assert fit.selected == "coulomb"
    p = fit.models["coulomb"].parameters
    assert abs(p["Fc"].value - FC) < 4 * p["Fc"].std
    assert abs(p["Fv"].value - FV) < 4 * p["Fv"].std
    # Stribeck's two extra parameters cost 2 ln(24) = 6.4 in BIC, which noise cannot buy
    assert fit.models["stribeck"].bic - fit.models["coulomb"].bic > 2.0


def _signed_delta(dip):
    fit = fit_static_map(points(dip=dip), models=["coulomb", "stribeck"])
    return fit.models["coulomb"].bic - fit.models["stribeck"].bic, fit


def test_the_choice_between_is_said_to_be_marginal():
    # BIC(coulomb) - BIC(stribeck) grows with the dip, from < -2 (no dip) to > 2 (the
    # paper's 0.05 N·m): bisect to where the two are equal, and there the result must
    # say "marginal" (|ΔBIC| < 2, Kass & Raftery 1995) whichever one it picks.
    lo, hi = 0.0, FS - FC
    assert _signed_delta(lo)[0] < -2.0 and _signed_delta(hi)[0] > 2.0
    for _ in range(30):
        mid = 0.5 * (lo + hi)
        delta, fit = _signed_delta(mid)
        if abs(delta) < 1.0:
            break
        lo, hi = (mid, hi) if delta < 0 else (lo, mid)
    assert abs(delta) < 1.0
    assert fit.selection.marginal and fit.selection.evidence == "marginal"
    assert {fit.selected, fit.selection.runner_up} == {"coulomb", "stribeck"}
    assert fit.selection.delta_bic == pytest.approx(abs(delta))


def test_a_parameter_the_points_do_not_determine_has_no_std():
    # No dip: the Stribeck velocity is not seen in the data.
    fit = fit_static_map(points(dip=0.0, noise=0.0), models=["stribeck"])
    stds = {k: e.std for k, e in fit.models["stribeck"].parameters.items()}
    assert None in stds.values()


def test_the_offset_is_fitted_when_asked_and_the_asymmetric_model_absorbs_it():
    fit = fit_static_map(points(offset=0.04), offset=True)
    assert fit.selected == "stribeck"
    off = fit.models["stribeck"].parameters["offset"]
    assert abs(off.value - 0.04) < 4 * off.std
    assert "offset" not in fit.models["asymmetric"].parameters
    assert any("F0 cannot be told" in n for n in fit.models["asymmetric"].notes)


@pytest.mark.parametrize("name", list(STATIC_MAPS))
def test_each_map_is_the_models_own_steady_state(name):
    # The fit evaluates the block's force function; the model class's numpy force is the
    # other implementation: they must agree at the fitted values, both directions.
    fit = fit_static_map(points(), models=[name])
    v = np.concatenate([-np.geomspace(1e-3, 2, 50), np.geomspace(1e-3, 2, 50)])
    model = FRICTION_MODELS.get(name)(**fit.friction_table(name) | {"model": name})
    np.testing.assert_allclose(fit.evaluate(name, v), model.force(v), rtol=1e-12, atol=1e-15)
    assert fit.models[name].predicted == pytest.approx(
        fit.evaluate(name, [p.velocity for p in fit.points])
    )


def test_lugre_settles_on_its_stribeck_map():
    # The twins are reported with the static fit; check the claim on LuGre itself: driven
    # at a constant speed, its friction settles on the fitted map (z' = 0).
    fit = fit_static_map(points(), models=["lugre"])
    assert set(fit.models) == {"stribeck", "lugre"} and fit.selected == "stribeck"
    p = {k: e.value for k, e in fit.models["lugre"].parameters.items()}
    model = LuGre(**p, sigma0=1e4, sigma1=0.0)
    for w in (0.004, 0.02, 0.3):
        response = friction_response(model, np.linspace(0.0, 0.5, 3), lambda t, w=w: w)
        # 0.5 s at 0.004 rad/s travels 60 bristle lengths h/sigma0: z has settled
        assert response.F[-1] == pytest.approx(fit.evaluate("lugre", w)[0], rel=1e-6)


def test_every_registered_model_has_a_map_or_a_twin():
    # the package's own models: a test may register a toy block (tests/sim/test_toy_block.py)
    own = {
        n for n in FRICTION_MODELS if FRICTION_MODELS.get(n).__module__.startswith("frictionlab.")
    }
    assert own == set(STATIC_MAPS) | set(STEADY_STATE_OF)


def test_the_friction_table_loads_as_a_scenarios_friction():
    fit = fit_static_map(points())
    text = (ROOT / "scenarios" / "my-axis-stribeck-fixed.toml").read_text(encoding="utf-8")
    data = tomllib.loads(text)
    data["friction"] = tomllib.loads(fit.friction_toml())["friction"]
    scenario = Scenario.from_dict(data)
    assert scenario.friction.model == "stribeck"
    assert scenario.friction.Fs == pytest.approx(fit.models["stribeck"].parameters["Fs"].value)


def test_a_twin_has_no_table():
    fit = fit_static_map(points(), models=["lugre"])
    with pytest.raises(ParameterError, match="sigma0"):
        fit.friction_table("lugre")


def test_map_json_schema():
    fit = fit_static_map(points())
    data = fit.to_dict()
    assert set(data["points"][0]) >= {"file", "velocity", "velocity_std", "force", "force_std", "n"}
    for name, model in data["models"].items():
        assert set(model) >= {"parameters", "rms", "aic", "bic", "cv_rms", "predicted"}, name
        assert len(model["predicted"]) == len(data["points"])
        for p in model["parameters"].values():
            assert set(p) == {"value", "std", "unit"}
    assert data["selected"] == "stribeck" and data["selection"]["rule"].startswith("lowest BIC")
    assert math.isfinite(data["models"]["stribeck"]["cv_rms"])


def test_leave_one_out_rms_exceeds_the_fit_rms():
    # Each point predicted without it is predicted worse than with it, on average.
    fit = fit_static_map(points())
    for model in fit.models.values():
        assert model.cv_rms > model.rms


def test_a_model_with_more_parameters_than_points_is_left_out():
    pts = points()
    three = [pts[0], pts[12], pts[23]]  # both directions, too few for 4 parameters
    fit = fit_static_map(three)
    assert set(fit.not_fitted) == {"stribeck", "tanh", "lugre", "elasto-plastic", "gms"}
    assert fit.not_fitted["stribeck"] == "4 parameters, 3 plateau(s)"
    assert set(fit.models) == {"coulomb", "asymmetric", "dahl", "karnopp", "coulomb-stick"}
    with pytest.raises(ParameterError, match="cannot determine any of the maps"):
        fit_static_map(three, models=["stribeck"])


def test_one_direction_fits_no_offset_and_no_asymmetry():
    forwards = [p for p in points(offset=0.04) if p.velocity > 0]
    fit = fit_static_map(forwards, offset=True)
    assert "offset" not in fit.models["stribeck"].parameters
    assert set(fit.not_fitted) == {"offset", "asymmetric"}
    assert "cannot be told from the Coulomb level" in fit.not_fitted["offset"]
    # the offset is then inside Fc and Fs: Table 2's values plus 0.04 N·m
    p = fit.models["stribeck"].parameters
    assert p["Fc"].value == pytest.approx(FC + 0.04, abs=4 * p["Fc"].std)


@pytest.mark.parametrize(
    ("kwargs", "error", "message"),
    [
        ({"models": ["lubricated"]}, UnknownNameError, "unknown model 'lubricated'"),
        ({"points": 1}, ParameterError, "at least 2 plateaus; found 1"),
    ],
)
def test_bad_requests(kwargs, error, message):
    pts = points()[: kwargs.pop("points", 24)]
    with pytest.raises(error, match=message):
        fit_static_map(pts, **kwargs)


def test_the_std_from_the_jacobian_matches_the_scatter_over_noise_draws():
    # 100 seeds of Coulomb + viscous data (no dip): the spread of the estimates over the
    # draws and the std each fit reports from its Jacobian must agree; the spread of 100
    # draws is itself uncertain by 1/sqrt(2·99) = 7 %, so a 25 % band cannot fail by chance.
    fits = [fit_static_map(points(dip=0.0, seed=s), models=["coulomb"]) for s in range(100)]
    for name in ("Fc", "Fv"):
        values = np.array([f.models["coulomb"].parameters[name].value for f in fits])
        stds = np.array([f.models["coulomb"].parameters[name].std for f in fits])
        assert np.std(values, ddof=1) == pytest.approx(np.mean(stds), rel=0.25), name
