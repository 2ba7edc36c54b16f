// Uses each module of an installed TetraVolume once: builds a vtkTetraMesh (TetraVolume::Core)
// from a legacy .vtk unstructured grid and from the tetrahedra vtkStructuredToTetrahedra
// (TetraVolume::IO) makes of a 2x2x2-cell image, and hands the mesh to a vtkTetraVolumeMapper
// (TetraVolume::OpenGL; no window is opened). Prints the counts; exits non-zero when a count
// differs from the expected one or a mesh cannot be built.
#include "vtkNew.h"
#include "vtkRTAnalyticSource.h"
#include "vtkStructuredToTetrahedra.h"
#include "vtkTetraMesh.h"
#include "vtkTetraVolumeMapper.h"
#include "vtkUnstructuredGrid.h"
#include "vtkUnstructuredGridReader.h"

#include <cstdlib>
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

  // Six tets per hexahedral cell (vtkStructuredToTetrahedra's split).
  vtkNew<vtkRTAnalyticSource> image;
  image->SetWholeExtent(0, 2, 0, 2, 0, 2);
  vtkNew<vtkStructuredToTetrahedra> tetrahedralize;
  tetrahedralize->SetInputConnection(image->GetOutputPort());
  tetrahedralize->Update();
  vtkNew<vtkTetraMesh> split;
  const bool splitBuilt = split->Build(tetrahedralize->GetOutput());
  std::cout << "split tets " << split->GetNumberOfTets() << "\n";

  vtkNew<vtkTetraVolumeMapper> mapper;
  mapper->SetInputData(tetrahedralize->GetOutput());
  const bool mapperOk = mapper->IsA("vtkUnstructuredGridVolumeMapper") &&
    mapper->GetInput() == tetrahedralize->GetOutput();
  std::cout << "mapper " << mapper->GetClassName() << (mapperOk ? " takes" : " rejects")
            << " the grid\n";
  return mesh->GetNumberOfTets() == expected && splitBuilt && split->GetNumberOfTets() == 48 &&
      mapperOk
    ? 0
    : 1;
}
