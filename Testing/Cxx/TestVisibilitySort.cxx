// SPDX-License-Identifier: BSD-3-Clause
// Visibility sorts: MPVO, MPVONC, XMPVO against the brute-force order checker;
// cycles; caching and batches; VTK's projected tetrahedra mapper with our sort.
#include "tvScenes.h"
#include "tvVisibilityOrderChecker.h"
#include "vtkMPVOVisibilitySort.h"
#include "vtkXMPVOVisibilitySort.h"

#include "vtkCallbackCommand.h"
#include "vtkCamera.h"
#include "vtkCellCenterDepthSort.h"
#include "vtkCellType.h"
#include "vtkDoubleArray.h"
#include "vtkIdList.h"
#include "vtkIdTypeArray.h"
#include "vtkImageData.h"
#include "vtkMatrix4x4.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkProjectedTetrahedraMapper.h"
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkUnsignedCharArray.h"
#include "vtkUnstructuredGrid.h"
#include "vtkVolume.h"
#include "vtkVolumeProperty.h"
#include "vtkWindowToImageFilter.h"

#include "vtkAutoInit.h"
VTK_MODULE_INIT(vtkRenderingOpenGL2);
VTK_MODULE_INIT(vtkRenderingVolumeOpenGL2);

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <set>

namespace
{
// Counts the error / warning events of an object.
struct EventCounter
{
  int Errors = 0;
  int Warnings = 0;
  vtkNew<vtkCallbackCommand> Command;
  void Watch(vtkObject* o)
  {
    this->Command->SetClientData(this);
    this->Command->SetCallback(
      [](vtkObject*, unsigned long event, void* cd, void*)
      {
        auto* self = static_cast<EventCounter*>(cd);
        (event == vtkCommand::ErrorEvent ? self->Errors : self->Warnings)++;
      });
    o->AddObserver(vtkCommand::ErrorEvent, this->Command);
    o->AddObserver(vtkCommand::WarningEvent, this->Command);
  }
};

using Map = std::function<void(double x[3])>;

// Give `g`, when it has no points yet, empty points, an empty point array "scalar" as its
// scalars and room for `cells` cells.
void StartGrid(vtkUnstructuredGrid* g, vtkIdType cells)
{
  if (g->GetPoints())
  {
    return;
  }
  vtkNew<vtkPoints> pts;
  g->SetPoints(pts);
  vtkNew<vtkDoubleArray> s;
  s->SetName("scalar");
  g->GetPointData()->SetScalars(s);
  g->Allocate(cells);
}

// Append the tets of b to a (no point merging), b's cells after a's.
void Append(vtkUnstructuredGrid* a, vtkUnstructuredGrid* b, const Map& map = nullptr,
  const std::function<bool(const double c[3])>& keep = nullptr)
{
  StartGrid(a, 1024);
  auto* s = vtkDoubleArray::SafeDownCast(a->GetPointData()->GetScalars());
  const vtkIdType base = a->GetNumberOfPoints();
  for (vtkIdType p = 0; p < b->GetNumberOfPoints(); ++p)
  {
    double x[3];
    b->GetPoint(p, x);
    const double orig[3] = { x[0], x[1], x[2] };
    if (map)
    {
      map(x);
    }
    a->GetPoints()->InsertNextPoint(x);
    s->InsertNextValue(orig[0] + 2.0 * orig[1] + 3.0 * orig[2]);
  }
  vtkNew<vtkIdList> ids;
  for (vtkIdType c = 0; c < b->GetNumberOfCells(); ++c)
  {
    double cen[3];
    tv::TetCentroid(b, c, ids, cen);
    if (keep && !keep(cen))
    {
      continue;
    }
    vtkIdType q[4];
    for (int k = 0; k < 4; ++k)
    {
      q[k] = ids->GetId(k) + base;
    }
    a->InsertNextCell(VTK_TETRA, 4, q);
  }
}

// One tet from 4 points, oriented positively.
void AddTet(vtkUnstructuredGrid* g, const double (*p)[3])
{
  StartGrid(g, 16);
  const double u[3] = { p[1][0] - p[0][0], p[1][1] - p[0][1], p[1][2] - p[0][2] };
  const double v[3] = { p[2][0] - p[0][0], p[2][1] - p[0][1], p[2][2] - p[0][2] };
  const double w[3] = { p[3][0] - p[0][0], p[3][1] - p[0][1], p[3][2] - p[0][2] };
  const double vol = u[0] * (v[1] * w[2] - v[2] * w[1]) - u[1] * (v[0] * w[2] - v[2] * w[0]) +
    u[2] * (v[0] * w[1] - v[1] * w[0]);
  vtkIdType ids[4];
  for (int k = 0; k < 4; ++k)
  {
    ids[k] = g->GetPoints()->InsertNextPoint(p[k]);
    vtkDoubleArray::SafeDownCast(g->GetPointData()->GetScalars())->InsertNextValue(k);
  }
  if (vol < 0)
  {
    std::swap(ids[1], ids[2]);
  }
  g->InsertNextCell(VTK_TETRA, 4, ids);
}

void SetCamera(
  vtkCamera* c, double ex, double ey, double ez, double fx, double fy, double fz, bool parallel)
{
  c->SetPosition(ex, ey, ez);
  c->SetFocalPoint(fx, fy, fz);
  c->SetViewUp(0, 1, 0);
  if (std::fabs(ex - fx) < 1e-9 && std::fabs(ez - fz) < 1e-9)
  {
    c->SetViewUp(0, 0, 1);
  }
  c->SetParallelProjection(parallel ? 1 : 0);
  c->OrthogonalizeViewUp();
}

// A perspective camera at (2.5, 1.7, 3.1) looking at the unit block's centre.
vtkSmartPointer<vtkCamera> CornerCamera()
{
  vtkNew<vtkCamera> cam;
  SetCamera(cam, 2.5, 1.7, 3.1, 0.5, 0.5, 0.5, false);
  return cam.Get();
}

// `sort` orders `grid`'s cells for `camera`.
void Watch(vtkVisibilitySort* sort, vtkUnstructuredGrid* grid, vtkCamera* camera)
{
  sort->SetInput(grid);
  sort->SetCamera(camera);
}

// `checker` checks orders of `grid` (in world space by `model`, when given) seen by `camera`.
void Watch(tv::VisibilityOrderChecker& checker, vtkUnstructuredGrid* grid, vtkCamera* camera,
  vtkMatrix4x4* model = nullptr)
{
  checker.SetGrid(grid, model);
  checker.SetCamera(camera);
}

// The order a vtkVisibilitySort hands out, through its batches.
std::vector<vtkIdType> Drain(vtkVisibilitySort* sort, int* largestBatch = nullptr)
{
  std::vector<vtkIdType> order;
  sort->InitTraversal();
  int largest = 0;
  while (vtkIdTypeArray* a = sort->GetNextCells())
  {
    largest = std::max<int>(largest, static_cast<int>(a->GetNumberOfTuples()));
    for (vtkIdType i = 0; i < a->GetNumberOfTuples(); ++i)
    {
      order.push_back(a->GetValue(i));
    }
  }
  if (largestBatch)
  {
    *largestBatch = largest;
  }
  return order;
}

// Violations of `sort`'s order on `grid` seen by `camera` (both directions agree).
tv::OrderCheck CheckSort(vtkVisibilitySort* sort, vtkUnstructuredGrid* grid, vtkCamera* camera)
{
  tv::VisibilityOrderChecker checker;
  Watch(checker, grid, camera);
  Watch(sort, grid, camera);
  sort->SetDirectionToBackToFront();
  tv::OrderCheck btf = checker.Check(Drain(sort), true);
  sort->SetDirectionToFrontToBack();
  tv::OrderCheck ftb = checker.Check(Drain(sort), false);
  if (vtkMPVOVisibilitySort::SafeDownCast(sort))
  {
    // Our sorts hand out one order, either way round.
    EXPECT_EQ(btf.Violations, ftb.Violations) << sort->GetClassName();
  }
  EXPECT_EQ(ftb.Missing + ftb.Duplicates, 0);
  sort->SetDirectionToBackToFront();
  return btf;
}

struct View
{
  double Eye[3];
  bool Parallel;
};

vtkSmartPointer<vtkUnstructuredGrid> Block(
  int n, double x0, double y0, double z0, double size, double depth = 0.0)
{
  auto g = vtkSmartPointer<vtkUnstructuredGrid>::New();
  Append(g, tv::MakeGridMesh(n),
    [=](double x[3])
    {
      x[0] = x0 + size * x[0];
      x[1] = y0 + size * x[1];
      x[2] = z0 + (depth > 0.0 ? depth : size) * x[2];
    });
  return g;
}
} // namespace

