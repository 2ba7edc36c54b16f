// SPDX-License-Identifier: BSD-3-Clause
#include "vtkTetraTransferFunction.h"

#include "tvSegmentIntegration.h"

#include "vtkColorTransferFunction.h"
#include "vtkObjectFactory.h"
#include "vtkPiecewiseFunction.h"
#include "vtkVolumeProperty.h"

#include <algorithm>
#include <cmath>

vtkStandardNewMacro(vtkTetraTransferFunction);

vtkTetraTransferFunction::vtkTetraTransferFunction() = default;
vtkTetraTransferFunction::~vtkTetraTransferFunction() = default;

namespace
{
/// True when every node of a VTK function (node values: x, the values, midpoint, sharpness)
/// has midpoint 0.5 and sharpness 0, i.e. the function is linear between its nodes.
template <int NodeValues, class Function>
bool NodesAreLinear(Function* f)
{
  double v[NodeValues];
  for (int i = 0; i < f->GetSize(); ++i)
  {
    f->GetNodeValue(i, v);
    if (v[NodeValues - 2] != 0.5 || v[NodeValues - 1] != 0.0)
    {
      return false;
    }
  }
  return true;
}

bool ColorIsPiecewiseLinear(vtkColorTransferFunction* ctf)
{
  if (ctf->GetColorSpace() != VTK_CTF_RGB || ctf->GetIndexedLookup())
  {
    return false;
  }
  return NodesAreLinear<6>(ctf);
}

bool OpacityIsPiecewiseLinear(vtkPiecewiseFunction* pwf)
{
  return NodesAreLinear<4>(pwf);
}

/// Appends the x of every node of a VTK function that lies strictly inside (lo, hi).
template <int NodeValues, class Function>
void AppendNodes(Function* f, double lo, double hi, std::vector<double>& xs)
{
  double v[NodeValues];
  for (int i = 0; f && i < f->GetSize(); ++i)
  {
    f->GetNodeValue(i, v);
    if (v[0] > lo && v[0] < hi)
    {
      xs.push_back(v[0]);
    }
  }
}
}

bool vtkTetraTransferFunction::Build(vtkVolumeProperty* property, const double scalarRange[2])
{
  if (!property)
  {
    vtkErrorMacro("No volume property.");
    return false;
  }
  const bool ok = this->Build(property->GetRGBTransferFunction(0), property->GetScalarOpacity(0),
    property->GetScalarOpacityUnitDistance(0), scalarRange);
  this->SourceMTime = std::max(this->SourceMTime, property->GetMTime());
  return ok;
}

