"""Device arrays on a real GPU (issue 14): voxels already in GPU memory, handed over by
__cuda_array_interface__ as CuPy or PyTorch would, rendered by the CUDA backend device to device.
No CuPy needed: the test allocates and fills GPU memory through the CUDA runtime by ctypes.
Skips without a CUDA device (test_volume.py covers that case)."""

import ctypes
import ctypes.util
import glob

import numpy as np
import pytest
import volcast

from conftest import blobs

pytestmark = pytest.mark.skipif(not volcast.cuda_device_available(),
                                reason="no CUDA device on this machine")


def cudart():
    names = [ctypes.util.find_library("cudart")] + sorted(glob.glob("/usr/local/cuda/lib64/libcudart.so*"))
    for name in names:
        if name:
            try:
                return ctypes.CDLL(name)
            except OSError:
                continue
    pytest.skip("libcudart not found for ctypes")


class DeviceArray:
    """A C-contiguous copy of a numpy array in GPU memory, exposing __cuda_array_interface__."""

    def __init__(self, host, stream=1):
        host = np.ascontiguousarray(host)
        self.rt = cudart()
        self.ptr = ctypes.c_void_p()
        assert self.rt.cudaMalloc(ctypes.byref(self.ptr), ctypes.c_size_t(host.nbytes)) == 0
        assert self.rt.cudaMemcpy(self.ptr, host.ctypes.data_as(ctypes.c_void_p),
                                  ctypes.c_size_t(host.nbytes), 1) == 0  # host to device
        self.__cuda_array_interface__ = {
            "shape": host.shape, "typestr": host.dtype.str, "data": (self.ptr.value, False),
            "version": 3, "strides": None, "stream": stream,
        }

    def free(self):
        self.rt.cudaFree(self.ptr)


@pytest.mark.parametrize("dtype", [np.uint8, np.uint16, np.float32])
def test_device_array_renders_like_the_host_array(dtype):
    host = blobs((40, 48, 56), dtype)
    dev = DeviceArray(host)
    try:
        renderer = volcast.Renderer("cuda")
        kw = dict(size=(96, 80), mode="dvr", step=0.5, ess="none")
        from_host = np.asarray(renderer.render(volcast.Volume(host), **kw))
        from_device = np.asarray(renderer.render(volcast.Volume(dev), **kw))
        assert from_device.shape == from_host.shape
        assert np.abs(from_device.astype(np.float64) - from_host).max() <= 1 / 255
        assert from_host.max() > 0  # something was drawn
    finally:
        dev.free()


def test_device_array_needs_the_cuda_backend():
    dev = DeviceArray(blobs((8, 8, 8)))
    try:
        with pytest.raises(ValueError, match="voxels in device memory"):
            volcast.Renderer("cpu").render(volcast.Volume(dev), size=(16, 16))
    finally:
        dev.free()
