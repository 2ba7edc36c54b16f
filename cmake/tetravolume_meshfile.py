"""A user's mesh file for TetraVolume: the reader that fits, the array to render.

    from tetravolume import meshfile
    grid = meshfile.read_mesh("case.vtu")                 # any mesh file VTK reads
    field = meshfile.pick_array(grid, "temperature")      # or None: the first array
    meshfile.configure_mapper(mapper, field)              # scalar mode and array
    lo, hi = field.range

The one place where the Python side of TetraVolume chooses a reader: the README's example,
the user-data test template and the tests use it. Errors are MeshFileError with a sentence
naming the file (and the arrays it has), never a traceback from VTK.
"""

import collections
import os

FILE_TYPES = (".vtu", ".pvtu", ".vtk", ".vts", ".vtr", ".vti", ".vtm", ".pvts", ".pvtr", ".pvti",
              ".ex2", ".exo", ".e", ".g", ".exii")

Field = collections.namedtuple("Field", "association name range")
Field.__doc__ = "The array to render: association 'point' or 'cell', its name, its range."


class MeshFileError(Exception):
    """A mesh file that cannot be rendered, with a sentence saying why."""


def _as_grid(data):
    """Any data object as one vtkUnstructuredGrid (composite data: its leaves appended)."""
    from vtkmodules.vtkCommonDataModel import vtkCompositeDataSet, vtkDataSet, vtkUnstructuredGrid
    from vtkmodules.vtkFiltersCore import vtkAppendFilter
    if isinstance(data, vtkUnstructuredGrid):
        return data
    append = vtkAppendFilter()
    if isinstance(data, vtkCompositeDataSet):
        it = data.NewIterator()
        it.InitTraversal()
        while not it.IsDoneWithTraversal():
            leaf = it.GetCurrentDataObject()
            if isinstance(leaf, vtkDataSet):
                append.AddInputData(leaf)
            it.GoToNextItem()
    elif isinstance(data, vtkDataSet):
        append.AddInputData(data)
    if append.GetNumberOfInputConnections(0) == 0:
        return None
    append.Update()
    return append.GetOutput()


def _exodus(path):
    from vtkmodules.vtkIOExodus import vtkExodusIIReader
    reader = vtkExodusIIReader()
    if not reader.CanReadFile(path):
        raise MeshFileError("%s is not an Exodus II file VTK can read" % path)
    reader.SetFileName(path)
    reader.UpdateInformation()
    reader.SetAllArrayStatus(vtkExodusIIReader.NODAL, 1)
    reader.SetAllArrayStatus(vtkExodusIIReader.ELEM_BLOCK, 1)
    # The reader's own id arrays would otherwise come first.
    reader.GenerateObjectIdCellArrayOff()
    reader.GenerateGlobalElementIdArrayOff()
    reader.GenerateGlobalNodeIdArrayOff()
    reader.Update()
    return reader.GetOutput()


def read_mesh(path):
    """The mesh in `path` as a vtkUnstructuredGrid, read by the reader its extension names."""
    if not os.path.isfile(path):
        raise MeshFileError("cannot open mesh file %s" % path)
    ext = os.path.splitext(path)[1].lower()
    if ext == ".vtk":
        from vtkmodules.vtkIOLegacy import vtkDataSetReader
        reader = vtkDataSetReader()
        reader.SetFileName(path)
        reader.Update()
        data = reader.GetOutput()
    elif ext in (".vtu", ".pvtu", ".vts", ".vtr", ".vti", ".vtm", ".pvts", ".pvtr", ".pvti"):
        from vtkmodules.vtkIOXML import vtkXMLGenericDataObjectReader
        reader = vtkXMLGenericDataObjectReader()
        reader.SetFileName(path)
        reader.Update()
        data = reader.GetOutput()
    elif ext in (".ex2", ".exo", ".e", ".g", ".exii"):
        data = _exodus(path)
    else:
        raise MeshFileError("unsupported mesh file type: %s (use %s)" % (path, ", ".join(FILE_TYPES)))
    grid = _as_grid(data) if data is not None else None
    if grid is None or grid.GetNumberOfCells() == 0:
        raise MeshFileError("no cells in %s (VTK read no dataset from it)" % path)
    return grid


def _names(attributes):
    return [attributes.GetArrayName(i) for i in range(attributes.GetNumberOfArrays())
            if attributes.GetArrayName(i)]


def pick_array(grid, name=None, path="the mesh"):
    """The Field to render: the array `name` (point data first, then cell data), or with no
    name the first point array, else the first cell array."""
    point, cell = grid.GetPointData(), grid.GetCellData()
    have = ["point:%s" % n for n in _names(point)] + ["cell:%s" % n for n in _names(cell)]
    if name:
        for association, attributes in (("point", point), ("cell", cell)):
            a = attributes.GetArray(name)
            if a is not None:
                break
        else:
            raise MeshFileError("%s has no array named '%s' (it has: %s)"
                                % (path, name, ", ".join(have) or "no arrays"))
    elif _names(point):
        association, a = "point", point.GetArray(_names(point)[0])
    elif _names(cell):
        association, a = "cell", cell.GetArray(_names(cell)[0])
    else:
        raise MeshFileError("%s has no point or cell array to render" % path)
    lo, hi = a.GetRange(0 if a.GetNumberOfComponents() == 1 else -1)
    return Field(association, a.GetName(), (lo, hi))


def configure_mapper(mapper, field):
    """Scalar mode and array of a volume mapper for `field` (point or cell field data)."""
    if field.association == "point":
        mapper.SetScalarModeToUsePointFieldData()
    else:
        mapper.SetScalarModeToUseCellFieldData()
    mapper.SelectScalarArray(field.name)