TEST(VisibilitySort, CheckerCountsEveryPairOfAReversedOrder)
{
  auto grid = Block(4, 0, 0, 0, 1);
  vtkSmartPointer<vtkCamera> cam = CornerCamera();
  vtkNew<vtkMPVOVisibilitySort> sort;
  Watch(sort, grid, cam);
  std::vector<vtkIdType> order = Drain(sort);
  tv::VisibilityOrderChecker checker;
  Watch(checker, grid, cam);
  tv::OrderCheck good = checker.Check(order, true);
  ASSERT_TRUE(good.Checked);
  EXPECT_GT(good.OverlappingPairs, 2 * grid->GetNumberOfCells());
  EXPECT_EQ(good.Violations, 0);
  // The same order read the other way round breaks every overlapping pair.
  tv::OrderCheck bad = checker.Check(order, false);
  EXPECT_EQ(bad.Violations, bad.OverlappingPairs);
  order.pop_back();
  order.push_back(order.front());
  tv::OrderCheck broken = checker.Check(order, true);
  EXPECT_EQ(broken.Missing, 1);
  EXPECT_EQ(broken.Duplicates, 1);
}

TEST(VisibilitySort, ConvexGridMPVOIsExact)
{
  auto grid = Block(6, 0, 0, 0, 1); // 1296 tets
  const View views[] = { { { 2.5, 1.7, 3.1 }, false }, { { -1.5, 0.3, -2.0 }, false },
    { { 0.5, 0.5, 3.0 }, false }, { { 0.9, -2.2, 0.2 }, false }, { { 1.2, 2.0, 0.8 }, false },
    { { 2.0, 1.0, 3.0 }, true }, { { -3.0, -1.0, 0.5 }, true }, { { 0.5, 0.5, -3.0 }, true } };
  vtkNew<vtkMPVOVisibilitySort> mpvo;
  mpvo->SetMaxCellsReturned(100);
  vtkNew<vtkCellCenterDepthSort> center;
  int64_t centerViolations = 0;
  for (const View& v : views)
  {
    vtkNew<vtkCamera> cam;
    SetCamera(cam, v.Eye[0], v.Eye[1], v.Eye[2], 0.5, 0.5, 0.5, v.Parallel);
    tv::OrderCheck r = CheckSort(mpvo, grid, cam);
    ASSERT_TRUE(r.Checked);
    EXPECT_GT(r.OverlappingPairs, 0);
    EXPECT_EQ(r.Violations, 0) << "eye " << v.Eye[0] << " " << v.Eye[1] << " " << v.Eye[2]
                               << (v.Parallel ? " parallel" : " perspective");
    EXPECT_EQ(r.Missing + r.Duplicates, 0);
    EXPECT_TRUE(mpvo->GetMeshIsConvex());
    EXPECT_FALSE(mpvo->GetUsedNonConvexSeeding());
    EXPECT_EQ(mpvo->GetNumberOfCyclesFound(), 0);
    centerViolations += CheckSort(center, grid, cam).Violations;
  }
  std::cout << "vtkCellCenterDepthSort violations on the same views: " << centerViolations << "\n";
  int largest = 0;
  mpvo->SetMaxCellsReturned(100);
  Drain(mpvo, &largest);
  EXPECT_EQ(largest, 100);
}

