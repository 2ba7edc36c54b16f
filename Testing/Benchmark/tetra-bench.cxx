// SPDX-License-Identifier: BSD-3-Clause
// tetra-bench: speed and accuracy of every method on the named scenes (docs/design.md section 6).
//
// The parent process builds each scene once (for its tet and point counts), then runs each
// (scene, method) pair in a child process: tetra-bench itself, re-executed with the hidden
// --worker option, which writes its result to a temporary JSON file. The parent waits at most
// --timeout-s seconds: a child that runs longer is killed ("timeout"), one that dies by a
// signal is "crashed", and the parent goes on with the next pair (tvBenchChild.h).
//
// --suite stability: every method on every adversarial scene (tv::StabilitySceneNames()) at a
// moderate size (default 128, 2 frames, 120 s per cell), plus the visibility sorts' order
// checked on each scene (a "sorts" section; tvBenchSuite.h); --markdown F.md writes the
// failure table (tvBenchMarkdown.cxx). --suite features: every method on the feature variants
// (tv::FeatureSceneNames(): blend modes, clipping planes, isosurfaces, shading) at 512x512,
// 2 frames, 600 s per cell, inaccurate above rmse 1/255, no sorts; the same failure table.
// Outside a suite --markdown writes one row per scene and
// method (tvBenchRunTable.h), the table `./run bench` puts in the README.
//
// --backend osmesa: tetra-bench execs tetra-bench-osmesa (beside it, the same sources
// compiled with TV_OSMESA and linked with libOSMesa first) with DISPLAY unset; --backend egl
// likewise execs tetra-bench-egl (TV_EGL, TetraVolumeEGL first: a GPU with no X server).
// --gl-info prints the GL the backend gets (vendor, renderer, version) and runs nothing.
#include "tvBenchChild.h"
#include "tvBenchMethod.h"
#include "tvBenchReference.h"
#include "tvBenchRun.h"
#include "tvBenchRunTable.h"
#include "tvBenchSuite.h"
#include "tvBlendModes.h"
#include "tvScenes.h"
#include "tvSortBench.h"

#include "vtkNew.h"
#include "vtkTetraMesh.h"
#include "vtkUnstructuredGrid.h"

#include "tvJson.h"
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>
#include <sstream>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>

using nlohmann::json;

