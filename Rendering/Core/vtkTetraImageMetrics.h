// SPDX-License-Identifier: BSD-3-Clause
/**
 * @class   vtkTetraImageMetrics
 * @brief   the image error measures of the project's design (section 2)
 *
 * Between two premultiplied RGBA float images of the same size: the RMSE over
 * all pixels and channels, the largest absolute channel difference, the
 * fraction of pixels with any channel off by more than 1/255, and the number
 * of pixels of the tested image holding a NaN or an infinity (those pixels are
 * left out of the other three figures, which would otherwise be NaN).
 */
#ifndef vtkTetraImageMetrics_h
#define vtkTetraImageMetrics_h

#include "vtkObject.h"
#include "vtkTetraVolumeCoreModule.h" // for export macro

class vtkImageData;

class VTKTETRAVOLUMECORE_EXPORT vtkTetraImageMetrics : public vtkObject
{
public:
  static vtkTetraImageMetrics* New();
  vtkTypeMacro(vtkTetraImageMetrics, vtkObject);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  struct Result
  {
    double RMSE = 0.0;
    double MaxAbs = 0.0;
    double BadPixels = 0.0; // fraction in [0, 1]
    long long NaNPixels = 0;
    bool Valid = false; // false: sizes or component counts differ
  };

  /// Compare `test` against `reference`, both width*height*4 floats.
  static Result Compare(const float* test, const float* reference, long long pixels);

  /// The same on two vtkImageData with 4-component scalars of one size (any numeric type).
  static Result Compare(vtkImageData* test, vtkImageData* reference);

  /// Threshold of bad_pixels.
  static constexpr double BadPixelThreshold = 1.0 / 255.0;

protected:
  vtkTetraImageMetrics() = default;
  ~vtkTetraImageMetrics() override = default;

private:
  vtkTetraImageMetrics(const vtkTetraImageMetrics&) = delete;
  void operator=(const vtkTetraImageMetrics&) = delete;
};

#endif
