"""The module's image equals `volcast render`'s for the same arguments, bit for bit (CPU)."""

import subprocess

import numpy as np
import pytest
import volcast
from conftest import blobs, decode_png8

TYPES = {np.uint8: "u8", np.uint16: "u16", np.int16: "i16", np.float32: "f32"}

# (CLI flags, the same as render() keyword arguments, the orbit: az, el, dist, ortho, fov)
CASES = {
    "defaults": ([], {}, (30, 20, 1, False, 30)),
    "mip-grayscale-no-ess": (
        ["--mode", "mip", "--tf", "grayscale", "--ess", "none", "--camera", "45,30,1.2"],
        {"mode": "mip", "tf": "grayscale", "ess": "none"},
        (45, 30, 1.2, False, 30),
    ),
    "iso-ortho-light": (
        ["--mode", "iso", "--iso", "120", "--ortho", "--camera", "90,0,1.1", "--light", "1,0,1",
         "--background", "1,1,1"],
        {"mode": "iso", "iso": 120, "light": (1, 0, 1), "background": (1, 1, 1)},
        (90, 0, 1.1, True, 30),
    ),
    "jitter-step-window-corners": (
        ["--jitter", "--step", "0.25", "--termination", "1", "--window", "20,200", "--ess",
         "corners", "--k", "2", "--fov", "40", "--threads", "1", "--no-shading"],
        {"jitter": True, "step": 0.25, "termination": 1.0, "window": (20, 200), "ess": "corners",
         "k": 2, "threads": 1, "shading": False},
        (30, 20, 1, False, 40),
    ),
}


def cli_render(cli, tmp_path, source, flags, size=(64, 48)):
    """Renders with the CLI to float EXR and 8-bit PNG; returns (float array, uint8 array)."""
    out = {}
    for ext in ("exr", "png"):
        path = tmp_path / f"cli.{ext}"
        cmd = [cli, "render", *source, "--size", f"{size[0]}x{size[1]}", "-o", str(path), *flags]
        subprocess.run(cmd, check=True, capture_output=True)
        out[ext] = path
    return volcast.read_image(str(out["exr"])).array, decode_png8(out["png"])


def module_render(volume, kwargs, orbit, size=(64, 48)):
    az, el, dist, ortho, fov = orbit
    camera = volcast.Camera.orbit(volume, az, el, dist, ortho, fov)
    r = volcast.Renderer("cpu")
    lin = r.render(volume, camera=camera, size=size, **kwargs)
    srgb = r.render(volume, camera=camera, size=size, dtype="uint8", **kwargs)
    return lin.array, srgb.array


def assert_bitwise(a, b):
    assert a.shape == b.shape and a.dtype == b.dtype
    if a.dtype == np.float32:
        a, b = a.view(np.uint32), b.view(np.uint32)
    differ = np.count_nonzero(a != b)
    assert differ == 0, f"{differ} of {a.size} values differ"


@pytest.fixture(autouse=True)
def _need_exr():
    if not volcast.exr_available():
        pytest.skip("this build has no OpenEXR output (libopenexr-dev): no float images to compare")


@pytest.mark.parametrize("case", sorted(CASES))
def test_array_equals_cli(cli, tmp_path, case):
    flags, kwargs, orbit = CASES[case]
    arr = blobs(dtype=np.uint8)
    raw = tmp_path / "vol.raw"
    arr.tofile(raw)
    nz, ny, nx = arr.shape
    source = [str(raw), "--dims", f"{nx},{ny},{nz}", "--type", "u8"]
    cli_lin, cli_srgb = cli_render(cli, tmp_path, source, flags)
    lin, srgb = module_render(volcast.Volume(arr), kwargs, orbit)
    assert_bitwise(lin, cli_lin)
    assert_bitwise(srgb, cli_srgb)


@pytest.mark.parametrize("dtype", [np.uint16, np.int16, np.float32])
def test_types_and_spacing_equal_cli(cli, tmp_path, dtype):
    arr = blobs((16, 20, 24), dtype=dtype)
    raw = tmp_path / "vol.raw"
    arr.tofile(raw)
    nz, ny, nx = arr.shape
    source = [str(raw), "--dims", f"{nx},{ny},{nz}", "--type", TYPES[dtype],
              "--spacing", "0.5,0.75,1.5"]
    cli_lin, cli_srgb = cli_render(cli, tmp_path, source, ["--tf", "cool-warm"])
    vol = volcast.Volume(arr, spacing=(0.5, 0.75, 1.5))
    lin, srgb = module_render(vol, {"tf": "cool-warm"}, (30, 20, 1, False, 30))
    assert_bitwise(lin, cli_lin)
    assert_bitwise(srgb, cli_srgb)


@pytest.mark.parametrize(
    "name,flags,kwargs",
    [
        ("kan_inr/nucleon_41x41x41_uint8.raw", ["--tf", "cool-warm"], {"tf": "cool-warm"}),
        ("vtk-data/headsq/quarter.nhdr", ["--tf", "ct-bone", "--mode", "mip"],
         {"tf": "ct-bone", "mode": "mip"}),
    ],
)
def test_loaded_file_equals_cli(cli, tmp_path, shared_data, name, flags, kwargs):
    path = shared_data / name
    if not path.exists():
        pytest.skip(f"dataset absent: {path}")
    cli_lin, cli_srgb = cli_render(cli, tmp_path, [str(path)], flags)
    lin, srgb = module_render(volcast.load(str(path)), kwargs, (30, 20, 1, False, 30))
    assert_bitwise(lin, cli_lin)
    assert_bitwise(srgb, cli_srgb)
