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


# Every check, with the default structure ("auto"), and no expected failures: many
# features, one sample, ints, object dtype, lists and DataFrames all train.
@parametrize_with_checks([ANFISRegressor()])
def test_scikit_learn_checks(estimator, check):
    check(estimator)


def test_check_estimator_passes_with_defaults():
    from sklearn.utils.estimator_checks import check_estimator

    results = check_estimator(ANFISRegressor(), on_fail=None)
    failed = [r["check_name"] for r in results if r["status"] == "failed"]
    assert failed == [] and len(results) > 40


def test_structure_options_round_trip_through_clone():
    from sklearn.base import clone

    est = ANFISRegressor(structure="subclust", radius=0.4, epochs=3)
    twin = clone(est)
    assert twin.get_params() == est.get_params()
    assert twin.get_params()["structure"] == "subclust" and twin.get_params()["radius"] == 0.4
    rng = np.random.default_rng(5)
    X = rng.uniform(-1, 1, (200, 3))
    y = np.sin(2 * X[:, 0]) + X[:, 1] * X[:, 2]
    assert twin.fit(X, y).training_["structure"]["chosen"]["structure"] == "subclust"
    twin.set_params(structure="fcm", radius=None, clusters=3)
    assert twin.fit(X, y).training_["structure"]["chosen"]["clusters"] == 3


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