TEST(VisibilitySort, TwoBlocksNeedBoundaryConstraints)
{
  // The front block's cells come first in the grid, so MPVO (sources in cell order)
  // emits it before the block behind it.
  auto grid = Block(3, 0.2, 0.1, 2.0, 1.0);
  Append(grid, Block(3, 0, 0, 0, 1.0));
  vtkNew<vtkCamera> cam;
  SetCamera(cam, 0.6, 0.5, 6.0, 0.5, 0.5, 0.5, false);
  vtkNew<vtkMPVOVisibilitySort> mpvo;
  mpvo->SetNonConvexOff();
  tv::OrderCheck plain = CheckSort(mpvo, grid, cam);
  EXPECT_FALSE(mpvo->GetMeshIsConvex());
  EXPECT_GT(plain.Violations, 0) << "MPVO cannot order unconnected pieces";
  vtkNew<vtkMPVOVisibilitySort> nc; // automatic: MPVONC, the mesh is not convex
  tv::OrderCheck seeded = CheckSort(nc, grid, cam);
  EXPECT_TRUE(nc->GetUsedNonConvexSeeding());
  vtkNew<vtkXMPVOVisibilitySort> x;
  tv::OrderCheck exact = CheckSort(x, grid, cam);
  EXPECT_EQ(exact.Violations, 0);
  EXPECT_GT(x->GetNumberOfBoundaryConstraints(), 0);
  std::cout << "two blocks: MPVO " << plain.Violations << ", MPVONC " << seeded.Violations
            << ", XMPVO " << exact.Violations << " violations of " << exact.OverlappingPairs
            << " pairs\n";
  // Parallel, from the side where the blocks overlap partly.
  SetCamera(cam, 3.0, 2.0, 5.0, 0.5, 0.5, 1.0, true);
  EXPECT_EQ(CheckSort(x, grid, cam).Violations, 0);
}

