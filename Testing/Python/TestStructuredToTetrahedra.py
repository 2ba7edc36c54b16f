#!/usr/bin/env python3
"""vtkStructuredToTetrahedra in a vtkmodules pipeline: source -> split -> vtkTetraMesh, with
a change upstream re-executing the split (demand-driven pipeline across the two packages)."""

import tetravolume
from vtkmodules.test import Testing
from vtkmodules.vtkCommonDataModel import VTK_TETRA
from vtkmodules.vtkFiltersVerdict import vtkCellSizeFilter
from vtkmodules.vtkImagingCore import vtkRTAnalyticSource


class TestStructuredToTetrahedra(Testing.vtkTest):
    def setUp(self):
        self.src = vtkRTAnalyticSource()
        self.src.SetWholeExtent(0, 6, 0, 5, 0, 4)  # 6 x 5 x 4 hexes, spacing 1
        self.split = tetravolume.vtkStructuredToTetrahedra()
        self.split.SetInputConnection(self.src.GetOutputPort())
        self.sizes = vtkCellSizeFilter()
        self.sizes.SetInputConnection(self.split.GetOutputPort())
        self.sizes.ComputeVolumeOn()
        self.sizes.ComputeSumOn()

    def testSixTetsPerHexFillingTheBox(self):
        self.sizes.Update()
        out = self.split.GetOutput()
        self.assertEqual(out.GetNumberOfCells(), 6 * 6 * 5 * 4)
        self.assertTrue(all(out.GetCellType(c) == VTK_TETRA for c in range(out.GetNumberOfCells())))
        self.assertEqual(out.GetNumberOfPoints(), 7 * 6 * 5)
        # Point data passed through unchanged.
        a = out.GetPointData().GetArray("RTData")
        b = self.src.GetOutput().GetPointData().GetArray("RTData")
        self.assertIsNotNone(a)
        self.assertEqual(a.GetRange(), b.GetRange())
        # The tets tile the box: their volumes add up to 6 x 5 x 4, each 1/6.
        vols = self.sizes.GetOutput().GetCellData().GetArray("Volume")
        total = sum(vols.GetValue(i) for i in range(vols.GetNumberOfTuples()))
        self.assertAlmostEqual(total, 120.0, places=9)
        for i in range(vols.GetNumberOfTuples()):
            self.assertAlmostEqual(vols.GetValue(i), 1.0 / 6.0, places=12)

    def testMeshOfPipelineOutput(self):
        self.split.Update()
        mesh = tetravolume.vtkTetraMesh()
        self.assertTrue(mesh.Build(self.split.GetOutput()))
        self.assertEqual(mesh.GetNumberOfTets(), 720)
        for t in range(mesh.GetNumberOfTets()):
            self.assertGreater(mesh.GetTetSignedVolume(t), 0.0)
        # The model is cached against the input: an unchanged input needs no rebuild.
        self.assertFalse(mesh.NeedsRebuild(self.split.GetOutput()))

    def testUpstreamChangeReexecutes(self):
        self.split.Update()
        t0 = self.split.GetOutput().GetMTime()
        self.src.SetWholeExtent(0, 2, 0, 2, 0, 2)
        self.split.Update()
        self.assertGreater(self.split.GetOutput().GetMTime(), t0)
        self.assertEqual(self.split.GetOutput().GetNumberOfCells(), 48)


if __name__ == "__main__":
    Testing.main([(TestStructuredToTetrahedra, "test")])
