// SPDX-License-Identifier: BSD-3-Clause
// The CPU ray caster's kernel (tvCPURayCaster.h), GL-free: a watertight float walk (segments
// sum to the chord, contiguous, no tet twice, each in its tet, through vertices and along
// edges), re-entry of non-convex meshes, images against the reference (grid16, bluntfin,
// torus; camera inside; cell scalars; NaN scalars), the integration modes against their double
// definitions, the early-termination bound, thread-count invariance, the opaque depth bound
// and the topology kept across a new scalar array; empty-space skipping keeps the image.
#include "tvCPUSegmentIntegration.h"
#include "tvCPUTestUtils.h"
#include "tvCPUWalk.h"
#include "tvReferenceTestUtils.h"
#include "tvReferenceWalk.h"

#include "vtkAbstractMapper.h"
#include "vtkCellData.h"
#include "vtkDelaunay3D.h"
#include "vtkPartialPreIntegrationTable.h"
#include "vtkPointDataToCellData.h"
#include "vtkPolyData.h"

#include <cstring>
#include <random>

using namespace tvtest;

namespace
{
using KSegments = std::vector<tv::CPURayCaster::Segment>;

// The float walk's tolerances: gap 1e-6, barycentric >= -1e-4 (float positions).
const WalkTolerance FloatWalk{ 1e-6, 1e-4, 1e-12 };

bool BuildWith(vtkDataSet* g, const std::string& array, bool cells, vtkTetraMesh* m)
{
  m->SetScalarMode(
    cells ? VTK_SCALAR_MODE_USE_CELL_FIELD_DATA : VTK_SCALAR_MODE_USE_POINT_FIELD_DATA);
  m->SetArrayAccessMode(VTK_GET_ARRAY_BY_NAME);
  m->SetArrayName(array.c_str());
  return m->Build(g);
}

void CompareWithReference(vtkTetraMesh* mesh, vtkVolumeProperty* prop, vtkCamera* cam, int w, int h,
  const std::string& what, double rmseBound = 1.0 / 255.0, int mode = tv::CPURayCaster::Exact)
{
  tv::CPURayCaster rc;
  std::vector<float> img, ref;
  KernelOptions opt;
  opt.Mode = mode;
  ASSERT_TRUE(RenderKernel(rc, mesh, prop, cam, w, h, img, opt)) << what;
  ASSERT_TRUE(RenderReference(mesh, prop, cam, w, h, ref)) << what;
  EXPECT_EQ(CountNaN(img), 0) << what;
  const auto r =
    vtkTetraImageMetrics::Compare(img.data(), ref.data(), static_cast<long long>(w) * h);
  EXPECT_LE(r.RMSE, rmseBound) << what << " max_abs " << r.MaxAbs;
  EXPECT_GT(Coverage(ref), 0.05) << what << ": the view should show the volume";
  std::cout << what << ": rmse " << r.RMSE << " max_abs " << r.MaxAbs << " bad " << r.BadPixels
            << "\n";
}
// A camera inside the mesh's box: at `along` of its y extent on its centre line, looking along
// +y (70 degrees).
void InsideAlongY(vtkTetraMesh* mesh, double along, vtkCamera* cam)
{
  double b[6];
  mesh->GetBounds(b);
  cam->SetPosition(0.5 * (b[0] + b[1]), b[2] + along * (b[3] - b[2]), 0.5 * (b[4] + b[5]));
  cam->SetFocalPoint(0.5 * (b[0] + b[1]), b[3], 0.5 * (b[4] + b[5]));
  cam->SetViewUp(0, 0, 1);
  cam->SetViewAngle(70);
  cam->SetClippingRange(1e-3 * (b[3] - b[2]), 10.0 * (b[3] - b[2]));
}
} // namespace

TEST(CPURayCaster, WalkIsWatertight)
{
  vtkNew<vtkTetraMesh> mesh;
  ASSERT_TRUE(mesh->Build(tv::MakeGridMesh(8)));
  tv::CPURayCaster rc;
  std::string err;
  ASSERT_TRUE(rc.SetMesh(mesh, err)) << err;
  vtkNew<vtkTetraTransferFunction> tf;
  const double c[3] = { 1, 1, 1 };
  ASSERT_TRUE(tf->Build(ConstantProperty(0.5, c, 0.5, 1.0), mesh->GetScalarRange()));
  rc.SetTransferFunction(*tf);
  const std::vector<Ray> rays = WatertightRays();
  int n = 0;
  for (const Ray& r : rays)
  {
    KSegments segs;
    double rgba[4];
    const std::string what = "ray " + std::to_string(n++);
    ASSERT_TRUE(rc.TraceRay(r.first.data(), r.second.data(), 0.0, 10.0, &segs, rgba)) << what;
    const double chord = Chord(r.first.data(), r.second.data(), Unit);
    EXPECT_NEAR(Length(segs, r.second.data()), chord, 1e-5) << what;
    CheckWalk(mesh, segs, r.first.data(), r.second.data(), true, what, FloatWalk);
  }
}

