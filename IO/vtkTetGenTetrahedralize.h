// SPDX-License-Identifier: BSD-3-Clause
/**
 * @class   vtkTetGenTetrahedralize
 * @brief   quality tetrahedral mesh of a closed surface, or Delaunay tetrahedra of a point set, by
 * TetGen
 *
 * A filter over TetGen 1.5 (libtet; H. Si, "TetGen, a Delaunay-based quality
 * tetrahedral mesh generator", ACM TOMS 41(2), 2015): constrained Delaunay
 * tetrahedralization of a piecewise linear complex, then Delaunay refinement
 * (Shewchuk's radius-edge ratio bound, -q) under a volume bound (-a).
 *
 * - Input a vtkPolyData with polygons: a closed surface. Steps: (1) the
 *   surface is checked first: finite coordinates, no triangle strips, every
 *   edge shared by exactly two polygons (an open edge or a non-manifold edge
 *   is an error naming the edge, its two point ids and a polygon using it);
 *   (2) the points used by the polygons and the polygons (as TetGen facets)
 *   are handed to TetGen with the switches `pzQ` plus QualityRatio (-q, with
 *   MinDihedralAngle), MaxVolume (-a) and ExtraSwitches; (3) the volume it
 *   encloses is meshed. A self-intersecting surface is detected by TetGen;
 *   its failure (libtet throws an int from terminatetetgen) is caught and
 *   reported as an error with TetGen's own message. TetGen runs in a child
 *   process (Isolate), so its assertions (a flat point set trips one) and
 *   memory errors are errors too, and a run past TimeLimit is stopped.
 *   TetGen's console output is captured, not printed (GetTetGenOutput()).
 * - Input any other vtkPointSet (or a vtkPolyData with no polygons): the
 *   Delaunay tetrahedralization of its points (switches `zQ` plus the
 *   same options; with QualityRatio > 0 the convex hull is refined).
 *
 * Output: a vtkUnstructuredGrid of positively oriented VTK_TETRA cells (the
 * input points first, then TetGen's Steiner points), with cell data "region"
 * when ExtraSwitches contains A (region attributes). Point data of the input
 * is not interpolated.
 */
#ifndef vtkTetGenTetrahedralize_h
#define vtkTetGenTetrahedralize_h

#include "vtkTetraVolumeIOModule.h" // for export macro
#include "vtkUnstructuredGridAlgorithm.h"

#include <string> // for std::string

class VTKTETRAVOLUMEIO_EXPORT vtkTetGenTetrahedralize : public vtkUnstructuredGridAlgorithm
{
public:
  static vtkTetGenTetrahedralize* New();
  vtkTypeMacro(vtkTetGenTetrahedralize, vtkUnstructuredGridAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// Radius-edge ratio bound (-q); 0 turns quality refinement off. Default 2 (TetGen's is 2).
  vtkSetClampMacro(QualityRatio, double, 0.0, 1e6);
  vtkGetMacro(QualityRatio, double);

  /// Minimum dihedral angle in degrees for -q (the "/d" part); 0 keeps TetGen's default.
  vtkSetClampMacro(MinDihedralAngle, double, 0.0, 70.0);
  vtkGetMacro(MinDihedralAngle, double);

  /// Maximum tetrahedron volume (-a); 0 means no bound. Default 0.
  vtkSetClampMacro(MaxVolume, double, 0.0, VTK_DOUBLE_MAX);
  vtkGetMacro(MaxVolume, double);

  /// More TetGen switches appended as they are (e.g. "A", "Y", "T1e-10"); default none.
  vtkSetStringMacro(ExtraSwitches);
  vtkGetStringMacro(ExtraSwitches);

  ///@{
  /**
   * Run TetGen in a child process (default on, where fork exists), so that an assertion or a
   * memory error inside libtet is an error of this filter rather than the end of the program;
   * TimeLimit (seconds, default 300; 0 for none) stops a run that does not finish. Off, or
   * without fork, TetGen runs in this process and only its thrown failures are contained.
   */
  vtkSetMacro(Isolate, bool);
  vtkGetMacro(Isolate, bool);
  vtkBooleanMacro(Isolate, bool);
  vtkSetClampMacro(TimeLimit, double, 0.0, VTK_DOUBLE_MAX);
  vtkGetMacro(TimeLimit, double);
  ///@}

  /// The switch string of the last run, e.g. "pzQq2a0.01".
  const std::string& GetSwitches() const { return this->Switches; }
  /// What TetGen printed during the last run.
  const std::string& GetTetGenOutput() const { return this->TetGenOutput; }

protected:
  vtkTetGenTetrahedralize();
  ~vtkTetGenTetrahedralize() override;

  int FillInputPortInformation(int port, vtkInformation* info) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  /// TetGen's switches for a surface (plc) or a point set, from the settings.
  std::string MakeSwitches(bool plc) const;

  double QualityRatio = 2.0;
  double MinDihedralAngle = 0.0;
  double MaxVolume = 0.0;
  char* ExtraSwitches = nullptr;
  bool Isolate = true;
  double TimeLimit = 300.0;
  std::string Switches;
  std::string TetGenOutput;

private:
  vtkTetGenTetrahedralize(const vtkTetGenTetrahedralize&) = delete;
  void operator=(const vtkTetGenTetrahedralize&) = delete;
};

#endif
