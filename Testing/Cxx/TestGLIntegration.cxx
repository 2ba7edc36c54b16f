// SPDX-License-Identifier: BSD-3-Clause
// tvIntegrate (shaders/tvIntegration.glsl) evaluated on the GPU, one texel per (s_f, s_b, L)
// sample, against vtkTetraTransferFunction::IntegrateSegment and the CPU tables.
#include "tvOpenGLIntegrationTables.h"
#include "tvOpenGLTransferFunction.h"
#include "tvScenes.h"
#include "vtkPartialPreIntegrationTable.h"
#include "vtkPreIntegrationTable.h"
#include "vtkTetraGPUVolumeMapper.h"
#include "vtkTetraTransferFunction.h"

#include "vtkColorTransferFunction.h"
#include "vtkNew.h"
#include "vtkOpenGLFramebufferObject.h"
#include "vtkOpenGLQuadHelper.h"
#include "vtkOpenGLRenderWindow.h"
#include "vtkOpenGLShaderCache.h"
#include "vtkOpenGLState.h"
#include "vtkPiecewiseFunction.h"
#include "vtkPixelBufferObject.h"
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkShaderProgram.h"
#include "vtkTextureObject.h"
#include "vtkVolumeProperty.h"
#include "vtk_glew.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <random>
#include <vector>

namespace
{
const char* SampleFS = R"(//VTK::System::Dec
//TV::Integration
uniform sampler2D tvSamples;
in vec2 texCoord;
//VTK::Output::Dec
void main()
{
  vec4 q = texture(tvSamples, texCoord);
  gl_FragData[0] = tvIntegrate(q.x, q.y, q.z);
}
)";

constexpr int N = 64; // N x N samples

struct GPUIntegrator
{
  vtkNew<vtkRenderWindow> Window;
  vtkNew<vtkRenderer> Renderer;
  vtkOpenGLRenderWindow* GL = nullptr;
  tvOpenGLTransferFunction TF;
  tvOpenGLIntegrationTables Tables;
  vtkNew<vtkTextureObject> Samples;
  vtkNew<vtkTextureObject> Result;
  vtkNew<vtkOpenGLFramebufferObject> FBO;
  std::unique_ptr<vtkOpenGLQuadHelper> Quad;

  GPUIntegrator()
  {
    this->Window->SetSize(N, N);
    this->Window->SetOffScreenRendering(1);
    this->Window->AddRenderer(this->Renderer);
    this->Window->Render();
    this->GL = vtkOpenGLRenderWindow::SafeDownCast(this->Window);
  }
  ~GPUIntegrator()
  {
    this->TF.ReleaseGraphicsResources(this->Window);
    this->Tables.ReleaseGraphicsResources(this->Window);
    if (this->Quad)
    {
      this->Quad->ReleaseGraphicsResources(this->Window);
    }
  }

  /// RGBA per sample (sf, sb, L), computed by tvIntegrate in `mode`.
  std::vector<float> Run(vtkTetraTransferFunction* tf, int mode, const std::vector<float>& samples,
    const double range[2], double maxLength)
  {
    this->GL->MakeCurrent();
    std::vector<float> out(4 * N * N, -1.0f);
    std::string error;
    EXPECT_TRUE(this->TF.Update(this->GL, *tf, error)) << error;
    EXPECT_TRUE(this->Tables.Update(this->GL, mode, tf, range, maxLength, error)) << error;
    this->Samples->SetContext(this->GL);
    this->Samples->SetInternalFormat(GL_RGBA32F);
    this->Samples->SetFormat(GL_RGBA);
    this->Samples->SetMinificationFilter(vtkTextureObject::Nearest);
    this->Samples->SetMagnificationFilter(vtkTextureObject::Nearest);
    EXPECT_TRUE(
      this->Samples->Create2DFromRaw(N, N, 4, VTK_FLOAT, const_cast<float*>(samples.data())));
    this->Result->SetContext(this->GL);
    this->Result->SetInternalFormat(GL_RGBA32F);
    this->Result->SetFormat(GL_RGBA);
    EXPECT_TRUE(this->Result->Allocate2D(N, N, 4, VTK_FLOAT));
    vtkOpenGLState* state = this->GL->GetState();
    state->PushFramebufferBindings();
    this->FBO->SetContext(this->GL);
    this->FBO->Bind();
    this->FBO->AddColorAttachment(0, this->Result);
    this->FBO->ActivateDrawBuffers(1);
    if (!this->Quad)
    {
      this->Quad.reset(new vtkOpenGLQuadHelper(
        this->GL, nullptr, tvOpenGLIntegrationTables::ComposeShader(SampleFS).c_str(), ""));
    }
    else
    {
      this->GL->GetShaderCache()->ReadyShaderProgram(this->Quad->Program);
    }
    EXPECT_NE(this->Quad->Program, nullptr);
    if (this->Quad->Program)
    {
      state->vtkglViewport(0, 0, N, N);
      state->vtkglDisable(GL_BLEND);
      state->vtkglDisable(GL_DEPTH_TEST);
      state->vtkglDisable(GL_SCISSOR_TEST);
      this->TF.Bind(this->Quad->Program, mode);
      this->Tables.Bind(this->Quad->Program);
      this->Samples->Activate();
      this->Quad->Program->SetUniformi("tvSamples", this->Samples->GetTextureUnit());
      this->Quad->Render();
      this->Samples->Deactivate();
      this->Tables.Unbind();
      this->TF.Unbind();
      this->FBO->ActivateReadBuffer(0);
      int extent[4] = { 0, N - 1, 0, N - 1 };
      vtkPixelBufferObject* pbo = this->FBO->DownloadColor4(extent, VTK_FLOAT);
      unsigned int dims[2] = { N, N };
      vtkIdType inc[2] = { 0, 0 };
      EXPECT_TRUE(pbo && pbo->Download2D(VTK_FLOAT, out.data(), dims, 4, inc));
      if (pbo)
      {
        pbo->Delete();
      }
    }
    state->PopFramebufferBindings();
    return out;
  }
};

