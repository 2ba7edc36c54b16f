// SPDX-License-Identifier: BSD-3-Clause
#include "vtkTetraReferenceRenderer.h"

#include "tvBVH.h"
#include "tvBoundaryBVH.h"
#include "tvClipPlanes.h"
#include "tvIsoSurface.h"
#include "tvReferenceWalk.h"
#include "tvShading.h"
#include "vtkTetraMesh.h"
#include "vtkTetraTransferFunction.h"

#include "vtkCamera.h"
#include "vtkColorTransferFunction.h"
#include "vtkFloatArray.h"
#include "vtkImageData.h"
#include "vtkLightCollection.h"
#include "vtkMatrix4x4.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkPiecewiseFunction.h"
#include "vtkPlaneCollection.h"
#include "vtkPointData.h"
#if __has_include("vtkSMP.h")
#include "vtkSMP.h" // VTK_SMP_ENABLE_STDTHREAD (VTK >= 9.1)
#endif
#include "vtkSMPTools.h"
#include "vtkVersionMacros.h"
#include "vtkVolumeProperty.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <mutex>
#include <string>

vtkStandardNewMacro(vtkTetraReferenceRenderer);

// The public enum mirrors the values the shaders and kernels share.
static_assert(tv::iso::Mirrors<vtkTetraReferenceRenderer>(),
  "vtkTetraReferenceRenderer::IsoSurfaceModes mirrors tv::iso::Modes (tvModes.h)");

using tv::reference::Context;
using tv::reference::Walker;

struct vtkTetraReferenceRenderer::Internals
{
  std::mutex Lock;
  vtkTetraMesh* MeshPtr = nullptr;
  vtkMTimeType MeshTime = 0;
  vtkIdType MeshTets = -1;
  tv::BVH BoundaryTree;
  tv::BVH TetTree;
  Context Ctx;
  vtkNew<vtkTetraTransferFunction> TF;
  bool HaveTF = false;
  vtkVolumeProperty* PropPtr = nullptr;
  vtkMTimeType PropTime = 0;
  tv::iso::Model Iso;
  std::string IsoError;
  tv::blend::Params Blend;
  tv::clip::Planes Clip;
  std::string ClipError;
  tv::shade::Model Shade;
  std::string ShadeError;
  std::vector<double> VertexGradients; // smooth shading, per mesh
  bool HaveVertexGradients = false;
  std::atomic<vtkIdType> Broken{ 0 };
};

namespace
{
/// Sets one of the renderer's inputs, marking the renderer modified when it changes.
template <class T>
void SetInput(vtkObject* self, vtkSmartPointer<T>& member, T* value)
{
  if (member != value)
  {
    member = value;
    self->Modified();
  }
}

/// The object `p` holds, created on first use.
template <class T>
T* Created(vtkSmartPointer<T>& p)
{
  if (!p)
  {
    p = vtkSmartPointer<T>::New();
  }
  return p;
}
}

vtkTetraReferenceRenderer::vtkTetraReferenceRenderer()
  : Impl(new Internals)
{
}

vtkTetraReferenceRenderer::~vtkTetraReferenceRenderer() = default;

void vtkTetraReferenceRenderer::SetMesh(vtkTetraMesh* mesh)
{
  SetInput(this, this->Mesh, mesh);
}

void vtkTetraReferenceRenderer::SetProperty(vtkVolumeProperty* p)
{
  SetInput(this, this->Property, p);
}

void vtkTetraReferenceRenderer::SetCamera(vtkCamera* camera)
{
  SetInput(this, this->Camera, camera);
}

void vtkTetraReferenceRenderer::SetSize(int width, int height)
{
  if (this->Width != width || this->Height != height)
  {
    this->Width = width;
    this->Height = height;
    this->Modified();
  }
}

void vtkTetraReferenceRenderer::SetClippingPlanes(vtkPlaneCollection* planes)
{
  SetInput(this, this->ClippingPlanes, planes);
}

