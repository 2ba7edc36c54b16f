// SPDX-License-Identifier: BSD-3-Clause
// The speed/accuracy chart of tetra-bench: ms per frame (x, log) against RMSE (y, log), one
// mark per method and scene (colour = method, text = scene), the Pareto front of each scene
// joined (the methods that no other method beats in both speed and error on that scene).
// Made with VTK's charts (vtkChartXY in an offscreen vtkContextView) and vtkPNGWriter.
// Results with rmse 0 (the reference against itself) cannot sit on a log axis and are left
// out; the title says so.
#include "tvBenchRun.h"

#include "vtkAxis.h"
#include "vtkBrush.h"
#include "vtkChartLegend.h"
#include "vtkChartXY.h"
#include "vtkContext2D.h"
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
#include "vtkWindowToImageFilter.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

namespace tv
{

/// Text labels at data points of a chart with log axes (vtkChartXY draws none of its own).
class tvChartLabels : public vtkPlot
{
public:
  static tvChartLabels* New();
  vtkTypeMacro(tvChartLabels, vtkPlot);

  void Add(double x, double y, const std::string& text) { this->Items.push_back({ x, y, text }); }

  bool Paint(vtkContext2D* painter) override
  {
    vtkTextProperty* tp = painter->GetTextProp();
    tp->SetFontSize(11);
    tp->SetColor(0.15, 0.15, 0.15);
    tp->SetJustificationToLeft();
    tp->SetVerticalJustificationToCentered();
    tp->SetBold(false);
    const bool lx = this->GetXAxis() && this->GetXAxis()->GetLogScaleActive();
    const bool ly = this->GetYAxis() && this->GetYAxis()->GetLogScaleActive();
    const double xr = this->GetXAxis()
      ? this->GetXAxis()->GetMaximum() - this->GetXAxis()->GetMinimum()
      : 1.0;
    const double yr = this->GetYAxis()
      ? this->GetYAxis()->GetMaximum() - this->GetYAxis()->GetMinimum()
      : 1.0;
    std::vector<std::pair<double, double>> placed;
    for (const auto& it : this->Items)
    {
      // A small offset to the right of the mark, in data units of the (log) axis; a label that
      // would overlap one already drawn moves down a line.
      const double x = (lx ? std::log10(it.X) : it.X) + 0.012 * xr;
      double y = ly ? std::log10(it.Y) : it.Y;
      for (bool moved = true; moved;)
      {
        moved = false;
        for (const auto& p : placed)
        {
          if (std::fabs(p.first - x) < 0.09 * xr && std::fabs(p.second - y) < 0.022 * yr)
          {
            y = p.second - 0.025 * yr;
            moved = true;
          }
        }
      }
      placed.emplace_back(x, y);
      painter->DrawString(static_cast<float>(x), static_cast<float>(y), it.Text);
    }
    return true;
  }

  void GetBounds(double b[4]) override
  {
    b[0] = b[2] = 1e300;
    b[1] = b[3] = -1e300;
    for (const auto& it : this->Items)
    {
      b[0] = std::min(b[0], std::log10(it.X));
      b[1] = std::max(b[1], std::log10(it.X));
      b[2] = std::min(b[2], std::log10(it.Y));
      b[3] = std::max(b[3], std::log10(it.Y));
    }
  }

private:
  struct Item
  {
    double X, Y;
    std::string Text;
  };
  std::vector<Item> Items;
};
vtkStandardNewMacro(tvChartLabels);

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
} // namespace

