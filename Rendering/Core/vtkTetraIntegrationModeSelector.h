// SPDX-License-Identifier: BSD-3-Clause
/**
 * @class   vtkTetraIntegrationModeSelector
 * @brief   picks the cheapest integration mode whose estimated image error meets a tolerance
 *
 * The GPU mappers integrate a ray segment (s_f, s_b, l) in one of four modes
 * (tv::integration::Mode of tvModes.h, same values here): Constant
 * (colour and attenuation averaged at the ends, closed form), PreIntegrated
 * (Roettger, Kraus & Ertl 2000: vtkPreIntegrationTable), PartialPreIntegrated
 * (Moreland & Angel 2004: vtkPartialPreIntegrationTable) and Exact (split at
 * every node, closed form per piece). This class estimates, for the current
 * transfer function and mesh, each mode's worst image error in premultiplied
 * RGBA units (vtkTetraImageMetrics' max_abs) and returns the first mode, in
 * cost order, whose estimate is <= Tolerance.
 *
 * Cost order (per fragment, and per transfer-function edit):
 * 1. Constant: two TF evaluations and one exp; no table, nothing on a TF edit.
 * 2. PreIntegrated: one trilinear 3D-texture fetch per segment, the cheapest
 *    per fragment with Constant, but every TF edit rebuilds and re-uploads the
 *    (s_f, s_b, l) table (seconds for a TF with many nodes). It is a candidate
 *    only while the rebuild's work, entries x mean pieces per entry (the
 *    expected number of TF nodes between two scalars, + 1), is <=
 *    MaxTableBuildWork piece integrations (default 2^21, about 0.15 s on two
 *    cores here; a count, not a timing, so that the choice does not depend on
 *    the machine's load); otherwise it is skipped (its estimate stays -1,
 *    GetSkipReason says why). GetPredictedTableBuildSeconds converts the work
 *    with the seconds per piece the estimate's own exact integrations took.
 * 3. PartialPreIntegrated: the Exact loop over the TF nodes a segment crosses,
 *    with one 2D psi fetch per piece instead of the quadrature; nothing to
 *    rebuild on a TF edit (the psi table is TF independent).
 * 4. Exact: the node loop with the psi quadrature. Estimate 0 (it is the
 *    reference's integration, up to float rounding on the GPU), so it is the
 *    fallback that always meets the tolerance.
 * A TF constant over the data range gives Constant with estimate 0 (every
 * mode is exact there), whatever the tolerance.
 *
 * The estimate, steps:
 * 1. Sample: every k-th tet (k = tets / NumberOfSampleTets, deterministic);
 *    tets with a NaN scalar are skipped. For each one, the scalar values
 *    V = {s_min, s_max, up to 3 TF nodes inside (s_min, s_max)} and the length
 *    L = the tet's longest edge (no segment inside the tet is longer). The
 *    segments are every ordered pair (s_f, s_b) of V with s_f != s_b (s_min ->
 *    s_max is the segment along the gradient), at lengths L and L / 4, plus
 *    (s_min, s_min, L) for cell scalars.
 * 2. Per segment k and mode: the exact result (IntegrateSegment's split at the
 *    nodes, closed form per piece) and the mode's CPU mirror of its shader
 *    (IntegrateSegmentConstant, vtkPreIntegrationTable::Lookup on a table
 *    built as the GPU's is, vtkPartialPreIntegrationTable::IntegrateSegment).
 *    e_k = max over colour channels |dC_k| + |d alpha_k|, alpha_k the exact
 *    opacity. GetSegmentError(mode) is the largest e_k.
 * 3. From segments to a ray: replace the mode's segments of a ray by exact
 *    ones one at a time, front to back (a telescoping sum, exact, no
 *    linearisation): the pixel changes by at most sum_k T_k e_k, T_k the
 *    exact transmittance in front of segment k. Split the segments at
 *    an opacity a0: those with alpha_k >= a0 add at most rho(a0) sum T_k
 *    alpha_k <= rho(a0) (rho = max e_k / alpha_k: front-to-back compositing
 *    sums T_k alpha_k to the pixel's opacity <= 1), the others at most
 *    N e_small(a0) with N the segments a ray meets. The estimate is the
 *    smallest of rho(a0) + N e_small(a0) over a0 in {0, 1e-6, ..., 1e-1, inf},
 *    capped at 1 (no image difference exceeds 1).
 *    N = 6 nt^(1/3) for nt tets: a ray along the diagonal of a k^3 grid of
 *    hexes (6 tets each) meets about 6k = 3.3 nt^(1/3) tets; twice that for
 *    graded meshes and the layers of a non-convex one. (A bound from the tets'
 *    mean chords 4V/S was tried: on bluntfin's thin tets it gave N = 25,550.)
 *
 * What it bounds and what it does not: step 3 is a true bound of a ray's
 * error given per-segment bounds; the per-segment values of step 2 are the
 * maxima over a sample (tets, end values, two lengths), not over every
 * segment of every tet, so a segment elsewhere may be worse (the tests check
 * that random chords of the mesh stay below them on the test scenes); N is an
 * estimate; the GPU's float arithmetic and its texture filtering (8-bit
 * interpolation weights on some GPUs) are not modelled, so a tolerance below
 * the GPU's own rounding (Exact's max_abs is ~1e-6 to 1e-5 on llvmpipe) is met
 * by no mode: Exact is returned with estimate 0. The measured image
 * errors are far below the estimates on the project's scenes (see the tests).
 */
