// SPDX-License-Identifier: BSD-3-Clause
// vtkTetGenReader / vtkTetGenWriter: round trips, TetGen's own file variants, malformed files.
#include "tvErrorCapture.h"
#include "tvScenes.h"
#include "vtkTetGenReader.h"
#include "vtkTetGenWriter.h"
#include "vtkTetraMesh.h"

#include "vtkAbstractMapper.h"
#include "vtkCellArray.h"
#include "vtkCellData.h"
#include "vtkCellType.h"
#include "vtkCommand.h"
#include "vtkDoubleArray.h"
#include "vtkExecutive.h"
#include "vtkFieldData.h"
#include "vtkIdTypeArray.h"
#include "vtkIntArray.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkUnstructuredGrid.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

namespace
{
using tv::Text;

std::string Dir()
{
  const std::string d = std::string(TETRAVOLUME_CACHE_DIR) + "/tetgen_io_test";
  std::filesystem::create_directories(d);
  return d;
}

void WriteText(const std::string& path, const std::string& text)
{
  std::ofstream(path, std::ios::binary) << text;
}

/// Writes base.node / base.ele (and base.face when given); removes the ones not given.
std::string MakeFiles(const std::string& name, const std::string& node, const std::string& ele,
  const std::string& face = std::string())
{
  const std::string base = Dir() + "/" + name;
  WriteText(base + ".node", node);
  std::filesystem::remove(base + ".ele");
  std::filesystem::remove(base + ".face");
  if (!ele.empty())
  {
    WriteText(base + ".ele", ele);
  }
  if (!face.empty())
  {
    WriteText(base + ".face", face);
  }
  return base;
}

/// Reads base; returns the output, and the messages in `errors` / `warnings`.
vtkSmartPointer<vtkUnstructuredGrid> Read(
  const std::string& file, std::string* errors = nullptr, std::string* warnings = nullptr)
{
  vtkNew<vtkTetGenReader> r;
  vtkNew<tv::ErrorCapture> m;
  m->Watch(r);
  m->Watch(r->GetExecutive());
  r->SetFileName(file.c_str());
  r->Update();
  if (errors)
  {
    *errors = Text(m->Errors);
  }
  if (warnings)
  {
    *warnings = Text(m->Warnings);
  }
  vtkSmartPointer<vtkUnstructuredGrid> out = r->GetOutput();
  return out;
}

/// A grid mesh with a 1-component point array, a 3-component one, NaN and a cell array.
vtkSmartPointer<vtkUnstructuredGrid> SampleGrid()
{
  vtkSmartPointer<vtkUnstructuredGrid> g = tv::MakeGridMesh(3);
  vtkNew<vtkDoubleArray> vec;
  vec->SetName("velocity");
  vec->SetNumberOfComponents(3);
  vec->SetNumberOfTuples(g->GetNumberOfPoints());
  for (vtkIdType p = 0; p < g->GetNumberOfPoints(); ++p)
  {
    double x[3];
    g->GetPoint(p, x);
    vec->SetTuple3(p, std::sin(x[0]) / 3.0, x[1] * x[2] + 1e-300, -x[0] * 1e12);
  }
  g->GetPointData()->AddArray(vec);
  g->GetPointData()->GetArray("scalar")->SetComponent(5, 0, std::nan(""));
  vtkNew<vtkIntArray> mat;
  mat->SetName("material");
  mat->SetNumberOfTuples(g->GetNumberOfCells());
  for (vtkIdType c = 0; c < g->GetNumberOfCells(); ++c)
  {
    mat->SetValue(c, static_cast<int>(c % 7) - 3);
  }
  g->GetCellData()->AddArray(mat);
  return g;
}

void ExpectSameArray(vtkDataArray* a, vtkDataArray* b)
{
  ASSERT_NE(a, nullptr);
  ASSERT_NE(b, nullptr) << "array " << a->GetName() << " was not read back";
  ASSERT_EQ(a->GetNumberOfTuples(), b->GetNumberOfTuples());
  ASSERT_EQ(a->GetNumberOfComponents(), b->GetNumberOfComponents());
  for (vtkIdType i = 0; i < a->GetNumberOfTuples(); ++i)
  {
    for (int c = 0; c < a->GetNumberOfComponents(); ++c)
    {
      const double x = a->GetComponent(i, c), y = b->GetComponent(i, c);
      if (std::isnan(x))
      {
        EXPECT_TRUE(std::isnan(y)) << a->GetName() << " " << i;
      }
      else
      {
        EXPECT_EQ(x, y) << a->GetName() << " tuple " << i << " component " << c;
      }
    }
  }
}

void ExpectSameMesh(vtkUnstructuredGrid* a, vtkUnstructuredGrid* b)
{
  ASSERT_EQ(a->GetNumberOfPoints(), b->GetNumberOfPoints());
  ASSERT_EQ(a->GetNumberOfCells(), b->GetNumberOfCells());
  for (vtkIdType p = 0; p < a->GetNumberOfPoints(); ++p)
  {
    double x[3], y[3];
    a->GetPoint(p, x);
    b->GetPoint(p, y);
    for (int k = 0; k < 3; ++k)
    {
      ASSERT_EQ(x[k], y[k]) << "point " << p; // 17 digits: exact
    }
  }
  for (vtkIdType c = 0; c < a->GetNumberOfCells(); ++c)
  {
    ASSERT_EQ(b->GetCellType(c), VTK_TETRA);
    const vtkIdType *pa, *pb;
    vtkIdType na, nb;
    a->GetCellPoints(c, na, pa);
    b->GetCellPoints(c, nb, pb);
    ASSERT_EQ(na, nb);
    for (vtkIdType k = 0; k < na; ++k)
    {
      ASSERT_EQ(pa[k], pb[k]) << "cell " << c;
    }
  }
}
} // namespace

