# Type stubs of the public API of `anfis` (the Rust extension `anfis._anfis` and the
# Python wrapper around it).
from os import PathLike
from typing import Any, Dict, List, Optional, Sequence, Tuple, TypedDict, Union

import numpy as np
import numpy.typing as npt

__version__: str

class _Defaults(TypedDict):
    structure: str
    mfs: Optional[int]
    mf_type: str
    order: str
    radius: Optional[float]
    clusters: Optional[int]
    epochs: int
    error_goal: float
    step_size: float
    step_decrease: float
    step_increase: float
    method: str
    ridge: float

DEFAULTS: _Defaults

class MF(TypedDict):
    name: str
    type: str
    params: List[float]

class Variable(TypedDict):
    name: str
    range: Tuple[float, float]
    mfs: List[MF]

class Rule(TypedDict):
    antecedent: List[int]
    consequent: List[int]
    weight: float
    connective: str

class Training(TypedDict):
    epochs: int
    train_rmse: List[float]
    validation_rmse: Optional[List[float]]
    step_size: List[float]
    best_epoch: int
    best_train_rmse: float
    best_validation_rmse: Optional[float]
    selected_by: str
    structure: Dict[str, Any]
    linear: Dict[str, Any]

_Path = Union[str, PathLike]

class Fis:
    @property
    def name(self) -> str: ...
    @property
    def type(self) -> str: ...
    @property
    def inputs(self) -> List[Variable]: ...
    @property
    def outputs(self) -> List[Variable]: ...
    @property
    def rules(self) -> List[Rule]: ...
    @property
    def training(self) -> Optional[Training]: ...
    def evalfis(self, x: npt.ArrayLike, /) -> npt.NDArray[np.float64]: ...
    def gensurf(
        self, n: int = 15
    ) -> Tuple[npt.NDArray[np.float64], npt.NDArray[np.float64], npt.NDArray[np.float64]]: ...
    def write(self, path: _Path) -> None: ...
    def to_json(self) -> str: ...
    def codegen(
        self,
        out_dir: _Path,
        *,
        lang: str = "c",
        variant: str = "eval",
        name: Optional[str] = None,
        lut_size: Optional[Union[int, Sequence[int]]] = None,
        lut_error: Optional[float] = None,
        precision: str = "f32",
    ) -> Dict[str, Any]: ...

def read(path: _Path, *, axis: Optional[str] = None) -> Fis: ...
def train(
    X: npt.ArrayLike,
    y: npt.ArrayLike,
    *,
    structure: str = "auto",
    mfs: Optional[Union[int, Sequence[int]]] = None,
    mf_type: Union[str, Sequence[str]] = "gbellmf",
    radius: Optional[float] = None,
    clusters: Optional[int] = None,
    epochs: int = 10,
    validation: Optional[Tuple[npt.ArrayLike, npt.ArrayLike]] = None,
    step_size: float = 0.01,
    step_decrease: float = 0.9,
    step_increase: float = 1.1,
    ridge: float = 1e-06,
    init: Optional[Fis] = None,
    order: str = "linear",
    error_goal: float = 0.0,
    method: str = "hybrid",
    name: str = "anfis",
) -> Fis: ...

class ANFISRegressor:
    fis_: Fis
    n_features_in_: int
    training_: Optional[Training]
    def __init__(
        self,
        structure: str = "auto",
        mfs: Optional[Union[int, Sequence[int]]] = None,
        mf_type: Union[str, Sequence[str]] = "gbellmf",
        radius: Optional[float] = None,
        clusters: Optional[int] = None,
        epochs: int = 10,
        step_size: float = 0.01,
        step_decrease: float = 0.9,
        step_increase: float = 1.1,
        ridge: float = 1e-06,
        order: str = "linear",
        error_goal: float = 0.0,
        method: str = "hybrid",
        init: Optional[Fis] = None,
    ) -> None: ...
    def fit(
        self,
        X: npt.ArrayLike,
        y: npt.ArrayLike,
        validation: Optional[Tuple[npt.ArrayLike, npt.ArrayLike]] = None,
    ) -> "ANFISRegressor": ...
    def predict(self, X: npt.ArrayLike) -> npt.NDArray[np.float64]: ...
    def score(self, X: npt.ArrayLike, y: npt.ArrayLike, sample_weight: Any = None) -> float: ...
    def get_params(self, deep: bool = True) -> Dict[str, Any]: ...
    def set_params(self, **params: Any) -> "ANFISRegressor": ...

class _RayExecutor:
    batch: Optional[int]
    @property
    def workers(self) -> int: ...
    def put(self, obj: Any) -> Any: ...
    def map(self, fn: Any, iterable: Any) -> List[Any]: ...

def tune(
    config: _Path,
    *,
    controller: str,
    models: _Path,
    out_dir: _Path,
    executor: Any = None,
    plant: Optional[_Path] = None,
    quiet: bool = False,
) -> Dict[str, Any]: ...
def ray_executor(workers: Optional[int] = None, batch: Optional[int] = None) -> _RayExecutor: ...