namespace
{
struct Args
{
  std::vector<std::string> Scenes;
  std::vector<std::string> Methods;
  int Size = 512;
  int Frames = 8;
  std::string Json;
  std::string Chart;
  std::string Mesh;
  std::string Array;
  std::string Backend = "x";
  bool Sort = false;
  std::string Suite;
  std::string Images;
  double TimeoutS = 600;
  int Threads = 0; // CPU methods' threads (0: all cores)
  // hidden: one (scene, method) pair in this process
  bool Worker = false;
  std::string WorkerOut;
  bool SortWorker = false; // hidden: the sorts of one scene in this process
  long CheckLimit = 60000; // order check of the sorts up to this many tets
  std::string Markdown;
  std::string Command; // the command line, for the suite's report
};

std::vector<std::string> Split(const std::vector<std::string>& in)
{
  std::vector<std::string> out;
  for (const auto& s : in)
  {
    std::stringstream ss(s);
    std::string item;
    while (std::getline(ss, item, ','))
    {
      if (!item.empty())
      {
        out.push_back(item);
      }
    }
  }
  return out;
}

bool LoadScene(const Args& a, const std::string& name, tv::Scene& scene, std::string& error)
{
  const bool ok = a.Mesh.empty() ? tv::MakeScene(name, scene, error)
                                 : tv::MakeMeshScene(a.Mesh, a.Array, scene, error);
  scene.Width = scene.Height = a.Size;
  return ok;
}

int RunWorker(const Args& a)
{
  json out;
  json machine = json::object();
  tv::Scene scene;
  std::string error;
  vtkNew<vtkTetraMesh> mesh;
  const std::string method = a.Methods.empty() ? "" : a.Methods[0];
  if (!LoadScene(a, a.Scenes.empty() ? "" : a.Scenes[0], scene, error) ||
    !tv::BuildSceneMesh(scene, mesh, error))
  {
    out["result"] = tv::EmptyResult(method, "error", error);
  }
  else
  {
    tv::BenchOptions o;
    o.Width = o.Height = a.Size;
    o.Frames = a.Frames;
    o.ImagesDir = a.Images;
    out["result"] = tv::RunMethodOnScene(scene, mesh, method, o, &machine);
  }
  out["machine"] = machine;
  std::ofstream f(a.WorkerOut);
  f << out.dump() << "\n";
  return f ? 0 : 1;
}

/// The sorts of one scene on the tets the mappers render (worker side of the suite).
int RunSortWorker(const Args& a)
{
  json out;
  tv::Scene scene;
  std::string error;
  vtkNew<vtkTetraMesh> mesh;
  if (!LoadScene(a, a.Scenes.empty() ? "" : a.Scenes[0], scene, error) ||
    !tv::BuildSceneMesh(scene, mesh, error))
  {
    out["error"] = error;
  }
  else
  {
    out["sorts"] =
      tvSortBenchScene(scene, mesh->GetTetrahedralGrid(), a.Frames, a.CheckLimit, false);
  }
  std::ofstream f(a.WorkerOut);
  f << out.dump() << "\n";
  return f ? 0 : 1;
}

/// Run one (scene, method) pair in a child process; the result, whatever happens.
json RunChild(const std::string& exe, const Args& a, const std::string& scene,
  const std::string& method, json& machine)
{
  std::vector<std::string> args = { "--worker", "--method", method, "--size",
    std::to_string(a.Size), "--frames", std::to_string(a.Frames) };
  if (a.Mesh.empty())
  {
    args.insert(args.end(), { "--scene", scene });
  }
  else
  {
    args.insert(args.end(), { "--mesh", a.Mesh, "--array", a.Array });
  }
  if (!a.Images.empty())
  {
    args.insert(args.end(), { "--images", a.Images });
  }
  if (a.Threads > 0)
  {
    args.insert(args.end(), { "--threads", std::to_string(a.Threads) });
  }
  const tv::WorkerOutcome o = tv::RunWorkerProcess(exe, args, a.TimeoutS);
  json result;
  if (o.Status != "ok")
  {
    result = tv::EmptyResult(method, o.Status, o.Reason);
  }
  else
  {
    try
    {
      const json& j = o.Document;
      result = j.at("result");
      if (j.contains("machine") && !j["machine"].empty() &&
        (machine.empty() || machine.value("gl_renderer", "") == "unknown"))
      {
        machine = j["machine"];
      }
      if (o.ExitCode != 0 && result.value("status", "") == "ok")
      {
        result["status"] = "error";
        result["reason"] = "worker exited with status " + std::to_string(o.ExitCode);
      }
    }
    catch (const std::exception&)
    {
      result = tv::EmptyResult(method, "error",
        "worker exited with status " + std::to_string(o.ExitCode) + " and no result");
    }
  }
  result["wall_s"] = o.WallS;
  return result;
}

/// The sorts section of the suite: each scene's sorts in a child process.
json RunSortsChildren(const std::string& exe, const Args& a)
{
  json rows = json::array();
  for (const auto& name : a.Scenes)
  {
    std::cerr << "tetra-bench: sorts on " << name << "\n";
    const tv::WorkerOutcome o = tv::RunWorkerProcess(exe,
      { "--worker", "--sort-worker", "--scene", name, "--size", std::to_string(a.Size), "--frames",
        std::to_string(a.Frames), "--check-limit", std::to_string(a.CheckLimit) },
      a.TimeoutS);
    std::string status = o.Status, reason = o.Reason;
    if (o.Status == "ok" && o.Document.contains("sorts"))
    {
      for (json r : o.Document["sorts"])
      {
        r["status"] = "ok";
        r["wall_s"] = o.WallS;
        rows.push_back(r);
      }
      continue;
    }
    if (o.Status == "ok")
    {
      status = "error";
      reason = o.Document.value("error", "no sorts in the worker's result");
    }
    for (const auto& sort : tvSortBenchSortNames())
    {
      rows.push_back(
        { { "scene", name }, { "sort", sort }, { "status", status }, { "reason", reason },
          { "violations", nullptr }, { "cycles_found", nullptr }, { "ms_per_sort", nullptr } });
    }
  }
  return rows;
}

/// Every (scene, method) pair of `list` in child processes: the "scenes" array.
json RunScenes(const std::string& exe, const Args& a, const std::vector<std::string>& list,
  json& machine, int& failures)
{
  json scenesOut = json::array();
  for (const auto& name : a.Scenes)
  {
    json sj = { { "size", { a.Size, a.Size } } };
    tv::Scene scene;
    std::string error;
    vtkNew<vtkTetraMesh> mesh;
    std::cerr << "tetra-bench: scene " << name << "\n";
    const bool ok = LoadScene(a, name, scene, error) && tv::BuildSceneMesh(scene, mesh, error);
    sj["name"] = a.Mesh.empty() ? name : scene.Name;
    if (!ok)
    {
      std::cerr << "tetra-bench: scene " << name << ": " << error << "\n";
      sj["tets"] = nullptr;
      sj["points"] = nullptr;
      sj["error"] = error;
    }
    else
    {
      sj["tets"] = mesh->GetNumberOfTets();
      sj["points"] = mesh->GetNumberOfPoints();
      sj["description"] = scene.Description;
      const auto& rep = mesh->GetReport();
      sj["mesh_report"] = { { "degenerate_tets", rep.DegenerateTets },
        { "inverted_tets", rep.InvertedTets }, { "non_manifold_faces", rep.NonManifoldFaces },
        { "boundary_faces", rep.BoundaryFaces }, { "non_tetra_cells", rep.NonTetraCells } };
      sj["array"] = scene.Array;
      sj["blend_mode"] = tv::blend::ModeName(scene.BlendMode); // vtkVolumeMapper::BlendModes
    }
    sj["results"] = json::array();
    for (const auto& m : list)
    {
      json r;
      if (!ok)
      {
        r = tv::EmptyResult(m, "error", "scene could not be built: " + error);
      }
      else
      {
        std::cerr << "tetra-bench: " << name << " " << m << ": start\n";
        r = RunChild(exe, a, name, m, machine);
      }
      const std::string st = r.value("status", "?");
      std::cerr << "tetra-bench: " << name << " " << m << ": " << st;
      if (st == "ok" && r["ms_per_frame"].is_number())
      {
        std::cerr << ", " << r["ms_per_frame"].get<double>() << " ms/frame";
        if (r["rmse"].is_number())
        {
          std::cerr << ", rmse " << r["rmse"].get<double>();
        }
      }
      else if (r.contains("reason"))
      {
        std::cerr << " (" << r["reason"].get<std::string>() << ")";
      }
      std::cerr << "\n";
      failures += (st == "ok" || st == "unsupported") ? 0 : 1;
      sj["results"].push_back(r);
    }
    scenesOut.push_back(sj);
  }
  return scenesOut;
}

bool WriteJson(const json& doc, const std::string& file)
{
  std::ofstream f(file);
  f << doc.dump(1) << "\n";
  if (!f)
  {
    std::cerr << "tetra-bench: cannot write " << file << "\n";
    return false;
  }
  std::cerr << "tetra-bench: wrote " << file << "\n";
  return true;
}

#if !defined(TV_OSMESA) && !defined(TV_EGL)
/// --backend osmesa or egl in tetra-bench: exec tetra-bench-<backend> (beside this
/// executable) with the same arguments and no DISPLAY. Returns only when that cannot be done.
int ExecHeadless(const std::string& backend, const char* argv0, char* argv[])
{
  std::string exe = tv::SelfExe(argv0);
  exe = exe.substr(0, exe.find_last_of('/') + 1) + "tetra-bench-" + backend;
  if (access(exe.c_str(), X_OK) != 0)
  {
    std::cerr << "tetra-bench: --backend " << backend << " needs " << exe
              << ", which is not built (configure found no "
              << (backend == "egl" ? "EGL: libegl-dev" : "OSMesa: libosmesa6-dev") << ")\n";
    return 3;
  }
  unsetenv("DISPLAY");
  argv[0] = const_cast<char*>(exe.c_str());
  execv(exe.c_str(), argv);
  std::cerr << "tetra-bench: cannot exec " << exe << ": " << strerror(errno) << "\n";
  return 3;
}
#endif
// The command line's values that are not in Args.
struct Cli
{
  std::vector<std::string> Scenes, Methods;
  std::string MethodHelp;
  CLI::Option* SizeOpt = nullptr;
  CLI::Option* FramesOpt = nullptr;
  CLI::Option* TimeoutOpt = nullptr;
  bool GLInfo = false;
  std::string Replot;
};

void AddOptions(CLI::App& app, Args& a, Cli& c)
{
  c.MethodHelp = "methods, comma-separated, or 'all':";
  for (const auto& e : tv::BenchMethods())
  {
    c.MethodHelp +=
      std::string("\n  ") + e.Name + (e.InAll ? "" : " (not in all)") + ": " + e.Summary;
  }
  std::string sceneHelp = "scenes, comma-separated:";
  for (const auto& s : tv::AllSceneNames())
  {
    sceneHelp += " " + s;
  }
  sceneHelp += "; generated large scenes, only when named:";
  for (const auto& s : tv::LargeSceneNames())
  {
    sceneHelp += " " + s;
  }
  app.add_option("--scene", c.Scenes, sceneHelp)->delimiter(',');
  app.add_option("--method", c.Methods, c.MethodHelp)->delimiter(',');
  c.SizeOpt = app.add_option("--size", a.Size, "image width and height (suite: 128)")
                ->check(CLI::Range(8, 8192));
  c.FramesOpt = app
                  .add_option("--frames", a.Frames,
                    "timed frames over the camera path, after one warm-up (suite: 2)")
                  ->check(CLI::Range(1, 100000));
  app.add_option("--json", a.Json, "output JSON file");
  app.add_option("--chart", a.Chart, "speed/accuracy chart (PNG)");
  auto* meshOpt = app.add_option(
    "--mesh", a.Mesh, "render a mesh file (.vtu, .pvtu, .vtk, .vtm, .vts, .node, ...)");
  app
    .add_option("--array", a.Array,
      "point or cell array of --mesh (default: the first point array, else the first cell array)")
    ->needs(meshOpt);
  app
    .add_option("--backend", a.Backend,
      "x (GLX offscreen; Xvfb here), osmesa (no X server) or egl (no X server: the GPU "
      "through EGL, else Mesa's surfaceless llvmpipe)")
    ->check(CLI::IsMember({ "x", "osmesa", "egl" }));
  app.add_flag("--sort", a.Sort, "time the visibility sorts alone");
  app.add_option("--threads", a.Threads, "threads of the CPU methods (cpu-*; default: all cores)")
    ->check(CLI::NonNegativeNumber);
  app
    .add_option("--suite", a.Suite,
      "stability: every method (or --method) on every adversarial scene (or --scene), "
      "plus the sorts' order on each; features: every method on the feature variants (blend "
      "modes, clipping planes, isosurfaces, shading; 512x512); see --markdown")
    ->check(CLI::IsMember({ "stability", "features" }));
  app.add_option("--markdown", a.Markdown,
    "the figures as Markdown: the failure table of a --suite run, else one row per scene and "
    "method (with --replot: from an existing JSON)");
  app
    .add_option("--check-limit", a.CheckLimit,
      "suite: check the sorts' order on meshes of at most this many tets")
    ->check(CLI::NonNegativeNumber);
  app.add_option("--images", a.Images, "save view 0 of each method as DIR/<scene>-<method>.png");
  c.TimeoutOpt = app
                   .add_option("--timeout-s", a.TimeoutS,
                     "wall-clock bound per scene and method (seconds; default 600, suite 120)")
                   ->check(CLI::PositiveNumber);
  app.add_flag("--gl-info", c.GLInfo,
    "print the backend's GL vendor, renderer and version as JSON on stdout (no run); "
    "exit 1 when no context can be made");
  app.add_option("--replot", c.Replot,
    "draw --chart and/or --markdown from an existing tetra-bench JSON file (no run)");
  app.add_flag("--worker", a.Worker)->group("");
  app.add_option("--worker-out", a.WorkerOut)->group("");
  app.add_flag("--sort-worker", a.SortWorker)->group("");
}

// -1: go on; else the exit code (a headless executable run under the wrong conditions, or
// tetra-bench handing a headless backend to its executable).
int CheckBackend(const Args& a, char* argv[])
{
#if defined(TV_OSMESA) || defined(TV_EGL)
  (void)argv;
#if defined(TV_OSMESA)
  const std::string self = "osmesa";
#else
  const std::string self = "egl";
#endif
  if (a.Backend != self)
  {
    std::cerr << "tetra-bench-" << self << ": renders with " << self << " only (--backend "
              << a.Backend << " is tetra-bench's)\n";
    return 2;
  }
  if (const char* d = getenv("DISPLAY"); d && *d)
  {
    std::cerr << "tetra-bench-" << self << ": DISPLAY is set (" << d << "); this executable "
              << "renders with no X server only: unset DISPLAY, or run tetra-bench --backend "
              << self << "\n";
    return 2;
  }
  if (std::string(tv::BenchBackend()) != self)
  {
    std::cerr << "tetra-bench-" << self << ": linked with the " << tv::BenchBackend()
              << " harness (build error)\n";
    return 3;
  }
#else
  if (a.Backend == "osmesa" || a.Backend == "egl")
  {
    return ExecHeadless(a.Backend, argv[0], argv);
  }
#endif
  return -1;
}

// Print the backend's GL as JSON (--gl-info).
int PrintGLInfo()
{
  json info;
  std::string error;
  if (!tv::GLInfo(info, error))
  {
    std::cerr << "tetra-bench: --gl-info: " << error << "\n";
    return 1;
  }
  std::cout << info.dump() << "\n";
  return 0;
}

// The chart and the Markdown of `doc`, where asked for (each announced when `announce`).
bool WriteFigures(const json& doc, const Args& a, bool announce)
{
  std::string error;
  if (!a.Chart.empty() && !tv::WriteChart(doc, a.Chart, error))
  {
    std::cerr << "tetra-bench: chart: " << error << "\n";
    return false;
  }
  if (announce && !a.Chart.empty())
  {
    std::cerr << "tetra-bench: wrote " << a.Chart << "\n";
  }
  if (!a.Markdown.empty() && !tv::WriteMarkdown(doc, a.Markdown, error))
  {
    std::cerr << "tetra-bench: markdown: " << error << "\n";
    return false;
  }
  if (announce && !a.Markdown.empty())
  {
    std::cerr << "tetra-bench: wrote " << a.Markdown << "\n";
  }
  return true;
}

// --replot: the chart and/or the Markdown of an existing JSON file.
int Replot(const std::string& replot, const Args& a)
{
  try
  {
    std::ifstream f(replot);
    const json doc = json::parse(f);
    if (a.Chart.empty() && a.Markdown.empty())
    {
      std::cerr << "tetra-bench: --replot needs --chart FILE.png and/or --markdown FILE.md\n";
      return 2;
    }
    if (!WriteFigures(doc, a, false))
    {
      return 1;
    }
  }
  catch (const std::exception& e)
  {
    std::cerr << "tetra-bench: cannot read " << replot << ": " << e.what() << "\n";
    return 1;
  }
  std::cerr << "tetra-bench: wrote " << a.Chart << (a.Chart.empty() ? "" : " ") << a.Markdown
            << "\n";
  return 0;
}

// The suite's defaults: few frames, and for the stability suite a moderate size, so that it
// runs in minutes on llvmpipe; the features suite at the design's 512x512.
bool ApplySuiteDefaults(Args& a, const Cli& c)
{
  const bool stability = a.Suite == "stability";
  a.Size = c.SizeOpt->count() ? a.Size : (stability ? 128 : 512);
  a.Frames = c.FramesOpt->count() ? a.Frames : 2;
  a.TimeoutS = c.TimeoutOpt->count() ? a.TimeoutS : (stability ? 120 : 600);
  if (a.Scenes.empty())
  {
    a.Scenes = stability ? tv::StabilitySceneNames() : tv::FeatureSceneNames();
  }
  if (a.Methods.empty())
  {
    a.Methods = { "all" };
  }
  if (!a.Mesh.empty())
  {
    std::cerr << "tetra-bench: --suite runs the registry's scenes, not --mesh\n";
    return false;
  }
  return true;
}

// The methods to run (`all` expanded), the reference first: it fills the image cache the
// others compare against. False for an unknown method.
bool MethodList(const Args& a, const std::string& methodHelp, std::vector<std::string>& list)
{
  for (const auto& m : a.Methods)
  {
    if (m == "all")
    {
      for (const auto& e : tv::BenchMethods())
      {
        if (e.InAll)
        {
          list.emplace_back(e.Name);
        }
      }
    }
    else if (tv::FindBenchMethod(m))
    {
      list.push_back(m);
    }
    else
    {
      std::cerr << "tetra-bench: unknown method '" << m << "'\n" << methodHelp << "\n";
      return false;
    }
  }
  std::stable_partition(
    list.begin(), list.end(), [](const std::string& m) { return m == "reference"; });
  list.erase(std::unique(list.begin(), list.end()), list.end());
  return true;
}
} // namespace