class TetGenRoundTrip : public ::testing::TestWithParam<int>
{
};

TEST_P(TetGenRoundTrip, WriteThenReadGivesTheSameMesh)
{
  vtkSmartPointer<vtkUnstructuredGrid> g = SampleGrid();
  const std::string base = Dir() + "/roundtrip" + std::to_string(GetParam());
  vtkNew<vtkTetGenWriter> w;
  w->SetInputData(g);
  w->SetFileName((base + ".node").c_str()); // the .node path names the pair
  w->SetIndexBase(GetParam());
  ASSERT_EQ(w->Write(), 1);
  std::string errors;
  for (const std::string& name : { base, base + ".node", base + ".ele" })
  {
    vtkSmartPointer<vtkUnstructuredGrid> r = Read(name, &errors);
    EXPECT_EQ(errors, "");
    ExpectSameMesh(g, r);
    ExpectSameArray(g->GetPointData()->GetArray("scalar"), r->GetPointData()->GetArray("scalar"));
    ExpectSameArray(
      g->GetPointData()->GetArray("velocity"), r->GetPointData()->GetArray("velocity"));
    ExpectSameArray(g->GetCellData()->GetArray("material"), r->GetCellData()->GetArray("material"));
    EXPECT_EQ(r->GetPointData()->GetNumberOfArrays(), 2);
    EXPECT_EQ(r->GetCellData()->GetNumberOfArrays(), 1);
  }
  // The index base is the one asked for.
  std::ifstream ele(base + ".ele");
  std::string line;
  while (std::getline(ele, line) && (line.empty() || line[0] == '#'))
  {
  }
  std::getline(ele, line);
  EXPECT_EQ(line.substr(0, 2), std::to_string(GetParam()) + " ");
}

INSTANTIATE_TEST_SUITE_P(IndexBase, TetGenRoundTrip, ::testing::Values(0, 1));