vtkPlaneCollection* vtkTetraReferenceRenderer::GetClippingPlanes() const
{
  return this->ClippingPlanes;
}

void vtkTetraReferenceRenderer::SetLights(vtkLightCollection* lights)
{
  SetInput(this, this->Lights, lights);
}

vtkLightCollection* vtkTetraReferenceRenderer::GetLights() const
{
  return this->Lights;
}

vtkImageData* vtkTetraReferenceRenderer::GetDepthOutput()
{
  return Created(this->DepthOutput);
}

vtkIdType vtkTetraReferenceRenderer::GetBrokenWalks() const
{
  return this->BrokenWalks;
}

vtkImageData* vtkTetraReferenceRenderer::GetOutput()
{
  return Created(this->Output);
}

bool vtkTetraReferenceRenderer::Prepare() const
{
  Internals& I = *this->Impl;
  std::lock_guard<std::mutex> guard(I.Lock);
  vtkTetraMesh* mesh = this->Mesh;
  if (!mesh || mesh->GetNumberOfTets() == 0)
  {
    return false;
  }
  const vtkIdType nt = mesh->GetNumberOfTets();
  if (I.MeshPtr != mesh || I.MeshTime != mesh->GetMTime() || I.MeshTets != nt ||
    I.Ctx.T != mesh->GetTets() || I.Ctx.P != mesh->GetPoints())
  {
    Context& c = I.Ctx;
    c.P = mesh->GetPoints();
    c.T = mesh->GetTets();
    c.N = mesh->GetNeighbors();
    c.S = mesh->GetScalars();
    c.PointScalars = mesh->HasPointScalars();
    c.Boundary = &mesh->GetBoundaryFaces();
    mesh->GetBounds(c.Bounds);
    const double dx = c.Bounds[1] - c.Bounds[0], dy = c.Bounds[3] - c.Bounds[2],
                 dz = c.Bounds[5] - c.Bounds[4];
    c.Diag = std::sqrt(dx * dx + dy * dy + dz * dz);
    if (!(c.Diag > 0.0))
    {
      c.Diag = 1.0;
    }
    const double pad = 1e-9 * c.Diag;
    std::vector<double> boxes;
    tv::BoundaryFaceBoxes(mesh, boxes); // the GPU ray caster lays out the same tree
    I.BoundaryTree.Build(boxes, pad);
    boxes.resize(6 * static_cast<size_t>(nt));
    for (vtkIdType t = 0; t < nt; ++t)
    {
      double* b = &boxes[6 * t];
      b[0] = b[1] = b[2] = 1e300;
      b[3] = b[4] = b[5] = -1e300;
      for (int k = 0; k < 4; ++k)
      {
        const double* p = c.Pt(c.T[4 * t + k]);
        for (int a = 0; a < 3; ++a)
        {
          b[a] = std::min(b[a], p[a]);
          b[a + 3] = std::max(b[a + 3], p[a]);
        }
      }
    }
    I.TetTree.Build(boxes, pad);
    c.BoundaryTree = &I.BoundaryTree;
    c.TetTree = &I.TetTree;
    I.MeshPtr = mesh;
    I.MeshTime = mesh->GetMTime();
    I.MeshTets = nt;
    I.HaveTF = false; // the scalar range may have changed
    I.HaveVertexGradients = false;
  }
  vtkVolumeProperty* prop = this->Property;
  vtkMTimeType ptime = 0;
  if (prop)
  {
    ptime = prop->GetMTime();
    if (prop->GetRGBTransferFunction(0))
    {
      ptime = std::max(ptime, prop->GetRGBTransferFunction(0)->GetMTime());
    }
    if (prop->GetScalarOpacity(0))
    {
      ptime = std::max(ptime, prop->GetScalarOpacity(0)->GetMTime());
    }
    ptime = std::max(ptime, prop->GetIsoSurfaceValues()->GetMTime());
  }
  if (!prop)
  {
    I.HaveTF = false;
    I.PropPtr = nullptr;
  }
  else if (!I.HaveTF || I.PropPtr != prop || I.PropTime != ptime)
  {
    I.HaveTF = I.TF->Build(prop, mesh->GetScalarRange());
    I.PropPtr = prop;
    I.PropTime = ptime;
  }
  I.Ctx.TF = I.HaveTF ? I.TF.Get() : nullptr;
  // The isosurfaces: rebuilt every call (a few lookups), as IsoSurfaceMode may change.
  I.IsoError.clear();
  if (!tv::iso::FromProperty(prop, this->IsoSurfaceMode, I.Iso, I.IsoError))
  {
    I.Iso = tv::iso::Model();
  }
  I.Ctx.Iso = &I.Iso;
  I.Blend.Mode = this->BlendMode;
  I.Blend.UnitDistance = prop ? prop->GetScalarOpacityUnitDistance(0) : 1.0;
  I.Blend.ScalarRange[0] = mesh->GetScalarRange()[0];
  I.Blend.ScalarRange[1] = mesh->GetScalarRange()[1];
  I.Ctx.Blend = &I.Blend;
  // The clipping planes: read every call (at most 6), as a plane may have moved.
  tv::clip::FromCollection(this->ClippingPlanes, I.Clip, I.ClipError);
  I.Ctx.Clip = &I.Clip;
  // Shading: the property's and the lights', read every call.
  I.ShadeError.clear();
  tv::shade::FromProperty(prop, I.Shade);
  I.Shade.Active = I.Shade.Active && this->ShadeVolume;
  if (I.Shade.Active && !tv::shade::FromLights(this->Lights, this->Camera, I.Shade, I.ShadeError))
  {
    I.Shade.Active = false;
  }
  if (I.Shade.Active && I.Shade.Smooth && !I.HaveVertexGradients)
  {
    tv::shade::VertexGradients(*mesh, I.VertexGradients);
    I.HaveVertexGradients = true;
  }
  I.Ctx.Shade = &I.Shade;
  I.Ctx.VertexGradients = I.HaveVertexGradients ? &I.VertexGradients : nullptr;
  I.Ctx.Mesh = mesh;
  I.Ctx.Overlaps = mesh->HasOverlaps();
  I.Ctx.MaxSteps = this->MaxStepsPerRay > 0 ? this->MaxStepsPerRay : 4 * nt + 1000;
  return true;
}

