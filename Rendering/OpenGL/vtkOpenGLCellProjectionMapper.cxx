// SPDX-License-Identifier: BSD-3-Clause
#include "vtkOpenGLCellProjectionMapper.h"

#include "tvBlendModes.h"
#include "tvCellProjectionResources.h"
#include "tvIsoSurface.h"
#include "tvPrintFields.h"
#include "vtkPreIntegrationTable.h"
#include "vtkTetraMesh.h"
#include "vtkTetraTransferFunction.h"

#include "vtkCamera.h"
#include "vtkColorTransferFunction.h"
#include "vtkIdTypeArray.h"
#include "vtkMatrix3x3.h"
#include "vtkMatrix4x4.h"
#include "vtkObjectFactory.h"
#include "vtkOpenGLRenderWindow.h"
#include "vtkPiecewiseFunction.h"
#include "vtkRenderer.h"
#include "vtkUnstructuredGrid.h"
#include "vtkVolume.h"
#include "vtkVolumeProperty.h"

#include "vtkMPVOVisibilitySort.h"
#include "vtkXMPVOVisibilitySort.h"

#include <algorithm>
#include <chrono>
#include <cmath>

vtkStandardNewMacro(vtkOpenGLCellProjectionMapper);

// The public enum mirrors the values the shaders and kernels share.
static_assert(tv::iso::Mirrors<vtkOpenGLCellProjectionMapper>(),
  "vtkOpenGLCellProjectionMapper::IsoSurfaceModes mirrors tv::iso::Modes (tvModes.h)");

vtkOpenGLCellProjectionMapper::vtkOpenGLCellProjectionMapper()
  : Resources(new tvCellProjectionResources)
{
}

vtkOpenGLCellProjectionMapper::~vtkOpenGLCellProjectionMapper() = default;

void vtkOpenGLCellProjectionMapper::SetVisibilitySort(vtkVisibilitySort* sort)
{
  if (this->UserSort != sort)
  {
    this->UserSort = sort;
    this->Modified();
  }
}

const char* vtkOpenGLCellProjectionMapper::GetLastSortName() const
{
  return this->LastSort ? this->LastSort->GetClassName() : "none";
}

double vtkOpenGLCellProjectionMapper::GetLastTableBuildSeconds() const
{
  return this->Resources->Tables.GetPreIntegrationTable()->GetLastBuildSeconds();
}

double vtkOpenGLCellProjectionMapper::GetGPUBytesPerTet() const
{
  const vtkIdType nt = this->Mesh->GetNumberOfTets();
  if (nt == 0)
  {
    return 0.0;
  }
  // The mesh (points, tets, cell scalars), the per-frame order, categorical colours, the
  // per-pixel fragment pool of overlapping meshes and, while shading, the normals.
  return static_cast<double>(this->Resources->Mesh.GetGPUBytes() +
           this->Resources->GetOrderBytes() + this->Resources->GetCellColorBytes() +
           this->Resources->Layers.GetBytes() + this->Resources->Shading.GetBytes()) /
    static_cast<double>(nt);
}

void vtkOpenGLCellProjectionMapper::UpdateMeshDerived()
{
  if (this->DerivedMeshTime == this->Mesh->GetTopologyTime())
  {
    return;
  }
  this->LongestEdge = this->Mesh->GetLongestEdge();
  this->ConvexBoundary = true; // decided by the MPVO sort's convexity test on the first frame
  this->AutoSort = nullptr;
  this->DerivedMeshTime = this->Mesh->GetTopologyTime();
}