TEST(TetGenReader, TetGenStyleFilesWithCommentsMarkersAndFaces)
{
  // A cube corner split in 2 tets, as TetGen writes it: 1-based, comments, blank lines,
  // one point attribute and a marker, one region attribute, a .face with markers.
  const std::string node = "# a comment\n\n5  3  1  1\n"
                           "   1    0 0 0   0.5   1\n"
                           "   2    1 0 0   1.5   1   # trailing comment\n"
                           "\n"
                           "   3    0 1 0   2.5   0\n"
                           "   4    0 0 1   3.5   1\n"
                           "   5    1 1 1   4.5   -1\n";
  const std::string ele = "2 4 1\n 1  1 2 3 4  7\n 2  2 3 4 5  -2.5\n# Generated by tetgen\n";
  const std::string face = "2 1\n1 1 2 3 5\n2 2 3 5 6\n";
  const std::string base = MakeFiles("tetgenstyle", node, ele, face);
  std::string errors;
  vtkSmartPointer<vtkUnstructuredGrid> g = Read(base, &errors);
  ASSERT_EQ(errors, "");
  ASSERT_EQ(g->GetNumberOfPoints(), 5);
  ASSERT_EQ(g->GetNumberOfCells(), 2);
  double x[3];
  g->GetPoint(4, x);
  EXPECT_EQ(x[0], 1.0);
  EXPECT_EQ(x[2], 1.0);
  const vtkIdType* ids;
  vtkIdType n;
  g->GetCellPoints(1, n, ids);
  ASSERT_EQ(n, 4);
  EXPECT_EQ(ids[0], 1); // 1-based in the file, 0-based in VTK
  EXPECT_EQ(ids[3], 4);
  vtkDataArray* a = g->GetPointData()->GetArray("attribute");
  ASSERT_NE(a, nullptr);
  EXPECT_EQ(a->GetComponent(3, 0), 3.5);
  vtkDataArray* m = g->GetPointData()->GetArray("boundary_marker");
  ASSERT_NE(m, nullptr);
  EXPECT_EQ(m->GetComponent(4, 0), -1.0);
  vtkDataArray* r = g->GetCellData()->GetArray("region");
  ASSERT_NE(r, nullptr);
  EXPECT_EQ(r->GetComponent(1, 0), -2.5);
  auto* fp = vtkIdTypeArray::SafeDownCast(g->GetFieldData()->GetArray("face_points"));
  ASSERT_NE(fp, nullptr);
  ASSERT_EQ(fp->GetNumberOfTuples(), 2);
  EXPECT_EQ(fp->GetComponent(1, 2), 4.0);
  ASSERT_NE(g->GetFieldData()->GetArray("face_marker"), nullptr);
  EXPECT_EQ(g->GetFieldData()->GetArray("face_marker")->GetComponent(1, 0), 6.0);
}

TEST(TetGenReader, SeveralUnnamedAttributesAndShortHeaders)
{
  // Header fields after the count may be left out (dimension 3, no attributes, no markers).
  const std::string node = "4 3 2\n0 0 0 0 1 2\n1 1 0 0 3 4\n2 0 1 0 5 6\n3 0 0 1 7 8\n";
  const std::string ele = "1\n0 0 1 2 3\n";
  std::string errors;
  vtkSmartPointer<vtkUnstructuredGrid> g = Read(MakeFiles("short", node, ele), &errors);
  ASSERT_EQ(errors, "");
  ASSERT_EQ(g->GetNumberOfCells(), 1);
  ASSERT_NE(g->GetPointData()->GetArray("attribute_1"), nullptr);
  EXPECT_EQ(g->GetPointData()->GetArray("attribute_1")->GetComponent(2, 0), 6.0);
  EXPECT_EQ(g->GetCellData()->GetNumberOfArrays(), 0);
}

TEST(TetGenReader, NodeWithoutEleGivesPointsAndAWarning)
{
  std::string errors, warnings;
  vtkSmartPointer<vtkUnstructuredGrid> g =
    Read(MakeFiles("pointsonly", "2 3 0 0\n1 0 0 0\n2 1 1 1\n", ""), &errors, &warnings);
  EXPECT_EQ(errors, "");
  EXPECT_NE(warnings.find(".ele"), std::string::npos) << warnings;
  EXPECT_EQ(g->GetNumberOfPoints(), 2);
  EXPECT_EQ(g->GetNumberOfCells(), 0);
}

struct Malformed
{
  const char* Name;
  const char* Node;
  const char* Ele;
  const char* Face;
  const char* File;     // the file the error must name
  const char* Expected; // text the error must contain (with the line number)
};

class TetGenMalformed : public ::testing::TestWithParam<Malformed>
{
};

