// SPDX-License-Identifier: BSD-3-Clause
// The speed/accuracy chart of tetra-bench: small multiples, one panel per scene, each with ms
// per frame (x, log) against RMSE (y, log) on the same axis ranges, one mark per method with
// the same marker and colour in every panel (marker = family: VTK's mappers, cell projection,
// ray casting, the rest; colour = rank within the family), and that scene's Pareto front
// joined (the methods that no other method beats in both speed and error there). One more
// panel holds the legend. Made with VTK's charts (vtkChartMatrix in an offscreen
// vtkContextView) and vtkPNGWriter. Results with rmse 0 (the reference against itself) cannot
// sit on a log axis and are left out; the legend panel says so.
#include "tvBenchRun.h"

#include "vtkAxis.h"
#include "vtkBrush.h"
#include "vtkChartLegend.h"
#include "vtkChartMatrix.h"
#include "vtkChartXY.h"
#include "vtkContextScene.h"
#include "vtkContextView.h"
#include "vtkFloatArray.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkPNGWriter.h"
#include "vtkPen.h"
#include "vtkPlot.h"
#include "vtkPlotPoints.h"
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkTable.h"
#include "vtkTextProperty.h"
#include "vtkVector.h"
#include "vtkWindowToImageFilter.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

namespace tv
{

namespace
{
struct Mark
{
  double Ms, Rmse;
  std::string Method, Scene;
};

const double Palette[][3] = { { 0.12, 0.47, 0.71 }, { 1.00, 0.50, 0.05 }, { 0.17, 0.63, 0.17 },
  { 0.84, 0.15, 0.16 }, { 0.58, 0.40, 0.74 }, { 0.55, 0.34, 0.29 }, { 0.89, 0.47, 0.76 },
  { 0.50, 0.50, 0.50 }, { 0.74, 0.74, 0.13 }, { 0.09, 0.75, 0.81 } };

/// "vtk-", "cp-", "rc-" or "" (the method's family, by its name's prefix).
std::string FamilyOf(const std::string& method)
{
  for (const char* f : { "vtk-", "cp-", "rc-" })
  {
    if (method.rfind(f, 0) == 0)
    {
      return f;
    }
  }
  return "";
}

vtkSmartPointer<vtkTable> MakeTable(const std::vector<const Mark*>& marks)
{
  auto t = vtkSmartPointer<vtkTable>::New();
  vtkNew<vtkFloatArray> x, y;
  x->SetName("ms per frame");
  y->SetName("rmse");
  for (const Mark* m : marks)
  {
    x->InsertNextValue(static_cast<float>(m->Ms));
    y->InsertNextValue(static_cast<float>(m->Rmse));
  }
  t->AddColumn(x);
  t->AddColumn(y);
  return t;
}
/// The marks of the results with a time and an rmse > 0; the methods with rmse 0 in `zero`.
bool ReadMarks(const nlohmann::json& doc, std::vector<Mark>& marks, std::set<std::string>& zero,
  std::string& error)
{
  try
  {
    for (const auto& s : doc.at("scenes"))
    {
      for (const auto& r : s.at("results"))
      {
        if (r.value("status", "") != "ok" || !r["ms_per_frame"].is_number() ||
          !r["rmse"].is_number())
        {
          continue;
        }
        const double ms = r["ms_per_frame"].get<double>(), e = r["rmse"].get<double>();
        if (!(e > 0.0) || !(ms > 0.0))
        {
          zero.insert(r["method"].get<std::string>());
          continue;
        }
        marks.push_back({ ms, e, r["method"].get<std::string>(), s["name"].get<std::string>() });
      }
    }
  }
  catch (const std::exception& ex)
  {
    error = std::string("bad JSON document: ") + ex.what();
    return false;
  }
  return true;
}

/// Log axes over `range` (xmin, xmax, ymin, ymax with a margin; nullptr: automatic), shown
/// or hidden.
void SetAxes(vtkChart* chart, bool visible, const double* range)
{
  vtkAxis* ax = chart->GetAxis(vtkAxis::BOTTOM);
  vtkAxis* ay = chart->GetAxis(vtkAxis::LEFT);
  ax->SetTitle("ms per frame");
  ay->SetTitle("RMSE");
  ax->SetLogScale(true);
  ay->SetLogScale(true);
  ax->SetBehavior(vtkAxis::FIXED);
  ay->SetBehavior(vtkAxis::FIXED);
  if (range)
  {
    ax->SetUnscaledRange(range[0] / 1.5, range[1] * 1.5);
    ay->SetUnscaledRange(range[2] / 2.0, range[3] * 2.0);
  }
  for (vtkAxis* a : { ax, ay })
  {
    a->SetVisible(visible);
    a->SetGridVisible(visible);
    a->SetLabelsVisible(visible);
    a->SetTicksVisible(visible);
    a->SetAxisVisible(visible);
    a->SetTitleVisible(visible);
  }
}

/// Marker and colour of method i: the family names the marker, the rank within the family
/// the colour, so no two methods look alike.
void StyleMethod(vtkPlotPoints* pts, const std::vector<std::string>& methods, size_t i)
{
  const std::string family = FamilyOf(methods[i]);
  int rank = 0;
  for (size_t j = 0; j < i; ++j)
  {
    rank += FamilyOf(methods[j]) == family;
  }
  const double* c = Palette[rank % (sizeof(Palette) / sizeof(Palette[0]))];
  pts->SetColor(static_cast<unsigned char>(255 * c[0]), static_cast<unsigned char>(255 * c[1]),
    static_cast<unsigned char>(255 * c[2]), 255);
  pts->SetMarkerStyle(family == "vtk-" ? vtkPlotPoints::CIRCLE
      : family == "cp-"                ? vtkPlotPoints::SQUARE
      : family == "rc-"                ? vtkPlotPoints::DIAMOND
                                       : vtkPlotPoints::CROSS);
  pts->SetMarkerSize(10);
  pts->SetLabel(methods[i]);
}

/// The grey line of a Pareto front through `marks`.
vtkPlot* AddParetoLine(vtkChartXY* chart, const std::vector<const Mark*>& marks)
{
  vtkPlot* line = chart->AddPlot(vtkChart::LINE);
  line->SetInputData(MakeTable(marks), 0, 1);
  line->SetColor(150, 150, 150, 255);
  line->SetWidth(1.5);
  return line;
}

/// One scene's panel: its marks, one plot per method, and its Pareto front joined.
void ScenePanel(vtkChartXY* chart, const std::string& scene, const std::vector<Mark>& marks,
  const std::vector<std::string>& methods, const double* range)
{
  chart->SetTitle(scene);
  chart->GetTitleProperties()->SetFontSize(14);
  chart->SetShowLegend(false);
  SetAxes(chart, true, range);
  std::vector<const Mark*> here;
  for (const auto& m : marks)
  {
    if (m.Scene == scene)
    {
      here.push_back(&m);
    }
  }
  // This scene's Pareto front: sorted by time, keep a mark when its error is below all
  // faster marks' errors.
  std::sort(here.begin(), here.end(),
    [](const Mark* a, const Mark* b)
    { return a->Ms < b->Ms || (a->Ms == b->Ms && a->Rmse < b->Rmse); });
  std::vector<const Mark*> front;
  double best = 1e300;
  for (const Mark* m : here)
  {
    if (m->Rmse < best)
    {
      front.push_back(m);
      best = m->Rmse;
    }
  }
  if (front.size() >= 2)
  {
    AddParetoLine(chart, front);
  }
  for (size_t i = 0; i < methods.size(); ++i)
  {
    std::vector<const Mark*> sel;
    for (const Mark* m : here)
    {
      if (m->Method == methods[i])
      {
        sel.push_back(m);
      }
    }
    if (sel.empty())
    {
      continue;
    }
    auto* pts = vtkPlotPoints::SafeDownCast(chart->AddPlot(vtkChart::POINTS));
    pts->SetInputData(MakeTable(sel), 0, 1);
    StyleMethod(pts, methods, i);
  }
}

/// The legend panel: every method's marker (its points lie outside the axis range, and the
/// axes are hidden), the Pareto line, and what is not shown.
void LegendPanel(vtkChartXY* chart, const std::vector<std::string>& methods,
  const std::set<std::string>& zero, bool empty, const double* range)
{
  std::string title = "ms per frame against RMSE (log axes, the same in every panel)";
  if (!zero.empty())
  {
    title += "\nnot shown (rmse 0):";
    for (const auto& z : zero)
    {
      title += " " + z;
    }
  }
  if (empty)
  {
    title += "\nno result with rmse > 0 to show";
  }
  chart->SetTitle(title);
  chart->GetTitleProperties()->SetFontSize(12);
  SetAxes(chart, false, range);
  chart->SetShowLegend(true);
  chart->GetLegend()->SetHorizontalAlignment(vtkChartLegend::LEFT);
  chart->GetLegend()->SetVerticalAlignment(vtkChartLegend::TOP);
  chart->GetLegend()->SetInline(true);
  const Mark outside{ (range ? range[1] : 0.0) * 100.0, (range ? range[3] : 0.0) * 100.0, "", "" };
  const std::vector<const Mark*> one{ &outside };
  AddParetoLine(chart, { &outside, &outside })->SetLabel("Pareto front of the scene");
  for (size_t i = 0; i < methods.size(); ++i)
  {
    auto* pts = vtkPlotPoints::SafeDownCast(chart->AddPlot(vtkChart::POINTS));
    pts->SetInputData(MakeTable(one), 0, 1);
    StyleMethod(pts, methods, i);
  }
}

/// The view's image as a PNG file.
bool WritePNG(vtkContextView* view, const std::string& file, std::string& error)
{
  view->Render();
  vtkNew<vtkWindowToImageFilter> grab;
  grab->SetInput(view->GetRenderWindow());
  grab->ReadFrontBufferOff();
  grab->Update();
  vtkNew<vtkPNGWriter> writer;
  writer->SetFileName(file.c_str());
  writer->SetInputConnection(grab->GetOutputPort());
  writer->Write();
  if (writer->GetErrorCode() != 0)
  {
    error = "cannot write " + file;
    return false;
  }
  return true;
}
} // namespace

bool WriteChart(const nlohmann::json& doc, const std::string& file, std::string& error)
{
  std::vector<Mark> marks;
  std::set<std::string> zero;
  if (!ReadMarks(doc, marks, zero, error))
  {
    return false;
  }

  // Methods in the order of the document (the same marker and colour in every panel), scenes
  // in the order of the document, one panel each, plus one for the legend.
  std::vector<std::string> methods, scenes;
  for (const auto& m : marks)
  {
    if (std::find(methods.begin(), methods.end(), m.Method) == methods.end())
    {
      methods.push_back(m.Method);
    }
    if (std::find(scenes.begin(), scenes.end(), m.Scene) == scenes.end())
    {
      scenes.push_back(m.Scene);
    }
  }
  const int cells = static_cast<int>(scenes.size()) + 1;
  const int cols = std::min(4, cells);
  const int rows = (cells + cols - 1) / cols;

  vtkNew<vtkContextView> view;
  {
    // The harness's window backend (offscreen GLX, OSMesa in tetra-bench-osmesa, EGL in
    // tetra-bench-egl).
    vtkSmartPointer<vtkRenderWindow> window = MakeBenchWindow(400 * cols, 380 * rows, error);
    if (!window)
    {
      return false;
    }
    view->SetRenderWindow(window);
  }
  view->GetRenderer()->SetBackground(1, 1, 1);
  vtkNew<vtkChartMatrix> matrix;
  view->GetScene()->AddItem(matrix);
  matrix->SetSize(vtkVector2i(cols, rows));
  matrix->SetGutter(vtkVector2f(50.f, 75.f));

  // One axis range for all panels, with a margin.
  double range[4] = { 1e300, 0, 1e300, 0 };
  for (const auto& m : marks)
  {
    range[0] = std::min(range[0], m.Ms);
    range[1] = std::max(range[1], m.Ms);
    range[2] = std::min(range[2], m.Rmse);
    range[3] = std::max(range[3], m.Rmse);
  }
  const double* axes = marks.empty() ? nullptr : range;
  for (size_t k = 0; k < scenes.size(); ++k)
  {
    const int col = static_cast<int>(k) % cols, row = rows - 1 - static_cast<int>(k) / cols;
    ScenePanel(vtkChartXY::SafeDownCast(matrix->GetChart(vtkVector2i(col, row))), scenes[k], marks,
      methods, axes);
  }
  const int k = cells - 1;
  const int col = k % cols, row = rows - 1 - k / cols;
  matrix->SetChartSpan(vtkVector2i(col, row), vtkVector2i(cols - col, 1));
  LegendPanel(vtkChartXY::SafeDownCast(matrix->GetChart(vtkVector2i(col, row))), methods, zero,
    marks.empty(), axes);
  return WritePNG(view, file, error);
}

} // namespace tv
