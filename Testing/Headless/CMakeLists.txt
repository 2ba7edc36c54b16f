# Headless rendering (docs/design.md section 7): the TetraVolumeOSMesa static library
# (tvMakeOSMesaWindow + the GLX shim) and the TetraVolumeEGL one (tvMakeEGLWindow + the same
# shim over eglGetProcAddress: a GPU with no X server), and their tests.
set(_tv_tmp "${CMAKE_BINARY_DIR}/Testing/Temporary")
file(MAKE_DIRECTORY "${_tv_tmp}")
set(_tv_render_libs TetraVolumeScenes TetraVolume::OpenGL
  VTK::RenderingOpenGL2 VTK::RenderingVolumeOpenGL2 VTK::RenderingVolume VTK::IOImage)
# The shim must be in the executable's dynamic symbol table to take precedence over
# libGLX's definitions for libGLEW (which is not on the executable's own link line).
set(_tv_shim_link_options
  "LINKER:--export-dynamic-symbol=glXGetProcAddressARB"
  "LINKER:--export-dynamic-symbol=glXGetProcAddress"
  "LINKER:--export-dynamic-symbol=glXGetCurrentDisplay"
  "LINKER:--export-dynamic-symbol=glXQueryVersion"
  "LINKER:--export-dynamic-symbol=glXGetClientString")

# EGL (libegl-dev: libEGL through GLVND; the vendor is libegl-mesa0 here, the GPU driver's on
# a GPU node). GL calls made directly go through GLVND's dispatch, which follows the current
# EGL context, so only the lookups need the shim.
find_package(OpenGL COMPONENTS EGL)
if (TARGET OpenGL::EGL)
  add_library(TetraVolumeEGL STATIC tvEGLWindow.cxx tvGLXShim.cxx)
  target_include_directories(TetraVolumeEGL PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")
  target_link_libraries(TetraVolumeEGL PUBLIC
    OpenGL::EGL VTK::RenderingOpenGL2 VTK::RenderingCore VTK::CommonCore ${CMAKE_DL_LIBS})
  target_link_options(TetraVolumeEGL INTERFACE ${_tv_shim_link_options})
  target_compile_options(TetraVolumeEGL PRIVATE -Wall -Wextra)

  add_executable(TestEGLRender TestEGLRender.cxx)
  target_link_libraries(TestEGLRender PRIVATE TetraVolumeEGL ${_tv_render_libs} VTK::opengl
    ${CMAKE_DL_LIBS})
  vtk_module_autoinit(TARGETS TestEGLRender MODULES VTK::RenderingOpenGL2
    VTK::RenderingVolumeOpenGL2)
  target_compile_options(TestEGLRender PRIVATE -Wall -Wextra)
  # No X server (ctest itself runs under xvfb-run): DISPLAY unset.
  add_test(NAME Headless.EGLRender
    COMMAND TestEGLRender --scene grid16 --size 128 --png "${_tv_tmp}/headless_grid16_egl")
  set_tests_properties(Headless.EGLRender PROPERTIES
    ENVIRONMENT_MODIFICATION "DISPLAY=unset:" TIMEOUT 120 LABELS "headless")
else ()
  message(STATUS "TetraVolume: no EGL (libegl-dev); no EGL headless backend")
endif ()

find_path(TETRAVOLUME_OSMESA_INCLUDE_DIR GL/osmesa.h)
find_library(TETRAVOLUME_OSMESA_LIBRARY NAMES OSMesa)
if (NOT TETRAVOLUME_OSMESA_INCLUDE_DIR OR NOT TETRAVOLUME_OSMESA_LIBRARY)
  message(STATUS "TetraVolume: OSMesa not found (libosmesa6-dev); no headless backend")
  return ()
endif ()

add_library(TetraVolumeOSMesa STATIC tvOSMesaWindow.cxx tvGLXShim.cxx)
target_include_directories(TetraVolumeOSMesa
  PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}"
  PRIVATE "${TETRAVOLUME_OSMESA_INCLUDE_DIR}")
# libOSMesa first: an executable linking this library gets libOSMesa ahead of VTK's GL
# libraries (libGL/libOpenGL), so direct GL calls bind to OSMesa too.
target_link_libraries(TetraVolumeOSMesa PUBLIC
  "${TETRAVOLUME_OSMESA_LIBRARY}" VTK::RenderingOpenGL2 VTK::RenderingCore VTK::CommonCore
  ${CMAKE_DL_LIBS})
target_link_options(TetraVolumeOSMesa INTERFACE ${_tv_shim_link_options})
target_compile_options(TetraVolumeOSMesa PRIVATE -Wall -Wextra)

# The same render through GLX (under Xvfb): the reference the OSMesa image is compared with.
add_executable(tvRenderXReference TestOSMesaRender.cxx)
target_link_libraries(tvRenderXReference PRIVATE ${_tv_render_libs})
vtk_module_autoinit(TARGETS tvRenderXReference MODULES VTK::RenderingOpenGL2
  VTK::RenderingVolumeOpenGL2)
target_compile_options(tvRenderXReference PRIVATE -Wall -Wextra)

add_executable(TestOSMesaRender TestOSMesaRender.cxx)
target_compile_definitions(TestOSMesaRender PRIVATE TV_OSMESA)
target_link_libraries(TestOSMesaRender PRIVATE TetraVolumeOSMesa ${_tv_render_libs} ${CMAKE_DL_LIBS})
vtk_module_autoinit(TARGETS TestOSMesaRender MODULES VTK::RenderingOpenGL2
  VTK::RenderingVolumeOpenGL2)
target_compile_options(TestOSMesaRender PRIVATE -Wall -Wextra)

add_test(NAME Headless.XReference
  COMMAND tvRenderXReference --scene grid16 --size 256
    --out "${_tv_tmp}/headless_grid16_x.raw" --png "${_tv_tmp}/headless_grid16_x.png")
set_tests_properties(Headless.XReference PROPERTIES
  FIXTURES_SETUP tvHeadlessReference TIMEOUT 120 LABELS "headless")
# DISPLAY= : no X server for this one (ctest itself runs under xvfb-run).
add_test(NAME Headless.OSMesaRender
  COMMAND TestOSMesaRender --scene grid16 --size 256
    --reference "${_tv_tmp}/headless_grid16_x.raw" --png "${_tv_tmp}/headless_grid16_osmesa.png")
set_tests_properties(Headless.OSMesaRender PROPERTIES
  FIXTURES_REQUIRED tvHeadlessReference ENVIRONMENT "DISPLAY=" TIMEOUT 120
  LABELS "headless")
