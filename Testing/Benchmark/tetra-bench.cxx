// SPDX-License-Identifier: BSD-3-Clause
// tetra-bench: speed and accuracy of every method on the named scenes (DESIGN section 6).
//
// The parent process builds each scene once (for its tet and point counts), then runs each
// (scene, method) pair in a child process: tetra-bench itself, re-executed with the hidden
// --worker option, which writes its result to a temporary JSON file. The parent waits at most
// --timeout-s seconds: a child that runs longer is killed ("timeout"), one that dies by a
// signal is "crashed", and the parent goes on with the next pair.
#include "tvBenchMethod.h"
#include "tvBenchReference.h"
#include "tvBenchRun.h"
#include "tvSortBench.h"
#include "tvScenes.h"

#include "vtkNew.h"
#include "vtkTetraMesh.h"
#include "vtkUnstructuredGrid.h"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <chrono>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>
#include <sstream>
#include <thread>
#include <sys/wait.h>
#include <unistd.h>

using nlohmann::json;

namespace
{
/// The worker running now: killed with its group when the parent is interrupted.
volatile sig_atomic_t CurrentChild = 0;

void OnSignal(int sig)
{
  if (CurrentChild > 0)
  {
    kill(-static_cast<pid_t>(CurrentChild), SIGKILL);
  }
  signal(sig, SIG_DFL);
  raise(sig);
}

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
  // hidden: one (scene, method) pair in this process
  bool Worker = false;
  std::string WorkerOut;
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

std::string SelfExe(const char* argv0)
{
  char buf[4096];
  const ssize_t n = readlink("/proc/self/exe", buf, sizeof(buf) - 1);
  if (n > 0)
  {
    buf[n] = 0;
    return buf;
  }
  return argv0;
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

/// Run one (scene, method) pair in a child process; the result, whatever happens.
json RunChild(const std::string& exe, const Args& a, const std::string& scene,
  const std::string& method, json& machine)
{
  char tmpl[] = "/tmp/tetra-bench-XXXXXX";
  const int fd = mkstemp(tmpl);
  if (fd < 0)
  {
    return tv::EmptyResult(method, "error", "cannot create a temporary file");
  }
  close(fd);
  const std::string out = tmpl;
  std::vector<std::string> args = { exe, "--worker", "--worker-out", out, "--method", method,
    "--size", std::to_string(a.Size), "--frames", std::to_string(a.Frames) };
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
  std::vector<char*> argv;
  for (auto& s : args)
  {
    argv.push_back(const_cast<char*>(s.c_str()));
  }
  argv.push_back(nullptr);

  const auto start = std::chrono::steady_clock::now();
  const pid_t pid = fork();
  if (pid < 0)
  {
    std::remove(out.c_str());
    return tv::EmptyResult(method, "error", "fork failed");
  }
  if (pid == 0)
  {
    setpgid(0, 0); // its own group: a timeout kills whatever it started too
    execv(exe.c_str(), argv.data());
    _exit(127);
  }
  CurrentChild = pid;
  int status = 0;
  bool timedOut = false;
  for (;;)
  {
    const pid_t r = waitpid(pid, &status, WNOHANG);
    if (r == pid)
    {
      break;
    }
    const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (elapsed > a.TimeoutS)
    {
      timedOut = true;
      kill(-pid, SIGKILL);
      kill(pid, SIGKILL);
      waitpid(pid, &status, 0);
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  CurrentChild = 0;
  const double elapsed =
    std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  json result;
  if (timedOut)
  {
    result = tv::EmptyResult(method, "timeout",
      "no result within --timeout-s " + std::to_string(static_cast<int>(a.TimeoutS)) + " s");
  }
  else if (WIFSIGNALED(status))
  {
    const int sig = WTERMSIG(status);
    result = tv::EmptyResult(method, "crashed",
      std::string("worker died of signal ") + std::to_string(sig) + " (" + strsignal(sig) + ")");
  }
  else
  {
    try
    {
      std::ifstream f(out);
      json j = json::parse(f);
      result = j.at("result");
      if (j.contains("machine") && !j["machine"].empty() &&
        (machine.empty() || machine.value("gl_renderer", "") == "unknown"))
      {
        machine = j["machine"];
      }
      if (WEXITSTATUS(status) != 0 && result.value("status", "") == "ok")
      {
        result["status"] = "error";
        result["reason"] = "worker exited with status " + std::to_string(WEXITSTATUS(status));
      }
    }
    catch (const std::exception&)
    {
      result = tv::EmptyResult(method, "error",
        "worker exited with status " + std::to_string(WEXITSTATUS(status)) + " and no result");
    }
  }
  result["wall_s"] = elapsed;
  std::remove(out.c_str());
  return result;
}

int NotBuilt(const std::string& what)
{
  std::cerr << "tetra-bench: " << what << " is not built in this version\n";
  return 3;
}
} // namespace

int main(int argc, char* argv[])
{
  Args a;
  std::vector<std::string> scenes, methods;
  CLI::App app{ "tetra-bench: speed and accuracy of tetrahedral volume rendering methods "
                "(TetraVolume DESIGN section 6)" };
  std::string methodHelp = "methods, comma-separated, or 'all':";
  for (const auto& e : tv::BenchMethods())
  {
    methodHelp += std::string("\n  ") + e.Name + (e.InAll ? "" : " (not in all)") + ": " + e.Summary;
  }
  std::string sceneHelp = "scenes, comma-separated:";
  for (const auto& s : tv::AllSceneNames())
  {
    sceneHelp += " " + s;
  }
  app.add_option("--scene", scenes, sceneHelp)->delimiter(',');
  app.add_option("--method", methods, methodHelp)->delimiter(',');
  app.add_option("--size", a.Size, "image width and height")->check(CLI::Range(8, 8192));
  app.add_option("--frames", a.Frames, "timed frames over the camera path (after one warm-up)")
    ->check(CLI::Range(1, 100000));
  app.add_option("--json", a.Json, "output JSON file");
  app.add_option("--chart", a.Chart, "speed/accuracy chart (PNG)");
  auto* meshOpt = app.add_option("--mesh", a.Mesh, "render a mesh file (.vtu, .vtk, .node)");
  app.add_option("--array", a.Array, "scalar array of --mesh")->needs(meshOpt);
  app.add_option("--backend", a.Backend, "x (Xvfb/GLX) or osmesa")->check(CLI::IsMember({ "x", "osmesa" }));
  app.add_flag("--sort", a.Sort, "time the visibility sorts alone");
  app.add_option("--suite", a.Suite, "run a suite (stability)")->check(CLI::IsMember({ "stability" }));
  app.add_option("--images", a.Images, "save view 0 of each method as DIR/<scene>-<method>.png");
  app.add_option("--timeout-s", a.TimeoutS, "wall-clock bound per scene and method (seconds)")
    ->check(CLI::PositiveNumber);
  std::string replot;
  app.add_option("--replot", replot, "draw --chart from an existing tetra-bench JSON file (no run)");
  app.add_flag("--worker", a.Worker)->group("");
  app.add_option("--worker-out", a.WorkerOut)->group("");
  CLI11_PARSE(app, argc, argv);

  if (a.Backend == "osmesa")
  {
    return NotBuilt("--backend osmesa");
  }
  if (a.Sort)
  {
    if (a.Json.empty())
    {
      std::cerr << "tetra-bench: --sort needs --json FILE\n";
      return 2;
    }
    return tvRunSortBench(scenes.empty() ? tv::StandardSceneNames() : scenes, a.Frames, a.Json);
  }
  if (!a.Suite.empty())
  {
    return NotBuilt("--suite " + a.Suite);
  }
  if (!replot.empty())
  {
    std::string error;
    try
    {
      std::ifstream f(replot);
      const json doc = json::parse(f);
      if (a.Chart.empty() || !tv::WriteChart(doc, a.Chart, error))
      {
        std::cerr << "tetra-bench: --replot needs --chart FILE.png " << error << "\n";
        return 1;
      }
    }
    catch (const std::exception& e)
    {
      std::cerr << "tetra-bench: cannot read " << replot << ": " << e.what() << "\n";
      return 1;
    }
    std::cerr << "tetra-bench: wrote " << a.Chart << "\n";
    return 0;
  }
  a.Scenes = Split(scenes);
  a.Methods = Split(methods);
  if (a.Worker)
  {
    return RunWorker(a);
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
      return 2;
    }
  }
  // The reference first: it fills the image cache the others compare against.
  std::stable_partition(list.begin(), list.end(), [](const std::string& m) { return m == "reference"; });
  list.erase(std::unique(list.begin(), list.end()), list.end());
  if (!a.Mesh.empty() && !std::ifstream(a.Mesh).good())
  {
    std::cerr << "tetra-bench: cannot open --mesh " << a.Mesh << "\n";
    return 2;
  }

  const std::string exe = SelfExe(argv[0]);
  signal(SIGINT, OnSignal);
  signal(SIGTERM, OnSignal);
  json machine = json::object();
  json doc;
  doc["scenes"] = json::array();
  int failures = 0;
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
    doc["scenes"].push_back(sj);
  }
  if (machine.empty())
  {
    machine = { { "gl_renderer", nullptr }, { "gl_version", nullptr } };
  }
  machine["cpus"] = std::thread::hardware_concurrency();
  doc["machine"] = machine;
  doc["frames"] = a.Frames;
  {
    std::ofstream f(a.Json);
    f << doc.dump(1) << "\n";
    if (!f)
    {
      std::cerr << "tetra-bench: cannot write " << a.Json << "\n";
      return 1;
    }
  }
  std::cerr << "tetra-bench: wrote " << a.Json << "\n";
  if (!a.Chart.empty())
  {
    std::string error;
    if (!tv::WriteChart(doc, a.Chart, error))
    {
      std::cerr << "tetra-bench: chart: " << error << "\n";
      return 1;
    }
    std::cerr << "tetra-bench: wrote " << a.Chart << "\n";
  }
  // Failures (timeout, crashed, error) are results in the JSON, not a failure of the tool.
  if (failures)
  {
    std::cerr << "tetra-bench: " << failures << " scene/method pair(s) did not run; see the JSON\n";
  }
  return 0;
}