TEST(VisibilitySort, MPVONCFailsOnSlantedFace)
{
  // Williams' heuristic orders pieces by the depth of their boundary faces' centroids.
  // A long tet reaching far away covers, near its base, a small tet behind it: its
  // back faces' centroids are far, so MPVONC puts it first, wrongly.
  auto grid = vtkSmartPointer<vtkUnstructuredGrid>::New();
  const double spike[4][3] = { { 0, 0, 0 }, { 1, 0, 0 }, { 0, 1, 0 }, { 5, 5, -10 } };
  const double small[4][3] = { { 0.25, 0.25, -1.0 }, { 0.4, 0.25, -1.0 }, { 0.25, 0.4, -1.0 },
    { 0.3, 0.3, -1.2 } };
  AddTet(grid, spike);
  AddTet(grid, small);
  vtkNew<vtkCamera> cam;
  SetCamera(cam, 0.3, 0.3, 10.0, 0.3, 0.3, 0.0, true);
  vtkNew<vtkMPVOVisibilitySort> nc;
  nc->SetNonConvexOn();
  tv::OrderCheck r = CheckSort(nc, grid, cam);
  EXPECT_EQ(r.OverlappingPairs, 1);
  EXPECT_EQ(r.Violations, 1) << "MPVONC's known failure";
  vtkNew<vtkXMPVOVisibilitySort> x;
  EXPECT_EQ(CheckSort(x, grid, cam).Violations, 0);
}

TEST(VisibilitySort, NonConvexShapesXMPVOIsExact)
{
  // A U (cubes removed from a grid), a ring (a square torus) and a curved C
  // (a grid bent through 300 degrees about the y axis).
  auto u = vtkSmartPointer<vtkUnstructuredGrid>::New();
  Append(u, tv::MakeGridMesh(6), nullptr,
    [](const double c[3]) { return !(c[0] > 1.0 / 3 && c[0] < 2.0 / 3 && c[1] > 1.0 / 3); });
  auto ring = vtkSmartPointer<vtkUnstructuredGrid>::New();
  Append(ring, tv::MakeGridMesh(6), nullptr,
    [](const double c[3])
    { return !(c[0] > 1.0 / 3 && c[0] < 2.0 / 3 && c[1] > 1.0 / 3 && c[1] < 2.0 / 3); });
  auto bent = vtkSmartPointer<vtkUnstructuredGrid>::New();
  Append(
    bent, Block(10, 0, 0, 0, 1),
    [](double x[3])
    {
      const double a = x[0] * 300.0 * M_PI / 180.0, r = 1.0 + 0.5 * x[2];
      x[0] = r * std::cos(a) - 0.5;
      x[2] = r * std::sin(a);
      x[1] = 0.4 * x[1];
    },
    [](const double c[3]) { return c[1] < 0.3; });
  struct Case
  {
    const char* Name;
    vtkUnstructuredGrid* Grid;
  };
  const Case cases[] = { { "U", u }, { "ring", ring }, { "bent", bent } };
  const View views[] = { { { 0.5, 3.0, 1.2 }, false }, { { 3.0, 0.5, 0.5 }, false },
    { { 2.0, 1.5, -2.5 }, false }, { { 0.4, 0.6, 4.0 }, true }, { { -2.0, 2.0, 1.0 }, true },
    { { 0.6, 0.55, 2.5 }, false } };
  int64_t ncViolations = 0;
  for (const Case& c : cases)
  {
    vtkNew<vtkXMPVOVisibilitySort> x;
    vtkNew<vtkMPVOVisibilitySort> nc;
    for (const View& v : views)
    {
      vtkNew<vtkCamera> cam;
      SetCamera(cam, v.Eye[0], v.Eye[1], v.Eye[2], 0.5, 0.4, 0.5, v.Parallel);
      tv::OrderCheck r = CheckSort(x, c.Grid, cam);
      ASSERT_TRUE(r.Checked);
      EXPECT_FALSE(x->GetMeshIsConvex()) << c.Name;
      EXPECT_EQ(r.Violations, 0) << c.Name << " eye " << v.Eye[0] << " " << v.Eye[1] << " "
                                 << v.Eye[2];
      EXPECT_EQ(r.Unresolved, 0);
      EXPECT_EQ(x->GetNumberOfCyclesFound(), 0);
      const int64_t n = CheckSort(nc, c.Grid, cam).Violations;
      ncViolations += n;
      std::cout << c.Name << (v.Parallel ? " parallel" : " perspective") << ": XMPVO "
                << r.Violations << " / MPVONC " << n << " violations of " << r.OverlappingPairs
                << " pairs\n";
    }
  }
  std::cout << "MPVONC, all these views: " << ncViolations << " violations\n";
}

