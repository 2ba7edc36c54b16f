// SPDX-License-Identifier: BSD-3-Clause
#include "vtkTetraMesh.h"

#include "vtkAbstractMapper.h"
#include "vtkCellData.h"
#include "vtkCellType.h"
#include "vtkDataArray.h"
#include "vtkIdList.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"
#include "vtkScalarsToColors.h"
#include "vtkUnstructuredGrid.h"

#include "tvCellSurvey.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <sstream>

vtkStandardNewMacro(vtkTetraMesh);

namespace
{
/// What Build keeps of the previous model while it extracts the new input.
struct KeptModel
{
  bool Valid = false;
  uint64_t Key = 0;
  std::vector<int32_t> Tets, Neighbors;
  std::vector<int64_t> Boundary;
  std::vector<vtkIdType> FlatTetIds;
  double LongestEdge = 0.0;
  vtkTetraMesh::Report Info;
};

/// The report's fields that OrientAndMeasure and BuildNeighbors fill.
void CopyTopologyReport(const vtkTetraMesh::Report& from, vtkTetraMesh::Report& to)
{
  to.DegenerateTets = from.DegenerateTets;
  to.FirstDegenerateTet = from.FirstDegenerateTet;
  to.InvertedTets = from.InvertedTets;
  to.FirstInvertedTet = from.FirstInvertedTet;
  to.NonManifoldFaces = from.NonManifoldFaces;
  to.FirstNonManifoldTet = from.FirstNonManifoldTet;
  to.FoldedFaces = from.FoldedFaces;
  to.FirstFoldedTet = from.FirstFoldedTet;
  to.OverlappingTets = from.OverlappingTets;
  to.BoundaryFaces = from.BoundaryFaces;
}

/// A 64-bit hash of bytes, eight at a time (FNV-1a over words, then a final mix).
void HashBytes(uint64_t& h, const void* data, size_t n)
{
  const unsigned char* b = static_cast<const unsigned char*>(data);
  size_t i = 0;
  for (; i + 8 <= n; i += 8)
  {
    uint64_t w;
    std::memcpy(&w, b + i, 8);
    h = (h ^ w) * 1099511628211ull;
    h ^= h >> 29;
  }
  for (; i < n; ++i)
  {
    h = (h ^ b[i]) * 1099511628211ull;
  }
}
} // namespace

constexpr int vtkTetraMesh::FaceVertex[4][3];

vtkTetraMesh::vtkTetraMesh()
  : ScalarMode(VTK_SCALAR_MODE_DEFAULT)
  , ArrayAccessMode(VTK_GET_ARRAY_BY_ID)
  , VectorMode(vtkScalarsToColors::MAGNITUDE)
{
}

vtkTetraMesh::~vtkTetraMesh()
{
  this->SetArrayName(nullptr);
  if (this->TetGrid)
  {
    this->TetGrid->UnRegister(this);
  }
}

bool vtkTetraMesh::NeedsRebuild(vtkDataSet* input) const
{
  return input != this->LastInput || !input || input->GetMTime() != this->LastInputMTime ||
    const_cast<vtkTetraMesh*>(this)->GetMTime() != this->LastSettingsMTime || this->Tets.empty();
}

