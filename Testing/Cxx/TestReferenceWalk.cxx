// SPDX-License-Identifier: BSD-3-Clause
// The reference renderer's walk: watertight (segments sum to the chord, contiguous, no tet
// twice, each in its tet) on rays through vertices, along edges and in faces, re-entry into
// non-convex meshes, flat tets, irregular Delaunay meshes.
#include "tvReferenceTestUtils.h"

#include "vtkDelaunay3D.h"
#include "vtkPolyData.h"

#include <random>

using namespace tvtest;

// (d) Watertight: through a convex grid, segments sum to the chord, contiguous, no tet twice,
// including rays through vertices, along edges and inside faces of the grid.
TEST(ReferenceWalk, WalkIsWatertight)
{
  RefSetup st(tv::MakeGridMesh(8));
  const std::vector<Ray> rays = WatertightRays();
  int n = 0;
  for (const Ray& r : rays)
  {
    Segments segs;
    double rgba[4];
    const std::string what = "ray " + std::to_string(n++);
    ASSERT_TRUE(st.Ref->TraceRay(r.first.data(), r.second.data(), 0.0, 10.0, &segs, rgba)) << what;
    const double chord = Chord(r.first.data(), r.second.data(), Unit);
    EXPECT_NEAR(Length(segs, r.second.data()), chord, 1e-9) << what;
    CheckWalk(st.Mesh, segs, r.first.data(), r.second.data(), true, what);
  }
}

// (f) Re-entry: two boxes one behind the other and a U-shaped mesh.
TEST(ReferenceWalk, ReentersNonConvexMeshes)
{
  auto s = [](const double* x) { return x[0] + x[2]; };
  const double b1[6] = { 0, 1, 0, 1, 0, 1 }, b2[6] = { 0, 1, 0, 1, 2, 2.5 };
  const std::vector<std::array<double, 6>> ublocks = UBlocks();
  struct Case
  {
    vtkSmartPointer<vtkUnstructuredGrid> Grid;
    std::vector<std::array<double, 6>> Boxes;
  };
  std::vector<Case> cases = { { Merge({ Box(b1, 3, s), Box(b2, 2, s) }),
                                { { 0, 1, 0, 1, 0, 1 }, { 0, 1, 0, 1, 2, 2.5 } } },
    { MergedBoxes(ublocks, 2, s), ublocks } };
  for (auto& c : cases)
  {
    RefSetup st(c.Grid);
    std::mt19937 rng(13);
    std::uniform_real_distribution<double> U(-0.2, 3.2), V(0.05, 0.95);
    int reentries = 0;
    for (int r = 0; r < 300; ++r)
    {
      double o[3], d[3];
      if (r % 3 == 0)
      {
        o[0] = V(rng);
        o[1] = V(rng);
        o[2] = -1;
        d[0] = 0;
        d[1] = 0;
        d[2] = 1;
      }
      else if (r % 3 == 1)
      {
        o[0] = -1;
        o[1] = V(rng);
        o[2] = 1.0 + V(rng);
        d[0] = 1;
        d[1] = 0;
        d[2] = 0;
      }
      else
      {
        const double a[3] = { U(rng), V(rng), U(rng) }, q[3] = { U(rng), V(rng), U(rng) };
        for (int k = 0; k < 3; ++k)
        {
          d[k] = q[k] - a[k];
          o[k] = a[k] - 5.0 * d[k];
        }
      }
      Segments segs;
      double rgba[4];
      ASSERT_TRUE(st.Ref->TraceRay(o, d, 0.0, 20.0, &segs, rgba));
      double chord = 0.0;
      for (auto& b : c.Boxes)
        chord += Chord(o, d, b.data());
      EXPECT_NEAR(Length(segs, d), chord, 1e-9) << "ray " << r;
      CheckWalk(st.Mesh, segs, o, d, false, "ray " + std::to_string(r));
      for (size_t k = 1; k < segs.size(); ++k)
        reentries += segs[k].T0 > segs[k - 1].T1 + 1e-9 ? 1 : 0;
    }
    EXPECT_GT(reentries, 20) << "the rays should leave and re-enter the mesh";
  }
}

