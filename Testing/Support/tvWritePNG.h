// SPDX-License-Identifier: BSD-3-Clause
// Test support: an RGBA float image (row 0 at the bottom) written as an 8-bit PNG.
#ifndef tvWritePNG_h
#define tvWritePNG_h

#include "vtkImageData.h"
#include "vtkNew.h"
#include "vtkPNGWriter.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

namespace tv
{
/// Writes the w x h premultiplied RGBA floats as an 8-bit RGBA PNG (each value clamped to [0, 1]).
inline void WritePNG(const std::string& file, int w, int h, const std::vector<float>& rgba)
{
  vtkNew<vtkImageData> img;
  img->SetDimensions(w, h, 1);
  img->AllocateScalars(VTK_UNSIGNED_CHAR, 4);
  auto* p = static_cast<unsigned char*>(img->GetScalarPointer());
  for (size_t i = 0; i < rgba.size(); ++i)
  {
    p[i] = static_cast<unsigned char>(std::lround(std::clamp(rgba[i], 0.0f, 1.0f) * 255.0f));
  }
  vtkNew<vtkPNGWriter> writer;
  writer->SetFileName(file.c_str());
  writer->SetInputData(img);
  writer->Write();
}
}

#endif
