// SPDX-License-Identifier: BSD-3-Clause
// The CPU ray caster's entry faces found by projecting them onto the image
// (tvCPUScreenEntries.h), GL-free: every boundary face a pixel's ray crosses (a double
// Plücker test over all faces, by brute force) is among the pixel's candidates, for
// perspective and parallel cameras and a non-convex mesh, and with the back faces left out the
// faces entered (a mirroring camera too); a camera whose eye plane cuts the
// mesh leaves them inactive; and the images rendered with them are those rendered with a BVH
// query per entry (non-convex, skipping, overlapping meshes, a camera inside).
#include "tvCPUScreenEntries.h"
#include "tvCPUTestUtils.h"
#include "tvReferenceTestUtils.h"

#include "vtkCamera.h"
#include "vtkMatrix4x4.h"

#include <algorithm>
#include <set>

using namespace tvtest;

namespace
{
double Diagonal(vtkTetraMesh* mesh)
{
  double b[6];
  mesh->GetBounds(b);
  return std::sqrt(
    (b[1] - b[0]) * (b[1] - b[0]) + (b[3] - b[2]) * (b[3] - b[2]) + (b[5] - b[4]) * (b[5] - b[4]));
}

// How the line o + t d crosses the closed triangle (a, b, c), Plücker sides in double: bit 1
// when its three sides are <= 0 (entered, the walk's Entering; or touched), bit 2 when >= 0
// (left; or touched); 0 when it misses.
int Crossing(
  const double o[3], const double d[3], const double* a, const double* b, const double* c)
{
  auto side = [&](const double* p, const double* q)
  {
    // (p - o) x (q - o) . d
    const double u[3] = { p[0] - o[0], p[1] - o[1], p[2] - o[2] };
    const double v[3] = { q[0] - o[0], q[1] - o[1], q[2] - o[2] };
    return (u[1] * v[2] - u[2] * v[1]) * d[0] + (u[2] * v[0] - u[0] * v[2]) * d[1] +
      (u[0] * v[1] - u[1] * v[0]) * d[2];
  };
  const double s0 = side(a, b), s1 = side(b, c), s2 = side(c, a);
  return (s0 <= 0 && s1 <= 0 && s2 <= 0 ? 1 : 0) | (s0 >= 0 && s1 >= 0 && s2 >= 0 ? 2 : 0);
}

// A triangle entered by the central pixel's ray (its three sides < 0), around that ray at the
// mesh's centre, relative to the centre (ScreenEntries::Entered, as the render makes it).
void EnteredTriangle(
  vtkCamera* cam, int w, int h, const double center[3], double r, double tri[3][3])
{
  double o[3], d[3];
  NearFarRay(cam, w, h, w / 2, h / 2, o, d);
  const double dd = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
  const double t =
    ((center[0] - o[0]) * d[0] + (center[1] - o[1]) * d[1] + (center[2] - o[2]) * d[2]) / dd;
  const double n = std::sqrt(dd), u[3] = { d[0] / n, d[1] / n, d[2] / n };
  // e1 perpendicular to u, e2 = u x e1 (a right-handed frame e1, e2, u).
  const double ax[3] = { std::fabs(u[0]) < 0.6 ? 1.0 : 0.0, std::fabs(u[0]) < 0.6 ? 0.0 : 1.0, 0 };
  double e1[3] = { ax[1] * u[2] - ax[2] * u[1], ax[2] * u[0] - ax[0] * u[2],
    ax[0] * u[1] - ax[1] * u[0] };
  const double m = std::sqrt(e1[0] * e1[0] + e1[1] * e1[1] + e1[2] * e1[2]);
  for (double& x : e1)
  {
    x /= m;
  }
  const double e2[3] = { u[1] * e1[2] - u[2] * e1[1], u[2] * e1[0] - u[0] * e1[2],
    u[0] * e1[1] - u[1] * e1[0] };
  const double xy[3][2] = { { r, 0 }, { -0.5 * r, -0.866 * r }, { -0.5 * r, 0.866 * r } };
  double abs[3][3];
  for (int k = 0; k < 3; ++k)
  {
    for (int c = 0; c < 3; ++c)
    {
      abs[k][c] = o[c] + t * d[c] + xy[k][0] * e1[c] + xy[k][1] * e2[c];
      tri[k][c] = abs[k][c] - center[c];
    }
  }
  EXPECT_EQ(Crossing(o, d, abs[0], abs[1], abs[2]), 1) << "the probe should be entered";
}

// Build the entries of mesh's boundary faces for cam at w x h, and check every pixel: the
// faces its ray crosses are among its candidates. Returns false when inactive.
// With `cull`, the faces wound as the rays leave them are left out (ScreenEntries::Entered):
// the faces entered (or touched) are still candidates, and some faces left are not.
bool CheckSuperset(
  vtkTetraMesh* mesh, vtkCamera* cam, int w, int h, const std::string& what, bool cull = false)
{
  const int64_t np = mesh->GetNumberOfPoints();
  double b[6];
  mesh->GetBounds(b);
  const double center[3] = { 0.5 * (b[0] + b[1]), 0.5 * (b[2] + b[3]), 0.5 * (b[4] + b[5]) };
  std::vector<float> pts(3 * np);
  std::vector<double> used(3 * np); // the float points, in double, where the rays meet them
  for (int64_t i = 0; i < 3 * np; ++i)
  {
    pts[i] = static_cast<float>(mesh->GetPoints()[i] - center[i % 3]);
    used[i] = static_cast<double>(pts[i]) + center[i % 3];
  }
  double m[16];
  InverseComposite(cam, w, h, m);
  tv::cpu::ScreenEntries se;
  double entered[3][3];
  if (cull)
  {
    EnteredTriangle(cam, w, h, center, 0.1 * Diagonal(mesh), entered);
    se.Entered = entered;
  }
  const std::vector<int64_t>& faces = mesh->GetBoundaryFaces();
  if (!se.Build(m, w, h, 16, pts.data(), np, center, mesh->GetTets(), 4, faces))
  {
    return false;
  }
  EXPECT_EQ(se.EntrySide != 0, cull) << what;
  std::vector<tv::cpu::ScreenEntries::Candidate> cand;
  std::vector<int32_t> start;
  std::vector<std::pair<int32_t, tv::cpu::ScreenEntries::Candidate>> scratch;
  long long crossed = 0, candidates = 0, missing = 0, leftOut = 0;
  for (int t = 0; t < se.TilesX * se.TilesY; ++t)
  {
    const int i0 = (t % se.TilesX) * 16, j0 = (t / se.TilesX) * 16;
    const int i1 = std::min(i0 + 16, w), j1 = std::min(j0 + 16, h);
    se.Gather(t, i0, j0, i1, j1, mesh->GetTets(), 4, cand, start, scratch);
    for (int j = j0; j < j1; ++j)
    {
      for (int i = i0; i < i1; ++i)
      {
        const int k = (j - j0) * (i1 - i0) + (i - i0);
        std::set<int64_t> in;
        for (int32_t c = start[k]; c < start[k + 1]; ++c)
        {
          in.insert(cand[c].Face);
          // Sorted by least depth.
          EXPECT_TRUE(c == start[k] || cand[c - 1].DepthMin <= cand[c].DepthMin) << what;
        }
        candidates += start[k + 1] - start[k];
        double o[3], d[3];
        NearFarRay(cam, w, h, i, j, o, d);
        for (const int64_t bf : faces)
        {
          const int32_t* v = mesh->GetTets() + 4 * (bf >> 2);
          const int* fv = vtkTetraMesh::FaceVertex[bf & 3];
          const int c =
            Crossing(o, d, &used[3 * v[fv[0]]], &used[3 * v[fv[1]]], &used[3 * v[fv[2]]]);
          if (c == 2 && cull && !in.count(bf))
          {
            ++leftOut; // left only: may be left out
          }
          else if (c != 0)
          {
            ++crossed;
            if (!in.count(bf))
            {
              ++missing;
              ADD_FAILURE() << what << ": pixel (" << i << ", " << j << ") crosses face " << bf
                            << ", not a candidate";
            }
          }
        }
      }
    }
  }
  EXPECT_EQ(missing, 0) << what;
  EXPECT_GT(crossed, 0) << what << ": the view should show the mesh";
  if (cull)
  {
    EXPECT_GT(leftOut, crossed / 2) << what << ": the faces left should be left out";
  }
  std::cout << what << ": " << crossed << " crossings, " << candidates << " candidates, " << leftOut
            << " left out (entry side " << se.EntrySide << ")\n";
  return true;
}

// The image with the projected entries and with a BVH query per entry.
void CheckSameImage(vtkTetraMesh* mesh, vtkVolumeProperty* prop, vtkCamera* cam, int size,
  const std::string& what, bool skipping = true)
{
  tv::CPURayCaster rc;
  std::vector<float> screen, bvh;
  KernelOptions opt;
  opt.EmptySpaceSkipping = skipping;
  ASSERT_TRUE(RenderKernel(rc, mesh, prop, cam, size, size, screen, opt)) << what;
  EXPECT_TRUE(rc.GetLastScreenEntries()) << what << ": the camera allows them";
  opt.ScreenEntries = false;
  ASSERT_TRUE(RenderKernel(rc, mesh, prop, cam, size, size, bvh, opt)) << what;
  EXPECT_FALSE(rc.GetLastScreenEntries()) << what;
  EXPECT_GT(Coverage(bvh), 0.02) << what << ": the view should show the volume";
  EXPECT_EQ(CountNaN(screen), 0) << what;
  EXPECT_LE(MaxAbs(screen, bvh), 1e-6) << what;
  std::cout << what << ": max_abs " << MaxAbs(screen, bvh) << "\n";
}
} // namespace