bool vtkTetraMesh::Build(vtkDataSet* input)
{
  if (!this->NeedsRebuild(input))
  {
    return true;
  }
  this->LastInput = nullptr;
  // The topology of the last build, kept for an input with the same cells (a new scalar
  // field or time step): face matching is most of a build's cost.
  KeptModel kept;
  kept.Valid = !this->Tets.empty();
  kept.Key = this->TopologyKey;
  kept.Tets.swap(this->Tets);
  kept.Neighbors.swap(this->Neighbors);
  kept.Boundary.swap(this->Boundary);
  kept.FlatTetIds.swap(this->FlatTetIds);
  kept.LongestEdge = this->LongestEdge;
  kept.Info = this->Info;
  this->Info = Report();
  this->Points.clear();
  this->Gradients.clear();
  this->Scalars.clear();
  this->KeptTopology = false;
  if (!this->ExtractTets(input) || !this->ExtractScalars(input))
  {
    this->Tets.clear();
    return false;
  }
  const uint64_t key = this->ComputeTopologyKey();
  if (kept.Valid && key == kept.Key && kept.Tets.size() == this->Tets.size())
  {
    this->Tets.swap(kept.Tets); // oriented as the last build left them
    this->Neighbors.swap(kept.Neighbors);
    this->Boundary.swap(kept.Boundary);
    this->FlatTetIds.swap(kept.FlatTetIds);
    this->LongestEdge = kept.LongestEdge;
    CopyTopologyReport(kept.Info, this->Info);
    this->KeptTopology = true;
  }
  else
  {
    this->OrientAndMeasure();
    this->BuildNeighbors();
    this->TopologyKey = key;
    this->TopologyStamp.Modified();
  }
  this->BuildGradients();
  if (this->Info.NonTetraCells > 0)
  {
    vtkWarningMacro(<< this->Info.NonTetraCells << " non-tetrahedral 3D cells (first: cell "
                    << this->Info.FirstNonTetraCell
                    << ") were split into tetrahedra: " << this->Info.ConvertedCellKinds << ".");
  }
  if (this->Info.DroppedLowerDimCells > 0)
  {
    vtkWarningMacro(<< this->Info.DroppedLowerDimCells
                    << " cells of dimension < 3 were dropped (first: cell "
                    << this->Info.FirstDroppedCell
                    << "); they have no volume: " << this->Info.DroppedCellKinds << ".");
  }
  if (this->Info.BadPolyhedra > 0)
  {
    vtkWarningMacro(<< this->Info.BadPolyhedra << " VTK_POLYHEDRON cells were dropped (first: cell "
                    << this->Info.FirstBadPolyhedron << ": " << this->Info.BadPolyhedronReason
                    << ").");
  }
  if (this->Info.InvertedTets > 0)
  {
    vtkWarningMacro(<< this->Info.InvertedTets << " inverted tetrahedra (first: tet "
                    << this->Info.FirstInvertedTet << ") were reoriented.");
  }
  if (this->Info.NonManifoldFaces > 0)
  {
    vtkWarningMacro(<< this->Info.NonManifoldFaces
                    << " faces are shared by more than two tetrahedra (first: tet "
                    << this->Info.FirstNonManifoldTet << "); the extra ones are boundary.");
  }
  if (this->Info.FoldedFaces > 0)
  {
    vtkWarningMacro(<< this->Info.FoldedFaces
                    << " faces are folded: their two tetrahedra lie on the same side (first: tet "
                    << this->Info.FirstFoldedTet << "); " << this->Info.OverlappingTets
                    << " tetrahedra overlap their neighbours, rendered as the union of the tets"
                       " with multiplicity.");
  }
  if (this->Info.NaNScalars > 0)
  {
    vtkWarningMacro(<< this->Info.NaNScalars << " NaN values in array '" << this->Info.ScalarArray
                    << "' (first: index " << this->Info.FirstNaNScalar
                    << "); they are rendered transparent.");
  }
  this->Modified(); // a new model: whoever caches structures of it rebuilds them
  this->LastInput = input;
  this->LastInputMTime = input->GetMTime();
  this->LastSettingsMTime = this->GetMTime();
  this->BuildStamp.Modified();
  return true;
}

uint64_t vtkTetraMesh::ComputeTopologyKey() const
{
  uint64_t h = 14695981039346656037ull;
  const size_t np = this->Points.size(), nt = this->Tets.size();
  HashBytes(h, &np, sizeof(np));
  HashBytes(h, &nt, sizeof(nt));
  HashBytes(h, this->Points.data(), np * sizeof(double));
  HashBytes(h, this->Tets.data(), nt * sizeof(int32_t));
  const double tol[2] = { this->DegenerateTolerance, this->FlatTolerance };
  HashBytes(h, tol, sizeof(tol));
  const char overlaps = this->AssumeOverlaps ? 1 : 0;
  HashBytes(h, &overlaps, 1);
  return h;
}