TEST(CPURayCaster, IrregularMeshRaysThroughVertices)
{
  std::mt19937 rng(29);
  vtkNew<vtkTetraMesh> mesh;
  ASSERT_TRUE(mesh->Build(DelaunayCube(rng)));
  tv::CPURayCaster rc;
  std::string err;
  ASSERT_TRUE(rc.SetMesh(mesh, err)) << err;
  IrregularRays(mesh, rng).ForEach(600,
    [&](double* o, double* d, const std::string& what)
    {
      KSegments segs;
      double rgba[4];
      ASSERT_TRUE(rc.TraceRay(o, d, -1e3, 1e3, &segs, rgba)) << what;
      EXPECT_NEAR(Length(segs, d), BruteForceLength(mesh, o, d), 1e-5) << what;
      CheckWalk(mesh, segs, o, d, false, what, FloatWalk);
    });
}

TEST(CPURayCaster, ReentersNonConvexMeshes)
{
  auto f = [](const double* x) { return x[0] + x[2]; };
  const std::vector<std::array<double, 6>> blocks = UBlocks();
  vtkNew<vtkTetraMesh> mesh;
  ASSERT_TRUE(mesh->Build(MergedBoxes(blocks, 2, f)));
  tv::CPURayCaster rc;
  std::string err;
  ASSERT_TRUE(rc.SetMesh(mesh, err)) << err;
  std::mt19937 rng(13);
  std::uniform_real_distribution<double> U(-0.2, 3.2), V(0.05, 0.95);
  int reentries = 0;
  for (int r = 0; r < 300; ++r)
  {
    double o[3], d[3];
    if (r % 2 == 0)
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
    KSegments segs;
    double rgba[4];
    ASSERT_TRUE(rc.TraceRay(o, d, 0.0, 20.0, &segs, rgba)) << "ray " << r;
    double chord = 0.0;
    for (auto& b : blocks)
    {
      chord += Chord(o, d, b.data());
    }
    EXPECT_NEAR(Length(segs, d), chord, 1e-5) << "ray " << r;
    CheckWalk(mesh, segs, o, d, false, "ray " + std::to_string(r), FloatWalk);
    for (size_t k = 1; k < segs.size(); ++k)
    {
      reentries += segs[k].T0 > segs[k - 1].T1 + 1e-6 ? 1 : 0;
    }
  }
  EXPECT_GT(reentries, 20) << "the rays should leave and re-enter the mesh";
}

// Each mode against its double-precision definition on random segments of the scene TF.
TEST(CPURayCaster, IntegrationModesMatchTheirDefinitions)
{
  SceneSetup st("bluntfin");
  vtkNew<vtkTetraTransferFunction> tf;
  ASSERT_TRUE(tf->Build(st.Scene.Property, st.Mesh->GetScalarRange()));
  tv::cpu::TransferFunction ftf;
  ftf.Build(*tf);
  const double* range = st.Mesh->GetScalarRange();
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> S(range[0], range[1]);
  std::uniform_real_distribution<double> E(-4.0, 1.0);
  double worst[3] = { 0, 0, 0 };
  int skipped = 0;
  for (int r = 0; r < 20000; ++r)
  {
    const float sf = static_cast<float>(S(rng)), sb = static_cast<float>(r % 5 == 0 ? sf : S(rng));
    const float L = static_cast<float>(
      std::pow(10.0, E(rng)) * st.Scene.Property->GetScalarOpacityUnitDistance());
    const int modes[3] = { 4, 3, 1 };
    for (int m = 0; m < 3; ++m)
    {
      double want[4];
      if (modes[m] == 4)
      {
        tf->IntegrateSegment(sf, sb, L, want);
      }
      else if (modes[m] == 3)
      {
        vtkPartialPreIntegrationTable::IntegrateSegment(*tf, sf, sb, L, want);
      }
      else
      {
        tf->IntegrateSegmentConstant(sf, sb, L, want);
      }
      float got[4] = { 0, 0, 0, 0 };
      if (!tv::cpu::IntegrateSegment(ftf, modes[m], sf, sb, L, got))
      {
        ++skipped;
        for (int k = 0; k < 4; ++k)
        {
          ASSERT_EQ(want[k], 0.0) << "a skipped segment must be transparent (mode " << modes[m]
                                  << ")";
        }
        continue;
      }
      for (int k = 0; k < 4; ++k)
      {
        worst[m] = std::max(worst[m], std::fabs(got[k] - want[k]));
      }
    }
  }
  EXPECT_LT(worst[0], 2e-5) << "Exact";
  EXPECT_LT(worst[1], 2e-5) << "PartialPreIntegrated";
  EXPECT_LT(worst[2], 2e-5) << "Constant";
  std::cout << "max |float - double|: exact " << worst[0] << " partial " << worst[1] << " constant "
            << worst[2] << "; transparent skips " << skipped << "\n";
}

