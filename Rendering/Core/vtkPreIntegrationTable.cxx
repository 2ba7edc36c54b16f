// SPDX-License-Identifier: BSD-3-Clause
#include "vtkPreIntegrationTable.h"

#include "tvSegmentIntegration.h"
#include "tvTransferFunctionPieces.h"
#include "vtkTetraTransferFunction.h"

#include "vtkObjectFactory.h"
#include "vtkSMPTools.h"

#include <algorithm>
#include <chrono>
#include <cmath>

vtkStandardNewMacro(vtkPreIntegrationTable);

vtkPreIntegrationTable::vtkPreIntegrationTable() = default;
vtkPreIntegrationTable::~vtkPreIntegrationTable() = default;

void vtkPreIntegrationTable::ChooseResolution(const vtkTetraTransferFunction* tf,
  const double scalarRange[2], double maxLength, int& ns, int& nl) const
{
  const double lo = scalarRange[0], hi = scalarRange[1];
  const double span = hi > lo ? hi - lo : 1.0;
  // Narrowest node interval that overlaps the scalar range.
  double gap = span;
  double tauMax = 0.0;
  if (tf)
  {
    const std::vector<double>& S = tf->GetNodeScalars();
    for (size_t i = 0; i + 1 < S.size(); ++i)
    {
      if (S[i + 1] > lo && S[i] < hi && S[i + 1] > S[i])
      {
        gap = std::min(gap, S[i + 1] - S[i]);
      }
    }
    tauMax = tf->MaxAttenuation(lo, hi);
  }
  ns = this->ScalarResolution;
  if (ns <= 0)
  {
    ns = static_cast<int>(std::ceil(2.0 * span / gap)) + 1;
    ns = std::max(32, std::min(256, ns));
  }
  nl = this->LengthResolution;
  if (nl <= 0)
  {
    nl = static_cast<int>(std::ceil(4.0 * tauMax * maxLength)) + 2;
    nl = std::max(16, std::min(128, nl));
    // Cap the size: shrink the length axis first, then the scalar axes.
    while (static_cast<long long>(ns) * ns * nl > this->MaxEntries && nl > 16)
    {
      nl = std::max(16, nl * 3 / 4);
    }
    while (static_cast<long long>(ns) * ns * nl > this->MaxEntries && ns > 8 &&
      this->ScalarResolution <= 0)
    {
      ns = ns * 7 / 8;
    }
  }
  ns = std::max(ns, 2);
  nl = std::max(nl, 2);
}

bool vtkPreIntegrationTable::Update(
  vtkTetraTransferFunction* tf, const double scalarRange[2], double maxLength, bool* rebuilt)
{
  if (rebuilt)
  {
    *rebuilt = false;
  }
  if (!tf || tf->GetNumberOfNodes() == 0)
  {
    vtkErrorMacro("No transfer function nodes: cannot build the pre-integration table.");
    return false;
  }
  if (!(maxLength > 0.0) || !std::isfinite(maxLength))
  {
    vtkErrorMacro("Longest segment " << maxLength << " must be > 0 and finite.");
    return false;
  }
  if (!(scalarRange[1] >= scalarRange[0]) || !std::isfinite(scalarRange[0]) ||
    !std::isfinite(scalarRange[1]))
  {
    vtkErrorMacro(
      "Scalar range [" << scalarRange[0] << ", " << scalarRange[1] << "] is not usable.");
    return false;
  }
  int ns, nl;
  this->ChooseResolution(tf, scalarRange, maxLength, ns, nl);
  double range[2] = { scalarRange[0], scalarRange[1] };
  if (!(range[1] > range[0]))
  {
    range[1] = range[0] + 1.0; // a constant field: any scalar axis will do
  }
  if (!this->Table.empty() && tf == this->BuiltTF && tf->GetMTime() == this->BuiltTFTime &&
    ns == this->NS && nl == this->NL && range[0] == this->Range[0] && range[1] == this->Range[1] &&
    maxLength == this->Length)
  {
    return true;
  }
  this->Range[0] = range[0];
  this->Range[1] = range[1];
  this->Length = maxLength;
  this->Build(tf, ns, nl);
  this->BuiltTF = tf;
  this->BuiltTFTime = tf->GetMTime();
  if (rebuilt)
  {
    *rebuilt = true;
  }
  return true;
}

