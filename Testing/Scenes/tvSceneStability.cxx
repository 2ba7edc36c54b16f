// SPDX-License-Identifier: BSD-3-Clause
// The adversarial scenes of the stability suite: each is small enough for CI and built to
// break one assumption some method makes (visibility order, convexity, precision, TF
// resolution, accumulation precision, cell types, finite scalars).
#include "tvSceneBuilders.h"

#include "vtkStructuredToTetrahedra.h"

#include "vtkAppendFilter.h"
#include "vtkCellArray.h"
#include "vtkCellType.h"
#include "vtkColorTransferFunction.h"
#include "vtkDoubleArray.h"
#include "vtkIdList.h"
#include "vtkImageData.h"
#include "vtkNew.h"
#include "vtkPiecewiseFunction.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkRectilinearGrid.h"
#include "vtkUnstructuredGrid.h"
#include "vtkVolumeProperty.h"

#include <cmath>
#include <random>

namespace tv
{
namespace
{
double Field(const double x[3])
{
  return std::sin(2.5 * x[0] + 0.3) * std::cos(1.7 * x[1]) + 0.6 * x[2];
}

// Point scalar "scalar" = Field over the grid's points (coordinates relative to `origin`,
// scaled by 1 / `size`, so the field is the same whatever the placement).
void AddField(vtkUnstructuredGrid* g, const double origin[3] = nullptr, double size = 1.0)
{
  SetPointField(g, "scalar",
    [&](const double p[3])
    {
      double x[3] = { p[0], p[1], p[2] };
      for (int k = 0; k < 3 && origin; ++k)
      {
        x[k] = (x[k] - origin[k]) / size;
      }
      return Field(x);
    });
}

vtkSmartPointer<vtkUnstructuredGrid> Box(
  int nx, int ny, int nz, const double lo[3], const double hi[3])
{
  vtkNew<vtkImageData> img;
  img->SetDimensions(nx + 1, ny + 1, nz + 1);
  img->SetOrigin(lo[0], lo[1], lo[2]);
  img->SetSpacing((hi[0] - lo[0]) / nx, (hi[1] - lo[1]) / ny, (hi[2] - lo[2]) / nz);
  return SplitToTetrahedra(img);
}

vtkSmartPointer<vtkUnstructuredGrid> Append(std::initializer_list<vtkUnstructuredGrid*> parts)
{
  vtkNew<vtkAppendFilter> app;
  app->MergePointsOff();
  for (auto* p : parts)
  {
    app->AddInputData(p);
  }
  app->Update();
  vtkSmartPointer<vtkUnstructuredGrid> g = app->GetOutput();
  return g;
}

// Poses looking down -z at the xy extent [-r, r] (the cyclic and thin scenes).
void LookDownZ(Scene& s, double r, double zTop, bool parallel)
{
  for (int k = 0; k < 2; ++k)
  {
    CameraPose p;
    const double tilt = 0.02 * k; // a second, slightly different view
    p.FocalPoint[0] = tilt;
    p.FocalPoint[1] = 0.0;
    p.FocalPoint[2] = 0.0;
    p.Position[0] = tilt;
    p.Position[1] = 0.0;
    p.Position[2] = zTop + 4.0 * r;
    p.ViewUp[0] = 0;
    p.ViewUp[1] = 1;
    p.ViewUp[2] = 0;
    p.Parallel = parallel;
    p.ParallelScale = 1.1 * r;
    p.ViewAngle = 30.0;
    p.Near = 0.5 * r;
    p.Far = zTop + 4.0 * r + 10.0 * r;
    s.Poses.push_back(p);
  }
}
}

bool BuildCyclic(Scene& s, std::string&)
{
  // Three long thin tets, each passing over the next at one crossing and under it at the
  // other (seen from +z): a visibility cycle no order can satisfy. Behind them a slab.
  const double a[3][2][2] = { { { -1.0, -0.3 }, { 1.0, -0.3 } }, { { 0.8, -0.8 }, { -0.2, 1.0 } },
    { { 0.2, 1.0 }, { -0.8, -0.8 } } };
  auto cross = [&](int i, int j, double& ti)
  {
    // Intersection parameter along rod i of rods i and j (2D lines).
    const double* p = a[i][0];
    const double dx = a[i][1][0] - p[0], dy = a[i][1][1] - p[1];
    const double* q = a[j][0];
    const double ex = a[j][1][0] - q[0], ey = a[j][1][1] - q[1];
    const double den = dx * ey - dy * ex;
    ti = ((q[0] - p[0]) * ey - (q[1] - p[1]) * ex) / den;
  };
  vtkNew<vtkUnstructuredGrid> rods;
  vtkNew<vtkPoints> pts;
  for (int i = 0; i < 3; ++i)
  {
    const int next = (i + 1) % 3, prev = (i + 2) % 3;
    double tUp, tDown;
    cross(i, next, tUp);   // rod i is above rod next here
    cross(i, prev, tDown); // and below rod prev here
    // z linear along the rod: +0.1 at tUp, -0.1 at tDown.
    auto z = [&](double t) { return -0.1 + 0.2 * (t - tDown) / (tUp - tDown); };
    const double dx = a[i][1][0] - a[i][0][0], dy = a[i][1][1] - a[i][0][1];
    const double len = std::sqrt(dx * dx + dy * dy);
    const double w = 0.04;
    const double ux = -dy / len * w, uy = dx / len * w;
    const double p0[3] = { a[i][0][0], a[i][0][1], z(0.0) };
    const double p1[3] = { a[i][1][0], a[i][1][1], z(1.0) };
    const vtkIdType base = pts->GetNumberOfPoints();
    pts->InsertNextPoint(p0[0] + ux, p0[1] + uy, p0[2]);
    pts->InsertNextPoint(p0[0] - ux, p0[1] - uy, p0[2]);
    pts->InsertNextPoint(p1[0], p1[1], p1[2] + w);
    pts->InsertNextPoint(p1[0], p1[1], p1[2] - w);
    vtkIdType ids[4] = { base, base + 1, base + 2, base + 3 };
    rods->InsertNextCell(VTK_TETRA, 4, ids);
  }
  rods->SetPoints(pts);
  const double lo[3] = { -1.0, -1.0, -0.9 }, hi[3] = { 1.0, 1.0, -0.5 };
  auto slab = Box(8, 8, 2, lo, hi);
  s.Grid = Append({ rods, slab });
  AddField(s.Grid);
  LookDownZ(s, 1.0, 0.2, false);
  return true;
}

bool BuildDisjoint(Scene& s, std::string&)
{
  const double lo1[3] = { 0, 0, 0 }, hi1[3] = { 1, 1, 1 };
  const double lo2[3] = { 0.4, 0.3, -1.6 }, hi2[3] = { 1.4, 1.3, -0.6 };
  const double lo3[3] = { -0.7, 0.5, -0.8 }, hi3[3] = { 0.2, 1.2, 0.1 };
  auto a = Box(5, 5, 5, lo1, hi1), b = Box(5, 5, 5, lo2, hi2), c = Box(4, 4, 4, lo3, hi3);
  s.Grid = Append({ a, b, c });
  AddField(s.Grid);
  s.Azimuth0 = 10.0; // roughly along z: the blocks overlap on screen
  return true;
}

bool BuildCavity(Scene& s, std::string&)
{
  // A 12^3 block with a closed internal hole (a ball of cubes removed) and a deep slot cut
  // from one side: non-convex outside and inside. Subset of a conforming split: conforming.
  const int n = 12;
  const double lo[3] = { 0, 0, 0 }, hi[3] = { 1, 1, 1 };
  auto full = Box(n, n, n, lo, hi);
  vtkNew<vtkUnstructuredGrid> g;
  g->SetPoints(full->GetPoints());
  vtkNew<vtkIdList> ids;
  for (vtkIdType c = 0; c < full->GetNumberOfCells(); ++c)
  {
    double ctr[3];
    TetCentroid(full, c, ids, ctr);
    const double dx = ctr[0] - 0.5, dy = ctr[1] - 0.5, dz = ctr[2] - 0.62;
    const bool hole = dx * dx + dy * dy + dz * dz < 0.2 * 0.2;
    const bool slot = ctr[0] > 0.42 && ctr[0] < 0.58 && ctr[1] < 0.75 && ctr[2] < 0.4;
    if (!hole && !slot)
    {
      g->InsertNextCell(VTK_TETRA, ids);
    }
  }
  s.Grid = g;
  AddField(s.Grid);
  return true;
}

bool BuildSlivers(Scene& s, std::string&)
{
  // A 10^3 grid whose layer z_3 is moved onto z_4 (exactly degenerate tets), layer z_6 to
  // 1e-7 cell sizes from z_7 (slivers) and column x_5 to 1e-4 from x_6 (needles).
  const int n = 10;
  std::vector<double> x(n + 1), z(n + 1);
  for (int i = 0; i <= n; ++i)
    x[i] = z[i] = static_cast<double>(i) / n;
  z[3] = z[4];
  z[6] = z[7] - 1e-7 / n;
  x[5] = x[6] - 1e-4 / n;
  vtkNew<vtkRectilinearGrid> rg;
  rg->SetDimensions(n + 1, n + 1, n + 1);
  vtkNew<vtkDoubleArray> xs, ys, zs;
  for (int i = 0; i <= n; ++i)
  {
    xs->InsertNextValue(x[i]);
    ys->InsertNextValue(static_cast<double>(i) / n);
    zs->InsertNextValue(z[i]);
  }
  rg->SetXCoordinates(xs);
  rg->SetYCoordinates(ys);
  rg->SetZCoordinates(zs);
  s.Grid = SplitToTetrahedra(rg);
  AddField(s.Grid);
  return true;
}

bool BuildScales(Scene& s, std::string&)
{
  // Cells from 1e-6 to ~0.2 of the mesh size (geometric spacing), 1e6 from the origin.
  const double offset = 1e6;
  std::vector<double> c;
  double h = 1e-6, x = 0.0;
  c.push_back(x);
  while (x < 1.0)
  {
    x = std::min(1.0, x + h);
    c.push_back(x);
    h *= 2.2;
  }
  vtkNew<vtkRectilinearGrid> rg;
  const int n = static_cast<int>(c.size());
  rg->SetDimensions(n, 8, n);
  vtkNew<vtkDoubleArray> xs, ys, zs;
  for (double v : c)
  {
    xs->InsertNextValue(offset + v);
    zs->InsertNextValue(offset + v);
  }
  for (int j = 0; j < 8; ++j)
    ys->InsertNextValue(offset + j / 7.0);
  rg->SetXCoordinates(xs);
  rg->SetYCoordinates(ys);
  rg->SetZCoordinates(zs);
  s.Grid = SplitToTetrahedra(rg);
  const double origin[3] = { offset, offset, offset };
  AddField(s.Grid, origin, 1.0);
  return true;
}

bool BuildGrazing(Scene& s, std::string&)
{
  s.Grid = MakeGridMesh(16);
  s.Array = "scalar";
  // Exactly along the z axis through the centre (a grid line of vertices) and along the
  // face diagonal x = y: rays run along edges and through vertices.
  for (int k = 0; k < 2; ++k)
  {
    CameraPose p;
    for (int i = 0; i < 3; ++i)
      p.FocalPoint[i] = 0.5;
    const double d = 3.5;
    p.Position[0] = k == 0 ? 0.5 : 0.5 + d / std::sqrt(2.0);
    p.Position[1] = k == 0 ? 0.5 : 0.5 + d / std::sqrt(2.0);
    p.Position[2] = k == 0 ? 0.5 + d : 0.5;
    p.ViewUp[0] = 0;
    p.ViewUp[1] = k == 0 ? 1 : 0;
    p.ViewUp[2] = k == 0 ? 0 : 1;
    p.Near = d - 1.0;
    p.Far = d + 1.0;
    s.Poses.push_back(p);
  }
  return true;
}

bool BuildInside(Scene& s, std::string& error)
{
  if (!BuildBluntFin(s, error))
  {
    return false;
  }
  double b[6];
  s.Grid->GetBounds(b);
  // From inside the flow domain, between the fin and the outer boundary, looking downstream.
  for (int k = 0; k < 2; ++k)
  {
    CameraPose p;
    p.Position[0] = b[0] + 0.35 * (b[1] - b[0]);
    p.Position[1] = b[2] + (0.55 + 0.05 * k) * (b[3] - b[2]);
    p.Position[2] = b[4] + 0.5 * (b[5] - b[4]);
    p.FocalPoint[0] = b[1];
    p.FocalPoint[1] = p.Position[1];
    p.FocalPoint[2] = p.Position[2] + 0.1 * (b[5] - b[4]) * k;
    p.ViewUp[0] = 0;
    p.ViewUp[1] = 0;
    p.ViewUp[2] = 1;
    p.ViewAngle = 60.0;
    const double diag = std::sqrt((b[1] - b[0]) * (b[1] - b[0]) + (b[3] - b[2]) * (b[3] - b[2]) +
      (b[5] - b[4]) * (b[5] - b[4]));
    p.Near = 1e-3 * diag;
    p.Far = 2.0 * diag;
    s.Poses.push_back(p);
  }
  s.Inside = true;
  return true;
}

vtkSmartPointer<vtkVolumeProperty> RampProperty(
  vtkPiecewiseFunction* pwf, double lo, double hi, double unit)
{
  vtkNew<vtkColorTransferFunction> ctf;
  ctf->AddRGBPoint(lo, 0.1, 0.3, 1.0);
  ctf->AddRGBPoint(0.5 * (lo + hi), 1.0, 1.0, 0.3);
  ctf->AddRGBPoint(hi, 1.0, 0.2, 0.1);
  auto p = vtkSmartPointer<vtkVolumeProperty>::New();
  p->SetColor(ctf);
  p->SetScalarOpacity(pwf);
  p->SetScalarOpacityUnitDistance(unit);
  p->SetInterpolationTypeToLinear();
  return p;
}

bool BuildStepTF(Scene& s, std::string&)
{
  s.Grid = MakeGridMesh(32);
  s.Array = "scalar";
  double r[2];
  s.Grid->GetPointData()->GetArray("scalar")->GetRange(r);
  const double w = r[1] - r[0];
  vtkNew<vtkPiecewiseFunction> pwf;
  pwf->AddPoint(r[0], 0.0);
  pwf->AddPoint(r[0] + 0.40 * w, 0.0);
  pwf->AddPoint(r[0] + 0.40 * w + 1e-4 * w, 0.6); // a step
  pwf->AddPoint(r[0] + 0.55 * w, 0.6);
  pwf->AddPoint(r[0] + 0.55 * w + 1e-4 * w, 0.02);
  pwf->AddPoint(r[0] + 0.700 * w, 0.02);
  pwf->AddPoint(r[0] + 0.7005 * w, 1.0); // narrow spikes
  pwf->AddPoint(r[0] + 0.701 * w, 0.02);
  pwf->AddPoint(r[0] + 0.850 * w, 0.02);
  pwf->AddPoint(r[0] + 0.8505 * w, 1.0);
  pwf->AddPoint(r[0] + 0.851 * w, 0.0);
  pwf->AddPoint(r[1], 0.0);
  s.Property = RampProperty(pwf, r[0], r[1], 0.3);
  return true;
}

bool BuildOpaque(Scene& s, std::string& e)
{
  BuildGrid16(s, e);
  double r[2];
  s.Grid->GetPointData()->GetArray("scalar")->GetRange(r);
  vtkNew<vtkPiecewiseFunction> pwf;
  pwf->AddPoint(r[0], 0.2);
  pwf->AddPoint(r[1], 1.0);
  s.Property = RampProperty(pwf, r[0], r[1], 1e-4); // alpha saturates within one tet
  return true;
}

bool BuildThin(Scene& s, std::string&)
{
  // 8 x 8 x 512 cells stretched along z, seen down z: each ray crosses > 1000 tets, each
  // adding a tiny amount (total alpha ~0.5).
  const double lo[3] = { -0.5, -0.5, -4.0 }, hi[3] = { 0.5, 0.5, 4.0 };
  s.Grid = Box(8, 8, 512, lo, hi);
  AddField(s.Grid);
  s.Array = "scalar";
  double r[2];
  s.Grid->GetPointData()->GetArray("scalar")->GetRange(r);
  vtkNew<vtkPiecewiseFunction> pwf;
  pwf->AddPoint(r[0], 0.05);
  pwf->AddPoint(r[1], 0.15);
  s.Property = RampProperty(pwf, r[0], r[1], 80.0);
  LookDownZ(s, 0.5, 4.0, true);
  return true;
}

bool BuildMixed(Scene& s, std::string&)
{
  // 4x4x3 cells: the bottom layer hexahedra, the middle wedges (two per hex), the top
  // pyramids (six per hex around an added centre point), and boundary triangles and quads.
  const int n = 4, layers = 3;
  vtkNew<vtkPoints> pts;
  auto pid = [&](int i, int j, int k)
  { return static_cast<vtkIdType>(i + (n + 1) * (j + (n + 1) * k)); };
  for (int k = 0; k <= layers; ++k)
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i <= n; ++i)
        pts->InsertNextPoint(i / double(n), j / double(n), k / double(n));
  vtkNew<vtkUnstructuredGrid> g;
  g->SetPoints(pts);
  for (int k = 0; k < layers; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
      {
        vtkIdType h[8] = { pid(i, j, k), pid(i + 1, j, k), pid(i + 1, j + 1, k), pid(i, j + 1, k),
          pid(i, j, k + 1), pid(i + 1, j, k + 1), pid(i + 1, j + 1, k + 1), pid(i, j + 1, k + 1) };
        if (k == 0)
        {
          g->InsertNextCell(VTK_HEXAHEDRON, 8, h);
        }
        else if (k == 1)
        {
          vtkIdType w1[6] = { h[0], h[1], h[2], h[4], h[5], h[6] };
          vtkIdType w2[6] = { h[0], h[2], h[3], h[4], h[6], h[7] };
          g->InsertNextCell(VTK_WEDGE, 6, w1);
          g->InsertNextCell(VTK_WEDGE, 6, w2);
        }
        else
        {
          const vtkIdType c = pts->InsertNextPoint((i + 0.5) / n, (j + 0.5) / n, (k + 0.5) / n);
          const int faces[6][4] = { { 0, 3, 2, 1 }, { 4, 5, 6, 7 }, { 0, 1, 5, 4 }, { 1, 2, 6, 5 },
            { 2, 3, 7, 6 }, { 3, 0, 4, 7 } };
          for (const auto& f : faces)
          {
            vtkIdType p[5] = { h[f[0]], h[f[1]], h[f[2]], h[f[3]], c };
            g->InsertNextCell(VTK_PYRAMID, 5, p);
          }
        }
      }
  for (int i = 0; i < n; ++i)
  {
    vtkIdType tri[3] = { pid(i, 0, 0), pid(i + 1, 0, 0), pid(i, 0, 1) };
    g->InsertNextCell(VTK_TRIANGLE, 3, tri);
    vtkIdType quad[4] = { pid(i, n, 0), pid(i + 1, n, 0), pid(i + 1, n, 1), pid(i, n, 1) };
    g->InsertNextCell(VTK_QUAD, 4, quad);
  }
  s.Grid = g;
  AddField(s.Grid);
  return true;
}

bool BuildNaNScalars(Scene& s, std::string& e)
{
  BuildGrid16(s, e);
  auto* a = vtkDoubleArray::SafeDownCast(s.Grid->GetPointData()->GetArray("scalar"));
  std::mt19937 rng(7);
  std::uniform_int_distribution<vtkIdType> pick(0, a->GetNumberOfTuples() - 1);
  for (int i = 0; i < a->GetNumberOfTuples() / 50; ++i)
  {
    a->SetValue(pick(rng), std::nan(""));
  }
  double lo = 1e300, hi = -1e300;
  for (vtkIdType i = 0; i < a->GetNumberOfTuples(); ++i)
  {
    const double v = a->GetValue(i);
    if (std::isfinite(v))
    {
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
  }
  s.Property = MakeRecipeProperty(lo, hi, 0.5 * std::sqrt(3.0) / 2.0);
  return true;
}

} // namespace tv
