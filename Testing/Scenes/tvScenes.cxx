// SPDX-License-Identifier: BSD-3-Clause
#include "tvScenes.h"
#include "tvMeshFile.h"
#include "tvSceneBuilders.h"

#include "vtkStructuredToTetrahedra.h"
#include "vtkTetraMesh.h"

#include "vtkAbstractMapper.h" // VTK_SCALAR_MODE_*, VTK_GET_ARRAY_BY_NAME
#include "vtkAbstractVolumeMapper.h"
#include "vtkCamera.h"
#include "vtkCellData.h"
#include "vtkColorTransferFunction.h"
#include "vtkDataArray.h"
#include "vtkDoubleArray.h"
#include "vtkIdList.h"
#include "vtkImageData.h"
#include "vtkMultiBlockDataSet.h"
#include "vtkMultiBlockPLOT3DReader.h"
#include "vtkNew.h"
#include "vtkPiecewiseFunction.h"
#include "vtkPlane.h"
#include "vtkPlaneCollection.h"
#include "vtkPointData.h"
#include "vtkStructuredGrid.h"
#include "vtkUnstructuredGrid.h"
#include "vtkVolumeProperty.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <vector>

namespace tv
{
namespace
{
enum Kind
{
  Standard,  // the design's benchmark scenes
  Extra,     // larger scenes for scaling curves
  Stability, // adversarial scenes of the stability suite
  Feature,   // the variants of the features suite: blend modes, clipping, isosurfaces, shading
  Large      // generated scenes of millions of tets: built only when named
};

struct Entry
{
  const char* Name;
  SceneBuilder Build;
  Kind Group;
  const char* Description;
};

// The scene table: adding a scene is one entry here and its builder.
const Entry Table[] = {
  { "grid16", BuildGrid16, Standard, "16^3 cubes, 6 tets each, analytic field" },
  { "grid32", BuildGrid32, Standard, "32^3 cubes, 6 tets each, analytic field" },
  { "bluntfin", BuildBluntFin, Standard, "NASA Blunt Fin (PLOT3D), density" },
  { "loxpost", BuildLoxPost, Standard, "NASA Liquid Oxygen Post (PLOT3D), pressure" },
  { "combustion", BuildCombustion, Standard, "NASA Combustion Chamber (PLOT3D), density" },
  { "torus", BuildTorus, Standard, "non-convex torus meshed by TetGen, analytic field" },
  { "grid64", BuildGrid64, Extra, "64^3 cubes, 6 tets each, analytic field" },
  { "big", BuildBig, Extra, "a 64^3-cube grid, 1,572,864 tets" },
  { "bluntfin-tf10", BuildBluntFinTF10, Extra, "bluntfin with a 10-segment TF" },
  { "bluntfin-tf255", BuildBluntFinTF255, Extra, "bluntfin with a 255-segment TF" },
  { "loxpost-tf10", BuildLoxPostTF10, Extra, "loxpost with a 10-segment TF" },
  { "loxpost-tf255", BuildLoxPostTF255, Extra, "loxpost with a 255-segment TF" },
  { "bluntfin-mip", BuildBluntFinMIP, Feature, "bluntfin in maximum intensity (blend mode 1)" },
  { "loxpost-mip", BuildLoxPostMIP, Feature, "loxpost in maximum intensity (blend mode 1)" },
  { "torus-clip", BuildTorusClip, Feature,
    "torus cut by two clipping planes (rays start inside the tube)" },
  { "grid16-iso", BuildGrid16Iso, Feature, "grid16 with a translucent and an opaque isosurface" },
  { "bluntfin-iso", BuildBluntFinIso, Feature,
    "bluntfin with a translucent and an opaque isosurface" },
  { "torus-iso", BuildTorusIso, Feature,
    "torus with a translucent and an opaque isosurface (re-entry behind them)" },
  { "loxpost-shade", BuildLoxPostShade, Feature,
    "loxpost shaded (ShadeOn, smooth normals, the headlight)" },
  { "torus-shade", BuildTorusShade, Feature,
    "torus shaded (ShadeOn, flat normals, the headlight)" },
  { "cyclic", BuildCyclic, Stability, "three interlocking tets (a visibility cycle) over a slab" },
  { "disjoint", BuildDisjoint, Stability, "three disconnected blocks overlapping on screen" },
  { "cavity", BuildCavity, Stability, "a block with an internal hole and a deep slot" },
  { "slivers", BuildSlivers, Stability, "zero-volume, sliver and needle tets among normal ones" },
  { "scales", BuildScales, Stability, "cells from 1e-6 to 0.2 of the mesh, 1e6 from the origin" },
  { "inside", BuildInside, Stability, "bluntfin with the camera inside the mesh" },
  { "grazing", BuildGrazing, Stability, "grid16 seen along its grid lines and face diagonals" },
  { "steptf", BuildStepTF, Stability, "grid32 with a step and very narrow spikes in the TF" },
  { "opaque", BuildOpaque, Stability, "alpha saturates within one tet" },
  { "thin", BuildThin, Stability, "rays through > 1000 nearly transparent tets" },
  { "mixed", BuildMixed, Stability, "hexahedra, wedges, pyramids and 2D cells" },
  { "nanscalars", BuildNaNScalars, Stability, "2% of the point scalars NaN" },
  { "tangled", BuildTangled, Stability,
    "hexahedra whose displaced nodes fold elements: inverted, overlapping tets" },
  { "crumpled", BuildCrumpled, Stability,
    "a crumpled one-element-thick shell penetrating a second part" },
  { "layers100", BuildLayers100, Stability,
    "100 separate thin plates: more boundary layers than MaxLayers" },
  { "big10m", BuildBig10M, Large,
    "a 119^3-cube grid, 6 tets per cube (10.1M tets), analytic field (generated)" },
};

double Field(double x, double y, double z)
{
  const double dx = x - 0.5, dy = y - 0.5, dz = z - 0.5;
  return std::exp(-6.0 * (dx * dx + dy * dy + dz * dz)) +
    0.35 * std::sin(3.0 * M_PI * x) * std::cos(2.0 * M_PI * y) + 0.25 * z;
}

bool ReadPlot3D(Scene& s, const std::string& dir, const std::string& xyz, const std::string& q,
  int function, const char* array, bool iblank, std::string& error)
{
  vtkNew<vtkMultiBlockPLOT3DReader> reader;
  reader->SetXYZFileName(DataFile(dir + "/" + xyz).c_str());
  reader->SetQFileName(DataFile(dir + "/" + q).c_str());
  reader->SetBinaryFile(1);
  reader->SetByteOrderToBigEndian();
  reader->SetHasByteCount(0);
  reader->SetMultiGrid(0);
  reader->SetIBlanking(iblank ? 1 : 0);
  reader->SetForceRead(1);
  reader->SetScalarFunctionNumber(function);
  reader->Update();
  auto* mb = reader->GetOutput();
  auto* sg =
    mb && mb->GetNumberOfBlocks() > 0 ? vtkStructuredGrid::SafeDownCast(mb->GetBlock(0)) : nullptr;
  if (!sg || sg->GetNumberOfPoints() == 0)
  {
    error = "cannot read PLOT3D files " + xyz + " / " + q + " in " + DataFile(dir);
    return false;
  }
  vtkNew<vtkStructuredGrid> only;
  only->CopyStructure(sg);
  vtkDataArray* a = sg->GetPointData()->GetArray(array);
  if (!a)
  {
    error = std::string("PLOT3D output has no array ") + array;
    return false;
  }
  only->GetPointData()->AddArray(a);
  s.Grid = SplitToTetrahedra(only);
  s.Array = array;
  return true;
}

bool BuildGrid(Scene& s, int n)
{
  s.Grid = MakeGridMesh(n);
  s.Array = "scalar";
  return true;
}
} // namespace

std::string DataDir()
{
  const char* d = std::getenv("TETRAVOLUME_DATA_DIR");
  return d && *d ? std::string(d) : std::string(TETRAVOLUME_DATA_DIR);
}

std::string CacheDir()
{
  const char* d = std::getenv("TETRAVOLUME_CACHE_DIR");
  return d && *d ? std::string(d) : std::string(TETRAVOLUME_CACHE_DIR);
}

std::string DataFile(const std::string& relative)
{
  return DataDir() + "/" + relative;
}

void TetCentroid(vtkUnstructuredGrid* grid, vtkIdType cell, vtkIdList* ids, double c[3])
{
  grid->GetCellPoints(cell, ids);
  c[0] = c[1] = c[2] = 0.0;
  for (int k = 0; k < 4; ++k)
  {
    double x[3];
    grid->GetPoint(ids->GetId(k), x);
    for (int j = 0; j < 3; ++j)
    {
      c[j] += 0.25 * x[j];
    }
  }
}

vtkSmartPointer<vtkUnstructuredGrid> MakeGridMesh(int n)
{
  vtkNew<vtkImageData> img;
  img->SetDimensions(n + 1, n + 1, n + 1);
  img->SetSpacing(1.0 / n, 1.0 / n, 1.0 / n);
  img->SetOrigin(0, 0, 0);
  SetPointField(img, "scalar", [](const double x[3]) { return Field(x[0], x[1], x[2]); });
  return SplitToTetrahedra(img);
}

bool BuildGrid16(Scene& s, std::string&)
{
  return BuildGrid(s, 16);
}
bool BuildGrid32(Scene& s, std::string&)
{
  return BuildGrid(s, 32);
}
bool BuildGrid64(Scene& s, std::string&)
{
  return BuildGrid(s, 64);
}
bool BuildBig(Scene& s, std::string&)
{
  return BuildGrid(s, 64);
}
bool BuildBig10M(Scene& s, std::string&)
{
  return BuildGrid(s, 119);
}

bool BuildBluntFin(Scene& s, std::string& e)
{
  return ReadPlot3D(s, "bluntfin", "bluntfinxyz.bin", "bluntfinq.bin", 100, "Density", false, e);
}
bool BuildLoxPost(Scene& s, std::string& e)
{
  return ReadPlot3D(s, "lox_post", "postxyz.bin", "postq.bin", 110, "Pressure", true, e);
}
bool BuildCombustion(Scene& s, std::string& e)
{
  return ReadPlot3D(s, "combustion", "combxyz.bin", "combq.bin", 100, "Density", false, e);
}

namespace
{
/// The names of the table's scenes whose group `keep` accepts, in table order.
template <typename Keep>
std::vector<std::string> NamesOf(Keep keep)
{
  std::vector<std::string> names;
  for (const auto& e : Table)
  {
    if (keep(e.Group))
    {
      names.emplace_back(e.Name);
    }
  }
  return names;
}
} // namespace

std::vector<std::string> StandardSceneNames()
{
  return NamesOf([](Kind k) { return k == Standard; });
}

std::vector<std::string> StabilitySceneNames()
{
  return NamesOf([](Kind k) { return k == Stability; });
}

std::vector<std::string> FeatureSceneNames()
{
  return NamesOf([](Kind k) { return k == Feature; });
}

std::vector<std::string> AllSceneNames()
{
  return NamesOf([](Kind k) { return k != Large; });
}

std::vector<std::string> LargeSceneNames()
{
  return NamesOf([](Kind k) { return k == Large; });
}

vtkSmartPointer<vtkVolumeProperty> MakeRecipeProperty(double lo, double hi, double unitDistance)
{
  if (!(hi > lo))
  {
    hi = lo + 1.0;
  }
  const double w = hi - lo;
  vtkNew<vtkColorTransferFunction> ctf;
  ctf->AddRGBPoint(lo, 0.10, 0.20, 0.90);
  ctf->AddRGBPoint(lo + 0.30 * w, 0.10, 0.80, 0.90);
  ctf->AddRGBPoint(lo + 0.50 * w, 0.20, 0.90, 0.20);
  ctf->AddRGBPoint(lo + 0.65 * w, 1.00, 1.00, 0.20);
  ctf->AddRGBPoint(lo + 0.80 * w, 1.00, 0.50, 0.10);
  ctf->AddRGBPoint(hi, 0.90, 0.10, 0.10);
  vtkNew<vtkPiecewiseFunction> pwf;
  pwf->AddPoint(lo, 0.0);
  pwf->AddPoint(lo + 0.15 * w, 0.0);
  pwf->AddPoint(lo + 0.35 * w, 0.25);
  pwf->AddPoint(lo + 0.50 * w, 0.05);
  pwf->AddPoint(lo + 0.62 * w, 0.05);
  pwf->AddPoint(lo + 0.64 * w, 0.90); // a narrow spike: integration quality shows here
  pwf->AddPoint(lo + 0.66 * w, 0.05);
  pwf->AddPoint(lo + 0.85 * w, 0.40);
  pwf->AddPoint(hi, 0.60);
  vtkSmartPointer<vtkVolumeProperty> p = vtkSmartPointer<vtkVolumeProperty>::New();
  p->SetColor(ctf);
  p->SetScalarOpacity(pwf);
  p->SetScalarOpacityUnitDistance(unitDistance);
  p->SetInterpolationTypeToLinear();
  p->ShadeOff();
  return p;
}

// The recipe's range: the 5th to the 95th percentile of the values, so that a field whose
// values crowd into a narrow band (a free stream, a far field) still spreads over the TF's
// nodes; its unit distance: a tenth of the mesh's radius (at half the radius the real-data
// scenes were nearly black).
constexpr double RecipeLowQuantile = 0.05;
constexpr double RecipeHighQuantile = 0.95;
constexpr double RecipeUnitDistance = 0.1;

void RecipeRange(vtkDataArray* a, double r[2])
{
  // The values (the magnitude of a vector array), NaN and infinities left out.
  const int nc = a->GetNumberOfComponents();
  std::vector<double> v;
  v.reserve(static_cast<size_t>(a->GetNumberOfTuples()));
  for (vtkIdType i = 0; i < a->GetNumberOfTuples(); ++i)
  {
    double x = 0.0;
    if (nc == 1)
    {
      x = a->GetComponent(i, 0);
    }
    else
    {
      for (int c = 0; c < nc; ++c)
      {
        const double y = a->GetComponent(i, c);
        x += y * y;
      }
      x = std::sqrt(x);
    }
    if (std::isfinite(x))
    {
      v.push_back(x);
    }
  }
  r[0] = 0.0;
  r[1] = 1.0;
  if (v.empty())
  {
    return;
  }
  auto at = [&v](double q)
  {
    const size_t k =
      std::min(v.size() - 1, static_cast<size_t>(q * static_cast<double>(v.size() - 1) + 0.5));
    std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
    return v[k];
  };
  const double lo = at(RecipeLowQuantile), hi = at(RecipeHighQuantile);
  if (hi > lo)
  {
    r[0] = lo;
    r[1] = hi;
  }
  else
  {
    a->GetRange(r, nc == 1 ? 0 : -1);
  }
}

bool EnsureRecipeProperty(Scene& s, std::string& error)
{
  FrameScene(s);
  if (s.Property)
  {
    return true;
  }
  vtkDataArray* a = s.CellScalars ? s.Grid->GetCellData()->GetArray(s.Array.c_str())
                                  : s.Grid->GetPointData()->GetArray(s.Array.c_str());
  if (!a)
  {
    error = "scene " + s.Name + " has no array " + s.Array;
    return false;
  }
  double r[2];
  RecipeRange(a, r);
  s.Property = MakeRecipeProperty(r[0], r[1], RecipeUnitDistance * s.Radius);
  return true;
}

void FrameScene(Scene& s)
{
  double b[6];
  s.Grid->GetBounds(b);
  for (int k = 0; k < 3; ++k)
  {
    s.Center[k] = 0.5 * (b[2 * k] + b[2 * k + 1]);
  }
  const double dx = b[1] - b[0], dy = b[3] - b[2], dz = b[5] - b[4];
  s.Radius = 0.5 * std::sqrt(dx * dx + dy * dy + dz * dz);
  if (!(s.Radius > 0.0))
  {
    s.Radius = 1.0;
  }
  s.Distance = s.Radius / std::sin(15.0 * M_PI / 180.0) * 0.95;
}

CameraPose Scene::Pose(int k) const
{
  if (!this->Poses.empty())
  {
    return this->Poses[static_cast<size_t>(k) % this->Poses.size()];
  }
  CameraPose p;
  const double a = (this->Azimuth0 + k * this->AzimuthStep) * M_PI / 180.0;
  const double e = this->Elevation * M_PI / 180.0;
  const double d[3] = { std::cos(e) * std::sin(a), std::sin(e), std::cos(e) * std::cos(a) };
  for (int i = 0; i < 3; ++i)
  {
    p.FocalPoint[i] = this->Center[i];
    p.Position[i] = this->Center[i] + this->Distance * d[i];
  }
  p.ViewUp[0] = 0.0;
  p.ViewUp[1] = 1.0;
  p.ViewUp[2] = 0.0;
  p.ViewAngle = 30.0;
  p.Parallel = this->Parallel;
  p.ParallelScale = this->Radius;
  p.Near = std::max(this->Distance - 1.05 * this->Radius, 1e-3 * this->Radius);
  p.Far = this->Distance + 1.05 * this->Radius;
  return p;
}

bool BuildSceneMesh(const Scene& s, vtkTetraMesh* mesh)
{
  mesh->SetScalarMode(
    s.CellScalars ? VTK_SCALAR_MODE_USE_CELL_FIELD_DATA : VTK_SCALAR_MODE_USE_POINT_FIELD_DATA);
  mesh->SetArrayAccessMode(VTK_GET_ARRAY_BY_NAME);
  mesh->SetArrayName(s.Array.c_str());
  return mesh->Build(s.Grid);
}

vtkSmartPointer<vtkUnstructuredGrid> SplitToTetrahedra(vtkDataObject* structured)
{
  vtkNew<vtkStructuredToTetrahedra> split;
  split->SetInputData(structured);
  split->Update();
  return split->GetOutput();
}

void SetPointField(
  vtkDataSet* data, const char* name, const std::function<double(const double x[3])>& f)
{
  vtkNew<vtkDoubleArray> a;
  a->SetName(name);
  a->SetNumberOfTuples(data->GetNumberOfPoints());
  for (vtkIdType p = 0; p < data->GetNumberOfPoints(); ++p)
  {
    double x[3];
    data->GetPoint(p, x);
    a->SetValue(p, f(x));
  }
  data->GetPointData()->SetScalars(a);
}

CameraPose LookAt(
  const std::array<double, 3>& eye, const std::array<double, 3>& at, double near, double far)
{
  CameraPose p;
  std::copy(eye.begin(), eye.end(), p.Position);
  std::copy(at.begin(), at.end(), p.FocalPoint);
  p.Near = near;
  p.Far = far;
  return p;
}

void SelectSceneArray(const Scene& scene, vtkAbstractVolumeMapper* mapper)
{
  mapper->SetScalarMode(
    scene.CellScalars ? VTK_SCALAR_MODE_USE_CELL_FIELD_DATA : VTK_SCALAR_MODE_USE_POINT_FIELD_DATA);
  mapper->SelectScalarArray(scene.Array.c_str());
}

vtkSmartPointer<vtkPlaneCollection> MakeClipPlanes(const Scene& scene)
{
  if (scene.ClipPlanes.empty())
  {
    return nullptr;
  }
  auto planes = vtkSmartPointer<vtkPlaneCollection>::New();
  for (const auto& p : scene.ClipPlanes)
  {
    vtkNew<vtkPlane> plane;
    plane->SetOrigin(p[0], p[1], p[2]);
    plane->SetNormal(p[3], p[4], p[5]);
    planes->AddItem(plane);
  }
  return planes;
}

void ApplyPose(const CameraPose& p, vtkCamera* c)
{
  c->SetPosition(p.Position[0], p.Position[1], p.Position[2]);
  c->SetFocalPoint(p.FocalPoint[0], p.FocalPoint[1], p.FocalPoint[2]);
  c->SetViewUp(p.ViewUp[0], p.ViewUp[1], p.ViewUp[2]);
  c->SetViewAngle(p.ViewAngle);
  c->SetParallelProjection(p.Parallel ? 1 : 0);
  c->SetParallelScale(p.ParallelScale);
  c->OrthogonalizeViewUp();
  c->SetClippingRange(p.Near, p.Far);
}

bool MakeScene(const std::string& name, Scene& s, std::string& error)
{
  for (const auto& e : Table)
  {
    if (name == e.Name)
    {
      s = Scene();
      s.Name = name;
      s.Description = e.Description;
      if (!e.Build(s, error))
      {
        return false;
      }
      if (!s.Grid || s.Grid->GetNumberOfCells() == 0)
      {
        error = "scene " + name + " built no cells";
        return false;
      }
      if (s.Array.empty())
      {
        s.Array = "scalar";
      }
      if (!EnsureRecipeProperty(s, error))
      {
        return false;
      }
      ApplySceneShading(s);
      return s.IsoSurfaceMode == 0 || AddIsoSurfaces(s, error);
    }
  }
  error = "unknown scene '" + name + "'";
  return false;
}

bool MakeMeshScene(const std::string& file, const std::string& array, Scene& s, std::string& error)
{
  s = Scene();
  s.Grid = ReadMeshFile(file, error);
  if (!s.Grid)
  {
    return false;
  }
  s.Name = file.substr(file.find_last_of('/') + 1);
  s.Description = "mesh file " + file;
  vtkDataArray* a = nullptr;
  if (!array.empty())
  {
    a = s.Grid->GetPointData()->GetArray(array.c_str());
    if (!a && (a = s.Grid->GetCellData()->GetArray(array.c_str())))
    {
      s.CellScalars = true;
    }
  }
  else if (s.Grid->GetPointData()->GetNumberOfArrays() > 0)
  {
    a = s.Grid->GetPointData()->GetArray(0);
  }
  else if (s.Grid->GetCellData()->GetNumberOfArrays() > 0)
  {
    a = s.Grid->GetCellData()->GetArray(0);
    s.CellScalars = true;
  }
  if (!a)
  {
    error = array.empty() ? "no point or cell array in " + file
                          : "no array named '" + array + "' in " + file;
    return false;
  }
  s.Array = a->GetName() ? a->GetName() : "";
  FrameScene(s);
  double r[2];
  RecipeRange(a, r);
  s.Property = MakeRecipeProperty(r[0], r[1], RecipeUnitDistance * s.Radius);
  return true;
}

} // namespace tv