bool vtkTetraMesh::ExtractTets(vtkDataSet* input)
{
  if (!input || input->GetNumberOfPoints() == 0 || input->GetNumberOfCells() == 0)
  {
    vtkErrorMacro("Empty input: no points or no cells.");
    return false;
  }
  const vtkIdType np = input->GetNumberOfPoints();
  if (np > INT32_MAX - 1)
  {
    vtkErrorMacro("Input has " << np << " points; the limit is " << INT32_MAX - 1 << ".");
    return false;
  }
  for (vtkIdType p = 0; p < np; ++p)
  {
    double x[3];
    input->GetPoint(p, x);
    if (!std::isfinite(x[0]) || !std::isfinite(x[1]) || !std::isfinite(x[2]))
    {
      vtkErrorMacro("Point " << p << " has a non-finite coordinate (" << x[0] << ", " << x[1]
                             << ", " << x[2] << ").");
      return false;
    }
  }
  const vtkIdType nc = input->GetNumberOfCells();
  this->Info.InputCells = nc;
  vtkUnstructuredGrid* ug = vtkUnstructuredGrid::SafeDownCast(input);
  vtkSmartPointer<vtkUnstructuredGrid> grid;
  if (ug)
  {
    tv::CellSurvey survey;
    std::string error;
    if (!tv::SurveyCells(ug, survey, this->Info, error))
    {
      vtkErrorMacro(<< error);
      return false;
    }
    if (survey.NonTet == 0 && survey.Lower == 0 && this->Info.BadPolyhedra == 0)
    {
      grid = ug;
    }
    else
    {
      grid = tv::TetrahedralCells(ug, survey, this->Info.BadPolyhedra);
    }
  }
  else
  {
    // Structured input: VTK's own conforming split.
    grid = tv::TriangulateCells(input);
    this->Info.NonTetraCells = nc;
    this->Info.FirstNonTetraCell = 0;
  }
  const vtkIdType nt = grid->GetNumberOfCells();
  if (nt == 0)
  {
    if (this->Info.BadPolyhedra > 0)
    {
      vtkErrorMacro("Input has no usable 3D cells ("
        << nc << " cells; " << this->Info.BadPolyhedra
        << " VTK_POLYHEDRON cells dropped, first: cell " << this->Info.FirstBadPolyhedron << ": "
        << this->Info.BadPolyhedronReason << ").");
    }
    else
    {
      vtkErrorMacro("Input has no 3D cells (" << nc << " cells, none with a volume).");
    }
    return false;
  }
  if (nt > INT32_MAX / 4)
  {
    vtkErrorMacro("Input has " << nt << " tetrahedra; the limit is " << INT32_MAX / 4 << ".");
    return false;
  }
  if (this->TetGrid)
  {
    this->TetGrid->UnRegister(this);
  }
  this->TetGrid = grid;
  this->TetGrid->Register(this);

  const vtkIdType gp = grid->GetNumberOfPoints();
  this->Points.resize(3 * gp);
  for (vtkIdType p = 0; p < gp; ++p)
  {
    grid->GetPoint(p, &this->Points[3 * p]);
  }
  this->Tets.resize(4 * nt);
  std::vector<char> used(gp, 0);
  vtkNew<vtkIdList> ids;
  for (vtkIdType c = 0; c < nt; ++c)
  {
    grid->GetCellPoints(c, ids);
    for (int k = 0; k < 4; ++k)
    {
      const vtkIdType id = ids->GetId(k);
      this->Tets[4 * c + k] = static_cast<int32_t>(id);
      used[id] = 1;
    }
  }
  for (vtkIdType p = 0; p < gp; ++p)
  {
    if (!used[p] && this->Info.UnusedPoints++ == 0)
    {
      this->Info.FirstUnusedPoint = p;
    }
  }
  return true;
}