const char* GoodNode = "4 3 0 0\n1 0 0 0\n2 1 0 0\n3 0 1 0\n4 0 0 1\n";
const char* GoodEle = "1 4 0\n1 1 2 3 4\n";

TEST_P(TetGenMalformed, ErrorNamesFileAndLine)
{
  const Malformed& c = GetParam();
  const std::string base = MakeFiles(c.Name, c.Node, c.Ele, c.Face);
  std::string errors;
  vtkSmartPointer<vtkUnstructuredGrid> g = Read(base, &errors);
  EXPECT_NE(errors.find(base + c.File), std::string::npos) << errors;
  EXPECT_NE(errors.find(c.Expected), std::string::npos)
    << "expected '" << c.Expected << "' in: " << errors;
  EXPECT_EQ(g->GetNumberOfCells(), 0);
  EXPECT_EQ(g->GetNumberOfPoints(), 0);
}

INSTANTIATE_TEST_SUITE_P(Files, TetGenMalformed,
  ::testing::Values(Malformed{ "wrongcount", "4 3 0 0\n1 0 0 0\n2 1 0\n3 0 1 0\n4 0 0 1\n", GoodEle,
                      "", ".node", "line 3: expected 4 values (index, x, y, z), found 3" },
    Malformed{ "notanumber", "# header next\n4 3 0 0\n1 0 0 0\n2 1 zero 0\n3 0 1 0\n4 0 0 1\n",
      GoodEle, "", ".node", "line 4: expected a number (y), found 'zero'" },
    Malformed{ "nancoord", "4 3 0 0\n1 0 0 0\n2 1 0 0\n3 0 nan 0\n4 0 0 1\n", GoodEle, "", ".node",
      "line 4: expected a finite number (y), found 'nan'" },
    Malformed{ "outofrange", GoodNode, "1 4 0\n\n1 1 2 3 9\n", "", ".ele",
      "line 3: node index 9 of tetrahedron 1 is out of range: expected 1 to 4" },
    Malformed{ "zerobasedref", GoodNode, "1 4 0\n1 0 1 2 3\n", "", ".ele",
      "line 2: node index 0 of tetrahedron 1 is out of range" },
    Malformed{ "truncatednode", "4 3 0 0\n1 0 0 0\n2 1 0 0\n", GoodEle, "", ".node",
      "unexpected end of file (truncated?) after line 3: expected point 3 of 4" },
    Malformed{ "truncatedele", GoodNode, "3 4 0\n1 1 2 3 4\n", "", ".ele",
      "after line 2: expected tetrahedron 2 of 3" },
    Malformed{ "emptynode", "", GoodEle, "", ".node", "after line 0: expected the header" },
    Malformed{ "dimension2", "4 2 0 0\n1 0 0\n", GoodEle, "", ".node",
      "line 1: expected dimension in [3, 3], found 2" },
    Malformed{
      "negativecount", "-4 3 0 0\n", GoodEle, "", ".node", "line 1: expected #points in [0, " },
    Malformed{ "hugecount", "99999999999999999999 3 0 0\n", GoodEle, "", ".node",
      "line 1: expected an integer #points, found '99999999999999999999'" },
    Malformed{ "badfirstindex", "4 3 0 0\n5 0 0 0\n", GoodEle, "", ".node",
      "line 2: expected the first point index to be 0 or 1, found 5" },
    Malformed{ "skippedindex", "4 3 0 0\n1 0 0 0\n2 1 0 0\n4 0 1 0\n5 0 0 1\n", GoodEle, "",
      ".node", "line 4: expected point index 3, found 4" },
    Malformed{ "fractionalindex", GoodNode, "1 4 0\n1 1 2.5 3 4\n", "", ".ele",
      "line 2: expected an integer (node index), found '2.5'" },
    Malformed{ "badnodespertet", GoodNode, "1 5 0\n1 1 2 3 4 1\n", "", ".ele",
      "line 1: expected 4 or 10 nodes per tetrahedron, found 5" },
    Malformed{ "missingregion", GoodNode, "1 4 1\n1 1 2 3 4\n", "", ".ele",
      "line 2: expected 6 values (index, 4 nodes, 1 region attribute(s)), found 5" },
    Malformed{ "badmarker", "4 3 0 1\n1 0 0 0 1\n2 1 0 0 x\n", GoodEle, "", ".node",
      "line 3: expected an integer (boundary marker), found 'x'" },
    Malformed{ "longheader", "4 3 0 0 7\n", GoodEle, "", ".node",
      "line 1: expected 4 values (#points, dimension, #attributes, #boundary markers), found 5" },
    Malformed{ "badface", GoodNode, GoodEle, "1 0\n1 1 2 7\n", ".face",
      "line 2: node index 7 of face 1 is out of range" }),
  [](const ::testing::TestParamInfo<Malformed>& i) { return std::string(i.param.Name); });

