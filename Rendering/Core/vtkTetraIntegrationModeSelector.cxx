// SPDX-License-Identifier: BSD-3-Clause
#include "vtkTetraIntegrationModeSelector.h"

#include "tvModes.h"
#include "tvSegmentIntegration.h"
#include "vtkPartialPreIntegrationTable.h"
#include "vtkPreIntegrationTable.h"
#include "vtkTetraMesh.h"
#include "vtkTetraTransferFunction.h"

#include "vtkObjectFactory.h"
#include "vtkSMPThreadLocal.h"
#include "vtkSMPTools.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <vector>

vtkStandardNewMacro(vtkTetraIntegrationModeSelector);

// The public enum mirrors the values the shaders and kernels share.
static_assert(tv::integration::Mirrors<vtkTetraIntegrationModeSelector>(),
  "vtkTetraIntegrationModeSelector::Modes mirrors tv::integration::Mode (tvModes.h)");

namespace
{
struct Segment
{
  double SF, SB, L;
  double Exact[4];
};

// The opacity thresholds a0 of the ray bound (0 means "alpha > 0"; the last: every segment small).
constexpr int NumThresholds = 8;
const double Thresholds[NumThresholds] = { 0.0, 1e-6, 1e-5, 1e-4, 1e-3, 1e-2, 1e-1,
  std::numeric_limits<double>::infinity() };

// The per-segment maxima a mode's ray bound needs.
struct Accum
{
  double EMax = 0.0;
  double Ratio[NumThresholds] = {};
  double Small[NumThresholds] = {};

  void Add(double e, double alpha)
  {
    this->EMax = std::max(this->EMax, e);
    for (int j = 0; j < NumThresholds; ++j)
    {
      if (alpha > 0.0 && alpha >= Thresholds[j])
      {
        this->Ratio[j] = std::max(this->Ratio[j], e / alpha);
      }
      else
      {
        this->Small[j] = std::max(this->Small[j], e);
      }
    }
  }
  void Merge(const Accum& o)
  {
    this->EMax = std::max(this->EMax, o.EMax);
    for (int j = 0; j < NumThresholds; ++j)
    {
      this->Ratio[j] = std::max(this->Ratio[j], o.Ratio[j]);
      this->Small[j] = std::max(this->Small[j], o.Small[j]);
    }
  }
  // min over a0 of rho(a0) + N e_small(a0), capped at 1.
  double RayBound(double n) const
  {
    double best = 1.0;
    for (int j = 0; j < NumThresholds; ++j)
    {
      best = std::min(best, this->Ratio[j] + n * this->Small[j]);
    }
    return best;
  }
};

// e = max over colour channels |dC| + |d alpha|.
double SegmentError(const double exact[4], const double mode[4])
{
  const double da = std::fabs(exact[3] - mode[3]);
  double dc = 0.0;
  for (int c = 0; c < 3; ++c)
  {
    dc = std::max(dc, std::fabs(exact[c] - mode[c]));
  }
  const double e = dc + da;
  return std::isfinite(e) ? e : 1.0;
}

// Nodes strictly between lo and hi.
int NodesInside(const std::vector<double>& S, double lo, double hi)
{
  auto a = std::upper_bound(S.begin(), S.end(), lo);
  auto b = std::lower_bound(S.begin(), S.end(), hi);
  return b > a ? static_cast<int>(b - a) : 0;
}

// Tet t's sample segments: its end values and up to 3 TF nodes inside, between every pair,
// over its longest edge and a quarter of it, each with its exact integral; `pieces` counts
// the exact integration's pieces. NaN scalars and degenerate tets give none.
void SampleTet(vtkTetraMesh* mesh, vtkTetraTransferFunction* tf, vtkIdType t,
  std::vector<Segment>& segs, long long& pieces)
{
  const std::vector<double>& S = tf->GetNodeScalars();
  const double* pts = mesh->GetPoints();
  const int32_t* tets = mesh->GetTets();
  double r[2];
  mesh->GetTetScalarRange(t, r);
  if (std::isnan(r[0]) || std::isnan(r[1]))
  {
    return;
  }
  const double* p[4];
  for (int v = 0; v < 4; ++v)
  {
    p[v] = pts + 3 * static_cast<size_t>(tets[4 * t + v]);
  }
  double longest = 0.0;
  for (int a = 0; a < 4; ++a)
  {
    for (int b = a + 1; b < 4; ++b)
    {
      const double d[3] = { p[b][0] - p[a][0], p[b][1] - p[a][1], p[b][2] - p[a][2] };
      longest = std::max(longest, std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]));
    }
  }
  if (!(longest > 0.0))
  {
    return;
  }
  double values[5] = { r[0], r[1] };
  int nv = r[1] > r[0] ? 2 : 1;
  auto first = std::upper_bound(S.begin(), S.end(), r[0]);
  const int inside = NodesInside(S, r[0], r[1]);
  for (int j = 0; j < std::min(inside, 3); ++j)
  {
    const int idx = inside <= 3 ? j : (inside - 1) * j / 2; // evenly spread when many
    values[nv++] = *(first + idx);
  }
  for (int a = 0; a < nv; ++a)
  {
    for (int b = 0; b < nv; ++b)
    {
      if (a == b && nv > 1)
      {
        continue;
      }
      for (double len : { longest, 0.25 * longest })
      {
        Segment s{ values[a], values[b], len, {} };
        tf->IntegrateSegment(s.SF, s.SB, s.L, s.Exact);
        pieces += 1 + NodesInside(S, std::min(s.SF, s.SB), std::max(s.SF, s.SB));
        segs.push_back(s);
      }
    }
  }
}

