"""What the plugin's two test scripts (TestPluginTetraVolume.py, TestPluginParallel.py) share:
the checked steps with their times, a PNG screenshot as RGB floats, the software-GL test on a
window's capabilities, and the run of the chosen step with the plugin loaded.
"""

import time

from vtkmodules.vtkIOImage import vtkPNGReader
from vtkmodules.util.numpy_support import vtk_to_numpy

SOFTWARE_GL = ("llvmpipe", "softpipe", "swr", "osmesa")
T0 = time.time()


def check(cond, msg):
    """Raise AssertionError(msg) unless cond; else print msg with the seconds since the start."""
    if not cond:
        raise AssertionError(msg)
    print("ok [%5.1f s]: %s" % (time.time() - T0, msg), flush=True)


def read_png(path):
    """The PNG's reader and its RGB channels as floats in [0, 1], row 0 at the bottom."""
    r = vtkPNGReader()
    r.SetFileName(path)
    r.Update()
    img = r.GetOutput()
    d = img.GetDimensions()
    a = vtk_to_numpy(img.GetPointData().GetScalars()).reshape(d[1], d[0], -1)
    return r, a[:, :, :3].astype("float64") / 255.0


def software_gl(capabilities):
    """Whether the window's OpenGL renderer string (in ReportCapabilities' text) names a
    software rasterizer."""
    lines = [l for l in capabilities.splitlines() if "OpenGL renderer string" in l]
    return bool(lines) and any(n in lines[0].lower() for n in SOFTWARE_GL)


def run_with_plugin(load_plugin, plugin, ns, step, args):
    """LoadPlugin(plugin) into the script's namespace ns, step(args), then PASS."""
    load_plugin(plugin, remote=False, ns=ns)
    step(args)
    print("PASS")
