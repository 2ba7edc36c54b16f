// SPDX-License-Identifier: BSD-3-Clause
#include "tvBenchSuite.h"

#include <map>
#include <string>

namespace tv
{
using nlohmann::json;

double SuiteRmseLimit(const std::string& suite)
{
  // The stability suite asks where a method breaks; the features suite asks that an exact
  // method be exact (1/255 on an 8-bit display).
  return suite == "features" ? 1.0 / 255.0 : 0.01;
}

namespace
{
/// Which of the benchmark's sorts a mapper's "sort" note names (vtkProjectedTetrahedraMapper's
/// and vtkOpenGLCellProjectionMapper's notes name the class); "" when none.
std::string SortKey(const std::string& note, bool convex)
{
  if (note.find("vtkXMPVOVisibilitySort") != std::string::npos)
  {
    return "xmpvo";
  }
  if (note.find("vtkMPVOVisibilitySort") != std::string::npos)
  {
    // Both mappers let vtkMPVOVisibilitySort pick: MPVO on a convex mesh, MPVONC otherwise.
    return convex ? "mpvo" : "mpvonc";
  }
  if (note.find("vtkCellCenterDepthSort") != std::string::npos)
  {
    return "vtk-cell-center";
  }
  return "";
}
} // namespace

void AnnotateSortFigures(json& doc)
{
  if (!doc.contains("sorts") || !doc.contains("scenes"))
  {
    return;
  }
  std::map<std::string, std::map<std::string, json>> rows; // scene -> sort -> row
  for (const auto& r : doc["sorts"])
  {
    rows[r.value("scene", "")][r.value("sort", "")] = r;
  }
  for (auto& s : doc["scenes"])
  {
    const std::string scene = s.value("name", "");
    auto it = rows.find(scene);
    if (it == rows.end())
    {
      continue;
    }
    bool convex = false;
    for (const auto& kv : it->second)
    {
      if (kv.second.contains("mesh_convex"))
      {
        convex = kv.second["mesh_convex"].get<bool>();
      }
    }
    for (auto& r : s["results"])
    {
      if (!r.contains("sort") || !r["sort"].is_string())
      {
        continue;
      }
      const std::string key = SortKey(r["sort"].get<std::string>(), convex);
      auto row = it->second.find(key);
      if (key.empty() || row == it->second.end())
      {
        continue;
      }
      r["sort_key"] = key;
      r["sort_violations"] = row->second.value("violations", json(nullptr));
      r["sort_cycles_found"] = row->second.value("cycles_found", json(nullptr));
    }
  }
}

} // namespace tv
