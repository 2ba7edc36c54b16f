// SPDX-License-Identifier: BSD-3-Clause
// A user's mesh file as one vtkUnstructuredGrid, whatever VTK reader fits it: the one place
// tetra-bench (and the tests) choose the reader.
#ifndef tvMeshFile_h
#define tvMeshFile_h

#include "vtkSmartPointer.h"

#include <string>

class vtkUnstructuredGrid;

namespace tv
{
/// The file types ReadMeshFile takes, for messages.
extern const char* const MeshFileTypes;

/// Reads `file` by its extension: .vtu (XML), .pvtu (parallel XML, its pieces appended), .vtk
/// (legacy, any dataset), other XML datasets (.vts, .vtr, .vti, .vtm: appended to one grid),
/// and .node/.ele (TetGen); .ex2/.exo/.e/.g (Exodus II) is an error that says why (no
/// VTK::IOExodus in the C++ build; the Python helper tetravolume.meshfile reads them). Returns null
/// with `error` (a sentence naming the file) when it cannot.
vtkSmartPointer<vtkUnstructuredGrid> ReadMeshFile(const std::string& file, std::string& error);
}

#endif
