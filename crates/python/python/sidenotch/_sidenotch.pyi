"""Type stubs of the native module (the documented API is in ``sidenotch/__init__.py``)."""

from typing import Any, Callable, Dict, List, Optional, Sequence, Tuple

import numpy as np
import numpy.typing as npt

__version__: str
SAMPLES: List[str]
# Names of the first 14 columns of simulate()'s "notch_values" block (rows × notches × 22);
# its last 8 columns are O0–O3 (x, y).
NOTCH_COLUMNS: List[str]

class SidenotchError(Exception): ...
class InputError(SidenotchError): ...
class SolveError(SidenotchError):
    state: Dict[str, Any]

class Instrument:
    @staticmethod
    def from_toml(path: str) -> Instrument: ...
    @staticmethod
    def from_toml_str(text: str, name: str = ..., base_dir: Optional[str] = ...) -> Instrument: ...
    @staticmethod
    def sample(name: str) -> Instrument: ...
    def to_toml(self) -> str: ...
    def to_dict(self) -> Dict[str, Any]: ...
    def info(self) -> Dict[str, Any]: ...
    @property
    def name(self) -> str: ...
    @property
    def source(self) -> str: ...
    @property
    def outer_diameter_mm(self) -> float: ...
    @property
    def inner_diameter_mm(self) -> float: ...
    @property
    def mu(self) -> float: ...
    @property
    def notches(self) -> List[Dict[str, float]]: ...
    @property
    def material(self) -> Optional[Dict[str, Any]]: ...
    @property
    def effects(self) -> Dict[str, Dict[str, Any]]: ...
    def __len__(self) -> int: ...

def simulate(
    inst: Instrument,
    forces: Optional[npt.ArrayLike] = ...,
    *,
    unload: bool = ...,
    stroke_mm: Optional[npt.ArrayLike] = ...,
) -> Dict[str, Any]: ...
def _time_loading_curve(inst: Instrument, forces: npt.ArrayLike) -> int: ...
def compare_data(inst: Instrument, data: Any) -> Dict[str, Any]: ...
def fit(
    inst: Instrument, data: Any, params: Sequence[str], *, fit_rest_angles: bool = ..., predictive: bool = ...
) -> Tuple[Dict[str, Any], Instrument]: ...
def diagnose(
    inst: Instrument,
    data: Any,
    *,
    greedy: bool = ...,
    exclude: Sequence[str] = ...,
    refit: Sequence[str] = ...,
    bench: Sequence[str] = ...,
    fit_rest_angles: bool = ...,
    predictive: bool = ...,
    progress: Optional[Callable[[int, int, str], Any]] = ...,
) -> Tuple[Dict[str, Any], Instrument]: ...
def candidates() -> List[str]: ...
def _calibrate(
    sets_: List[Tuple[Instrument, Any]],
    *,
    shared: Sequence[str],
    each: Sequence[str] = ...,
    predict: Optional[List[Tuple[Instrument, Any]]] = ...,
    leave_one_out: bool = ...,
    pin_each: bool = ...,
    progress: Optional[Callable[[int, int], Any]] = ...,
) -> Tuple[Dict[str, Any], List[Instrument], List[Instrument]]: ...
def _design(
    *,
    target_deg: float,
    lumen_mm: float,
    like: Optional[Instrument] = ...,
    tube: Tuple[float, float] = ...,
    material: str = ...,
    mu: float = ...,
    name: Optional[str] = ...,
    reproducible: bool = ...,
    progress: Optional[Callable[[str, int, int], Any]] = ...,
    **options: Any,
) -> Dict[str, Any]: ...
def export(
    inst: Instrument,
    out_dir: str,
    *,
    formats: str = ...,
    dialect: str = ...,
    force: bool = ...,
    **settings: Any,
) -> Dict[str, Any]: ...
