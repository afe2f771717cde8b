# SPDX-License-Identifier: MIT
"""Frame times of VTK's software unstructured-grid volume mappers on the blunt fin, for
comparison with bench/bench_render (same field, transfer function, 500 x 500, orthographic,
view 30, 20, zoom 1). Uses the installed python3-vtk9 only; needs an X display for the
render window (run under xvfb-run when there is none).

    build-perf/cli/polyvol convert examples/data/bluntfinxyz.bin+examples/data/bluntfinq.bin /tmp/fin.vtu
    build-perf/cli/polyvol tetrahedralize --split 5 examples/data/bluntfinxyz.bin+examples/data/bluntfinq.bin /tmp/fin_tets.vtu
    xvfb-run -a /usr/bin/python3 bench/vtk_compare.py --hex /tmp/fin.vtu --tets /tmp/fin_tets.vtu

Prints one line per mapper and mesh: median and best frame time over --frames renders.
"""
import argparse
import json
import math
import statistics
import time

import vtk


def read_tf(path):
    with open(path) as f:
        return json.load(f)


def volume_property(tf):
    colour = vtk.vtkColorTransferFunction()
    for p in tf["color"]:
        colour.AddRGBPoint(p["value"], *p["rgb"])
    opacity = vtk.vtkPiecewiseFunction()
    for p in tf["opacity"]:
        opacity.AddPoint(p["value"], p["alpha"])
    prop = vtk.vtkVolumeProperty()
    prop.SetColor(colour)
    prop.SetScalarOpacity(opacity)
    # polyvol's alphas are per opacity_unit_length grid units, as VTK's unit distance.
    prop.SetScalarOpacityUnitDistance(tf.get("opacity_unit_length", 1.0))
    prop.SetInterpolationTypeToLinear()
    prop.ShadeOff()
    return prop


def place_camera(cam, bounds, az_deg, el_deg, zoom):
    """polyvol's orbit_camera (render/src/camera.cpp), orthographic."""
    lo, hi = bounds[0::2], bounds[1::2]
    centre = [0.5 * (a + b) for a, b in zip(lo, hi)]
    radius = 0.5 * math.dist(lo, hi)
    az, el = math.radians(az_deg), math.radians(el_deg)
    d = [math.cos(el) * math.sin(az), math.sin(el), math.cos(el) * math.cos(az)]
    up = [-math.sin(el) * math.sin(az), math.cos(el), -math.sin(el) * math.cos(az)]
    cam.SetFocalPoint(*centre)
    cam.SetPosition(*[c + k * (2.0 * radius + 1.0) for c, k in zip(centre, d)])
    cam.SetViewUp(*up)
    cam.ParallelProjectionOn()
    cam.SetParallelScale(radius / zoom)  # half the view height: the bounding sphere fills it


def time_mapper(grid, mapper_name, prop, size, frames, field, png=None, integrator=None):
    grid.GetPointData().SetActiveScalars(field)
    mapper = getattr(vtk, mapper_name)()
    mapper.SetInputData(grid)
    if integrator:
        # Default (None): vtkUnstructuredGridPreIntegration, a table of segments pre-integrated
        # at quantised front / back scalars and lengths (fast, approximate). The linear
        # integrator integrates each segment's linear scalar like polyvol (exact for a
        # piecewise-linear transfer function, up to its own tolerances).
        mapper.SetRayIntegrator(getattr(vtk, integrator)())
    # Full resolution every frame: no sample-distance adjustment to meet a frame rate.
    mapper.AutoAdjustSampleDistancesOff()
    mapper.SetImageSampleDistance(1.0)
    volume = vtk.vtkVolume()
    volume.SetMapper(mapper)
    volume.SetProperty(prop)
    ren = vtk.vtkRenderer()
    ren.AddVolume(volume)
    ren.SetBackground(0, 0, 0)
    win = vtk.vtkRenderWindow()
    win.SetOffScreenRendering(1)
    win.SetSize(size, size)
    win.AddRenderer(ren)
    place_camera(ren.GetActiveCamera(), grid.GetBounds(), 30.0, 20.0, 1.0)
    win.Render()  # first frame: mapper set-up (sorting structures, etc.), not timed
    times = []
    for i in range(frames):
        # A camera change forces a new frame (the view itself stays the same).
        ren.GetActiveCamera().Modified()
        volume.Modified()
        t0 = time.perf_counter()
        win.Render()
        times.append(time.perf_counter() - t0)
    if png:
        grab = vtk.vtkWindowToImageFilter()
        grab.SetInput(win)
        grab.Update()
        writer = vtk.vtkPNGWriter()
        writer.SetFileName(png)
        writer.SetInputConnection(grab.GetOutputPort())
        writer.Write()
    return statistics.median(times), min(times)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--hex", help="blunt fin, hexahedra (.vtu)")
    ap.add_argument("--tets", help="blunt fin split to tetrahedra (.vtu)")
    ap.add_argument("--tf", default="examples/data/bluntfin_density_tf.json")
    ap.add_argument("--field", default="density")
    ap.add_argument("--size", type=int, default=500)
    ap.add_argument("--frames", type=int, default=5)
    ap.add_argument("--png", help="write each mapper's last frame to PNG-<mapper>-<mesh>.png")
    ap.add_argument("--linear", action="store_true",
                    help="also time the ray caster with vtkUnstructuredGridLinearRayIntegrator")
    ap.add_argument("--only", help="run only mappers whose name contains this (e.g. RayCast)")
    args = ap.parse_args()
    prop = volume_property(read_tf(args.tf))
    print("VTK", vtk.vtkVersion.GetVTKVersion())
    runs = []
    if args.hex:
        runs.append(("hexahedra", args.hex, "vtkUnstructuredGridVolumeZSweepMapper"))
    if args.tets:
        runs.append(("tetrahedra", args.tets, "vtkUnstructuredGridVolumeZSweepMapper"))
        runs.append(("tetrahedra", args.tets, "vtkUnstructuredGridVolumeRayCastMapper"))
        if args.linear:
            runs.append(("tetrahedra", args.tets, "vtkUnstructuredGridVolumeRayCastMapper",
                         "vtkUnstructuredGridLinearRayIntegrator"))
    for mesh, path, mapper, *integrator in runs:
        integrator = integrator[0] if integrator else None
        if args.only and args.only not in mapper:
            continue
        reader = vtk.vtkXMLUnstructuredGridReader()
        reader.SetFileName(path)
        reader.Update()
        grid = reader.GetOutput()
        label = mapper + (f"+{integrator}" if integrator else "")
        png = f"{args.png}-{label}-{mesh}.png" if args.png else None
        med, best = time_mapper(grid, mapper, prop, args.size, args.frames, args.field, png, integrator)
        print(f"{label} {mesh} ({grid.GetNumberOfCells()} cells) {args.size}x{args.size}: "
              f"median {med * 1e3:.0f} ms, best {best * 1e3:.0f} ms over {args.frames} frames", flush=True)


if __name__ == "__main__":
    main()
