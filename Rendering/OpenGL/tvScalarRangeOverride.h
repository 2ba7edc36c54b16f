// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file   tvScalarRangeOverride.h
 * @brief  The optional scalar range that replaces the input's own (SetScalarRangeOverride).
 *
 * vtkTetraGPUVolumeMapper and vtkTetraVolumeMapper both hold one (a flag and a range, their
 * protected members HasScalarRangeOverride and ScalarRangeOverride), and
 * vtkTetraVolumeMapper and the ParaView representation hand theirs on to another mapper.
 * These helpers are the one definition of what a valid override is, when setting or clearing
 * one changes it, how it is printed and how it is handed on.
 */
#ifndef tvScalarRangeOverride_h
#define tvScalarRangeOverride_h

#include "vtkObject.h"
#include "vtkSetGet.h"

#include <cmath>
#include <ostream>

namespace tv
{
namespace range
{
/**
 * Set obj's override (has, range) to [lo, hi], with obj->Modified(), and return true when
 * that changed it. A range that is not finite with lo <= hi is refused with obj's error.
 */
inline bool SetOverride(vtkObject* obj, bool& has, double range[2], double lo, double hi)
{
  if (!std::isfinite(lo) || !std::isfinite(hi) || lo > hi)
  {
    vtkErrorWithObjectMacro(obj,
      "Scalar range override [" << lo << ", " << hi
                                << "] refused: it must be finite with lo <= hi.");
    return false;
  }
  if (has && range[0] == lo && range[1] == hi)
  {
    return false;
  }
  has = true;
  range[0] = lo;
  range[1] = hi;
  obj->Modified();
  return true;
}

/// Unset obj's override, with obj->Modified(); true when there was one.
inline bool ClearOverride(vtkObject* obj, bool& has)
{
  if (!has)
  {
    return false;
  }
  has = false;
  obj->Modified();
  return true;
}

/// Copy the override into out when there is one; returns whether there is.
inline bool GetOverride(bool has, const double range[2], double out[2])
{
  if (has)
  {
    out[0] = range[0];
    out[1] = range[1];
  }
  return has;
}

/// "lo hi", or "(none)" when unset, and the end of the line.
inline void PrintOverride(std::ostream& os, bool has, const double range[2])
{
  if (has)
  {
    os << range[0] << " " << range[1] << "\n";
  }
  else
  {
    os << "(none)\n";
  }
}

/// Give mapper m this override (SetScalarRangeOverride) or none (ClearScalarRangeOverride).
template <typename Mapper>
void HandOn(bool has, const double range[2], Mapper* m)
{
  if (has)
  {
    m->SetScalarRangeOverride(range[0], range[1]);
  }
  else
  {
    m->ClearScalarRangeOverride();
  }
}
} // namespace range
} // namespace tv

#endif
