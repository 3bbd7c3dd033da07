"""Shared fixtures: the CLI of the same build, the real datasets, small procedural volumes."""

import os
import pathlib
import struct
import zlib

import numpy as np
import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]


@pytest.fixture(scope="session")
def cli():
    """The volcast binary built beside the module (ctest passes VOLCAST_CLI)."""
    candidates = [os.environ.get("VOLCAST_CLI", "")]
    candidates += [str(ROOT / "build" / p / "bin" / "volcast") for p in ("ci", "release", "cpu")]
    for c in candidates:
        if c and os.access(c, os.X_OK):
            return c
    pytest.skip("no volcast CLI found (set VOLCAST_CLI)")


@pytest.fixture(scope="session")
def shared_data():
    path = pathlib.Path(os.environ.get("VOLCAST_SHARED_DATA", ROOT.parent / "shared" / "data"))
    if not path.is_dir():
        pytest.skip(f"real datasets absent: {path} is not a folder")
    return path


def blobs(shape=(20, 24, 28), dtype=np.uint8):
    """Three Gaussian blobs on a faint ramp, scaled to the dtype's range: (z, y, x)."""
    z, y, x = np.meshgrid(*[np.linspace(-1, 1, n) for n in shape], indexing="ij")
    f = 0.1 * (x + 1)
    for cx, cy, cz, s in ((0.3, 0.2, -0.1, 0.15), (-0.4, -0.3, 0.2, 0.1), (0, 0.4, 0.4, 0.2)):
        f += np.exp(-((x - cx) ** 2 + (y - cy) ** 2 + (z - cz) ** 2) / s)
    f /= f.max()
    if np.dtype(dtype).kind == "f":
        return np.ascontiguousarray(f, dtype=dtype)
    return np.ascontiguousarray(f * np.iinfo(dtype).max, dtype=dtype)


def decode_png8(path):
    """An 8-bit RGBA, non-interlaced PNG (what the CLI writes) as a (h, w, 4) uint8 array."""
    data = pathlib.Path(path).read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    pos, idat, width, height = 8, b"", 0, 0
    while pos < len(data):
        length, kind = struct.unpack(">I4s", data[pos : pos + 8])
        body = data[pos + 8 : pos + 8 + length]
        if kind == b"IHDR":
            width, height, depth, colour, _, _, interlace = struct.unpack(">IIBBBBB", body)
            assert (depth, colour, interlace) == (8, 6, 0)
        elif kind == b"IDAT":
            idat += body
        pos += 12 + length
    raw = zlib.decompress(idat)
    stride = width * 4
    out = np.zeros((height, stride), dtype=np.int32)
    prev = np.zeros(stride, dtype=np.int32)
    for row in range(height):
        kind = raw[row * (stride + 1)]
        line = np.frombuffer(raw, np.uint8, stride, row * (stride + 1) + 1).astype(np.int32)
        cur = np.zeros(stride, dtype=np.int32)
        for i in range(stride):
            a = cur[i - 4] if i >= 4 else 0
            b = prev[i]
            c = prev[i - 4] if i >= 4 else 0
            if kind == 0:
                p = 0
            elif kind == 1:
                p = a
            elif kind == 2:
                p = b
            elif kind == 3:
                p = (a + b) // 2
            else:
                pa, pb, pc = abs(b - c), abs(a - c), abs(a + b - 2 * c)
                p = a if pa <= pb and pa <= pc else (b if pb <= pc else c)
            cur[i] = (line[i] + p) & 0xFF
        out[row] = cur
        prev = cur
    return out.astype(np.uint8).reshape(height, width, 4)
