// SPDX-License-Identifier: BSD-3-Clause
// vtkTetraXMLUnstructuredGridReader and vtkTetraXMLPUnstructuredGridReader read .vtu and .pvtu
// files whose appended data is raw binary (vtkXMLUnstructuredGridWriter's default), also where
// the process's expat defers reparsing and VTK's own readers fail on them.
#include "vtkTetraXMLPUnstructuredGridReader.h"
#include "vtkTetraXMLUnstructuredGridReader.h"

#include "vtkCellData.h"
#include "vtkDataArray.h"
#include "vtkDoubleArray.h"
#include "vtkIntArray.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkUnstructuredGrid.h"
#include "vtkXMLPUnstructuredGridWriter.h"
#include "vtkXMLUnstructuredGridReader.h"
#include "vtkXMLUnstructuredGridWriter.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <unistd.h>

namespace
{
/// n^3 cubes of 5 tets, a point field and a cell field; large enough that the raw appended
/// block spans many of the parser's 4 KiB reads.
vtkSmartPointer<vtkUnstructuredGrid> MakeGrid(int n)
{
  auto g = vtkSmartPointer<vtkUnstructuredGrid>::New();
  vtkNew<vtkPoints> pts;
  vtkNew<vtkDoubleArray> f;
  f->SetName("temperature");
  auto id = [n](int i, int j, int k)
  { return static_cast<vtkIdType>((k * (n + 1) + j) * (n + 1) + i); };
  for (int k = 0; k <= n; ++k)
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i <= n; ++i)
      {
        pts->InsertNextPoint(i, j, k);
        f->InsertNextValue(std::sin(0.3 * i) + 0.1 * j * k);
      }
  g->SetPoints(pts);
  vtkNew<vtkIntArray> material;
  material->SetName("material");
  const int tets[5][4] = { { 0, 1, 3, 4 }, { 1, 2, 3, 6 }, { 1, 4, 5, 6 }, { 3, 4, 6, 7 },
    { 1, 3, 4, 6 } };
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
      {
        const vtkIdType c[8] = { id(i, j, k), id(i + 1, j, k), id(i + 1, j + 1, k), id(i, j + 1, k),
          id(i, j, k + 1), id(i + 1, j, k + 1), id(i + 1, j + 1, k + 1), id(i, j + 1, k + 1) };
        for (const auto& t : tets)
        {
          const vtkIdType ids[4] = { c[t[0]], c[t[1]], c[t[2]], c[t[3]] };
          g->InsertNextCell(VTK_TETRA, 4, ids);
          material->InsertNextValue((i + j + k) % 3);
        }
      }
  g->GetPointData()->AddArray(f);
  g->GetCellData()->AddArray(material);
  return g;
}

std::string TempName(const std::string& stem)
{
  return "/tmp/tvrawxml-" + std::to_string(getpid()) + "-" + stem;
}

void ExpectSame(vtkUnstructuredGrid* a, vtkUnstructuredGrid* b)
{
  ASSERT_EQ(a->GetNumberOfPoints(), b->GetNumberOfPoints());
  ASSERT_EQ(a->GetNumberOfCells(), b->GetNumberOfCells());
  vtkDataArray* fa = a->GetPointData()->GetArray("temperature");
  vtkDataArray* fb = b->GetPointData()->GetArray("temperature");
  ASSERT_NE(fb, nullptr);
  for (vtkIdType p = 0; p < a->GetNumberOfPoints(); p += 7)
  {
    ASSERT_EQ(fa->GetTuple1(p), fb->GetTuple1(p)) << "point " << p;
  }
  vtkDataArray* ma = a->GetCellData()->GetArray("material");
  vtkDataArray* mb = b->GetCellData()->GetArray("material");
  ASSERT_NE(mb, nullptr);
  for (vtkIdType c = 0; c < a->GetNumberOfCells(); c += 5)
  {
    ASSERT_EQ(ma->GetTuple1(c), mb->GetTuple1(c)) << "cell " << c;
  }
}
// `w` writes `grid` to `file` in appended mode, raw binary after <AppendedData
// encoding="raw">; what Write returns.
template <class Writer>
int WriteRawAppended(Writer* w, vtkUnstructuredGrid* grid, const std::string& file)
{
  w->SetFileName(file.c_str());
  w->SetInputData(grid);
  w->SetDataModeToAppended();
  w->EncodeAppendedDataOff();
  return w->Write();
}
} // namespace

TEST(XMLRawAppended, VtuReadsWhateverTheExpat)
{
  auto grid = MakeGrid(12);
  const std::string file = TempName("grid.vtu");
  vtkNew<vtkXMLUnstructuredGridWriter> w;
  ASSERT_EQ(WriteRawAppended(w.Get(), grid, file), 1);

  vtkNew<vtkTetraXMLUnstructuredGridReader> r;
  r->SetFileName(file.c_str());
  r->Update();
  ExpectSame(grid, r->GetOutput());

  // What VTK's own reader does with the same file in this process (said, not asserted: it
  // depends on the expat and the VTK installed).
  vtkNew<vtkXMLUnstructuredGridReader> plain;
  plain->SetFileName(file.c_str());
  plain->SetReadFromInputString(false);
  vtkObject::GlobalWarningDisplayOff();
  plain->Update();
  vtkObject::GlobalWarningDisplayOn();
  std::cout << "expat reparse deferral: "
            << (vtkTetraXMLUnstructuredGridReader::ExpatHasReparseDeferral() ? "yes" : "no")
            << "; vtkXMLUnstructuredGridReader read " << plain->GetOutput()->GetNumberOfCells()
            << " of " << grid->GetNumberOfCells() << " cells\n";
  std::remove(file.c_str());
}

TEST(XMLRawAppended, PvtuPiecesReadWhateverTheExpat)
{
  auto grid = MakeGrid(10);
  const std::string file = TempName("grid.pvtu");
  vtkNew<vtkXMLPUnstructuredGridWriter> w;
  // Data set as input (no upstream that splits it), each piece file holds the whole grid.
  w->SetNumberOfPieces(2);
  w->SetStartPiece(0);
  w->SetEndPiece(1);
  ASSERT_EQ(WriteRawAppended(w.Get(), grid, file), 1);

  vtkNew<vtkTetraXMLPUnstructuredGridReader> r;
  r->SetFileName(file.c_str());
  r->Update();
  EXPECT_EQ(r->GetNumberOfPieces(), 2);
  EXPECT_EQ(r->GetOutput()->GetNumberOfCells(), 2 * grid->GetNumberOfCells());
  ASSERT_NE(r->GetOutput()->GetPointData()->GetArray("temperature"), nullptr);
  ASSERT_NE(r->GetOutput()->GetCellData()->GetArray("material"), nullptr);
  double range[2];
  r->GetOutput()->GetPointData()->GetArray("temperature")->GetRange(range);
  double expected[2];
  grid->GetPointData()->GetArray("temperature")->GetRange(expected);
  EXPECT_EQ(range[0], expected[0]);
  EXPECT_EQ(range[1], expected[1]);
  for (int p = 0; p < 2; ++p)
  {
    std::remove((TempName("grid_") + std::to_string(p) + ".vtu").c_str());
  }
  std::remove(file.c_str());
}
