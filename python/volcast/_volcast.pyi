# Type stubs of the compiled module (python/src/*.cpp); the docstrings there say more.
from typing import Any, Dict, Iterable, List, Optional, Sequence, Tuple, Union, overload

import numpy
import numpy.typing

Vec3 = Tuple[float, float, float]
ControlPoint = Tuple[float, float, float, float, float]  # x, r, g, b, a

class Volume:
    """A scalar volume; Volume(array) views a C-contiguous (z, y, x) u8/u16/i16/f32 array."""

    def __init__(
        self,
        array: Any,
        spacing: Optional[Sequence[float]] = None,
        origin: Optional[Sequence[float]] = None,
    ) -> None: ...
    @property
    def array(self) -> numpy.ndarray: ...
    @property
    def dims(self) -> Tuple[int, int, int]: ...
    @property
    def shape(self) -> Tuple[int, int, int]: ...
    @property
    def dtype(self) -> numpy.dtype: ...
    spacing: Vec3
    origin: Vec3
    @property
    def value_range(self) -> Tuple[float, float]: ...
    @property
    def nbytes(self) -> int: ...
    @property
    def data_ptr(self) -> int: ...
    @property
    def on_device(self) -> bool: ...
    @property
    def source(self) -> str: ...
    @property
    def notes(self) -> List[str]: ...
    def modified(self) -> None: ...

def load(
    path: str,
    format: Optional[str] = None,
    dims: Optional[Tuple[int, int, int]] = None,
    dtype: Union[str, numpy.typing.DTypeLike, None] = None,
    spacing: Optional[Sequence[float]] = None,
    endian: str = "little",
    header_bytes: int = 0,
) -> Volume: ...
def formats() -> Dict[str, bool]: ...

class TransferFunction:
    def __init__(
        self,
        points: Iterable[Sequence[float]],
        window: Optional[Tuple[float, float]] = None,
        name: str = "custom",
    ) -> None: ...
    @staticmethod
    def preset(name: str) -> "TransferFunction": ...
    @staticmethod
    def presets() -> List[str]: ...
    @staticmethod
    def load(path: str) -> "TransferFunction": ...
    @staticmethod
    def from_json(text: str, source: str = "<json>") -> "TransferFunction": ...
    @staticmethod
    def from_spec(spec: str) -> "TransferFunction": ...
    def to_json(self) -> str: ...
    def save(self, path: str) -> None: ...
    @property
    def points(self) -> List[ControlPoint]: ...
    @property
    def name(self) -> str: ...
    window: Optional[Tuple[float, float]]
    def with_points(self, points: Iterable[Sequence[float]]) -> "TransferFunction": ...
    def evaluate(self, x: float) -> Tuple[float, float, float, float]: ...

class Camera:
    def __init__(self) -> None: ...
    @staticmethod
    def orbit(
        volume: Union[Volume, "DistributedVolume"],
        azimuth: float = 30.0,
        elevation: float = 20.0,
        distance: float = 1.0,
        orthographic: bool = False,
        fov: float = 30.0,
    ) -> "Camera": ...
    @staticmethod
    def look_at(
        eye: Sequence[float],
        target: Sequence[float],
        up: Sequence[float] = (0.0, 0.0, 1.0),
        fov: float = 30.0,
        orthographic: bool = False,
        ortho_height: float = 2.0,
    ) -> "Camera": ...
    eye: Vec3
    target: Vec3
    up: Vec3
    fov: float
    ortho_height: float
    orthographic: bool

class Image:
    # Read-only attributes: the numpy view, the render's statistics, the size.
    array: numpy.ndarray
    stats: Dict[str, Any]
    width: int
    height: int
    shape: Tuple[int, int, int]
    def __array__(self, dtype: Any = None, copy: Optional[bool] = None) -> numpy.ndarray: ...
    def png(self, bits: int = 8) -> bytes: ...
    def _repr_png_(self) -> bytes: ...
    def save(self, path: str, bits: int = 8) -> None: ...

def read_image(path: str) -> Image: ...

class Renderer:
    def __init__(self, backend: str = "auto", gpu_memory_budget: Optional[str] = None) -> None: ...
    def render(
        self,
        volume: Volume,
        *,
        tf: Union[TransferFunction, str, None] = None,
        camera: Optional[Camera] = None,
        size: Union[int, Tuple[int, int], None] = None,
        mode: str = "dvr",
        step: float = 0.5,
        ess: Optional[str] = None,
        iso: Optional[float] = None,
        window: Optional[Tuple[float, float]] = None,
        termination: float = 0.99,
        shading: bool = True,
        light: Optional[Sequence[float]] = None,
        background: Optional[Sequence[float]] = None,
        jitter: bool = False,
        threads: int = 0,
        k: int = 4,
        dtype: str = "float32",
    ) -> Image: ...
    @property
    def backend(self) -> str: ...
    @property
    def device(self) -> str: ...

class MpiSession:
    """This process's MPI over all ranks (one per process), or over an mpi4py communicator;
    run the script under mpirun."""

    def __init__(self, comm: Optional[Any] = None) -> None: ...
    @property
    def rank(self) -> int: ...
    @property
    def size(self) -> int: ...
    @property
    def local_rank(self) -> int: ...
    @property
    def local_size(self) -> int: ...

class DistributedVolume:
    """This rank's share of a volume split over the session's ranks (distribute)."""

    @property
    def dims(self) -> Tuple[int, int, int]: ...
    @property
    def part_dims(self) -> Tuple[int, int, int]: ...
    @property
    def bricks(self) -> List[List[int]]: ...
    @property
    def ghost(self) -> int: ...
    @property
    def ranged(self) -> bool: ...
    @property
    def reading(self) -> str: ...
    @property
    def value_range(self) -> Tuple[float, float]: ...
    @property
    def non_finite(self) -> int: ...
    @property
    def spacing(self) -> Vec3: ...
    @property
    def origin(self) -> Vec3: ...
    @property
    def source(self) -> str: ...

def distribute(
    session: MpiSession,
    source: Union[str, Any, Volume, None],
    *,
    format: Optional[str] = None,
    dims: Optional[Sequence[int]] = None,
    dtype: Any = None,
    spacing: Optional[Sequence[float]] = None,
    endian: str = "little",
    header_bytes: int = 0,
    ghost: Optional[int] = None,
    root_only: bool = False,
) -> DistributedVolume: ...

class DistributedRenderer:
    def __init__(self, session: MpiSession, backend: str = "cpu") -> None: ...
    def render(
        self,
        volume: DistributedVolume,
        *,
        tf: Union[TransferFunction, str, None] = None,
        camera: Optional[Camera] = None,
        size: Union[int, Tuple[int, int], None] = None,
        mode: str = "dvr",
        step: float = 0.5,
        ess: Optional[str] = None,
        iso: Optional[float] = None,
        window: Optional[Tuple[float, float]] = None,
        termination: float = 0.99,
        shading: bool = True,
        light: Optional[Sequence[float]] = None,
        background: Optional[Sequence[float]] = None,
        jitter: bool = False,
        threads: int = 0,
        k: int = 4,
        dtype: str = "float32",
    ) -> Optional[Image]: ...
    @property
    def backend(self) -> str: ...
    @property
    def device(self) -> str: ...

def distributed_built() -> bool: ...
def cuda_backend_built() -> bool: ...
def cuda_device_available() -> bool: ...
def exr_available() -> bool: ...