bool vtkOpenGLCellProjectionMapper::UpdateOrder(vtkRenderer* ren, vtkVolume* vol)
{
  vtkUnstructuredGrid* grid = this->Mesh->GetTetrahedralGrid();
  const vtkIdType nt = this->Mesh->GetNumberOfTets();
  if (!grid || grid->GetNumberOfCells() != nt)
  {
    this->ReportError("the mesh's tetrahedral grid does not match its tets; cannot sort");
    return false;
  }
  const auto start = std::chrono::steady_clock::now();
  vtkVisibilitySort* sort = this->UserSort;
  if (!sort)
  {
    if (!this->AutoSort)
    {
      if (this->ConvexBoundary)
      {
        auto mpvo = vtkSmartPointer<vtkMPVOVisibilitySort>::New();
        mpvo->SetNonConvexOff();
        this->AutoSort = mpvo;
      }
      else
      {
        this->AutoSort = vtkSmartPointer<vtkXMPVOVisibilitySort>::New();
      }
    }
    sort = this->AutoSort;
  }
  auto run = [&](vtkVisibilitySort* s)
  {
    if (s == this->AutoSort)
    {
      // Our own sorts order the mapper's model: no second face matching, and a new scalar
      // field on the same cells keeps their per-mesh data.
      vtkMPVOVisibilitySort::SafeDownCast(s)->SetMesh(this->Mesh);
    }
    s->SetInput(grid);
    s->SetCamera(ren->GetActiveCamera());
    s->SetModelTransform(vol->GetMatrix());
    s->SetDirectionToBackToFront();
    s->SetMaxCellsReturned(1 << 20);
    s->InitTraversal();
  };
  run(sort);
  // MPVO is exact for convex meshes only: switch to XMPVO once the mesh shows it is not.
  if (auto* mpvo = vtkMPVOVisibilitySort::SafeDownCast(sort))
  {
    if (sort == this->AutoSort && !mpvo->GetMeshIsConvex() &&
      !vtkXMPVOVisibilitySort::SafeDownCast(sort))
    {
      this->ConvexBoundary = false;
      this->AutoSort = vtkSmartPointer<vtkXMPVOVisibilitySort>::New();
      sort = this->AutoSort;
      run(sort);
    }
  }
  std::vector<int32_t>& order = this->Resources->Order;
  order.clear();
  order.reserve(static_cast<size_t>(nt - this->CulledTets));
  while (vtkIdTypeArray* cells = sort->GetNextCells())
  {
    const vtkIdType n = cells->GetNumberOfTuples();
    if (n == 0)
    {
      break;
    }
    const vtkIdType* ids = cells->GetPointer(0);
    for (vtkIdType k = 0; k < n; ++k)
    {
      const vtkIdType t = ids[k];
      if (t >= 0 && t < nt && this->Visible[t])
      {
        order.push_back(static_cast<int32_t>(t));
      }
    }
  }
  this->LastSort = sort;
  this->LastSortSeconds =
    std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return true;
}

void vtkOpenGLCellProjectionMapper::UpdateUnsortedOrder()
{
  // The blend modes other than composite combine segments in any order, so no sort; and
  // no culling either: a tet the TF makes transparent still holds the ray's extremes and
  // length (maximum, minimum, average) and makes the pixel opaque (additive). Only flat
  // tets, which hold no segment float resolves, are left out (UpdateVisibility).
  const vtkIdType nt = this->Mesh->GetNumberOfTets();
  std::vector<unsigned char> keep(static_cast<size_t>(nt), 1);
  for (vtkIdType t : this->Mesh->GetFlatTets())
  {
    keep[t] = 0;
  }
  std::vector<int32_t>& order = this->Resources->Order;
  order.clear();
  order.reserve(static_cast<size_t>(nt));
  for (vtkIdType t = 0; t < nt; ++t)
  {
    if (keep[t])
    {
      order.push_back(static_cast<int32_t>(t));
    }
  }
  this->LastSort = nullptr;
  this->LastSortSeconds = 0.0;
}

bool vtkOpenGLCellProjectionMapper::SupportsBlendMode(int mode) const
{
  return tv::blend::IsSupported(mode);
}

bool vtkOpenGLCellProjectionMapper::UpdateCategorical(vtkVolume* vol)
{
  // Categorical: integer cell scalars through an indexed-lookup colour function. Each tet
  // gets the colour of its own value (the annotation's) and attenuation opacity / unit
  // distance; the segment is then integrated exactly as a constant (Constant mode).
  vtkVolumeProperty* p = vol->GetProperty();
  vtkColorTransferFunction* ctf = p->GetRGBTransferFunction(0);
  vtkPiecewiseFunction* pwf = p->GetScalarOpacity(0);
  const bool categorical = !this->Mesh->HasPointScalars() &&
    this->Mesh->GetReport().IntegerCellScalars && ctf && ctf->GetIndexedLookup() && pwf;
  std::vector<float>& colors = this->Resources->CellColors;
  if (!categorical)
  {
    if (!colors.empty())
    {
      colors.clear();
      this->Resources->CellColorsModified();
    }
    return false;
  }
  if (!colors.empty() && this->IsCurrent(this->Categorical))
  {
    return true;
  }
  const vtkIdType nt = this->Mesh->GetNumberOfTets();
  const double* s = this->Mesh->GetScalars();
  const double unit = p->GetScalarOpacityUnitDistance(0);
  colors.assign(static_cast<size_t>(4 * nt), 0.0f);
  for (vtkIdType t = 0; t < nt; ++t)
  {
    if (std::isnan(s[t]))
    {
      continue; // transparent
    }
    double rgb[3];
    ctf->GetColor(s[t], rgb);
    for (int c = 0; c < 3; ++c)
    {
      colors[4 * t + c] = static_cast<float>(rgb[c]);
    }
    colors[4 * t + 3] = static_cast<float>(std::max(pwf->GetValue(s[t]), 0.0) / unit);
  }
  this->Resources->CellColorsModified();
  this->MarkCurrent(this->Categorical);
  return true;
}