TEST(CPURayCaster, ImagesMatchTheReference)
{
  for (const char* name : { "grid16", "bluntfin", "torus" })
  {
    SceneSetup st(name);
    for (int k = 0; k < 2; ++k)
    {
      st.Pose(k);
      CompareWithReference(st.Mesh, st.Scene.Property, st.Camera, 96, 96,
        std::string(name) + " pose " + std::to_string(k));
    }
  }
}

TEST(CPURayCaster, PartialAndConstantModesNearTheReference)
{
  SceneSetup st("bluntfin");
  st.Pose(0);
  CompareWithReference(st.Mesh, st.Scene.Property, st.Camera, 96, 96, "bluntfin partial",
    1.0 / 255.0, tv::CPURayCaster::PartialPreIntegrated);
  // Constant averages the TF at the segment's ends: its own model, bounded loosely.
  CompareWithReference(st.Mesh, st.Scene.Property, st.Camera, 96, 96, "bluntfin constant",
    4.0 / 255.0, tv::CPURayCaster::Constant);
}

TEST(CPURayCaster, CameraInside)
{
  SceneSetup st("grid16");
  vtkCamera* cam = st.Camera;
  cam->SetPosition(0.45, 0.5, 0.55);
  cam->SetFocalPoint(0.9, 0.7, 0.2);
  cam->SetViewUp(0, 0, 1);
  cam->SetViewAngle(60);
  cam->SetClippingRange(0.01, 5.0);
  CompareWithReference(st.Mesh, st.Scene.Property, cam, 96, 96, "grid16 inside");
  cam->SetParallelProjection(true);
  cam->SetParallelScale(0.3);
  CompareWithReference(st.Mesh, st.Scene.Property, cam, 96, 96, "grid16 inside parallel");
}

TEST(CPURayCaster, CellScalarsAndNaN)
{
  SceneSetup st("grid16");
  st.Pose(0);
  vtkNew<vtkPointDataToCellData> p2c;
  p2c->SetInputData(st.Scene.Grid);
  p2c->Update();
  vtkDataSet* cells = p2c->GetOutput();
  vtkNew<vtkTetraMesh> mesh;
  ASSERT_TRUE(BuildWith(cells, st.Scene.Array, true, mesh));
  ASSERT_FALSE(mesh->HasPointScalars());
  CompareWithReference(mesh, st.Scene.Property, st.Camera, 96, 96, "grid16 cell scalars");
  // NaN point scalars: transparent, as in the reference; no NaN pixel.
  vtkNew<vtkUnstructuredGrid> g;
  g->DeepCopy(st.Scene.Grid);
  vtkDataArray* a = g->GetPointData()->GetArray(st.Scene.Array.c_str());
  ASSERT_NE(a, nullptr);
  for (vtkIdType i = 0; i < a->GetNumberOfTuples(); i += 7)
  {
    a->SetComponent(i, 0, std::nan(""));
  }
  vtkNew<vtkTetraMesh> nanMesh;
  ASSERT_TRUE(BuildWith(g, st.Scene.Array, false, nanMesh));
  CompareWithReference(nanMesh, st.Scene.Property, st.Camera, 96, 96, "grid16 NaN scalars");
}

