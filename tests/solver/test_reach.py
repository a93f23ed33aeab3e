"""reach.py: the exact binomial interval of the reach probability."""

import pytest
from scipy.stats import binomtest

from ppsa_designer.solver.reach import interval


@pytest.mark.parametrize("k, n", [(0, 10), (10, 10), (5, 10), (3677, 4000), (3985, 4000), (1, 4000), (3999, 4000)])
def test_interval_is_the_clopper_pearson_interval(k, n):
    # the closed form (beta quantiles) against scipy's root-finding Clopper-Pearson, whose own
    # tolerance is ~1e-12
    ci = binomtest(k, n).proportion_ci(confidence_level=0.95, method="exact")
    lo, hi = interval(k, n)
    assert lo == pytest.approx(ci.low, abs=1e-10) and hi == pytest.approx(ci.high, abs=1e-10)
    assert 0.0 <= lo <= k / n <= hi <= 1.0


def test_interval_ends_are_exact_at_none_and_all():
    assert interval(0, 50)[0] == 0.0 and interval(50, 50)[1] == 1.0
    # k = 0: the upper bound solves (1 - p)^n = 0.025
    assert interval(0, 50)[1] == pytest.approx(1 - 0.025 ** (1 / 50), rel=1e-12)