namespace
{
// Newell's three interlocking sticks: each over the next, under the previous.
vtkSmartPointer<vtkUnstructuredGrid> CyclicSticks(bool withBlocks)
{
  auto grid = vtkSmartPointer<vtkUnstructuredGrid>::New();
  if (withBlocks)
  {
    Append(grid, Block(3, -2.5, -2.5, -5.0, 5.0, 2.0)); // behind
  }
  const double V[3][2] = { { 0.0, 2.0 }, { -1.732, -1.0 }, { 1.732, -1.0 } }; // AB, BC, CA
  // stick k runs from vertex (k+2)%3 (low, z = -1) to vertex k (high, z = +1).
  const int from[3] = { 2, 0, 1 }, to[3] = { 0, 1, 2 };
  for (int k = 0; k < 3; ++k)
  {
    const double* p = V[from[k]];
    const double* q = V[to[k]];
    const double e = 0.25; // extension past the crossings, as a fraction
    double P[3] = { p[0] - e * (q[0] - p[0]), p[1] - e * (q[1] - p[1]), -1.0 - 2.0 * e };
    double Q[3] = { q[0] + e * (q[0] - p[0]), q[1] + e * (q[1] - p[1]), 1.0 + 2.0 * e };
    double d[3] = { Q[0] - P[0], Q[1] - P[1], Q[2] - P[2] };
    const double len = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    double side[3] = { -d[1], d[0], 0.0 };
    const double sl = std::sqrt(side[0] * side[0] + side[1] * side[1]);
    double up[3] = { d[1] * side[2] - d[2] * side[1], d[2] * side[0] - d[0] * side[2],
      d[0] * side[1] - d[1] * side[0] };
    const double ul = std::sqrt(up[0] * up[0] + up[1] * up[1] + up[2] * up[2]);
    const double h = 0.3;
    double pts[4][3];
    for (int i = 0; i < 3; ++i)
    {
      pts[0][i] = P[i] + h * side[i] / sl;
      pts[1][i] = P[i] - h * side[i] / sl;
      pts[2][i] = Q[i] + 0.5 * h * up[i] / ul;
      pts[3][i] = Q[i] - 0.5 * h * up[i] / ul;
    }
    (void)len;
    AddTet(grid, pts);
  }
  if (withBlocks)
  {
    Append(grid, Block(2, -0.6, -0.6, 4.0, 1.2)); // in front
  }
  return grid;
}
} // namespace

