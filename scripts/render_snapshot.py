#!/usr/bin/env python3
"""Renders a run's particle snapshot as a still image coloured by elevation (PAPER.md
Figs. 3, 6, 8): soil spheres at their radius coloured by z, frozen grains dimmed, the
wheel's members in grey, seen obliquely from the front and above.

    scripts/render_snapshot.py <snapshot.xdmf> [--time T] [--out FILE.png] [--size W H]

A snapshot index is <run dir>/snapshots/snapshot.xdmf (a scene with `outputs:
{snapshot_interval: ...}`); the default is its last time. Needs ParaView's pvpython
(Debian: paraview, python3-paraview; `WHEELSOIL_WITH_PARAVIEW=1 scripts/install-deps.sh`).
Debian's ParaView renders through X only, so this script re-runs itself in pvpython
under xvfb-run (Debian: xvfb) when that is installed, else on $DISPLAY.
"""
import argparse
import os
import shutil
import subprocess
import sys


def relaunch():
    """Runs this script again in pvpython, under xvfb-run when it is installed (a DISPLAY
    variable alone does not mean a server answers); once only (RENDER_SNAPSHOT_CHILD)."""
    pvpython = shutil.which("pvpython")
    if not pvpython:
        sys.exit("render_snapshot: pvpython not found (apt-get install paraview python3-paraview, "
                 "or WHEELSOIL_WITH_PARAVIEW=1 scripts/install-deps.sh)")
    command = [pvpython, os.path.abspath(__file__)] + sys.argv[1:]
    xvfb = shutil.which("xvfb-run")
    if xvfb:
        command = [xvfb, "-a", "-s", "-screen 0 1920x1080x24"] + command
    elif not os.environ.get("DISPLAY"):
        sys.exit("render_snapshot: no DISPLAY and no xvfb-run (apt-get install xvfb xauth): Debian's "
                 "ParaView cannot render off screen on its own")
    env = dict(os.environ, RENDER_SNAPSHOT_CHILD="1")
    sys.exit(subprocess.call(command, env=env))


def render(args):
    from paraview import simple as pv

    reader = pv.OpenDataFile(args.snapshot)
    times = list(getattr(reader, "TimestepValues", []) or [])
    time = args.time if args.time is not None else (times[-1] if times else 0.0)
    view = pv.GetActiveViewOrCreate("RenderView")
    view.ViewSize = list(args.size)
    view.ViewTime = time
    view.Background = [1, 1, 1]
    view.OrientationAxesVisibility = 0
    try:
        view.UseColorPaletteForBackground = 0
    except AttributeError:
        pass

    # The snapshot is one polyvertex cell, which Threshold cannot split: a programmable
    # filter keeps the points of the kinds wanted (0 soil, 1 frozen, 2 wheel member).
    def spheres(lower, upper):
        kind = pv.ProgrammableFilter(Input=reader)
        kind.OutputDataSetType = "vtkPolyData"
        kind.Script = f"""
import numpy as np
from vtkmodules.numpy_interface import dataset_adapter as dsa
source = dsa.WrapDataObject(self.GetInputDataObject(0, 0))
out = dsa.WrapDataObject(self.GetOutputDataObject(0))
keep = np.where((source.PointData["kind"] >= {lower}) & (source.PointData["kind"] <= {upper}))[0]
out.SetPoints(source.Points[keep])
for name in ("radius", "elevation"):
    out.PointData.append(source.PointData[name][keep], name)
"""
        glyph = pv.Glyph(Input=kind, GlyphType="Sphere")
        glyph.ScaleArray = ["POINTS", "radius"]
        glyph.ScaleFactor = 2.0  # the glyph source has radius 0.5
        glyph.GlyphMode = "All Points"
        glyph.GlyphType.ThetaResolution = glyph.GlyphType.PhiResolution = 10
        return kind, pv.Show(glyph, view)

    soil_points, soil = spheres(0, 1)  # free soil (0) and frozen walls (1)
    pv.ColorBy(soil, ("POINTS", "elevation"))
    lut = pv.GetColorTransferFunction("elevation")
    lut.ApplyPreset("Viridis (matplotlib)", True)
    # colour over the bed's 1st-99th percentiles, not an escaped grain far below
    import numpy as np
    from paraview import servermanager
    from vtkmodules.numpy_interface import dataset_adapter as dsa
    soil_points.UpdatePipeline(time)
    z = dsa.WrapDataObject(servermanager.Fetch(soil_points)).PointData["elevation"]
    lut.RescaleTransferFunction(float(np.percentile(z, 1)), float(np.percentile(z, 99)))
    bar = pv.GetScalarBar(lut, view)
    bar.Title, bar.ComponentTitle = "elevation z (m)", ""
    bar.TitleColor = bar.LabelColor = [0, 0, 0]
    soil.SetScalarBarVisibility(view, True)
    _, wheel = spheres(2, 2)
    wheel.DiffuseColor = wheel.AmbientColor = [0.55, 0.55, 0.6]
    wheel.ColorArrayName = ["POINTS", ""]  # solid colour

    view.CameraPosition = [0, -1, 0.6]  # x along the bed, y across it, z up
    view.CameraFocalPoint = [0, 0, 0]
    view.CameraViewUp = [0, 0, 1]
    view.ResetCamera()
    pv.GetActiveCamera().Dolly(1.6)
    pv.Render(view)
    pv.SaveScreenshot(args.out, view, ImageResolution=list(args.size))
    print(f"render_snapshot: {args.out} (t = {time:g} s, {args.snapshot})")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("snapshot", help="snapshot index (.xdmf)")
    parser.add_argument("--time", type=float, help="simulated time to draw (default: the last snapshot)")
    parser.add_argument("--out", default="snapshot.png", help="image to write (PNG)")
    parser.add_argument("--size", type=int, nargs=2, default=(1600, 900), metavar=("W", "H"))
    args = parser.parse_args()
    if not os.path.exists(args.snapshot):
        sys.exit(f"render_snapshot: no snapshot {args.snapshot}")
    if os.environ.get("RENDER_SNAPSHOT_CHILD") != "1":
        relaunch()  # in pvpython, with a display
    render(args)


if __name__ == "__main__":
    main()
