"""ballpass: a polymer hybrid ball bearing and its shaft, simulated.

Hertz elliptical and elasto-plastic contact, a 2-DOF shaft on massless balls integrated by
fixed-step RK4, ball pass frequencies, spectra and speed sweeps, on the same numeric core as the
``ballpass`` command line and app. Each function mirrors a subcommand and returns what
``ballpass <subcommand> --json`` prints, as a dict with the same keys, every list of numbers a
NumPy float64 array (the same numbers, bit for bit).

>>> import ballpass
>>> s = ballpass.Scenario()                 # the seed paper's 6203 polymer hybrid
>>> s["shaft.mass_kg"] = 0.7
>>> ballpass.kinematics(s, rpm=3050)["frequencies_hz"]["bpf_hz"]   # doctest: +SKIP
>>> sweep = ballpass.sweep(s, start=500, stop=5000, step=50)       # doctest: +SKIP

Long jobs release the GIL, stop on Ctrl-C within a fraction of a second and report progress
(``progress=callable(done, total)``). ``sweep`` takes ``client=`` (a
``dask.distributed.Client``) to run its speeds as deterministic chunks on a cluster's workers,
with the same answer as without it.
"""

from __future__ import annotations

import json
import math
from typing import Any, Callable, Dict, List, Optional

import numpy as np

from . import _ballpass
from ._ballpass import AnalysisError, BallpassError, Scenario, ScenarioError

__version__: str = _ballpass.__version__

__all__ = [
    "AnalysisError",
    "BallpassError",
    "Scenario",
    "ScenarioError",
    "contact",
    "keys",
    "kinematics",
    "modal",
    "presets",
    "spectrum",
    "sweep",
]

#: Speeds per Dask task in ``sweep(client=…)``: a multiple of the batch's eight lanes.
SWEEP_CHUNK = 16


def _arrays(v: Any) -> Any:
    """JSON values with every list of numbers as a float64 array (nested dicts and lists of
    objects kept as they are)."""
    if isinstance(v, dict):
        return {k: _arrays(x) for k, x in v.items()}
    if isinstance(v, list):
        if v and all(isinstance(x, (int, float)) and not isinstance(x, bool) for x in v):
            return np.asarray(v, dtype=np.float64)
        if v and all(x is None or isinstance(x, (int, float)) for x in v) and any(
            x is None for x in v
        ):
            return np.asarray([math.nan if x is None else x for x in v], dtype=np.float64)
        return [_arrays(x) for x in v]
    return v


def _answer(text: str) -> Dict[str, Any]:
    return _arrays(json.loads(text))


class _Bar:
    """``progress=True``: a tqdm bar where tqdm is installed, else nothing; called as
    ``bar(done, total)`` and closed with ``bar.close()``."""

    def __init__(self, label: str) -> None:
        try:
            from tqdm.auto import tqdm
        except ImportError:
            self._bar = None
        else:
            self._bar = tqdm(desc=label, unit="speed")

    def __call__(self, done: int, total: int) -> None:
        if self._bar is not None:
            self._bar.total = total
            self._bar.n = done
            self._bar.refresh()

    def close(self) -> None:
        if self._bar is not None:
            self._bar.close()


def _progress(progress: Any, label: str) -> Optional[Callable[[int, int], None]]:
    if progress is True:
        return _Bar(label)
    if progress is False:
        return None
    return progress


def presets() -> List[str]:
    """The shipped presets' names (``Scenario.preset(name)`` opens one)."""
    return list(_ballpass.presets())


def keys() -> List[Dict[str, Any]]:
    """The parameter table: for every numeric key its ``key``, ``unit``, ``default`` (None:
    required or optional), allowed ``range`` (D is the ball diameter) and ``tip``."""
    return [
        {"key": k, "unit": u, "default": d, "range": r, "tip": t}
        for (k, u, d, r, t) in _ballpass.key_table()
    ]


def kinematics(s: Scenario, rpm: Optional[float] = None) -> Dict[str, Any]:
    """``ballpass kinematics --json``: shaft, cage (FTF), ball pass (BPF), BPFO, BPFI and ball
    spin frequencies, Hz, at ``rpm`` (the scenario's speed when None)."""
    return _answer(_ballpass.kinematics(s, rpm))