TEST(VisibilitySort, CycleIsDetectedWarnedOnceAndBroken)
{
  auto grid = CyclicSticks(true);
  vtkNew<vtkXMPVOVisibilitySort> x;
  EventCounter events;
  events.Watch(x);
  const View views[] = { { { 0.3, 0.2, 20.0 }, false }, { { -0.2, 0.1, 15.0 }, true },
    { { 0.5, -0.4, 25.0 }, false } };
  for (const View& v : views)
  {
    vtkNew<vtkCamera> cam;
    SetCamera(cam, v.Eye[0], v.Eye[1], v.Eye[2], 0, 0, 0, v.Parallel);
    tv::OrderCheck r = CheckSort(x, grid, cam);
    ASSERT_TRUE(r.Checked);
    EXPECT_EQ(r.Missing + r.Duplicates, 0);
    EXPECT_EQ(static_cast<vtkIdType>(x->GetOrder().size()), grid->GetNumberOfCells());
    EXPECT_EQ(x->GetNumberOfCyclesFound(), 1);
    EXPECT_EQ(x->GetNumberOfCellsInCycles(), 3);
    EXPECT_EQ(x->GetNumberOfCycleBreaks(), 1);
    // A three-cycle costs one pair, no more.
    EXPECT_EQ(r.Violations, 1);
    // The sticks alone: the checker sees the three pairs of the cycle.
    auto sticks = CyclicSticks(false);
    tv::VisibilityOrderChecker alone;
    Watch(alone, sticks, cam);
    EXPECT_EQ(alone.Check({ 0, 1, 2 }, true).OverlappingPairs, 3);
    int64_t best = 10;
    const std::vector<vtkIdType> perms[] = { { 0, 1, 2 }, { 0, 2, 1 }, { 1, 0, 2 }, { 1, 2, 0 },
      { 2, 0, 1 }, { 2, 1, 0 } };
    for (const auto& p : perms)
    {
      best = std::min(best, alone.Check(p, true).Violations);
    }
    EXPECT_EQ(best, 1) << "no order of a cycle is free of violations";
  }
  EXPECT_EQ(events.Warnings, 1) << "the cycle is reported once";
  EXPECT_EQ(events.Errors, 0);
}

TEST(VisibilitySort, CachesTheOrderAndRebuildsOnChange)
{
  auto grid = Block(4, 0, 0, 0, 1);
  vtkSmartPointer<vtkCamera> cam = CornerCamera();
  vtkNew<vtkMPVOVisibilitySort> sort;
  Watch(sort, grid, cam);
  sort->SetMaxCellsReturned(7);
  int largest = 0;
  std::vector<vtkIdType> a = Drain(sort, &largest);
  EXPECT_EQ(largest, 7);
  EXPECT_EQ(a, sort->GetOrder());
  EXPECT_EQ(sort->GetNumberOfSorts(), 1);
  Drain(sort);
  EXPECT_EQ(sort->GetNumberOfSorts(), 1) << "same camera, same mesh: no re-sort";
  cam->Roll(30.0); // the rays do not change
  Drain(sort);
  EXPECT_EQ(sort->GetNumberOfSorts(), 1);
  cam->Azimuth(40.0);
  Drain(sort);
  EXPECT_EQ(sort->GetNumberOfSorts(), 2);
  sort->SetDirectionToFrontToBack();
  std::vector<vtkIdType> b = Drain(sort);
  EXPECT_EQ(sort->GetNumberOfSorts(), 2) << "the direction only reverses the order";
  EXPECT_EQ(std::vector<vtkIdType>(b.rbegin(), b.rend()), sort->GetOrder());
  // Move the mesh: rebuilt, and still exact.
  for (vtkIdType p = 0; p < grid->GetNumberOfPoints(); ++p)
  {
    double x[3];
    grid->GetPoint(p, x);
    grid->GetPoints()->SetPoint(p, x[0] * 2.0, x[1], x[2]);
  }
  grid->GetPoints()->Modified();
  tv::OrderCheck r = CheckSort(sort, grid, cam);
  EXPECT_EQ(sort->GetNumberOfSorts(), 3);
  EXPECT_EQ(r.Violations, 0);
}

