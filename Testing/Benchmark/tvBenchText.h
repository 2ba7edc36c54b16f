// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file tvBenchText.h
 * @brief Small text helpers shared by tetra-bench's Markdown tables (tvBenchMarkdown.cxx,
 *        tvBenchRunTable.cxx).
 */
#ifndef tvBenchText_h
#define tvBenchText_h

#include "tvJson.h"

#include <cstdio>
#include <string>

namespace tv
{
namespace text
{
/// `v` printed with `fmt`, or `missing` when it is not a number.
inline std::string Number(const nlohmann::json& v, const char* fmt, const char* missing)
{
  if (!v.is_number())
  {
    return missing;
  }
  char buf[64];
  std::snprintf(buf, sizeof(buf), fmt, v.get<double>());
  return buf;
}

/// r[key] when it is a string, else "".
inline std::string Text(const nlohmann::json& r, const char* key)
{
  return r.contains(key) && r[key].is_string() ? r[key].get<std::string>() : std::string();
}

/// A Markdown table cell: no '|' (made '/') and no line break (made ' ').
inline std::string Cell(std::string s)
{
  for (auto& c : s)
  {
    if (c == '|' || c == '\n')
    {
      c = (c == '|') ? '/' : ' ';
    }
  }
  return s;
}
} // namespace text
} // namespace tv

#endif