bool vtkTetraMesh::ExtractScalars(vtkDataSet*)
{
  vtkUnstructuredGrid* grid = this->TetGrid;
  int cellFlag = 0;
  vtkDataArray* a = vtkAbstractMapper::GetScalars(
    grid, this->ScalarMode, this->ArrayAccessMode, this->ArrayId, this->ArrayName, cellFlag);
  if (!a)
  {
    std::ostringstream have;
    for (int i = 0; i < grid->GetPointData()->GetNumberOfArrays(); ++i)
    {
      have << " point:'"
           << (grid->GetPointData()->GetArrayName(i) ? grid->GetPointData()->GetArrayName(i) : "")
           << "'";
    }
    for (int i = 0; i < grid->GetCellData()->GetNumberOfArrays(); ++i)
    {
      have << " cell:'"
           << (grid->GetCellData()->GetArrayName(i) ? grid->GetCellData()->GetArrayName(i) : "")
           << "'";
    }
    if (this->ArrayAccessMode == VTK_GET_ARRAY_BY_NAME && this->ArrayName)
    {
      vtkErrorMacro("No scalar array named '" << this->ArrayName << "'; the input has:"
                                              << (have.str().empty() ? " no arrays" : have.str()));
    }
    else
    {
      vtkErrorMacro("No scalars to render (scalar mode "
        << this->ScalarMode << ", array id " << this->ArrayId
        << "); the input has:" << (have.str().empty() ? " no arrays" : have.str()));
    }
    return false;
  }
  if (cellFlag == 2)
  {
    vtkErrorMacro("Array '" << (a->GetName() ? a->GetName() : "")
                            << "' is field data; volume rendering needs point or cell data.");
    return false;
  }
  this->Info.ScalarArray = a->GetName() ? a->GetName() : "";
  this->Info.PointScalars = cellFlag == 0;
  this->Info.IntegerCellScalars =
    cellFlag == 1 && (a->GetDataType() != VTK_FLOAT && a->GetDataType() != VTK_DOUBLE);
  const int nc = a->GetNumberOfComponents();
  const bool magnitude = nc > 1 && this->VectorMode != vtkScalarsToColors::COMPONENT;
  if (nc > 1 && !magnitude && (this->VectorComponent < 0 || this->VectorComponent >= nc))
  {
    vtkErrorMacro("Array '" << this->Info.ScalarArray << "' has " << nc << " components; component "
                            << this->VectorComponent << " does not exist.");
    return false;
  }
  const vtkIdType n = a->GetNumberOfTuples();
  const vtkIdType expected = cellFlag == 0 ? grid->GetNumberOfPoints() : grid->GetNumberOfCells();
  if (n < expected)
  {
    vtkErrorMacro("Array '" << this->Info.ScalarArray << "' has " << n << " tuples; " << expected
                            << " are needed.");
    return false;
  }
  this->Scalars.resize(expected);
  std::vector<double> tuple(nc);
  double lo = VTK_DOUBLE_MAX, hi = -VTK_DOUBLE_MAX;
  for (vtkIdType i = 0; i < expected; ++i)
  {
    double v;
    if (nc == 1)
    {
      v = a->GetComponent(i, 0);
    }
    else if (magnitude)
    {
      a->GetTuple(i, tuple.data());
      double m = 0.0;
      for (double x : tuple)
      {
        m += x * x;
      }
      v = std::sqrt(m);
    }
    else
    {
      v = a->GetComponent(i, this->VectorComponent);
    }
    if (!std::isfinite(v))
    {
      if (this->Info.NaNScalars++ == 0)
      {
        this->Info.FirstNaNScalar = i;
      }
      v = std::numeric_limits<double>::quiet_NaN();
    }
    else
    {
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
    this->Scalars[i] = v;
  }
  this->ScalarRange[0] = lo <= hi ? lo : 0.0;
  this->ScalarRange[1] = lo <= hi ? hi : 1.0;
  return true;
}

void vtkTetraMesh::GetTetPoint(vtkIdType tet, int v, double x[3]) const
{
  const double* p = &this->Points[3 * static_cast<size_t>(this->Tets[4 * tet + v])];
  x[0] = p[0];
  x[1] = p[1];
  x[2] = p[2];
}

double vtkTetraMesh::GetTetSignedVolume(vtkIdType tet) const
{
  double p[4][3];
  for (int v = 0; v < 4; ++v)
  {
    this->GetTetPoint(tet, v, p[v]);
  }
  double a[3], b[3], c[3];
  for (int i = 0; i < 3; ++i)
  {
    a[i] = p[1][i] - p[0][i];
    b[i] = p[2][i] - p[0][i];
    c[i] = p[3][i] - p[0][i];
  }
  return (a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) +
           a[2] * (b[0] * c[1] - b[1] * c[0])) /
    6.0;
}