TEST(VisibilitySort, ModelTransformIsHonoured)
{
  auto grid = Block(4, 0, 0, 0, 1);
  vtkNew<vtkMatrix4x4> m;
  m->SetElement(0, 0, 0.0);
  m->SetElement(0, 1, -2.0); // x' = -2 y + 3, y' = x, z' = z
  m->SetElement(1, 0, 1.0);
  m->SetElement(1, 1, 0.0);
  m->SetElement(0, 3, 3.0);
  vtkNew<vtkCamera> cam;
  SetCamera(cam, 5.0, 3.0, 4.0, 2.0, 0.5, 0.5, false);
  vtkNew<vtkMPVOVisibilitySort> sort;
  Watch(sort, grid, cam);
  sort->SetModelTransform(m);
  tv::VisibilityOrderChecker checker;
  Watch(checker, grid, cam, m);
  tv::OrderCheck r = checker.Check(Drain(sort), true);
  EXPECT_GT(r.OverlappingPairs, 0);
  EXPECT_EQ(r.Violations, 0);
  tv::VisibilityOrderChecker untransformed;
  Watch(untransformed, grid, cam);
  EXPECT_GT(untransformed.Check(sort->GetOrder(), true).Violations, 0)
    << "the transform changes the order";
}

TEST(VisibilitySort, NonTetrahedraAreRefusedLowerDimensionalCellsSkipped)
{
  auto grid = Block(2, 0, 0, 0, 1);
  vtkIdType tri[3] = { 0, 1, 2 };
  vtkNew<vtkUnstructuredGrid> mixed;
  mixed->DeepCopy(grid);
  mixed->InsertNextCell(VTK_TRIANGLE, 3, tri); // cell 48
  Append(mixed, Block(1, 2, 0, 0, 1));
  vtkNew<vtkCamera> cam;
  SetCamera(cam, 2.5, 1.7, 3.1, 1.0, 0.5, 0.5, false);
  vtkNew<vtkXMPVOVisibilitySort> sort;
  Watch(sort, mixed, cam);
  std::vector<vtkIdType> order = Drain(sort);
  ASSERT_EQ(static_cast<vtkIdType>(order.size()), mixed->GetNumberOfCells() - 1);
  EXPECT_EQ(std::set<vtkIdType>(order.begin(), order.end()).count(48), 0u);
  tv::VisibilityOrderChecker checker;
  Watch(checker, mixed, cam);
  EXPECT_EQ(checker.Check(order, true).Violations, 0);
  EXPECT_EQ(checker.Check(order, true).Missing, 0);

  vtkIdType hex[8] = { 0, 1, 2, 3, 4, 5, 6, 7 };
  mixed->InsertNextCell(VTK_HEXAHEDRON, 8, hex);
  mixed->Modified();
  EventCounter events;
  events.Watch(sort);
  sort->InitTraversal();
  EXPECT_EQ(sort->GetNextCells(), nullptr);
  EXPECT_EQ(events.Errors, 1);
}

TEST(VisibilitySort, TorusSceneXMPVOIsExact)
{
  tv::Scene scene;
  std::string error;
  if (!tv::MakeScene("torus", scene, error))
  {
    GTEST_SKIP() << "torus scene not available: " << error;
  }
  // A sector of the torus keeps it non-convex and small enough for the brute force.
  auto part = vtkSmartPointer<vtkUnstructuredGrid>::New();
  double b[6];
  scene.Grid->GetBounds(b);
  const double cx = 0.5 * (b[0] + b[1]), cy = 0.5 * (b[2] + b[3]);
  const double reach = 0.5 * (b[1] - b[0]);
  double t = 0.5;
  do
  {
    part = vtkSmartPointer<vtkUnstructuredGrid>::New();
    Append(part, scene.Grid, nullptr,
      [&](const double c[3]) { return c[0] - cx > reach * (1.0 - t) && c[1] > cy - reach; });
    t *= 0.7;
  } while (part->GetNumberOfCells() > 40000 && t > 0.01);
  ASSERT_GT(part->GetNumberOfCells(), 100);
  std::cout << "torus sector: " << part->GetNumberOfCells() << " of "
            << scene.Grid->GetNumberOfCells() << " tets\n";
  vtkNew<vtkXMPVOVisibilitySort> x;
  for (int k = 0; k < 2; ++k)
  {
    vtkNew<vtkCamera> cam;
    tv::ApplyPose(scene.Pose(k), cam);
    tv::OrderCheck r = CheckSort(x, part, cam);
    ASSERT_TRUE(r.Checked);
    EXPECT_EQ(r.Violations, 0) << "pose " << k << ", " << part->GetNumberOfCells() << " tets";
  }
}

