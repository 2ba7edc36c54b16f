// SPDX-License-Identifier: BSD-3-Clause
// The helpers the mappers share (Rendering/OpenGL): the camera frame against its closed form,
// the scene-depth copy against the depth it copies (single-sample and multisampled, fixed and
// float), buffer textures read back texel by texel, and the image composite against the
// "over" operator.
#include "tvCameraFrame.h"
#include "tvOpenGLBufferTexture.h"
#include "tvOpenGLImageComposite.h"
#include "tvOpenGLSceneDepth.h"

#include "vtkCamera.h"
#include "vtkMatrix4x4.h"
#include "vtkNew.h"
#include "vtkOpenGLFramebufferObject.h"
#include "vtkOpenGLQuadHelper.h"
#include "vtkOpenGLRenderWindow.h"
#include "vtkOpenGLShaderCache.h"
#include "vtkOpenGLState.h"
#include "vtkPixelBufferObject.h"
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkShaderProgram.h"
#include "vtkTextureObject.h"
#include "vtk_glew.h"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>
#include <vector>

namespace
{
constexpr int W = 40, H = 30; // the framebuffers of the GL tests

// An offscreen window whose context the GL tests use.
struct Context
{
  vtkNew<vtkRenderWindow> Window;
  vtkOpenGLRenderWindow* GL = nullptr;
  Context()
  {
    vtkNew<vtkRenderer> renderer;
    this->Window->AddRenderer(renderer);
    this->Window->SetOffScreenRendering(1);
    this->Window->SetSize(W, H);
    this->Window->Render(); // makes the context
    this->GL = vtkOpenGLRenderWindow::SafeDownCast(this->Window);
    this->GL->MakeCurrent();
  }
};

// p (x, y, z) through the row-major m, divided by w.
void Apply(const double m[16], const double p[3], double out[3])
{
  double h[4];
  for (int r = 0; r < 4; ++r)
  {
    h[r] = m[4 * r] * p[0] + m[4 * r + 1] * p[1] + m[4 * r + 2] * p[2] + m[4 * r + 3];
  }
  for (int k = 0; k < 3; ++k)
  {
    out[k] = h[k] / h[3];
  }
}
}

