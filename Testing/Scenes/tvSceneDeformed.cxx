// SPDX-License-Identifier: BSD-3-Clause
// The deformed-FEA scenes of the stability suite: what a crash or forming simulation hands
// over. Hexahedral meshes (split into tets by vtkTetraMesh's mixed-cell path) whose nodes
// moved until elements folded (inverted and overlapping tets, faces whose two tets lie on
// the same side), a crumpled one-element-thick shell pressed into a second part that shares
// no points with it, and a stack of thin separate plates (more boundary layers per ray than
// the ray caster's MaxLayers).
#include "tvSceneBuilders.h"

#include "vtkCellType.h"
#include "vtkColorTransferFunction.h"
#include "vtkDoubleArray.h"
#include "vtkNew.h"
#include "vtkPiecewiseFunction.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkUnstructuredGrid.h"
#include "vtkVolumeProperty.h"

#include <cmath>
#include <functional>
#include <random>

namespace tv
{
namespace
{
// A block of nx * ny * nz hexahedra (VTK_HEXAHEDRON cells) over the unit parameter cube,
// each node placed by `place` (parameter u, v, w in [0, 1] -> position). Points appended to
// `pts`, cells to `g`; the point scalar "scalar" is a smooth field of the parameters (a
// nodal result: it moves with the nodes).
void AddHexBlock(vtkUnstructuredGrid* g, vtkPoints* pts, vtkDoubleArray* f, int nx, int ny, int nz,
  const std::function<void(double, double, double, double[3])>& place, double fieldOffset)
{
  const vtkIdType base = pts->GetNumberOfPoints();
  auto pid = [&](int i, int j, int k)
  { return base + i + (nx + 1) * (j + (ny + 1) * static_cast<vtkIdType>(k)); };
  for (int k = 0; k <= nz; ++k)
    for (int j = 0; j <= ny; ++j)
      for (int i = 0; i <= nx; ++i)
      {
        const double u = double(i) / nx, v = double(j) / ny, w = nz ? double(k) / nz : 0.0;
        double x[3];
        place(u, v, w, x);
        pts->InsertNextPoint(x);
        f->InsertNextValue(fieldOffset + std::sin(3.1 * u + 0.4) * std::cos(2.3 * v) + 0.5 * w);
      }
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i)
      {
        vtkIdType h[8] = { pid(i, j, k), pid(i + 1, j, k), pid(i + 1, j + 1, k), pid(i, j + 1, k),
          pid(i, j, k + 1), pid(i + 1, j, k + 1), pid(i + 1, j + 1, k + 1), pid(i, j + 1, k + 1) };
        g->InsertNextCell(VTK_HEXAHEDRON, 8, h);
      }
}

vtkSmartPointer<vtkUnstructuredGrid> NewGrid(vtkPoints* pts, vtkDoubleArray* f)
{
  auto g = vtkSmartPointer<vtkUnstructuredGrid>::New();
  g->SetPoints(pts);
  f->SetName("scalar");
  g->GetPointData()->SetScalars(f);
  return g;
}

// A smooth TF for the deformed scenes: they test geometry, so opacity varies gently
// (no spike), and stays low enough that every overlapping layer shows.
vtkSmartPointer<vtkVolumeProperty> SoftProperty(vtkDataArray* f, double opacity, double unit)
{
  double r[2];
  f->GetRange(r);
  vtkNew<vtkPiecewiseFunction> pwf;
  pwf->AddPoint(r[0], 0.3 * opacity);
  pwf->AddPoint(0.5 * (r[0] + r[1]), opacity);
  pwf->AddPoint(r[1], 0.6 * opacity);
  return RampProperty(pwf, r[0], r[1], unit);
}

/// A deformed scene's grid, its view (azimuth and elevation of pose 0, degrees) and its soft TF.
bool Finish(Scene& s, vtkUnstructuredGrid* g, vtkDataArray* f, double azimuth, double elevation,
  double opacity, double unit)
{
  s.Grid = g;
  s.Azimuth0 = azimuth;
  s.Elevation = elevation;
  s.Property = SoftProperty(f, opacity, unit);
  return true;
}
}