def contact(s: Scenario, load_n: Optional[float] = None) -> Dict[str, Any]:
    """``ballpass contact --json``: the inner and outer Hertz contacts (semi-axes, pressure,
    deflection, yield onset, δ/δc and regime) at ball load ``load_n``, N (the most loaded
    ball's at static equilibrium when None)."""
    return _answer(_ballpass.contact(s, load_n))


def modal(s: Scenario) -> Dict[str, Any]:
    """``ballpass modal --json``: static equilibrium, natural frequencies and modes at cage
    angle 0, their range over a ball pass, the free vibration and the BPF-crossing speeds."""
    return _answer(_ballpass.modal(s))


def spectrum(
    s: Scenario,
    rpm: float,
    settle: float = 0.5,
    record: float = 1.0,
    max_freq_hz: float = 1000.0,
    envelope: bool = False,
    band_lo_hz: float = 2000.0,
    band_hi_hz: float = 10000.0,
) -> Dict[str, Any]:
    """``ballpass spectrum --json``: the x and y amplitude spectra (Hann) of the shaft's
    displacement at ``rpm`` after ``settle`` s, over ``record`` s (``1/record`` Hz bins), up to
    ``max_freq_hz``, their peaks and the amplitude at exactly the BPF; with ``envelope=True``,
    the envelope spectra of the acceleration band-passed to [``band_lo_hz``, ``band_hi_hz``]
    and their amplitudes at BPFO, BPFI, 2·BSF, FTF and the shaft frequency."""
    return _answer(
        _ballpass.spectrum(
            s, rpm, settle, record, max_freq_hz, envelope, band_lo_hz, band_hi_hz
        )
    )


def _sweep_chunk(
    s: Scenario,
    speeds: List[float],
    settle: float,
    record: float,
    max_freq_hz: float,
) -> str:
    # On a Dask worker: one thread per task, as the workers' slots are the parallelism.
    return _ballpass.sweep_points(s, speeds, settle, record, max_freq_hz, 1)


def sweep(
    s: Scenario,
    start: float = 500.0,
    stop: float = 5000.0,
    step: float = 50.0,
    settle: float = 0.5,
    record: float = 1.0,
    max_freq_hz: float = 1000.0,
    threads: Optional[int] = None,
    progress: Any = None,
    client: Any = None,
) -> Dict[str, Any]:
    """``ballpass sweep --json``: each speed from ``start`` to ``stop`` every ``step`` rpm run
    from rest (``settle`` s, then ``record`` s analysed, spectra up to ``max_freq_hz``); the
    speeds, BPFs, amplitudes at the BPF in x and y (m) and the resonance speeds.

    With ``client`` (a ``dask.distributed.Client``) the speeds run in chunks of
    ``SWEEP_CHUNK`` on its workers, one thread per task, each retried up to three times if its
    worker dies; the answer is the same as without it, bit for bit. Memory per task: one
    model and one speed's record and spectra at a time.

    ``progress``: a callable ``(done, total)``, or ``True`` for a tqdm bar (where tqdm is
    installed).
    """
    bar = _progress(progress, "sweep")
    try:
        return _sweep(s, start, stop, step, settle, record, max_freq_hz, threads, bar, client)
    finally:
        if isinstance(bar, _Bar):
            bar.close()


def _sweep(s, start, stop, step, settle, record, max_freq_hz, threads, progress, client):
    speeds = _ballpass.sweep_speeds(start, stop, step)
    if client is None:
        chunks = [
            _ballpass.sweep_points(s, speeds, settle, record, max_freq_hz, threads, progress)
        ]
    else:
        s.validate()
        parts = [speeds[i : i + SWEEP_CHUNK] for i in range(0, len(speeds), SWEEP_CHUNK)]
        futures = client.map(
            _sweep_chunk,
            [s] * len(parts),
            parts,
            [settle] * len(parts),
            [record] * len(parts),
            [max_freq_hz] * len(parts),
            retries=3,
            pure=False,
        )
        chunks = []
        for k, f in enumerate(futures):
            chunks.append(f.result())
            if progress is not None:
                progress(min((k + 1) * SWEEP_CHUNK, len(speeds)), len(speeds))
    return _answer(_ballpass.sweep_report(s, chunks))