TEST(CPURayCaster, EarlyTerminationBoundAndThreads)
{
  // bluntfin a thousand times as opaque: most rays reach the thresholds.
  SceneSetup st("bluntfin");
  st.Pose(0);
  st.Scene.Property->SetScalarOpacityUnitDistance(
    0.001 * st.Scene.Property->GetScalarOpacityUnitDistance());
  tv::CPURayCaster rc;
  std::vector<float> full, early, one, two;
  int saturated = 0;
  KernelOptions opt;
  opt.Termination = 2.0; // never
  ASSERT_TRUE(RenderKernel(rc, st.Mesh, st.Scene.Property, st.Camera, 96, 96, full, opt));
  for (size_t p = 0; p < full.size() / 4; ++p)
  {
    saturated += full[4 * p + 3] > 0.998f ? 1 : 0;
  }
  EXPECT_GT(saturated, 96 * 96 / 20) << "the view should saturate rays";
  for (double thr : { 0.99, 0.998 })
  {
    opt.Termination = thr;
    ASSERT_TRUE(RenderKernel(rc, st.Mesh, st.Scene.Property, st.Camera, 96, 96, early, opt));
    const double err = MaxAbs(full, early);
    EXPECT_LE(err, 1.0 - thr + 1e-6) << "termination at " << thr;
    std::cout << "termination " << thr << ": max_abs " << err << "\n";
  }
  opt.Termination = 0.998;
  opt.Threads = 1;
  ASSERT_TRUE(RenderKernel(rc, st.Mesh, st.Scene.Property, st.Camera, 96, 96, one, opt));
  opt.Threads = 2;
  ASSERT_TRUE(RenderKernel(rc, st.Mesh, st.Scene.Property, st.Camera, 96, 96, two, opt));
  EXPECT_EQ(one, two) << "the image must not depend on the thread count";
}

TEST(CPURayCaster, OpaqueDepthEndsRays)
{
  SceneSetup st("grid16");
  st.Pose(0);
  tv::CPURayCaster rc;
  const int w = 64, h = 64;
  std::vector<float> free, none, cut;
  ASSERT_TRUE(RenderKernel(rc, st.Mesh, st.Scene.Property, st.Camera, w, h, free));
  // A depth of 0 everywhere (geometry at the near plane): nothing of the volume shows.
  std::vector<float> zero(static_cast<size_t>(w) * h, 0.0f), mid(static_cast<size_t>(w) * h);
  KernelOptions opt;
  opt.Depth = zero.data();
  ASSERT_TRUE(RenderKernel(rc, st.Mesh, st.Scene.Property, st.Camera, w, h, none, opt));
  EXPECT_LE(MaxAbs(none, std::vector<float>(none.size(), 0.0f)), 0.0);
  // Depth of the mesh centre: less alpha than without, never more.
  vtkNew<vtkMatrix4x4> fwd;
  fwd->DeepCopy(st.Camera->GetCompositeProjectionTransformMatrix(1.0, -1.0, 1.0));
  double c[4] = { 0.5, 0.5, 0.5, 1.0 }, q[4];
  fwd->MultiplyPoint(c, q);
  std::fill(mid.begin(), mid.end(), static_cast<float>(0.5 * q[2] / q[3] + 0.5));
  opt.Depth = mid.data();
  ASSERT_TRUE(RenderKernel(rc, st.Mesh, st.Scene.Property, st.Camera, w, h, cut, opt));
  double lessSum = 0.0;
  for (size_t p = 0; p < cut.size() / 4; ++p)
  {
    EXPECT_LE(cut[4 * p + 3], free[4 * p + 3] + 1e-6);
    lessSum += free[4 * p + 3] - cut[4 * p + 3];
  }
  EXPECT_GT(lessSum, 1.0) << "the depth should hide the volume behind it";
}

TEST(CPURayCaster, NewScalarsKeepTheTopology)
{
  SceneSetup st("grid16");
  tv::CPURayCaster rc;
  std::string err;
  ASSERT_TRUE(rc.SetMesh(st.Mesh, err));
  EXPECT_EQ(rc.GetTopologyBuilds(), 1);
  vtkNew<vtkUnstructuredGrid> g;
  g->DeepCopy(st.Scene.Grid);
  vtkDataArray* a = g->GetPointData()->GetArray(st.Scene.Array.c_str());
  for (vtkIdType i = 0; i < a->GetNumberOfTuples(); ++i)
  {
    a->SetComponent(i, 0, 1.0 - a->GetComponent(i, 0));
  }
  vtkNew<vtkTetraMesh> mesh2;
  ASSERT_TRUE(BuildWith(g, st.Scene.Array, false, mesh2));
  ASSERT_TRUE(rc.SetMesh(mesh2, err));
  EXPECT_EQ(rc.GetTopologyBuilds(), 1) << "a new scalar array on the same cells";
  st.Pose(0);
  std::vector<float> img, ref;
  ASSERT_TRUE(RenderKernel(rc, mesh2, st.Scene.Property, st.Camera, 64, 64, img));
  ASSERT_TRUE(RenderReference(mesh2, st.Scene.Property, st.Camera, 64, 64, ref));
  EXPECT_LE(vtkTetraImageMetrics::Compare(img.data(), ref.data(), 64 * 64).RMSE, 1.0 / 255.0);
  // Host memory: the compact layout stays within 64 bytes per tet (camera outside: no tets' tree).
  EXPECT_LE(static_cast<double>(rc.GetHostBytes()) / mesh2->GetNumberOfTets(), 64.0);
}

