#!/usr/bin/env pvbatch
"""'Tetra Volume' on data distributed before the view sees it (pvbatch, serial or MPI).

--write DIR (serial): write the torus shell of tvinterleaved (13440 tets) as DIR/torus.vtu
    and as DIR/torus.pvtu, 3 pieces whose cells are dealt out in runs of 7 (each piece spread
    over the whole solid), then render the whole mesh with each Method into
    DIR/serial_<method>.png: the references. The CPU Ray Cast window must match the exact
    reference (vtkTetraReferenceRenderer of the view's camera and volume property; the
    tetravolume package on PYTHONPATH): RMSE <= 1/255, at most 0.5% of the pixels off by
    more than 2/255; and Auto, on a software GL (GL_RENDERER llvmpipe, softpipe, SWR,
    OSMesa), must render with the CPU ray caster.
--parallel DIR --source pvtu|dealt (mpirun -np N pvbatch): the same scene with the data
    distributed before the view redistributes it:
      pvtu:  XMLPartitionedUnstructuredGridReader on torus.pvtu (the reader hands the pieces
             out over the ranks: at np 2, pieces {0,1} and {2}; at np 3, one each);
      dealt: a Programmable Source that, on every rank, deals the cells of torus.vtu out in
             runs of 7 over the ranks itself (no reader's piece logic involved).
    Each Method (--method, repeatable; default Ray Cast and Cell Projection) is rendered and
    compared with its serial reference (FXAA off in both: see render()): RMSE <= 0.005 and
    at most 0.5% of the pixels off by more than 2/255 (any channel). Auto on a software GL:
    rank 0 drew with the CPU caster.
--repeat K: render K times, each time with a fresh view and representation, so the
    representation's redistribution runs K times in one mpirun (parallel only).
Exit status 0 pass, 1 fail (the script raises).
"""

import argparse
import os
import sys

from paraview.simple import (ColorBy, CreateRenderView, Delete, GetOpacityTransferFunction,
                             GetColorTransferFunction, LoadPlugin, ProgrammableSource,
                             ResetCamera, SaveScreenshot, Show,
                             XMLPartitionedUnstructuredGridReader, XMLUnstructuredGridReader)
from vtkmodules.vtkIOXML import vtkXMLUnstructuredGridReader as vtkXMLUnstructuredGridReaderVTK
from vtkmodules.vtkParallelCore import vtkMultiProcessController
from vtkmodules.util.numpy_support import vtk_to_numpy

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import tvinterleaved  # noqa: E402
from tvplugintest import check, read_png, run_with_plugin, software_gl  # noqa: E402

SIZE = [200, 200]
METHODS = ("Ray Cast", "Cell Projection", "CPU Ray Cast", "Auto")
PARALLEL_METHODS = ("Ray Cast", "Cell Projection")   # without --method
CPU_RAY_CAST = 3                                      # vtkTetraVolumeMapper::CPURayCast
RMSE_MAX = 0.005
BAD_MAX = 0.005          # fraction of pixels off by > 2/255
CPU_RMSE_MAX = 1.0 / 255.0   # the CPU ray caster's window against the exact reference






def png_name(method):
    return method.lower().replace(" ", "_")


def reference_image(view, rep):
    """The exact reference of the view's camera and volume property (RGB over black, rows
    from the bottom as in the PNG reader's image)."""
    import tetravolume
    ren = view.GetRenderer()
    vols = ren.GetVolumes()
    vols.InitTraversal()
    prop = vols.GetNextVolume().GetProperty()
    grid = rep.GetClientSideObject().GetActiveRepresentation().GetActiveVolumeMapper() \
        .GetRenderedGrid()
    mesh = tetravolume.vtkTetraMesh()
    mesh.SetScalarMode(3)  # VTK_SCALAR_MODE_USE_POINT_FIELD_DATA
    mesh.SetArrayAccessMode(1)  # by name
    mesh.SetArrayName("field")
    check(mesh.Build(grid), "the reference's mesh of the rendered grid (%d tets)"
          % grid.GetNumberOfCells())
    ref = tetravolume.vtkTetraReferenceRenderer()
    ref.SetMesh(mesh)
    ref.SetProperty(prop)
    ref.SetCamera(ren.GetActiveCamera())
    ref.SetSize(SIZE[0], SIZE[1])
    check(ref.Render(), "the reference renders")
    a = vtk_to_numpy(ref.GetOutput().GetPointData().GetScalars())
    return a.reshape(SIZE[1], SIZE[0], 4)[:, :, :3].astype("float64")