TEST(CPUScreenEntries, CandidatesHoldEveryCrossedFace)
{
  SceneSetup grid("grid16");
  for (int pose : { 0, 1 })
  {
    grid.Pose(pose);
    EXPECT_TRUE(
      CheckSuperset(grid.Mesh, grid.Camera, 48, 40, "grid16 pose " + std::to_string(pose)));
  }
  grid.Camera->ParallelProjectionOn();
  grid.Camera->SetParallelScale(0.6 * Diagonal(grid.Mesh));
  EXPECT_TRUE(CheckSuperset(grid.Mesh, grid.Camera, 40, 48, "grid16 parallel"));
  SceneSetup torus("torus");
  torus.Pose(1);
  EXPECT_TRUE(CheckSuperset(torus.Mesh, torus.Camera, 24, 24, "torus pose 1"));
  // The back faces left out: the same for the faces entered.
  for (int pose : { 0, 1 })
  {
    grid.Pose(pose);
    grid.Camera->ParallelProjectionOff();
    EXPECT_TRUE(CheckSuperset(
      grid.Mesh, grid.Camera, 48, 40, "grid16 culled pose " + std::to_string(pose), true));
  }
  grid.Camera->ParallelProjectionOn();
  EXPECT_TRUE(CheckSuperset(grid.Mesh, grid.Camera, 40, 48, "grid16 culled parallel", true));
  EXPECT_TRUE(CheckSuperset(torus.Mesh, torus.Camera, 24, 24, "torus culled pose 1", true));
  // A mirroring model transform flips the faces' winding on the image.
  vtkNew<vtkMatrix4x4> mirror;
  mirror->SetElement(0, 0, -1.0);
  torus.Camera->SetModelTransformMatrix(mirror);
  EXPECT_TRUE(CheckSuperset(torus.Mesh, torus.Camera, 24, 24, "torus culled mirrored", true));
}