bool vtkTetraReferenceRenderer::TraceRay(const double origin[3], const double dir[3], double tmin,
  double tmax, std::vector<RaySegment>* segments, double rgba[4]) const
{
  rgba[0] = rgba[1] = rgba[2] = rgba[3] = 0.0;
  if (!this->Prepare())
  {
    return false;
  }
  Walker w(this->Impl->Ctx);
  return w.Trace(origin, dir, tmin, tmax, segments, rgba);
}

vtkIdType vtkTetraReferenceRenderer::FindContainingTet(const double x[3]) const
{
  if (!this->Prepare())
  {
    return -1;
  }
  double l[4];
  return this->Impl->Ctx.Locate(x, l);
}

namespace
{
// The near (p[0]) and far (p[1]) points of the ray through NDC (x, y), with m the inverse
// of the composite projection (row-major).
void PixelRay(const double m[16], double x, double y, double p[2][3])
{
  for (int e = 0; e < 2; ++e)
  {
    const double z = e == 0 ? -1.0 : 1.0;
    double q[4];
    for (int r = 0; r < 4; ++r)
    {
      q[r] = m[4 * r] * x + m[4 * r + 1] * y + m[4 * r + 2] * z + m[4 * r + 3];
    }
    for (int k = 0; k < 3; ++k)
    {
      p[e][k] = q[k] / q[3];
    }
  }
}

// Window depth of the point q: its NDC z through the composite projection mf (row-major).
float WindowDepth(const double mf[16], const double q[3])
{
  double z = 0.0, wc = 0.0;
  for (int c = 0; c < 3; ++c)
  {
    z += mf[8 + c] * q[c];
    wc += mf[12 + c] * q[c];
  }
  z += mf[11];
  wc += mf[15];
  return static_cast<float>(std::min(std::max(0.5 * z / wc + 0.5, 0.0), 1.0));
}
}