bool vtkTetraTransferFunction::Build(vtkColorTransferFunction* color, vtkPiecewiseFunction* opacity,
  double unitDistance, const double scalarRange[2])
{
  this->S.clear();
  this->RGB.clear();
  this->Tau.clear();
  if (!opacity || opacity->GetSize() == 0)
  {
    vtkErrorMacro("The scalar opacity function has no nodes: nothing to render.");
    return false;
  }
  if (!(unitDistance > 0.0) || !std::isfinite(unitDistance))
  {
    vtkErrorMacro("Scalar opacity unit distance is " << unitDistance << "; it must be > 0.");
    return false;
  }
  if (color && color->GetSize() == 0)
  {
    color = nullptr; // a colour function without nodes: white, as VTK's gray default
  }
  this->SourceMTime = std::max(opacity->GetMTime(), color ? color->GetMTime() : 0);
  this->ClampLow = this->ClampHigh = opacity->GetClamping() != 0;

  auto colorAt = [color](double s, double rgb[3])
  {
    if (color)
    {
      color->GetColor(s, rgb);
    }
    else
    {
      rgb[0] = rgb[1] = rgb[2] = 1.0;
    }
  };

  this->PiecewiseLinear =
    OpacityIsPiecewiseLinear(opacity) && (!color || ColorIsPiecewiseLinear(color));
  std::vector<double> xs;
  if (this->PiecewiseLinear)
  {
    AppendNodes<4>(opacity, -HUGE_VAL, HUGE_VAL, xs);
    AppendNodes<6>(color, -HUGE_VAL, HUGE_VAL, xs);
    // A function that does not clamp drops to zero just beyond its end nodes; where the
    // other function's nodes reach further, a node one ulp outside keeps that step.
    auto steps = [&xs](double lo, double hi)
    {
      const double ulo = std::nextafter(lo, -HUGE_VAL), uhi = std::nextafter(hi, HUGE_VAL);
      const auto [mn, mx] = std::minmax_element(xs.begin(), xs.end());
      const double first = *mn, last = *mx;
      if (first < lo)
      {
        xs.push_back(ulo);
      }
      if (last > hi)
      {
        xs.push_back(uhi);
      }
    };
    double r[2];
    if (!opacity->GetClamping())
    {
      opacity->GetRange(r);
      steps(r[0], r[1]);
    }
    if (color && !color->GetClamping())
    {
      color->GetRange(r);
      steps(r[0], r[1]);
    }
    std::sort(xs.begin(), xs.end());
    xs.erase(std::unique(xs.begin(), xs.end()), xs.end());
  }
  else
  {
    double lo = scalarRange[0], hi = scalarRange[1];
    if (!(hi > lo))
    {
      double r[2];
      opacity->GetRange(r);
      lo = r[0];
      hi = r[1] > r[0] ? r[1] : r[0] + 1.0;
    }
    for (int i = 0; i < FineSamples; ++i)
    {
      xs.push_back(lo + (hi - lo) * i / (FineSamples - 1));
    }
    // Every node of either function inside the range is a sample too: a piecewise-linear
    // opacity (ParaView's, beside a colour map in a non-RGB space such as its default
    // Diverging) is then kept exactly, and its value at a narrow peak does not depend on
    // where the uniform grid, and so the range the caller passes, happens to fall.
    AppendNodes<4>(opacity, lo, hi, xs);
    AppendNodes<6>(color, lo, hi, xs);
    std::sort(xs.begin(), xs.end());
    xs.erase(std::unique(xs.begin(), xs.end()), xs.end());
  }
  // At a function's own node take the node's value: VTK's evaluation at exactly the first
  // node of a function that does not clamp returns 0, not the node's value.
  auto opacityAt = [opacity](double x)
  {
    double v[4];
    for (int i = 0; i < opacity->GetSize(); ++i)
    {
      opacity->GetNodeValue(i, v);
      if (v[0] == x)
      {
        return v[1];
      }
    }
    return opacity->GetValue(x);
  };
  auto colorOrNode = [&](double x, double rgb[3])
  {
    double v[6];
    for (int i = 0; color && i < color->GetSize(); ++i)
    {
      color->GetNodeValue(i, v);
      if (v[0] == x)
      {
        std::copy(v + 1, v + 4, rgb);
        return;
      }
    }
    colorAt(x, rgb);
  };
  for (double x : xs)
  {
    double rgb[3];
    colorOrNode(x, rgb);
    this->S.push_back(x);
    this->RGB.insert(this->RGB.end(), rgb, rgb + 3);
    this->Tau.push_back(std::max(opacityAt(x), 0.0) / unitDistance);
  }
  this->Modified();
  return true;
}

int vtkTetraTransferFunction::FindInterval(double s) const
{
  return static_cast<int>(std::upper_bound(this->S.begin(), this->S.end(), s) - this->S.begin()) -
    1;
}

namespace
{
// Colour and attenuation at s on interval i of the node list (linear there).
struct Interval
{
  const vtkTetraTransferFunction* tf;
  const std::vector<double>& S;
  const std::vector<double>& RGB;
  const std::vector<double>& Tau;
  bool clampLow, clampHigh;

  void At(int i, double s, double rgb[3], double& tau) const
  {
    const int n = static_cast<int>(S.size());
    if (i < 0 || i >= n - 1)
    {
      const int k = i < 0 ? 0 : n - 1;
      const bool keep = i < 0 ? clampLow : clampHigh;
      const bool onNode = (i >= n - 1 && s == S[n - 1]);
      for (int c = 0; c < 3; ++c)
      {
        rgb[c] = RGB[3 * k + c];
      }
      tau = (keep || onNode) ? Tau[k] : 0.0;
      return;
    }
    const double w = S[i + 1] > S[i] ? (s - S[i]) / (S[i + 1] - S[i]) : 0.0;
    for (int c = 0; c < 3; ++c)
    {
      rgb[c] = RGB[3 * i + c] * (1.0 - w) + RGB[3 * i + 3 + c] * w;
    }
    tau = Tau[i] * (1.0 - w) + Tau[i + 1] * w;
  }
};
}

void vtkTetraTransferFunction::Evaluate(double s, double rgb[3], double& tau) const
{
  if (std::isnan(s) || this->S.empty())
  {
    rgb[0] = rgb[1] = rgb[2] = 0.0;
    tau = 0.0;
    return;
  }
  Interval iv{ this, this->S, this->RGB, this->Tau, this->ClampLow, this->ClampHigh };
  iv.At(this->FindInterval(s), s, rgb, tau);
}

