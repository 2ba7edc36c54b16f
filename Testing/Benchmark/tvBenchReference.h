// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file  tvBenchReference.h
 * @brief The exact reference's images of a scene (poses 0 and 1), rendered with
 *        vtkTetraReferenceRenderer and cached in build/cache/reference.
 *
 * Accuracy is taken on the first two views of a scene's camera path (docs/design.md
 * section 2), so the reference renders only those. Its images are cached
 * under a key that hashes everything the image depends on: the scene's name,
 * the mesh (points, tets, scalars), the array, the image size, both poses, the
 * colour and opacity nodes and the unit distance, and a version tag of the
 * cache format. Delete build/cache/reference after changing the reference
 * renderer itself (its code is not part of the key).
 */
#ifndef tvBenchReference_h
#define tvBenchReference_h

#include "tvScenes.h"

#include <string>
#include <vector>

class vtkTetraMesh;

namespace tv
{

struct ReferenceImages
{
  std::vector<float> Image[2];   // poses 0 and 1: w*h*4 premultiplied floats, row 0 bottom
  double RenderMs[2] = { 0, 0 }; // wall time of each render (pose 0 first: includes setup)
  double TFChangeMs = -1;        // a pose-1 render right after a TF edit (-1: not measured)
  double HostBytesPerTet = -1;   // resident-set growth over the first render / tets
  long long BrokenWalks = 0;
  bool FromCache = false;
  std::string Key;
};

/// The cache key of a scene's reference images at w x h.
std::string ReferenceCacheKey(const Scene& scene, vtkTetraMesh* mesh, int w, int h);

/// Reference images of poses 0 and 1, from the cache or rendered (and then cached).
/// `progress` prints a line on stderr per rendered pose.
bool GetReferenceImages(const Scene& scene, vtkTetraMesh* mesh, int w, int h, ReferenceImages& out,
  std::string& error, bool progress = true);

/// Resident set size of this process in bytes (Linux /proc/self/statm; 0 if unknown).
double ResidentBytes();

} // namespace tv

#endif
