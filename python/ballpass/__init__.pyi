"""ballpass: a polymer hybrid ball bearing and its shaft, simulated (typed interface)."""

from typing import Any, Callable, Dict, List, Optional

from ._ballpass import AnalysisError as AnalysisError
from ._ballpass import BallpassError as BallpassError
from ._ballpass import Scenario as Scenario
from ._ballpass import ScenarioError as ScenarioError

__version__: str
SWEEP_CHUNK: int

def presets() -> List[str]: ...
def keys() -> List[Dict[str, Any]]: ...
def kinematics(s: Scenario, rpm: Optional[float] = None) -> Dict[str, Any]: ...
def contact(s: Scenario, load_n: Optional[float] = None) -> Dict[str, Any]: ...
def modal(s: Scenario) -> Dict[str, Any]: ...
def spectrum(
    s: Scenario,
    rpm: float,
    settle: float = 0.5,
    record: float = 1.0,
    max_freq_hz: float = 1000.0,
    envelope: bool = False,
    band_lo_hz: float = 2000.0,
    band_hi_hz: float = 10000.0,
) -> Dict[str, Any]: ...
def sweep(
    s: Scenario,
    start: float = 500.0,
    stop: float = 5000.0,
    step: float = 50.0,
    settle: float = 0.5,
    record: float = 1.0,
    max_freq_hz: float = 1000.0,
    threads: Optional[int] = None,
    progress: Optional[Callable[[int, int], None]] | bool = None,
    client: Any = None,
) -> Dict[str, Any]: ...
