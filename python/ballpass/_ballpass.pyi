"""The native module: see ``ballpass`` for the documented functions."""

from typing import Any, Callable, Dict, List, Optional, Tuple, Union

import numpy as np

Axis = Tuple[str, float, float, int]
Progress = Optional[Callable[[int, int], None]]

__version__: str

class BallpassError(ValueError):
    """An input ballpass refuses: the message names the key or argument, its value and the
    allowed range."""

class ScenarioError(BallpassError):
    """A scenario that cannot be read or is invalid (every problem listed, each naming its
    key)."""

class AnalysisError(BallpassError):
    """An analysis that cannot run with these arguments, or a model that diverged."""

class Scenario:
    """A bearing case being edited; ``Scenario()`` is the default preset."""

    def __init__(self) -> None: ...
    @staticmethod
    def preset(name: str) -> "Scenario":
        """The shipped preset ``name`` (``ballpass.presets()`` lists them)."""
    @staticmethod
    def from_toml(path_or_text: str) -> "Scenario":
        """A scenario from a TOML file's path, or from TOML text."""
    @property
    def name(self) -> str:
        """The scenario's name."""
    def __getitem__(self, key: str) -> Union[float, int, bool, str, None]:
        """A number for a numeric key (``"shaft.mass_kg"``, ``"defect.0.depth_m"``), a bool for a
        switch (``"operation.axial_freedom"``), a str for a choice (``"geometry.arrangement"``)."""
    def __setitem__(self, key: str, value: Union[float, int, bool, str]) -> None:
        """Sets a key as ``--set`` does; its range is checked when an analysis validates."""
    def keys(self) -> List[str]:
        """The numeric keys, in file order."""
    def to_toml(self) -> str:
        """The scenario as TOML text."""
    def validate(self) -> None:
        """Raises ``ScenarioError`` naming every invalid key."""

def kinematics(s: Scenario, rpm: Optional[float] = None) -> str: ...
def life(s: Scenario, rpm: Optional[float] = None) -> str: ...
def contact(s: Scenario, load_n: Optional[float] = None) -> str: ...
def modal(s: Scenario) -> str: ...
def spectrum(
    s: Scenario,
    rpm: float,
    settle: float,
    record: float,
    max_freq_hz: float,
    envelope: bool,
    band_lo_hz: float,
    band_hi_hz: float,
) -> str: ...
def sweep_speeds(start: float, stop: float, step: float) -> List[float]: ...
def sweep_points(
    s: Scenario,
    speeds_rpm: List[float],
    settle: float,
    record: float,
    max_freq_hz: float,
    threads: Optional[int] = None,
    progress: Optional[Callable[[int, int], None]] = None,
) -> str: ...
def sweep_report(s: Scenario, chunks: List[str]) -> str: ...
def grid_values(start: float, stop: float, n: int) -> List[float]: ...
def runup(
    s: Scenario, start: float, stop: float, duration: float, settle: float, frame: float,
    max_freq_hz: float,
) -> str: ...
def poincare(
    s: Scenario, rpm: Optional[float], periods: int, transient: Optional[float], strobe: str,
    lyapunov: bool,
) -> str: ...
def orbit(
    s: Scenario, rpm: Optional[float], period: int, transient: Optional[float]
) -> str: ...
def continuation(
    s: Scenario, param: str, start: float, stop: float, period: int, max_points: int,
    max_step: float, transient: Optional[float], switch: bool = False,
    progress: Progress = None,
) -> str: ...
def bifurcation_check(
    s: Scenario, param: str, start: float, stop: float, steps: int, periods: int,
    transient: Optional[float], strobe: str, lyapunov: bool, directions: List[str],
) -> None: ...
def bifurcation_branches(
    s: Scenario, param: str, start: float, stop: float, steps: int, periods: int,
    transient: Optional[float], strobe: str, lyapunov: bool, directions: List[str],
    progress: Progress = None,
) -> str: ...
def map_check(
    s: Scenario, x: Axis, y: Axis, settle: float, record: float, lyapunov: bool
) -> None: ...
def map_points(
    s: Scenario, x: Axis, y: Axis, settle: float, record: float, lyapunov: bool,
    rows: Optional[Tuple[int, int]] = None, threads: Optional[int] = None,
    progress: Progress = None,
) -> str: ...
def map_report(x: Axis, y: Axis, chunks: List[str]) -> str: ...
def dataset_prepare(text: str, origin: str, dir: str, out: str) -> Dict[str, Any]: ...
def dataset_chunk(text: str, origin: str, dir: str, out: str, k: int) -> int: ...
def dataset_finish(text: str, origin: str, dir: str, out: str) -> None: ...
def dataset_generate(
    text: str, origin: str, dir: str, out: str, threads: Optional[int], progress: Progress = None,
) -> Dict[str, Any]: ...
def simulate(
    s: Scenario, rpm: Optional[float], duration: float, every: int, from_equilibrium: bool,
    sensor: bool,
) -> Dict[str, Any]: ...
def diagnose(
    s: Optional[Scenario], samples: Optional["np.ndarray[Any, Any]"], path: Optional[str],
    channel: Optional[str], fs: Optional[float], rpm: Optional[float], record: float,
    settle: float, band_lo_hz: Optional[float], band_hi_hz: Optional[float],
    threshold_db: float, min_kurtosis: float, slip_tolerance: float,
) -> str: ...
def audio(
    s: Scenario, rpm: Optional[float], start: Optional[float], stop: Optional[float],
    duration: float, rate: float, signal: str, y: bool, out: Optional[str],
    progress: Progress = None,
) -> Dict[str, Any]: ...
def key_table() -> List[Tuple[str, str, Optional[float], str, str]]: ...
def presets() -> List[str]: ...