double vtkTetraTransferFunction::MaxAttenuation(double smin, double smax) const
{
  if (std::isnan(smin) || std::isnan(smax) || this->S.empty())
  {
    return 0.0;
  }
  if (smin > smax)
  {
    std::swap(smin, smax);
  }
  double rgb[3], t0, t1;
  this->Evaluate(smin, rgb, t0);
  this->Evaluate(smax, rgb, t1);
  double m = std::max(t0, t1);
  const int i0 = this->FindInterval(smin);
  const int i1 = this->FindInterval(smax);
  for (int i = std::max(i0, 0); i <= i1 && i < this->GetNumberOfNodes(); ++i)
  {
    m = std::max(m, this->Tau[i]);
  }
  return m;
}

bool vtkTetraTransferFunction::IsConstantOver(double smin, double smax) const
{
  if (this->S.empty())
  {
    return true;
  }
  if (smin > smax)
  {
    std::swap(smin, smax);
  }
  double c0[3], t0;
  this->Evaluate(smin, c0, t0);
  const int i0 = std::max(this->FindInterval(smin), 0);
  const int i1 = std::min(this->FindInterval(smax), this->GetNumberOfNodes() - 1);
  auto same = [&](const double* c, double t)
  { return c[0] == c0[0] && c[1] == c0[1] && c[2] == c0[2] && t == t0; };
  for (int i = i0; i <= i1; ++i)
  {
    if (this->S[i] >= smin && this->S[i] <= smax && !same(&this->RGB[3 * i], this->Tau[i]))
    {
      return false;
    }
  }
  double c1[3], t1;
  this->Evaluate(smax, c1, t1);
  return same(c1, t1);
}

void vtkTetraTransferFunction::IntegrateSegment(
  double sf, double sb, double length, double rgba[4]) const
{
  rgba[0] = rgba[1] = rgba[2] = rgba[3] = 0.0;
  if (!(length > 0.0) || std::isnan(sf) || std::isnan(sb) || this->S.empty())
  {
    return;
  }
  Interval iv{ this, this->S, this->RGB, this->Tau, this->ClampLow, this->ClampHigh };
  const int n = this->GetNumberOfNodes();
  const double ds = sb - sf;
  if (ds == 0.0)
  {
    double c[3], tau;
    iv.At(this->FindInterval(sf), sf, c, tau);
    tv::IntegrateLinearPiece(c, c, tau, tau, length, rgba);
    return;
  }
  const double perScalar = length / std::fabs(ds);
  const int dir = ds > 0 ? 1 : -1;
  int i = this->FindInterval(sf);
  if (dir < 0 && i >= 0 && this->S[i] == sf)
  {
    --i; // going down from a node: the piece lies on the interval below it
  }
  double s0 = sf;
  for (int guard = 0; guard <= n + 1; ++guard)
  {
    // End of this interval in the direction of travel.
    double edge;
    if (dir > 0)
    {
      edge = (i + 1 < n) ? this->S[i + 1] : sb;
      edge = std::min(edge, sb);
    }
    else
    {
      edge = (i >= 0) ? this->S[i] : sb;
      edge = std::max(edge, sb);
    }
    const double pieceLength = std::fabs(edge - s0) * perScalar;
    if (pieceLength > 0.0)
    {
      double cf[3], cb[3], tf, tb, piece[4];
      iv.At(i, s0, cf, tf);
      iv.At(i, edge, cb, tb);
      tv::IntegrateLinearPiece(cf, cb, tf, tb, pieceLength, piece);
      tv::CompositeFrontToBack(rgba, piece);
    }
    if (edge == sb)
    {
      break;
    }
    s0 = edge;
    i += dir;
  }
}

void vtkTetraTransferFunction::IntegrateSegmentConstant(
  double sf, double sb, double length, double rgba[4]) const
{
  double cf[3], cb[3], tf, tb;
  this->Evaluate(sf, cf, tf);
  this->Evaluate(sb, cb, tb);
  tv::IntegrateConstantPiece(cf, cb, tf, tb, length, rgba);
}

void vtkTetraTransferFunction::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "NumberOfNodes: " << this->GetNumberOfNodes() << "\n";
  os << indent << "PiecewiseLinear: " << this->PiecewiseLinear << "\n";
}
