"""Volume from arrays without a copy, its checks, and volcast.load."""

import gc

import numpy as np
import pytest
import volcast
from conftest import blobs


@pytest.mark.parametrize("dtype", [np.uint8, np.uint16, np.int16, np.float32])
def test_no_copy(dtype):
    arr = blobs(dtype=dtype)
    vol = volcast.Volume(arr)
    assert vol.data_ptr == arr.ctypes.data  # the renderer reads the caller's memory
    assert np.shares_memory(vol.array, arr)
    assert vol.array.dtype == arr.dtype and vol.shape == arr.shape
    assert vol.dims == (arr.shape[2], arr.shape[1], arr.shape[0])


def test_array_kept_alive():
    arr = blobs(dtype=np.uint16)
    expected, ptr = arr.copy(), arr.ctypes.data
    vol = volcast.Volume(arr)
    del arr
    gc.collect()
    assert vol.data_ptr == ptr
    np.testing.assert_array_equal(vol.array, expected)
    img = volcast.Renderer("cpu").render(vol, size=16)
    assert img.array.shape == (16, 16, 4)


def test_read_only_array_stays_read_only():
    arr = blobs()
    arr.flags.writeable = False
    vol = volcast.Volume(arr)
    assert not vol.array.flags.writeable


def test_buffer_protocol_without_copy():
    arr = blobs()
    vol = volcast.Volume(memoryview(arr))
    assert vol.data_ptr == arr.ctypes.data


def test_spacing_origin_range():
    arr = blobs(dtype=np.int16)
    vol = volcast.Volume(arr, spacing=(0.5, 1, 2), origin=(-1, 0, 3))
    assert vol.spacing == (0.5, 1.0, 2.0) and vol.origin == (-1.0, 0.0, 3.0)
    assert vol.value_range == (float(arr.min()), float(arr.max()))
    vol.spacing = (1, 1, 1)
    assert vol.spacing == (1.0, 1.0, 1.0)
    assert vol.nbytes == arr.nbytes


@pytest.mark.parametrize(
    "make,message",
    [
        (lambda: blobs().astype(np.float64), "dtype: expected uint8, uint16, int16 or float32"),
        (lambda: blobs().astype(np.int32), "dtype"),
        (lambda: blobs() > 10, "dtype"),
        (lambda: blobs(dtype=np.uint16).astype(">u2"), "native byte order"),
        (lambda: blobs()[:, :, ::2], "layout: expected C-contiguous"),
        (lambda: np.asfortranarray(blobs()), "layout: expected C-contiguous"),
        (lambda: np.zeros((0, 4, 4), np.uint8), "shape: expected three positive sizes"),
        (lambda: np.zeros((4, 4), np.uint8), "shape: expected 3 dimensions"),
        (lambda: [[[1, 2]]], "dtype"),
    ],
)
def test_bad_arrays(make, message):
    with pytest.raises(ValueError, match=message):
        volcast.Volume(make())


@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf])
def test_non_finite_refused(bad):
    arr = blobs(dtype=np.float32)
    arr[3, 4, 5] = bad
    arr[1, 1, 1] = bad
    with pytest.raises(ValueError, match="values: expected finite numbers, found 2 NaN/Inf"):
        volcast.Volume(arr)


def test_bad_spacing():
    with pytest.raises(ValueError, match="spacing: expected three positive numbers"):
        volcast.Volume(blobs(), spacing=(1, 0, 1))


def test_modified_updates_range_and_image():
    arr = blobs(dtype=np.float32)
    vol = volcast.Volume(arr)
    r = volcast.Renderer("cpu")
    before = r.render(vol, size=24, tf="grayscale", window=(0, 1)).array.copy()
    arr[:] = 0.0
    arr[5:15, 5:15, 5:15] = 0.5
    vol.modified()
    assert vol.value_range == (0.0, 0.5)
    after = r.render(vol, size=24, tf="grayscale", window=(0, 1)).array
    assert not np.array_equal(before, after)
    arr[0, 0, 0] = np.nan
    with pytest.raises(ValueError, match="NaN/Inf"):
        vol.modified()


def test_load_raw(tmp_path):
    arr = blobs(dtype=np.uint16)
    path = tmp_path / "v.raw"
    arr.tofile(path)
    nz, ny, nx = arr.shape
    vol = volcast.load(str(path), dims=(nx, ny, nz), dtype="u16", spacing=(1, 2, 3))
    np.testing.assert_array_equal(vol.array, arr)
    assert vol.spacing == (1.0, 2.0, 3.0)
    vol2 = volcast.load(str(path), dims=(nx, ny, nz), dtype=np.uint16)
    np.testing.assert_array_equal(vol2.array, arr)


def test_load_errors(tmp_path):
    with pytest.raises(ValueError, match="missing.nrrd"):
        volcast.load(str(tmp_path / "missing.nrrd"))
    path = tmp_path / "v.raw"
    np.zeros(10, np.uint8).tofile(path)
    with pytest.raises(ValueError, match="file size: expected"):
        volcast.load(str(path), dims=(4, 4, 4), dtype="u8")
    with pytest.raises(ValueError, match="need both dims"):
        volcast.load(str(path), dims=(4, 4, 4))
    with pytest.raises(ValueError, match="dtype"):
        volcast.load(str(path), dims=(2, 5, 1), dtype="u64")


def test_load_replaces_non_finite_like_the_cli(tmp_path):
    arr = blobs(dtype=np.float32)
    arr[2, 2, 2] = np.nan
    path = tmp_path / "v.raw"
    arr.tofile(path)
    nz, ny, nx = arr.shape
    with pytest.warns(RuntimeWarning, match="1 NaN/Inf voxels treated as empty"):
        vol = volcast.load(str(path), dims=(nx, ny, nz), dtype="f32")
    assert np.isfinite(vol.array).all()


def test_load_every_format_listed(shared_data):
    formats = volcast.formats()
    assert formats["nrrd"] and formats["raw"]
    vol = volcast.load(str(shared_data / "vtk-data" / "ironProt.vtk"))
    assert vol.dims == (68, 68, 68)


class FakeDeviceArray:
    """What CuPy exposes; the pointer is never read without a CUDA device."""

    __cuda_array_interface__ = {
        "shape": (4, 4, 4), "typestr": "|u1", "data": (0xDEAD0000, False), "version": 3,
        "strides": None, "stream": 1,
    }


def test_device_array_without_gpu():
    if volcast.cuda_device_available():
        pytest.skip("a CUDA device is present (this test covers machines without one)")
    with pytest.raises(RuntimeError, match="device array: (no CUDA device|this build)"):
        volcast.Volume(FakeDeviceArray())
