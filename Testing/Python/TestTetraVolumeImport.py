#!/usr/bin/env python3
"""tetravolume imports beside vtkmodules (the same VTK), its classes are VTK classes that
interoperate with vtkmodules objects, and the members the wrapper cannot express (the nested
vtkTetraMesh::Report, std::vector returns) are left out without losing the class."""

import glob
import os

import tetravolume
from vtkmodules.test import Testing
from vtkmodules.vtkCommonCore import vtkObject, vtkVersion
from vtkmodules.vtkCommonExecutionModel import vtkAlgorithm
from vtkmodules.vtkImagingCore import vtkRTAnalyticSource

# Public classes of the module, each of which the package must have.
CORE_CLASSES = ("vtkTetraMesh", "vtkTetraTransferFunction", "vtkTetraImageMetrics",
                "vtkStructuredToTetrahedra", "vtkTetraReferenceRenderer")
MAPPERS = ("vtkTetraVolumeMapper", "vtkOpenGLTetraRayCastMapper", "vtkOpenGLCellProjectionMapper")
# The extension module of each C++ module, by the folder of its vtk.module.
MODULE_FOLDERS = {"vtkTetraVolumeCore": "Rendering/Core", "vtkTetraVolumeIO": "IO",
                  "vtkTetraVolumeOpenGL": "Rendering/OpenGL"}


class TestTetraVolumeImport(Testing.vtkTest):
    def testClassesAreVTKObjects(self):
        for name in CORE_CLASSES + MAPPERS:
            cls = getattr(tetravolume, name)
            obj = cls()
            self.assertTrue(isinstance(obj, vtkObject), name)
            self.assertEqual(obj.GetClassName(), name)
            # The wrapped module belongs to the package, not to vtkmodules.
            self.assertTrue(cls.__module__.startswith("tetravolume.vtkTetraVolume"), cls.__module__)

    def testEveryPublicClassFromItsModule(self):
        # Every public header (vtk*.h) of the three module folders is a class of the package,
        # and the class comes from the extension module of its own folder's C++ module.
        root = os.environ["TETRAVOLUME_SOURCE_DIR"]
        count = 0
        for module, folder in MODULE_FOLDERS.items():
            headers = sorted(glob.glob(os.path.join(root, folder, "vtk*.h")))
            self.assertTrue(headers, folder)
            for h in headers:
                name = os.path.basename(h)[:-2]
                self.assertTrue(hasattr(tetravolume, name), name)
                self.assertEqual(getattr(tetravolume, name).__module__,
                                 "tetravolume." + module, name)
                count += 1
        self.assertGreaterEqual(count, len(CORE_CLASSES + MAPPERS))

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