// Every pixel's ray starts on the near plane and ends on the far plane at that pixel, the
// matrices compose, and the shift and the volume's matrix place the mesh's frame in the world.
TEST(CameraFrame, RaysLandOnTheirPixelsInBothProjections)
{
  vtkNew<vtkRenderer> ren;
  vtkNew<vtkRenderWindow> win;
  win->SetSize(64, 40); // not square: the aspect ratio enters
  win->AddRenderer(ren);
  vtkCamera* cam = ren->GetActiveCamera();
  cam->SetPosition(3, -2, 5);
  cam->SetFocalPoint(0.2, 0.1, -0.3);
  cam->SetViewUp(0, 1, 0);
  cam->SetClippingRange(0.5, 20);
  vtkNew<vtkMatrix4x4> model;
  model->SetElement(0, 3, 1.5); // a translated, scaled volume
  model->SetElement(1, 1, 2.0);
  const double shift[3] = { 0.25, -0.5, 2.0 };
  for (int parallel = 0; parallel < 2; ++parallel)
  {
    cam->SetParallelProjection(parallel);
    tvCameraFrame f;
    ASSERT_TRUE(f.Compute(ren, model, shift));
    EXPECT_EQ(f.Parallel, parallel == 1);
    for (const double x : { -1.0, -0.3, 0.0, 0.7, 1.0 })
    {
      for (const double y : { -1.0, 0.4, 1.0 })
      {
        double nearP[3], farP[3], ndc[3];
        for (int k = 0; k < 3; ++k)
        {
          nearP[k] = f.NearO[k] + x * f.NearDx[k] + y * f.NearDy[k];
          farP[k] = f.FarO[k] + x * f.FarDx[k] + y * f.FarDy[k];
        }
        Apply(f.MeshToClip, nearP, ndc);
        EXPECT_NEAR(ndc[0], x, 1e-9);
        EXPECT_NEAR(ndc[1], y, 1e-9);
        EXPECT_NEAR(ndc[2], -1.0, 1e-9);
        Apply(f.MeshToClip, farP, ndc);
        EXPECT_NEAR(ndc[0], x, 1e-9);
        EXPECT_NEAR(ndc[1], y, 1e-9);
        EXPECT_NEAR(ndc[2], 1.0, 1e-9);
      }
    }
    // MeshToClip = ViewToClip * MeshToView; ClipToView inverts ViewToClip.
    vtkNew<vtkMatrix4x4> composed, identity;
    vtkMatrix4x4::Multiply4x4(f.ViewToClip, f.MeshToView, &composed->Element[0][0]);
    vtkMatrix4x4::Multiply4x4(f.ViewToClip, f.ClipToView, &identity->Element[0][0]);
    for (int i = 0; i < 16; ++i)
    {
      EXPECT_NEAR((&composed->Element[0][0])[i], f.MeshToClip[i], 1e-9) << i;
      EXPECT_NEAR((&identity->Element[0][0])[i], i % 5 == 0 ? 1.0 : 0.0, 1e-12) << i;
    }
    // The mesh's origin is the world point model * shift.
    const double origin[3] = { 0, 0, 0 };
    double world[3];
    Apply(f.MeshToWorld, origin, world);
    EXPECT_NEAR(world[0], 1.5 + shift[0], 1e-12);
    EXPECT_NEAR(world[1], 2.0 * shift[1], 1e-12);
    EXPECT_NEAR(world[2], shift[2], 1e-12);
    // The view direction is the camera's direction of projection, in eye space -z.
    EXPECT_NEAR(f.ViewDirection[0], 0.0, 1e-9);
    EXPECT_NEAR(f.ViewDirection[1], 0.0, 1e-9);
    EXPECT_NEAR(f.ViewDirection[2], -1.0, 1e-9);
    EXPECT_DOUBLE_EQ(f.ClipRange[0], 0.5);
    EXPECT_DOUBLE_EQ(f.ClipRange[1], 20.0);
  }
}

namespace
{
// A framebuffer made as VTK makes its render framebuffer (PopulateFramebuffer: textures, a
// depth of `depthBits` (24: fixed, 32: float), `samples` samples, optionally with stencil);
// its depth is 0.25 left of x = 13, 0.75 elsewhere, and 0.5 below y = 7 (scissored clears).
struct DepthSource
{
  vtkNew<vtkOpenGLFramebufferObject> FBO;
  DepthSource(vtkOpenGLRenderWindow* gl, int depthBits, int samples, bool stencil)
  {
    vtkOpenGLState* state = gl->GetState();
    this->FBO->SetContext(gl);
    EXPECT_TRUE(this->FBO->PopulateFramebuffer(
      W, H, true, 1, VTK_UNSIGNED_CHAR, true, depthBits, samples, stencil));
    this->FBO->Bind();
    this->FBO->ActivateDrawBuffers(1);
    state->vtkglViewport(0, 0, W, H);
    state->vtkglDepthMask(GL_TRUE);
    state->vtkglEnable(GL_SCISSOR_TEST);
    const int boxes[3][4] = { { 0, 0, W, H }, { 13, 0, W - 13, H }, { 0, 0, W, 7 } };
    const double depths[3] = { 0.25, 0.75, 0.5 };
    for (int b = 0; b < 3; ++b)
    {
      state->vtkglScissor(boxes[b][0], boxes[b][1], boxes[b][2], boxes[b][3]);
      state->vtkglClearDepth(depths[b]);
      state->vtkglClear(GL_DEPTH_BUFFER_BIT);
    }
    state->vtkglDisable(GL_SCISSOR_TEST);
  }
  static double Expected(int x, int y) { return y < 7 ? 0.5 : (x < 13 ? 0.25 : 0.75); }
};

// A depth texture's values, through a framebuffer it is attached to.
std::vector<float> ReadDepth(vtkOpenGLRenderWindow* gl, vtkTextureObject* depth)
{
  const int w = static_cast<int>(depth->GetWidth()), h = static_cast<int>(depth->GetHeight());
  std::vector<float> values(static_cast<size_t>(w) * h, -1.0f);
  vtkNew<vtkOpenGLFramebufferObject> fbo;
  fbo->SetContext(gl);
  gl->GetState()->PushFramebufferBindings();
  fbo->Bind();
  fbo->AddDepthAttachment(depth);
  fbo->DeactivateDrawBuffers();
  fbo->DeactivateReadBuffer();
  int extent[4] = { 0, w - 1, 0, h - 1 };
  vtkPixelBufferObject* pbo = fbo->DownloadDepth(extent, VTK_FLOAT);
  unsigned int dims[2] = { static_cast<unsigned int>(w), static_cast<unsigned int>(h) };
  vtkIdType inc[2] = { 0, 0 };
  EXPECT_TRUE(pbo && pbo->Download2D(VTK_FLOAT, values.data(), dims, 1, inc));
  if (pbo)
  {
    pbo->Delete();
  }
  gl->GetState()->PopFramebufferBindings();
  fbo->ReleaseGraphicsResources(gl);
  return values;
}
}