// The segments of every stride-th tet (ns of them), in parallel; `pieces` as in SampleTet,
// `seconds` the time of the exact integrations.
std::vector<Segment> SampleSegments(vtkTetraMesh* mesh, vtkTetraTransferFunction* tf,
  vtkIdType stride, vtkIdType ns, long long& pieces, double& seconds)
{
  vtkSMPThreadLocal<std::vector<Segment>> localSegments;
  vtkSMPThreadLocal<long long> localPieces;
  const auto start = std::chrono::steady_clock::now();
  vtkSMPTools::For(0, ns,
    [&](vtkIdType begin, vtkIdType end)
    {
      std::vector<Segment>& segs = localSegments.Local();
      long long& count = localPieces.Local();
      for (vtkIdType k = begin; k < end; ++k)
      {
        SampleTet(mesh, tf, k * stride, segs, count);
      }
    });
  seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::vector<Segment> segments;
  for (auto& v : localSegments)
  {
    segments.insert(segments.end(), v.begin(), v.end());
  }
  pieces = 0;
  for (long long p : localPieces)
  {
    pieces += p;
  }
  return segments;
}

// One mode's errors over the sample, in parallel (`integrate(segment, rgba)` is the mode).
template <typename Integrate>
Accum ModeErrors(const std::vector<Segment>& segments, const Integrate& integrate)
{
  vtkSMPThreadLocal<Accum> local;
  vtkSMPTools::For(0, static_cast<vtkIdType>(segments.size()),
    [&](vtkIdType b, vtkIdType e)
    {
      Accum& acc = local.Local();
      for (vtkIdType i = b; i < e; ++i)
      {
        const Segment& s = segments[i];
        double rgba[4];
        integrate(s, rgba);
        acc.Add(SegmentError(s.Exact, rgba), s.Exact[3]);
      }
    });
  Accum total;
  for (const Accum& a : local)
  {
    total.Merge(a);
  }
  return total;
}

// Mean pieces of a segment between two scalars uniform over the range (1 + the chance, per
// node inside, that the node lies between them).
double MeanPiecesPerSegment(const std::vector<double>& S, const double range[2])
{
  double meanPieces = 1.0;
  if (range[1] > range[0])
  {
    for (double s : S)
    {
      if (s > range[0] && s < range[1])
      {
        const double u = (s - range[0]) / (range[1] - range[0]);
        meanPieces += 2.0 * u * (1.0 - u); // P(a node lies between two uniform scalars)
      }
    }
  }
  return meanPieces;
}
}

