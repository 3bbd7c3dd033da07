#!/usr/bin/python3
"""What a Python render() call costs over the C++ Renderer::render it wraps, at 512x512.

usage: PYTHONPATH=build/release/python /usr/bin/python3 bench/python_overhead.py [OUT.json]
       [--frames N] [--backend cpu|cuda|auto]

Each frame is timed twice by the same call: the Python wall time around renderer.render(...)
(argument conversion, GIL release, the renderer's lock, the image object, the stats dict) and the
C++ wall time of Renderer::render inside it (image.stats["total_ms"]), plus, for dtype="uint8",
the C++ conversion a C++ caller would make too (volcast::toSrgba8, stats["convert_ms"]).
Overhead = median(Python) / median(C++) - 1, per scene; the issue's bound is 2 %. The previous
frame is freed before the clock starts (a C++ caller frees its images outside render() too).
Frames alternate between two cameras so no frame reuses the last one's work lists.
"""

import argparse
import json
import os
import platform
import statistics
import time

import numpy as np
import volcast


def blobs(n, dtype=np.uint8):
    z, y, x = np.meshgrid(*[np.linspace(-1, 1, n)] * 3, indexing="ij")
    f = np.zeros_like(x)
    for cx, cy, cz, s in ((0.3, 0.2, -0.1, 0.05), (-0.4, -0.3, 0.2, 0.03), (0, 0.4, 0.4, 0.08)):
        f += np.exp(-((x - cx) ** 2 + (y - cy) ** 2 + (z - cz) ** 2) / s)
    return np.ascontiguousarray(f / f.max() * 255, dtype=dtype)


SCENES = {
    # name: (volume edge, render() keyword arguments)
    "blobs-128-dvr-conservative": (128, {"tf": "cool-warm"}),
    "blobs-128-mip-none": (128, {"tf": "grayscale", "mode": "mip", "ess": "none"}),
    "blobs-64-dvr-uint8": (64, {"tf": "cool-warm", "dtype": "uint8"}),
    # A frame of a few ms (as a GPU's): the fixed cost of the call shows most here.
    "blobs-8-dvr-fast": (8, {"tf": "cool-warm"}),
}


def measure(renderer, volume, kwargs, frames):
    cams = [volcast.Camera.orbit(volume, 30, 20), volcast.Camera.orbit(volume, 31, 20)]
    renderer.render(volume, camera=cams[1], size=512, **kwargs)  # warm-up: octree, caches
    py_ms, cpp_ms = [], []
    img = None
    for i in range(frames):
        del img
        t0 = time.perf_counter()
        img = renderer.render(volume, camera=cams[i % 2], size=512, **kwargs)
        py_ms.append((time.perf_counter() - t0) * 1e3)
        cpp_ms.append(img.stats["total_ms"] + img.stats.get("convert_ms", 0.0))
    py, cpp = statistics.median(py_ms), statistics.median(cpp_ms)
    diffs = [p - c for p, c in zip(py_ms, cpp_ms)]
    return {
        "frames": frames,
        "python_ms_median": py,
        "cpp_ms_median": cpp,
        "overhead_ms_median": statistics.median(diffs),
        "overhead_ms_max": max(diffs),
        "overhead_fraction": py / cpp - 1,
        "backend": img.stats["backend"],
        "device": img.stats["device"],
        "threads": img.stats["threads"],
    }


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("out", nargs="?", default="")
    ap.add_argument("--frames", type=int, default=15)
    ap.add_argument("--backend", default="cpu")
    a = ap.parse_args()
    renderer = volcast.Renderer(a.backend)
    results = {}
    print(f"{'scene':30} {'python ms':>10} {'C++ ms':>10} {'overhead':>10} {'per call':>10}")
    for name, (n, kwargs) in SCENES.items():
        r = measure(renderer, volcast.Volume(blobs(n)), kwargs, a.frames)
        results[name] = r
        print(f"{name:30} {r['python_ms_median']:10.3f} {r['cpp_ms_median']:10.3f} "
              f"{100 * r['overhead_fraction']:9.3f}% {1e3 * r['overhead_ms_median']:8.1f}us")
    doc = {
        "bench": "python_overhead",
        "size": [512, 512],
        "machine": {"cpu": results[name]["device"], "cores": os.cpu_count(),
                    "python": platform.python_version(), "numpy": np.__version__},
        "scenes": results,
    }
    if a.out:
        with open(a.out, "w") as f:
            json.dump(doc, f, indent=1)
        print("wrote", a.out)
    worst = max(r["overhead_fraction"] for r in results.values())
    print(f"worst overhead {100 * worst:.3f}% (bound 2%)")
    return 0 if worst <= 0.02 else 1


if __name__ == "__main__":
    raise SystemExit(main())