def render(source, method, path, reference=False):
    view = CreateRenderView()
    view.ViewSize = SIZE
    view.OrientationAxesVisibility = 0
    # FXAA off. The view's UseFXAA (on by default) acts on a parallel render only: there
    # vtkSynchronizedRenderers runs FXAA over the composited image on rank 0 (a soft
    # one-pixel edge along every silhouette: 1.4% of the pixels off by > 2/255 at np 2),
    # while a serial pvbatch's renderer gets no FXAA pass (vtkPVSynchronizedRenderer's pass
    # chain: its serial image is the same bit for bit with UseFXAA on or off).
    view.UseFXAA = 0
    view.UseColorPaletteForBackground = 0
    view.Background = [0.0, 0.0, 0.0]
    rep = Show(source, view)
    rep.Representation = "Tetra Volume"
    ColorBy(rep, ("POINTS", "field"))
    lut = GetColorTransferFunction("field")
    lut.RGBPoints = [-0.3, 0.1, 0.2, 0.9, 0.4, 0.2, 0.8, 0.6, 0.9, 1.0, 0.8, 0.2,
                     1.3, 1.0, 0.2, 0.1]
    GetOpacityTransferFunction("field").Points = [-0.3, 0.0, 0.5, 0.0, 0.3, 0.15, 0.5, 0.0,
                                                  0.8, 0.5, 0.5, 0.0, 1.3, 0.9, 0.5, 0.0]
    rep.ScalarOpacityUnitDistance = 0.15
    rep.Method = method
    rep.Integration = "Partial Pre-Integrated"
    view.CameraFocalPoint = [0.0, 0.0, 0.0]
    view.CameraPosition = [0.8, 2.2, 2.6]
    view.CameraViewUp = [0.0, 1.0, 0.0]
    view.CameraViewAngle = 30.0
    ResetCamera(view)
    SaveScreenshot(path, view, ImageResolution=SIZE, TransparentBackground=0)
    obj = rep.GetClientSideObject().GetActiveRepresentation()
    text = str(obj)
    caps = view.GetRenderWindow().ReportCapabilities() or ""
    ref = reference_image(view, rep) if reference else None
    Delete(view)
    del view
    if reference:
        return read_png(path)[1], text + "\nGL: " + caps, ref
    return read_png(path)[1], text + "\nGL: " + caps


def last_method(text):
    for l in text.splitlines():
        if l.strip().startswith("LastMethod:"):
            return int(l.split(":")[1])
    return None


def check_method(method, text, where):
    """The mapper drew with the Method asked for; Auto on a software GL with the CPU caster."""
    drew = last_method(text)
    if method == "CPU Ray Cast":
        check(drew == CPU_RAY_CAST, "%s CPU Ray Cast: the CPU ray caster drew (LastMethod %s)"
              % (where, drew))
    elif method == "Auto" and software_gl(text):
        reason = [l.strip() for l in text.splitlines() if "LastFallbackReason" in l]
        check(drew == CPU_RAY_CAST and "software rasterizer" in text,
              "%s Auto on a software GL: the CPU ray caster drew (LastMethod %s, %s)"
              % (where, drew, reason[0] if reason else "no reason"))


def compare(img, ref):
    """RMSE, the fraction of pixels off by more than 2/255 in any channel, the difference.
    A PNG against a PNG differs by whole 1/255 steps, and a difference of exactly two steps,
    computed in floating point, can come out a hair above 2/255: the bound has a margin of
    1e-6/255 so that such a pixel does not count as off."""
    diff = abs(img - ref)
    bad = diff.max(axis=2) > (2.0 + 1e-6) / 255.0
    return float((diff ** 2).mean() ** 0.5), float(bad.mean()), diff


def write(args):
    d = args.write
    os.makedirs(d, exist_ok=True)
    grid = tvinterleaved.torus()
    tvinterleaved.write_vtu(grid, os.path.join(d, "torus.vtu"))
    parts = tvinterleaved.write_pvtu(grid, os.path.join(d, "torus.pvtu"), 3)
    check(sum(p.GetNumberOfCells() for p in parts) == grid.GetNumberOfCells(),
          "%d tets dealt out in runs of %d into pieces of %s cells"
          % (grid.GetNumberOfCells(), tvinterleaved.RUN, [p.GetNumberOfCells() for p in parts]))
    src = XMLUnstructuredGridReader(FileName=[os.path.join(d, "torus.vtu")])
    images = {}
    for method in METHODS:
        out = os.path.join(d, "serial_%s.png" % png_name(method))
        if method == "CPU Ray Cast":
            img, text, images["reference"] = render(src, method, out, reference=True)
        else:
            img, text = render(src, method, out)
        images[method] = img
        lit = (img.max(axis=2) > 4.0 / 255.0).mean()
        check(lit > 0.1, "serial %s: the torus covers %.3f of the image" % (method, lit))
        check_method(method, text, "serial")
    for method in ("Ray Cast", "Cell Projection"):
        rmse, bad, diff = compare(images[method], images["reference"])
        print("serial %s vs the reference: rmse %.5f, max %.4f, pixels off by > 2/255: %.3f%%"
              % (method, rmse, diff.max(), 100 * bad), flush=True)
    rmse, bad, diff = compare(images["CPU Ray Cast"], images["reference"])
    check(rmse <= CPU_RMSE_MAX and bad <= BAD_MAX,
          "serial CPU Ray Cast matches the exact reference (rmse %.5f <= %.4f, max %.4f, %.3f%% "
          "<= %.1f%% of the pixels off by > 2/255)"
          % (rmse, CPU_RMSE_MAX, diff.max(), 100 * bad, 100 * BAD_MAX))


