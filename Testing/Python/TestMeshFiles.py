#!/usr/bin/env python3
"""The README's example (tetravolume_example.py) and tetra-bench --mesh on the files users
have: a .vtu whose wanted array is not the active one, a legacy .vtk with only a cell array,
a .pvtu of two pieces, an Exodus II file, and a file with no array (a clear message, exit
non-zero, no traceback). The files are written here."""

import json
import os
import subprocess
import sys

import numpy
import tetravolume
from tetravolume import meshfile
from vtkmodules.test import Testing
from vtkmodules.util.numpy_support import numpy_to_vtk, vtk_to_numpy
from vtkmodules.vtkCommonCore import vtkIdList
from vtkmodules.vtkCommonDataModel import vtkUnstructuredGrid
from vtkmodules.vtkFiltersCore import vtkExtractCells
from vtkmodules.vtkIOImage import vtkPNGReader
from vtkmodules.vtkIOLegacy import vtkUnstructuredGridWriter
from vtkmodules.vtkIOXML import vtkXMLUnstructuredGridWriter
from vtkmodules.vtkImagingCore import vtkRTAnalyticSource

HERE = os.path.dirname(os.path.abspath(__file__))
EXAMPLE = os.path.join(HERE, "tetravolume_example.py")
BENCH = None  # --bench PATH: tetra-bench


def wavelet_grid():
    """24,576 tets of VTK's wavelet: point arrays 'decoy' (the active scalars, constant) and
    'wanted' (RTData), a cell array 'material'."""
    src = vtkRTAnalyticSource()
    src.SetWholeExtent(-8, 8, -8, 8, -8, 8)
    tets = tetravolume.vtkStructuredToTetrahedra()
    tets.SetInputConnection(src.GetOutputPort())
    tets.Update()
    g = vtkUnstructuredGrid()
    g.DeepCopy(tets.GetOutput())
    pd = g.GetPointData()
    wanted = numpy_to_vtk(vtk_to_numpy(pd.GetArray("RTData")).astype(numpy.float64), deep=1)
    wanted.SetName("wanted")
    decoy = numpy_to_vtk(numpy.zeros(g.GetNumberOfPoints()), deep=1)
    decoy.SetName("decoy")
    pd.Initialize()
    pd.AddArray(decoy)
    pd.AddArray(wanted)
    pd.SetActiveScalars("decoy")
    material = numpy_to_vtk((numpy.arange(g.GetNumberOfCells()) % 7).astype(numpy.float64), deep=1)
    material.SetName("material")
    g.GetCellData().AddArray(material)
    return g


def write_vtu(grid, path):
    w = vtkXMLUnstructuredGridWriter()
    w.SetFileName(path)
    w.SetInputData(grid)
    assert w.Write() == 1, path


def lit_fraction(png):
    r = vtkPNGReader()
    r.SetFileName(png)
    r.Update()
    rgb = vtk_to_numpy(r.GetOutput().GetPointData().GetScalars())[:, :3]
    return float(numpy.mean(rgb.max(axis=1) > 4))