void vtkTetraMesh::OrientAndMeasure()
{
  const vtkIdType nt = this->GetNumberOfTets();
  this->LongestEdge = 0.0;
  this->FlatTetIds.clear();
  double b[6];
  this->GetBounds(b);
  const double flat = nt ? this->FlatTolerance *
      std::sqrt((b[1] - b[0]) * (b[1] - b[0]) + (b[3] - b[2]) * (b[3] - b[2]) +
        (b[5] - b[4]) * (b[5] - b[4]))
                         : 0.0;
  for (vtkIdType t = 0; t < nt; ++t)
  {
    const double v = this->GetTetSignedVolume(t);
    double p[4][3];
    for (int k = 0; k < 4; ++k)
    {
      this->GetTetPoint(t, k, p[k]);
    }
    double longest = 0.0;
    for (int i = 0; i < 4; ++i)
    {
      for (int j = i + 1; j < 4; ++j)
      {
        const double dx = p[i][0] - p[j][0], dy = p[i][1] - p[j][1], dz = p[i][2] - p[j][2];
        longest = std::max(longest, dx * dx + dy * dy + dz * dz);
      }
    }
    longest = std::sqrt(longest);
    this->LongestEdge = std::max(this->LongestEdge, longest);
    if (!(std::fabs(6.0 * v) > this->DegenerateTolerance * longest * longest * longest))
    {
      if (this->Info.DegenerateTets++ == 0)
      {
        this->Info.FirstDegenerateTet = t;
      }
      this->FlatTetIds.push_back(t);
      continue; // no orientation to fix
    }
    // Smallest height = |6 V| / (2 * largest face area) = |6 V| / largest |cross product|.
    double largest = 0.0;
    for (int f = 0; f < 4; ++f)
    {
      const double* a = p[(f + 1) % 4];
      const double* bb = p[(f + 2) % 4];
      const double* c = p[(f + 3) % 4];
      const double u[3] = { bb[0] - a[0], bb[1] - a[1], bb[2] - a[2] };
      const double w[3] = { c[0] - a[0], c[1] - a[1], c[2] - a[2] };
      const double n[3] = { u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2],
        u[0] * w[1] - u[1] * w[0] };
      largest = std::max(largest, n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    }
    if (std::fabs(6.0 * v) < flat * std::sqrt(largest))
    {
      this->FlatTetIds.push_back(t);
    }
    if (v < 0.0)
    {
      std::swap(this->Tets[4 * t + 2], this->Tets[4 * t + 3]);
      if (this->Info.InvertedTets++ == 0)
      {
        this->Info.FirstInvertedTet = t;
      }
    }
  }
}

