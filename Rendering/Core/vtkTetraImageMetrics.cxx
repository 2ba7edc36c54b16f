// SPDX-License-Identifier: BSD-3-Clause
#include "vtkTetraImageMetrics.h"

#include "vtkDataArray.h"
#include "vtkImageData.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"

#include <algorithm>
#include <cmath>
#include <vector>

vtkStandardNewMacro(vtkTetraImageMetrics);

vtkTetraImageMetrics::Result vtkTetraImageMetrics::Compare(
  const float* test, const float* reference, long long pixels)
{
  Result r;
  if (!test || !reference || pixels <= 0)
  {
    return r;
  }
  double sum = 0.0;
  long long bad = 0, counted = 0;
  for (long long p = 0; p < pixels; ++p)
  {
    const float* a = test + 4 * p;
    const float* b = reference + 4 * p;
    if (!std::isfinite(a[0]) || !std::isfinite(a[1]) || !std::isfinite(a[2]) ||
      !std::isfinite(a[3]))
    {
      ++r.NaNPixels;
      continue;
    }
    bool isBad = false;
    for (int c = 0; c < 4; ++c)
    {
      const double d = std::fabs(static_cast<double>(a[c]) - static_cast<double>(b[c]));
      sum += d * d;
      r.MaxAbs = std::max(r.MaxAbs, d);
      isBad = isBad || d > BadPixelThreshold;
    }
    bad += isBad ? 1 : 0;
    ++counted;
  }
  r.RMSE = counted ? std::sqrt(sum / (4.0 * counted)) : 0.0;
  r.BadPixels = static_cast<double>(bad) / static_cast<double>(pixels);
  r.Valid = true;
  return r;
}

vtkTetraImageMetrics::Result vtkTetraImageMetrics::Compare(
  vtkImageData* test, vtkImageData* reference)
{
  Result r;
  if (!test || !reference)
  {
    return r;
  }
  int da[3], db[3];
  test->GetDimensions(da);
  reference->GetDimensions(db);
  vtkDataArray* a = test->GetPointData()->GetScalars();
  vtkDataArray* b = reference->GetPointData()->GetScalars();
  if (!a || !b || da[0] != db[0] || da[1] != db[1] || da[2] != db[2] ||
    a->GetNumberOfComponents() != 4 || b->GetNumberOfComponents() != 4)
  {
    return r;
  }
  const long long n = a->GetNumberOfTuples();
  std::vector<float> fa(4 * n), fb(4 * n);
  for (long long i = 0; i < n; ++i)
  {
    for (int c = 0; c < 4; ++c)
    {
      fa[4 * i + c] = static_cast<float>(a->GetComponent(i, c));
      fb[4 * i + c] = static_cast<float>(b->GetComponent(i, c));
    }
  }
  return Compare(fa.data(), fb.data(), n);
}

void vtkTetraImageMetrics::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
}
