#!/usr/bin/env python3
"""tetravolume imports beside vtkmodules (the same VTK), its classes are VTK classes that
interoperate with vtkmodules objects, and the members the wrapper cannot express (the nested
vtkTetraMesh::Report, std::vector returns) are left out without losing the class."""

import tetravolume
from vtkmodules.test import Testing
from vtkmodules.vtkCommonCore import vtkObject, vtkVersion
from vtkmodules.vtkCommonExecutionModel import vtkAlgorithm
from vtkmodules.vtkImagingCore import vtkRTAnalyticSource

# Public classes of the module, each of which the package must have.
CORE_CLASSES = ("vtkTetraMesh", "vtkTetraTransferFunction", "vtkTetraImageMetrics",
                "vtkStructuredToTetrahedra", "vtkTetraReferenceRenderer")
MAPPERS = ("vtkTetraVolumeMapper", "vtkOpenGLTetraRayCastMapper", "vtkOpenGLCellProjectionMapper")


class TestTetraVolumeImport(Testing.vtkTest):
    def testClassesAreVTKObjects(self):
        for name in CORE_CLASSES + MAPPERS:
            cls = getattr(tetravolume, name)
            obj = cls()
            self.assertTrue(isinstance(obj, vtkObject), name)
            self.assertEqual(obj.GetClassName(), name)
            # The wrapped module belongs to the package, not to vtkmodules.
            self.assertEqual(cls.__module__, "tetravolume.vtkTetraVolume")

    def testSameVTK(self):
        # A tetravolume algorithm accepts a vtkmodules algorithm's port and its output is a
        # vtkmodules data object: one VTK in the process, not two.
        src = vtkRTAnalyticSource()
        src.SetWholeExtent(0, 2, 0, 2, 0, 2)
        f = tetravolume.vtkStructuredToTetrahedra()
        self.assertTrue(isinstance(f, vtkAlgorithm))
        f.SetInputConnection(src.GetOutputPort())
        f.Update()
        self.assertEqual(f.GetOutput().GetNumberOfCells(), 6 * 2 * 2 * 2)
        self.assertEqual(vtkVersion.GetVTKMajorVersion(), 9)

    def testNestedTypesSkipped(self):
        mesh = tetravolume.vtkTetraMesh()
        for m in ("Build", "NeedsRebuild", "GetNumberOfTets", "GetFacePlane",
                  "GetTetGradient", "SetArrayName", "GetHostBytesPerTet"):
            self.assertTrue(hasattr(mesh, m), m)
        # const Report& GetReport() and std::vector returns are not wrappable: skipped.
        self.assertFalse(hasattr(mesh, "GetReport"))
        self.assertFalse(hasattr(mesh, "GetBoundaryFaces"))

    def testMapperList(self):
        # Every mapper of the module is wrapped and listed, whatever the build.
        self.assertEqual(sorted(tetravolume.available_mappers()), sorted(MAPPERS))
        for n in MAPPERS:
            self.assertTrue(getattr(tetravolume, n)().IsA("vtkUnstructuredGridVolumeMapper"), n)


if __name__ == "__main__":
    Testing.main([(TestTetraVolumeImport, "test")])