// The copy holds the source's depth at the viewport's offset, whatever the source's format
// and samples, and leaves the framebuffer bindings (and vtkOpenGLState's record of them) as
// they were.
TEST(SceneDepth, CopiesTheViewportOfAnyDepthFormat)
{
  Context c;
  tvOpenGLSceneDepth copy;
  const int origin[2] = { 5, 3 }, size[2] = { 28, 20 };
  const struct
  {
    int Bits;
    bool Stencil;
  } formats[3] = { { 24, false }, { 32, false }, { 24, true } };
  for (const auto& format : formats)
  {
    for (const int samples : { 0, 4 })
    {
      SCOPED_TRACE(std::to_string(format.Bits) + "-bit depth" +
        (format.Stencil ? " with stencil, " : ", ") + std::to_string(samples) + " samples");
      vtkOpenGLState* state = c.GL->GetState();
      state->PushFramebufferBindings();
      DepthSource source(c.GL, format.Bits, samples, format.Stencil);
      const unsigned int sourceHandle = source.FBO->GetFBOIndex();
      std::string error;
      ASSERT_TRUE(copy.Copy(c.GL, origin, size, error)) << error;
      int draw = -1, read = -1; // what the GL says (vtkOpenGLState does not cache these)
      state->vtkglGetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &draw);
      state->vtkglGetIntegerv(GL_READ_FRAMEBUFFER_BINDING, &read);
      unsigned int cachedDraw = 0, cachedBuffer = 0;
      state->GetCurrentDrawFramebufferState(cachedDraw, cachedBuffer);
      EXPECT_EQ(static_cast<unsigned int>(draw), sourceHandle);
      EXPECT_EQ(static_cast<unsigned int>(read), sourceHandle);
      EXPECT_EQ(cachedDraw, sourceHandle);
      const std::vector<float> d = ReadDepth(c.GL, copy.GetTexture());
      ASSERT_EQ(d.size(), static_cast<size_t>(size[0]) * size[1]);
      int wrong = 0;
      for (int j = 0; j < size[1]; ++j)
      {
        for (int i = 0; i < size[0]; ++i)
        {
          const double want = DepthSource::Expected(i + origin[0], j + origin[1]);
          wrong += std::fabs(d[static_cast<size_t>(j) * size[0] + i] - want) > 1e-6 ? 1 : 0;
        }
      }
      EXPECT_EQ(wrong, 0);
      state->PopFramebufferBindings();
    }
  }
  copy.ReleaseGraphicsResources(c.Window);
}

