"""A non-convex tetrahedral mesh and its partition into interleaved pieces, for the plugin's
parallel tests (vtkmodules only, so pvbatch and plain Python can both import it).

torus():  a torus shell about the y axis (ring radius 1, tube radii 0.15..0.45), NU x NV x NR
          hexahedra with the ring and the tube closed (points shared across the wrap), each
          split into tetrahedra by vtkDataSetTriangleFilter; point array "field".
deal(grid, pieces, run): cell c goes to piece (c // run) % pieces, so each piece is spread
          over the whole solid in runs of `run` cells, as a solver's partition can be.
write_pvtu(grid, path, pieces, run): the pieces as path's .vtu files and the .pvtu itself.
"""

import math
import os

from vtkmodules.vtkCommonCore import vtkDoubleArray, vtkIdList, vtkPoints
from vtkmodules.vtkCommonDataModel import VTK_HEXAHEDRON, vtkUnstructuredGrid
from vtkmodules.vtkFiltersCore import vtkExtractCells
from vtkmodules.vtkFiltersGeneral import vtkDataSetTriangleFilter
from vtkmodules.vtkIOXML import vtkXMLUnstructuredGridWriter

NU, NV, NR = 40, 14, 4
RING, TUBE_IN, TUBE_OUT = 1.0, 0.15, 0.45
RUN = 7


def field(x, y, z):
    """Smooth, high inside the tube wall, modulated three times around the ring."""
    phi = math.atan2(z, x)
    q = math.hypot(x, z) - RING
    t = (math.hypot(q, y) - TUBE_IN) / (TUBE_OUT - TUBE_IN)  # 0 inner skin, 1 outer skin
    theta = math.atan2(y, q)
    return (0.6 + 0.4 * math.cos(3.0 * phi)) * (1.0 - (2.0 * t - 1.0) ** 2) \
        + 0.3 * math.sin(2.0 * theta + phi)


def torus():
    pts = vtkPoints()
    pts.SetDataTypeToDouble()
    f = vtkDoubleArray()
    f.SetName("field")

    def pid(i, j, k):
        return ((i % NU) * NV + (j % NV)) * (NR + 1) + k

    for i in range(NU):
        phi = 2.0 * math.pi * i / NU
        for j in range(NV):
            theta = 2.0 * math.pi * j / NV
            for k in range(NR + 1):
                r = TUBE_IN + (TUBE_OUT - TUBE_IN) * k / NR
                q = RING + r * math.cos(theta)
                x, y, z = q * math.cos(phi), r * math.sin(theta), q * math.sin(phi)
                pts.InsertNextPoint(x, y, z)
                f.InsertNextValue(field(x, y, z))
    hexes = vtkUnstructuredGrid()
    hexes.SetPoints(pts)
    hexes.GetPointData().AddArray(f)
    hexes.GetPointData().SetActiveScalars("field")
    ids = vtkIdList()
    for i in range(NU):
        for j in range(NV):
            for k in range(NR):
                ids.Reset()
                for (di, dj) in ((0, 0), (0, 1), (1, 1), (1, 0)):
                    ids.InsertNextId(pid(i + di, j + dj, k))
                for (di, dj) in ((0, 0), (0, 1), (1, 1), (1, 0)):
                    ids.InsertNextId(pid(i + di, j + dj, k + 1))
                hexes.InsertNextCell(VTK_HEXAHEDRON, ids)
    tets = vtkDataSetTriangleFilter()
    tets.SetInputData(hexes)
    tets.TetrahedraOnlyOn()
    tets.Update()
    out = vtkUnstructuredGrid()
    out.ShallowCopy(tets.GetOutput())
    out.GetPointData().SetActiveScalars("field")
    return out


def deal(grid, pieces, run=RUN):
    """The pieces, each a vtkUnstructuredGrid with only the points its cells use."""
    out = []
    for p in range(pieces):
        ids = vtkIdList()
        for c in range(grid.GetNumberOfCells()):
            if (c // run) % pieces == p:
                ids.InsertNextId(c)
        ex = vtkExtractCells()
        ex.SetInputData(grid)
        ex.SetCellList(ids)
        ex.Update()
        piece = vtkUnstructuredGrid()
        piece.ShallowCopy(ex.GetOutput())
        for name in ("vtkOriginalCellIds", "vtkOriginalPointIds"):
            piece.GetCellData().RemoveArray(name)
            piece.GetPointData().RemoveArray(name)
        out.append(piece)
    return out


def write_vtu(grid, path):
    w = vtkXMLUnstructuredGridWriter()
    w.SetInputData(grid)
    w.SetFileName(path)
    w.SetDataModeToBinary()
    if not w.Write():
        raise RuntimeError("cannot write %s" % path)


def write_pvtu(grid, path, pieces, run=RUN):
    """path.pvtu and its pieces path_<p>.vtu (written by vtkXMLPUnstructuredGridWriter's
    summary-file logic, by hand: one process writes every piece)."""
    parts = deal(grid, pieces, run)
    base = os.path.splitext(os.path.basename(path))[0]
    d = os.path.dirname(path)
    names = []
    for p, piece in enumerate(parts):
        name = "%s_%d.vtu" % (base, p)
        write_vtu(piece, os.path.join(d, name))
        names.append(name)
    lines = ['<?xml version="1.0"?>',
             '<VTKFile type="PUnstructuredGrid" version="1.0" byte_order="LittleEndian">',
             '  <PUnstructuredGrid GhostLevel="0">',
             '    <PPointData Scalars="field">',
             '      <PDataArray type="Float64" Name="field"/>',
             '    </PPointData>',
             '    <PPoints>',
             '      <PDataArray type="Float64" NumberOfComponents="3"/>',
             '    </PPoints>']
    lines += ['    <Piece Source="%s"/>' % n for n in names]
    lines += ['  </PUnstructuredGrid>', '</VTKFile>', '']
    with open(path, "w") as fh:
        fh.write("\n".join(lines))
    return parts
