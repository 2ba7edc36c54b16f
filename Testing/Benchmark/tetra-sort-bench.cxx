// SPDX-License-Identifier: BSD-3-Clause
// tetra-sort-bench: the visibility sort benchmark alone (what `tetra-bench --sort` runs).
#include "tvSortBench.h"

#include <CLI/CLI.hpp>

#include <sstream>

int main(int argc, char** argv)
{
  CLI::App app{ "Time the visibility sorts (MPVO, MPVONC, XMPVO, vtkCellCenterDepthSort)" };
  std::string scenes = "grid32,bluntfin,loxpost,torus";
  int frames = 8;
  std::string json = "-";
  long checkLimit = 60000;
  app.add_option("--scene", scenes, "scene names, comma separated");
  app.add_option("--frames", frames, "camera poses timed (after one warm-up pose)");
  app.add_option("--json", json, "output file ('-': stdout)");
  app.add_option("--check-limit", checkLimit, "largest mesh checked pair by pair");
  app.add_flag("--sort", "accepted for tetra-bench compatibility");
  CLI11_PARSE(app, argc, argv);
  std::vector<std::string> list;
  std::stringstream ss(scenes);
  for (std::string s; std::getline(ss, s, ',');)
  {
    if (!s.empty())
    {
      list.push_back(s);
    }
  }
  return tvRunSortBench(list, frames, json, checkLimit);
}