// Empty-space skipping jumps runs of TF-transparent tets: the image is the one without it
// (outside, camera inside, cell scalars, a non-convex mesh), and it does skip tets there.
TEST(CPURayCaster, EmptySpaceSkippingKeepsTheImage)
{
  SceneSetup st("bluntfin");
  vtkNew<vtkPointDataToCellData> p2c;
  p2c->SetInputData(st.Scene.Grid);
  p2c->Update();
  vtkNew<vtkTetraMesh> cellMesh;
  ASSERT_TRUE(BuildWith(p2c->GetOutput(), st.Scene.Array, true, cellMesh));
  auto check =
    [&](vtkTetraMesh* mesh, vtkVolumeProperty* prop, vtkCamera* cam, const std::string& what)
  {
    tv::CPURayCaster rc;
    std::vector<float> skip, walk;
    KernelOptions opt;
    ASSERT_TRUE(RenderKernel(rc, mesh, prop, cam, 96, 96, skip, opt)) << what;
    EXPECT_GT(rc.GetSkippedTets(), 0) << what << ": the TF should leave runs to skip";
    opt.EmptySpaceSkipping = false;
    ASSERT_TRUE(RenderKernel(rc, mesh, prop, cam, 96, 96, walk, opt)) << what;
    EXPECT_GT(Coverage(walk), 0.05) << what << ": the view should show the volume";
    EXPECT_LE(MaxAbs(skip, walk), 1e-5) << what;
    std::cout << what << ": " << rc.GetSkippedTets() << " tets skipped, max_abs "
              << MaxAbs(skip, walk) << "\n";
  };
  for (int pose : { 0, 1 })
  {
    st.Pose(pose);
    check(st.Mesh, st.Scene.Property, st.Camera, "bluntfin pose " + std::to_string(pose));
    check(cellMesh, st.Scene.Property, st.Camera, "bluntfin cells pose " + std::to_string(pose));
  }
  // The camera inside the mesh, in the transparent space around the fin.
  vtkNew<vtkCamera> inside;
  InsideAlongY(st.Mesh, 0.05, inside);
  check(st.Mesh, st.Scene.Property, inside, "bluntfin inside");
  // A non-convex mesh: blocks around a hole, the TF opaque only at one end of the scalar.
  auto f = [](const double* x) { return x[0] + x[2]; };
  std::vector<vtkSmartPointer<vtkUnstructuredGrid>> grids;
  for (const auto& bx : std::vector<std::array<double, 6>>{ { 0, 1, 0, 1, 0, 1 },
         { 1, 2, 0, 1, 0, 1 }, { 2, 3, 0, 1, 0, 1 }, { 0, 1, 0, 1, 1, 2 }, { 2, 3, 0, 1, 1, 2 } })
  {
    grids.push_back(Box(bx.data(), 6, f));
  }
  vtkNew<vtkTetraMesh> blocks;
  ASSERT_TRUE(blocks->Build(Merge(grids)));
  vtkNew<vtkVolumeProperty> prop;
  prop->DeepCopy(st.Scene.Property);
  vtkNew<vtkPiecewiseFunction> opacity;
  opacity->AddPoint(0.0, 0.0);
  opacity->AddPoint(2.5, 0.0);
  opacity->AddPoint(3.0, 0.8);
  opacity->AddPoint(3.5, 0.0);
  opacity->AddPoint(5.0, 0.0);
  prop->SetScalarOpacity(opacity);
  prop->SetScalarOpacityUnitDistance(0.3);
  vtkNew<vtkCamera> cam;
  cam->SetPosition(1.5, -6.0, 1.2);
  cam->SetFocalPoint(1.5, 0.5, 1.0);
  cam->SetViewUp(0, 0, 1);
  cam->SetViewAngle(40);
  cam->SetClippingRange(0.1, 20.0);
  check(blocks, prop, cam, "non-convex blocks");
}

