#!/usr/bin/env pvbatch
"""The ParaView plugin under pvbatch (serial, or `mpirun -np 2 pvbatch` with --parallel).

Serial (the default):
 1. LoadPlugin, read Blunt Fin (PLOT3D), Tetrahedralize + MergeBlocks, Show, switch the
    representation to 'Tetra Volume' (it must be offered for unstructured grids);
 2. set Method and Integration, check the proxy and the VTK object hold them and that a
    value outside the enumeration is refused;
 3. colour by Density, edit the colour map and the opacity function (a narrow spike), render:
    the edit must change the image; screenshot -> --out;
 4. the active volume mapper is vtkTetraVolumeMapper; compare with the baseline
    <--baseline root>_vtkTetraVolumeMapper.png (vtkImageDifference);
 5. Method 'CPU Ray Cast' (the same integration): the CPU ray caster draws, and the image
    matches the same baseline and the Cell Projection one (AGREE_MAX, AGREE_BAD); Method 'Auto' on a software GL (GL_RENDERER llvmpipe,
    softpipe, SWR, OSMesa) draws with the CPU ray caster, with the reason;
 6. BlendMode: each of Maximum / Minimum / Average Intensity and Additive reaches the
    mapper, changes the image, and Ray Cast, Cell Projection and CPU Ray Cast (three
    implementations of the same exact per-cell model) draw it alike (AGREE_MAX, AGREE_BAD);
    a value outside the enumeration is refused;
 7. Shade: the volume's property is lit (Auto on a software GL draws it with the CPU ray
    caster), Ray Cast and Cell Projection draw it alike (AGREE_MAX, AGREE_BAD), Specular
    (shared with the surface's Lighting group) brightens it, and Shade off restores it;
 8. a grid of voxels (non-tetrahedral cells) renders through the representation's
    tetrahedralization, as ParaView's 'Volume' does.
Parallel (--parallel --reference SERIAL.png): the same scene as steps 1-3 with the data
distributed over the ranks and ordered compositing; compared with the serial screenshot
(max per-channel difference and mean difference, limits below).
Autoload (no --plugin): PV_PLUGIN_PATH loads the plugin at start-up; tetraMesh.vtk renders
with 'Tetra Volume' (the README's way of making the plugin always available).
Exit status 0 pass, 1 fail (the script raises).
"""

import argparse
import os
import sys

from paraview.simple import (ColorBy, CreateRenderView, GetColorTransferFunction,
                             GetOpacityTransferFunction, Hide, LegacyVTKReader, LoadPlugin,
                             MergeBlocks, PLOT3DReader, Render, ResetCamera, SaveScreenshot,
                             Show, Tetrahedralize, Wavelet)
from vtkmodules.vtkImagingCore import vtkImageDifference
from vtkmodules.vtkParallelCore import vtkMultiProcessController

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from tvplugintest import check, read_png, run_with_plugin, software_gl  # noqa: E402

SIZE = [300, 300]
# Serial against 2 ranks. ParaView's ordered compositing of unstructured volumes
# (vtkPVRenderView: kd-tree redistribution, boundary cells assigned to one rank, not clipped;
# each rank sorts and projects its own cells, IceT blends the ranks in kd-tree order) is not
# exact where cells straddle the split: measured here, for this plugin and for ParaView's own
# 'Volume' alike, max 38/255, mean 0.16/255, 1.2% of the pixels off by more than 2/255.
SERIAL_TO_PARALLEL_MAX = 48.0 / 255.0      # largest per-channel difference allowed
SERIAL_TO_PARALLEL_MEAN = 0.5 / 255.0      # mean absolute difference allowed
SERIAL_TO_PARALLEL_BAD = 0.03              # fraction of pixels off by > 2/255 allowed
BASELINE_THRESHOLD = 0.05              # vtkImageDifference thresholded error
# Two methods of the same exact per-cell model (GPU and CPU ray casting per blend mode, cell
# projection and the CPU caster in composite): largest per-channel difference and fraction of
# pixels off by more than 2/255 allowed. They differ in float rounding and in the 8-bit
# screenshot: measured at most 1/255 and no pixel off by more than 2/255.
AGREE_MAX = 3.0 / 255.0
AGREE_BAD = 0.001
BLEND_MODES = ("Maximum Intensity", "Minimum Intensity", "Average Intensity", "Additive")


