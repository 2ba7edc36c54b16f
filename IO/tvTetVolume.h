// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file  tvTetVolume.h
 * @brief Six times the signed volume of a tetrahedron, for the orientation checks of the
 *        IO filters (private).
 */
#ifndef tvTetVolume_h
#define tvTetVolume_h

#include "vtkPoints.h"

namespace tv
{
/// Six times the signed volume of the tet (v0, v1, v2, v3) of `pts`: positive when v3 lies on
/// the side of the face (v0, v1, v2) that its right-handed normal points to.
inline double TetVolume6(vtkPoints* pts, const vtkIdType v[4])
{
  double p[4][3];
  for (int k = 0; k < 4; ++k)
  {
    pts->GetPoint(v[k], p[k]);
  }
  double a[3], b[3], c[3];
  for (int i = 0; i < 3; ++i)
  {
    a[i] = p[1][i] - p[0][i];
    b[i] = p[2][i] - p[0][i];
    c[i] = p[3][i] - p[0][i];
  }
  return a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) +
    a[2] * (b[0] * c[1] - b[1] * c[0]);
}
}

#endif