TEST(CPUScreenEntries, InactiveWhenTheEyePlaneCutsTheMesh)
{
  SceneSetup grid("grid16");
  double b[6];
  grid.Mesh->GetBounds(b);
  vtkNew<vtkCamera> inside;
  inside->SetPosition(0.5 * (b[0] + b[1]), 0.5 * (b[2] + b[3]), 0.5 * (b[4] + b[5]));
  inside->SetFocalPoint(0.5 * (b[0] + b[1]), b[3], 0.5 * (b[4] + b[5]));
  inside->SetViewUp(0, 0, 1);
  inside->SetClippingRange(1e-3 * (b[3] - b[2]), 10.0 * (b[3] - b[2]));
  EXPECT_FALSE(CheckSuperset(grid.Mesh, inside, 32, 32, "grid16 inside"));
  // The BVH's entries then: the image is still the reference's.
  std::vector<float> img, ref;
  tv::CPURayCaster rc;
  ASSERT_TRUE(RenderKernel(rc, grid.Mesh, grid.Scene.Property, inside, 32, 32, img));
  EXPECT_FALSE(rc.GetLastScreenEntries());
  ASSERT_TRUE(RenderReference(grid.Mesh, grid.Scene.Property, inside, 32, 32, ref));
  EXPECT_LE(vtkTetraImageMetrics::Compare(img.data(), ref.data(), 32 * 32).RMSE, 1.0 / 255.0);
}

