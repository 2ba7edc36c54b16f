// SPDX-License-Identifier: BSD-3-Clause
/**
 * @class   vtkTetraCPURayCastMapper
 * @brief   exact multithreaded CPU ray caster of tetrahedral meshes, for software OpenGL
 *
 * Renders the volume on the CPU with the GL-free kernel tvCPURayCaster.h (the reference's
 * watertight walk in float with exact-sign Plücker sides, compact per-tet data, 16 x 16 pixel
 * tiles under vtkSMPTools, early ray termination, empty-space skipping, integration Exact,
 * Constant or PartialPreIntegrated) and draws the image into the window. The method of choice
 * where OpenGL is a software rasterizer (llvmpipe, softpipe, SWR, OSMesa: CI runners, pvbatch on
 * CPU nodes, containers), where GPU algorithms are emulated on the CPU.
 *
 * Compositing with opaque geometry: the window's depth buffer (what was drawn before the
 * volume) is read for the renderer's viewport and every ray ends at its pixel's depth, so
 * geometry in front of or inside the volume hides what is behind it exactly. The image is
 * then drawn over the viewport as a float texture (premultiplied "over", no depth test: the
 * rays already stopped at the geometry), texel centre on pixel centre, so that the window
 * gets the caster's pixels unresampled and unquantized (vtkRayCastImageDisplayHelper, which
 * vtkUnstructuredGridVolumeRayCastMapper uses, stretches an N-pixel image by N / (N - 1)
 * through a linear filter, and draws 8-bit colours).
 *
 * Isosurfaces (SetIsoSurfaceMode WithVolume or Only; default Off, which ignores the property's
 * isovalues, as VTK's mappers do outside their ISOSURFACE blend): the isovalues of the
 * vtkVolumeProperty (GetIsoSurfaceValues, at most 8) are drawn as vtkTetraReferenceRenderer and
 * vtkOpenGLCellProjectionMapper draw them (the one model of tvIsoSurface.h: every segment split
 * at the isovalues it crosses, the surface's colour and opacity those of the transfer functions
 * there, headlight-shaded with the tet's gradient when the property's Shade is on; an opaque
 * surface ends the ray). With a blend mode other than composite they are unsupported, as in the
 * reference: the frame draws nothing and says so.
 *
 * Input validation, the mesh model, the transfer function and the integration mode are those
 * of vtkTetraGPUVolumeMapper (the same errors, reported once). PreIntegrated (a table of the
 * GPU mappers) is rendered as PartialPreIntegrated. GetGPUBytesPerTet() is 0.
 */
#ifndef vtkTetraCPURayCastMapper_h
#define vtkTetraCPURayCastMapper_h

#include "vtkTetraGPUVolumeMapper.h"
#include "vtkTetraVolumeOpenGLModule.h" // for export macro

#include <memory> // for std::unique_ptr
#include <vector> // for std::vector

class tvOpenGLImageComposite;
class vtkTextureObject;
class vtkWindow;
namespace tv
{
class CPURayCaster;
}

class VTKTETRAVOLUMEOPENGL_EXPORT vtkTetraCPURayCastMapper : public vtkTetraGPUVolumeMapper
{
public:
  static vtkTetraCPURayCastMapper* New();
  vtkTypeMacro(vtkTetraCPURayCastMapper, vtkTetraGPUVolumeMapper);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /// Threads (default 0: all cores).
  vtkSetClampMacro(NumberOfThreads, int, 0, 4096);
  vtkGetMacro(NumberOfThreads, int);
  ///@}

  ///@{
  /**
   * A ray stops once its opacity reaches this (default 0.998: a pixel differs from the full
   * integral by at most 1 - 0.998 per channel, below 1/255). 1 or more: never.
   */
  vtkSetClampMacro(EarlyRayTermination, double, 0.5, 2.0);
  vtkGetMacro(EarlyRayTermination, double);
  ///@}

  ///@{
  /**
   * Fraction of the viewport's resolution the rays are cast at (default 1; 0.5 casts a
   * quarter of the rays and draws the image magnified).
   */
  vtkSetClampMacro(ImageSampleDistance, double, 1.0, 8.0);
  vtkGetMacro(ImageSampleDistance, double);
  ///@}

