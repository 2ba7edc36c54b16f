// SPDX-License-Identifier: BSD-3-Clause
// Benchmark support: the median of a set of timings.
#ifndef tvMedian_h
#define tvMedian_h

#include <algorithm>
#include <vector>

namespace tv
{
/// The median of `v` (the mean of the two middle values for an even count); 0 when empty.
inline double Median(std::vector<double> v)
{
  if (v.empty())
  {
    return 0.0;
  }
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}
}

#endif
