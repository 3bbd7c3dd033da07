#!/usr/bin/python3
"""The peer of issue 12: VTK's vtkFixedPointVolumeRayCastMapper on a raw u8 volume.

Run under Debian's /usr/bin/python3 (python3-vtk9) and xvfb-run; bench/cpu/cpu_vs_vtk.sh calls it.
The workload is the one bench_cpu_peer renders: the same raw volume (spacing 1, origin 0), the
eye on the -z axis at twice the box width from its centre looking at it (up +y), 53.13 degrees of
vertical field of view, the peer TF (cuda-samples volumeRender's 9 entries, alpha x 0.05 per
one-voxel step, over the values 0..255), trilinear interpolation, image 512^2, one ray per
pixel (no automatic image or sample-distance adjustment), the given sample distances.

Per (mode, threads, sample distance): `warmup` renders, then `reps` timed renders; the time of a
render is the wall time of renderWindow.Render() (the whole draw: ray casting plus putting the
512^2 image on the screen) and the mapper's own GetTimeToDraw(); the medians go to the JSON.
Modes: dvr (composite, no shading), dvr-shaded (composite, VTK's shading on with volcast's
ambient/diffuse/specular/power and a headlight), mip (maximum intensity), iso: the fixed-point
mapper has no iso-surface blend mode ("Only Composite, MIP, MinIP and additive modes are
supported"), so a surface the way its users draw one: composite, shaded, with an opacity step
from 0 to 1 at the iso value (rays stop at the first sample past it).
"""
import argparse
import json
import statistics
import sys
import time

import vtkmodules.vtkRenderingOpenGL2  # noqa: F401  (the render window and the image display)
import vtkmodules.vtkRenderingVolumeOpenGL2  # noqa: F401  (the ray-cast image display helper)
from vtkmodules.vtkCommonCore import vtkVersion
from vtkmodules.vtkIOImage import vtkImageReader2, vtkPNGWriter
from vtkmodules.vtkRenderingCore import (vtkColorTransferFunction, vtkRenderer, vtkRenderWindow,
                                         vtkVolume, vtkVolumeProperty, vtkWindowToImageFilter)
from vtkmodules.vtkCommonDataModel import vtkPiecewiseFunction
from vtkmodules.vtkRenderingVolume import vtkFixedPointVolumeRayCastMapper

# cuda-samples volumeRender's TF: entry i at (i + 0.5) / 9 of the value range.
PEER_RGBA = [(0, 0, 0, 0), (1, 0, 0, 1), (1, .5, 0, 1), (1, 1, 0, 1), (0, 1, 0, 1),
             (0, 1, 1, 1), (0, 0, 1, 1), (1, 0, 1, 1), (0, 0, 0, 0)]
SHADING = dict(ambient=0.25, diffuse=0.7, specular=0.35, power=32.0)  # volcast's defaults


def read_volume(path, n):
    r = vtkImageReader2()
    r.SetFileName(path)
    r.SetFileDimensionality(3)
    r.SetDataScalarTypeToUnsignedChar()
    r.SetNumberOfScalarComponents(1)
    r.SetDataExtent(0, n - 1, 0, n - 1, 0, n - 1)
    r.SetDataSpacing(1, 1, 1)
    r.SetDataOrigin(0, 0, 0)
    r.SetDataByteOrderToLittleEndian()
    r.FileLowerLeftOn()  # row 0 of the file is y = 0, as volcast reads it
    r.Update()
    return r


def volume_property(mode, iso_value, interpolation):
    colour = vtkColorTransferFunction()
    opacity = vtkPiecewiseFunction()
    for i, (r, g, b, a) in enumerate(PEER_RGBA):
        x = (i + 0.5) / 9 * 255.0
        colour.AddRGBPoint(x, r, g, b)
        if mode != 'iso':
            opacity.AddPoint(x, a * 0.05)
    if mode == 'iso':  # an opaque surface at the iso value
        opacity.AddPoint(0.0, 0.0)
        opacity.AddPoint(iso_value - 0.5, 0.0)
        opacity.AddPoint(iso_value, 1.0)
        opacity.AddPoint(255.0, 1.0)
    p = vtkVolumeProperty()
    p.SetColor(colour)
    p.SetScalarOpacity(opacity)
    p.SetScalarOpacityUnitDistance(1.0)  # alpha per one-voxel step, as volcast's TF
    if interpolation == 'linear':  # volcast samples trilinearly
        p.SetInterpolationTypeToLinear()
    else:
        p.SetInterpolationTypeToNearest()
    if mode in ('dvr-shaded', 'iso'):
        p.ShadeOn()
        p.SetAmbient(SHADING['ambient'])
        p.SetDiffuse(SHADING['diffuse'])
        p.SetSpecular(SHADING['specular'])
        p.SetSpecularPower(SHADING['power'])
    else:
        p.ShadeOff()
    return p