int main(int argc, char* argv[])
{
  Args a;
  for (int i = 0; i < argc; ++i)
  {
    a.Command += (i ? " " : "") + std::string(i ? argv[i] : "tetra-bench");
  }
#if defined(TV_OSMESA)
  a.Backend = "osmesa";
#elif defined(TV_EGL)
  a.Backend = "egl";
#endif
  CLI::App app{ "tetra-bench: speed and accuracy of tetrahedral volume rendering methods "
                "(TetraVolume docs/design.md section 6)" };
  Cli c;
  AddOptions(app, a, c);
  CLI11_PARSE(app, argc, argv);
  tv::BenchThreads() = a.Threads;
  const int backendExit = CheckBackend(a, argv);
  if (backendExit >= 0)
  {
    return backendExit;
  }
  if (c.GLInfo)
  {
    return PrintGLInfo();
  }
  if (a.Sort)
  {
    if (a.Json.empty())
    {
      std::cerr << "tetra-bench: --sort needs --json FILE\n";
      return 2;
    }
    return tvRunSortBench(c.Scenes.empty() ? tv::StandardSceneNames() : c.Scenes, a.Frames, a.Json);
  }
  if (!c.Replot.empty())
  {
    return Replot(c.Replot, a);
  }
  a.Scenes = Split(c.Scenes);
  a.Methods = Split(c.Methods);
  if (a.Worker)
  {
    return a.SortWorker ? RunSortWorker(a) : RunWorker(a);
  }
  const bool suite = !a.Suite.empty();
  if (suite && !ApplySuiteDefaults(a, c))
  {
    return 2;
  }
  if (!a.Mesh.empty())
  {
    a.Scenes = { a.Mesh };
  }
  if (a.Scenes.empty() || a.Methods.empty() || a.Json.empty())
  {
    std::cerr << "tetra-bench: --scene (or --mesh), --method and --json are required\n"
              << app.help();
    return 2;
  }
  std::vector<std::string> list;
  if (!MethodList(a, c.MethodHelp, list))
  {
    return 2;
  }
  if (!a.Mesh.empty() && !std::ifstream(a.Mesh).good())
  {
    std::cerr << "tetra-bench: cannot open --mesh " << a.Mesh << "\n";
    return 2;
  }

  const std::string exe = tv::SelfExe(argv[0]);
  tv::KillWorkersOnSignal();
  json machine = json::object();
  json doc;
  int failures = 0;
  doc["scenes"] = RunScenes(exe, a, list, machine, failures);
  if (machine.empty())
  {
    machine = { { "gl_renderer", nullptr }, { "gl_version", nullptr } };
  }
  machine["cpus"] = std::thread::hardware_concurrency();
  machine["backend"] = a.Backend;
  doc["machine"] = machine;
  doc["frames"] = a.Frames;
  if (suite)
  {
    if (a.Suite == "stability")
    {
      doc["sorts"] = RunSortsChildren(exe, a);
      tv::AnnotateSortFigures(doc);
    }
    doc["suite"] = { { "name", a.Suite }, { "size", a.Size }, { "frames", a.Frames },
      { "timeout_s", a.TimeoutS }, { "check_limit", a.CheckLimit },
      { "rmse_limit", tv::SuiteRmseLimit(a.Suite) }, { "methods", list },
      { "command", a.Command } };
  }
  if (!WriteJson(doc, a.Json))
  {
    return 1;
  }
  if (!WriteFigures(doc, a, true))
  {
    return 1;
  }
  // Failures (timeout, crashed, error) are results in the JSON, not a failure of the tool.
  if (failures)
  {
    std::cerr << "tetra-bench: " << failures << " scene/method pair(s) did not run; see the JSON\n";
  }
  return 0;
}
