"""Shared fixtures: the paper's plant and scenarios (Table 2, section 4)."""

import matplotlib
import pytest

matplotlib.use("Agg")

import frictionlab as fl  # noqa: E402


@pytest.fixture(scope="session")
def paper_coulomb_adaptive_5s():
    """The paper's Coulomb plant with the adaptive observer, first 5 s at dt = 1 us."""
    return fl.simulate(fl.get_scenario("paper-coulomb-62.8-adaptive"), t_end=5.0)