vtkTetraIntegrationModeSelector::vtkTetraIntegrationModeSelector() = default;
vtkTetraIntegrationModeSelector::~vtkTetraIntegrationModeSelector() = default;

double vtkTetraIntegrationModeSelector::GetEstimatedError(int mode) const
{
  return mode >= Constant && mode <= Exact ? this->Estimates[mode] : -1.0;
}

double vtkTetraIntegrationModeSelector::GetSegmentError(int mode) const
{
  return mode >= Constant && mode <= Exact ? this->SegmentErrors[mode] : -1.0;
}

std::string vtkTetraIntegrationModeSelector::GetSkipReason(int mode) const
{
  return mode >= Constant && mode <= Exact ? this->SkipReasons[mode] : std::string();
}

void vtkTetraIntegrationModeSelector::ResetEstimates()
{
  ++this->NumberOfEstimates;
  for (int m = 0; m < 5; ++m)
  {
    this->Estimates[m] = this->SegmentErrors[m] = -1.0;
    this->SkipReasons[m].clear();
  }
  this->Estimates[Exact] = this->SegmentErrors[Exact] = 0.0;
  this->SelectedMode = Exact;
  this->NumberOfSegments = 0;
  this->SegmentsPerRay = 0.0;
  this->PredictedTableBuildSeconds = 0.0;
  this->TableBuildWork = 0.0;
}

bool vtkTetraIntegrationModeSelector::PrepareTable(
  vtkTetraTransferFunction* tf, const double range[2], double maxLength, double secondsPerPiece)
{
  int tns, tnl;
  this->Table->ChooseResolution(tf, range, maxLength, tns, tnl);
  const double meanPieces = MeanPiecesPerSegment(tf->GetNodeScalars(), range);
  this->TableBuildWork = static_cast<double>(tns) * tns * (tnl - 1) * meanPieces;
  this->PredictedTableBuildSeconds = this->TableBuildWork * secondsPerPiece;
  if (this->TableBuildWork > this->MaxTableBuildWork)
  {
    this->SkipReasons[PreIntegrated] = "table rebuild of " +
      std::to_string(static_cast<long long>(this->TableBuildWork)) + " piece integrations (" +
      std::to_string(tns) + "^2 x " + std::to_string(tnl) + ", about " +
      std::to_string(this->PredictedTableBuildSeconds) +
      " s) > MaxTableBuildWork, paid on every TF edit";
    return false;
  }
  if (!this->Table->Update(tf, range, maxLength))
  {
    this->SkipReasons[PreIntegrated] = "the pre-integration table could not be built";
    return false;
  }
  return true;
}

