// SPDX-License-Identifier: BSD-3-Clause
// The reference method of tetra-bench and the cache of the reference's images.
#include "tvBenchReference.h"
#include "tvBenchMethod.h"
#include "tvBlendModes.h"

#include "vtkTetraMesh.h"
#include "vtkTetraReferenceRenderer.h"

#include "vtkCamera.h"
#include "vtkColorTransferFunction.h"
#include "vtkContourValues.h"
#include "vtkDataArray.h"
#include "vtkImageData.h"
#include "vtkNew.h"
#include "vtkPiecewiseFunction.h"
#include "vtkPointData.h"
#include "vtkSmartPointer.h"
#include "vtkTimerLog.h"
#include "vtkVolumeProperty.h"
#include "vtksys/SystemTools.hxx"

#include "tvJson.h"

#include <cinttypes>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>
#include <unistd.h>

namespace tv
{
namespace
{
// Bumped whenever the reference can draw a pixel differently (tvref-2: the walk never
// re-enters a tet it has just walked, tvWalk.h).
const char* CacheVersion = "tvref-2";

struct Hasher
{
  uint64_t H = 1469598103934665603ull; // FNV-1a 64
  void Bytes(const void* p, size_t n)
  {
    const unsigned char* c = static_cast<const unsigned char*>(p);
    for (size_t i = 0; i < n; ++i)
    {
      H = (H ^ c[i]) * 1099511628211ull;
    }
  }
  void Text(const std::string& s) { this->Bytes(s.data(), s.size()); }
};

std::string Num(double v)
{
  char b[32];
  std::snprintf(b, sizeof(b), "%.17g", v);
  return b;
}

std::string PoseText(const CameraPose& p)
{
  std::string s;
  for (int i = 0; i < 3; ++i)
  {
    s += Num(p.Position[i]) + "," + Num(p.FocalPoint[i]) + "," + Num(p.ViewUp[i]) + ",";
  }
  s += Num(p.ViewAngle) + "," + (p.Parallel ? "P" : "p") + "," + Num(p.ParallelScale) + "," +
    Num(p.Near) + "," + Num(p.Far);
  return s;
}

std::string TFText(vtkVolumeProperty* prop)
{
  std::string s = "u=" + Num(prop->GetScalarOpacityUnitDistance()) + ";";
  vtkColorTransferFunction* c = prop->GetRGBTransferFunction();
  vtkPiecewiseFunction* o = prop->GetScalarOpacity();
  s += "c:" + std::to_string(c->GetColorSpace()) + ":" + std::to_string(c->GetClamping()) + ";";
  for (int i = 0; i < c->GetSize(); ++i)
  {
    double v[6];
    c->GetNodeValue(i, v);
    for (double x : v)
    {
      s += Num(x) + ",";
    }
  }
  s += "o:" + std::to_string(o->GetClamping()) + ";";
  for (int i = 0; i < o->GetSize(); ++i)
  {
    double v[4];
    o->GetNodeValue(i, v);
    for (double x : v)
    {
      s += Num(x) + ",";
    }
  }
  return s;
}

// The isovalues and the shading coefficients of the scene's property (reference cache key).
static std::string IsoText(const Scene& scene)
{
  vtkVolumeProperty* p = scene.Property;
  std::string s = ";shade" + std::to_string(p->GetShade()) + "," + Num(p->GetAmbient()) + "," +
    Num(p->GetDiffuse()) + "," + Num(p->GetSpecular()) + "," + Num(p->GetSpecularPower()) + ";";
  for (int k = 0; k < p->GetIsoSurfaceValues()->GetNumberOfContours(); ++k)
  {
    s += Num(p->GetIsoSurfaceValues()->GetValue(k)) + ",";
  }
  return s;
}

std::string ReferenceDir()
{
  return tv::CacheDir() + "/reference";
}

bool LoadCache(const std::string& key, int w, int h, ReferenceImages& out)
{
  const std::string base = ReferenceDir() + "/" + key;
  std::ifstream bin(base + ".bin", std::ios::binary);
  std::ifstream meta(base + ".json");
  if (!bin || !meta)
  {
    return false;
  }
  int32_t dims[2] = { 0, 0 };
  bin.read(reinterpret_cast<char*>(dims), sizeof(dims));
  if (!bin || dims[0] != w || dims[1] != h)
  {
    return false;
  }
  for (auto& img : out.Image)
  {
    img.resize(4 * static_cast<size_t>(w) * h);
    bin.read(reinterpret_cast<char*>(img.data()), img.size() * sizeof(float));
    if (!bin)
    {
      return false;
    }
  }
  try
  {
    nlohmann::json j = nlohmann::json::parse(meta);
    out.RenderMs[0] = j.at("render_ms").at(0).get<double>();
    out.RenderMs[1] = j.at("render_ms").at(1).get<double>();
    out.TFChangeMs = j.value("tf_change_ms", -1.0);
    out.HostBytesPerTet = j.value("host_bytes_per_tet", -1.0);
    out.BrokenWalks = j.value("broken_walks", 0LL);
  }
  catch (const std::exception&)
  {
    return false;
  }
  out.FromCache = true;
  return true;
}

void SaveCache(const Scene& scene, int w, int h, const ReferenceImages& r)
{
  vtksys::SystemTools::MakeDirectory(ReferenceDir());
  const std::string base = ReferenceDir() + "/" + r.Key;
  const std::string tmp = base + ".tmp" + std::to_string(getpid());
  {
    std::ofstream bin(tmp, std::ios::binary);
    const int32_t dims[2] = { w, h };
    bin.write(reinterpret_cast<const char*>(dims), sizeof(dims));
    for (const auto& img : r.Image)
    {
      bin.write(reinterpret_cast<const char*>(img.data()), img.size() * sizeof(float));
    }
    if (!bin)
    {
      std::remove(tmp.c_str());
      return;
    }
  }
  nlohmann::json j = { { "scene", scene.Name }, { "size", { w, h } },
    { "render_ms", { r.RenderMs[0], r.RenderMs[1] } }, { "tf_change_ms", r.TFChangeMs },
    { "host_bytes_per_tet", r.HostBytesPerTet }, { "broken_walks", r.BrokenWalks },
    { "pose0", PoseText(scene.Pose(0)) }, { "pose1", PoseText(scene.Pose(1)) } };
  std::ofstream(base + ".json") << j.dump(1) << "\n";
  // The image file last and atomically: a half-written entry is never read.
  std::rename(tmp.c_str(), (base + ".bin").c_str());
}
} // namespace

double ResidentBytes()
{
  std::ifstream f("/proc/self/statm");
  long long size = 0, resident = 0;
  if (!(f >> size >> resident))
  {
    return 0.0;
  }
  return static_cast<double>(resident) * static_cast<double>(sysconf(_SC_PAGESIZE));
}

std::string ReferenceCacheKey(const Scene& scene, vtkTetraMesh* mesh, int w, int h)
{
  Hasher hs;
  hs.Text(std::string(CacheVersion) + "|" + scene.Name + "|" + scene.Array + "|" +
    (scene.CellScalars ? "cell" : "point") + "|" + std::to_string(w) + "x" + std::to_string(h) +
    (scene.BlendMode != 0 ? "|blend" + std::to_string(scene.BlendMode) : std::string()) +
    (scene.IsoSurfaceMode != 0 ? "|iso" + std::to_string(scene.IsoSurfaceMode) + IsoText(scene)
                               : std::string()));
  for (const auto& p : scene.ClipPlanes)
  {
    char b[200];
    std::snprintf(
      b, sizeof(b), "|clip%.17g,%.17g,%.17g,%.17g,%.17g,%.17g", p[0], p[1], p[2], p[3], p[4], p[5]);
    hs.Text(b);
  }
  hs.Text("|" + PoseText(scene.Pose(0)) + "|" + PoseText(scene.Pose(1)) + "|");
  hs.Text(TFText(scene.Property));
  hs.Bytes(mesh->GetPoints(), sizeof(double) * 3 * mesh->GetNumberOfPoints());
  hs.Bytes(mesh->GetTets(), sizeof(int32_t) * 4 * mesh->GetNumberOfTets());
  const vtkIdType ns =
    mesh->HasPointScalars() ? mesh->GetNumberOfPoints() : mesh->GetNumberOfTets();
  hs.Bytes(mesh->GetScalars(), sizeof(double) * ns);
  char b[40];
  std::snprintf(b, sizeof(b), "%s-%016" PRIx64, scene.Name.c_str(), hs.H);
  std::string key = b;
  for (char& c : key)
  {
    if (!isalnum(static_cast<unsigned char>(c)) && c != '-' && c != '_')
    {
      c = '_';
    }
  }
  return key;
}

namespace
{
bool CopyOutput(
  vtkTetraReferenceRenderer* r, int w, int h, std::vector<float>& img, std::string& error)
{
  vtkImageData* out = r->GetOutput();
  vtkDataArray* a = out ? out->GetPointData()->GetScalars() : nullptr;
  if (!a || a->GetNumberOfComponents() != 4 ||
    a->GetNumberOfTuples() != static_cast<vtkIdType>(w) * h)
  {
    error = "the reference's output is not a " + std::to_string(w) + "x" + std::to_string(h) +
      " RGBA image";
    return false;
  }
  img.resize(4 * static_cast<size_t>(w) * h);
  for (vtkIdType i = 0; i < a->GetNumberOfTuples(); ++i)
  {
    for (int c = 0; c < 4; ++c)
    {
      img[4 * i + c] = static_cast<float>(a->GetComponent(i, c));
    }
  }
  return true;
}
} // namespace

bool GetReferenceImages(const Scene& scene, vtkTetraMesh* mesh, int w, int h, ReferenceImages& out,
  std::string& error, bool progress)
{
  out = ReferenceImages();
  out.Key = ReferenceCacheKey(scene, mesh, w, h);
  if (LoadCache(out.Key, w, h, out))
  {
    if (progress)
    {
      std::cerr << "tetra-bench: " << scene.Name << " reference: cached images " << out.Key << "\n";
    }
    return true;
  }
  vtkNew<vtkTetraReferenceRenderer> r;
  vtkNew<vtkCamera> cam;
  r->SetMesh(mesh);
  r->SetProperty(scene.Property);
  r->SetCamera(cam);
  r->SetSize(w, h);
  r->SetBlendMode(scene.BlendMode);
  r->SetIsoSurfaceMode(scene.IsoSurfaceMode);
  r->SetClippingPlanes(MakeClipPlanes(scene));
  const double rss0 = ResidentBytes();
  for (int k = 0; k < 2; ++k)
  {
    if (progress)
    {
      std::cerr << "tetra-bench: " << scene.Name << " reference: view " << k + 1 << " of 2 (" << w
                << "x" << h << ")\n";
    }
    ApplyPose(scene.Pose(k), cam);
    const double t0 = vtkTimerLog::GetUniversalTime();
    if (!r->Render())
    {
      error = "vtkTetraReferenceRenderer::Render failed on view " + std::to_string(k);
      return false;
    }
    out.RenderMs[k] = 1000.0 * (vtkTimerLog::GetUniversalTime() - t0);
    if (k == 0 && mesh->GetNumberOfTets() > 0)
    {
      out.HostBytesPerTet = (ResidentBytes() - rss0) / static_cast<double>(mesh->GetNumberOfTets());
    }
    if (!CopyOutput(r, w, h, out.Image[k], error))
    {
      return false;
    }
  }
  // The cost of a frame right after a TF edit (the image is not kept).
  // The key was computed before the edit; the nudge is undone bit for bit.
  OpacityNudge nudge;
  nudge.Apply(scene.Property);
  const double t0 = vtkTimerLog::GetUniversalTime();
  const bool tfOk = r->Render();
  out.TFChangeMs = tfOk ? 1000.0 * (vtkTimerLog::GetUniversalTime() - t0) : -1.0;
  nudge.Restore();
  out.BrokenWalks = r->GetBrokenWalks();
  SaveCache(scene, w, h, out);
  return true;
}

namespace
{
/// The reference as a method: its frames are the cached images of poses 0 and 1
/// (the harness treats it specially through IsReference; see tvBenchRun.cxx).
class ReferenceMethod : public BenchMethod
{
public:
  std::string Name() const override { return "reference"; }
  bool IsReference() const override { return true; }
  bool Supported(const BenchContext&, std::string&) override { return true; }
  bool SupportsBlendMode(int mode, std::string& reason) const override
  {
    reason = "not a vtkVolumeMapper::BlendModes value the reference draws";
    return tv::blend::IsSupported(mode);
  }
  bool SupportsClipPlanes(std::string&) const override { return true; }
  bool SupportsIsoSurfaces(std::string&) const override { return true; }
  bool SupportsShading(std::string&) const override { return true; }

