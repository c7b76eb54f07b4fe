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

# Big-endian files, as MATLAB on a big-endian machine (SPARC, PowerPC) wrote them: the header's
# endian indicator "MI" and every tag and number byte-swapped. SciPy writes native order only,
# so its little-endian -v6 output is converted element by element; scipy.io.loadmat reads the
# result back to the same arrays (checked below), which is the converter's test.
WIDTH = {1: 1, 2: 1, 3: 2, 4: 2, 5: 4, 6: 4, 7: 4, 9: 8, 12: 8, 13: 8, 16: 1, 17: 2, 18: 4}


def swap_elements(data):
    out = bytearray()
    i = 0
    while i + 8 <= len(data):
        word = int.from_bytes(data[i:i + 4], "little")
        if word >> 16:  # a small element: size in the upper half, type in the lower
            typ, size = word & 0xFFFF, word >> 16
            body = data[i + 4:i + 4 + size]
            out += word.to_bytes(4, "big") + swap_numbers(typ, body) + bytes(4 - size)
            i += 8
            continue
        typ = word
        size = int.from_bytes(data[i + 4:i + 8], "little")
        body = data[i + 8:i + 8 + size]
        body = swap_elements(body) if typ == 14 else swap_numbers(typ, body)
        pad = (-size) % 8
        out += typ.to_bytes(4, "big") + size.to_bytes(4, "big") + body + bytes(pad)
        i += 8 + size + pad
    return bytes(out)


def swap_numbers(typ, body):
    w = WIDTH[typ]
    return b"".join(body[k:k + w][::-1] for k in range(0, len(body), w))


def big_endian(src, dst):
    raw = open(src, "rb").read()
    assert raw[126:128] == b"IM", "a little-endian file"
    header = raw[:124] + raw[124:126][::-1] + b"MI"
    open(dst, "wb").write(header + swap_elements(raw[128:]))


import os
from scipy.io import loadmat

savemat("_le.mat", {"X200_DE_time": tone[:, None], "X200_FE_time": ramp[:, None],
                    "X200RPM": np.array([[1750.0]]),
                    "bearing": {"gs": tone[:, None].astype(np.float32),
                                "counts": np.arange(3000, dtype=np.int16)}})
big_endian("_le.mat", "cwru_big_endian_v6.mat")
os.remove("_le.mat")
back = loadmat("cwru_big_endian_v6.mat")
assert np.array_equal(back["X200_DE_time"][:, 0], tone)
assert np.array_equal(back["X200_FE_time"][:, 0], ramp)
assert back["X200RPM"][0, 0] == 1750.0
assert np.array_equal(back["bearing"]["counts"][0, 0].ravel(), np.arange(3000, dtype=np.int16))
