// SPDX-License-Identifier: BSD-3-Clause
/**
 * @class   vtkTetraTransferFunction
 * @brief   the piecewise-linear colour and attenuation of a vtkVolumeProperty
 *
 * One place where a volume property's vtkColorTransferFunction and
 * vtkPiecewiseFunction are turned into the function every method integrates
 * (the optical model of the project's design, section 1):
 *
 * - colour c(s) (RGB) and attenuation tau(s) = opacity(s) / unit distance;
 * - both linear between nodes: the union of the colour and opacity nodes when
 *   both functions are piecewise linear in RGB (midpoint 0.5, sharpness 0,
 *   RGB colour space), otherwise a fine uniform sampling (1024 samples over
 *   the scalar range), the same for every method;
 * - constant beyond the first and last node when the function clamps, zero
 *   otherwise; NaN scalars are fully transparent.
 *
 * It integrates a ray segment whose scalar goes linearly from s_f to s_b over
 * a length L exactly (IntegrateSegment): the segment is split at every node it
 * crosses and each piece is integrated with tvSegmentIntegration.h. The GPU
 * mappers upload the node list (GetNodes) for their Exact mode and build their
 * tables from IntegrateSegment.
 */
#ifndef vtkTetraTransferFunction_h
#define vtkTetraTransferFunction_h

#include "vtkObject.h"
#include "vtkTetraVolumeCoreModule.h" // for export macro

#include <vector>

class vtkColorTransferFunction;
class vtkPiecewiseFunction;
class vtkVolumeProperty;

class VTKTETRAVOLUMECORE_EXPORT vtkTetraTransferFunction : public vtkObject
{
public:
  static vtkTetraTransferFunction* New();
  vtkTypeMacro(vtkTetraTransferFunction, vtkObject);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// Number of uniform samples used for functions that are not piecewise linear (the
  /// functions' own nodes inside the range are added to them).
  static constexpr int FineSamples = 1024;

  /**
   * Build from component 0 of a volume property, with the data's scalar range
   * (used only when the functions must be sampled). Returns false, with an
   * error, when the property has no usable functions or unit distance <= 0.
   */
  bool Build(vtkVolumeProperty* property, const double scalarRange[2]);
  bool Build(vtkColorTransferFunction* color, vtkPiecewiseFunction* opacity, double unitDistance,
    const double scalarRange[2]);

  /// True when the last Build copied the functions' nodes (no resampling).
  vtkGetMacro(PiecewiseLinear, bool);

  ///@{
  /// The nodes: scalar, RGB and attenuation (opacity / unit distance).
  int GetNumberOfNodes() const { return static_cast<int>(this->S.size()); }
  const std::vector<double>& GetNodeScalars() const { return this->S; }
  const std::vector<double>& GetNodeColors() const { return this->RGB; } // 3 per node
  const std::vector<double>& GetNodeAttenuations() const { return this->Tau; }
  ///@}

  ///@{
  /// Whether the functions hold their end values beyond the first and last node.
  bool GetClampLow() const { return this->ClampLow; }
  bool GetClampHigh() const { return this->ClampHigh; }
  ///@}

  /// Colour and attenuation at s (NaN: zero).
  void Evaluate(double s, double rgb[3], double& tau) const;

  /// Largest attenuation over [smin, smax] (nodes inside and both ends).
  double MaxAttenuation(double smin, double smax) const;

  /// True when colour and attenuation are the same over [smin, smax].
  bool IsConstantOver(double smin, double smax) const;

  /**
   * Premultiplied RGBA of a segment of length L whose scalar goes linearly
   * from sf (front) to sb (back), split exactly at the nodes it crosses.
   */
  void IntegrateSegment(double sf, double sb, double length, double rgba[4]) const;

  /// The same with colour and attenuation averaged over the segment's ends (no split).
  void IntegrateSegmentConstant(double sf, double sb, double length, double rgba[4]) const;

  /// The MTime of the functions and property of the last Build (rebuild test).
  vtkMTimeType GetSourceMTime() const { return this->SourceMTime; }

protected:
  vtkTetraTransferFunction();
  ~vtkTetraTransferFunction() override;

  int FindInterval(double s) const; // last node index with S[i] <= s, -1 before the first

  std::vector<double> S;
  std::vector<double> RGB;
  std::vector<double> Tau;
  bool PiecewiseLinear = true;
  bool ClampLow = true;
  bool ClampHigh = true;
  vtkMTimeType SourceMTime = 0;

private:
  vtkTetraTransferFunction(const vtkTetraTransferFunction&) = delete;
  void operator=(const vtkTetraTransferFunction&) = delete;
};

#endif
