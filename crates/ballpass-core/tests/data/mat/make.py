"""Writes the MAT-file fixtures of crates/ballpass-core/tests/measured.rs with SciPy's
MATLAB writer (scipy.io.savemat, level 5; do_compression=True writes MATLAB v7's zlib-compressed
elements, the default of MATLAB's own `save`). Run from this folder: python make.py. The
signals are deterministic (a 160 Hz tone sampled at 12 kHz, a ramp), so the tests can check
values exactly."""

import numpy as np
from scipy.io import savemat

n = 3000
t = np.arange(n) / 12000.0
tone = np.sin(2 * np.pi * 160.0 * t)
ramp = np.linspace(-1.0, 1.0, n)

# A CWRU-style record, compressed as MATLAB v7 saves by default.
savemat("cwru_v7.mat", {"X200_DE_time": tone[:, None], "X200_FE_time": ramp[:, None],
                        "X200RPM": np.array([[1750.0]])}, do_compression=True)
# Variables inside a struct, a 1 x 2 struct array and a cell array, compressed.
runs = np.zeros((1, 2), dtype=[("acc", object)])
runs[0, 0]["acc"] = ramp[:, None]
runs[0, 1]["acc"] = -ramp[:, None]
savemat("nested_v7.mat", {
    "bearing": {"gs": tone[:, None], "rate": 12000.0, "label": "inner race"},
    "runs": runs,
    "c": np.array([tone[:1000], ramp[:2000]], dtype=object),
}, do_compression=True)
# One long vector among short ones, uncompressed (-v6).
savemat("single_v6.mat", {"vibration": tone, "fs": 12000.0, "gain": np.array([1.0, 2.0])})
# A 3000 x 2 matrix: two channels side by side.
savemat("matrix_v6.mat", {"data": np.column_stack([tone, ramp])})

# Small seeds for the fuzz target's corpus (fuzz/run.sh copies them; libFuzzer reads at most
# 4 kB of an input): the same layouts with 8 samples.
short = tone[:8]
savemat("seed_nested_v7.mat", {"bearing": {"gs": short[:, None], "rate": 12000.0},
                               "c": np.array([short, short[:4]], dtype=object)},
        do_compression=True)
savemat("seed_matrix_v6.mat", {"data": np.column_stack([short, short])})
