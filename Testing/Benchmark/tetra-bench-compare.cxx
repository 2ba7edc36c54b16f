// SPDX-License-Identifier: BSD-3-Clause
// tetra-bench-compare: the same tetra-bench run on two backends must agree (docs/design.md section
// 7).
//
//   tetra-bench-compare A.json A_DUMP B.json B_DUMP [--max-abs X] [--rmse Y] [--figure-tol Z]
//                       [--backends x,osmesa]
//
// A_DUMP and B_DUMP are the TETRA_BENCH_DUMP folders of the two runs (view 0 of each method
// as raw premultiplied float RGBA). For every scene and method of A: the same status in B;
// for "ok" results rmse, max_abs and bad_pixels within --figure-tol of A's and nan_pixels
// equal; and the two images of view 0 within --max-abs (any channel) and --rmse (all
// channels) of each other (vtkTetraImageMetrics). --backends checks the machine blocks.
// Prints every figure; exit 0 when all agree, 1 otherwise, 2 on bad usage.
#include "vtkTetraImageMetrics.h"

#include "tvJson.h"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

using nlohmann::json;

namespace
{
bool ReadRaw(const std::string& file, std::vector<float>& px)
{
  std::ifstream f(file, std::ios::binary | std::ios::ate);
  if (!f)
  {
    return false;
  }
  const std::streamsize n = f.tellg();
  f.seekg(0);
  px.resize(static_cast<size_t>(n) / sizeof(float));
  return static_cast<bool>(f.read(reinterpret_cast<char*>(px.data()), n));
}

double Figure(const json& r, const char* k)
{
  return r.contains(k) && r[k].is_number() ? r[k].get<double>() : std::nan("");
}
} // namespace

int main(int argc, char* argv[])
{
  if (argc < 5)
  {
    std::cerr << "usage: tetra-bench-compare A.json A_DUMP B.json B_DUMP [--max-abs X] "
                 "[--rmse Y] [--figure-tol Z] [--backends A,B]\n";
    return 2;
  }
  double maxAbs = 1.0 / 255.0, rmse = 0.1 / 255.0, figTol = 1e-4;
  std::string backends;
  for (int i = 5; i + 1 < argc; i += 2)
  {
    const std::string o = argv[i];
    if (o == "--max-abs")
      maxAbs = std::atof(argv[i + 1]);
    else if (o == "--rmse")
      rmse = std::atof(argv[i + 1]);
    else if (o == "--figure-tol")
      figTol = std::atof(argv[i + 1]);
    else if (o == "--backends")
      backends = argv[i + 1];
    else
    {
      std::cerr << "unknown option " << o << "\n";
      return 2;
    }
  }
  json a, b;
  try
  {
    std::ifstream fa(argv[1]), fb(argv[3]);
    a = json::parse(fa);
    b = json::parse(fb);
  }
  catch (const std::exception& e)
  {
    std::cerr << "cannot read the JSON files: " << e.what() << "\n";
    return 1;
  }
  int bad = 0, compared = 0;
  if (!backends.empty())
  {
    const std::string want = backends;
    const std::string got =
      a["machine"].value("backend", "?") + "," + b["machine"].value("backend", "?");
    std::cout << "backends: " << got << "\n";
    if (got != want)
    {
      std::cout << "FAIL: backends " << got << ", expected " << want << "\n";
      ++bad;
    }
  }
  for (const auto& sa : a["scenes"])
  {
    const json* sb = nullptr;
    for (const auto& s : b["scenes"])
    {
      if (s["name"] == sa["name"])
      {
        sb = &s;
      }
    }
    if (!sb)
    {
      std::cout << "FAIL: scene " << sa["name"] << " missing in B\n";
      ++bad;
      continue;
    }
    for (const auto& ra : sa["results"])
    {
      const std::string m = ra["method"];
      const json* rb = nullptr;
      for (const auto& r : (*sb)["results"])
      {
        if (r["method"] == m)
        {
          rb = &r;
        }
      }
      if (!rb || (*rb)["status"] != ra["status"])
      {
        std::cout << "FAIL: " << m << ": status " << ra["status"] << " against "
                  << (rb ? (*rb)["status"].dump() : "missing") << "\n";
        ++bad;
        continue;
      }
      if (ra["status"] != "ok")
      {
        continue;
      }
      for (const char* k : { "rmse", "max_abs", "bad_pixels" })
      {
        const double x = Figure(ra, k), y = Figure(*rb, k);
        std::cout << m << " " << k << ": " << x << " / " << y << "\n";
        if (!(std::fabs(x - y) <= figTol))
        {
          std::cout << "FAIL: " << m << " " << k << " differs by more than " << figTol << "\n";
          ++bad;
        }
      }
      if (ra["nan_pixels"] != (*rb)["nan_pixels"] || ra["nan_pixels"] != 0)
      {
        std::cout << "FAIL: " << m << " nan_pixels " << ra["nan_pixels"] << " / "
                  << (*rb)["nan_pixels"] << "\n";
        ++bad;
      }
      if (m == "reference")
      {
        continue; // the CPU reference is the same code on both backends (and not dumped)
      }
      std::vector<float> ia, ib;
      if (!ReadRaw(std::string(argv[2]) + "/" + m + ".raw", ia) ||
        !ReadRaw(std::string(argv[4]) + "/" + m + ".raw", ib) || ia.size() != ib.size() ||
        ia.empty())
      {
        std::cout << "FAIL: " << m << ": the view-0 images are missing or of different sizes\n";
        ++bad;
        continue;
      }
      const auto c =
        vtkTetraImageMetrics::Compare(ia.data(), ib.data(), static_cast<long long>(ia.size() / 4));
      std::cout << m << " image A vs B: max_abs " << c.MaxAbs << " rmse " << c.RMSE << " nan "
                << c.NaNPixels << "\n";
      ++compared;
      if (!(c.MaxAbs <= maxAbs && c.RMSE <= rmse && c.NaNPixels == 0))
      {
        std::cout << "FAIL: " << m << " images differ beyond max_abs " << maxAbs << " / rmse "
                  << rmse << "\n";
        ++bad;
      }
    }
  }
  if (compared == 0)
  {
    std::cout << "FAIL: no image compared\n";
    ++bad;
  }
  std::cout << (bad ? "FAIL" : "PASS") << ": " << compared << " images compared, " << bad
            << " problem(s)\n";
  return bad ? 1 : 0;
}
