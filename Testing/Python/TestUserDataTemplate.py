#!/usr/bin/env python3
"""A scripted regression test for your own mesh: copy this file, change MESH (any mesh file
VTK reads: .vtu, .pvtu, .vtk, .vtm, .ex2/.exo, ...), ARRAY (a point or cell array; None: the
first point array, else the first cell array) and the transfer function, generate the baseline once (see README, "Python, ParaView and headless
use"). Run:  python3 TestUserDataTemplate.py -D <data dir> -B <baseline dir> -T <temp dir>"""

import os

import tetravolume
from tetravolume import meshfile
from vtkmodules.test import Testing
from vtkmodules.vtkCommonDataModel import vtkPiecewiseFunction
from vtkmodules.vtkRenderingCore import (vtkColorTransferFunction, vtkRenderer, vtkRenderWindow,
                                         vtkVolume)
from vtkmodules.vtkRenderingVolume import vtkProjectedTetrahedraMapper

MESH = os.path.join("tetraMesh", "tetraMesh.vtk")  # relative to -D
ARRAY = "scalars"
MAPPER = getattr(tetravolume, "vtkTetraVolumeMapper", vtkProjectedTetrahedraMapper)


class TestUserData(Testing.vtkTest):
    def testImage(self):
        path = os.path.join(Testing.VTK_DATA_ROOT, MESH)
        grid = meshfile.read_mesh(path)  # the reader that fits the file
        field = meshfile.pick_array(grid, ARRAY, path)
        mapper = MAPPER()
        mapper.SetInputData(grid)
        meshfile.configure_mapper(mapper, field)  # point or cell field data, by name
        colour = vtkColorTransferFunction()
        colour.AddRGBPoint(0.0, 0.2, 0.3, 1.0)
        colour.AddRGBPoint(2.0, 0.2, 1.0, 0.4)
        colour.AddRGBPoint(4.0, 1.0, 0.3, 0.1)
        opacity = vtkPiecewiseFunction()
        opacity.AddPoint(0.0, 0.02)
        opacity.AddPoint(3.0, 0.3)
        opacity.AddPoint(4.0, 0.9)
        volume = vtkVolume()
        volume.SetMapper(mapper)
        volume.GetProperty().SetColor(colour)
        volume.GetProperty().SetScalarOpacity(opacity)
        volume.GetProperty().SetScalarOpacityUnitDistance(2.0)
        renderer = vtkRenderer()
        renderer.AddVolume(volume)
        window = vtkRenderWindow()
        window.SetSize(200, 200)
        window.AddRenderer(renderer)
        renderer.ResetCamera()
        renderer.GetActiveCamera().Azimuth(40.0)
        window.Render()
        # One baseline per mapper class, so a build with another mapper has its own.
        name = "TestUserData_%s.png" % MAPPER.__name__
        Testing.compareImage(window, Testing.getAbsImagePath(name), threshold=0.05)


if __name__ == "__main__":
    Testing.main([(TestUserData, "test")])
