"""SA's first temperatures (objective and constraint violation) against Ben-Ameur's rule
(`initial_temperature`, itself checked against its definition in test_algorithms_equations.py)
with the chi0 the user set, and the documented fallbacks when a sample has no uphill move."""

import numpy as np
import pytest

from flexmech_problems.algorithms import SA
from flexmech_problems.algorithms._sa import initial_temperature

rng = np.random.default_rng(5)
F_CUR = rng.uniform(1.0, 2.0, 40)
F_NEW = F_CUR + rng.normal(0.0, 0.3, 40)
CV_CUR = np.where(rng.random(40) < 0.5, rng.uniform(0.1, 1.0, 40), 0.0)
CV_NEW = np.where(CV_CUR > 0, CV_CUR + rng.normal(0.0, 0.2, 40), 0.0)


@pytest.mark.parametrize("chi0", [0.5, 0.9])
def test_first_temperatures_follow_ben_ameur_with_the_users_chi0(chi0):
    sa = SA(pop_size=40, chi0=chi0)
    sa._first_temperatures(F_CUR, CV_CUR, F_NEW, CV_NEW)
    feas = (CV_CUR <= 0) & (CV_NEW <= 0) & (F_NEW > F_CUR)
    inf = (CV_CUR > 0) & (CV_NEW > 0) & (CV_NEW > CV_CUR)
    assert feas.sum() >= 5 and inf.sum() >= 5
    assert sa.T0_ == initial_temperature(F_CUR[feas], F_NEW[feas], chi0) == sa.T
    assert sa.T0_cv_ == initial_temperature(CV_CUR[inf], CV_NEW[inf], chi0) == sa.T_cv
    other = initial_temperature(CV_CUR[inf], CV_NEW[inf], 0.7)
    assert abs(sa.T0_cv_ - other) > 1e-3 * other  # chi0 matters


def test_fallbacks_without_uphill_moves():
    sa = SA(pop_size=4)
    f = np.array([1.0, 2.0, 3.0, 4.0])
    sa._first_temperatures(f, np.zeros(4), f - 0.5, np.zeros(4))  # all downhill, all feasible
    assert sa.T0_ == pytest.approx(np.std(f))  # the spread of the objective
    assert sa.T0_cv_ == 1.0  # no violation anywhere: 1, not std = 0
    sa = SA(pop_size=4)
    cv = np.array([0.0, 0.2, 0.4, 0.6])
    sa._first_temperatures(np.ones(4), cv, np.ones(4), cv)  # nothing uphill, a spread of violations
    assert sa.T0_ == 1.0 and sa.T0_cv_ == pytest.approx(np.std(cv))
