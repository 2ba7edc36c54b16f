#!/usr/bin/env python3
"""Volume-render a mesh file from Python with TetraVolume (the README's example).

    eval "$(./run env)"
    /usr/bin/python3 Testing/Python/tetravolume_example.py MESH OUT.png [ARRAY]
    /usr/bin/python3 Testing/Python/tetravolume_example.py MESH OUT.png --array NAME

MESH is any mesh file VTK reads (.vtu, .pvtu, .vtk, .vtm, .ex2/.exo, ...; see
tetravolume.meshfile). ARRAY is a point or cell array; by default the first point array,
else the first cell array. Uses tetravolume.vtkTetraVolumeMapper when this build has it,
VTK's vtkProjectedTetrahedraMapper otherwise; prints which.
"""
import os
import sys


def _import_failed(what, error):
    sys.exit("tetravolume_example.py: cannot import %s (%s) in the Python at %s (%s).\n"
             "TetraVolume is built against ParaView's VTK, whose vtkmodules only Debian's "
             "/usr/bin/python3 (with the package python3-paraview) can import; a venv or pyenv "
             "Python cannot. Run it as:\n"
             "    eval \"$(./run env)\"   # PYTHONPATH, LD_LIBRARY_PATH of the build\n"
             "    /usr/bin/python3 %s MESH OUT.png [ARRAY]"
             % (what, error, sys.executable, sys.version.split()[0], sys.argv[0]))


try:
    import vtkmodules  # noqa: F401
except ImportError as e:
    _import_failed("vtkmodules", e)
try:
    import tetravolume  # TetraVolume's classes + VTK's OpenGL rendering modules
    from tetravolume import meshfile
except ImportError as e:
    _import_failed("tetravolume", e)

from vtkmodules.vtkCommonDataModel import vtkPiecewiseFunction
from vtkmodules.vtkIOImage import vtkPNGWriter
from vtkmodules.vtkRenderingCore import (vtkColorTransferFunction, vtkRenderer, vtkRenderWindow,
                                         vtkVolume, vtkWindowToImageFilter)
from vtkmodules.vtkRenderingVolume import vtkProjectedTetrahedraMapper


def render(mesh_file, png_file, array=None, size=300):
    """Render `mesh_file`'s `array` (None: the first one) into `png_file`; returns the mapper.
    Raises meshfile.MeshFileError for a file it cannot render."""
    grid = meshfile.read_mesh(mesh_file)
    field = meshfile.pick_array(grid, array, mesh_file)
    lo, hi = field.range

    mapper = getattr(tetravolume, "vtkTetraVolumeMapper", vtkProjectedTetrahedraMapper)()
    mapper.SetInputData(grid)
    meshfile.configure_mapper(mapper, field)
    volume = vtkVolume()
    volume.SetMapper(mapper)

    colour = vtkColorTransferFunction()
    colour.AddRGBPoint(lo, 0.1, 0.2, 0.9)
    colour.AddRGBPoint(hi, 1.0, 0.8, 0.1)
    opacity = vtkPiecewiseFunction()
    opacity.AddPoint(lo, 0.05)
    opacity.AddPoint(hi, 0.8)
    volume.GetProperty().SetColor(colour)
    volume.GetProperty().SetScalarOpacity(opacity)
    # One unit distance per tenth of the mesh's size, so a small mesh is not transparent.
    b = grid.GetBounds()
    diag = ((b[1] - b[0]) ** 2 + (b[3] - b[2]) ** 2 + (b[5] - b[4]) ** 2) ** 0.5
    volume.GetProperty().SetScalarOpacityUnitDistance(max(0.1 * diag, 1e-12))

    renderer = vtkRenderer()
    renderer.AddVolume(volume)
    window = vtkRenderWindow()
    window.SetOffScreenRendering(1)
    window.SetSize(size, size)
    window.AddRenderer(renderer)
    renderer.ResetCamera()
    renderer.GetActiveCamera().Azimuth(30.0)
    renderer.GetActiveCamera().Elevation(20.0)
    renderer.ResetCameraClippingRange()
    window.Render()

    grab = vtkWindowToImageFilter()
    grab.SetInput(window)
    writer = vtkPNGWriter()
    writer.SetFileName(png_file)
    writer.SetInputConnection(grab.GetOutputPort())
    writer.Write()
    print("rendered %s (%s array '%s', range %g to %g) with %s into %s"
          % (mesh_file, field.association, field.name, lo, hi, mapper.GetClassName(), png_file))
    return mapper


def main(argv):
    args = list(argv[1:])
    array = None
    if "--array" in args:
        i = args.index("--array")
        if i + 1 >= len(args):
            sys.exit("tetravolume_example.py: --array needs a NAME")
        array = args[i + 1]
        del args[i:i + 2]
    if len(args) == 3 and array is None:
        array = args.pop()
    if len(args) != 2:
        sys.exit("usage: tetravolume_example.py MESH OUT.png [ARRAY | --array NAME]")
    try:
        render(args[0], args[1], array)
    except meshfile.MeshFileError as e:
        sys.exit("tetravolume_example.py: %s" % e)


if __name__ == "__main__":
    main(sys.argv)