// The bins' bounds: beyond either, Build leaves them inactive (the rays query the BVH).
TEST(CPUScreenEntries, InactiveBeyondTheirBounds)
{
  SceneSetup torus("torus");
  torus.Pose(0);
  const int64_t np = torus.Mesh->GetNumberOfPoints();
  const double center[3] = { 0, 0, 0 };
  std::vector<float> pts(torus.Mesh->GetPoints(), torus.Mesh->GetPoints() + 3 * np);
  double m[16];
  InverseComposite(torus.Camera, 64, 64, m);
  const std::vector<int64_t>& faces = torus.Mesh->GetBoundaryFaces();
  tv::cpu::ScreenEntries se;
  ASSERT_TRUE(se.Build(m, 64, 64, 16, pts.data(), np, center, torus.Mesh->GetTets(), 4, faces));
  const int64_t entries = se.TileStart.back();
  int32_t most = 0;
  for (size_t t = 0; t + 1 < se.TileStart.size(); ++t)
  {
    most = std::max(most, se.TileStart[t + 1] - se.TileStart[t]);
  }
  se.MaxEntries = entries;
  EXPECT_TRUE(se.Build(m, 64, 64, 16, pts.data(), np, center, torus.Mesh->GetTets(), 4, faces));
  se.MaxEntries = entries - 1;
  EXPECT_FALSE(se.Build(m, 64, 64, 16, pts.data(), np, center, torus.Mesh->GetTets(), 4, faces));
  EXPECT_FALSE(se.Active);
  se.MaxEntries = entries;
  se.MaxTileFaces = most;
  EXPECT_TRUE(se.Build(m, 64, 64, 16, pts.data(), np, center, torus.Mesh->GetTets(), 4, faces));
  se.MaxTileFaces = most - 1;
  EXPECT_FALSE(se.Build(m, 64, 64, 16, pts.data(), np, center, torus.Mesh->GetTets(), 4, faces));
  std::cout << "torus 64x64: " << entries << " entries, at most " << most << " faces a tile\n";
}

TEST(CPUScreenEntries, ImagesAreTheBVHs)
{
  for (const char* name : { "torus", "bluntfin", "combustion", "cavity", "disjoint", "tangled" })
  {
    SceneSetup st(name);
    for (int pose : { 0, 1 })
    {
      st.Pose(pose);
      const std::string what = std::string(name) + " pose " + std::to_string(pose);
      CheckSameImage(st.Mesh, st.Scene.Property, st.Camera, 64, what);
      CheckSameImage(st.Mesh, st.Scene.Property, st.Camera, 64, what + " no skipping", false);
    }
  }
  // Combustion's pose 7 (a skipping ray's tricky re-entry), and a parallel camera.
  SceneSetup comb("combustion");
  comb.Pose(7);
  CheckSameImage(comb.Mesh, comb.Scene.Property, comb.Camera, 96, "combustion pose 7");
  SceneSetup torus("torus");
  torus.Pose(0);
  torus.Camera->ParallelProjectionOn();
  torus.Camera->SetParallelScale(0.6 * Diagonal(torus.Mesh));
  CheckSameImage(torus.Mesh, torus.Scene.Property, torus.Camera, 64, "torus parallel");
  // A mirroring model transform (the faces wound the other way on the image).
  vtkNew<vtkMatrix4x4> mirror;
  mirror->SetElement(1, 1, -1.0);
  torus.Camera->ParallelProjectionOff();
  torus.Camera->SetModelTransformMatrix(mirror);
  CheckSameImage(torus.Mesh, torus.Scene.Property, torus.Camera, 64, "torus mirrored");
  comb.Camera->SetModelTransformMatrix(mirror);
  CheckSameImage(comb.Mesh, comb.Scene.Property, comb.Camera, 96, "combustion pose 7 mirrored");
}