namespace
{
// Writes texel i = y * W + x of the buffer textures into a float target: (float4, int, byte).
const char* FetchFS = R"(//VTK::System::Dec
uniform samplerBuffer tvFloats;
uniform isamplerBuffer tvInts;
uniform samplerBuffer tvBytes;
uniform int tvCount;
in vec2 texCoord;
//VTK::Output::Dec
void main()
{
  int i = int(gl_FragCoord.y) * 40 + int(gl_FragCoord.x);
  if (i >= tvCount || texCoord.x < 0.0) { discard; }
  vec4 f = texelFetch(tvFloats, i);
  gl_FragData[0] = vec4(f.x + f.y + f.z + f.w, float(texelFetch(tvInts, i).r),
    texelFetch(tvBytes, i).r * 255.0, 1.0);
}
)";

// A W x H RGBA32F target in a framebuffer, cleared to `clear`.
struct FloatTarget
{
  vtkNew<vtkOpenGLFramebufferObject> FBO;
  vtkNew<vtkTextureObject> Color;
  FloatTarget(vtkOpenGLRenderWindow* gl, const float clear[4])
  {
    this->Color->SetContext(gl);
    this->Color->SetInternalFormat(GL_RGBA32F);
    this->Color->SetFormat(GL_RGBA);
    EXPECT_TRUE(this->Color->Allocate2D(W, H, 4, VTK_FLOAT));
    this->FBO->SetContext(gl);
    this->FBO->Bind();
    this->FBO->AddColorAttachment(0, this->Color);
    this->FBO->ActivateDrawBuffers(1);
    vtkOpenGLState* state = gl->GetState();
    state->vtkglViewport(0, 0, W, H);
    state->vtkglDisable(GL_SCISSOR_TEST);
    state->vtkglClearColor(clear[0], clear[1], clear[2], clear[3]);
    state->vtkglClear(GL_COLOR_BUFFER_BIT);
  }
};
}

// Each upload reads back texel by texel in its own type; a second upload of another length
// re-makes the texture, one of the same length replaces the values.
TEST(BufferTexture, TexelsReadBackAsUploaded)
{
  Context c;
  tvOpenGLBufferTexture floats, ints, bytes;
  std::unique_ptr<vtkOpenGLQuadHelper> quad(new vtkOpenGLQuadHelper(c.GL, nullptr, FetchFS, ""));
  ASSERT_NE(quad->Program, nullptr);
  for (const int n : { 1000, 1200, 1200 })
  {
    SCOPED_TRACE(n);
    std::vector<float> f(4 * n);
    std::vector<int32_t> k(n);
    std::vector<unsigned char> b(n);
    for (int i = 0; i < n; ++i)
    {
      for (int q = 0; q < 4; ++q)
      {
        f[4 * i + q] = 0.25f * static_cast<float>((i * 7 + q * n) % 97);
      }
      k[i] = (i * 31 + n) % 100003 - 5000;
      b[i] = static_cast<unsigned char>((i * 13 + n) % 256);
    }
    std::string error;
    ASSERT_TRUE(floats.Upload(c.GL, f, 4, "floats", error)) << error;
    ASSERT_TRUE(ints.Upload(c.GL, k, 1, "ints", error)) << error;
    ASSERT_TRUE(bytes.Upload(c.GL, b.data(), b.size(), "bytes", error)) << error;
    EXPECT_EQ(floats.GetBytes(), f.size() * sizeof(float));
    EXPECT_EQ(ints.GetBytes(), k.size() * sizeof(int32_t));
    EXPECT_EQ(bytes.GetBytes(), b.size());
    vtkOpenGLState* state = c.GL->GetState();
    state->PushFramebufferBindings();
    const float clear[4] = { -1, -1, -1, -1 };
    FloatTarget target(c.GL, clear);
    c.GL->GetShaderCache()->ReadyShaderProgram(quad->Program);
    floats.Bind(quad->Program, "tvFloats");
    ints.Bind(quad->Program, "tvInts");
    bytes.Bind(quad->Program, "tvBytes");
    quad->Program->SetUniformi("tvCount", n);
    state->vtkglDisable(GL_BLEND);
    state->vtkglDisable(GL_DEPTH_TEST);
    quad->Render();
    bytes.Unbind();
    ints.Unbind();
    floats.Unbind();
    std::vector<float> out;
    tvOpenGLImageComposite::Read(c.GL, target.FBO, target.Color, out);
    state->PopFramebufferBindings();
    ASSERT_EQ(out.size(), static_cast<size_t>(4 * W * H));
    int wrong = 0;
    for (int i = 0; i < W * H; ++i)
    {
      const bool in = i < n;
      const double sum = in ? f[4 * i] + f[4 * i + 1] + f[4 * i + 2] + f[4 * i + 3] : -1.0;
      wrong += std::fabs(out[4 * i] - sum) > 1e-5 ? 1 : 0;
      wrong += out[4 * i + 1] != (in ? static_cast<float>(k[i]) : -1.0f) ? 1 : 0;
      wrong += std::fabs(out[4 * i + 2] - (in ? b[i] : -1.0)) > 1e-3 ? 1 : 0;
    }
    EXPECT_EQ(wrong, 0);
  }
  quad->ReleaseGraphicsResources(c.Window);
  for (auto* t : { &floats, &ints, &bytes })
  {
    t->ReleaseGraphicsResources(c.Window);
  }
}

