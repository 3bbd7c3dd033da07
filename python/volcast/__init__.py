"""volcast: direct volume rendering of numpy arrays and volume files, on the CPU or a CUDA GPU.

    import numpy as np, volcast
    vol = volcast.Volume(np.load("ct.npy"), spacing=(0.7, 0.7, 1.25))   # no copy
    img = volcast.Renderer().render(vol, tf="ct-bone", size=(800, 600))
    img.array        # numpy (600, 800, 4) float32, linear premultiplied RGBA
    img.stats        # {"total_ms": ..., "samples": ..., "backend": "cpu", ...}
    img              # in Jupyter: the picture

Arrays are (z, y, x) with x fastest (numpy's C order); spacing, origin and dims are (x, y, z).

Under mpirun, one brick of the volume per rank, composited onto rank 0 (docs/distributed.md):

    mpi = volcast.MpiSession()
    vol = volcast.distribute(mpi, "ct.nrrd")          # raw and NRRD: each rank reads its part
    img = volcast.DistributedRenderer(mpi).render(vol, tf="ct-bone")   # None on ranks > 0
"""

from ._volcast import (
    Camera as Camera,
    DistributedRenderer as DistributedRenderer,
    DistributedVolume as DistributedVolume,
    Image as Image,
    MpiSession as MpiSession,
    Renderer as Renderer,
    TransferFunction as TransferFunction,
    Volume as Volume,
    cuda_backend_built as cuda_backend_built,
    cuda_device_available as cuda_device_available,
    distribute as distribute,
    distributed_built as distributed_built,
    exr_available as exr_available,
    formats as formats,
    load as load,
    read_image as read_image,
)
from .turntable import turntable as turntable

__version__ = "0.1.0"
__all__ = [
    "Camera",
    "DistributedRenderer",
    "DistributedVolume",
    "Image",
    "MpiSession",
    "Renderer",
    "TransferFunction",
    "Volume",
    "cuda_backend_built",
    "cuda_device_available",
    "distribute",
    "distributed_built",
    "exr_available",
    "formats",
    "load",
    "read_image",
    "turntable",
]