bool vtkOpenGLCellProjectionMapper::UseLayers(vtkOpenGLRenderWindow* window, bool blending)
{
  // The other blend modes combine segments in any order: no layers needed.
  if (blending || !this->OverlapLayers || !this->Mesh->HasOverlaps())
  {
    return false;
  }
  std::string why;
  if (tvCellProjectionLayers::IsSupported(window, why))
  {
    this->LayersUnsupported.clear();
    return true;
  }
  if (this->LayersUnsupported != why)
  {
    vtkWarningMacro(<< "The mesh has overlapping tets (" << this->Mesh->GetReport().OverlappingTets
                    << "), which cell projection composites per pixel in the reference's layer "
                    << "order; that is unsupported here: " << why
                    << ". Drawing one visibility order of the tets instead, which differs from "
                    << "the reference where tets interpenetrate.");
  }
  this->LayersUnsupported = why;
  return false;
}

void vtkOpenGLCellProjectionMapper::KeepLayerStats()
{
  const tvCellProjectionLayers::Stats& st = this->Resources->Layers.GetLastStats();
  this->LastFragments = static_cast<vtkIdType>(st.Fragments);
  this->LastFragmentPoolCapacity = static_cast<vtkIdType>(st.Capacity);
  this->LastFragmentPoolGrown = st.Grown;
  this->LastFragmentBands = st.Bands;
  this->LastMaxFragmentsPerPixel = static_cast<int>(st.MaxDepth);
  this->LastOrphanFragments = static_cast<vtkIdType>(st.Orphans);
}