TEST(TetGenReader, MissingNodeFileIsAnError)
{
  const std::string base = Dir() + "/does_not_exist";
  std::string errors;
  vtkSmartPointer<vtkUnstructuredGrid> g = Read(base + ".ele", &errors);
  EXPECT_NE(errors.find(base + ".node: cannot open the file"), std::string::npos) << errors;
}

TEST(TetGenReader, GarbageNeverCrashes)
{
  // Random corruptions of a valid pair: each read either succeeds with a valid mesh or fails
  // with an error naming a line; it never crashes, hangs or reads out of range.
  vtkNew<vtkTetGenWriter> w;
  w->SetInputData(SampleGrid());
  const std::string good = Dir() + "/garbage_source";
  w->SetFileName(good.c_str());
  ASSERT_EQ(w->Write(), 1);
  std::string node, ele;
  {
    std::ifstream a(good + ".node"), b(good + ".ele");
    node.assign(std::istreambuf_iterator<char>(a), {});
    ele.assign(std::istreambuf_iterator<char>(b), {});
  }
  std::mt19937 rng(12345);
  const char alphabet[] = "0123456789 -+.e#\nxnai\t\0\xff";
  int failures = 0;
  const char* env = std::getenv("TV_FUZZ_ITERATIONS"); // ./run fuzz style: more when asked
  const int trials = env && std::atoi(env) > 120 ? std::atoi(env) : 120;
  for (int trial = 0; trial < trials; ++trial)
  {
    std::string n = node, e = ele;
    std::string& target = trial % 2 ? n : e;
    const int edits = 1 + static_cast<int>(rng() % 4);
    for (int k = 0; k < edits; ++k)
    {
      const size_t at = rng() % target.size();
      switch (rng() % 3)
      {
        case 0:
          target[at] = alphabet[rng() % (sizeof(alphabet) - 1)];
          break;
        case 1:
          target.erase(at, 1 + rng() % 40);
          break;
        default:
          target.resize(at);
          break; // truncation
      }
      if (target.empty())
      {
        break;
      }
    }
    const std::string base = MakeFiles("garbage", n, e.empty() ? std::string(" ") : e);
    std::string errors;
    vtkSmartPointer<vtkUnstructuredGrid> g = Read(base, &errors);
    if (!errors.empty())
    {
      ++failures;
      EXPECT_NE(errors.find("line "), std::string::npos) << errors;
      EXPECT_EQ(g->GetNumberOfCells(), 0);
      continue;
    }
    for (vtkIdType c = 0; c < g->GetNumberOfCells(); ++c)
    {
      const vtkIdType* ids;
      vtkIdType np;
      g->GetCellPoints(c, np, ids);
      ASSERT_EQ(np, 4);
      for (int k = 0; k < 4; ++k)
      {
        ASSERT_GE(ids[k], 0);
        ASSERT_LT(ids[k], g->GetNumberOfPoints());
      }
    }
  }
  EXPECT_GT(failures, trials / 2); // most corruptions must be caught, not read as a different mesh
}