/// Samples over the TF's range and beyond it, lengths up to `maxLength`, with special cases.
std::vector<float> MakeSamples(double maxLength, unsigned seed)
{
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<float> s(4 * N * N, 0.0f);
  for (int k = 0; k < N * N; ++k)
  {
    float sf = static_cast<float>(1.1 * u(rng) - 0.05),
          sb = static_cast<float>(1.1 * u(rng) - 0.05);
    float L = static_cast<float>(maxLength * u(rng));
    if (k % 17 == 0)
    {
      sb = sf; // constant scalar
    }
    if (k % 23 == 0)
    {
      L = 0.0f;
    }
    if (k % 29 == 0)
    {
      sf = 0.64f; // on the spike's node
    }
    s[4 * k] = sf;
    s[4 * k + 1] = sb;
    s[4 * k + 2] = L;
  }
  return s;
}

struct Errors
{
  double Max = 0.0;
  double Mean = 0.0;
  bool Finite = true;
};

template <typename F>
Errors Measure(const std::vector<float>& gpu, const std::vector<float>& samples, F&& cpu)
{
  Errors e;
  for (int k = 0; k < N * N; ++k)
  {
    double ref[4];
    cpu(samples[4 * k], samples[4 * k + 1], samples[4 * k + 2], ref);
    double d = 0.0;
    for (int c = 0; c < 4; ++c)
    {
      e.Finite = e.Finite && std::isfinite(gpu[4 * k + c]);
      d = std::max(d, std::fabs(gpu[4 * k + c] - ref[c]));
    }
    e.Max = std::max(e.Max, d);
    e.Mean += d / (N * N);
  }
  return e;
}

void Report(const char* what, const Errors& e)
{
  std::cout << what << ": max abs " << e.Max << ", mean " << e.Mean << "\n";
}
}