def parse():
    p = argparse.ArgumentParser()
    p.add_argument("--plugin", help="plugin to LoadPlugin (else PV_PLUGIN_PATH must load it)")
    p.add_argument("--data", required=True, help="Testing/Data")
    p.add_argument("--out", required=True, help="screenshot to write")
    p.add_argument("--baseline", help="baseline PNG (serial)")
    p.add_argument("--parallel", action="store_true")
    p.add_argument("--reference", help="serial screenshot (parallel)")
    return p.parse_args()








def image_difference(test_png, valid_png):
    rt, _ = read_png(test_png)
    rv, _ = read_png(valid_png)
    diff = vtkImageDifference()
    diff.SetInputConnection(rt.GetOutputPort())
    diff.SetImageConnection(rv.GetOutputPort())
    diff.Update()
    return diff.GetThresholdedError()


def make_view():
    view = CreateRenderView()
    view.ViewSize = SIZE
    view.OrientationAxesVisibility = 0
    view.UseColorPaletteForBackground = 0
    view.Background = [0.0, 0.0, 0.0]
    return view


def set_camera(view):
    view.CameraFocalPoint = [0.0, 0.0, 0.0]
    view.CameraPosition = [-1.0, 0.55, 0.75]
    view.CameraViewUp = [0.0, 1.0, 0.0]
    view.CameraViewAngle = 30.0
    view.CameraParallelProjection = 0
    ResetCamera(view)


def bluntfin(data):
    d = os.path.join(data, "bluntfin")
    reader = PLOT3DReader(FileName=os.path.join(d, "bluntfinxyz.bin"),
                          QFileName=[os.path.join(d, "bluntfinq.bin")])
    return MergeBlocks(Input=Tetrahedralize(Input=reader))


def edit_colour_map(unit_distance):
    """The edit a user makes in the colour map editor: colours, and an opacity spike."""
    lut = GetColorTransferFunction("Density")
    lut.RGBPoints = [0.19, 0.05, 0.1, 0.6, 1.0, 0.1, 0.7, 0.9, 2.2, 1.0, 0.9, 0.2,
                     2.6, 0.9, 0.3, 0.1, 4.98, 1.0, 1.0, 1.0]
    pwf = GetOpacityTransferFunction("Density")
    pwf.Points = [0.19, 0.0, 0.5, 0.0, 0.9, 0.02, 0.5, 0.0, 2.0, 0.05, 0.5, 0.0,
                  2.2, 0.8, 0.5, 0.0, 2.4, 0.05, 0.5, 0.0, 4.98, 0.3, 0.5, 0.0]
    return lut, pwf


def show_tetra(source, view, unit_distance):
    rep = Show(source, view)
    types = rep.GetProperty("Representation").Available
    check("Tetra Volume" in types, "'Tetra Volume' offered for unstructured grids: %s" % types)
    rep.Representation = "Tetra Volume"
    ColorBy(rep, ("POINTS", "Density"))
    rep.ScalarOpacityUnitDistance = unit_distance
    return rep


def vtk_representation(rep):
    """The vtkTetraVolumeRepresentation behind the proxy (this process's)."""
    return rep.GetClientSideObject().GetActiveRepresentation()


def screenshot(view, path, warm=False):
    """Render (SaveScreenshot renders) and read the image back. warm: render once before,
    as the frame before the screenshot was (VTK's projected-tetra mapper can differ by
    2/255 between the first frame after a representation switch and the next)."""
    if warm:
        Render(view)
    SaveScreenshot(path, view, ImageResolution=SIZE, TransparentBackground=0)
    return read_png(path)[1]


def show_bluntfin(args):
    """Blunt Fin as 'Tetra Volume' in a new view with the test's camera, drawn by cell
    projection with partial pre-integration: its psi table does not depend on the TF, so a
    colour-map edit costs no table rebuild (the (s_f, s_b, l) table of "Pre-Integrated" would).
    Returns the view, the source and the representation."""
    view = make_view()
    data = bluntfin(args.data)
    rep = show_tetra(data, view, 0.5)
    set_camera(view)
    rep.Method = "Cell Projection"
    rep.Integration = "Partial Pre-Integrated"
    return view, data, rep