bool vtkTetraReferenceRenderer::CheckInputs()
{
  if (!this->Mesh || this->Mesh->GetNumberOfTets() == 0)
  {
    vtkErrorMacro("No mesh, or a mesh without tetrahedra (call vtkTetraMesh::Build first).");
    return false;
  }
  if (!this->Property)
  {
    vtkErrorMacro("No volume property.");
    return false;
  }
  if (!this->Camera)
  {
    vtkErrorMacro("No camera.");
    return false;
  }
  if (this->Width <= 0 || this->Height <= 0)
  {
    vtkErrorMacro("Image size " << this->Width << " x " << this->Height << " is not positive.");
    return false;
  }
  if (!this->Prepare() || !this->Impl->Ctx.TF)
  {
    vtkErrorMacro("Cannot build the transfer function of the volume property.");
    return false;
  }
  if (!this->Impl->IsoError.empty())
  {
    vtkErrorMacro(<< "Cannot draw the isosurfaces: " << this->Impl->IsoError << ".");
    return false;
  }
  if (!this->Impl->ClipError.empty())
  {
    vtkErrorMacro(<< "Cannot clip: " << this->Impl->ClipError << ".");
    return false;
  }
  if (!this->Impl->ShadeError.empty())
  {
    vtkErrorMacro(<< "Cannot shade: " << this->Impl->ShadeError << ".");
    return false;
  }
  if (!tv::blend::IsSupported(this->BlendMode))
  {
    vtkErrorMacro("Blend mode " << this->BlendMode
                                << " is unsupported (composite, maximum, minimum, average and "
                                   "additive, 0 to 4, are).");
    return false;
  }
  if (this->Impl->Iso.Active() && this->BlendMode != tv::blend::Composite)
  {
    vtkErrorMacro("Isosurfaces with the " << tv::blend::ModeName(this->BlendMode)
                                          << " blend mode are unsupported (composite only).");
    return false;
  }
  return true;
}

