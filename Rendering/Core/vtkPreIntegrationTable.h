// SPDX-License-Identifier: BSD-3-Clause
/**
 * @class   vtkPreIntegrationTable
 * @brief   Roettger, Kraus & Ertl's pre-integration table (s_f, s_b, l) -> RGBA
 *
 * "Hardware-accelerated volume and isosurface rendering based on cell
 * projection" (Roettger, Kraus, Ertl, IEEE Visualization 2000): for a ray
 * segment inside a tetrahedron the scalar goes linearly from s_f to s_b over a
 * length l, so the segment's premultiplied colour and opacity depend on those
 * three numbers only and can be tabulated once per transfer function.
 *
 * Steps:
 * 1. Resolution (unless set): the scalar axes resolve the transfer function's
 *    narrowest node interval over the scalar range (two samples per interval,
 *    32..256 samples); the length axis covers [0, MaxLength] (the mesh's
 *    longest edge: no segment inside a tet is longer) with samples spaced so
 *    that the optical depth grows by at most 1/4 between two of them
 *    (16..128). The total is capped at MaxEntries (the length axis shrinks
 *    first, then the scalar axes).
 * 2. Every entry is the exact integral (vtkTetraTransferFunction::
 *    IntegrateSegment: split at the nodes, closed form per piece). The build
 *    walks the (s_f, s_b) pairs in parallel (vtkSMPTools); for each pair the
 *    node crossings are found once and reused for every length (the pieces
 *    of a segment of length l are the pieces of the unit segment scaled by
 *    l), which is what makes it faster than calling IntegrateSegment per
 *    entry; a segment stops once its opacity exceeds 1 - 1e-12. Lum,
 *    Wilson & Ma (2004) build the length slices by compositing shorter
 *    segments, T(l1 + l2) = T(l1) T(l2); that is exact only where s is
 *    constant (s_f = s_b), where the closed form is as cheap, so it is not
 *    used: every entry stays exact.
 * 3. Update() rebuilds only when the transfer function (its MTime), the
 *    scalar range, the longest edge or the resolution changed.
 *
 * Lookup() is the trilinear interpolation the GPU's sampler3D does (texel
 * centres at the grid points), so the CPU and the shaders agree on the
 * table's error; its size is the table's only error source (the entries
 * themselves are exact to double rounding, stored in float).
 */
#ifndef vtkPreIntegrationTable_h
#define vtkPreIntegrationTable_h

#include "vtkObject.h"
#include "vtkTetraVolumeCoreModule.h" // for export macro

#include <vector>

class vtkTetraTransferFunction;

class VTKTETRAVOLUMECORE_EXPORT vtkPreIntegrationTable : public vtkObject
{
public:
  static vtkPreIntegrationTable* New();
  vtkTypeMacro(vtkPreIntegrationTable, vtkObject);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /// Samples along s_f and s_b (both) and along l; 0 = chosen from the TF (default).
  vtkSetClampMacro(ScalarResolution, int, 0, 1024);
  vtkGetMacro(ScalarResolution, int);
  vtkSetClampMacro(LengthResolution, int, 0, 1024);
  vtkGetMacro(LengthResolution, int);
  ///@}

  ///@{
  /// Largest number of entries of an automatically sized table (default 2^21: 32 MiB as RGBA32F).
  vtkSetClampMacro(MaxEntries, long long, 8, 1LL << 28);
  vtkGetMacro(MaxEntries, long long);
  ///@}

  /**
   * Build the table for `tf` over `scalarRange`, segments up to `maxLength`,
   * unless it is already built for the same inputs. Returns false (with an
   * error) for an empty TF or a non-positive length; `rebuilt` tells whether
   * work was done.
   */
  bool Update(vtkTetraTransferFunction* tf, const double scalarRange[2], double maxLength,
    bool* rebuilt = nullptr);

  /// The resolution Update would choose for these inputs (ns along each scalar, nl along l).
  void ChooseResolution(const vtkTetraTransferFunction* tf, const double scalarRange[2],
    double maxLength, int& ns, int& nl) const;

  ///@{
  /// The table: RGBA floats, index ((k * ns + j) * ns + i) for s_f sample i, s_b sample j, l sample
  /// k.
  const std::vector<float>& GetTable() const { return this->Table; }
  int GetNumberOfScalarSamples() const { return this->NS; }
  int GetNumberOfLengthSamples() const { return this->NL; }
  const double* GetScalarRange() const { return this->Range; }
  double GetMaxLength() const { return this->Length; }
  ///@}

  /// Trilinear lookup as the GPU samples the table; a segment longer than MaxLength
  /// is split into equal parts (exact for a linear scalar) and composited.
  void Lookup(double sf, double sb, double length, double rgba[4]) const;

  ///@{
  /// Wall time of the last build in seconds, and how many builds were done.
  vtkGetMacro(LastBuildSeconds, double);
  vtkGetMacro(NumberOfBuilds, int);
  ///@}

protected:
  vtkPreIntegrationTable();
  ~vtkPreIntegrationTable() override;

  void Build(const vtkTetraTransferFunction* tf, int ns, int nl);
  void LookupOne(double sf, double sb, double length, double rgba[4]) const;

  int ScalarResolution = 0;
  int LengthResolution = 0;
  long long MaxEntries = 1LL << 21;
  std::vector<float> Table;
  int NS = 0;
  int NL = 0;
  double Range[2] = { 0.0, 1.0 };
  double Length = 1.0;
  vtkMTimeType BuiltTFTime = 0;
  const vtkTetraTransferFunction* BuiltTF = nullptr;
  double LastBuildSeconds = 0.0;
  int NumberOfBuilds = 0;

private:
  vtkPreIntegrationTable(const vtkPreIntegrationTable&) = delete;
  void operator=(const vtkPreIntegrationTable&) = delete;
};

#endif