def make_scene(reader, n, size, mode, threads, iso_value, interpolation):
    mapper = vtkFixedPointVolumeRayCastMapper()
    mapper.SetInputConnection(reader.GetOutputPort())
    mapper.AutoAdjustSampleDistancesOff()
    mapper.LockSampleDistanceToInputSpacingOff()
    mapper.SetImageSampleDistance(1.0)
    mapper.SetNumberOfThreads(threads)
    if mode == 'mip':
        mapper.SetBlendModeToMaximumIntensity()
    else:
        mapper.SetBlendModeToComposite()
    volume = vtkVolume()
    volume.SetMapper(mapper)
    volume.SetProperty(volume_property(mode, iso_value, interpolation))
    ren = vtkRenderer()
    ren.SetBackground(0, 0, 0)
    ren.AddVolume(volume)
    win = vtkRenderWindow()
    win.SetOffScreenRendering(1)
    win.SetSize(size, size)
    win.AddRenderer(ren)
    cam = ren.GetActiveCamera()
    w = float(n - 1)  # box width in world units (voxel centres 0..n-1, spacing 1)
    c = (w / 2, w / 2, w / 2)
    cam.SetFocalPoint(*c)
    cam.SetPosition(c[0], c[1], c[2] - 2 * w)
    cam.SetViewUp(0, 1, 0)
    cam.SetViewAngle(53.13)
    ren.ResetCameraClippingRange()
    return win, mapper


def time_config(reader, args, mode, threads, step):
    win, mapper = make_scene(reader, args.n, args.size, mode, threads, args.iso,
                             args.interpolation)
    mapper.SetSampleDistance(step)
    mapper.SetInteractiveSampleDistance(step)
    for _ in range(args.warmup):
        win.Render()
    wall, draw = [], []
    for _ in range(args.reps):
        t0 = time.perf_counter()
        win.Render()
        wall.append((time.perf_counter() - t0) * 1e3)
        draw.append(mapper.GetTimeToDraw() * 1e3)
    if args.png:
        grab = vtkWindowToImageFilter()
        grab.SetInput(win)
        grab.Update()
        png = vtkPNGWriter()
        png.SetFileName(f'{args.png}vtk-{mode}-t{threads}-s{step}.png')
        png.SetInputConnection(grab.GetOutputPort())
        png.Write()
    threads_used = mapper.GetNumberOfThreads()
    # Close this window's X connection before the next config opens one. Not enough alone: VTK
    # 9.1 under xvfb still lost the X server at a second window at times ("bad X server
    # connection", 2026-12-18), so cpu_vs_vtk.sh runs each config in a process of its own.
    win.Finalize()
    return dict(mode=mode, threads=threads, step=step, reps=args.reps, warmup=args.warmup,
                wall_ms_median=statistics.median(wall), wall_ms_all=wall,
                draw_ms_median=statistics.median(draw), draw_ms_all=draw,
                threads_used=threads_used)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    ap.add_argument('--raw', required=True, help='raw u8 volume, n^3, x fastest')
    ap.add_argument('--n', type=int, default=256)
    ap.add_argument('--size', type=int, default=512)
    ap.add_argument('--steps', default='1.28,1.0,0.5')
    ap.add_argument('--threads', default='2,1')
    ap.add_argument('--modes', default='dvr,dvr-shaded,mip,iso')
    ap.add_argument('--iso', type=float, default=127.5, help='iso value in stored units')
    ap.add_argument('--interpolation', default='linear', choices=['linear', 'nearest'])
    ap.add_argument('--reps', type=int, default=7)
    ap.add_argument('--warmup', type=int, default=2)
    ap.add_argument('--png', default='', help='prefix: write the last frame of each config')
    ap.add_argument('--json', required=True)
    args = ap.parse_args()
    reader = read_volume(args.raw, args.n)
    runs = []
    for mode in args.modes.split(','):
        for threads in [int(t) for t in args.threads.split(',')]:
            for step in [float(s) for s in args.steps.split(',')]:
                r = time_config(reader, args, mode, threads, step)
                runs.append(r)
                print(f"vtk {mode:11s} threads {threads} step {step:4.2f}: "
                      f"Render() {r['wall_ms_median']:7.1f} ms, "
                      f"TimeToDraw {r['draw_ms_median']:7.1f} ms", flush=True)
    doc = dict(peer='vtkFixedPointVolumeRayCastMapper', vtk=vtkVersion.GetVTKVersion(),
               python=sys.version.split()[0], raw=args.raw, n=args.n, image=args.size,
               interpolation=args.interpolation, iso_value=args.iso, runs=runs)
    with open(args.json, 'w') as f:
        json.dump(doc, f, indent=2)


if __name__ == '__main__':
    main()
