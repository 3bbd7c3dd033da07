"""Frames of a camera orbiting a volume: for animations and quick looks."""

from typing import Any, Iterator, Optional

from ._volcast import Camera, Image, Renderer, Volume


def turntable(
    volume: Volume,
    frames: int = 36,
    *,
    renderer: Optional[Renderer] = None,
    elevation: float = 20.0,
    distance: float = 1.0,
    start: float = 0.0,
    orthographic: bool = False,
    fov: float = 30.0,
    **render_args: Any,
) -> Iterator[Image]:
    """Yields `frames` images, the camera orbiting the volume's centre once (azimuth from `start`
    in equal steps). Other keyword arguments go to Renderer.render (tf=, size=, mode=, ...)."""
    if frames < 1:
        raise ValueError(f"frames: expected at least 1, found {frames}")
    renderer = renderer or Renderer()
    for i in range(frames):
        azimuth = start + 360.0 * i / frames
        camera = Camera.orbit(volume, azimuth, elevation, distance, orthographic, fov)
        yield renderer.render(volume, camera=camera, **render_args)