#ifndef vtkTetraIntegrationModeSelector_h
#define vtkTetraIntegrationModeSelector_h

#include "vtkNew.h"
#include "vtkObject.h"
#include "vtkTetraVolumeCoreModule.h" // for export macro

#include <string>

class vtkPreIntegrationTable;
class vtkTetraMesh;
class vtkTetraTransferFunction;

class VTKTETRAVOLUMECORE_EXPORT vtkTetraIntegrationModeSelector : public vtkObject
{
public:
  static vtkTetraIntegrationModeSelector* New();
  vtkTypeMacro(vtkTetraIntegrationModeSelector, vtkObject);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// The modes (the values of tv::integration::Mode, tvModes.h).
  enum Modes
  {
    Constant = 1,
    PreIntegrated = 2,
    PartialPreIntegrated = 3,
    Exact = 4
  };

  ///@{
  /// Largest acceptable image error (premultiplied RGBA, max over pixels and channels).
  vtkSetClampMacro(Tolerance, double, 0.0, 1.0);
  vtkGetMacro(Tolerance, double);
  ///@}

  ///@{
  /// How many tets the estimate samples (default 4096).
  vtkSetClampMacro(NumberOfSampleTets, int, 1, 1 << 24);
  vtkGetMacro(NumberOfSampleTets, int);
  ///@}

  ///@{
  /// Most pre-integration table work (piece integrations) for PreIntegrated to be a
  /// candidate (default 2^21: a TF edit stays near interactive).
  vtkSetClampMacro(MaxTableBuildWork, double, 0.0, 1e15);
  vtkGetMacro(MaxTableBuildWork, double);
  ///@}

  /**
   * Estimate and pick for this mesh and transfer function (built). Modes are
   * estimated in cost order and the first whose estimate <= Tolerance is
   * returned (Exact when none). With `all` every mode is estimated (the
   * tests and the README's figures). Returns Exact, with an error, on an
   * empty mesh or TF.
   */
  int Select(vtkTetraMesh* mesh, vtkTetraTransferFunction* tf, bool all = false);

  /// The image error estimate of a mode from the last Select (-1: not estimated).
  double GetEstimatedError(int mode) const;
  /// The largest sampled per-segment error e_k of a mode (-1: not estimated).
  double GetSegmentError(int mode) const;
  /// Why a mode was not estimated (empty when it was, or was not needed).
  std::string GetSkipReason(int mode) const;

  ///@{
  /// What the last Select found: the mode, segments sampled, N (segments per ray),
  /// the table rebuild's work and predicted seconds, and the wall time of the estimate.
  vtkGetMacro(SelectedMode, int);
  vtkGetMacro(NumberOfSegments, long long);
  vtkGetMacro(SegmentsPerRay, double);
  vtkGetMacro(TableBuildWork, double);
  vtkGetMacro(PredictedTableBuildSeconds, double);
  vtkGetMacro(LastEstimateSeconds, double);
  ///@}

  /// How many times Select has estimated (callers that cache can be checked with it).
  vtkGetMacro(NumberOfEstimates, int);

  /// The pre-integration table the PreIntegrated estimate used (GPU resolution).
  vtkPreIntegrationTable* GetPreIntegrationTable() const { return this->Table; }

protected:
  vtkTetraIntegrationModeSelector();
  ~vtkTetraIntegrationModeSelector() override;

  double Tolerance = 0.0;
  int NumberOfSampleTets = 4096;
  double MaxTableBuildWork = 2097152.0;
  double TableBuildWork = 0.0;
  int SelectedMode = Exact;
  long long NumberOfSegments = 0;
  double SegmentsPerRay = 0.0;
  double PredictedTableBuildSeconds = 0.0;
  double LastEstimateSeconds = 0.0;
  int NumberOfEstimates = 0;
  double Estimates[5] = { -1, -1, -1, -1, -1 };
  double SegmentErrors[5] = { -1, -1, -1, -1, -1 };
  std::string SkipReasons[5];
  vtkNew<vtkPreIntegrationTable> Table;

  /// Select's steps: clear the last estimate; predict the (s_f, s_b, l) table's rebuild and
  /// build it (false, with the skip reason, when it is over MaxTableBuildWork or fails).
  void ResetEstimates();
  bool PrepareTable(
    vtkTetraTransferFunction* tf, const double range[2], double maxLength, double secondsPerPiece);

private:
  vtkTetraIntegrationModeSelector(const vtkTetraIntegrationModeSelector&) = delete;
  void operator=(const vtkTetraIntegrationModeSelector&) = delete;
};

#endif