TEST(VisibilitySort, PlugsIntoVTKProjectedTetrahedraMapper)
{
  tv::Scene scene;
  std::string error;
  ASSERT_TRUE(tv::MakeScene("grid16", scene, error)) << error;
  vtkNew<vtkXMPVOVisibilitySort> sort;
  vtkSmartPointer<vtkProjectedTetrahedraMapper> mapper =
    vtkSmartPointer<vtkProjectedTetrahedraMapper>::Take(vtkProjectedTetrahedraMapper::New());
  ASSERT_NE(mapper, nullptr) << "no OpenGL override of vtkProjectedTetrahedraMapper";
  mapper->SetInputData(scene.Grid);
  mapper->SetVisibilitySort(sort);
  vtkNew<vtkVolume> volume;
  volume->SetMapper(mapper);
  volume->SetProperty(scene.Property);
  vtkNew<vtkRenderer> ren;
  ren->AddVolume(volume);
  ren->SetBackground(0, 0, 0);
  vtkNew<vtkRenderWindow> win;
  win->SetOffScreenRendering(1);
  win->SetSize(128, 128);
  win->AddRenderer(ren);
  tv::ApplyPose(scene.Pose(0), ren->GetActiveCamera());
  EventCounter events;
  events.Watch(mapper);
  events.Watch(sort);
  events.Watch(win);
  win->Render();
  EXPECT_EQ(events.Errors, 0);
  EXPECT_EQ(events.Warnings, 0);
  EXPECT_GE(sort->GetNumberOfSorts(), 1) << "the mapper used our sort";
  EXPECT_EQ(static_cast<vtkIdType>(sort->GetOrder().size()), scene.Grid->GetNumberOfCells());
  vtkNew<vtkWindowToImageFilter> grab;
  grab->SetInput(win);
  grab->Update();
  vtkUnsignedCharArray* px =
    vtkUnsignedCharArray::SafeDownCast(grab->GetOutput()->GetPointData()->GetScalars());
  ASSERT_NE(px, nullptr);
  vtkIdType lit = 0;
  for (vtkIdType i = 0; i < px->GetNumberOfTuples(); ++i)
  {
    lit += (px->GetValue(3 * i) + px->GetValue(3 * i + 1) + px->GetValue(3 * i + 2)) > 30 ? 1 : 0;
  }
  EXPECT_GT(lit, 128 * 128 / 20) << "the volume shows";
}

// One-cell batches start each traversal only until a tet in the view is out: a camera that
// sees none of the mesh gets the lead batches, then the usual ones; every cell once.
TEST(VisibilitySort, LeadBatchesAreBounded)
{
  auto grid = Block(4, 0, 0, 0, 1);
  vtkNew<vtkCamera> cam;
  SetCamera(cam, 0.5, 0.5, 3.0, 0.5, 0.5, 6.0, false); // looking away from the block
  cam->SetClippingRange(0.1, 10.0);
  vtkNew<vtkMPVOVisibilitySort> sort;
  Watch(sort, grid, cam);
  sort->SetMaxCellsReturned(50);
  sort->InitTraversal();
  std::vector<vtkIdType> sizes;
  std::set<vtkIdType> seen;
  while (vtkIdTypeArray* a = sort->GetNextCells())
  {
    sizes.push_back(a->GetNumberOfTuples());
    for (vtkIdType i = 0; i < a->GetNumberOfTuples(); ++i)
    {
      seen.insert(a->GetValue(i));
    }
  }
  ASSERT_GT(sizes.size(), static_cast<size_t>(vtkMPVOVisibilitySort::GetNumberOfLeadBatches()));
  for (vtkIdType i = 0; i < vtkMPVOVisibilitySort::GetNumberOfLeadBatches(); ++i)
  {
    EXPECT_EQ(sizes[i], 1);
  }
  EXPECT_EQ(sizes[vtkMPVOVisibilitySort::GetNumberOfLeadBatches()], 50);
  EXPECT_EQ(static_cast<vtkIdType>(seen.size()), grid->GetNumberOfCells());
  // Seen from the front, the farthest tet is in the view: one lead batch.
  SetCamera(cam, 2.5, 1.7, 3.1, 0.5, 0.5, 0.5, false);
  cam->SetClippingRange(0.5, 10.0);
  sort->InitTraversal();
  ASSERT_EQ(sort->GetNextCells()->GetNumberOfTuples(), 1);
  EXPECT_EQ(sort->GetNextCells()->GetNumberOfTuples(), 50);
}