void vtkTetraMesh::BuildNeighbors()
{
  const vtkIdType nt = this->GetNumberOfTets();
  const vtkIdType np = this->GetNumberOfPoints();
  const int32_t* T = this->Tets.data();
  this->Neighbors.assign(4 * nt, -1);
  // Sorted ids of each face; bucket the faces by their smallest id (counting sort).
  auto key = [T](vtkIdType f)
  {
    const vtkIdType t = f >> 2;
    const int k = static_cast<int>(f & 3);
    std::array<int32_t, 3> v = { T[4 * t + FaceVertex[k][0]], T[4 * t + FaceVertex[k][1]],
      T[4 * t + FaceVertex[k][2]] };
    if (v[0] > v[1])
      std::swap(v[0], v[1]);
    if (v[1] > v[2])
      std::swap(v[1], v[2]);
    if (v[0] > v[1])
      std::swap(v[0], v[1]);
    return v;
  };
  std::vector<int64_t> start(np + 1, 0);
  for (vtkIdType f = 0; f < 4 * nt; ++f)
  {
    ++start[key(f)[0] + 1];
  }
  for (vtkIdType p = 0; p < np; ++p)
  {
    start[p + 1] += start[p];
  }
  std::vector<int64_t> fill(start.begin(), start.end() - 1);
  std::vector<int64_t> faces(4 * nt);
  for (vtkIdType f = 0; f < 4 * nt; ++f)
  {
    faces[fill[key(f)[0]]++] = f;
  }
  std::vector<std::pair<uint64_t, int64_t>> bucket;
  std::vector<char> overlapping(nt, 0);
  for (vtkIdType p = 0; p < np; ++p)
  {
    bucket.clear();
    for (int64_t i = start[p]; i < start[p + 1]; ++i)
    {
      const auto k = key(faces[i]);
      bucket.emplace_back(
        (static_cast<uint64_t>(k[1]) << 32) | static_cast<uint32_t>(k[2]), faces[i]);
    }
    std::sort(bucket.begin(), bucket.end());
    for (size_t i = 0; i < bucket.size();)
    {
      size_t j = i + 1;
      while (j < bucket.size() && bucket[j].first == bucket[i].first)
      {
        ++j;
      }
      if (j - i >= 2)
      {
        // Pair two tets on opposite sides of the face; with none, the face is folded.
        size_t pa = i, pb = i + 1;
        bool proper = false;
        for (size_t x = i; x < j && !proper; ++x)
        {
          for (size_t y = x + 1; y < j && !proper; ++y)
          {
            const int side = this->FaceSides(bucket[x].second, bucket[y].second);
            if (side <= 0)
            {
              pa = x;
              pb = y;
              proper = true; // opposite sides (or a flat tet: no side to compare)
            }
          }
        }
        const int64_t a = bucket[pa].second, b = bucket[pb].second;
        if (proper)
        {
          this->Neighbors[a] = static_cast<int32_t>(b >> 2);
          this->Neighbors[b] = static_cast<int32_t>(a >> 2);
        }
        else
        {
          if (this->Info.FoldedFaces++ == 0)
          {
            this->Info.FirstFoldedTet = a >> 2;
          }
          overlapping[a >> 2] = 1;
          overlapping[b >> 2] = 1;
        }
      }
      if (j - i > 2 && this->Info.NonManifoldFaces++ == 0)
      {
        this->Info.FirstNonManifoldTet = bucket[i].second >> 2;
      }
      i = j;
    }
  }
  for (vtkIdType t = 0; t < nt; ++t)
  {
    this->Info.OverlappingTets += overlapping[t];
  }
  for (vtkIdType f = 0; f < 4 * nt; ++f)
  {
    if (this->Neighbors[f] < 0)
    {
      this->Boundary.push_back(f);
    }
  }
  this->Info.BoundaryFaces = static_cast<vtkIdType>(this->Boundary.size());
}

