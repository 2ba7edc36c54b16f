#!/usr/bin/env python3
"""The README's Python example (tetravolume_example.py) runs and draws the mesh."""

import os

import numpy
import tetravolume
import tetravolume_example
from vtkmodules.test import Testing
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkIOImage import vtkPNGReader


class TestExampleScript(Testing.vtkTest):
    def testExample(self):
        out = os.path.join(Testing.VTK_TEMP_DIR, "tetravolume_example.png")
        used = tetravolume_example.render(
            os.path.join(Testing.VTK_DATA_ROOT, "tetraMesh", "tetraMesh.vtk"), out)
        self.assertTrue(used.IsA("vtkTetraVolumeMapper"),
                        "the example rendered with %s, not vtkTetraVolumeMapper" % used.GetClassName())
        r = vtkPNGReader()
        r.SetFileName(out)
        r.Update()
        rgb = vtk_to_numpy(r.GetOutput().GetPointData().GetScalars())[:, :3]
        lit = numpy.mean(rgb.max(axis=1) > 4)
        self.assertGreater(lit, 0.05, "the example drew %.3f of the image" % lit)


if __name__ == "__main__":
    Testing.main([(TestExampleScript, "test")])