// Rays traced two at a time, their walks in turn (Frame::RayPairs), give bit for bit the image
// of rays traced one at a time: a non-convex mesh (torus: rays leave and re-enter), a camera
// inside, opaque depths ending rays, early termination, both entry searches, with and without
// empty-space skipping, in the three modes; odd image sizes leave a tile's last ray unpaired.
TEST(CPURayCaster, RayPairsKeepTheImage)
{
  int compared = 0;
  for (const char* name : { "torus", "bluntfin" })
  {
    SceneSetup st(name);
    for (int pose : { 0, 1 })
    {
      st.Pose(pose);
      for (int variant = 0; variant < 6; ++variant)
      {
        const int size = variant % 2 == 0 ? 67 : 50;
        KernelOptions opt;
        opt.Mode = variant < 2
          ? tv::CPURayCaster::Exact
          : (variant < 4 ? tv::CPURayCaster::PartialPreIntegrated : tv::CPURayCaster::Constant);
        opt.Termination = variant % 3 == 0 ? 0.5 : 0.998;
        opt.EmptySpaceSkipping = variant % 2 == 0;
        opt.ScreenEntries = variant != 3;
        std::vector<float> depth(static_cast<size_t>(size) * size, 1.0f);
        for (size_t k = 0; k < depth.size(); k += 7)
        {
          depth[k] = 0.5f + 0.5f * static_cast<float>(k % 13) / 13.0f; // some rays end early
        }
        opt.Depth = variant >= 4 ? depth.data() : nullptr;
        const std::string what = std::string(name) + " pose " + std::to_string(pose) + " variant " +
          std::to_string(variant);
        tv::CPURayCaster rc;
        std::vector<float> paired, single;
        ASSERT_TRUE(
          RenderKernel(rc, st.Mesh, st.Scene.Property, st.Camera, size, size, paired, opt))
          << what;
        opt.RayPairs = false;
        ASSERT_TRUE(
          RenderKernel(rc, st.Mesh, st.Scene.Property, st.Camera, size, size, single, opt))
          << what;
        ASSERT_EQ(paired.size(), single.size());
        EXPECT_GT(Coverage(single), 0.02) << what << ": the view should show the volume";
        EXPECT_EQ(std::memcmp(paired.data(), single.data(), paired.size() * sizeof(float)), 0)
          << what << ": max_abs " << MaxAbs(paired, single);
        ++compared;
      }
    }
  }
  // The camera inside bluntfin (rays start in a tet, located).
  SceneSetup st("bluntfin");
  vtkNew<vtkCamera> inside;
  InsideAlongY(st.Mesh, 0.3, inside);
  for (const bool skipping : { true, false })
  {
    KernelOptions opt;
    opt.EmptySpaceSkipping = skipping;
    tv::CPURayCaster rc;
    std::vector<float> paired, single;
    ASSERT_TRUE(RenderKernel(rc, st.Mesh, st.Scene.Property, inside, 61, 61, paired, opt));
    opt.RayPairs = false;
    ASSERT_TRUE(RenderKernel(rc, st.Mesh, st.Scene.Property, inside, 61, 61, single, opt));
    EXPECT_GT(Coverage(single), 0.02) << "inside: the view should show the volume";
    EXPECT_EQ(std::memcmp(paired.data(), single.data(), paired.size() * sizeof(float)), 0)
      << "inside, skipping " << skipping << ": max_abs " << MaxAbs(paired, single);
    ++compared;
  }
  EXPECT_EQ(compared, 26);
}

