"""Renderer, TransferFunction, Camera, Image, turntable and the errors they raise."""

import json
import resource
import subprocess
import sys
import textwrap

import numpy as np
import pytest
import volcast
from conftest import blobs


@pytest.fixture(scope="module")
def vol():
    return volcast.Volume(blobs())


@pytest.fixture(scope="module")
def cpu():
    return volcast.Renderer("cpu")


def test_image_and_stats(vol, cpu):
    img = cpu.render(vol, size=(40, 30))
    assert img.array.shape == (30, 40, 4) and img.array.dtype == np.float32
    assert np.asarray(img).shape == (30, 40, 4)
    assert img.width == 40 and img.height == 30
    s = img.stats
    assert s["backend"] == "cpu" and s["rays"] == 1200 and s["samples"] > 0
    assert s["total_ms"] >= s["stage2_ms"] >= 0 and 0 <= s["skipped_fraction"] <= 1
    srgb = cpu.render(vol, size=(40, 30), dtype="uint8").array
    assert srgb.dtype == np.uint8 and srgb.shape == (30, 40, 4)
    assert cpu.backend == "cpu" and cpu.device


def test_png_for_jupyter(vol, cpu, tmp_path):
    img = cpu.render(vol, size=20)
    png = img._repr_png_()
    assert png[:8] == b"\x89PNG\r\n\x1a\n"
    img.save(str(tmp_path / "a.png"))
    assert (tmp_path / "a.png").read_bytes() == png
    assert img.png(bits=16) != png


def test_modes_differ(vol, cpu):
    images = {m: cpu.render(vol, size=24, mode=m).array for m in ("dvr", "mip", "iso")}
    assert not np.array_equal(images["dvr"], images["mip"])
    assert not np.array_equal(images["dvr"], images["iso"])


def test_transfer_functions(vol, cpu, tmp_path):
    assert "ct-bone" in volcast.TransferFunction.presets()
    preset = volcast.TransferFunction.preset("cool-warm")
    points = [(0.0, 0, 0, 0, 0), (0.5, 1, 0.5, 0, 0.2), (1.0, 1, 1, 1, 0.8)]
    tf = volcast.TransferFunction(points, window=(10, 250), name="mine")
    assert tf.points[1] == pytest.approx(points[1]) and tf.window == (10.0, 250.0)
    assert tf.evaluate(0.5) == pytest.approx((1, 0.5, 0, 0.2))
    path = tmp_path / "tf.json"
    tf.save(str(path))
    assert json.loads(path.read_text())["name"] == "mine"
    loaded = volcast.TransferFunction.load(str(path))
    a = cpu.render(vol, size=24, tf=loaded).array
    b = cpu.render(vol, size=24, tf=str(path)).array
    np.testing.assert_array_equal(a, b)
    edited = tf.with_points([(0.0, 0, 0, 0, 0), (1.0, 0, 1, 0, 1)])
    assert not np.array_equal(a, cpu.render(vol, size=24, tf=edited).array)
    assert not np.array_equal(a, cpu.render(vol, size=24, tf=preset).array)


def test_bad_transfer_functions():
    with pytest.raises(ValueError, match="strictly greater"):
        volcast.TransferFunction([(0.5, 0, 0, 0, 0), (0.2, 1, 1, 1, 1)])
    with pytest.raises(ValueError, match="preset"):
        volcast.TransferFunction.preset("no-such-preset")
    with pytest.raises(ValueError):
        volcast.TransferFunction.from_json('{"points": [[0, 1]]}')


def test_cameras(vol, cpu):
    orbit = volcast.Camera.orbit(vol, 30, 20)
    default = cpu.render(vol, size=24).array
    np.testing.assert_array_equal(default, cpu.render(vol, size=24, camera=orbit).array)
    side = volcast.Camera.orbit(vol, 90, 0, 1.5, orthographic=True)
    assert side.orthographic
    assert not np.array_equal(default, cpu.render(vol, size=24, camera=side).array)
    centre = [0.5 * (n - 1) for n in vol.dims]
    look = volcast.Camera.look_at((centre[0], -60, centre[2]), centre, fov=40)
    assert cpu.render(vol, size=24, camera=look).array[..., 3].max() > 0
    with pytest.raises(ValueError, match="target"):
        volcast.Camera.look_at((1, 1, 1), (1, 1, 1))
    with pytest.raises(ValueError, match="distance"):
        volcast.Camera.orbit(vol, 0, 0, -1)


def test_turntable(vol):
    frames = list(volcast.turntable(vol, 4, size=16, renderer=volcast.Renderer("cpu")))
    assert len(frames) == 4
    assert not np.array_equal(frames[0].array, frames[1].array)
    with pytest.raises(ValueError):
        next(volcast.turntable(vol, 0))


@pytest.mark.parametrize(
    "kwargs,message",
    [
        ({"size": (0, 64)}, "width: expected 1..16384"),
        ({"size": (20000, 10)}, "width: expected 1..16384"),
        ({"mode": "xray"}, "mode: expected dvr|mip|iso, found 'xray'"),
        ({"ess": "always"}, "ess: expected none|corners|conservative"),
        ({"tf": "no-such-preset"}, "no-such-preset"),
        ({"step": 0}, "step: expected 0.01..64"),
        ({"background": (2, 0, 0)}, "background"),
        ({"window": (5, 1)}, "window"),
        ({"dtype": "float64"}, "dtype: expected float32|uint8"),
    ],
)
def test_bad_render_arguments(vol, cpu, kwargs, message):
    with pytest.raises(ValueError, match=message):
        cpu.render(vol, **kwargs)


def test_backends():
    with pytest.raises(ValueError, match="backend: expected cpu|cuda|auto"):
        volcast.Renderer("xray")
    assert volcast.Renderer("auto").backend in ("cpu", "cuda")
    if volcast.cuda_device_available():
        return
    # No device: a RuntimeError (GPU) with a CUDA build, a ValueError (usage) without one.
    error = RuntimeError if volcast.cuda_backend_built() else ValueError
    with pytest.raises(error, match="--backend cuda"):
        volcast.Renderer("cuda")


def test_out_of_memory_is_memory_error():
    """A frame larger than the address space allowed: std::bad_alloc -> MemoryError."""
    code = textwrap.dedent(
        """
        import resource, numpy as np, volcast
        vol = volcast.Volume(np.ones((4, 4, 4), np.uint8))
        r = volcast.Renderer("cpu")
        resource.setrlimit(resource.RLIMIT_AS, (3 << 30, resource.RLIM_INFINITY))
        try:
            r.render(vol, size=(16384, 16384), threads=1)
        except MemoryError:
            print("MemoryError")
        """
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert "MemoryError" in out.stdout, out.stderr
    assert resource  # the child sets the limit; this process keeps its own
