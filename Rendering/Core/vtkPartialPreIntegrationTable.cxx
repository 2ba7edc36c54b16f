// SPDX-License-Identifier: BSD-3-Clause
#include "vtkPartialPreIntegrationTable.h"

#include "tvSegmentIntegration.h"
#include "tvTransferFunctionPieces.h"

#include "vtkObjectFactory.h"
#include "vtkSMPTools.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <vector>

vtkStandardNewMacro(vtkPartialPreIntegrationTable);

namespace
{
struct SharedPsi
{
  std::vector<float> Table;
  double Seconds = 0.0;

  SharedPsi()
  {
    const auto start = std::chrono::steady_clock::now();
    const int n = vtkPartialPreIntegrationTable::Resolution;
    this->Table.assign(static_cast<size_t>(n) * n, 0.0f);
    float* t = this->Table.data();
    vtkSMPTools::For(0, n,
      [t, n](vtkIdType j0, vtkIdType j1)
      {
        for (vtkIdType j = j0; j < j1; ++j)
        {
          const double gb = static_cast<double>(j) / (n - 1);
          for (int i = 0; i < n; ++i)
          {
            const double gf = static_cast<double>(i) / (n - 1);
            // psi -> 0 as either depth -> infinity (gamma -> 1).
            const double v =
              (i == n - 1 || j == n - 1) ? 0.0 : tv::Psi(gf / (1.0 - gf), gb / (1.0 - gb));
            t[static_cast<size_t>(j) * n + i] = static_cast<float>(v);
          }
        }
      });
    this->Seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
};

const SharedPsi& Shared()
{
  static const SharedPsi shared; // C++11: initialised once, thread-safe
  return shared;
}
}

const float* vtkPartialPreIntegrationTable::GetSharedTable()
{
  return Shared().Table.data();
}

double vtkPartialPreIntegrationTable::GetBuildSeconds()
{
  return Shared().Seconds;
}

double vtkPartialPreIntegrationTable::Gamma(double D)
{
  if (!(D > 0.0))
  {
    return 0.0;
  }
  if (std::isinf(D))
  {
    return 1.0;
  }
  return D / (1.0 + D);
}

double vtkPartialPreIntegrationTable::Psi(double Df, double Db)
{
  const float* t = GetSharedTable();
  const int n = Resolution;
  const double x = Gamma(Df) * (n - 1), y = Gamma(Db) * (n - 1);
  const int i = std::min(static_cast<int>(x), n - 2), j = std::min(static_cast<int>(y), n - 2);
  const double wx = x - i, wy = y - j;
  const size_t r0 = static_cast<size_t>(j) * n, r1 = r0 + n;
  return (1 - wy) * ((1 - wx) * t[r0 + i] + wx * t[r0 + i + 1]) +
    wy * ((1 - wx) * t[r1 + i] + wx * t[r1 + i + 1]);
}

void vtkPartialPreIntegrationTable::IntegratePiece(
  const double cf[3], const double cb[3], double tauf, double taub, double length, double rgba[4])
{
  if (!(length > 0.0))
  {
    rgba[0] = rgba[1] = rgba[2] = rgba[3] = 0.0;
    return;
  }
  const double Df = std::max(tauf, 0.0) * length;
  const double Db = std::max(taub, 0.0) * length;
  const double zeta = std::exp(-0.5 * (Df + Db));
  // The table's psi may undershoot zeta by its interpolation error: keep psi in [zeta, 1].
  const double psi = std::max(zeta, std::min(1.0, Psi(Df, Db)));
  for (int c = 0; c < 3; ++c)
  {
    rgba[c] = cf[c] * (1.0 - psi) + cb[c] * (psi - zeta);
  }
  rgba[3] = 1.0 - zeta;
}

void vtkPartialPreIntegrationTable::IntegrateSegment(
  const vtkTetraTransferFunction& tf, double sf, double sb, double length, double rgba[4])
{
  rgba[0] = rgba[1] = rgba[2] = rgba[3] = 0.0;
  if (!(length > 0.0))
  {
    return;
  }
  std::vector<tv::LinearPiece> pieces;
  tv::SplitAtNodes(tf, sf, sb, pieces);
  for (const tv::LinearPiece& p : pieces)
  {
    double piece[4];
    IntegratePiece(p.CF, p.CB, p.TF, p.TB, (p.U1 - p.U0) * length, piece);
    tv::CompositeFrontToBack(rgba, piece);
  }
}

void vtkPartialPreIntegrationTable::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Resolution: " << Resolution << "\n";
}
