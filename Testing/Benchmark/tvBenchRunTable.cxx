// SPDX-License-Identifier: BSD-3-Clause
#include "tvBenchRunTable.h"

#include "tvBenchSuite.h"
#include "tvBenchText.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <vector>

namespace tv
{
using nlohmann::json;

namespace
{
/// `v` with `fmt`, or "" when it is not a finite number.
std::string Fmt(const json& v, const char* fmt)
{
  return v.is_number() && std::isfinite(v.get<double>()) ? text::Number(v, fmt, "") : "";
}

const json* Find(const json& scene, const std::string& method)
{
  for (const auto& r : scene["results"])
  {
    if (text::Text(r, "method") == method)
    {
      return &r;
    }
  }
  return nullptr;
}

/// a / b as "%.2f" when both are positive finite numbers.
std::string Ratio(const json& a, const json* b, const char* key)
{
  if (!b || text::Text(*b, "status") != "ok" || !a.contains(key) || !b->contains(key) ||
    !a[key].is_number() || !(*b)[key].is_number())
  {
    return "";
  }
  const double x = a[key].get<double>(), y = (*b)[key].get<double>();
  if (!(y > 0.0) || !std::isfinite(x) || !std::isfinite(y))
  {
    return "";
  }
  return Fmt(json(x / y), x / y < 0.01 ? "%.1e" : "%.2f");
}
} // namespace

std::string RunMarkdown(const json& doc)
{
  std::ostringstream md;
  const json& m = doc.contains("machine") ? doc["machine"] : json::object();
  md << "Machine: " << text::Text(m, "gl_renderer") << ", " << text::Text(m, "gl_version") << ", "
     << (m.contains("cpus") ? m["cpus"].dump() : std::string("?")) << " cpus; "
     << (doc.contains("frames") ? doc["frames"].dump() : std::string("?"))
     << " timed frames per method. Ratios are to vtk-projected-tetra on the same scene.\n\n";
  md << "| scene | tets | method | status | ms/frame | first frame ms | TF change ms | "
        "tets/s | rmse | max_abs | nan | GPU B/tet | ms / PT | rmse / PT |\n";
  md << "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  std::vector<std::string> notes;
  for (const auto& s : doc["scenes"])
  {
    const std::string name = text::Text(s, "name");
    const json* pt = Find(s, "vtk-projected-tetra");
    for (const auto& r : s["results"])
    {
      const std::string method = text::Text(r, "method");
      const std::string status = text::Text(r, "status");
      md << "| " << name << " | " << (s.contains("tets") ? s["tets"].dump() : "") << " | " << method
         << " | " << status << " | ";
      if (status == "ok")
      {
        md << Fmt(r["ms_per_frame"], "%.0f") << " | " << Fmt(r["first_frame_ms"], "%.0f") << " | "
           << Fmt(r["tf_change_ms"], "%.0f") << " | " << Fmt(r["tets_per_s"], "%.3g") << " | "
           << Fmt(r["rmse"], "%.2e") << " | " << Fmt(r["max_abs"], "%.3f") << " | "
           << (r["nan_pixels"].is_number() ? r["nan_pixels"].dump() : "") << " | "
           << Fmt(r["bytes_per_tet"], "%.1f") << " | " << Ratio(r, pt, "ms_per_frame") << " | "
           << Ratio(r, pt, "rmse") << " |\n";
      }
      else
      {
        md << " |  |  |  |  |  |  |  |  |  |\n";
        notes.push_back(
          "- " + name + ", " + method + ": " + status + ": " + text::Text(r, "reason"));
      }
    }
  }
  if (!notes.empty())
  {
    md << "\n";
    for (const auto& n : notes)
    {
      md << text::Cell(n) << "\n";
    }
  }
  return md.str();
}

bool WriteMarkdown(const json& doc, const std::string& file, std::string& error)
{
  try
  {
    const std::string text = doc.contains("suite") ? SuiteMarkdown(doc) : RunMarkdown(doc);
    std::ofstream f(file);
    f << text;
    if (!f)
    {
      error = "cannot write " + file;
      return false;
    }
  }
  catch (const std::exception& e)
  {
    error = std::string("bad tetra-bench JSON: ") + e.what();
    return false;
  }
  return true;
}

} // namespace tv