TEST(GLIntegration, ModesMatchTheCPU)
{
  GPUIntegrator gpu;
  ASSERT_NE(gpu.GL, nullptr);
  for (double unit : { 0.5, 0.05 })
  {
    vtkNew<vtkTetraTransferFunction> tf;
    const double range[2] = { 0.0, 1.0 };
    ASSERT_TRUE(tf->Build(tv::MakeRecipeProperty(0.0, 1.0, unit), range));
    const double maxLength = 0.3;
    const std::vector<float> samples = MakeSamples(maxLength, 5);
    std::cout << "unit distance " << unit << " (optical depth up to " << 0.9 / unit * maxLength
              << ")\n";
    auto exact = [&](double sf, double sb, double L, double out[4])
    { tf->IntegrateSegment(sf, sb, L, out); };

    const auto ex = Measure(
      gpu.Run(tf, vtkTetraGPUVolumeMapper::Exact, samples, range, maxLength), samples, exact);
    Report("  Exact vs IntegrateSegment", ex);
    EXPECT_TRUE(ex.Finite);
    // float arithmetic (exp, psi by 4-point Gauss-Legendre on the GPU): measured 6e-7
    // (unit 0.5) and 7.2e-7 (unit 0.05). Bound 1e-5.
    EXPECT_LT(ex.Max, 1e-5);

    const auto co =
      Measure(gpu.Run(tf, vtkTetraGPUVolumeMapper::Constant, samples, range, maxLength), samples,
        [&](double sf, double sb, double L, double out[4])
        { tf->IntegrateSegmentConstant(sf, sb, L, out); });
    Report("  Constant vs IntegrateSegmentConstant", co);
    EXPECT_LT(co.Max, 5e-6); // the same formula in float: measured 3.1e-7 and 2.2e-6

    const auto pp =
      gpu.Run(tf, vtkTetraGPUVolumeMapper::PartialPreIntegrated, samples, range, maxLength);
    const auto ppCPU = Measure(pp, samples,
      [&](double sf, double sb, double L, double out[4])
      { vtkPartialPreIntegrationTable::IntegrateSegment(*tf, sf, sb, L, out); });
    const auto ppExact = Measure(pp, samples, exact);
    Report("  PartialPreIntegrated vs the CPU table", ppCPU);
    Report("  PartialPreIntegrated vs IntegrateSegment", ppExact);
    // Against the CPU table: the GPU's filtering and float (measured 5.7e-7, 7.2e-7 on
    // llvmpipe, which filters with float weights; GPUs with 8-bit sub-texel weights do
    // worse); against exact integration: that plus the table's error (<= 1.2e-5 at depths
    // <= 10). Measured 6.2e-7 and 7.4e-7.
    EXPECT_LT(ppCPU.Max, 1e-4);
    EXPECT_LT(ppExact.Max, 1e-4);

    const auto pi = gpu.Run(tf, vtkTetraGPUVolumeMapper::PreIntegrated, samples, range, maxLength);
    vtkPreIntegrationTable* table = gpu.Tables.GetPreIntegrationTable();
    const auto piCPU = Measure(pi, samples,
      [&](double sf, double sb, double L, double out[4]) { table->Lookup(sf, sb, L, out); });
    const auto piExact = Measure(pi, samples, exact);
    std::cout << "  table " << table->GetNumberOfScalarSamples() << "^2 x "
              << table->GetNumberOfLengthSamples() << "\n";
    Report("  PreIntegrated vs the CPU table lookup", piCPU);
    Report("  PreIntegrated vs IntegrateSegment", piExact);
    // The GPU reproduces the CPU lookup (measured 3.1e-7, 9.1e-7); against exact
    // integration the table's resolution shows: measured max 0.0137 / mean 3.4e-4
    // (201^2 x 16, unit 0.5) and 0.043 / 1.8e-3 (201^2 x 24, unit 0.05: depth steps of 0.23
    // along l and the opacity spike 8 samples wide). Bounds about twice those.
    EXPECT_LT(piCPU.Max, 2e-3);
    EXPECT_LT(piExact.Max, unit > 0.1 ? 0.03 : 0.08);
    EXPECT_LT(piExact.Mean, unit > 0.1 ? 7e-4 : 3.5e-3);
  }
}

// A colour map in a non-RGB space (ParaView's default, Diverging) is resampled at
// vtkTetraTransferFunction::FineSamples points plus the functions' own nodes, so one segment
// crosses hundreds of nodes. Exact integration splits it at every one of them: the same
// IntegrateSegment. A segment here crosses up to about 330 nodes, each piece composited in
// float: measured max 3.9e-5 (0.27 with the former cap of 64 pieces a segment). Bound 1e-4.
TEST(GLIntegration, ExactCrossesEveryNodeOfAResampledTF)
{
  GPUIntegrator gpu;
  ASSERT_NE(gpu.GL, nullptr);
  vtkNew<vtkColorTransferFunction> ctf;
  ctf->SetColorSpaceToDiverging();
  ctf->AddRGBPoint(0.0, 0.23, 0.30, 0.75);
  ctf->AddRGBPoint(0.5, 0.87, 0.87, 0.87);
  ctf->AddRGBPoint(1.0, 0.71, 0.02, 0.15);
  vtkNew<vtkPiecewiseFunction> pwf; // a narrow spike, as a user draws in the editor
  pwf->AddPoint(0.0, 0.0);
  pwf->AddPoint(0.40, 0.02);
  pwf->AddPoint(0.44, 0.8);
  pwf->AddPoint(0.48, 0.02);
  pwf->AddPoint(1.0, 0.3);
  vtkNew<vtkTetraTransferFunction> tf;
  const double range[2] = { 0.0, 1.0 };
  ASSERT_TRUE(tf->Build(ctf, pwf, 0.5, range));
  ASSERT_FALSE(tf->GetPiecewiseLinear());
  ASSERT_GT(tf->GetNumberOfNodes(), vtkTetraTransferFunction::FineSamples);
  // Every opacity node is a node of the resampled function.
  for (double x : { 0.40, 0.44, 0.48 })
  {
    const std::vector<double>& s = tf->GetNodeScalars();
    EXPECT_TRUE(std::find(s.begin(), s.end(), x) != s.end()) << x;
  }
  const double maxLength = 0.3;
  const std::vector<float> samples = MakeSamples(maxLength, 11);
  const auto ex =
    Measure(gpu.Run(tf, vtkTetraGPUVolumeMapper::Exact, samples, range, maxLength), samples,
      [&](double sf, double sb, double L, double out[4]) { tf->IntegrateSegment(sf, sb, L, out); });
  Report("Exact over a resampled TF vs IntegrateSegment", ex);
  EXPECT_TRUE(ex.Finite);
  EXPECT_LT(ex.Max, 1e-4);
}