int vtkTetraMesh::FaceSides(int64_t fa, int64_t fb) const
{
  // The shared face's corners, taken from tet a; each tet's vertex off the face.
  const int32_t* T = this->Tets.data();
  const int64_t ta = fa >> 2, tb = fb >> 2;
  const int ka = static_cast<int>(fa & 3), kb = static_cast<int>(fb & 3);
  const double* A = &this->Points[3 * static_cast<size_t>(T[4 * ta + FaceVertex[ka][0]])];
  const double* B = &this->Points[3 * static_cast<size_t>(T[4 * ta + FaceVertex[ka][1]])];
  const double* C = &this->Points[3 * static_cast<size_t>(T[4 * ta + FaceVertex[ka][2]])];
  const double* Da = &this->Points[3 * static_cast<size_t>(T[4 * ta + ka])];
  const double* Db = &this->Points[3 * static_cast<size_t>(T[4 * tb + kb])];
  auto orient = [&](const double* d)
  {
    const double u[3] = { B[0] - A[0], B[1] - A[1], B[2] - A[2] };
    const double v[3] = { C[0] - A[0], C[1] - A[1], C[2] - A[2] };
    const double w[3] = { d[0] - A[0], d[1] - A[1], d[2] - A[2] };
    return u[0] * (v[1] * w[2] - v[2] * w[1]) - u[1] * (v[0] * w[2] - v[2] * w[0]) +
      u[2] * (v[0] * w[1] - v[1] * w[0]);
  };
  const double sa = orient(Da), sb = orient(Db);
  if (sa == 0.0 || sb == 0.0)
  {
    return 0;
  }
  return (sa > 0.0) == (sb > 0.0) ? 1 : -1;
}

void vtkTetraMesh::GetTetGradient(vtkIdType tet, double g[3], double& g0) const
{
  if (!this->Info.PointScalars)
  {
    g[0] = g[1] = g[2] = 0.0;
    g0 = this->Scalars[tet];
    return;
  }
  double p[4][3], s[4];
  for (int k = 0; k < 4; ++k)
  {
    this->GetTetPoint(tet, k, p[k]);
    s[k] = this->Scalars[this->Tets[4 * tet + k]];
  }
  // Rows: edges from vertex 0; solve E g = ds by Cramer's rule.
  double e[3][3], d[3];
  for (int r = 0; r < 3; ++r)
  {
    for (int c = 0; c < 3; ++c)
    {
      e[r][c] = p[r + 1][c] - p[0][c];
    }
    d[r] = s[r + 1] - s[0];
  }
  auto det3 = [](const double m[3][3])
  {
    return m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) -
      m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
      m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
  };
  const double det = det3(e);
  double scale = 0.0;
  for (int r = 0; r < 3; ++r)
  {
    for (int c = 0; c < 3; ++c)
    {
      scale = std::max(scale, std::fabs(e[r][c]));
    }
  }
  if (!(std::fabs(det) > 1e-14 * scale * scale * scale))
  {
    g[0] = g[1] = g[2] = 0.0;
    g0 = 0.25 * (s[0] + s[1] + s[2] + s[3]);
    return;
  }
  for (int c = 0; c < 3; ++c)
  {
    double m[3][3];
    for (int r = 0; r < 3; ++r)
    {
      for (int k = 0; k < 3; ++k)
      {
        m[r][k] = k == c ? d[r] : e[r][k];
      }
    }
    g[c] = det3(m) / det;
  }
  g0 = s[0] - (g[0] * p[0][0] + g[1] * p[0][1] + g[2] * p[0][2]);
}

void vtkTetraMesh::BuildGradients()
{
  const vtkIdType nt = this->GetNumberOfTets();
  this->Gradients.resize(4 * nt);
  for (vtkIdType t = 0; t < nt; ++t)
  {
    double g[3], g0;
    this->GetTetGradient(t, g, g0);
    for (int k = 0; k < 3; ++k)
    {
      this->Gradients[4 * t + k] = static_cast<float>(g[k]);
    }
    this->Gradients[4 * t + 3] = static_cast<float>(g0);
  }
}

void vtkTetraMesh::GetFacePlane(vtkIdType tet, int face, double n[3], double& offset) const
{
  double a[3], b[3], c[3];
  this->GetTetPoint(tet, FaceVertex[face][0], a);
  this->GetTetPoint(tet, FaceVertex[face][1], b);
  this->GetTetPoint(tet, FaceVertex[face][2], c);
  const double u[3] = { b[0] - a[0], b[1] - a[1], b[2] - a[2] };
  const double v[3] = { c[0] - a[0], c[1] - a[1], c[2] - a[2] };
  n[0] = u[1] * v[2] - u[2] * v[1];
  n[1] = u[2] * v[0] - u[0] * v[2];
  n[2] = u[0] * v[1] - u[1] * v[0];
  const double len = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
  if (len > 0.0)
  {
    n[0] /= len;
    n[1] /= len;
    n[2] /= len;
  }
  offset = n[0] * a[0] + n[1] * a[1] + n[2] * a[2];
}