// (i) A zero-volume tet inside a mesh: walks step through it, never break.
TEST(ReferenceWalk, DegenerateTetDoesNotBreakWalks)
{
  auto g = vtkSmartPointer<vtkUnstructuredGrid>::New();
  vtkNew<vtkPoints> p;
  const double P[6][3] = { { 0, 0, 0 }, { 1, 0, 0 }, { 1, 1, 0 }, { 0, 1, 0 }, { 0.5, 0.5, 1 },
    { 0.5, 0.5, -1 } };
  for (auto& x : P)
    p->InsertNextPoint(x);
  g->SetPoints(p);
  // Top split along diagonal 0-2, bottom along 1-3, and the flat tet 0123 between them.
  const vtkIdType cells[5][4] = { { 0, 1, 2, 4 }, { 0, 2, 3, 4 }, { 0, 1, 3, 5 }, { 1, 2, 3, 5 },
    { 0, 1, 2, 3 } };
  for (auto& c : cells)
    g->InsertNextCell(VTK_TETRA, 4, c);
  vtkNew<vtkDoubleArray> s;
  s->SetName("s");
  for (auto& x : P)
    s->InsertNextValue(0.4 + 0.2 * x[0] + 0.1 * x[2]);
  g->GetPointData()->SetScalars(s);
  auto prop = tv::MakeRecipeProperty(0.2, 0.8, 0.3);
  RefSetup st(g, prop);
  ASSERT_EQ(st.Mesh->GetReport().DegenerateTets, 1);
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> U(0.02, 0.98), A(-0.3, 0.3);
  for (int r = 0; r < 400; ++r)
  {
    double x = U(rng), y = U(rng);
    if (r % 4 == 1)
      y = x; // on the top diagonal
    if (r % 4 == 2)
      y = 1.0 - x; // on the bottom diagonal
    const double d[3] = { r % 4 == 3 ? A(rng) : 0.0, r % 4 == 3 ? A(rng) : 0.0, 1.0 };
    const double o[3] = { x - 2 * d[0], y - 2 * d[1], -2.0 };
    Segments segs;
    double rgba[4];
    ASSERT_TRUE(st.Ref->TraceRay(o, d, 0.0, 10.0, &segs, rgba)) << "ray " << r;
    for (double v : rgba)
      ASSERT_TRUE(std::isfinite(v));
    if (d[0] == 0.0)
    {
      // Two pyramids of height 1 over the unit square: chord 2 (1 - 2 max|.-0.5|).
      const double m = std::max(std::fabs(x - 0.5), std::fabs(y - 0.5));
      EXPECT_NEAR(Length(segs, d), 2.0 * (1.0 - 2.0 * m), 1e-9) << "ray " << r;
      CheckWalk(st.Mesh, segs, o, d, true, "ray " + std::to_string(r));
    }
  }
  vtkNew<vtkCamera> cam;
  cam->SetPosition(2.0, -2.5, 1.2);
  cam->SetFocalPoint(0.5, 0.5, 0.0);
  cam->SetViewUp(0, 0, 1);
  cam->SetClippingRange(0.5, 10);
  st.Ref->SetCamera(cam);
  st.Ref->SetSize(48, 48);
  ASSERT_TRUE(st.Ref->Render());
  EXPECT_EQ(st.Ref->GetBrokenWalks(), 0);
}

// Irregular tets (Delaunay of random points and the cube's corners, slivers included): rays
// through pairs of mesh vertices (exact zeros in the side tests) and random rays are watertight.
TEST(ReferenceWalk, IrregularMeshRaysThroughVertices)
{
  std::mt19937 rng(29);
  RefSetup st(DelaunayCube(rng));
  ASSERT_GT(st.Mesh->GetNumberOfTets(), 1000);
  IrregularRays(st.Mesh, rng)
    .ForEach(600,
      [&](double* o, double* d, const std::string& what)
      {
        // The whole line: from far before to far after.
        Segments segs;
        double rgba[4];
        ASSERT_TRUE(st.Ref->TraceRay(o, d, -1e3, 1e3, &segs, rgba)) << what;
        EXPECT_NEAR(Length(segs, d), BruteForceLength(st.Mesh, o, d), 1e-9) << what;
        CheckWalk(st.Mesh, segs, o, d, false, what);
      });
}
