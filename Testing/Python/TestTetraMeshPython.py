#!/usr/bin/env python3
"""vtkTetraMesh driven from Python on Testing/Data/tetraMesh/tetraMesh.vtk (160 tets, 55
points, integer point scalars), checked against what vtkmodules computes independently."""

import math
import os

import tetravolume
from vtkmodules.test import Testing
from vtkmodules.vtkCommonCore import reference
from vtkmodules.vtkCommonDataModel import VTK_TETRA
from vtkmodules.vtkFiltersVerdict import vtkCellSizeFilter
from vtkmodules.vtkIOLegacy import vtkUnstructuredGridReader


def read_grid():
    r = vtkUnstructuredGridReader()
    r.SetFileName(os.path.join(Testing.VTK_DATA_ROOT, "tetraMesh", "tetraMesh.vtk"))
    r.Update()
    return r.GetOutput()


class TestTetraMeshPython(Testing.vtkTest):
    def setUp(self):
        self.grid = read_grid()
        self.mesh = tetravolume.vtkTetraMesh()
        self.assertTrue(self.mesh.Build(self.grid))

    def testCounts(self):
        g = self.grid
        ntet = sum(1 for c in range(g.GetNumberOfCells()) if g.GetCellType(c) == VTK_TETRA)
        self.assertEqual(ntet, 160)
        self.assertEqual(self.mesh.GetNumberOfTets(), ntet)
        self.assertEqual(self.mesh.GetNumberOfPoints(), g.GetNumberOfPoints())
        self.assertEqual(tuple(self.mesh.GetScalarRange()),
                         g.GetPointData().GetScalars().GetRange())
        self.assertTrue(self.mesh.HasPointScalars())
        self.assertFalse(self.mesh.NeedsRebuild(g))

    def testVolumesAgainstVTK(self):
        # Every tet positively oriented after Build; |volumes| agree with vtkCellSizeFilter.
        sizes = vtkCellSizeFilter()
        sizes.SetInputData(self.grid)
        sizes.ComputeVolumeOn()
        sizes.Update()
        vtk_vol = sizes.GetOutput().GetCellData().GetArray("Volume")
        total_vtk = sum(abs(vtk_vol.GetValue(i)) for i in range(vtk_vol.GetNumberOfTuples()))
        total = 0.0
        for t in range(self.mesh.GetNumberOfTets()):
            v = self.mesh.GetTetSignedVolume(t)
            self.assertGreater(v, 0.0, "tet %d" % t)
            total += v
        self.assertAlmostEqual(total, total_vtk, delta=1e-9 * total_vtk)

    def testFacePlanesOutward(self):
        # Face f's plane n.x = offset has a unit outward normal: vertex f lies behind it.
        n = [0.0, 0.0, 0.0]
        off = reference(0.0)
        p = [0.0, 0.0, 0.0]
        for t in range(self.mesh.GetNumberOfTets()):
            for f in range(4):
                self.mesh.GetFacePlane(t, f, n, off)
                self.assertAlmostEqual(math.sqrt(sum(c * c for c in n)), 1.0, places=12)
                self.mesh.GetTetPoint(t, f, p)
                self.assertLess(sum(n[i] * p[i] for i in range(3)) - off.get(), 0.0)

    def testGradientReproducesVertexScalars(self):
        # s(x) = g.x + g0 must give back the point scalars at the 4 vertices of each tet.
        s = self.grid.GetPointData().GetScalars()
        g = [0.0, 0.0, 0.0]
        g0 = reference(0.0)
        p = [0.0, 0.0, 0.0]
        pts = self.grid.GetPoints()
        for t in range(self.mesh.GetNumberOfTets()):
            self.mesh.GetTetGradient(t, g, g0)
            rng = [0.0, 0.0]
            self.mesh.GetTetScalarRange(t, rng)
            for v in range(4):
                self.mesh.GetTetPoint(t, v, p)
                pid = self.grid.FindPoint(p)
                self.assertEqual(pts.GetPoint(pid), tuple(p))
                value = sum(g[i] * p[i] for i in range(3)) + g0.get()
                self.assertAlmostEqual(value, s.GetValue(pid), delta=1e-6)
                self.assertTrue(rng[0] - 1e-9 <= s.GetValue(pid) <= rng[1] + 1e-9)

    def testBadInputIsRefused(self):
        # An array name that does not exist: Build fails with an error naming it, no crash.
        from vtkmodules.test.ErrorObserver import vtkErrorObserver
        obs = vtkErrorObserver()
        mesh = tetravolume.vtkTetraMesh()
        mesh.AddObserver("ErrorEvent", obs)
        mesh.SetScalarMode(3)  # VTK_SCALAR_MODE_USE_POINT_FIELD_DATA
        mesh.SetArrayAccessMode(1)  # VTK_GET_ARRAY_BY_NAME
        mesh.SetArrayName("no_such_array")
        self.assertFalse(mesh.Build(self.grid))
        obs.check_error("no_such_array")


if __name__ == "__main__":
    Testing.main([(TestTetraMeshPython, "test")])
