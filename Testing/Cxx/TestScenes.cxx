// SPDX-License-Identifier: BSD-3-Clause
// Every scene of the registry builds, with the array it names, a usable property and a
// camera path whose first two views differ; tet counts of the design's table.
#include "tvScenes.h"
#include "vtkTetraMesh.h"

#include "vtkAbstractMapper.h"
#include "vtkCellData.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkUnstructuredGrid.h"
#include "vtkVolumeProperty.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>

TEST(Scenes, StandardNamesAreTheDesignTable)
{
  const std::vector<std::string> expected = { "grid16", "grid32", "bluntfin", "loxpost",
    "combustion", "torus" };
  EXPECT_EQ(tv::StandardSceneNames(), expected);
}

TEST(Scenes, LargeScenesOnlyWhenNamed)
{
  const std::vector<std::string> large = tv::LargeSceneNames();
  EXPECT_EQ(large, std::vector<std::string>{ "big10m" });
  for (const auto& list :
    { tv::StandardSceneNames(), tv::StabilitySceneNames(), tv::AllSceneNames() })
  {
    EXPECT_EQ(std::count(list.begin(), list.end(), "big10m"), 0);
  }
}

TEST(Scenes, DataAndCacheFoldersFollowTheEnvironment)
{
  const std::string data = tv::DataDir(), cache = tv::CacheDir();
  setenv("TETRAVOLUME_DATA_DIR", "/nonexistent/data", 1);
  setenv("TETRAVOLUME_CACHE_DIR", "/nonexistent/cache", 1);
  EXPECT_EQ(tv::DataFile("bluntfin/x.bin"), "/nonexistent/data/bluntfin/x.bin");
  EXPECT_EQ(tv::CacheDir(), "/nonexistent/cache");
  tv::Scene s;
  std::string error;
  EXPECT_FALSE(tv::MakeScene("bluntfin", s, error));
  EXPECT_NE(error.find("/nonexistent/data"), std::string::npos) << error;
  unsetenv("TETRAVOLUME_DATA_DIR");
  unsetenv("TETRAVOLUME_CACHE_DIR");
  EXPECT_EQ(tv::DataDir(), data);
  EXPECT_EQ(tv::CacheDir(), cache);
}

TEST(Scenes, DesignTetCounts)
{
  const std::pair<const char*, vtkIdType> counts[] = { { "grid16", 24576 }, { "grid32", 196608 },
    { "bluntfin", 224874 }, { "combustion", 258048 } };
  for (const auto& c : counts)
  {
    tv::Scene s;
    std::string error;
    ASSERT_TRUE(tv::MakeScene(c.first, s, error)) << error;
    EXPECT_EQ(s.Grid->GetNumberOfCells(), c.second) << c.first;
  }
}

TEST(Scenes, StabilityScenesBuildAndValidate)
{
  for (const auto& name : tv::StabilitySceneNames())
  {
    tv::Scene s;
    std::string error;
    ASSERT_TRUE(tv::MakeScene(name, s, error)) << name << ": " << error;
    ASSERT_TRUE(s.Property) << name;
    vtkNew<vtkTetraMesh> mesh;
    ASSERT_TRUE(tv::BuildSceneMesh(s, mesh)) << name;
    const tv::CameraPose a = s.Pose(0), b = s.Pose(1);
    double d = 0;
    for (int k = 0; k < 3; ++k)
      d += std::fabs(a.Position[k] - b.Position[k]) + std::fabs(a.FocalPoint[k] - b.FocalPoint[k]);
    EXPECT_GT(d, 0.0) << name << ": the first two views are the same";
    EXPECT_LT(a.Near, a.Far) << name;
  }
}

TEST(Scenes, StabilityScenesHaveTheirDefects)
{
  std::string e;
  tv::Scene s;
  auto meshOf = [](const tv::Scene& sc)
  {
    vtkSmartPointer<vtkTetraMesh> m = vtkSmartPointer<vtkTetraMesh>::New();
    m->SetScalarMode(VTK_SCALAR_MODE_USE_POINT_FIELD_DATA);
    m->SetArrayAccessMode(VTK_GET_ARRAY_BY_NAME);
    m->SetArrayName(sc.Array.c_str());
    m->Build(sc.Grid);
    return m;
  };
  ASSERT_TRUE(tv::MakeScene("slivers", s, e)) << e;
  EXPECT_GT(meshOf(s)->GetReport().DegenerateTets, 0);
  ASSERT_TRUE(tv::MakeScene("mixed", s, e)) << e;
  auto mixed = meshOf(s);
  EXPECT_GT(mixed->GetReport().NonTetraCells, 0);
  EXPECT_GT(mixed->GetReport().DroppedLowerDimCells, 0);
  ASSERT_TRUE(tv::MakeScene("nanscalars", s, e)) << e;
  EXPECT_GT(meshOf(s)->GetReport().NaNScalars, 0);
  ASSERT_TRUE(tv::MakeScene("scales", s, e)) << e;
  double b[6];
  s.Grid->GetBounds(b);
  EXPECT_GE(b[0], 1e6);
}
