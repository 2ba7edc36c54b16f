// SPDX-License-Identifier: BSD-3-Clause
#include "vtkTetGenTetrahedralize.h"

#include "tvTetVolume.h"

#include "vtkCellArray.h"
#include "vtkCellData.h"
#include "vtkCellType.h"
#include "vtkDoubleArray.h"
#include "vtkIdList.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkPointSet.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkUnstructuredGrid.h"

#include "tetgen.h"
#include "tvTetGenRun.h"

#include <cmath>
#include <sstream>
#include <unordered_map>
#include <vector>

vtkStandardNewMacro(vtkTetGenTetrahedralize);

vtkTetGenTetrahedralize::vtkTetGenTetrahedralize() = default;

vtkTetGenTetrahedralize::~vtkTetGenTetrahedralize()
{
  this->SetExtraSwitches(nullptr);
}

int vtkTetGenTetrahedralize::FillInputPortInformation(int, vtkInformation* info)
{
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkPointSet");
  return 1;
}

namespace
{
/// The last lines of TetGen's output, for an error message.
std::string Tail(const std::string& text, int lines)
{
  size_t at = text.size();
  while (at > 0 && (text[at - 1] == '\n' || text[at - 1] == ' '))
  {
    --at;
  }
  const size_t end = at;
  for (int n = 0; n < lines && at > 0; ++n)
  {
    at = text.rfind('\n', at - 1);
    if (at == std::string::npos)
    {
      at = 0;
      break;
    }
  }
  std::string t = text.substr(at, end - at);
  while (!t.empty() && t[0] == '\n')
  {
    t.erase(0, 1);
  }
  return t;
}
/// Enough finite points with an extent along every axis (false with `error` otherwise).
bool CheckPoints(vtkPointSet* input, std::string& error)
{
  std::ostringstream msg;
  const vtkIdType np = input ? input->GetNumberOfPoints() : 0;
  if (np < 4)
  {
    msg << "The input has " << np << " points; at least 4 are needed.";
    error = msg.str();
    return false;
  }
  if (np > 0x7fffffff / 3)
  {
    msg << "The input has " << np << " points, more than TetGen can index.";
    error = msg.str();
    return false;
  }
  for (vtkIdType p = 0; p < np; ++p)
  {
    const double* x = input->GetPoint(p);
    if (!std::isfinite(x[0]) || !std::isfinite(x[1]) || !std::isfinite(x[2]))
    {
      msg << "Point " << p << " has a non-finite coordinate.";
      error = msg.str();
      return false;
    }
  }
  double bounds[6];
  input->GetBounds(bounds);
  for (int a = 0; a < 3; ++a)
  {
    if (!(bounds[2 * a + 1] > bounds[2 * a]))
    {
      msg << "The points have no extent along "
          << "xyz"[a] << ": they enclose no volume.";
      error = msg.str();
      return false;
    }
  }
  return true;
}

/// How often each (undirected) edge of a surface is used, and by which polygon last.
struct EdgeUse
{
  int Count = 0;
  vtkIdType Poly = -1;
};

/**
 * The edges of the surface's polygons, with the points they use marked 0 in `local`; false
 * with `error` for a polygon of fewer than 3 points, a point out of range or a repeated one.
 */
bool CountEdges(vtkPolyData* surface, vtkIdType np, std::unordered_map<uint64_t, EdgeUse>& edges,
  std::vector<vtkIdType>& local, std::string& error)
{
  std::ostringstream msg;
  edges.reserve(static_cast<size_t>(3 * surface->GetNumberOfPolys()));
  vtkCellArray* polys = surface->GetPolys();
  vtkNew<vtkIdList> ids;
  vtkIdType poly = 0;
  for (polys->InitTraversal(); polys->GetNextCell(ids); ++poly)
  {
    const vtkIdType n = ids->GetNumberOfIds();
    if (n < 3)
    {
      msg << "Polygon " << poly << " has " << n << " points; a facet needs at least 3.";
      error = msg.str();
      return false;
    }
    for (vtkIdType k = 0; k < n; ++k)
    {
      vtkIdType a = ids->GetId(k), b = ids->GetId((k + 1) % n);
      if (a < 0 || a >= np || b < 0 || b >= np)
      {
        msg << "Polygon " << poly << " refers to point " << (a < 0 || a >= np ? a : b)
            << ", out of range [0, " << np - 1 << "].";
        error = msg.str();
        return false;
      }
      if (a == b)
      {
        msg << "Polygon " << poly << " repeats point " << a << " (a degenerate edge).";
        error = msg.str();
        return false;
      }
      if (a > b)
      {
        std::swap(a, b);
      }
      EdgeUse& e = edges[(static_cast<uint64_t>(a) << 32) | static_cast<uint64_t>(b)];
      ++e.Count;
      e.Poly = poly;
      local[static_cast<size_t>(a)] = 0;
      local[static_cast<size_t>(b)] = 0;
    }
  }
  return true;
}

/**
 * Closedness of a surface: every (undirected) edge is used by exactly two polygons. Marks
 * the points the polygons use 0 in `local`; false with `error` naming the first bad edge.
 */
bool CheckClosedSurface(
  vtkPolyData* surface, vtkIdType np, std::vector<vtkIdType>& local, std::string& error)
{
  std::ostringstream msg;
  if (surface->GetNumberOfStrips() > 0)
  {
    msg << "The surface has " << surface->GetNumberOfStrips()
        << " triangle strips; convert them first (vtkTriangleFilter).";
    error = msg.str();
    return false;
  }
  std::unordered_map<uint64_t, EdgeUse> edges;
  if (!CountEdges(surface, np, edges, local, error))
  {
    return false;
  }
  vtkIdType open = 0, nonManifold = 0;
  uint64_t firstOpen = 0, firstNonManifold = 0;
  vtkIdType openPoly = -1, nonManifoldPoly = -1;
  for (const auto& e : edges)
  {
    if (e.second.Count == 1 && open++ == 0)
    {
      firstOpen = e.first;
      openPoly = e.second.Poly;
    }
    else if (e.second.Count > 2 && nonManifold++ == 0)
    {
      firstNonManifold = e.first;
      nonManifoldPoly = e.second.Poly;
    }
  }
  if (open == 0 && nonManifold == 0)
  {
    return true;
  }
  msg << "The surface is not closed: ";
  if (open > 0)
  {
    msg << open << " edges belong to one polygon only (first: edge " << (firstOpen >> 32) << "-"
        << (firstOpen & 0xffffffffu) << " of polygon " << openPoly << ")";
  }
  if (nonManifold > 0)
  {
    msg << (open > 0 ? "; " : "") << nonManifold
        << " edges belong to more than two polygons (first: edge " << (firstNonManifold >> 32)
        << "-" << (firstNonManifold & 0xffffffffu) << " of polygon " << nonManifoldPoly << ")";
  }
  msg << ". Every edge must be shared by exactly two polygons (merge duplicate points with "
         "vtkCleanPolyData, fill holes with vtkFillHolesFilter).";
  error = msg.str();
  return false;
}

/**
 * TetGen's input: the points marked 0 in `local` (all of a point set, those the polygons of
 * a surface use), renumbered in `local`, with their input ids in `used`; the polygons of
 * `surface` (nullptr for a point set) as facets.
 */
void FillTetGenInput(vtkPointSet* input, vtkPolyData* surface, std::vector<vtkIdType>& local,
  std::vector<vtkIdType>& used, tetgenio& in)
{
  const vtkIdType np = input->GetNumberOfPoints();
  for (vtkIdType p = 0; p < np; ++p)
  {
    if (local[static_cast<size_t>(p)] == 0)
    {
      local[static_cast<size_t>(p)] = static_cast<vtkIdType>(used.size());
      used.push_back(p);
    }
  }
  in.numberofpoints = static_cast<int>(used.size());
  in.pointlist = new REAL[3 * used.size()];
  for (size_t i = 0; i < used.size(); ++i)
  {
    input->GetPoint(used[i], in.pointlist + 3 * i);
  }
  if (!surface)
  {
    return;
  }
  vtkCellArray* polys = surface->GetPolys();
  in.numberoffacets = static_cast<int>(polys->GetNumberOfCells());
  in.facetlist = new tetgenio::facet[in.numberoffacets];
  vtkNew<vtkIdList> ids;
  int f = 0;
  for (polys->InitTraversal(); polys->GetNextCell(ids); ++f)
  {
    tetgenio::facet& facet = in.facetlist[f];
    facet.numberofpolygons = 1;
    facet.polygonlist = new tetgenio::polygon[1];
    facet.numberofholes = 0;
    facet.holelist = nullptr;
    tetgenio::polygon& pg = facet.polygonlist[0];
    pg.numberofvertices = static_cast<int>(ids->GetNumberOfIds());
    pg.vertexlist = new int[pg.numberofvertices];
    for (int k = 0; k < pg.numberofvertices; ++k)
    {
      pg.vertexlist[k] = static_cast<int>(local[static_cast<size_t>(ids->GetId(k))]);
    }
  }
}

/**
 * The grid of TetGen's points (the input's first, then Steiner points) and tets, each
 * oriented positively, with TetGen's region attribute as the cell array "region"; false
 * with `error` for a tet whose point is out of range.
 */
bool MakeOutput(const tv::TetGenMesh& out, vtkUnstructuredGrid* output, std::string& error)
{
  const vtkIdType np2 = static_cast<vtkIdType>(out.Points.size() / 3);
  const vtkIdType nt = static_cast<vtkIdType>(out.Tets.size() / static_cast<size_t>(out.Corners));
  vtkNew<vtkPoints> pts;
  pts->SetDataTypeToDouble();
  pts->SetNumberOfPoints(np2);
  for (vtkIdType p = 0; p < np2; ++p)
  {
    pts->SetPoint(p, out.Points.data() + 3 * p);
  }
  vtkNew<vtkCellArray> cells;
  cells->AllocateExact(nt, 4 * nt);
  for (vtkIdType t = 0; t < nt; ++t)
  {
    vtkIdType v[4];
    for (int k = 0; k < 4; ++k)
    {
      v[k] = out.Tets[static_cast<size_t>(t * out.Corners + k)];
      if (v[k] < 0 || v[k] >= np2)
      {
        std::ostringstream msg;
        msg << "TetGen returned tetrahedron " << t << " with point " << v[k] << " out of range.";
        error = msg.str();
        return false;
      }
    }
    if (tv::TetVolume6(pts, v) < 0.0)
    {
      std::swap(v[2], v[3]);
    }
    cells->InsertNextCell(4, v);
  }
  output->SetPoints(pts);
  output->SetCells(VTK_TETRA, cells);
  if (out.NumberOfAttributes > 0)
  {
    vtkNew<vtkDoubleArray> region;
    region->SetName("region");
    region->SetNumberOfTuples(nt);
    for (vtkIdType t = 0; t < nt; ++t)
    {
      region->SetValue(t, out.Attributes[static_cast<size_t>(t * out.NumberOfAttributes)]);
    }
    output->GetCellData()->AddArray(region);
  }
  return true;
}
} // namespace

