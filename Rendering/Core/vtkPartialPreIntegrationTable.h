// SPDX-License-Identifier: BSD-3-Clause
/**
 * @class   vtkPartialPreIntegrationTable
 * @brief   Moreland & Angel's transfer-function-independent psi(gamma_f, gamma_b) table
 *
 * "A Fast High Accuracy Volume Renderer for Unstructured Data" (Moreland &
 * Angel, VolVis 2004). On a ray piece over which colour c and attenuation tau
 * are linear (between two transfer-function nodes), with optical depths
 * D_f = tau_f l and D_b = tau_b l,
 *
 *   I = I0 zeta + C_b (psi - zeta) + C_f (1 - psi),   zeta = exp(-(D_f + D_b) / 2),
 *
 * where only psi(D_f, D_b) = int_0^1 exp(-(D_f u + (D_b - D_f) u^2 / 2)) du
 * needs a table. D in [0, inf) is mapped to gamma = D / (1 + D) in [0, 1], so
 * one 2D table (Resolution^2 floats, psi = 0 on gamma = 1) serves every
 * transfer function and every mesh.
 *
 * Steps:
 * 1. The table is built once per process, on first use, from tv::Psi
 *    (Gauss-Legendre quadrature to double rounding), in parallel
 *    (vtkSMPTools), inside a function-local static (thread-safe
 *    initialisation, no mutable static state); GetSharedTable() returns it.
 * 2. Psi(D_f, D_b) is the bilinear lookup the GPU's sampler2D does (texel
 *    centres at the grid points gamma = i / (Resolution - 1)).
 * 3. IntegrateSegment splits a segment at every transfer-function node it
 *    crosses (as vtkTetraTransferFunction::IntegrateSegment does) and
 *    integrates each piece with the formula above and the tabulated psi, so
 *    its only error is the table's interpolation of psi.
 *
 * The instance holds no data; New() exists for PrintSelf and wrapping.
 */
#ifndef vtkPartialPreIntegrationTable_h
#define vtkPartialPreIntegrationTable_h

#include "vtkObject.h"
#include "vtkTetraVolumeCoreModule.h" // for export macro

class vtkTetraTransferFunction;

class VTKTETRAVOLUMECORE_EXPORT vtkPartialPreIntegrationTable : public vtkObject
{
public:
  static vtkPartialPreIntegrationTable* New();
  vtkTypeMacro(vtkPartialPreIntegrationTable, vtkObject);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// Samples along each gamma axis.
  static constexpr int Resolution = 512;

  /// The shared table: Resolution^2 floats, index j * Resolution + i for gamma_f = i / (R - 1),
  /// gamma_b = j / (R - 1). Built on the first call (thread-safe), then constant.
  static const float* GetSharedTable();

  /// Seconds the shared table took to build (builds it if needed).
  static double GetBuildSeconds();

  /// gamma = D / (1 + D) (D < 0 and NaN give 0, infinity gives 1).
  static double Gamma(double D);

  /// psi(D_f, D_b) from the table (bilinear, as the GPU samples it).
  static double Psi(double Df, double Db);

  /// One linear piece: premultiplied RGBA with the tabulated psi.
  static void IntegratePiece(const double cf[3], const double cb[3], double tauf, double taub,
    double length, double rgba[4]);

  /// A segment s_f -> s_b of length L, split at the TF's nodes, each piece through the table.
  static void IntegrateSegment(
    const vtkTetraTransferFunction& tf, double sf, double sb, double length, double rgba[4]);

protected:
  vtkPartialPreIntegrationTable() = default;
  ~vtkPartialPreIntegrationTable() override = default;

private:
  vtkPartialPreIntegrationTable(const vtkPartialPreIntegrationTable&) = delete;
  void operator=(const vtkPartialPreIntegrationTable&) = delete;
};

#endif
