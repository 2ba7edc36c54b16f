// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file   tvPrintFields.h
 * @brief  PrintSelf's "Name: value" lines, written once for the classes that print many.
 *
 * tv::PrintFields(os, indent, "A", this->A, "B", this->B, ...) prints one line a pair,
 * `indent` then `Name: value`, as vtkObject::PrintSelf's subclasses do by hand.
 */
#ifndef tvPrintFields_h
#define tvPrintFields_h

#include "vtkIndent.h"

#include <ostream>

namespace tv
{
inline void PrintFields(std::ostream&, vtkIndent) {}

/// One "name: value" line at indent per (name, value) pair, in order.
template <typename T, typename... Rest>
void PrintFields(
  std::ostream& os, vtkIndent indent, const char* name, const T& value, const Rest&... rest)
{
  os << indent << name << ": " << value << "\n";
  PrintFields(os, indent, rest...);
}
} // namespace tv

#endif
