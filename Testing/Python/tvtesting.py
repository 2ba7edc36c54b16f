"""Shared pieces of TetraVolume's scripted tests (Testing/Python/Test*.py).

The tests are written in VTK's style (vtkmodules.test.Testing: a vtkTest subclass, run by
Testing.main, images compared with Testing.compareImage against Testing/Baseline). What is
added here:

* mapper parametrisation: a test script takes ``--mapper NAME``; NAME is one of MAPPERS.
  A mapper that this build does not have (tetravolume.NAME missing) makes the script exit
  with SKIP_RETURN_CODE (125, as Testing.skip() does), which ctest reports as "Not Run",
  never as a pass;
* the small test scene: VTK's wavelet on a 16^3 grid split into 24,576 tets by
  tetravolume.vtkStructuredToTetrahedra, a transfer function with several nodes and a narrow
  opacity spike, a fixed camera;
* image helpers (float RGB arrays read back from the window).
"""

import sys

import tetravolume
from vtkmodules.test import Testing
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkCommonDataModel import vtkPiecewiseFunction
from vtkmodules.vtkImagingCore import vtkRTAnalyticSource
from vtkmodules.vtkRenderingCore import (vtkColorTransferFunction, vtkRenderer,
                                         vtkRenderWindow, vtkVolume, vtkVolumeProperty,
                                         vtkWindowToImageFilter)
from vtkmodules import vtkRenderingVolume

SKIP_RETURN_CODE = 125

# name -> where the class lives. VTK's own unstructured-grid mappers are always there; the
# TetraVolume mappers are there once they are built into the module.
VTK_MAPPERS = ("vtkProjectedTetrahedraMapper", "vtkUnstructuredGridVolumeRayCastMapper",
               "vtkUnstructuredGridVolumeZSweepMapper")
TETRAVOLUME_MAPPERS = tetravolume.MAPPER_CLASS_NAMES
MAPPERS = VTK_MAPPERS + TETRAVOLUME_MAPPERS


def mapper_class(name):
    """The class called `name`, or None when this build does not have it."""
    if name in VTK_MAPPERS:
        return getattr(vtkRenderingVolume, name)
    if name in TETRAVOLUME_MAPPERS:
        return getattr(tetravolume, name, None)
    raise ValueError("unknown mapper %r (known: %s)" % (name, ", ".join(MAPPERS)))


def take_mapper_argument(default="vtkProjectedTetrahedraMapper"):
    """Remove ``--mapper NAME`` from sys.argv (Testing.main parses the rest) and return the
    class; exit with SKIP_RETURN_CODE when the mapper is not built."""
    name = default
    argv = sys.argv
    if "--mapper" in argv:
        i = argv.index("--mapper")
        name = argv[i + 1]
        del argv[i:i + 2]
    cls = mapper_class(name)
    if cls is None:
        print("SKIP: %s is not built: tetravolume has no %s in this build "
              "(available: %s)" % (name, name, ", ".join(tetravolume.available_mappers())
                                   or "none"))
        sys.stdout.flush()
        sys.exit(SKIP_RETURN_CODE)
    return name, cls


# The scene ---------------------------------------------------------------------------------

WAVELET_RANGE = (37.35, 278.94)  # RTData over extent [-8, 8]^3


def wavelet_source(half=8):
    """vtkRTAnalyticSource on [-half, half]^3 points: (2 half)^3 cubes."""
    src = vtkRTAnalyticSource()
    src.SetWholeExtent(-half, half, -half, half, -half, half)
    return src


def tetrahedralize(source):
    """source -> vtkStructuredToTetrahedra (the caller keeps `source` referenced through the
    returned filter's pipeline)."""
    tets = tetravolume.vtkStructuredToTetrahedra()
    tets.SetInputConnection(source.GetOutputPort())
    return tets


def make_property(spike=175.0, hot=(1.0, 0.9, 0.2)):
    """Several colour nodes and a narrow opacity spike at `spike` (the TF edit moves it)."""
    ctf = vtkColorTransferFunction()
    for x, r, g, b in ((40, 0.1, 0.2, 0.9), (120, 0.1, 0.8, 0.6), (spike, ) + tuple(hot),
                       (230, 0.9, 0.2, 0.1), (280, 1.0, 1.0, 1.0)):
        ctf.AddRGBPoint(x, r, g, b)
    otf = vtkPiecewiseFunction()
    for x, a in ((40, 0.0), (120, 0.08), (spike - 6, 0.12), (spike, 0.9), (spike + 6, 0.12),
                 (280, 0.5)):
        otf.AddPoint(x, a)
    prop = vtkVolumeProperty()
    prop.SetColor(ctf)
    prop.SetScalarOpacity(otf)
    prop.SetScalarOpacityUnitDistance(6.0)
    prop.SetInterpolationTypeToLinear()
    return prop


def edit_property(prop, spike=215.0, hot=(0.2, 1.0, 0.3)):
    """The TF edit between two renders: move the spike and recolour it, in place (the same
    vtkColorTransferFunction and vtkPiecewiseFunction objects, as ParaView's editor does)."""
    fresh = make_property(spike, hot)
    prop.GetRGBTransferFunction().DeepCopy(fresh.GetRGBTransferFunction())
    prop.GetScalarOpacity().DeepCopy(fresh.GetScalarOpacity())


def make_view(volume, size=(200, 200)):
    ren = vtkRenderer()
    ren.SetBackground(0.0, 0.0, 0.0)
    ren.AddVolume(volume)
    win = vtkRenderWindow()
    win.SetSize(*size)
    win.SetMultiSamples(0)
    win.AddRenderer(ren)
    ren.ResetCamera()
    cam = ren.GetActiveCamera()
    cam.Azimuth(30.0)
    cam.Elevation(20.0)
    cam.OrthogonalizeViewUp()
    cam.Zoom(1.25)
    ren.ResetCameraClippingRange()
    return ren, win


def make_volume(mapper, prop):
    vol = vtkVolume()
    vol.SetMapper(mapper)
    vol.SetProperty(prop)
    return vol


def window_rgb(win):
    """The window's RGB as a float array (h, w, 3) in [0, 1], row 0 at the bottom."""
    w2i = vtkWindowToImageFilter()
    w2i.SetInput(win)
    w2i.SetInputBufferTypeToRGB()
    w2i.ReadFrontBufferOff()
    w2i.Update()
    img = w2i.GetOutput()
    dims = img.GetDimensions()
    arr = vtk_to_numpy(img.GetPointData().GetScalars()).astype("float64") / 255.0
    return arr.reshape(dims[1], dims[0], -1)[:, :, :3]


def baseline(name):
    """Path of baseline `name` under the baseline root (-B)."""
    return Testing.getAbsImagePath(name)
