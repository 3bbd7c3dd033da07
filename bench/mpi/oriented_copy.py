"""Ranged-read copy speed (docs/distributed.md, Reading): volcast.distribute() of one N^3 u8
volume on one rank (the part is the whole volume) from an LPS NRRD (straight rows), a RAS NRRD
(x and y reversed) and a sagittal RAS NRRD (axes permuted: a strided gather), each file in the
page cache (read once before timing); best of 5.

    PYTHONPATH=build/ci/python /usr/bin/python3 bench/mpi/oriented_copy.py [N=256] [DIR=/tmp]
"""
import pathlib
import sys
import time

import numpy as np

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[2] / "python" / "tests"))
import volcast  # noqa: E402
from test_distributed import sagittal_ras_nrrd_bytes  # noqa: E402
from test_distributed import sagittal_ras_nrrd_bytes

n = int(sys.argv[1]) if len(sys.argv) > 1 else 256
out = pathlib.Path(sys.argv[2] if len(sys.argv) > 2 else "/tmp")
rng = np.random.default_rng(1)
a = rng.integers(0, 255, size=(n, n, n), dtype=np.uint8)
lps = ("NRRD0004\ntype: uint8\ndimension: 3\nspace: left-posterior-superior\n"
       f"sizes: {n} {n} {n}\nspace directions: (1,0,0) (0,1.3,0) (0,0,0.8)\n"
       "space origin: (-3.5,2,7.25)\nencoding: raw\n\n").encode() + a.tobytes()
ras_a = np.ascontiguousarray(a[:, ::-1, ::-1])
ras = ("NRRD0004\ntype: uint8\ndimension: 3\nspace: right-anterior-superior\n"
       f"sizes: {n} {n} {n}\nspace directions: (1,0,0) (0,1.3,0) (0,0,0.8)\n"
       "space origin: (3.5,-2,7.25)\nencoding: raw\n\n").encode() + ras_a.tobytes()
files = {"lps": lps, "ras (flipped)": ras, "sagittal (permuted)": sagittal_ras_nrrd_bytes(a)}
mpi = volcast.MpiSession()
for name, data in files.items():
    path = str(out / f"oriented_copy_{name.split()[0]}.nrrd")
    pathlib.Path(path).write_bytes(data)
    volcast.distribute(mpi, path, ghost=0)  # page cache
    best = 1e9
    for _ in range(5):
        t = time.perf_counter()
        d = volcast.distribute(mpi, path, ghost=0)
        best = min(best, time.perf_counter() - t)
    assert d.ranged
    print(f"{name:22s} {n}^3 u8: {best * 1e3:7.1f} ms  {a.nbytes / best / 1e9:5.2f} GB/s")
    pathlib.Path(path).unlink()