  bool Setup(const BenchContext& ctx, std::string& error) override
  {
    this->Ctx = ctx;
    return GetReferenceImages(*ctx.Scene, ctx.Mesh, ctx.Width, ctx.Height, this->Images, error);
  }
  bool RenderFrame(const CameraPose& pose, std::string& error) override
  {
    // Only the two cached views exist.
    for (int k = 0; k < 2; ++k)
    {
      const std::string a = PoseText(pose), b = PoseText(this->Ctx.Scene->Pose(k));
      if (a == b)
      {
        this->Last = k;
        return true;
      }
    }
    error = "the reference renders only views 0 and 1 of the path";
    return false;
  }
  bool ReadImage(std::vector<float>& rgba, std::string&) override
  {
    rgba = this->Images.Image[this->Last];
    return true;
  }
  bool ReadbackIsFloat() const override { return true; }
  bool ChangeTransferFunction(int, std::string& why) override
  {
    why = "timed inside the reference's own renders";
    return false;
  }
  BytesFigure GpuBytesPerTet() const override
  {
    return BytesFigure{ true, 0.0, "CPU renderer: no GPU memory" };
  }
  BytesFigure HostBytesPerTet() const override
  {
    return BytesFigure{ this->Images.HostBytesPerTet >= 0.0, this->Images.HostBytesPerTet,
      "resident-set growth over the first reference render, per tet (measured when the "
      "images were rendered)" };
  }
  const ReferenceImages& GetImages() const { return this->Images; }

private:
  BenchContext Ctx;
  ReferenceImages Images;
  int Last = 0;
};
} // namespace

std::unique_ptr<BenchMethod> MakeReferenceMethod()
{
  return std::make_unique<ReferenceMethod>();
}

} // namespace tv
