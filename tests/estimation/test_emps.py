"""The EMPS record (Janot, Gautier, Brunot 2019): least squares against the published
identification, the multi-parameter observer against least squares."""

import pytest

from frictionlab.estimation import estimate_friction
from frictionlab.io.logs import read_log

# The benchmark authors' symmetric IDIM-LS identification of this record (their paper and
# the reference script of the benchmark bundle): M kg, Fv N·s/m, Fc N, offset N.
PUBLISHED = {"inertia": 95.1089, "viscous": 203.5034, "coulomb": 20.3935, "offset": -3.1648}
GTAU = 35.15065188  # N/V, the record's drive gain (variable gtau)


@pytest.fixture(scope="module")
def emps_result(emps_path):
    log = read_log(emps_path, "time=t,position=qm,input=vir", input_gain=GTAU, axis="linear")
    return estimate_friction(log)


@pytest.mark.parametrize("term", list(PUBLISHED))
def test_least_squares_within_3_percent_of_the_published_values(emps_result, term):
    # 3 %: issue 7's acceptance criterion for least squares on this record.
    assert emps_result.least_squares.values[term] == pytest.approx(PUBLISHED[term], rel=0.03)


@pytest.mark.parametrize("term", ["coulomb", "viscous"])
def test_multi_parameter_observer_within_10_percent_of_least_squares(emps_result, term):
    mp = emps_result.observers["multi-parameter"].values[term]
    # 10 %: issue 7's acceptance criterion for the multi-parameter observer.
    assert mp == pytest.approx(emps_result.least_squares.values[term], rel=0.10)


def test_the_coulomb_only_observers_absorb_the_viscous_force(emps_result):
    # The paper's observer and Friedland-Park model Coulomb friction only; on EMPS the
    # viscous force Fv |q'| (203 N·s/m × mean |q'| 0.08 m/s ≈ 17 N) adds to the level they
    # see, so both end well above the Coulomb level and reconstruct the force worse.
    fc = emps_result.least_squares.values["coulomb"]
    for name in ("adaptive", "friedland-park"):
        assert emps_result.observers[name].values["coulomb"] > 1.4 * fc
    errors = emps_result.errors
    assert errors["least_squares"] < 0.05 and errors["multi_parameter"] < 0.06
    assert min(errors["adaptive"], errors["friedland_park"]) > 2 * errors["least_squares"]
