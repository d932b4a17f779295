"""``anfis.ANFISRegressor``: the scikit-learn estimator around ``anfis.train``."""

from __future__ import annotations

import numpy as np
from sklearn.base import BaseEstimator, RegressorMixin
from sklearn.utils.validation import check_is_fitted

try:  # scikit-learn >= 1.6
    from sklearn.utils.validation import validate_data as _validate
except ImportError:  # older: the estimator's own method
    def _validate(est, *args, **kwargs):
        return est._validate_data(*args, **kwargs)

from . import DEFAULTS as _D
from . import train

__all__ = ["ANFISRegressor"]


class ANFISRegressor(RegressorMixin, BaseEstimator):
    """A Sugeno ANFIS regressor trained by MATLAB's hybrid rule (``anfis.train``).

    Parameters are ``anfis.train``'s, with its defaults (``anfis.DEFAULTS``): the
    structure ``"auto"`` keeps MATLAB's grid of 5 MFs per input where it is sound (at
    most two features, ten rows per consequent unknown) and otherwise chooses one rule
    (linear regression), a smaller grid or a subtractive clustering by held-out error,
    so any number of features trains. ``mfs`` given means a grid of them.

    Attributes: ``fis_`` (the trained ``anfis.Fis``), ``n_features_in_``,
    ``feature_names_in_`` (for DataFrames), ``training_`` (``fis_.training``).

    >>> import numpy as np
    >>> from anfis import ANFISRegressor
    >>> X = np.linspace(-1, 1, 200).reshape(-1, 1)
    >>> model = ANFISRegressor(mfs=4, epochs=5).fit(X, np.sin(3 * X[:, 0]))
    >>> bool(model.score(X, np.sin(3 * X[:, 0])) > 0.99)
    True
    """

    def __init__(
        self,
        structure=_D["structure"],
        mfs=_D["mfs"],
        mf_type=_D["mf_type"],
        radius=_D["radius"],
        clusters=_D["clusters"],
        epochs=_D["epochs"],
        step_size=_D["step_size"],
        step_decrease=_D["step_decrease"],
        step_increase=_D["step_increase"],
        ridge=_D["ridge"],
        order=_D["order"],
        error_goal=_D["error_goal"],
        method=_D["method"],
        init=None,
    ):
        self.structure = structure
        self.mfs = mfs
        self.mf_type = mf_type
        self.radius = radius
        self.clusters = clusters
        self.epochs = epochs
        self.step_size = step_size
        self.step_decrease = step_decrease
        self.step_increase = step_increase
        self.ridge = ridge
        self.order = order
        self.error_goal = error_goal
        self.method = method
        self.init = init

    def fit(self, X, y, validation=None):
        """Trains on ``X`` (n, d) and ``y`` (n,); ``validation=(Xv, yv)`` selects the
        epoch of least validation error, as MATLAB's checking data does."""
        # genfis1 grids each input over its range: one sample has no range.
        X, y = _validate(self, X, y, y_numeric=True, dtype=np.float64, ensure_min_samples=2)
        self.fis_ = train(
            X,
            y,
            structure=self.structure,
            mfs=self.mfs,
            mf_type=self.mf_type,
            radius=self.radius,
            clusters=self.clusters,
            epochs=self.epochs,
            validation=validation,
            step_size=self.step_size,
            step_decrease=self.step_decrease,
            step_increase=self.step_increase,
            ridge=self.ridge,
            init=self.init,
            order=self.order,
            error_goal=self.error_goal,
            method=self.method,
        )
        self.training_ = self.fis_.training
        return self

    def predict(self, X):
        """MATLAB ``evalfis`` of the trained system: shape (n,)."""
        check_is_fitted(self, "fis_")
        X = _validate(self, X, reset=False, dtype=np.float64)
        return self.fis_.evalfis(X)