// A skipping ray leaves a thin tet into the skipped space just behind the face it entered the
// tet before by: NextEntry's tolerance must not take that face again (combustion, pose 7,
// pixel (185, 225) at 512x512 walked backwards through 96 tets at one parameter and broke).
// Over every pixel of those views: no tet walked twice, the walk unbroken, the colour of the
// walk without skipping and of the reference.
TEST(CPURayCaster, SkippingRaysNeverReenterAWalkedTet)
{
  SceneSetup st("combustion");
  vtkNew<vtkTetraTransferFunction> tf;
  ASSERT_TRUE(tf->Build(st.Scene.Property, st.Mesh->GetScalarRange()));
  tv::CPURayCaster rc;
  std::string err;
  ASSERT_TRUE(rc.SetMesh(st.Mesh, err)) << err;
  rc.SetTransferFunction(*tf);
  vtkNew<vtkTetraReferenceRenderer> ref;
  ref->SetMesh(st.Mesh);
  ref->SetProperty(st.Scene.Property);
  struct Pixel
  {
    int Pose, W, I, J;
  };
  std::vector<Pixel> pixels = { { 7, 512, 185, 225 }, { 8, 512, 29, 375 } };
  for (int pose : { 7, 8 })
  {
    for (int j = 0; j < 48; ++j)
    {
      for (int i = 0; i < 48; ++i)
      {
        pixels.push_back({ pose, 48, i, j });
      }
    }
  }
  int checked = 0, skippedSome = 0;
  for (const Pixel& px : pixels)
  {
    st.Pose(px.Pose);
    double o[3], d[3];
    NearFarRay(st.Camera, px.W, px.W, px.I, px.J, o, d);
    const std::string what = "pose " + std::to_string(px.Pose) + " pixel (" + std::to_string(px.I) +
      ", " + std::to_string(px.J) + ") of " + std::to_string(px.W);
    KSegments skip, walk;
    double cs[4], cw[4], cr[4];
    ASSERT_TRUE(rc.TraceRay(o, d, 0.0, 1.0, &skip, cs, tv::CPURayCaster::Exact, true)) << what;
    ASSERT_TRUE(rc.TraceRay(o, d, 0.0, 1.0, &walk, cw)) << what;
    ASSERT_TRUE(ref->TraceRay(o, d, 0.0, 1.0, nullptr, cr)) << what;
    // No tet twice, increasing, each midpoint in its tet (gaps where the ray skipped).
    CheckWalk(st.Mesh, skip, o, d, false, what, FloatWalk);
    skippedSome += skip.size() < walk.size() ? 1 : 0;
    for (int k = 0; k < 4; ++k)
    {
      EXPECT_NEAR(cs[k], cw[k], 1e-6) << what << " channel " << k;
      EXPECT_NEAR(cs[k], cr[k], 1e-5) << what << " channel " << k << " (reference)";
    }
    ++checked;
  }
  EXPECT_GT(skippedSome, 100) << "the rays should jump transparent tets";
  std::cout << checked << " rays, " << skippedSome << " skipping some tets\n";
}

// The exit test's face classes (tv::walk::FaceClasses, a table of the six edge sides' signs):
// bit f when face f's three sides in its winding (FaceSides) are all > 0, bit 4 + f when
// Classify finds it Leaving, for every sign pattern of the six sides, zeros of both signs
// included.
TEST(CPURayCaster, FaceClassesAreTheFacesSidesSigns)
{
  const double values[4] = { -1.0, -0.0, 0.0, 1.0 };
  int patterns = 0, weak = 0;
  for (int code = 0; code < 4096; ++code)
  {
    double s[6];
    for (int e = 0; e < 6; ++e)
    {
      s[e] = values[(code >> (2 * e)) & 3];
    }
    double fs[4][3];
    tv::walk::FaceSides(s, fs);
    unsigned expected = 0;
    for (int f = 0; f < 4; ++f)
    {
      expected |= (fs[f][0] > 0.0 && fs[f][1] > 0.0 && fs[f][2] > 0.0 ? 1u : 0u) << f;
      const bool leaving = tv::Classify(fs[f][0], fs[f][1], fs[f][2]) == tv::Crossing::Leaving;
      expected |= (leaving ? 1u : 0u) << (4 + f);
    }
    ASSERT_EQ(tv::walk::FaceClasses(s), expected) << "sign pattern " << code;
    patterns += (expected & 15u) != 0 ? 1 : 0;
    weak += (expected >> 4) != (expected & 15u) ? 1 : 0;
  }
  EXPECT_GT(patterns, 0); // some patterns do leave through a face's interior
  EXPECT_GT(weak, 0);     // and some through its edge only (a side exactly zero)
  EXPECT_GT(patterns, 0); // some patterns do leave through a face
  // FaceSides: each face's sides are those of its edges in FaceVertex's winding.
  const double s[6] = { 1, 2, 3, 4, 5, 6 }; // 01, 02, 03, 12, 13, 23
  auto edge = [&](int a, int b)
  {
    const int lo = std::min(a, b), hi = std::max(a, b);
    const int index[4][4] = { { -1, 0, 1, 2 }, { 0, -1, 3, 4 }, { 1, 3, -1, 5 }, { 2, 4, 5, -1 } };
    return (a < b ? 1.0 : -1.0) * s[index[lo][hi]];
  };
  double fs[4][3];
  tv::walk::FaceSides(s, fs);
  for (int f = 0; f < 4; ++f)
  {
    const int* v = vtkTetraMesh::FaceVertex[f];
    for (int k = 0; k < 3; ++k)
    {
      EXPECT_EQ(fs[f][k], edge(v[k], v[(k + 1) % 3])) << "face " << f << " edge " << k;
      // FaceEdge, from which FaceSides and the classes table are built (checked against
      // FaceVertex above).
      const double sign = tv::walk::FaceEdgeNegated[f][k] ? -1.0 : 1.0;
      EXPECT_EQ(fs[f][k], sign * s[tv::walk::FaceEdge[f][k]]) << "face " << f << " edge " << k;
    }
  }
}

