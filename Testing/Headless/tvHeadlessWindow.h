// SPDX-License-Identifier: BSD-3-Clause
/**
 * @class tvHeadlessRenderWindow
 * @brief What the two headless windows (tvOSMesaWindow.cxx, tvEGLWindow.cxx) share: a
 *        vtkGenericOpenGLRenderWindow that makes and owns its own context, and the factory
 *        that returns one or nullptr.
 *
 * A subclass defines CreateContext(w, h) (false, with the library's LastError set, when no
 * context could be made) and Bind() (make its context current); everything else it needs from
 * VTK's generic window (mapped, direct, owning its context, ready to render) is set here.
 */
#ifndef tvHeadlessWindow_h
#define tvHeadlessWindow_h

#include "vtkGenericOpenGLRenderWindow.h"
#include "vtkNew.h"
#include "vtkSmartPointer.h"

#include <string>

class tvHeadlessRenderWindow : public vtkGenericOpenGLRenderWindow
{
public:
  vtkTypeMacro(tvHeadlessRenderWindow, vtkGenericOpenGLRenderWindow);

  void MakeCurrent() override { this->Bind(); }
  vtkTypeBool IsDirect() override { return 1; }

protected:
  explicit tvHeadlessRenderWindow(const char* name)
  {
    this->SetMapped(1);
    this->SetIsDirect(1);
    this->SetSupportsOpenGL(1);
    this->SetOwnContext(1);
    this->SetReadyForRendering(true);
    this->SetWindowName(name);
  }
  ~tvHeadlessRenderWindow() override = default;

  /// Make the window's context current; false when there is none or it fails.
  virtual bool Bind() = 0;

private:
  tvHeadlessRenderWindow(const tvHeadlessRenderWindow&) = delete;
  void operator=(const tvHeadlessRenderWindow&) = delete;
};

/// A `Window` (a tvHeadlessRenderWindow) of w x h pixels with its context made, or nullptr;
/// `lastError` is cleared first and says why after a failure.
template <class Window>
vtkSmartPointer<vtkRenderWindow> tvMakeHeadlessWindow(int w, int h, std::string& lastError)
{
  lastError.clear();
  vtkNew<Window> win;
  if (!win->CreateContext(w, h))
  {
    return nullptr;
  }
  return vtkSmartPointer<vtkRenderWindow>(win.GetPointer());
}

#endif