def serial(args):
    # Method / Integration: the proxy's enumerations and the VTK object's state.
    view, data, rep = show_bluntfin(args)
    check(rep.Method == "Cell Projection" and rep.Integration == "Partial Pre-Integrated",
          "Method / Integration set on the proxy")
    for prop, bad in (("Method", "Bogus"), ("Integration", "Quadratic")):
        try:
            setattr(rep, prop, bad)
            refused = False
        except ValueError:
            refused = True
        check(refused, "%s refuses %r" % (prop, bad))
    before = screenshot(view, args.out + ".before.png")
    obj = vtk_representation(rep)
    text = str(obj)
    check(obj.GetClassName() == "vtkTetraVolumeRepresentation",
          "the view renders a vtkTetraVolumeRepresentation")
    check("Method: 2" in text and "IntegrationMode: 3" in text,
          "the representation holds Method=2 (Cell Projection), IntegrationMode=3")
    mapper = obj.GetActiveVolumeMapper().GetClassName()
    check(mapper == "vtkTetraVolumeMapper", "the active volume mapper is %s" % mapper)

    edit_colour_map(0.5)
    after = screenshot(view, args.out)
    change = abs(after - before).mean()
    check(change > 2.0 / 255.0, "the colour-map edit changes the image (mean %.4f)" % change)
    lit = (after.max(axis=2) > 4.0 / 255.0).mean()
    check(lit > 0.15, "the volume covers %.3f of the image" % lit)

    if args.baseline:
        root, ext = os.path.splitext(args.baseline)
        baseline = "%s_%s%s" % (root, mapper, ext)
        check(os.path.exists(baseline),
              "baseline %s exists (review %s and copy it there)" % (baseline, args.out))
        err = image_difference(args.out, baseline)
        check(err <= BASELINE_THRESHOLD, "matches the baseline (error %.4f <= %.2f)"
              % (err, BASELINE_THRESHOLD))

    cpu_and_auto(view, rep, obj, args, after)
    blend_modes(view, rep, obj, args, after)
    shading(view, rep, obj, args)

    # Voxels (a wavelet merged into an unstructured grid, not tetrahedralized): the
    # representation's preprocessor splits them into tets, as for ParaView's 'Volume'.
    Hide(data, view)
    voxels = MergeBlocks(Input=Wavelet(WholeExtent=[-6, 6, -6, 6, -6, 6]))
    vrep = Show(voxels, view)
    vrep.Representation = "Tetra Volume"
    ColorBy(vrep, ("POINTS", "RTData"))
    GetOpacityTransferFunction("RTData").Points = [37.0, 0.0, 0.5, 0.0, 280.0, 0.6, 0.5, 0.0]
    vrep.ScalarOpacityUnitDistance = 2.0
    ResetCamera(view)
    vox_img = screenshot(view, args.out + ".voxels.png")
    lit = (vox_img.max(axis=2) > 4.0 / 255.0).mean()
    check(lit > 0.15, "a grid of voxels renders (%.3f of the image)" % lit)


def shading(view, rep, obj, args):
    """Shade through the representation: the volume's property is lit, every method draws it
    alike, and the lighting coefficients (shared with the surface's) change it."""
    rep.Method = "Auto"
    plain = screenshot(view, args.out + ".unshaded.png")
    rep.Shade = 1
    rep.Ambient, rep.Diffuse, rep.Specular = 0.2, 0.8, 0.0
    lit = screenshot(view, args.out + ".shaded.png")
    text = str(obj)
    if view_software_gl(view):
        check("LastMethod: 3" in text,
              "Shade: Auto on a software GL draws the shaded volume with the CPU ray caster")
    change = abs(lit - plain).mean()
    check(change > 2.0 / 255.0, "Shade changes the image (mean %.4f)" % change)
    rep.Method = "CPU Ray Cast"
    cpu = screenshot(view, args.out + ".shaded-cpu.png")
    for method, code in (("Ray Cast", 1), ("Cell Projection", 2)):
        rep.Method = method
        img = screenshot(view, args.out + ".shaded-" + method.replace(" ", "-") + ".png")
        check("LastMethod: %d" % code in str(obj), "Shade: %s drew" % method)
        d = abs(img - cpu)
        bad = (d.max(axis=2) > 2.0 / 255.0).mean()
        print("Shade: %s vs CPU Ray Cast max %d/255, %.4f of pixels off by > 2/255"
              % (method, round(d.max() * 255), bad))
        check(d.max() <= AGREE_MAX and bad <= AGREE_BAD,
              "Shade: %s and CPU Ray Cast agree (max <= %d/255, <= %.1f%% off by > 2/255)"
              % (method, round(AGREE_MAX * 255), AGREE_BAD * 100))
    rep.Method = "Auto"
    rep.Specular, rep.SpecularPower = 0.6, 10.0
    spec = screenshot(view, args.out + ".specular.png")
    d = abs(spec - lit)
    check(d.max() > 8.0 / 255.0 and spec.sum() > lit.sum(),
          "Specular brightens the volume (max %d/255, mean %.4f)" % (round(d.max() * 255), d.mean()))
    rep.Specular, rep.SpecularPower = 0.0, 100.0
    rep.Shade = 0
    back = screenshot(view, args.out + ".unshaded-again.png")
    check(abs(back - plain).max() <= 1.0 / 255.0, "Shade off gives the unshaded image back")
    rep.Method = "Cell Projection"