DEALT = """
import vtk
from vtkmodules.vtkIOXML import vtkXMLUnstructuredGridReader
from vtkmodules.vtkFiltersCore import vtkExtractCells
info = self.GetOutputInformation(0)
piece = info.Get(vtk.vtkStreamingDemandDrivenPipeline.UPDATE_PIECE_NUMBER())
pieces = info.Get(vtk.vtkStreamingDemandDrivenPipeline.UPDATE_NUMBER_OF_PIECES())
r = vtkXMLUnstructuredGridReader()
r.SetFileName(%r)
r.Update()
g = r.GetOutput()
ids = vtk.vtkIdList()
for c in range(g.GetNumberOfCells()):
    if (c // %d) %% pieces == piece:
        ids.InsertNextId(c)
ex = vtkExtractCells()
ex.SetInputData(g)
ex.SetCellList(ids)
ex.Update()
out = self.GetOutput()
out.ShallowCopy(ex.GetOutput())
out.GetCellData().RemoveArray("vtkOriginalCellIds")
"""


def parallel(args):
    ranks = vtkMultiProcessController.GetGlobalController().GetNumberOfProcesses()
    check(ranks >= 2, "running on %d ranks" % ranks)
    d = args.parallel
    if args.source == "pvtu":
        src = XMLPartitionedUnstructuredGridReader(FileName=[os.path.join(d, "torus.pvtu")])
    else:
        src = ProgrammableSource(OutputDataSetType="vtkUnstructuredGrid")
        src.Script = DEALT % (os.path.join(d, "torus.vtu"), tvinterleaved.RUN)
    methods = [m for m in METHODS if png_name(m) in args.method] if args.method \
        else list(PARALLEL_METHODS)
    whole = vtkXMLUnstructuredGridReaderVTK()
    whole.SetFileName(os.path.join(d, "torus.vtu"))
    whole.Update()
    lo, hi = whole.GetOutput().GetPointData().GetArray("field").GetRange()
    want = "GlobalScalarRange: %g %g ('field')" % (lo, hi)
    for it in range(args.repeat):
        for method in methods:
            out = os.path.join(args.out, "np%d_%s_%s.png" % (ranks, args.source, png_name(method)))
            img, text = render(src, method, out)
            ref = read_png(os.path.join(d, "serial_%s.png" % png_name(method)))[1]
            rmse, bad, diff = compare(img, ref)
            cells = [l.strip() for l in text.splitlines() if "Redistribution" in l or "AfterSplit" in l or "GlobalScalarRange" in l]
            print("np %d %s %s run %d: rmse %.5f, max %.4f, pixels off by > 2/255: %.4f%% (%s)"
                  % (ranks, args.source, method, it + 1, rmse, diff.max(), 100 * bad,
                     ", ".join(cells)), flush=True)
            check(want in text, "rank 0's transfer function spans the whole data's range (%s)"
                  % want)
            check("CellsBeforeRedistribution: 0" not in text,
                  "rank 0 held a piece before the view saw the data")
            check_method(method, text, "np %d rank 0" % ranks)
            check(rmse <= args.rmse_max and bad <= args.bad_max,
                  "np %d %s %s matches the serial image (rmse %.5f <= %.3f, %.3f%% <= %.1f%% "
                  "of the pixels off by > 2/255)" % (ranks, args.source, method, rmse, args.rmse_max,
                                                     100 * bad, 100 * args.bad_max))


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--plugin", required=True)
    p.add_argument("--write", help="serial: write the data and the references here")
    p.add_argument("--parallel", help="parallel: the folder --write filled")
    p.add_argument("--source", choices=("pvtu", "dealt"), default="pvtu")
    p.add_argument("--method", action="append", choices=[png_name(m) for m in METHODS])
    p.add_argument("--repeat", type=int, default=1)
    p.add_argument("--out", default=".")
    p.add_argument("--rmse-max", type=float, default=RMSE_MAX)
    p.add_argument("--bad-max", type=float, default=BAD_MAX)
    args = p.parse_args()
    run_with_plugin(LoadPlugin, args.plugin, globals(), write if args.write else parallel, args)


if __name__ == "__main__":
    main()
