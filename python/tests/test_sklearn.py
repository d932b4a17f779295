"""ANFISRegressor as scikit-learn expects an estimator to behave."""

import numpy as np
import pytest

sklearn = pytest.importorskip("sklearn")
from sklearn.model_selection import GridSearchCV  # noqa: E402
from sklearn.pipeline import make_pipeline  # noqa: E402
from sklearn.preprocessing import StandardScaler  # noqa: E402
from sklearn.utils.estimator_checks import parametrize_with_checks  # noqa: E402

import anfis  # noqa: E402
from anfis import ANFISRegressor  # noqa: E402

# The checks this estimator fails, and why (scikit-learn's own data, not ours).
EXPECTED_FAILURES = {
    # These checks fit scikit-learn's 10-feature sets: a grid partition of 10 inputs
    # has 2^10 rules and 11,264 consequent unknowns, more than training solves (2,000);
    # fit raises ValueError saying so. Users with many features start from clustering
    # (`anfis genfis`) and pass `init`.
    "check_regressors_train": "10 features: the grid partition exceeds 2,000 unknowns",
    "check_regressor_data_not_an_array": "10 features: as check_regressors_train",
    "check_regressors_int": "10 features: as check_regressors_train",
    "check_dtype_object": "10 features: as check_regressors_train",
}


@parametrize_with_checks([ANFISRegressor(mfs=2, epochs=2)], expected_failed_checks=lambda est: EXPECTED_FAILURES)
def test_scikit_learn_checks(estimator, check):
    check(estimator)


def test_fit_predict_score_params():
    rng = np.random.default_rng(1)
    X = rng.uniform(-1, 1, (300, 2))
    y = np.sin(3 * X[:, 0]) + X[:, 1] ** 2
    est = ANFISRegressor(mfs=3, epochs=5)
    assert est.get_params()["mfs"] == 3 and est.get_params()["epochs"] == 5
    assert est.fit(X, y) is est
    assert est.n_features_in_ == 2
    assert est.predict(X).shape == (300,)
    assert est.score(X, y) > 0.95
    assert np.array_equal(est.predict(X), anfis.train(X, y, mfs=3, epochs=5).evalfis(X))
    est.set_params(mfs=2)
    assert est.get_params()["mfs"] == 2


def test_pipeline_and_grid_search():
    rng = np.random.default_rng(2)
    X = rng.uniform(-3, 3, (240, 2))
    y = np.tanh(X[:, 0]) * X[:, 1]
    pipe = make_pipeline(StandardScaler(), ANFISRegressor(epochs=3))
    search = GridSearchCV(pipe, {"anfisregressor__mfs": [2, 3]}, cv=3)
    search.fit(X, y)
    assert search.best_params_["anfisregressor__mfs"] in (2, 3)
    assert search.score(X, y) > 0.8
