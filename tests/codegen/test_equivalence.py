"""The generated C, built with gcc and run through harness.c, against the Python observer."""

from __future__ import annotations

import numpy as np
import pytest

from frictionlab.codegen.float_bound import float_error_bound

CASES = [
    "adaptive", "multi-parameter", "friedland-park-mu2", "friedland-park-mu1",
    "adaptive-fast", "multi-parameter-fast", "friedland-park-fast",
]  # fmt: skip


def test_the_cases_are_the_conftest_observers(tools):
    assert CASES == list(tools.OBSERVER_GAINS)


@pytest.mark.parametrize("case", CASES)
def test_double_precision_c_equals_the_python_observer(built, tools, case):
    generated, harness = built(case, "double")
    w, u = tools.reversing_sequence()
    c, py = tools.run_harness(harness, w, u), tools.python_reference(case, w, u)
    assert c.shape == py.shape == (w.size, 1 + len(generated.state_fields))
    assert np.count_nonzero(py[:, 0]) > w.size // 2  # the estimate did move
    # The 1e-12 relative, per column against the column's own scale (a value
    # crossing zero has no relative error of its own).
    scale = np.max(np.abs(py), axis=0)
    assert np.all(np.abs(c - py) <= 1e-12 * scale)


@pytest.mark.parametrize("case", CASES)
def test_single_precision_c_stays_within_the_derived_bound(built, tools, case):
    generated, harness = built(case, "float")
    w, u = tools.reversing_sequence()
    c, py = tools.run_harness(harness, w, u), tools.python_reference(case, w, u)
    bound = float_error_bound(tools.make_observer(case), w, u)
    deviation = np.abs(c - py)
    # The C ran in float: it is not the double result (its deviation is far above the
    # double's 1e-16 relative)...
    assert np.max(deviation[:, 0]) > 1e-9 * np.max(np.abs(py[:, 0]))
    # ...and it stays inside the first-order running-error bound of docs/codegen.md,
    # on the estimate and on every state field, at every sample.
    assert np.all(deviation[:, 0] <= bound.F_hat)
    assert np.all(deviation[:, 1:] <= bound.state)
    # The bound says something: under 1 % of the estimate's scale (it is 2.4e-5 to 2.3e-4
    # of it at the paper-like gains, 2.5e-3 for the multi-parameter observer near the
    # limits; docs/codegen.md).
    assert np.max(bound.F_hat) < 1e-2 * np.max(np.abs(py[:, 0]))