// The walker's tet load (vector arithmetic where SSE2 is there) gives bit for bit the frame
// positions, the edge sides and the face classes of the scalar definitions: (a e_0 + b e_1) + c e_2
// in float per coordinate, x_i y_j - y_i x_j in double per edge. Random tets and rays, and rays
// through a vertex (sides exactly zero); the neighbours' ids as the records' entries define them.
TEST(CPURayCaster, TetLoadIsTheScalarDefinition)
{
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  tv::CPURayCaster::Impl impl;
  impl.Diag = 4.0;
  impl.Tets.resize(1);
  for (int k = 0; k < 4; ++k)
  {
    impl.Tets[0].V[k] = k;
    impl.Tets[0].N[k] = -1;
  }
  int zeros = 0;
  for (int trial = 0; trial < 20000; ++trial)
  {
    impl.P.assign(13, 0.0f); // 4 points and the unused float past them
    for (int i = 0; i < 12; ++i)
    {
      impl.P[i] = static_cast<float>(u(rng));
    }
    tv::cpu::RayWalker walker(impl);
    double origin[3], dir[3], zmin, zmax;
    for (int k = 0; k < 3; ++k)
    {
      dir[k] = u(rng);
      origin[k] = 3.0 * u(rng);
    }
    if (trial % 4 == 0)
    {
      // Every fourth ray runs along an axis through vertex 1: its frame is exact, the vertex
      // lies on the ray (its edges' sides are exactly 0).
      const int a = trial / 4 % 3;
      for (int k = 0; k < 3; ++k)
      {
        dir[k] = k == a ? 1.0 : 0.0;
        origin[k] = k == a ? -3.0 : impl.P[3 + k];
      }
    }
    ASSERT_TRUE(walker.SetRay(origin, dir, 0.0, 10.0, zmin, zmax));
    float X[4][3];
    for (int k = 0; k < 4; ++k)
    {
      const float* p = impl.Pt(k);
      const float a = p[0] - walker.O[0], b = p[1] - walker.O[1], c = p[2] - walker.O[2];
      for (int r = 0; r < 3; ++r)
      {
        const float ab = a * walker.E[r][0] + b * walker.E[r][1];
        X[k][r] = ab + c * walker.E[r][2];
      }
      float x[3];
      walker.ToFrame(k, x);
      for (int r = 0; r < 3; ++r)
      {
        ASSERT_EQ(x[r], X[k][r]) << "trial " << trial << " vertex " << k << " axis " << r;
      }
    }
    double s[6];
    int e = 0;
    for (int i = 0; i < 4; ++i)
    {
      for (int j = i + 1; j < 4; ++j)
      {
        s[e++] = static_cast<double>(X[i][0]) * X[j][1] - static_cast<double>(X[i][1]) * X[j][0];
      }
    }
    // Neighbour entries: a boundary, a neighbour (tet * 4 + face back) or a skipped one.
    int32_t entry[4];
    for (int k = 0; k < 4; ++k)
    {
      const int32_t n = static_cast<int32_t>(rng() % 1000000);
      const int kind = static_cast<int>(rng() % 3);
      entry[k] = kind == 0 ? -1 : (kind == 1 ? n : tv::CPURayCaster::Impl::NSkipped(n));
      impl.Tets[0].N[k] = entry[k];
    }
    walker.Skip = trial % 2 == 1;
    double expected[4][3], fs[4][3], z[4];
    int32_t nb[4];
    tv::walk::FaceSides(s, expected);
    const unsigned mask = walker.LoadTet(0, fs, z, nb);
    ASSERT_EQ(mask, tv::walk::FaceClasses(s)) << "trial " << trial;
    for (int f = 0; f < 4; ++f)
    {
      // A skipped neighbour is a boundary for a skipping ray, a neighbour for the others.
      const int32_t n = walker.Skip ? entry[f] : tv::CPURayCaster::Impl::NAny(entry[f]);
      ASSERT_EQ(nb[f], n >= 0 ? n >> 2 : -1) << "trial " << trial << " entry " << entry[f];
      ASSERT_EQ(z[f], static_cast<double>(X[f][2])) << "trial " << trial << " vertex " << f;
      for (int k = 0; k < 3; ++k)
      {
        ASSERT_EQ(std::signbit(fs[f][k]), std::signbit(expected[f][k]));
        ASSERT_EQ(fs[f][k], expected[f][k]) << "trial " << trial << " face " << f << " edge " << k;
        zeros += fs[f][k] == 0.0 ? 1 : 0;
      }
    }
  }
  EXPECT_GT(zeros, 0); // the rays through a vertex did give exact zeros
}
