// SPDX-License-Identifier: BSD-3-Clause
// The 'torus' scene (docs/design.md section 3): a non-convex solid meshed by TetGen, irregular
// tets.
#include "tvSceneBuilders.h"

#include "vtkTetGenTetrahedralize.h"

#include "vtkCleanPolyData.h"
#include "vtkDoubleArray.h"
#include "vtkNew.h"
#include "vtkParametricFunctionSource.h"
#include "vtkParametricTorus.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkTetraXMLUnstructuredGridReader.h"
#include "vtkTriangleFilter.h"
#include "vtkUnstructuredGrid.h"
#include "vtkXMLUnstructuredGridWriter.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <unistd.h>

namespace tv
{
namespace
{
// The solid: a torus about the y axis (vertical in the scene's views), ring radius R, tube
// radius r, its surface sampled U x V, then TetGen with a quality bound and a volume bound.
// Change any of these and the cache key changes with them.
constexpr double RingRadius = 1.0;
constexpr double TubeRadius = 0.4;
constexpr int SurfaceU = 96, SurfaceV = 36;
constexpr double Quality = 1.8;
constexpr double MaxVolume = 6e-5;
constexpr int Version = 1; // bump when the recipe changes in a way the numbers do not show

/// The analytic field: high on the tube's core, modulated three times around the ring, with a
/// twist around the tube, so the TF's features cut the solid along curved surfaces.
double TorusField(const double x[3])
{
  const double phi = std::atan2(x[2], x[0]); // around the ring
  const double q = std::sqrt(x[0] * x[0] + x[2] * x[2]) - RingRadius;
  const double t = std::sqrt(q * q + x[1] * x[1]) / TubeRadius; // 0 on the core, 1 on the skin
  const double theta = std::atan2(x[1], q);                     // around the tube
  return (1.0 - t * t) * (0.6 + 0.4 * std::cos(3.0 * phi)) + 0.25 * t * std::sin(2.0 * theta + phi);
}

std::string CacheFile()
{
  std::ostringstream name;
  name << CacheDir() << "/torus_R" << RingRadius << "_r" << TubeRadius << "_" << SurfaceU << "x"
       << SurfaceV << "_q" << Quality << "_a" << MaxVolume << "_v" << Version << ".vtu";
  return name.str();
}

vtkSmartPointer<vtkPolyData> TorusSurface(std::string& error)
{
  vtkNew<vtkParametricTorus> torus;
  torus->SetRingRadius(RingRadius);
  torus->SetCrossSectionRadius(TubeRadius);
  vtkNew<vtkParametricFunctionSource> source;
  source->SetParametricFunction(torus);
  source->SetUResolution(SurfaceU);
  source->SetVResolution(SurfaceV);
  source->SetScalarModeToNone();
  source->GenerateTextureCoordinatesOff();
  source->SetOutputPointsPrecision(vtkAlgorithm::DOUBLE_PRECISION);
  vtkNew<vtkTriangleFilter> tri;
  tri->SetInputConnection(source->GetOutputPort());
  vtkNew<vtkCleanPolyData> clean; // merge the seam points: the surface must be closed
  clean->SetInputConnection(tri->GetOutputPort());
  clean->ToleranceIsAbsoluteOn();
  clean->SetAbsoluteTolerance(1e-9);
  clean->Update();
  vtkSmartPointer<vtkPolyData> surface = clean->GetOutput();
  surface->GetPointData()->Initialize();
  // The source samples both ends of each periodic parameter (a duplicated seam row and
  // column, joined by zero-area triangles); merged, (U-1) x (V-1) quads remain.
  const vtkIdType expected = 2 * (SurfaceU - 1) * (SurfaceV - 1);
  if (surface->GetNumberOfPolys() != expected ||
    surface->GetNumberOfPoints() != (SurfaceU - 1) * (SurfaceV - 1))
  {
    error = "torus scene: the surface has " + std::to_string(surface->GetNumberOfPolys()) +
      " triangles, expected " + std::to_string(expected);
    return nullptr;
  }
  // vtkParametricTorus's axis is z; the scene's is y.
  vtkPoints* pts = surface->GetPoints();
  for (vtkIdType p = 0; p < pts->GetNumberOfPoints(); ++p)
  {
    double x[3];
    pts->GetPoint(p, x);
    pts->SetPoint(p, x[0], x[2], -x[1]);
  }
  return surface;
}

vtkSmartPointer<vtkUnstructuredGrid> ReadCache(const std::string& file)
{
  if (!std::ifstream(file).good())
  {
    return nullptr;
  }
  vtkNew<vtkTetraXMLUnstructuredGridReader> reader;
  reader->SetFileName(file.c_str());
  reader->Update();
  vtkSmartPointer<vtkUnstructuredGrid> g = reader->GetOutput();
  if (!g || g->GetNumberOfCells() < 100000 || !g->GetPointData()->GetArray("scalar"))
  {
    return nullptr; // unreadable or partial: build it again
  }
  return g;
}
} // namespace

bool BuildTorus(Scene& s, std::string& error)
{
  const std::string cache = CacheFile();
  vtkSmartPointer<vtkUnstructuredGrid> grid = ReadCache(cache);
  if (!grid)
  {
    vtkSmartPointer<vtkPolyData> surface = TorusSurface(error);
    if (!surface)
    {
      return false;
    }
    vtkNew<vtkTetGenTetrahedralize> tetgen;
    tetgen->SetInputData(surface);
    tetgen->SetQualityRatio(Quality);
    tetgen->SetMaxVolume(MaxVolume);
    tetgen->Update();
    grid = tetgen->GetOutput();
    if (!grid || grid->GetNumberOfCells() == 0)
    {
      error = "torus scene: TetGen failed (switches " + tetgen->GetSwitches() + ")";
      return false;
    }
    SetPointField(grid, "scalar", [](const double x[3]) { return TorusField(x); });
    // Write under a private name, then rename: tests running in parallel may race here.
    const std::string tmp = cache + ".tmp" + std::to_string(getpid());
    vtkNew<vtkXMLUnstructuredGridWriter> writer;
    writer->SetFileName(tmp.c_str());
    writer->SetInputData(grid);
    writer->SetDataModeToAppended();
    writer->EncodeAppendedDataOn(); // base64: readable by VTK's own reader with every expat
    if (writer->Write() != 1 || std::rename(tmp.c_str(), cache.c_str()) != 0)
    {
      std::remove(tmp.c_str()); // no cache this time; the scene itself is fine
    }
  }
  s.Grid = grid;
  s.Array = "scalar";
  s.Elevation = 35.0; // look into the hole: above asin(r / R) = 23.6 degrees
  return true;
}
} // namespace tv