class TestMeshFiles(Testing.vtkTest):
    @classmethod
    def setUpClass(cls):
        cls.dir = os.path.join(Testing.VTK_TEMP_DIR, "mesh_files")
        os.makedirs(cls.dir, exist_ok=True)
        cls.grid = wavelet_grid()

    def path(self, name):
        return os.path.join(self.dir, name)

    def example(self, *args):
        """Runs the example script in a child Python; returns (rc, stdout, stderr)."""
        p = subprocess.run([sys.executable, EXAMPLE] + list(args), capture_output=True, text=True,
                           timeout=120)
        print("$ tetravolume_example.py %s -> %d\n%s%s" % (" ".join(args), p.returncode, p.stdout,
                                                           p.stderr))
        return p.returncode, p.stdout, p.stderr

    def expect_rendered(self, mesh, array_says, *extra):
        png = self.path(os.path.basename(mesh) + ".png")
        rc, out, err = self.example(mesh, png, *extra)
        self.assertEqual(rc, 0, err)
        self.assertIn(array_says, out)
        lit = lit_fraction(png)
        self.assertGreater(lit, 0.02, "%s: %.3f of the image drawn" % (mesh, lit))

    def testVTUWithANonActiveArray(self):
        f = self.path("two_arrays.vtu")
        write_vtu(self.grid, f)
        self.expect_rendered(f, "point array 'wanted'", "--array", "wanted")
        self.expect_rendered(f, "point array 'wanted'", "wanted")  # as a third argument
        self.expect_rendered(f, "point array 'decoy'")  # the first point array by default
        rc, out, err = self.example(f, self.path("x.png"), "--array", "pressure")
        self.assertNotEqual(rc, 0)
        self.assertIn("has no array named 'pressure' (it has: point:decoy, point:wanted, "
                      "cell:material)", err)
        self.assertNotIn("Traceback", err)

    def testLegacyVTKWithOnlyACellArray(self):
        g = vtkUnstructuredGrid()
        g.DeepCopy(self.grid)
        g.GetPointData().Initialize()
        f = self.path("cells_only.vtk")
        w = vtkUnstructuredGridWriter()
        w.SetFileName(f)
        w.SetInputData(g)
        self.assertEqual(w.Write(), 1)
        self.expect_rendered(f, "cell array 'material'")

    def testPVTUOfTwoPieces(self):
        n = self.grid.GetNumberOfCells()
        pieces = []
        for k, (lo, hi) in enumerate(((0, n // 2), (n // 2, n))):
            ex = vtkExtractCells()
            ex.SetInputData(self.grid)
            ids = vtkIdList()
            for c in range(lo, hi):
                ids.InsertNextId(c)
            ex.SetCellList(ids)
            ex.Update()
            name = "pieces_%d.vtu" % k
            piece = vtkUnstructuredGrid()
            piece.DeepCopy(ex.GetOutput())
            piece.GetPointData().RemoveArray("vtkOriginalPointIds")
            piece.GetCellData().RemoveArray("vtkOriginalCellIds")
            write_vtu(piece, self.path(name))
            pieces.append(name)
        ptype = "Float64" if self.grid.GetPoints().GetDataType() == 11 else "Float32"
        f = self.path("pieces.pvtu")
        with open(f, "w") as out:
            out.write('<?xml version="1.0"?>\n<VTKFile type="PUnstructuredGrid" version="0.1" '
                      'byte_order="LittleEndian" header_type="UInt32">\n'
                      '<PUnstructuredGrid GhostLevel="0">\n'
                      '<PPointData Scalars="decoy"><PDataArray type="Float64" Name="decoy"/>'
                      '<PDataArray type="Float64" Name="wanted"/></PPointData>\n'
                      '<PCellData><PDataArray type="Float64" Name="material"/></PCellData>\n'
                      '<PPoints><PDataArray type="%s" NumberOfComponents="3"/></PPoints>\n' % ptype
                      + "".join('<Piece Source="%s"/>\n' % p for p in pieces) +
                      '</PUnstructuredGrid>\n</VTKFile>\n')
        grid = meshfile.read_mesh(f)
        self.assertEqual(grid.GetNumberOfCells(), n)
        self.expect_rendered(f, "point array 'wanted'", "--array", "wanted")

    def testExodus(self):
        try:
            from vtkmodules.vtkIOExodus import vtkExodusIIWriter
        except ImportError:
            self.skipTest("no vtkIOExodus in this VTK")
        g = vtkUnstructuredGrid()
        g.DeepCopy(self.grid)
        g.GetPointData().SetActiveScalars(None)
        f = self.path("mesh.ex2")
        w = vtkExodusIIWriter()
        w.SetFileName(f)
        w.SetInputData(g)
        w.WriteAllTimeStepsOff()
        self.assertEqual(w.Write(), 1)
        grid = meshfile.read_mesh(f)
        self.assertEqual(grid.GetNumberOfCells(), g.GetNumberOfCells())
        self.expect_rendered(f, "point array 'wanted'", "--array", "wanted")

    def testNoArrayIsAClearMessage(self):
        g = vtkUnstructuredGrid()
        g.DeepCopy(self.grid)
        g.GetPointData().Initialize()
        g.GetCellData().Initialize()
        f = self.path("no_array.vtu")
        write_vtu(g, f)
        rc, out, err = self.example(f, self.path("none.png"))
        self.assertNotEqual(rc, 0)
        self.assertIn("%s has no point or cell array to render" % f, err)
        self.assertNotIn("Traceback", err)
        rc, out, err = self.example(self.path("missing.vtu"), self.path("none.png"))
        self.assertNotEqual(rc, 0)
        self.assertIn("cannot open mesh file", err)
        self.assertNotIn("Traceback", err)

    def testBenchMeshWithANonActiveArray(self):
        if not BENCH:
            self.skipTest("no --bench")
        f = self.path("bench.vtu")
        write_vtu(self.grid, f)
        out = self.path("bench.json")
        p = subprocess.run([BENCH, "--mesh", f, "--array", "wanted", "--method", "reference",
                            "--size", "32", "--frames", "1", "--json", out],
                           capture_output=True, text=True, timeout=300)
        print(p.stdout, p.stderr)
        self.assertEqual(p.returncode, 0, p.stderr)
        with open(out) as j:
            scene = json.load(j)["scenes"][0]
        self.assertEqual(scene["array"], "wanted")
        self.assertEqual(scene["tets"], self.grid.GetNumberOfCells())
        self.assertNotIn("error", scene)


if __name__ == "__main__":
    if "--bench" in sys.argv:
        i = sys.argv.index("--bench")
        BENCH = sys.argv[i + 1]
        del sys.argv[i:i + 2]
    Testing.main([(TestMeshFiles, "test")])