void vtkOpenGLCellProjectionMapper::Render(vtkRenderer* ren, vtkVolume* vol)
{
  auto* window = vtkOpenGLRenderWindow::SafeDownCast(ren ? ren->GetRenderWindow() : nullptr);
  if (!window)
  {
    this->ReportError("Cell projection needs an OpenGL render window.");
    return;
  }
  this->CapturedImage.clear();
  if (!this->PrepareInput(vol))
  {
    return;
  }
  this->LastIsoSurfaces = 0;
  tvCellProjectionResources::Frame frame;
  std::string error;
  if (!tv::iso::FromProperty(vol->GetProperty(), this->IsoSurfaceMode, frame.Iso, error))
  {
    this->ReportError("Cannot draw the isosurfaces: " + error + ".");
    return;
  }
  this->UpdateVisibility();
  this->UpdateMeshDerived();
  tvCellProjectionResources& res = *this->Resources;
  this->LastCategorical = this->UpdateCategorical(vol);
  this->GetBlendParams(vol, frame.Blend.Mode, frame.Blend.UnitDistance, frame.Blend.ScalarRange);
  const bool blending = frame.Blend.Mode != tv::blend::Composite;
  if (blending && (frame.Iso.Active() || this->LastCategorical))
  {
    // As in vtkTetraReferenceRenderer: the other blend modes have no isosurfaces; and
    // categorical colours (indexed lookup) are per cell, not a TF of the scalar.
    this->ReportError(std::string(frame.Iso.Active() ? "Isosurfaces" : "Categorical cell data") +
      " with the " + tv::blend::ModeName(frame.Blend.Mode) +
      " blend mode are unsupported (composite only); nothing is drawn.");
    return;
  }
  if (this->LastCategorical)
  {
    this->LastIntegrationMode = Constant;
  }
  // The other blend modes integrate exactly per segment whatever the integration mode: they
  // need none of its tables.
  const int mode = blending ? static_cast<int>(Exact) : this->LastIntegrationMode;
  frame.Layers = this->UseLayers(window, blending);
  this->LastLayers = false;
  if (!res.Mesh.Update(window, this->Mesh, frame.Layers, error) ||
    !res.TF.Update(window, *this->TransferFunction, error) ||
    !res.Tables.Update(window, mode, this->TransferFunction, this->GetTransferFunctionRange(),
      this->LongestEdge > 0 ? this->LongestEdge : 1.0, error))
  {
    this->ReportError("Cannot upload the mesh or the transfer function: " + error + ".");
    return;
  }
  this->LastTableRebuilt = res.Tables.GetLastUpdateRebuilt();
  if (blending || frame.Layers)
  {
    // Layers: every tet that holds a segment, in any order; the resolve pass orders them per
    // pixel, and a tet the TF makes transparent still links its layer.
    this->UpdateUnsortedOrder();
  }
  else if (!this->UpdateOrder(ren, vol))
  {
    return;
  }
  this->LastDrawnTets = static_cast<vtkIdType>(res.Order.size());

  ren->GetTiledSizeAndOrigin(&frame.Size[0], &frame.Size[1], &frame.Origin[0], &frame.Origin[1]);
  if (frame.Size[0] <= 0 || frame.Size[1] <= 0)
  {
    return;
  }
  frame.Mode = mode;
  if (!frame.Camera.Compute(ren, vol->GetMatrix(), res.Mesh.GetShift()))
  {
    return;
  }
  // The clipping planes in eye space, where the fragments' rays are.
  vtkNew<vtkMatrix4x4> eyeToWorld;
  vtkMatrix4x4::Invert(ren->GetActiveCamera()->GetModelViewTransformMatrix(), eyeToWorld);
  if (!this->GetClipPlanes(&eyeToWorld->Element[0][0], frame.Clip) ||
    !this->GetShading(ren, vol, frame.Camera.MeshToWorld, "Cell projection", frame.Shade))
  {
    return;
  }
  if (!res.Shading.Update(window, this->Mesh, frame.Shade, error))
  {
    this->ReportError("Cannot upload the normals: " + error + ".");
    return;
  }
  // The normals and the lights are in the mesh's frame, the fragments' rays in eye space.
  const double* mv = frame.Camera.MeshToView;
  const double meshToEye[9] = { mv[0], mv[1], mv[2], mv[4], mv[5], mv[6], mv[8], mv[9], mv[10] };
  vtkMatrix3x3::Invert(meshToEye, frame.EyeToMesh);

  if (frame.Layers)
  {
    res.Layers.SetInitialCapacity(
      static_cast<size_t>(std::max<vtkIdType>(0, this->FragmentPoolInitialCapacity)));
    res.Layers.SetMaxBytes(static_cast<size_t>(std::max<vtkIdType>(
      static_cast<vtkIdType>(tvCellProjectionLayers::FragmentBytes), this->FragmentPoolMaxBytes)));
  }
  const bool drawn =
    res.Render(window, frame, this->CaptureFloatImage ? &this->CapturedImage : nullptr, error);
  if (frame.Layers)
  {
    this->LastLayers = drawn;
    this->KeepLayerStats();
  }
  if (!drawn)
  {
    this->CapturedImage.clear();
    this->ReportError("Cannot draw: " + error + ".");
    return;
  }
  this->LastIsoSurfaces = frame.Iso.Count;
  if (this->CaptureFloatImage)
  {
    this->CapturedSize[0] = frame.Size[0];
    this->CapturedSize[1] = frame.Size[1];
  }
}

void vtkOpenGLCellProjectionMapper::ReleaseGraphicsResources(vtkWindow* window)
{
  this->Resources->ReleaseGraphicsResources(window);
  this->Superclass::ReleaseGraphicsResources(window);
}

void vtkOpenGLCellProjectionMapper::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  tv::PrintFields(os, indent, "VisibilitySort",
    (this->UserSort ? this->UserSort->GetClassName() : "auto"), "LastSort", this->GetLastSortName(),
    "LongestEdge", this->LongestEdge, "LastDrawnTets", this->LastDrawnTets, "IsoSurfaceMode",
    this->IsoSurfaceMode, "LastIsoSurfaces", this->LastIsoSurfaces);
  tv::PrintFields(os, indent, "OverlapLayers", this->OverlapLayers, "FragmentPoolInitialCapacity",
    this->FragmentPoolInitialCapacity, "FragmentPoolMaxBytes", this->FragmentPoolMaxBytes,
    "LastLayers", this->LastLayers, "LastFragments", this->LastFragments,
    "LastFragmentPoolCapacity", this->LastFragmentPoolCapacity, "LastFragmentPoolGrown",
    this->LastFragmentPoolGrown, "LastFragmentBands", this->LastFragmentBands,
    "LastMaxFragmentsPerPixel", this->LastMaxFragmentsPerPixel, "LastOrphanFragments",
    this->LastOrphanFragments, "LayersUnsupportedReason",
    (this->LayersUnsupported.empty() ? "none" : this->LayersUnsupported.c_str()));
}