def view_software_gl(view):
    caps = view.GetRenderWindow().ReportCapabilities() or ""
    lines = [l for l in caps.splitlines() if "OpenGL renderer string" in l]
    print(lines[0] if lines else "no OpenGL renderer string")
    return software_gl(caps)


def cpu_and_auto(view, rep, obj, args, projected):
    """Method 'CPU Ray Cast' against the baseline and the Cell Projection screenshot
    (`projected`, the same integration); 'Auto' on a software GL on the CPU."""
    rep.Method = "CPU Ray Cast"
    out = args.out + ".cpu-ray-cast.png"
    cpu = screenshot(view, out)
    text = str(obj)
    check("Method: 3" in text and "LastMethod: 3" in text,
          "Method 'CPU Ray Cast': the representation holds Method=3, the CPU ray caster drew")
    lit = (cpu.max(axis=2) > 4.0 / 255.0).mean()
    check(lit > 0.15, "CPU Ray Cast: the volume covers %.3f of the image" % lit)
    d = abs(cpu - projected)
    bad = (d.max(axis=2) > 2.0 / 255.0).mean()
    print("CPU Ray Cast vs Cell Projection: max %d/255, %.4f of pixels off by > 2/255"
          % (round(d.max() * 255), bad))
    check(d.max() <= AGREE_MAX and bad <= AGREE_BAD,
          "CPU Ray Cast and Cell Projection agree (max <= %d/255, <= %.1f%% off by > 2/255)"
          % (round(AGREE_MAX * 255), AGREE_BAD * 100))
    if args.baseline:
        root, ext = os.path.splitext(args.baseline)
        err = image_difference(out, "%s_vtkTetraVolumeMapper%s" % (root, ext))
        check(err <= BASELINE_THRESHOLD, "CPU Ray Cast matches the baseline (error %.4f <= %.2f)"
              % (err, BASELINE_THRESHOLD))
    rep.Method = "Auto"
    screenshot(view, args.out + ".auto.png")
    text = str(obj)
    reason = [l.strip() for l in text.splitlines() if "LastFallbackReason:" in l]
    print("Auto:", [l.strip() for l in text.splitlines() if "LastMethod:" in l], reason)
    if view_software_gl(view):
        check("LastMethod: 3" in text and "software rasterizer" in text,
              "Auto on a software GL draws with the CPU ray caster (%s)"
              % (reason[0] if reason else "no reason"))
    rep.Method = "Cell Projection"


