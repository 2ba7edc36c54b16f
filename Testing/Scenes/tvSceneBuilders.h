// SPDX-License-Identifier: BSD-3-Clause
// The builders behind the scene table of tvScenes.cxx; one function per scene, grouped by file.
#ifndef tvSceneBuilders_h
#define tvSceneBuilders_h

#include "tvScenes.h"

class vtkPiecewiseFunction;

namespace tv
{
// tvScenes.cxx: grids and the PLOT3D data sets.
bool BuildGrid16(Scene&, std::string&);
bool BuildGrid32(Scene&, std::string&);
bool BuildGrid64(Scene&, std::string&);
bool BuildBig(Scene&, std::string&);
bool BuildBig10M(Scene&, std::string&);
bool BuildBluntFin(Scene&, std::string&);
bool BuildLoxPost(Scene&, std::string&);
bool BuildCombustion(Scene&, std::string&);
// tvSceneTorus.cxx: TetGen meshes.
bool BuildTorus(Scene&, std::string&);
// tvSceneTFVariants.cxx: the base scenes with 10- and 255-segment transfer functions.
bool BuildBluntFinTF10(Scene&, std::string&);
bool BuildBluntFinTF255(Scene&, std::string&);
bool BuildLoxPostTF10(Scene&, std::string&);
bool BuildLoxPostTF255(Scene&, std::string&);
// tvSceneBlendVariants.cxx: the base scenes in a fixed blend mode.
bool BuildBluntFinMIP(Scene&, std::string&);
bool BuildLoxPostMIP(Scene&, std::string&);
bool BuildTorusClip(Scene&, std::string&);
/// Frame the built scene (FrameScene) and give it the TF recipe's property when it has none.
bool EnsureRecipeProperty(Scene& s, std::string& error);
// tvSceneIsoVariants.cxx: the base scenes with isosurfaces (Scene::IsoSurfaceMode), whose
// isovalues AddIsoSurfaces puts in the scene's property once MakeScene has made it.
bool AddIsoSurfaces(Scene&, std::string&);
bool BuildGrid16Iso(Scene&, std::string&);
bool BuildBluntFinIso(Scene&, std::string&);
bool BuildTorusIso(Scene&, std::string&);
// tvSceneShadeVariants.cxx: the base scenes shaded (Scene::Shading).
bool BuildLoxPostShade(Scene&, std::string&);
bool BuildTorusShade(Scene&, std::string&);
/// The scene's Shading on its property (Ambient 0.3, Diffuse 0.7, Specular 0.4, power 16).
void ApplySceneShading(Scene&);
// tvSceneStability.cxx: the adversarial scenes of the stability suite.
bool BuildCyclic(Scene&, std::string&);
bool BuildDisjoint(Scene&, std::string&);
bool BuildCavity(Scene&, std::string&);
bool BuildSlivers(Scene&, std::string&);
bool BuildScales(Scene&, std::string&);
bool BuildInside(Scene&, std::string&);
bool BuildGrazing(Scene&, std::string&);
bool BuildStepTF(Scene&, std::string&);
bool BuildOpaque(Scene&, std::string&);
bool BuildThin(Scene&, std::string&);
bool BuildMixed(Scene&, std::string&);
bool BuildNaNScalars(Scene&, std::string&);
// The blue-yellow-red colour ramp over [lo, hi] with the opacity `pwf` (linear interpolation).
vtkSmartPointer<vtkVolumeProperty> RampProperty(
  vtkPiecewiseFunction* pwf, double lo, double hi, double unit);
// tvSceneDeformed.cxx: deformed FEA meshes (folded hexahedra, a crumpled shell, many layers).
bool BuildTangled(Scene&, std::string&);
bool BuildCrumpled(Scene&, std::string&);
bool BuildLayers100(Scene&, std::string&);
}

#endif
