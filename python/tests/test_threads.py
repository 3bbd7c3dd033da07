"""Several threads rendering at once: the GIL is released and the images stay exact."""

import threading
import time
from concurrent.futures import ThreadPoolExecutor

import numpy as np
import volcast
from conftest import blobs


def test_threads_render_at_once():
    vol = volcast.Volume(blobs((32, 32, 32), dtype=np.uint16))
    cameras = [volcast.Camera.orbit(vol, az, 20) for az in (0, 60, 120, 180)]
    serial = [volcast.Renderer("cpu").render(vol, camera=c, size=48).array for c in cameras]

    def work(i):
        r = volcast.Renderer("cpu")  # one renderer per thread renders in parallel
        return [r.render(vol, camera=cameras[i], size=48, threads=1).array for _ in range(3)]

    with ThreadPoolExecutor(4) as pool:
        results = list(pool.map(work, range(4)))
    for i, frames in enumerate(results):
        for f in frames:
            np.testing.assert_array_equal(f, serial[i])


def test_shared_renderer_serialises_frames():
    vol = volcast.Volume(blobs())
    shared = volcast.Renderer("cpu")
    expected = shared.render(vol, size=32).array.copy()
    other = volcast.Volume(blobs(dtype=np.float32))
    with ThreadPoolExecutor(3) as pool:
        frames = list(pool.map(lambda i: shared.render(vol if i % 2 else other, size=32).array,
                               range(6)))
    for i in (1, 3, 5):
        np.testing.assert_array_equal(frames[i], expected)


def test_gil_released_while_rendering():
    vol = volcast.Volume(blobs((48, 48, 48)))
    done = threading.Event()
    ticks = 0

    def render():
        # ~0.2 s on one core of the 2-core VM (0.05 s at size 256, step 0.1, after the CPU
        # backend's speed-ups: too close to the 0.05 s this test needs)
        volcast.Renderer("cpu").render(vol, size=384, ess="none", step=0.05, threads=1)
        done.set()

    t = threading.Thread(target=render)
    start = time.perf_counter()
    t.start()
    while not done.is_set():
        ticks += 1
        time.sleep(0.001)
    t.join()
    elapsed = time.perf_counter() - start
    assert elapsed > 0.05, "the render was too short to tell"
    # With the GIL held through the render this thread could tick once or twice at most; a
    # loaded machine still gives it dozens of turns.
    assert ticks >= 10, f"only {ticks} ticks in {elapsed:.2f} s: the GIL was held"
