// SPDX-License-Identifier: BSD-3-Clause
// The failure table of the stability suite as Markdown (tvBenchSuite.h): methods as columns,
// scenes as rows; then one line per failure; then the visibility sorts per scene.
#include "tvBenchSuite.h"
#include "tvBenchText.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <vector>

namespace tv
{
using nlohmann::json;

namespace
{
std::string Num(const json& v, const char* fmt = "%.2g")
{
  return text::Number(v, fmt, "n/a");
}

using text::Cell;
using text::Text;

/// The table cell of one result, and its failure line ("" when it did not fail).
std::string Verdict(const json& r, double limit, std::string& why)
{
  const std::string st = Text(r, "status");
  const std::string reason = Text(r, "reason");
  why.clear();
  if (st == "ok")
  {
    const long long nan =
      r.value("nan_pixels", json(0)).is_number() ? r["nan_pixels"].get<long long>() : 0;
    if (nan > 0)
    {
      why = std::to_string(nan) + " NaN/Inf pixels in views 0 and 1 (rmse " + Num(r["rmse"]) + ")";
      return "**NaN** " + std::to_string(nan) + " px";
    }
    if (!r["rmse"].is_number())
    {
      why = "no accuracy figure (" + Text(r, "accuracy") + ")";
      return "ok, no ref";
    }
    const double e = r["rmse"].get<double>();
    if (!std::isfinite(e) || e > limit)
    {
      why = "inaccurate: rmse " + Num(r["rmse"]) + " > " + Num(json(limit)) + " (max_abs " +
        Num(r["max_abs"]) + ", bad_pixels " + Num(r["bad_pixels"]) + ")";
      if (r.contains("sort_key") && r["sort_violations"].is_number())
      {
        why += "; its sort (" + Text(r, "sort_key") + ") has " + r["sort_violations"].dump() +
          " order violations on this scene";
      }
      return "**inaccurate** " + Num(r["rmse"]);
    }
    return "ok " + Num(r["rmse"]);
  }
  if (st == "unsupported")
  {
    why = "unsupported: " + (reason.empty() ? std::string("no reason given") : reason);
    return "unsupported";
  }
  why = (st.empty() ? std::string("no status") : st) + (reason.empty() ? "" : ": " + reason);
  return "**" + (st.empty() ? std::string("?") : st) + "**";
}

const json& Array(const json& j, const char* key)
{
  static const json empty = json::array();
  return j.contains(key) && j[key].is_array() ? j[key] : empty;
}
// A table's header row (`head` then the columns) and its rule row (`rule` then one per
// column).
void TableHeader(std::ostream& md, const std::string& head, const std::string& rule,
  const std::vector<std::string>& columns)
{
  md << head;
  for (const auto& c : columns)
  {
    md << " " << c << " |";
  }
  md << "\n" << rule;
  for (size_t i = 0; i < columns.size(); ++i)
  {
    md << "---|";
  }
  md << "\n";
}

// The machine, the suite's settings and the legend.
void SuiteIntro(const json& doc, double limit, std::ostream& md)
{
  const json machine = doc.value("machine", json::object());
  md << "Machine: " << Text(machine, "gl_renderer") << ", OpenGL " << Text(machine, "gl_version")
     << ", " << machine.value("cpus", json(nullptr)).dump() << " CPUs, backend "
     << (machine.contains("backend") ? Text(machine, "backend") : std::string("x")) << ".";
  if (doc.contains("suite"))
  {
    const json& s = doc["suite"];
    md << " Images " << s.value("size", 0) << "x" << s.value("size", 0) << ", "
       << s.value("frames", 0) << " timed frames, at most " << Num(s["timeout_s"], "%.0f")
       << " s per cell (each cell in its own process).\n\nCommand: `" << Text(s, "command") << "`";
  }
  md << "\n\nEach cell: `ok` and the rmse against the exact reference (worst of views 0 and 1), "
     << "or the failure: **inaccurate** (rmse > " << Num(json(limit)) << "), **NaN**, "
     << "unsupported, **timeout**, **crashed** (the worker died of a signal) or **error**.\n\n";
}

// One row per scene and one column per method, each cell the verdict; then the failures.
void SuiteTable(const json& doc, double limit, std::ostream& md)
{
  // Columns: the methods in the order of the first scene that lists them.
  std::vector<std::string> methods;
  for (const auto& s : Array(doc, "scenes"))
  {
    for (const auto& r : Array(s, "results"))
    {
      const std::string m = Text(r, "method");
      if (std::find(methods.begin(), methods.end(), m) == methods.end())
      {
        methods.push_back(m);
      }
    }
  }
  TableHeader(md, "| scene | tets |", "|---|---:|", methods);
  std::vector<std::string> failures;
  for (const auto& s : Array(doc, "scenes"))
  {
    const std::string scene = Text(s, "name");
    md << "| " << scene << " | " << (s["tets"].is_number() ? s["tets"].dump() : "-") << " |";
    for (const auto& m : methods)
    {
      const json* found = nullptr;
      for (const auto& r : Array(s, "results"))
      {
        if (Text(r, "method") == m)
        {
          found = &r;
        }
      }
      if (!found)
      {
        md << " - |";
        continue;
      }
      std::string why;
      md << " " << Cell(Verdict(*found, limit, why)) << " |";
      if (!why.empty())
      {
        failures.push_back("- " + scene + ", " + m + ": " + why);
      }
    }
    md << "\n";
  }
  md << "\n";
  if (failures.empty())
  {
    md << "No failures.\n";
  }
  else
  {
    md << "Failures (" << failures.size() << "):\n\n";
    for (const auto& f : failures)
    {
      md << Cell(f) << "\n";
    }
  }
}

// The visibility sorts' order violations and cycles per scene.
void SortsTable(const json& doc, std::ostream& md)
{
  std::vector<std::string> sorts, scenes;
  for (const auto& r : doc["sorts"])
  {
    const std::string so = Text(r, "sort"), sc = Text(r, "scene");
    if (std::find(sorts.begin(), sorts.end(), so) == sorts.end())
    {
      sorts.push_back(so);
    }
    if (std::find(scenes.begin(), scenes.end(), sc) == scenes.end())
    {
      scenes.push_back(sc);
    }
  }
  md << "\nVisibility sorts on the same scenes (the tets the mappers render, camera pose 1): "
     << "order violations (overlapping pairs in the wrong order, plus cells missing or "
     << "repeated; `unchecked` above the check limit) / cycles found (`-`: the sort does not "
     << "look for cycles).\n\n";
  TableHeader(md, "| scene |", "|---|", sorts);
  std::vector<std::string> sortFailures;
  for (const auto& sc : scenes)
  {
    md << "| " << sc << " |";
    for (const auto& so : sorts)
    {
      const json* found = nullptr;
      for (const auto& r : doc["sorts"])
      {
        if (Text(r, "scene") == sc && Text(r, "sort") == so)
        {
          found = &r;
        }
      }
      if (!found)
      {
        md << " - |";
        continue;
      }
      const json& r = *found;
      const std::string st = r.contains("status") ? Text(r, "status") : "ok";
      if (st != "ok")
      {
        md << " **" << st << "** |";
        sortFailures.push_back("- " + sc + ", " + so + ": " + st + ": " + Text(r, "reason"));
        continue;
      }
      const std::string v = r["violations"].is_number() ? r["violations"].dump() : "unchecked";
      const std::string c = r["cycles_found"].is_number() ? r["cycles_found"].dump() : "-";
      md << " " << v << " / " << c << " |";
      if (r["violations"].is_number() && r["violations"].get<long long>() > 0)
      {
        sortFailures.push_back("- " + sc + ", " + so + ": " + v + " order violations of " +
          r.value("overlapping_pairs", json(nullptr)).dump() + " overlapping pairs" +
          (c != "-" && c != "0" ? " (" + c + " cycles found)" : ""));
      }
    }
    md << "\n";
  }
  if (!sortFailures.empty())
  {
    md << "\n";
    for (const auto& f : sortFailures)
    {
      md << Cell(f) << "\n";
    }
  }
}
} // namespace

std::string SuiteMarkdown(const json& doc)
{
  const double limit = doc.contains("suite") && doc["suite"].contains("rmse_limit")
    ? doc["suite"]["rmse_limit"].get<double>()
    : SuiteRmseLimit();
  std::ostringstream md;
  SuiteIntro(doc, limit, md);
  SuiteTable(doc, limit, md);
  if (doc.contains("sorts") && !doc["sorts"].empty())
  {
    SortsTable(doc, md);
  }
  return md.str();
}

} // namespace tv