TEST(TetGenWriter, NonTetCellIsAnErrorAndWritesNothing)
{
  vtkNew<vtkUnstructuredGrid> g;
  vtkNew<vtkPoints> p;
  for (int i = 0; i < 8; ++i)
  {
    p->InsertNextPoint(i & 1, (i >> 1) & 1, (i >> 2) & 1);
  }
  g->SetPoints(p);
  vtkIdType tet[4] = { 0, 1, 2, 4 };
  vtkIdType hex[8] = { 0, 1, 3, 2, 4, 5, 7, 6 };
  g->InsertNextCell(VTK_TETRA, 4, tet);
  g->InsertNextCell(VTK_HEXAHEDRON, 8, hex);
  const std::string base = Dir() + "/nontet";
  std::filesystem::remove(base + ".node");
  vtkNew<vtkTetGenWriter> w;
  vtkNew<tv::ErrorCapture> m;
  m->Watch(w);
  w->SetInputData(g);
  w->SetFileName(base.c_str());
  EXPECT_EQ(w->Write(), 0);
  EXPECT_NE(Text(m->Errors).find("Cell 1 is of VTK type 12, not a tetrahedron"), std::string::npos)
    << Text(m->Errors);
  EXPECT_FALSE(std::filesystem::exists(base + ".node"));
}

TEST(TetGenWriter, UnwritablePathIsAnError)
{
  vtkNew<vtkTetGenWriter> w;
  vtkNew<tv::ErrorCapture> m;
  m->Watch(w);
  w->SetInputData(tv::MakeGridMesh(1));
  w->SetFileName((Dir() + "/no/such/dir/mesh").c_str());
  EXPECT_EQ(w->Write(), 0);
  EXPECT_NE(Text(m->Errors).find("Cannot open"), std::string::npos) << Text(m->Errors);
}

TEST(TetGenReader, ReadsTetGensOwnOutput)
{
  // Testing/Data/tetgen: `tetgen -pq1.4a0.02AQ cube.poly` (the unit cube).
  std::string errors;
  vtkSmartPointer<vtkUnstructuredGrid> g = Read(tv::DataFile("tetgen/cube.1.node"), &errors);
  ASSERT_EQ(errors, "");
  ASSERT_EQ(g->GetNumberOfPoints(), 75);
  ASSERT_EQ(g->GetNumberOfCells(), 153);
  vtkNew<vtkTetraMesh> mesh;
  mesh->SetScalarMode(VTK_SCALAR_MODE_USE_CELL_FIELD_DATA);
  mesh->SetArrayAccessMode(VTK_GET_ARRAY_BY_NAME);
  mesh->SetArrayName("region");
  ASSERT_TRUE(mesh->Build(g));
  double volume = 0.0;
  for (vtkIdType t = 0; t < mesh->GetNumberOfTets(); ++t)
  {
    EXPECT_GT(mesh->GetTetSignedVolume(t), 0.0);
    volume += mesh->GetTetSignedVolume(t);
  }
  EXPECT_NEAR(volume, 1.0, 1e-12);
  EXPECT_EQ(mesh->GetReport().BoundaryFaces, 144);
  vtkDataArray* region = g->GetCellData()->GetArray("region");
  ASSERT_NE(region, nullptr);
  EXPECT_EQ(region->GetRange()[0], 1.0);
  EXPECT_EQ(region->GetRange()[1], 1.0);
  vtkDataArray* faces = g->GetFieldData()->GetArray("face_points");
  vtkDataArray* markers = g->GetFieldData()->GetArray("face_marker");
  ASSERT_NE(faces, nullptr);
  ASSERT_NE(markers, nullptr);
  EXPECT_EQ(faces->GetNumberOfTuples(), 144);
  EXPECT_EQ(markers->GetRange()[0], 1.0);
  EXPECT_EQ(markers->GetRange()[1], 6.0);
  // Every boundary face of the mesh lies on the cube's side its marker names.
  for (vtkIdType f = 0; f < faces->GetNumberOfTuples(); ++f)
  {
    const int side = static_cast<int>(markers->GetComponent(f, 0)); // 1: z=0 ... 6: x=0
    static const int axis[7] = { -1, 2, 2, 1, 0, 1, 0 };
    static const double at[7] = { 0, 0, 1, 0, 1, 1, 0 };
    for (int k = 0; k < 3; ++k)
    {
      double x[3];
      g->GetPoint(static_cast<vtkIdType>(faces->GetComponent(f, k)), x);
      EXPECT_EQ(x[axis[side]], at[side]) << "face " << f << " marker " << side;
    }
  }
}
