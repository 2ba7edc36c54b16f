// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file  tvBenchRun.h
 * @brief The measuring harness of tetra-bench: one method on one scene, in this
 *        process, to one JSON result with every field of docs/design.md section 6.
 *
 * Timing (docs/design.md section 2): first_frame_ms = the method's Setup plus its first
 * frame (pose 0), uploads and tables included; then views 0 and 1 are read
 * back for accuracy; one warm-up frame; then `frames` frames over the camera
 * path, ms_per_frame = their median; tets_per_s = tets / (ms_per_frame / 1000);
 * tf_change_ms = the mean of two frames each right after a TF edit (a nudge of
 * one opacity node, then its undo).
 *
 * Accuracy against the reference's images of views 0 and 1: rmse, max_abs and
 * bad_pixels are the WORST of the two views (the larger value), nan_pixels the
 * sum over both; the per-view figures are in "views".
 *
 * Memory: a method's own figures where it knows what it allocates; otherwise
 * host_bytes_per_tet is the resident-set growth over Setup + first frame (on
 * llvmpipe that includes the driver's "GPU" buffers, which live in host
 * memory) and bytes_per_tet is null with the reason in "bytes_per_tet_note".
 */
#ifndef tvBenchRun_h
#define tvBenchRun_h

#include "tvScenes.h"

#include "vtkSmartPointer.h"

#include "tvJson.h"

#include <string>

class vtkRenderWindow;
class vtkTetraMesh;

namespace tv
{

struct BenchOptions
{
  int Width = 512, Height = 512;
  int Frames = 8;
  std::string ImagesDir; // when set: pose 0 of each method as <dir>/<scene>-<method>.png
  bool Progress = true;  // progress lines on stderr
  /// Only views 0 and 1 and their accuracy (no warm-up, timed path or TF change): for tests.
  bool AccuracyOnly = false;
};

/// Build the mesh model of a scene (the tets every method renders).
bool BuildSceneMesh(const Scene& scene, vtkTetraMesh* mesh, std::string& error);

/// A result with every field of the design present (figures null) and `status`.
nlohmann::json EmptyResult(
  const std::string& method, const std::string& status, const std::string& reason = std::string());

/// The list of the design's result fields (for checks).
const std::vector<std::string>& ResultFields();

/**
 * Run `method` on `scene` in this process. `machine` (if not null) receives
 * gl_renderer, gl_version and cpus. Never throws; failures come back as a
 * result with status "error" or "unsupported" and a reason.
 */
nlohmann::json RunMethodOnScene(const Scene& scene, vtkTetraMesh* mesh, const std::string& method,
  const BenchOptions& options, nlohmann::json* machine = nullptr);

/// The window backend this harness was compiled for: "x" (GLX, offscreen; Xvfb here),
/// "osmesa" (compiled with TV_OSMESA into tetra-bench-osmesa: no X server) or "egl"
/// (compiled with TV_EGL into tetra-bench-egl: no X server, the GPU through EGL).
const char* BenchBackend();

/**
 * A w x h render window of the backend: an offscreen vtkRenderWindow (GLX), under
 * TV_OSMESA tvMakeOSMesaWindow's, under TV_EGL tvMakeEGLWindow's; nullptr with `error` when none
 * can be made.
 */
vtkSmartPointer<vtkRenderWindow> MakeBenchWindow(int w, int h, std::string& error);

/// gl_vendor, gl_renderer, gl_version, cpus and backend of a window whose context exists.
void DescribeWindow(vtkRenderWindow* window, nlohmann::json& machine);

/// Make a small window of the backend and describe its GL (DescribeWindow's fields; under
/// TV_EGL also "context": how the EGL context was made). False with `error` when no context.
bool GLInfo(nlohmann::json& info, std::string& error);

/// Write a premultiplied RGBA float image as an 8-bit PNG over a dark background.
bool WriteCompositedPNG(const std::vector<float>& rgba, int w, int h, const std::string& file);

/// The speed/accuracy chart of a tetra-bench JSON document (see tvBenchChart.cxx).
bool WriteChart(const nlohmann::json& doc, const std::string& file, std::string& error);

} // namespace tv

#endif
