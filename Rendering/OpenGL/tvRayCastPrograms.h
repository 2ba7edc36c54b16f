// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file   tvRayCastPrograms.h
 * @brief  the shader programs of vtkOpenGLTetraRayCastMapper, composed from the shaders folder
 *
 * Entry:  tvRayCastEntryVS + tvRayCastEntryFS (boundary faces, entry and peel passes)
 * Walk:   full-screen tvRayCastWalkFS (with tvMesh, tvIntegration, tvRayCastCommon)
 * Count:  full-screen tvRayCastCountFS (pixels that hit the step bound)
 * Resolve: full-screen tvRayCastResolveFS (blend modes other than composite: the walk's
 *         accumulators to colours, tvBlendModeFunctions)
 * Depth:  full-screen tvRayCastDepthFS (isosurfaces: the depth of the opaque ones)
 * The walk and resolve programs are composed for one blend mode (TV_BLEND_MODE, from
 * tv::blend::Mode), the walk with or without the isosurfaces (tvIsoSurfaceFS, composite
 * only) and the volume's shading (tvShadingFS, composite only), and rebuilt when one changes.
 * The pieces are joined by substitution at the //TV:: markers; the programs are kept by
 * VTK's shader cache and rebuilt only after ReleaseGraphicsResources.
 */
#ifndef tvRayCastPrograms_h
#define tvRayCastPrograms_h

#include <memory>
#include <string>

class vtkOpenGLQuadHelper;
class vtkOpenGLRenderWindow;
class vtkShaderProgram;
class vtkWindow;

class tvRayCastPrograms
{
public:
  tvRayCastPrograms();
  ~tvRayCastPrograms();

  /**
   * Compile what is missing for `blendMode` and, with `iso`, the isosurfaces, with `shade`
   * the volume's shading; false with `error` when a program does not build.
   */
  bool Ready(vtkOpenGLRenderWindow* window, std::string& error, int blendMode = 0, bool iso = false,
    bool shade = false);

  /**
   * Give the samplers a pass does not use their own texture units (GL forbids two sampler
   * types on one unit, and an unset sampler is on unit 0).
   */
  void SetSpareSamplers(vtkShaderProgram* program, bool pointScalars);

  void ReleaseGraphicsResources(vtkWindow* window);

  /// The walk's fragment shader source (for the tests of its composition).
  static std::string WalkSource(int blendMode = 0, bool iso = false, bool shade = false);

  /// The resolve pass's fragment shader source for `blendMode`.
  static std::string ResolveSource(int blendMode);

  vtkShaderProgram* Entry = nullptr;
  std::unique_ptr<vtkOpenGLQuadHelper> Walk;
  std::unique_ptr<vtkOpenGLQuadHelper> Count;
  std::unique_ptr<vtkOpenGLQuadHelper> Resolve; // only for a blend mode other than composite
  std::unique_ptr<vtkOpenGLQuadHelper> Depth;   // only with isosurfaces

private:
  tvRayCastPrograms(const tvRayCastPrograms&) = delete;
  void operator=(const tvRayCastPrograms&) = delete;
  int SpareUnitBase = -1;
  int BlendMode = 0;  // the mode Walk and Resolve were composed for
  bool Iso = false;   // whether Walk was composed with the isosurfaces
  bool Shade = false; // whether Walk was composed with the volume's shading
};

#endif