bool WriteChart(const nlohmann::json& doc, const std::string& file, std::string& error)
{
  std::vector<Mark> marks;
  std::set<std::string> zero;
  try
  {
    for (const auto& s : doc.at("scenes"))
    {
      for (const auto& r : s.at("results"))
      {
        if (r.value("status", "") != "ok" || !r["ms_per_frame"].is_number() || !r["rmse"].is_number())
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

  vtkNew<vtkContextView> view;
  {
    // The harness's window backend (offscreen GLX, or OSMesa in tetra-bench-osmesa).
    vtkSmartPointer<vtkRenderWindow> window = MakeBenchWindow(1100, 780, error);
    if (!window)
    {
      return false;
    }
    view->SetRenderWindow(window);
  }
  view->GetRenderer()->SetBackground(1, 1, 1);
  vtkNew<vtkChartXY> chart;
  view->GetScene()->AddItem(chart);
  std::string title = "tetra-bench: speed against accuracy (one mark per method and scene; grey "
                      "line: Pareto front of a scene with 2 or more non-dominated marks)";
  if (!zero.empty())
  {
    title += "\nnot shown (rmse 0 cannot sit on a log axis):";
    for (const auto& z : zero)
    {
      title += " " + z;
    }
  }
  if (marks.empty())
  {
    title += "\nno result with rmse > 0 to show";
  }
  chart->SetTitle(title);
  chart->GetTitleProperties()->SetFontSize(14);
  chart->SetShowLegend(true);
  chart->GetLegend()->SetHorizontalAlignment(vtkChartLegend::RIGHT);
  chart->GetLegend()->SetVerticalAlignment(vtkChartLegend::TOP);
  vtkAxis* ax = chart->GetAxis(vtkAxis::BOTTOM);
  vtkAxis* ay = chart->GetAxis(vtkAxis::LEFT);
  ax->SetTitle("ms per frame (log)");
  ay->SetTitle("RMSE against the reference (log)");

  if (!marks.empty())
  {
    double xmin = 1e300, xmax = 0, ymin = 1e300, ymax = 0;
    for (const auto& m : marks)
    {
      xmin = std::min(xmin, m.Ms);
      xmax = std::max(xmax, m.Ms);
      ymin = std::min(ymin, m.Rmse);
      ymax = std::max(ymax, m.Rmse);
    }
    ax->SetLogScale(true);
    ay->SetLogScale(true);
    ax->SetBehavior(vtkAxis::FIXED);
    ay->SetBehavior(vtkAxis::FIXED);
    // A margin on each side (x: more on the right for the labels).
    ax->SetUnscaledRange(xmin / 1.6, xmax * 3.0);
    ay->SetUnscaledRange(ymin / 1.6, ymax * 1.6);

    // Pareto front of each scene: sorted by time, keep a mark when its error is below all
    // faster marks' errors.
    std::map<std::string, std::vector<const Mark*>> byScene;
    for (const auto& m : marks)
    {
      byScene[m.Scene].push_back(&m);
    }
    bool firstFront = true;
    for (auto& kv : byScene)
    {
      auto v = kv.second;
      std::sort(v.begin(), v.end(), [](const Mark* a, const Mark* b) {
        return a->Ms < b->Ms || (a->Ms == b->Ms && a->Rmse < b->Rmse);
      });
      std::vector<const Mark*> front;
      double best = 1e300;
      for (const Mark* m : v)
      {
        if (m->Rmse < best)
        {
          front.push_back(m);
          best = m->Rmse;
        }
      }
      if (front.size() < 2)
      {
        continue;
      }
      auto table = MakeTable(front);
      vtkPlot* line = chart->AddPlot(vtkChart::LINE);
      line->SetInputData(table, 0, 1);
      line->SetColor(140, 140, 140, 255);
      line->SetWidth(1.5);
      line->SetLabel("Pareto front (per scene)");
      line->SetLegendVisibility(firstFront);
      firstFront = false;
    }

    std::vector<std::string> methods;
    for (const auto& m : marks)
    {
      if (std::find(methods.begin(), methods.end(), m.Method) == methods.end())
      {
        methods.push_back(m.Method);
      }
    }
    for (size_t i = 0; i < methods.size(); ++i)
    {
      std::vector<const Mark*> sel;
      for (const auto& m : marks)
      {
        if (m.Method == methods[i])
        {
          sel.push_back(&m);
        }
      }
      auto table = MakeTable(sel);
      auto* pts = vtkPlotPoints::SafeDownCast(chart->AddPlot(vtkChart::POINTS));
      pts->SetInputData(table, 0, 1);
      // The marker names the family (VTK's mappers, cell projection, ray casting, the rest),
      // the colour the method's rank within its family, so no two methods look alike.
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
      pts->SetMarkerSize(11);
      pts->SetLabel(methods[i]);
    }
    vtkNew<tvChartLabels> labels;
    for (const auto& m : marks)
    {
      labels->Add(m.Ms, m.Rmse, m.Scene);
    }
    labels->SetLegendVisibility(false);
    chart->AddPlot(labels);
  }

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

} // namespace tv
