// Builds a vtkTetraMesh from a legacy .vtk unstructured grid through an installed
// TetraVolume; prints the tet count and exits non-zero when the mesh cannot be built.
#include "vtkNew.h"
#include "vtkTetraMesh.h"
#include "vtkUnstructuredGrid.h"
#include "vtkUnstructuredGridReader.h"

#include <iostream>

int main(int argc, char* argv[])
{
  if (argc < 3)
  {
    std::cerr << "usage: tv-downstream mesh.vtk expected_tets\n";
    return 2;
  }
  vtkNew<vtkUnstructuredGridReader> reader;
  reader->SetFileName(argv[1]);
  reader->Update();
  vtkNew<vtkTetraMesh> mesh;
  if (!mesh->Build(reader->GetOutput()))
  {
    std::cerr << "vtkTetraMesh::Build failed on " << argv[1] << "\n";
    return 1;
  }
  const long expected = std::atol(argv[2]);
  std::cout << "tets " << mesh->GetNumberOfTets() << " points " << mesh->GetNumberOfPoints()
            << " boundary faces " << mesh->GetBoundaryFaces().size() << "\n";
  return mesh->GetNumberOfTets() == expected ? 0 : 1;
}
