// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file   tvModes.h
 * @brief  The modes and limits that the C++ code and the shaders share, defined once.
 *
 * Every value that a shader compares with, or sizes an array by, is defined here and
 * nowhere else: the integration modes, the isosurface modes and their limit, the blend
 * modes (vtkVolumeMapper::BlendModes, whose kernels are in tvBlendModes.h) and the status
 * codes of a ray-casting walk. GLSLDefines() writes them as the `#define` block that every
 * TetraVolume shader is composed with (tvShaderSource.h), so that the GLSL names them
 * (TV_INTEGRATION_EXACT, TV_MAX_ISOSURFACES, TV_WALK_LEFT_MESH, ...) instead of repeating
 * the numbers. The public enums of the mappers (vtkTetraGPUVolumeMapper::IntegrationModes,
 * vtkOpenGLCellProjectionMapper::IsoSurfaceModes, ...), which the Python wrapping exposes,
 * keep their own declarations, since this private header is not installed: their sources
 * static_assert that they mirror these values.
 */
#ifndef tvModes_h
#define tvModes_h

#include <string>

namespace tv
{
/// Whether two enumerators have the same value (for static_asserts of the public enums).
template <typename A, typename B>
constexpr bool SameValue(A a, B b)
{
  return static_cast<int>(a) == static_cast<int>(b);
}

namespace integration
{
/// How a ray segment (s_front, s_back, length) is integrated.
enum Mode : int
{
  Auto = 0,                 ///< the cheapest mode meeting the integration tolerance
  Constant = 1,             ///< colour and attenuation averaged at the segment's ends
  PreIntegrated = 2,        ///< Roettger et al. 2000 (s_f, s_b, l) table
  PartialPreIntegrated = 3, ///< Moreland & Angel 2004 psi table
  Exact = 4                 ///< split at every TF node, closed form per piece
};
constexpr int First = Auto;
constexpr int Last = Exact;

/// Whether class C's public enum (Constant, PreIntegrated, PartialPreIntegrated, Exact) has
/// these values (for a static_assert in C's source).
template <typename C>
constexpr bool Mirrors()
{
  return SameValue(C::Constant, Constant) && SameValue(C::PreIntegrated, PreIntegrated) &&
    SameValue(C::PartialPreIntegrated, PartialPreIntegrated) && SameValue(C::Exact, Exact);
}

/// Name of a mode, for messages and the benchmark ("Constant", "Exact", ...).
inline const char* ModeName(int mode)
{
  static const char* names[] = { "Auto", "Constant", "PreIntegrated", "PartialPreIntegrated",
    "Exact" };
  return mode >= First && mode <= Last ? names[mode] : "Unknown";
}
} // namespace integration

namespace iso
{
/// Most isovalues a volume property may hold (uniform arrays of this size in the shader).
constexpr int MaxSurfaces = 8;

/// What a renderer does with the property's isovalues (IsoSurfaceMode).
enum Modes
{
  Off = 0,        ///< ignore them: the volume alone (VTK's composite blend)
  WithVolume = 1, ///< the surfaces inside the volume
  Only = 2        ///< the surfaces without the volume
};

/// Whether class C's public enum (IsoSurfacesOff, IsoSurfacesWithVolume, IsoSurfacesOnly)
/// has these values (for a static_assert in C's source).
template <typename C>
constexpr bool Mirrors()
{
  return SameValue(C::IsoSurfacesOff, Off) && SameValue(C::IsoSurfacesWithVolume, WithVolume) &&
    SameValue(C::IsoSurfacesOnly, Only);
}
} // namespace iso

namespace blend
{
/// The values of vtkVolumeMapper::BlendModes that the tet methods implement (tvBlendModes.h).
enum Mode : int
{
  Composite = 0,
  Maximum = 1,
  Minimum = 2,
  Average = 3,
  Additive = 4
};

constexpr int NumberOfModes = 5;
} // namespace blend

namespace walk
{
/// How a ray-casting walk left a pixel (the status channel of the ray caster's state target).
enum Status : int
{
  Done = 0,      ///< finished: opaque, at the far plane or an opaque surface, or out of layers
  LeftMesh = 1,  ///< left the mesh through the boundary: the peel looks for a re-entry
  StepBound = 2, ///< hit the step bound (counted by the mapper, which falls back)
  Lost = 3,      ///< found no face to leave a (flat) tet through (counted with StepBound)
  Surface = 4    ///< finished at an opaque isosurface (t_exit is the surface's, and the state
                 ///< keeps its window depth for the depth pass)
};
} // namespace walk

/**
 * The `#define` block of the values above for GLSL: TV_INTEGRATION_<MODE>, TV_ISO_<MODE>,
 * TV_MAX_ISOSURFACES, TV_BLEND_<MODE> and TV_WALK_<STATUS>.
 */
inline std::string GLSLDefines()
{
  struct Define
  {
    const char* Name;
    int Value;
  };
  static const Define defines[] = {
    { "TV_INTEGRATION_CONSTANT", integration::Constant },
    { "TV_INTEGRATION_PREINTEGRATED", integration::PreIntegrated },
    { "TV_INTEGRATION_PARTIAL_PREINTEGRATED", integration::PartialPreIntegrated },
    { "TV_INTEGRATION_EXACT", integration::Exact },
    { "TV_ISO_OFF", iso::Off },
    { "TV_ISO_WITH_VOLUME", iso::WithVolume },
    { "TV_ISO_ONLY", iso::Only },
    { "TV_MAX_ISOSURFACES", iso::MaxSurfaces },
    { "TV_BLEND_COMPOSITE", blend::Composite },
    { "TV_BLEND_MAXIMUM", blend::Maximum },
    { "TV_BLEND_MINIMUM", blend::Minimum },
    { "TV_BLEND_AVERAGE", blend::Average },
    { "TV_BLEND_ADDITIVE", blend::Additive },
    { "TV_WALK_DONE", walk::Done },
    { "TV_WALK_LEFT_MESH", walk::LeftMesh },
    { "TV_WALK_STEP_BOUND", walk::StepBound },
    { "TV_WALK_LOST", walk::Lost },
    { "TV_WALK_SURFACE", walk::Surface },
  };
  std::string s;
  for (const Define& d : defines)
  {
    s += std::string("#define ") + d.Name + " " + std::to_string(d.Value) + "\n";
  }
  return s;
}
} // namespace tv

#endif
