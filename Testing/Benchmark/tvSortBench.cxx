// SPDX-License-Identifier: BSD-3-Clause
#include "tvSortBench.h"

#include "tvMedian.h"
#include "tvScenes.h"
#include "tvVisibilityOrderChecker.h"
#include "vtkMPVOVisibilitySort.h"
#include "vtkXMPVOVisibilitySort.h"

#include "vtkCamera.h"
#include "vtkCellCenterDepthSort.h"
#include "vtkIdTypeArray.h"
#include "vtkNew.h"
#include "vtkSMPTools.h"
#include "vtkSmartPointer.h"
#include "vtkUnstructuredGrid.h"

#include "tvJson.h"

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <fstream>
#include <iostream>

namespace
{
vtkSmartPointer<vtkVisibilitySort> MakeSort(const std::string& name, bool threads)
{
  if (name == "vtk-cell-center")
  {
    return vtkSmartPointer<vtkCellCenterDepthSort>::New();
  }
  vtkSmartPointer<vtkMPVOVisibilitySort> s;
  if (name == "xmpvo")
  {
    s = vtkSmartPointer<vtkXMPVOVisibilitySort>::New();
  }
  else
  {
    s = vtkSmartPointer<vtkMPVOVisibilitySort>::New();
    s->SetNonConvex(name == "mpvonc" ? 1 : 0);
  }
  s->SetUseThreads(threads);
  return s;
}

// One sort: InitTraversal and all batches; returns ms, fills order when asked.
double RunOnce(vtkVisibilitySort* sort, std::vector<vtkIdType>* order)
{
  const auto t0 = std::chrono::steady_clock::now();
  sort->InitTraversal();
  vtkIdType total = 0;
  while (vtkIdTypeArray* a = sort->GetNextCells())
  {
    total += a->GetNumberOfTuples();
    if (order)
    {
      order->insert(order->end(), a->GetPointer(0), a->GetPointer(0) + a->GetNumberOfTuples());
    }
  }
  const auto t1 = std::chrono::steady_clock::now();
  (void)total;
  return std::chrono::duration<double, std::milli>(t1 - t0).count();
}

// Median ms over poses 1..frames (pose 0 warms up); max cycles seen.
double TimeSort(const tv::Scene& scene, vtkUnstructuredGrid* grid, const std::string& name,
  bool threads, int frames, long long& cycles, int* convex = nullptr)
{
  vtkSmartPointer<vtkVisibilitySort> sort = MakeSort(name, threads);
  vtkNew<vtkCamera> cam;
  sort->SetInput(grid);
  sort->SetCamera(cam);
  sort->SetMaxCellsReturned(1000);
  tv::ApplyPose(scene.Pose(0), cam);
  RunOnce(sort, nullptr);
  std::vector<double> ms;
  cycles = 0;
  for (int k = 1; k <= frames; ++k)
  {
    tv::ApplyPose(scene.Pose(k), cam);
    ms.push_back(RunOnce(sort, nullptr));
    if (auto* m = vtkMPVOVisibilitySort::SafeDownCast(sort))
    {
      cycles = std::max<long long>(cycles, m->GetNumberOfCyclesFound());
      if (convex)
      {
        *convex = m->GetMeshIsConvex() ? 1 : 0;
      }
    }
  }
  return tv::Median(ms);
}
} // namespace

nlohmann::json tvSortBenchScene(const tv::Scene& scene, vtkUnstructuredGrid* grid, int frames,
  long checkLimit, bool singleThreadTimes)
{
  frames = std::max(frames, 1);
  nlohmann::json rows = nlohmann::json::array();
  const std::string name = scene.Name;
  const vtkIdType cells = grid->GetNumberOfCells();
  const bool check = cells <= checkLimit;
  tv::VisibilityOrderChecker checker;
  checker.MaxCells = checkLimit;
  vtkNew<vtkCamera> cam1;
  tv::ApplyPose(scene.Pose(1), cam1);
  if (check)
  {
    checker.SetGrid(grid);
    checker.SetCamera(cam1);
  }
  for (const std::string& sortName : tvSortBenchSortNames())
  {
    const bool ours = sortName != "vtk-cell-center";
    long long cycles = 0, cyclesSingle = 0;
    int convex = -1;
    const double ms = TimeSort(scene, grid, sortName, true, frames, cycles, &convex);
    nlohmann::json r = { { "scene", name }, { "sort", sortName }, { "ms_per_sort", ms },
      { "cells", cells } };
    if (convex >= 0)
    {
      r["mesh_convex"] = convex == 1; // as vtkMPVOVisibilitySort found it
    }
    if (ours && singleThreadTimes)
    {
      r["ms_per_sort_single_thread"] = TimeSort(scene, grid, sortName, false, frames, cyclesSingle);
      r["threads"] = vtkSMPTools::GetEstimatedNumberOfThreads();
    }
    if (check)
    {
      vtkSmartPointer<vtkVisibilitySort> sort = MakeSort(sortName, true);
      sort->SetInput(grid);
      sort->SetCamera(cam1);
      std::vector<vtkIdType> order;
      RunOnce(sort, &order);
      const tv::OrderCheck c = checker.Check(order, true);
      r["violations"] = c.Violations + c.Missing + c.Duplicates;
      r["overlapping_pairs"] = c.OverlappingPairs;
    }
    else
    {
      r["violations"] = nullptr;
    }
    if (ours)
    {
      r["cycles_found"] = cycles;
    }
    else
    {
      r["cycles_found"] = nullptr;
    }
    std::cerr << name << " " << sortName << ": " << ms << " ms/sort"
              << (r.contains("ms_per_sort_single_thread")
                     ? " (" + std::to_string(r["ms_per_sort_single_thread"].get<double>()) +
                       " single-threaded)"
                     : std::string())
              << ", violations " << r["violations"].dump() << "\n";
    rows.push_back(r);
  }
  return rows;
}

std::vector<std::string> tvSortBenchSortNames()
{
  return { "mpvo", "mpvonc", "xmpvo", "vtk-cell-center" };
}

int tvRunSortBench(
  const std::vector<std::string>& scenes, int frames, const std::string& jsonPath, long checkLimit)
{
  frames = std::max(frames, 1);
  if (!getenv("VTK_SMP_BACKEND_IN_USE") && std::string(vtkSMPTools::GetBackend()) == "Sequential")
  {
    vtkSMPTools::SetBackend("STDThread"); // the threaded figures need threads
  }
  nlohmann::json out;
  out["sorts"] = nlohmann::json::array();
  out["threads"] = vtkSMPTools::GetEstimatedNumberOfThreads();
  out["smp_backend"] = vtkSMPTools::GetBackend();
  int status = 0;
  for (const std::string& name : scenes)
  {
    tv::Scene scene;
    std::string error;
    if (!tv::MakeScene(name, scene, error))
    {
      std::cerr << "tetra-sort-bench: scene " << name << ": " << error << "\n";
      out["sorts"].push_back(
        { { "scene", name }, { "status", "unsupported" }, { "reason", error } });
      status = 1;
      continue;
    }
    for (auto& r : tvSortBenchScene(scene, scene.Grid, frames, checkLimit, true))
    {
      out["sorts"].push_back(r);
    }
  }
  const std::string text = out.dump(2);
  if (jsonPath.empty() || jsonPath == "-")
  {
    std::cout << text << "\n";
  }
  else
  {
    std::ofstream f(jsonPath);
    if (!f)
    {
      std::cerr << "tetra-sort-bench: cannot write " << jsonPath << "\n";
      return 2;
    }
    f << text << "\n";
  }
  return status;
}