int vtkTetGenTetrahedralize::RequestData(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  vtkPointSet* input = vtkPointSet::GetData(inputVector[0], 0);
  vtkUnstructuredGrid* output = vtkUnstructuredGrid::GetData(outputVector, 0);
  this->TetGenOutput.clear();
  std::string error;
  if (!CheckPoints(input, error))
  {
    vtkErrorMacro(<< error);
    return 0;
  }
  const vtkIdType np = input->GetNumberOfPoints();
  vtkPolyData* surface = vtkPolyData::SafeDownCast(input);
  const bool plc = surface && surface->GetNumberOfPolys() > 0;
  std::vector<vtkIdType> local(static_cast<size_t>(np), plc ? -1 : 0);
  if (plc && !CheckClosedSurface(surface, np, local, error))
  {
    vtkErrorMacro(<< error);
    return 0;
  }
  tetgenio in;
  in.firstnumber = 0;
  std::vector<vtkIdType> used;
  FillTetGenInput(input, plc ? surface : nullptr, local, used, in);

  this->Switches = this->MakeSwitches(plc);
  tv::TetGenRunOptions options;
  options.Isolate = this->Isolate;
  options.TimeLimit = this->TimeLimit;
  tv::TetGenMesh out;
  std::string failure;
  if (tv::RunTetGen(in, this->Switches, options, out, failure, this->TetGenOutput) &&
    out.Tets.empty())
  {
    failure = "TetGen produced no tetrahedra";
  }
  if (!failure.empty())
  {
    const std::string said = Tail(this->TetGenOutput, 4);
    vtkErrorMacro(<< failure << " with switches '" << this->Switches << "' on "
                  << (plc ? "a surface of " : "a point set of ") << used.size() << " points"
                  << (said.empty() ? std::string(".") : ". TetGen said:\n" + said));
    return 0;
  }
  if (!MakeOutput(out, output, error))
  {
    vtkErrorMacro(<< error);
    return 0;
  }
  return 1;
}

std::string vtkTetGenTetrahedralize::MakeSwitches(bool plc) const
{
  std::ostringstream sw;
  sw.precision(17);
  sw << (plc ? "pzQ" : "zQ");
  if (this->QualityRatio > 0.0)
  {
    sw << "q" << this->QualityRatio;
    if (this->MinDihedralAngle > 0.0)
    {
      sw << "/" << this->MinDihedralAngle;
    }
  }
  if (this->MaxVolume > 0.0)
  {
    sw << "a" << this->MaxVolume;
  }
  if (this->ExtraSwitches)
  {
    sw << this->ExtraSwitches;
  }
  return sw.str();
}

void vtkTetGenTetrahedralize::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "QualityRatio: " << this->QualityRatio << "\n";
  os << indent << "MinDihedralAngle: " << this->MinDihedralAngle << "\n";
  os << indent << "MaxVolume: " << this->MaxVolume << "\n";
  os << indent << "ExtraSwitches: " << (this->ExtraSwitches ? this->ExtraSwitches : "(none)")
     << "\n";
  os << indent << "Isolate: " << this->Isolate << "\n";
  os << indent << "TimeLimit: " << this->TimeLimit << "\n";
  os << indent << "Switches (last run): " << this->Switches << "\n";
}