bool BuildTangled(Scene& s, std::string&)
{
  // 10 x 10 x 4 hexahedra over [0,1]^2 x [0,0.4]; every interior node displaced by a seeded
  // random vector of up to 0.9 cell sizes, and a band of nodes pushed across their
  // neighbours (a fold): inverted tets, and tets overlapping their neighbours.
  const int nx = 10, ny = 10, nz = 4;
  std::mt19937 rng(20240611);
  std::uniform_real_distribution<double> jitter(-0.45, 0.45);
  const double h = 1.0 / nx;
  vtkNew<vtkPoints> pts;
  vtkNew<vtkDoubleArray> f;
  auto g = NewGrid(pts, f);
  AddHexBlock(
    g, pts, f, nx, ny, nz,
    [&](double u, double v, double w, double x[3])
    {
      x[0] = u;
      x[1] = v;
      x[2] = 0.4 * w;
      const bool interior = u > 0 && u < 1 && v > 0 && v < 1 && w > 0 && w < 1;
      if (interior)
      {
        x[0] += jitter(rng) * h * 2.0;
        x[1] += jitter(rng) * h * 2.0;
        x[2] += jitter(rng) * h;
      }
      // The fold: the column of nodes at u = 0.5 is pushed 1.6 cells along +x (across the
      // next column), more at mid-height.
      if (std::fabs(u - 0.5) < 1e-9 && v > 0 && v < 1)
      {
        x[0] += 1.6 * h * std::sin(M_PI * (0.25 + 0.5 * w));
      }
    },
    0.0);
  return Finish(s, g, f, 25.0, 35.0, 0.5, 0.4);
}

bool BuildCrumpled(Scene& s, std::string&)
{
  // A one-element-thick curved shell (48 x 12 hexahedra, thickness 0.03) crumpled along its
  // length: the midsurface is folded back on itself (x(u) not monotone), so neighbouring
  // elements overlap and the inner side of each fold is inverted. It is pressed into a
  // second part (a 6 x 6 x 2 block) that shares no points with it and that it penetrates.
  const int nu = 48, nv = 12;
  const double thick = 0.03;
  vtkNew<vtkPoints> pts;
  vtkNew<vtkDoubleArray> f;
  auto g = NewGrid(pts, f);
  auto mid = [](double u, double v, double m[3], double n[3])
  {
    // Crumple: x = u + a sin(k u) with a k > 1 folds the sheet back on itself.
    const double k = 6.0 * M_PI, a = 0.07;
    const double x = -0.5 + u + a * std::sin(k * u);
    const double y = -0.3 + 0.6 * v;
    const double z = 0.15 * std::cos(M_PI * (u - 0.5)) + 0.04 * std::sin(k * u + 1.0) +
      0.05 * std::sin(2.0 * M_PI * v) * u;
    m[0] = x;
    m[1] = y;
    m[2] = z;
    // Normal of the folded surface (approximate: the crumple's slope in x-z).
    const double dx = 1.0 + a * k * std::cos(k * u), dz = 0.04 * k * std::cos(k * u + 1.0);
    const double l = std::sqrt(dx * dx + dz * dz);
    n[0] = -dz / l;
    n[1] = 0.0;
    n[2] = dx / l;
  };
  AddHexBlock(
    g, pts, f, nu, nv, 1,
    [&](double u, double v, double w, double x[3])
    {
      double m[3], n[3];
      mid(u, v, m, n);
      const double o = (w - 0.5) * thick;
      for (int k = 0; k < 3; ++k)
        x[k] = m[k] + o * n[k];
    },
    0.0);
  // The second part: below the shell's middle, its top 0.01 above the shell's lowest point
  // there, so the two interpenetrate without sharing points.
  AddHexBlock(
    g, pts, f, 6, 6, 2,
    [&](double u, double v, double w, double x[3])
    {
      x[0] = -0.2 + 0.4 * u;
      x[1] = -0.25 + 0.5 * v;
      x[2] = -0.10 + 0.25 * w;
    },
    0.3);
  return Finish(s, g, f, 20.0, 30.0, 0.6, 0.05);
}

bool BuildLayers100(Scene& s, std::string&)
{
  // 100 separate thin plates (3 x 3 x 1 hexahedra each, 0.004 thick, 0.006 apart) stacked
  // along z and seen down z: every ray through the stack crosses 100 boundary layers.
  const int plates = 100;
  vtkNew<vtkPoints> pts;
  vtkNew<vtkDoubleArray> f;
  auto g = NewGrid(pts, f);
  for (int p = 0; p < plates; ++p)
  {
    const double z0 = -0.5 + 0.01 * p;
    const double shift = 0.02 * std::sin(0.7 * p); // not exactly aligned edges
    AddHexBlock(
      g, pts, f, 3, 3, 1,
      [&](double u, double v, double w, double x[3])
      {
        x[0] = -0.4 + 0.8 * u + shift;
        x[1] = -0.4 + 0.8 * v - shift;
        x[2] = z0 + 0.004 * w;
      },
      0.01 * p);
  }
  s.Grid = g;
  // About 0.011 opacity per plate: ~0.65 after the stack, so no ray stops early.
  s.Property = SoftProperty(f, 0.4, 0.13);
  // Down z, a slight tilt so that rays cross the plates at different (x, y).
  for (int k = 0; k < 2; ++k)
  {
    CameraPose pose = LookAt({ 0.15 + 0.1 * k, 0.1, 3.0 }, { 0.0, 0.0, 0.0 }, 2.0, 4.0);
    pose.ViewAngle = 22.0;
    s.Poses.push_back(pose);
  }
  return true;
}

} // namespace tv