bool vtkTetraReferenceRenderer::Render()
{
  this->BrokenWalks = 0;
  if (!this->CheckInputs())
  {
    return false;
  }
  const bool iso = this->Impl->Iso.Active();
  const int w = this->Width, h = this->Height;
  vtkNew<vtkMatrix4x4> fwd, inv;
  fwd->DeepCopy(
    this->Camera->GetCompositeProjectionTransformMatrix(static_cast<double>(w) / h, -1.0, 1.0));
  vtkMatrix4x4::Invert(fwd, inv);
  double m[16], mf[16];
  for (int r = 0; r < 4; ++r)
  {
    for (int c = 0; c < 4; ++c)
    {
      m[4 * r + c] = inv->GetElement(r, c);
      mf[4 * r + c] = fwd->GetElement(r, c);
    }
  }
  vtkImageData* depthOut = this->GetDepthOutput();
  depthOut->SetDimensions(w, h, 1);
  depthOut->SetOrigin(0, 0, 0);
  depthOut->SetSpacing(1, 1, 1);
  vtkNew<vtkFloatArray> depthArray;
  depthArray->SetName("Depth");
  depthArray->SetNumberOfComponents(1);
  depthArray->SetNumberOfTuples(static_cast<vtkIdType>(w) * h);
  depthArray->FillValue(1.0f);
  float* depth = depthArray->GetPointer(0);
  vtkImageData* out = this->GetOutput();
  out->SetDimensions(w, h, 1);
  out->SetOrigin(0, 0, 0);
  out->SetSpacing(1, 1, 1);
  vtkNew<vtkFloatArray> rgbaArray;
  rgbaArray->SetName("RGBA");
  rgbaArray->SetNumberOfComponents(4);
  rgbaArray->SetNumberOfTuples(static_cast<vtkIdType>(w) * h);
  float* img = rgbaArray->GetPointer(0);
  const Context& ctx = this->Impl->Ctx;
  std::atomic<vtkIdType> broken{ 0 };
  auto rows = [&](vtkIdType j0, vtkIdType j1)
  {
    Walker walker(ctx);
    vtkIdType localBroken = 0;
    for (vtkIdType j = j0; j < j1; ++j)
    {
      for (int i = 0; i < w; ++i)
      {
        double p[2][3];
        PixelRay(m, 2.0 * (i + 0.5) / w - 1.0, 2.0 * (j + 0.5) / h - 1.0, p);
        const double d[3] = { p[1][0] - p[0][0], p[1][1] - p[0][1], p[1][2] - p[0][2] };
        double rgba[4];
        if (!walker.Trace(p[0], d, 0.0, 1.0, nullptr, rgba))
        {
          ++localBroken;
        }
        if (iso && walker.OpaqueHit >= 0.0)
        {
          double q[3];
          for (int k = 0; k < 3; ++k)
          {
            q[k] = p[0][k] + walker.OpaqueHit * d[k];
          }
          depth[static_cast<size_t>(j) * w + i] = WindowDepth(mf, q);
        }
        float* o = img + 4 * (static_cast<size_t>(j) * w + i);
        for (int c = 0; c < 4; ++c)
        {
          o[c] = static_cast<float>(rgba[c]);
        }
      }
    }
    broken += localBroken;
  };
  auto run = [&]() { vtkSMPTools::For(0, h, rows); };
#if defined(VTK_SMP_ENABLE_STDTHREAD) && VTK_SMP_ENABLE_STDTHREAD &&                               \
  VTK_VERSION_NUMBER >= VTK_VERSION_CHECK(9, 2, 0)
  // A build whose default backend is Sequential (Debian's ParaView) would render on one
  // core; use its thread backend unless the user chose one (VTK_SMP_BACKEND_IN_USE).
  if (std::string(vtkSMPTools::GetBackend()) == "Sequential" &&
    !std::getenv("VTK_SMP_BACKEND_IN_USE"))
  {
    vtkSMPTools::LocalScope(vtkSMPTools::Config{ std::string("STDThread") }, run);
  }
  else
#endif
  {
    run();
  }
  this->BrokenWalks = broken;
  out->GetPointData()->SetScalars(rgbaArray);
  depthOut->GetPointData()->SetScalars(depthArray);
  if (this->BrokenWalks > 0)
  {
    vtkWarningMacro(<< this->BrokenWalks << " rays had a broken walk (step bound " << ctx.MaxSteps
                    << " or lost at an edge); their pixels may be wrong.");
  }
  return true;
}

void vtkTetraReferenceRenderer::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Size: " << this->Width << " x " << this->Height << "\n";
  os << indent << "MaxStepsPerRay: " << this->MaxStepsPerRay << "\n";
  os << indent << "IsoSurfaceMode: " << this->IsoSurfaceMode << "\n";
  os << indent << "BlendMode: " << tv::blend::ModeName(this->BlendMode) << "\n";
  os << indent << "ClippingPlanes: " << this->ClippingPlanes.Get() << "\n";
  os << indent << "Lights: " << this->Lights.Get() << "\n";
  os << indent << "ShadeVolume: " << this->ShadeVolume << "\n";
  os << indent << "BrokenWalks: " << this->BrokenWalks << "\n";
  os << indent << "Mesh: " << this->Mesh.Get() << "\n";
  os << indent << "Property: " << this->Property.Get() << "\n";
  os << indent << "Camera: " << this->Camera.Get() << "\n";
}