int vtkTetraIntegrationModeSelector::Select(
  vtkTetraMesh* mesh, vtkTetraTransferFunction* tf, bool all)
{
  const auto start = std::chrono::steady_clock::now();
  this->ResetEstimates();
  auto finish = [this, start](int mode)
  {
    this->SelectedMode = mode;
    this->LastEstimateSeconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return mode;
  };
  if (!mesh || mesh->GetNumberOfTets() == 0 || !tf || tf->GetNumberOfNodes() == 0)
  {
    vtkErrorMacro("No mesh or no transfer function: Exact is used without an estimate.");
    return finish(Exact);
  }
  const double* range = mesh->GetScalarRange();
  if (tf->IsConstantOver(range[0], range[1]))
  {
    for (int m = Constant; m <= Exact; ++m)
    {
      this->Estimates[m] = this->SegmentErrors[m] = 0.0; // every mode is exact
    }
    return finish(Constant);
  }

  // 1. The sample: every stride-th tet, its end values, TF nodes inside, two lengths.
  const vtkIdType nt = mesh->GetNumberOfTets();
  const vtkIdType stride = std::max<vtkIdType>(1, nt / this->NumberOfSampleTets);
  const vtkIdType ns = (nt + stride - 1) / stride;
  long long pieces = 0;
  double exactSeconds = 0.0;
  const std::vector<Segment> segments = SampleSegments(mesh, tf, stride, ns, pieces, exactSeconds);
  this->NumberOfSegments = static_cast<long long>(segments.size());
  if (segments.empty())
  {
    vtkErrorMacro("No usable tet in the sample of " << ns
                                                    << " (NaN scalars or degenerate tets): "
                                                       "Exact is used.");
    return finish(Exact);
  }

  // N: segments a ray meets. A ray along the diagonal of a k^3 grid of hexes (6 tets each,
  // nt = 6 k^3) crosses about 3k hexes and 2 tets in each: 6k = 3.3 nt^(1/3); twice that
  // leaves room for graded meshes and the layers of a non-convex one.
  this->SegmentsPerRay = std::ceil(6.0 * std::cbrt(static_cast<double>(nt)));
  const double n = this->SegmentsPerRay;

  // 2. One mode's errors over the sample, and 3. its ray bound.
  auto estimate = [&](int mode, const auto& integrate)
  {
    const Accum total = ModeErrors(segments, integrate);
    this->SegmentErrors[mode] = total.EMax;
    this->Estimates[mode] = total.RayBound(n);
    return this->Estimates[mode];
  };

  if (estimate(Constant,
        [tf](const Segment& s, double rgba[4])
        { tf->IntegrateSegmentConstant(s.SF, s.SB, s.L, rgba); }) <= this->Tolerance &&
    !all)
  {
    return finish(Constant);
  }

  // PreIntegrated: predict the table's rebuild from the measured seconds per piece.
  const double maxLength = mesh->GetLongestEdge() > 0 ? mesh->GetLongestEdge() : 1.0;
  bool preIntOk = false;
  if (this->PrepareTable(tf, range, maxLength, pieces > 0 ? exactSeconds / pieces : 0.0))
  {
    vtkPreIntegrationTable* table = this->Table;
    preIntOk = estimate(PreIntegrated,
                 [table](const Segment& s, double rgba[4])
                 { table->Lookup(s.SF, s.SB, s.L, rgba); }) <= this->Tolerance;
  }
  const bool partialOk =
    estimate(PartialPreIntegrated,
      [tf](const Segment& s, double rgba[4]) {
        vtkPartialPreIntegrationTable::IntegrateSegment(*tf, s.SF, s.SB, s.L, rgba);
      }) <= this->Tolerance;
  if (this->Estimates[Constant] <= this->Tolerance)
  {
    return finish(Constant);
  }
  return finish(preIntOk ? PreIntegrated : partialOk ? PartialPreIntegrated : Exact);
}

void vtkTetraIntegrationModeSelector::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Tolerance: " << this->Tolerance << "\n";
  os << indent << "NumberOfSampleTets: " << this->NumberOfSampleTets << "\n";
  os << indent << "MaxTableBuildWork: " << this->MaxTableBuildWork << "\n";
  os << indent << "SelectedMode: " << this->SelectedMode << "\n";
  const char* names[5] = { "", "Constant", "PreIntegrated", "PartialPreIntegrated", "Exact" };
  for (int m = Constant; m <= Exact; ++m)
  {
    os << indent << names[m] << ": estimate " << this->Estimates[m] << ", segment error "
       << this->SegmentErrors[m];
    if (!this->SkipReasons[m].empty())
    {
      os << " (" << this->SkipReasons[m] << ")";
    }
    os << "\n";
  }
  os << indent << "NumberOfSegments: " << this->NumberOfSegments << "\n";
  os << indent << "SegmentsPerRay: " << this->SegmentsPerRay << "\n";
  os << indent << "TableBuildWork: " << this->TableBuildWork << "\n";
  os << indent << "PredictedTableBuildSeconds: " << this->PredictedTableBuildSeconds << "\n";
  os << indent << "LastEstimateSeconds: " << this->LastEstimateSeconds << "\n";
}
