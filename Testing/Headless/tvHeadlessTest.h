// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file  tvHeadlessTest.h
 * @brief The checks that TestEGLRender and TestOSMesaRender make before they render: no X
 *        server to fall back on, and the scene asked for.
 */
#ifndef tvHeadlessTest_h
#define tvHeadlessTest_h

#include "tvScenes.h"

#include <cstdlib>
#include <iostream>
#include <string>

/// True when DISPLAY is unset or empty; else false, saying so on stderr (a headless test must
/// not be able to fall back on an X server).
inline bool tvNoDisplay()
{
  const char* display = std::getenv("DISPLAY");
  if (display && *display)
  {
    std::cerr << "DISPLAY is set (" << display << "): this test must run without an X server\n";
    return false;
  }
  return true;
}

/// The scene `name` of the registry (tvScenes.h); false with the reason on stderr.
inline bool tvMakeTestScene(const std::string& name, tv::Scene& scene)
{
  std::string error;
  if (!tv::MakeScene(name, scene, error))
  {
    std::cerr << "scene " << name << ": " << error << "\n";
    return false;
  }
  return true;
}

#endif