def blend_modes(view, rep, obj, args, composite):
    """BlendMode through the representation: Ray Cast, Cell Projection and CPU Ray Cast agree
    on each mode, and each mode changes the image (composite: the Cell Projection
    screenshot). All three integrate exactly per segment (Integration 'Exact')."""
    try:
        rep.BlendMode = "Isosurface"
        refused = False
    except ValueError:
        refused = True
    check(refused, "BlendMode refuses 'Isosurface'")
    rep.Integration = "Exact"
    for value, mode in enumerate(BLEND_MODES, start=1):
        rep.BlendMode = mode
        images = {}
        for method, code in (("Ray Cast", 1), ("CPU Ray Cast", 3), ("Cell Projection", 2)):
            rep.Method = method
            tag = "%s.%s" % (mode, method)
            images[method] = screenshot(view, args.out + "." + tag.replace(" ", "-") + ".png")
            text = str(obj)
            check("BlendMode: %d" % value in text and "LastMethod: %d" % code in text,
                  "%s: the representation holds BlendMode=%d and %s drew" % (tag, value, method))
        d = abs(images["Ray Cast"] - images["CPU Ray Cast"])
        bad = (d.max(axis=2) > 2.0 / 255.0).mean()
        change = abs(images["CPU Ray Cast"] - composite).mean()
        print("%s: GPU vs CPU ray casting max %d/255, %.4f of pixels off by > 2/255; "
              "mean change from composite %.4f" % (mode, round(d.max() * 255), bad, change))
        check(d.max() <= AGREE_MAX and bad <= AGREE_BAD,
              "%s: Ray Cast and CPU Ray Cast agree (max <= %d/255, <= %.1f%% off by > 2/255)"
              % (mode, round(AGREE_MAX * 255), AGREE_BAD * 100))
        dp = abs(images["Cell Projection"] - images["CPU Ray Cast"])
        bad_cp = (dp.max(axis=2) > 2.0 / 255.0).mean()
        print("%s: cell projection vs CPU ray casting max %d/255, %.4f of pixels off by > 2/255"
              % (mode, round(dp.max() * 255), bad_cp))
        check(dp.max() <= AGREE_MAX and bad_cp <= AGREE_BAD,
              "%s: Cell Projection and CPU Ray Cast agree (max <= %d/255, <= %.1f%% off by > "
              "2/255)" % (mode, round(AGREE_MAX * 255), AGREE_BAD * 100))
        check(change > 2.0 / 255.0, "%s changes the image (mean %.4f)" % (mode, change))
    rep.BlendMode = "Composite"
    rep.Method = "Cell Projection"
    rep.Integration = "Partial Pre-Integrated"


def parallel(args):
    ranks = vtkMultiProcessController.GetGlobalController().GetNumberOfProcesses()
    check(ranks >= 2, "running on %d ranks" % ranks)
    view, _, rep = show_bluntfin(args)
    edit_colour_map(0.5)
    img = screenshot(view, args.out)
    _, ref = read_png(args.reference)
    d = abs(img - ref)
    print("parallel vs serial: max %.4f (%d/255) mean %.5f, pixels off by > 2/255: %.4f"
          % (d.max(), round(d.max() * 255), d.mean(), (d.max(axis=2) > 2.0 / 255.0).mean()))
    obj = vtk_representation(rep)
    check(obj.GetClassName() == "vtkTetraVolumeRepresentation" and "Method: 2" in str(obj),
          "rank 0 renders a vtkTetraVolumeRepresentation with Method=2")
    bad = (d.max(axis=2) > 2.0 / 255.0).mean()
    check(d.max() <= SERIAL_TO_PARALLEL_MAX and d.mean() <= SERIAL_TO_PARALLEL_MEAN
          and bad <= SERIAL_TO_PARALLEL_BAD,
          "%d-rank image matches the serial one (max <= %d/255, mean <= %.1f/255, "
          "<= %.0f%% of pixels off by > 2/255)"
          % (ranks, round(SERIAL_TO_PARALLEL_MAX * 255), SERIAL_TO_PARALLEL_MEAN * 255,
             SERIAL_TO_PARALLEL_BAD * 100))
    lit = (img.max(axis=2) > 4.0 / 255.0).mean()
    check(lit > 0.15, "the volume covers %.3f of the image" % lit)


def autoload(args):
    check(bool(os.environ.get("PV_PLUGIN_PATH")), "PV_PLUGIN_PATH is set")
    view = make_view()
    mesh = LegacyVTKReader(FileNames=[os.path.join(args.data, "tetraMesh", "tetraMesh.vtk")])
    rep = Show(mesh, view)
    types = rep.GetProperty("Representation").Available
    check("Tetra Volume" in types, "PV_PLUGIN_PATH loaded the plugin: 'Tetra Volume' offered")
    rep.Representation = "Tetra Volume"
    ColorBy(rep, ("POINTS", "scalars"))
    GetOpacityTransferFunction("scalars").Points = [0.0, 0.2, 0.5, 0.0, 4.0, 0.9, 0.5, 0.0]
    rep.ScalarOpacityUnitDistance = 2.0
    ResetCamera(view)
    img = screenshot(view, args.out)
    lit = (img.max(axis=2) > 4.0 / 255.0).mean()
    check(lit > 0.05, "tetraMesh.vtk renders (%.3f of the image)" % lit)


def main():
    args = parse()
    if not args.plugin:
        autoload(args)
        print("PASS")
        return
    run_with_plugin(LoadPlugin, args.plugin, globals(), parallel if args.parallel else serial, args)


if __name__ == "__main__":
    main()