// The composite is premultiplied "over" inside the viewport and nothing outside it, and it
// leaves the blend and depth state as it found it.
TEST(ImageComposite, PremultipliedOverInsideTheViewport)
{
  Context c;
  const int origin[2] = { 6, 4 }, size[2] = { 20, 16 };
  std::vector<float> image(4 * size[0] * size[1]);
  for (int i = 0; i < size[0] * size[1]; ++i)
  {
    const float a = static_cast<float>(i % 11) / 10.0f;
    image[4 * i] = 0.5f * a;
    image[4 * i + 1] = 0.25f * a;
    image[4 * i + 2] = a;
    image[4 * i + 3] = a;
  }
  vtkNew<vtkTextureObject> tex;
  tex->SetContext(c.GL);
  tex->SetMinificationFilter(vtkTextureObject::Nearest);
  tex->SetMagnificationFilter(vtkTextureObject::Nearest);
  ASSERT_TRUE(tex->Create2DFromRaw(size[0], size[1], 4, VTK_FLOAT, image.data()));
  vtkOpenGLState* state = c.GL->GetState();
  state->PushFramebufferBindings();
  const float bg[4] = { 0.2f, 0.4f, 0.6f, 1.0f };
  FloatTarget target(c.GL, bg);
  state->vtkglDisable(GL_BLEND);
  state->vtkglEnable(GL_DEPTH_TEST);
  tvOpenGLImageComposite composite;
  std::string error;
  ASSERT_TRUE(composite.Blend(c.GL, tex, origin, size, error)) << error;
  EXPECT_FALSE(state->GetEnumState(GL_BLEND));
  EXPECT_TRUE(state->GetEnumState(GL_DEPTH_TEST));
  int vp[4];
  state->vtkglGetIntegerv(GL_VIEWPORT, vp);
  EXPECT_EQ(vp[2], W);
  EXPECT_EQ(vp[3], H);
  std::vector<float> out;
  tvOpenGLImageComposite::Read(c.GL, target.FBO, target.Color, out);
  state->PopFramebufferBindings();
  int wrong = 0;
  for (int y = 0; y < H; ++y)
  {
    for (int x = 0; x < W; ++x)
    {
      const int i = x - origin[0], j = y - origin[1];
      const bool in = i >= 0 && j >= 0 && i < size[0] && j < size[1];
      const float* s = in ? &image[4 * (j * size[0] + i)] : nullptr;
      for (int k = 0; k < 4; ++k)
      {
        const double want = in ? s[k] + (1.0 - s[3]) * bg[k] : bg[k];
        wrong += std::fabs(out[4 * (y * W + x) + k] - want) > 1e-6 ? 1 : 0;
      }
    }
  }
  EXPECT_EQ(wrong, 0);
  composite.ReleaseGraphicsResources(c.Window);
  tex->ReleaseGraphicsResources(c.Window);
}
