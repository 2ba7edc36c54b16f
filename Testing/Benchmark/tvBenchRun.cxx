// SPDX-License-Identifier: BSD-3-Clause
#include "tvBenchRun.h"
#include "tvBenchMethod.h"
#include "tvBenchReference.h"
#include "tvBlendModes.h"
#include "tvMedian.h"
#if defined(TV_OSMESA)
#include "tvOSMesaWindow.h"
#elif defined(TV_EGL)
#include "tvEGLWindow.h"
#endif

#include "vtkTetraImageMetrics.h"
#include "vtkTetraMesh.h"

#include "vtkAbstractMapper.h"
#include "vtkCellData.h"
#include "vtkDataArray.h"
#include "vtkImageData.h"
#include "vtkNew.h"
#include "vtkPNGWriter.h"
#include "vtkPointData.h"
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkSetGet.h"
#include "vtkTimerLog.h"
#include "vtkUnsignedCharArray.h"
#include "vtkUnstructuredGrid.h"
#include "vtkVolumeProperty.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iostream>
#include <sstream>
#include <thread>

namespace tv
{
using nlohmann::json;

namespace
{
double Now()
{
  return vtkTimerLog::GetUniversalTime();
}

/// "OpenGL renderer string:  X" from vtkOpenGLRenderWindow::ReportCapabilities.
std::string Capability(const std::string& report, const std::string& what)
{
  const std::string tag = "OpenGL " + what + " string:";
  const size_t p = report.find(tag);
  if (p == std::string::npos)
  {
    return "unknown";
  }
  size_t b = p + tag.size();
  const size_t e = report.find('\n', b);
  std::string s = report.substr(b, e == std::string::npos ? std::string::npos : e - b);
  s.erase(0, s.find_first_not_of(" \t"));
  return s;
}

/// Mean alpha over the image (finite pixels): how much a method covers, in one number.
double MeanAlpha(const std::vector<float>& img)
{
  double sum = 0.0;
  size_t n = 0;
  for (size_t i = 3; i < img.size(); i += 4)
  {
    if (std::isfinite(img[i]))
    {
      sum += img[i];
      ++n;
    }
  }
  return n ? sum / static_cast<double>(n) : 0.0;
}

json Metrics(const vtkTetraImageMetrics::Result& r)
{
  return { { "rmse", r.RMSE }, { "max_abs", r.MaxAbs }, { "bad_pixels", r.BadPixels },
    { "nan_pixels", r.NaNPixels } };
}

/// Fill the accuracy fields of `res` from two views against the reference's.
void Accuracy(json& res, const std::vector<float>* img, const ReferenceImages& ref, int w, int h)
{
  json views = json::array();
  double rmse = 0, maxAbs = 0, bad = 0;
  long long nan = 0;
  for (int k = 0; k < 2; ++k)
  {
    const auto m = vtkTetraImageMetrics::Compare(
      img[k].data(), ref.Image[k].data(), static_cast<long long>(w) * h);
    json v = Metrics(m);
    v["mean_alpha"] = MeanAlpha(img[k]);
    v["reference_mean_alpha"] = MeanAlpha(ref.Image[k]);
    views.push_back(v);
    rmse = std::max(rmse, m.RMSE);
    maxAbs = std::max(maxAbs, m.MaxAbs);
    bad = std::max(bad, m.BadPixels);
    nan += m.NaNPixels;
  }
  res["rmse"] = rmse;
  res["max_abs"] = maxAbs;
  res["bad_pixels"] = bad;
  res["nan_pixels"] = nan;
  res["views"] = views;
  res["accuracy"] = "worst of views 0 and 1 against the reference (nan_pixels: sum)";
}

void Progress(const BenchOptions& o, const Scene& s, const std::string& m, const std::string& what)
{
  if (o.Progress)
  {
    std::cerr << "tetra-bench: " << s.Name << " " << m << ": " << what << "\n";
  }
}

void SaveImage(const BenchOptions& o, const Scene& s, const std::string& m,
  const std::vector<float>& img, int w, int h)
{
  if (!o.ImagesDir.empty())
  {
    WriteCompositedPNG(img, w, h, o.ImagesDir + "/" + s.Name + "-" + m + ".png");
  }
}

/**
 * A time step on the same cells, for `time_step_ms`: the scene's scalar array is mirrored
 * within its range (s -> lo + hi - s per component, NaN kept) in every grid the methods read
 * (the scene's grid and the model's tetrahedral grid when that is another one), and marked
 * modified, as a reader's next time step would be. Restore puts the values back.
 */
class ScalarTimeStep
{
public:
  bool Apply(const Scene& scene, vtkTetraMesh* mesh, std::string& why)
  {
    for (vtkUnstructuredGrid* g : { scene.Grid.Get(), mesh->GetTetrahedralGrid() })
    {
      vtkFieldData* fd = scene.CellScalars ? static_cast<vtkFieldData*>(g->GetCellData())
                                           : static_cast<vtkFieldData*>(g->GetPointData());
      vtkDataArray* a = fd->GetArray(scene.Array.c_str());
      if (!a)
      {
        why = "the scene's array '" + scene.Array + "' is not in the grid";
        this->Restore();
        return false;
      }
      if (std::any_of(
            this->Saved.begin(), this->Saved.end(), [a](const Entry& e) { return e.first == a; }))
      {
        continue; // the same grid or array twice
      }
      vtkSmartPointer<vtkDataArray> copy;
      copy.TakeReference(a->NewInstance());
      copy->DeepCopy(a);
      this->Saved.emplace_back(a, copy);
      for (int c = 0; c < a->GetNumberOfComponents(); ++c)
      {
        double r[2];
        a->GetRange(r, c);
        for (vtkIdType i = 0; i < a->GetNumberOfTuples(); ++i)
        {
          const double v = a->GetComponent(i, c);
          a->SetComponent(i, c, std::isfinite(v) ? r[0] + r[1] - v : v);
        }
      }
      a->Modified();
    }
    return true;
  }
  void Restore()
  {
    for (Entry& e : this->Saved)
    {
      e.first->DeepCopy(e.second);
      e.first->Modified();
    }
    this->Saved.clear();
  }

private:
  using Entry = std::pair<vtkSmartPointer<vtkDataArray>, vtkSmartPointer<vtkDataArray>>;
  std::vector<Entry> Saved;
};

json RunReference(const Scene& scene, vtkTetraMesh* mesh, const BenchOptions& o)
{
  json res = EmptyResult("reference", "ok");
  ReferenceImages ref;
  std::string error;
  if (!GetReferenceImages(scene, mesh, o.Width, o.Height, ref, error, o.Progress))
  {
    return EmptyResult("reference", "error", error);
  }
  const double tets = static_cast<double>(mesh->GetNumberOfTets());
  res["readback"] = "float";
  res["first_frame_ms"] = ref.RenderMs[0];
  res["ms_per_frame"] = ref.RenderMs[1];
  res["frames_timed"] = 1;
  res["timing"] = "the reference renders views 0 and 1 only: first_frame_ms = view 0, "
                  "ms_per_frame = view 1, tf_change_ms = view 1 after a TF edit";
  res["tf_change_ms"] = ref.TFChangeMs >= 0 ? json(ref.TFChangeMs) : json(nullptr);
  res["tets_per_s"] = ref.RenderMs[1] > 0 ? json(tets / (ref.RenderMs[1] / 1000.0)) : json(nullptr);
  res["bytes_per_tet"] = 0.0;
  res["bytes_per_tet_note"] = "CPU renderer: no GPU memory";
  res["host_bytes_per_tet"] = ref.HostBytesPerTet >= 0 ? json(ref.HostBytesPerTet) : json(nullptr);
  res["host_bytes_per_tet_note"] = "resident-set growth over the first reference render / tets";
  res["broken_walks"] = ref.BrokenWalks;
  res["cached"] = ref.FromCache;
  res["cache_key"] = ref.Key;
  // Compared with itself through the same code as every other method: 0 by construction.
  Accuracy(res, ref.Image, ref, o.Width, o.Height);
  SaveImage(o, scene, "reference", ref.Image[0], o.Width, o.Height);
  return res;
}
} // namespace

const char* BenchBackend()
{
#if defined(TV_OSMESA)
  return "osmesa";
#elif defined(TV_EGL)
  return "egl";
#else
  return "x";
#endif
}

vtkSmartPointer<vtkRenderWindow> MakeBenchWindow(int w, int h, std::string& error)
{
#if defined(TV_OSMESA)
  // OSMesa (docs/design.md section 7): no X server; the context draws into host memory, so there is
  // nothing to make offscreen.
  vtkSmartPointer<vtkRenderWindow> window = tvMakeOSMesaWindow(w, h);
  if (!window)
  {
    error = "no OSMesa window: " + tvOSMesaLastError();
    return nullptr;
  }
#elif defined(TV_EGL)
  // EGL (docs/design.md section 7): no X server; VTK draws into its own framebuffers on the
  // EGL context (a GPU's, or Mesa's surfaceless llvmpipe), so nothing to make offscreen.
  vtkSmartPointer<vtkRenderWindow> window = tvMakeEGLWindow(w, h);
  if (!window)
  {
    error = "no EGL window: " + tvEGLLastError();
    return nullptr;
  }
#else
  auto window = vtkSmartPointer<vtkRenderWindow>::New();
  window->SetOffScreenRendering(1);
#endif
  window->SetSize(w, h);
  error.clear();
  return window;
}

void DescribeWindow(vtkRenderWindow* window, json& machine)
{
  const char* report = window->ReportCapabilities();
  const std::string caps = report ? report : "";
  machine["gl_renderer"] = Capability(caps, "renderer");
  machine["gl_version"] = Capability(caps, "version");
  machine["gl_vendor"] = Capability(caps, "vendor");
  machine["cpus"] = std::thread::hardware_concurrency();
  machine["backend"] = BenchBackend();
}

bool GLInfo(json& info, std::string& error)
{
  vtkSmartPointer<vtkRenderWindow> window = MakeBenchWindow(64, 64, error);
  if (!window)
  {
    return false;
  }
  vtkNew<vtkRenderer> renderer;
  window->AddRenderer(renderer);
  window->Render(); // creates the context
  info = json::object();
  DescribeWindow(window, info);
#if defined(TV_EGL)
  info["context"] = tvEGLDescription(window);
#endif
  if (info.value("gl_renderer", "unknown") == "unknown")
  {
    error = "the " + std::string(BenchBackend()) + " window made no GL context";
    return false;
  }
  return true;
}

const std::vector<std::string>& ResultFields()
{
  static const std::vector<std::string> f = { "method", "status", "ms_per_frame", "first_frame_ms",
    "tf_change_ms", "tets_per_s", "rmse", "max_abs", "bad_pixels", "nan_pixels", "bytes_per_tet",
    "host_bytes_per_tet" };
  return f;
}

json EmptyResult(const std::string& method, const std::string& status, const std::string& reason)
{
  json r = json::object();
  for (const auto& f : ResultFields())
  {
    r[f] = nullptr;
  }
  r["method"] = method;
  r["status"] = status;
  if (!reason.empty())
  {
    r["reason"] = reason;
  }
  return r;
}

bool BuildSceneMesh(const Scene& scene, vtkTetraMesh* mesh, std::string& error)
{
  mesh->SetScalarMode(
    scene.CellScalars ? VTK_SCALAR_MODE_USE_CELL_FIELD_DATA : VTK_SCALAR_MODE_USE_POINT_FIELD_DATA);
  mesh->SetArrayAccessMode(VTK_GET_ARRAY_BY_NAME);
  mesh->SetArrayName(scene.Array.c_str());
  if (!mesh->Build(scene.Grid))
  {
    error = "vtkTetraMesh::Build failed on scene " + scene.Name + " (array " + scene.Array + ")";
    return false;
  }
  return true;
}

// The timed path: one warm-up frame, the median of o.Frames frames over the camera path, then
// the first frame once the camera moves. False with `what` (and `error`) when a frame fails.
bool TimeCameraPath(BenchMethod& method, const Scene& scene, vtkTetraMesh* mesh,
  const std::string& name, const BenchOptions& o, json& res, std::string& error, std::string& what)
{
  double t0 = 0.0;
  if (o.AccuracyOnly)
  {
    res["timing"] = "not measured (accuracy only)";
  }
  // One warm-up frame, then the timed path.
  else if (!method.RenderFrame(scene.Pose(0), error))
  {
    what = "warm-up frame failed";
    return false;
  }
  const int frames = o.AccuracyOnly ? 0 : std::max(1, o.Frames);
  std::vector<double> times;
  for (int k = 0; k < frames; ++k)
  {
    t0 = Now();
    if (!method.RenderFrame(scene.Pose(k), error))
    {
      what = "frame " + std::to_string(k) + " failed";
      return false;
    }
    times.push_back(1000.0 * (Now() - t0));
    std::ostringstream os;
    os << "frame " << k + 1 << " of " << frames << " (" << times.back() << " ms)";
    Progress(o, scene, name, os.str());
  }
  const double tets = static_cast<double>(mesh->GetNumberOfTets());
  if (frames > 0)
  {
    const double ms = Median(times);
    res["ms_per_frame"] = ms;
    res["frames_timed"] = frames;
    res["tets_per_s"] = ms > 0 ? json(tets / (ms / 1000.0)) : json(nullptr);
  }
  // The first frame once the camera moves (a reduced one where the method has a level of
  // detail): pose 1 after the still path.
  if (frames > 0 && method.BeginInteraction())
  {
    t0 = Now();
    const bool ok = method.RenderFrame(scene.Pose(1), error);
    const double ms = 1000.0 * (Now() - t0);
    method.EndInteraction();
    if (!ok)
    {
      what = "interactive frame failed";
      return false;
    }
    res["first_interactive_ms"] = ms;
  }

  return true;
}

// A TF change (edit, frame, undo, frame) and a time step (new scalar values on the same
// cells, frame, the old values back, frame). False with `what` when a frame fails.
bool TimeEdits(BenchMethod& method, const Scene& scene, vtkTetraMesh* mesh, const BenchOptions& o,
  json& res, std::string& error, std::string& what)
{
  double t0 = 0.0;
  std::vector<double> tf;
  for (int step = 0; step < (o.AccuracyOnly ? 0 : 2); ++step)
  {
    std::string why;
    if (!method.ChangeTransferFunction(step, why))
    {
      res["tf_change_note"] = why;
      break;
    }
    t0 = Now();
    if (!method.RenderFrame(scene.Pose(0), error))
    {
      what = "frame after a TF change failed";
      return false;
    }
    tf.push_back(1000.0 * (Now() - t0));
  }
  if (tf.size() == 2)
  {
    res["tf_change_ms"] = 0.5 * (tf[0] + tf[1]);
  }

  // Time step: new scalar values on the same cells, frame, the old values back, frame.
  if (!o.AccuracyOnly)
  {
    std::vector<double> ts;
    for (int step = 0; step < 2; ++step)
    {
      ScalarTimeStep change;
      std::string why;
      if (step == 0 && !change.Apply(scene, mesh, why))
      {
        res["time_step_note"] = why;
        break;
      }
      t0 = Now();
      const bool ok = method.RenderFrame(scene.Pose(0), error);
      ts.push_back(1000.0 * (Now() - t0));
      change.Restore();
      if (!ok)
      {
        what = "frame after a time step failed";
        return false;
      }
    }
    if (ts.size() == 2)
    {
      res["time_step_ms"] = 0.5 * (ts[0] + ts[1]);
    }
  }

  return true;
}

// The memory figures and the method's own notes; rss0 and rss1 the resident bytes before
// the setup and after the first frame.
void MemoryAndNotes(BenchMethod& method, double tets, double rss0, double rss1, json& res)
{
  const BytesFigure gpu = method.GpuBytesPerTet();
  res["bytes_per_tet"] = gpu.Known ? json(gpu.BytesPerTet) : json(nullptr);
  res["bytes_per_tet_note"] = gpu.Note;
  const BytesFigure host = method.HostBytesPerTet();
  if (host.Known)
  {
    res["host_bytes_per_tet"] = host.BytesPerTet;
    res["host_bytes_per_tet_note"] = host.Note;
  }
  else
  {
    res["host_bytes_per_tet"] = tets > 0 ? (rss1 - rss0) / tets : 0.0;
    res["host_bytes_per_tet_note"] = "resident-set growth over setup + first frame / tets "
                                     "(includes the GL driver's memory; " +
      host.Note + ")";
  }
  for (const auto& kv : method.Notes())
  {
    res[kv.first] = kv.second;
  }
  for (const auto& kv : method.NumericNotes())
  {
    // Whole numbers (counts such as "threads") as JSON integers.
    const double v = kv.second;
    if (std::isfinite(v) && std::floor(v) == v && std::fabs(v) < 9e15)
    {
      res[kv.first] = static_cast<long long>(v);
    }
    else
    {
      res[kv.first] = v;
    }
  }
}

// The accuracy of views 0 and 1 against the reference (NaNs alone without one), after the
// raw images where TETRA_BENCH_DUMP asks for them.
void AccuracyOf(const std::string& name, const std::vector<float> (&img)[2], bool haveRef,
  const ReferenceImages& ref, const std::string& refError, int w, int h, json& res)
{
  // Debugging aid: TETRA_BENCH_DUMP=DIR writes view 0 of the method and of the reference as
  // raw premultiplied float RGBA (w*h*4, row 0 bottom): DIR/<method>.raw, DIR/ref.raw.
  if (const char* dump = getenv("TETRA_BENCH_DUMP"))
  {
    std::ofstream(std::string(dump) + "/" + name + ".raw", std::ios::binary)
      .write(reinterpret_cast<const char*>(img[0].data()), img[0].size() * sizeof(float));
    if (haveRef)
    {
      std::ofstream(std::string(dump) + "/ref.raw", std::ios::binary)
        .write(
          reinterpret_cast<const char*>(ref.Image[0].data()), ref.Image[0].size() * sizeof(float));
    }
  }
  if (haveRef)
  {
    Accuracy(res, img, ref, w, h);
  }
  else
  {
    // No reference: no accuracy figure, but NaNs are still counted.
    long long nan = 0;
    for (auto& i : img)
    {
      nan +=
        vtkTetraImageMetrics::Compare(i.data(), i.data(), static_cast<long long>(w) * h).NaNPixels;
    }
    res["nan_pixels"] = nan;
    res["accuracy"] = "no reference images: " + refError;
  }
}

json RunMethodOnScene(const Scene& scene, vtkTetraMesh* mesh, const std::string& name,
  const BenchOptions& o, json* machine)
{
  const BenchMethodEntry* entry = FindBenchMethod(name);
  if (!entry)
  {
    return EmptyResult(name, "error", "unknown method '" + name + "'");
  }
  const int w = o.Width, h = o.Height;
  std::string windowError;
  vtkSmartPointer<vtkRenderWindow> window = MakeBenchWindow(w, h, windowError);
  if (!window)
  {
    return EmptyResult(name, "error", windowError);
  }
  vtkNew<vtkRenderer> renderer;
  window->SetAlphaBitPlanes(1);
  window->SetMultiSamples(0);
  renderer->SetBackground(0, 0, 0);
  renderer->SetBackgroundAlpha(0.0);
  window->AddRenderer(renderer);
  window->Render(); // creates the context
  if (machine)
  {
    DescribeWindow(window, *machine);
  }

  std::unique_ptr<BenchMethod> method = entry->Make();
  BenchContext ctx;
  ctx.Scene = &scene;
  ctx.Mesh = mesh;
  ctx.Window = window;
  ctx.Renderer = renderer;
  ctx.Width = w;
  ctx.Height = h;
  std::string reason;
  if (!method->Supported(ctx, reason))
  {
    return EmptyResult(name, "unsupported", reason);
  }
  if (scene.BlendMode != 0 && !method->SupportsBlendMode(scene.BlendMode, reason))
  {
    return EmptyResult(name, "unsupported",
      "blend mode " + std::string(tv::blend::ModeName(scene.BlendMode)) + ": " + reason);
  }
  if (!scene.ClipPlanes.empty() && !method->SupportsClipPlanes(reason))
  {
    return EmptyResult(name, "unsupported", "clipping planes: " + reason);
  }
  if (scene.IsoSurfaceMode != 0 && !method->SupportsIsoSurfaces(reason))
  {
    return EmptyResult(name, "unsupported", "isosurfaces: " + reason);
  }
  if (scene.Property && scene.Property->GetShade(0) && scene.BlendMode == 0 &&
    !method->SupportsShading(reason))
  {
    return EmptyResult(name, "unsupported", "shading: " + reason);
  }
  if (method->IsReference())
  {
    return RunReference(scene, mesh, o);
  }

  // The reference's images first (cached; rendered here if missing).
  ReferenceImages ref;
  std::string refError;
  const bool haveRef = GetReferenceImages(scene, mesh, w, h, ref, refError, o.Progress);

  json res = EmptyResult(name, "ok");
  std::string error;
  auto fail = [&](const std::string& what)
  {
    method->TearDown();
    return EmptyResult(name, "error", what + (error.empty() ? "" : ": " + error));
  };
  Progress(o, scene, name, "setup and first frame");
  const double rss0 = ResidentBytes();
  double t0 = Now();
  if (!method->Setup(ctx, error))
  {
    return fail("setup failed");
  }
  if (!method->RenderFrame(scene.Pose(0), error))
  {
    return fail("first frame failed");
  }
  res["first_frame_ms"] = 1000.0 * (Now() - t0);
  const double rss1 = ResidentBytes();

  std::vector<float> img[2];
  if (!method->ReadImage(img[0], error) || !method->RenderFrame(scene.Pose(1), error) ||
    !method->ReadImage(img[1], error))
  {
    return fail("reading views 0 and 1 failed");
  }
  for (auto& i : img)
  {
    if (i.size() != 4 * static_cast<size_t>(w) * h)
    {
      return fail("image of the wrong size");
    }
  }
  res["readback"] = method->ReadbackIsFloat() ? "float" : "8bit";
  SaveImage(o, scene, name, img[0], w, h);

  std::string what;
  if (!TimeCameraPath(*method, scene, mesh, name, o, res, error, what) ||
    !TimeEdits(*method, scene, mesh, o, res, error, what))
  {
    return fail(what);
  }
  MemoryAndNotes(*method, static_cast<double>(mesh->GetNumberOfTets()), rss0, rss1, res);
  AccuracyOf(name, img, haveRef, ref, refError, w, h, res);
  method->TearDown();
  return res;
}

bool WriteCompositedPNG(const std::vector<float>& rgba, int w, int h, const std::string& file)
{
  if (rgba.size() != 4 * static_cast<size_t>(w) * h)
  {
    return false;
  }
  const float bg[3] = { 0.10f, 0.10f, 0.13f };
  vtkNew<vtkImageData> img;
  img->SetDimensions(w, h, 1);
  vtkNew<vtkUnsignedCharArray> px;
  px->SetNumberOfComponents(3);
  px->SetNumberOfTuples(static_cast<vtkIdType>(w) * h);
  for (vtkIdType i = 0; i < static_cast<vtkIdType>(w) * h; ++i)
  {
    const float* p = rgba.data() + 4 * i;
    const float a = std::isfinite(p[3]) ? std::min(1.0f, std::max(0.0f, p[3])) : 0.0f;
    for (int c = 0; c < 3; ++c)
    {
      // Premultiplied colour over the background; NaN shows as magenta.
      float v = std::isfinite(p[c]) ? p[c] + (1.0f - a) * bg[c] : (c == 1 ? 0.0f : 1.0f);
      v = std::min(1.0f, std::max(0.0f, v));
      px->SetComponent(i, c, std::lround(255.0f * v));
    }
  }
  img->GetPointData()->SetScalars(px);
  vtkNew<vtkPNGWriter> writer;
  writer->SetFileName(file.c_str());
  writer->SetInputData(img);
  writer->Write();
  return writer->GetErrorCode() == 0;
}

} // namespace tv