  ///@{
  /**
   * Interaction (level of detail), after vtkUnstructuredGridVolumeRayCastMapper's
   * AutoAdjustSampleDistances and ParaView's LOD for volumes. While the render window asks
   * for an interactive rate (DesiredUpdateRate >= InteractiveUpdateRate, default 1 frame per
   * second: vtkRenderWindowInteractor sets its DesiredUpdateRate, 15, while the camera moves
   * and its StillUpdateRate, 0.0001, once it stops), rays are cast at the image sample
   * distance ImageSampleDistance * sqrt(last full ray-casting time * DesiredUpdateRate), the
   * distance whose frame fits in 1 / DesiredUpdateRate seconds, clamped to
   * [MinimumInteractiveSampleDistance, MaximumImageSampleDistance] (defaults 3 and 8: a
   * moving frame is always reduced, as ParaView's, to at most 1 / 3^2 = 0.11 of the rays,
   * so that with the per-frame costs that do not shrink with it (the entry faces projected,
   * the window's depth read back, the image drawn) and the sparser rays' poorer reuse of the
   * cache it stays under a quarter of the full frame). When still, every frame is
   * cast at ImageSampleDistance: the full image comes back with the interactor's still render. On
   * by default.
   */
  vtkSetMacro(AutoAdjustSampleDistances, vtkTypeBool);
  vtkGetMacro(AutoAdjustSampleDistances, vtkTypeBool);
  vtkBooleanMacro(AutoAdjustSampleDistances, vtkTypeBool);
  vtkSetClampMacro(InteractiveUpdateRate, double, 1e-6, 1e6);
  vtkGetMacro(InteractiveUpdateRate, double);
  vtkSetClampMacro(MinimumInteractiveSampleDistance, double, 1.0, 16.0);
  vtkGetMacro(MinimumInteractiveSampleDistance, double);
  vtkSetClampMacro(MaximumImageSampleDistance, double, 1.0, 16.0);
  vtkGetMacro(MaximumImageSampleDistance, double);
  ///@}

  // Isosurfaces: SetIsoSurfaceMode and GetLastIsoSurfaces (vtkTetraGPUVolumeMapper).

  /// The image sample distance of the last frame, and whether it was an interactive one.
  vtkGetMacro(LastImageSampleDistance, double);
  vtkGetMacro(LastFrameInteractive, bool);

  /// Rays of the last frame whose walk broke (step bound, lost at an edge).
  vtkGetMacro(BrokenWalks, vtkIdType);

  /// Milliseconds the last frame's ray casting took (without drawing).
  vtkGetMacro(LastRayCastMilliseconds, double);

  void Render(vtkRenderer* ren, vtkVolume* vol) override;
  void ReleaseGraphicsResources(vtkWindow* w) override;

  double GetGPUBytesPerTet() const override { return 0.0; }

  /// Every blend mode: composite, maximum, minimum, average and additive (exact per segment).
  bool SupportsBlendMode(int mode) const override;

  /// The CPU ray caster shades the volume (ShadeOn; tvShading.h, as the reference).
  bool SupportsShading() const override { return true; }
  double GetHostBytesPerTet() const override;

protected:
  vtkTetraCPURayCastMapper();
  ~vtkTetraCPURayCastMapper() override;

  /**
   * The kernel's shading for this frame: the property's, the renderer's lights moved into
   * the mesh's frame (placed in the world by the row-major meshToWorld). False, with the error
   * reported, for lights or a volume matrix the model does not support.
   */
  bool SetShading(vtkRenderer* ren, vtkVolume* vol, const double meshToWorld[16]);

  int NumberOfThreads = 0;
  double EarlyRayTermination = 0.998;
  double ImageSampleDistance = 1.0;
  vtkTypeBool AutoAdjustSampleDistances = 1;
  double InteractiveUpdateRate = 1.0;
  double MinimumInteractiveSampleDistance = 3.0;
  double MaximumImageSampleDistance = 8.0;
  double LastImageSampleDistance = 1.0;
  bool LastFrameInteractive = false;
  double LastFullRayCastSeconds = 0.0; // the last still frame's ray casting (0: none yet)

  // The isosurfaces of this frame into the kernel; false (error reported) when unsupported.
  bool PrepareIsoSurfaces(vtkVolume* vol, int blendMode);
  // The image sample distance of this frame (interaction: see AutoAdjustSampleDistances).
  double ChooseSampleDistance(vtkRenderer* ren);
  vtkIdType BrokenWalks = 0;
  double LastRayCastMilliseconds = 0.0;
  std::unique_ptr<tv::CPURayCaster> Kernel;
  vtkMTimeType KernelMeshTime = 0;
  vtkMTimeType KernelTFTime = 0;
  /// Draw Image (w x h) over the renderer's viewport (premultiplied "over").
  void DrawImage(vtkRenderer* ren, int w, int h);

  std::unique_ptr<tvOpenGLImageComposite> Composite;
  vtkTextureObject* Texture = nullptr;
  std::vector<float> Image;
  std::vector<float> Depth;
  std::vector<float> WindowDepth; // the viewport's depth, kept between frames (no reallocation)

private:
  vtkTetraCPURayCastMapper(const vtkTetraCPURayCastMapper&) = delete;
  void operator=(const vtkTetraCPURayCastMapper&) = delete;
};

#endif
