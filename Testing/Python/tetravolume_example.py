#!/usr/bin/env python3
"""Volume-render an unstructured grid from Python with TetraVolume (the README's example).

    eval "$(./run env)"
    /usr/bin/python3 Testing/Python/tetravolume_example.py Testing/Data/tetraMesh/tetraMesh.vtk out.png

Uses tetravolume.vtkTetraVolumeMapper when this build has it, VTK's
vtkProjectedTetrahedraMapper otherwise; prints which.
"""
import sys

import tetravolume  # TetraVolume's classes + VTK's OpenGL rendering modules
from vtkmodules.vtkCommonDataModel import vtkPiecewiseFunction
from vtkmodules.vtkIOImage import vtkPNGWriter
from vtkmodules.vtkIOLegacy import vtkUnstructuredGridReader
from vtkmodules.vtkRenderingCore import (vtkColorTransferFunction, vtkRenderer, vtkRenderWindow,
                                         vtkVolume, vtkWindowToImageFilter)
from vtkmodules.vtkRenderingVolume import vtkProjectedTetrahedraMapper


def render(mesh_file, png_file, size=300):
    reader = vtkUnstructuredGridReader()
    reader.SetFileName(mesh_file)
    reader.Update()
    lo, hi = reader.GetOutput().GetPointData().GetScalars().GetRange()

    mapper = getattr(tetravolume, "vtkTetraVolumeMapper", vtkProjectedTetrahedraMapper)()
    mapper.SetInputConnection(reader.GetOutputPort())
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
    volume.GetProperty().SetScalarOpacityUnitDistance(2.0)

    renderer = vtkRenderer()
    renderer.AddVolume(volume)
    window = vtkRenderWindow()
    window.SetOffScreenRendering(1)
    window.SetSize(size, size)
    window.AddRenderer(renderer)
    renderer.ResetCamera()
    window.Render()

    grab = vtkWindowToImageFilter()
    grab.SetInput(window)
    writer = vtkPNGWriter()
    writer.SetFileName(png_file)
    writer.SetInputConnection(grab.GetOutputPort())
    writer.Write()
    print("rendered %s with %s into %s" % (mesh_file, mapper.GetClassName(), png_file))
    return mapper


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit("usage: tetravolume_example.py MESH.vtk OUT.png")
    render(sys.argv[1], sys.argv[2])