void vtkTetraMesh::GetTetScalarRange(vtkIdType tet, double range[2]) const
{
  if (!this->Info.PointScalars)
  {
    range[0] = range[1] = this->Scalars[tet];
    return;
  }
  range[0] = VTK_DOUBLE_MAX;
  range[1] = -VTK_DOUBLE_MAX;
  for (int k = 0; k < 4; ++k)
  {
    const double s = this->Scalars[this->Tets[4 * tet + k]];
    if (std::isnan(s))
    {
      range[0] = range[1] = s;
      return;
    }
    range[0] = std::min(range[0], s);
    range[1] = std::max(range[1], s);
  }
}

void vtkTetraMesh::GetBounds(double b[6]) const
{
  b[0] = b[2] = b[4] = VTK_DOUBLE_MAX;
  b[1] = b[3] = b[5] = -VTK_DOUBLE_MAX;
  for (size_t p = 0; p < this->Points.size(); p += 3)
  {
    for (int k = 0; k < 3; ++k)
    {
      b[2 * k] = std::min(b[2 * k], this->Points[p + k]);
      b[2 * k + 1] = std::max(b[2 * k + 1], this->Points[p + k]);
    }
  }
}

double vtkTetraMesh::GetHostBytesPerTet() const
{
  const vtkIdType nt = this->GetNumberOfTets();
  if (nt == 0)
  {
    return 0.0;
  }
  const double bytes = this->Points.capacity() * sizeof(double) +
    this->Tets.capacity() * sizeof(int32_t) + this->Neighbors.capacity() * sizeof(int32_t) +
    this->Gradients.capacity() * sizeof(float) + this->Scalars.capacity() * sizeof(double) +
    this->Boundary.capacity() * sizeof(int64_t) + this->FlatTetIds.capacity() * sizeof(vtkIdType);
  return bytes / static_cast<double>(nt);
}

std::string vtkTetraMesh::Report::Summary() const
{
  std::ostringstream s;
  s << "cells " << InputCells << ", non-tetra split " << NonTetraCells;
  if (!ConvertedCellKinds.empty())
  {
    s << " (" << ConvertedCellKinds << ")";
  }
  s << ", dropped " << DroppedLowerDimCells;
  if (!DroppedCellKinds.empty())
  {
    s << " (" << DroppedCellKinds << ")";
  }
  if (BadPolyhedra > 0)
  {
    s << ", bad polyhedra dropped " << BadPolyhedra << " (first: cell " << FirstBadPolyhedron
      << ": " << BadPolyhedronReason << ")";
  }
  s << ", degenerate " << DegenerateTets << ", inverted " << InvertedTets << ", non-manifold faces "
    << NonManifoldFaces << ", folded faces " << FoldedFaces << ", overlapping " << OverlappingTets
    << ", unused points " << UnusedPoints << ", NaN scalars " << NaNScalars << ", boundary faces "
    << BoundaryFaces << ", scalars '" << ScalarArray << "' (" << (PointScalars ? "point" : "cell")
    << ")";
  return s.str();
}

void vtkTetraMesh::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Tets: " << this->GetNumberOfTets() << "\n";
  os << indent << "Points: " << this->GetNumberOfPoints() << "\n";
  os << indent << "ScalarRange: " << this->ScalarRange[0] << " " << this->ScalarRange[1] << "\n";
  os << indent << "Report: " << this->Info.Summary() << "\n";
  os << indent << "AssumeOverlaps: " << this->AssumeOverlaps
     << " (overlaps: " << this->HasOverlaps() << ")\n";
  os << indent << "FlatTolerance: " << this->FlatTolerance
     << " (flat tets: " << this->FlatTetIds.size() << ")\n";
  os << indent << "HostBytesPerTet: " << this->GetHostBytesPerTet() << "\n";
}