void vtkPreIntegrationTable::Build(const vtkTetraTransferFunction* tf, int ns, int nl)
{
  const auto start = std::chrono::steady_clock::now();
  this->NS = ns;
  this->NL = nl;
  this->Table.assign(static_cast<size_t>(ns) * ns * nl * 4, 0.0f);
  float* table = this->Table.data();
  const double r0 = this->Range[0], dr = (this->Range[1] - this->Range[0]) / (ns - 1);
  const double dl = this->Length / (nl - 1);
  const size_t sliceStride = static_cast<size_t>(ns) * ns * 4;
  // One work item per (s_f, s_b) pair: split once, reuse for every length.
  vtkSMPTools::For(0, static_cast<vtkIdType>(ns) * ns,
    [&](vtkIdType begin, vtkIdType end)
    {
      std::vector<tv::LinearPiece> pieces;
      for (vtkIdType pair = begin; pair < end; ++pair)
      {
        const int i = static_cast<int>(pair % ns), j = static_cast<int>(pair / ns);
        const double sf = r0 + dr * i, sb = r0 + dr * j;
        tv::SplitAtNodes(*tf, sf, sb, pieces);
        float* out = table + static_cast<size_t>(pair) * 4;
        for (int k = 1; k < nl; ++k)
        {
          const double length = dl * k;
          double acc[4] = { 0.0, 0.0, 0.0, 0.0 };
          for (const tv::LinearPiece& p : pieces)
          {
            double piece[4];
            tv::IntegrateLinearPiece(p.CF, p.CB, p.TF, p.TB, (p.U1 - p.U0) * length, piece);
            tv::CompositeFrontToBack(acc, piece);
            if (acc[3] > 1.0 - 1e-12)
            {
              break; // what lies behind adds less than 1e-12
            }
          }
          float* e = out + sliceStride * k;
          for (int c = 0; c < 4; ++c)
          {
            e[c] = static_cast<float>(acc[c]);
          }
        }
      }
    });
  this->LastBuildSeconds =
    std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  ++this->NumberOfBuilds;
  this->Modified();
}

void vtkPreIntegrationTable::LookupOne(double sf, double sb, double length, double rgba[4]) const
{
  const double x[3] = { (sf - this->Range[0]) / (this->Range[1] - this->Range[0]) * (this->NS - 1),
    (sb - this->Range[0]) / (this->Range[1] - this->Range[0]) * (this->NS - 1),
    length / this->Length * (this->NL - 1) };
  const int n[3] = { this->NS, this->NS, this->NL };
  int i0[3];
  double w[3];
  for (int a = 0; a < 3; ++a)
  {
    const double c = std::max(0.0, std::min(static_cast<double>(n[a] - 1), x[a]));
    i0[a] = std::min(static_cast<int>(c), n[a] - 2);
    w[a] = c - i0[a];
  }
  rgba[0] = rgba[1] = rgba[2] = rgba[3] = 0.0;
  for (int corner = 0; corner < 8; ++corner)
  {
    const int di = corner & 1, dj = (corner >> 1) & 1, dk = (corner >> 2) & 1;
    const double weight = (di ? w[0] : 1 - w[0]) * (dj ? w[1] : 1 - w[1]) * (dk ? w[2] : 1 - w[2]);
    const size_t idx =
      ((static_cast<size_t>(i0[2] + dk) * this->NS + (i0[1] + dj)) * this->NS + (i0[0] + di)) * 4;
    for (int c = 0; c < 4; ++c)
    {
      rgba[c] += weight * this->Table[idx + c];
    }
  }
}

void vtkPreIntegrationTable::Lookup(double sf, double sb, double length, double rgba[4]) const
{
  rgba[0] = rgba[1] = rgba[2] = rgba[3] = 0.0;
  if (this->Table.empty() || !(length > 0.0) || std::isnan(sf) || std::isnan(sb))
  {
    return;
  }
  // Longer than the table: equal parts of a linear segment are linear segments.
  const int parts = std::min(64, static_cast<int>(std::ceil(length / this->Length)));
  if (parts <= 1)
  {
    this->LookupOne(sf, sb, length, rgba);
    return;
  }
  for (int p = 0; p < parts; ++p)
  {
    double piece[4];
    this->LookupOne(
      sf + (sb - sf) * p / parts, sf + (sb - sf) * (p + 1) / parts, length / parts, piece);
    tv::CompositeFrontToBack(rgba, piece);
  }
}

void vtkPreIntegrationTable::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "ScalarResolution: " << this->ScalarResolution << "\n";
  os << indent << "LengthResolution: " << this->LengthResolution << "\n";
  os << indent << "Table: " << this->NS << " x " << this->NS << " x " << this->NL << "\n";
  os << indent << "LastBuildSeconds: " << this->LastBuildSeconds << "\n";
}
