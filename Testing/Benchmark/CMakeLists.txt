# tetra-bench (docs/design.md section 6) and the method classes it shares with the image tests.
find_package(CLI11 QUIET CONFIG)
find_path(CLI11_INCLUDE_DIR CLI/CLI.hpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

set(_tv_bench_vtk
  VTK::CommonCore VTK::CommonDataModel VTK::CommonSystem VTK::FiltersCore
  VTK::RenderingCore VTK::RenderingVolume VTK::RenderingOpenGL2 VTK::RenderingVolumeOpenGL2
  VTK::ChartsCore VTK::ViewsContext2D VTK::RenderingContext2D VTK::RenderingContextOpenGL2
  VTK::RenderingFreeType VTK::IOImage VTK::InteractionStyle)

# The methods (one class each, tvBench*.cxx) and the harness, in two static libraries:
# TetraVolumeBenchMethods (the method table, the methods, the reference cache, the suite) and
# TetraVolumeBench (the harness tvBenchRun.cxx and the chart tvBenchChart.cxx, which make the
# render windows). The harness is compiled a second time with TV_OSMESA into
# TetraVolumeBenchOSMesa for tetra-bench-osmesa (windows from tvMakeOSMesaWindow).
file(GLOB _tv_bench_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/tvBench*.cxx")
set(_tv_bench_window_sources
  "${CMAKE_CURRENT_SOURCE_DIR}/tvBenchRun.cxx" "${CMAKE_CURRENT_SOURCE_DIR}/tvBenchChart.cxx")
list(REMOVE_ITEM _tv_bench_sources ${_tv_bench_window_sources})
add_library(TetraVolumeBenchMethods STATIC ${_tv_bench_sources})
target_include_directories(TetraVolumeBenchMethods PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}" "${CLI11_INCLUDE_DIR}")
target_link_libraries(TetraVolumeBenchMethods PUBLIC TetraVolumeScenes TetraVolume::OpenGL
  nlohmann_json::nlohmann_json ${_tv_bench_vtk})
target_compile_options(TetraVolumeBenchMethods PRIVATE -Wall -Wextra)

add_library(TetraVolumeBench STATIC ${_tv_bench_window_sources})
target_link_libraries(TetraVolumeBench PUBLIC TetraVolumeBenchMethods)
target_compile_options(TetraVolumeBench PRIVATE -Wall -Wextra)

include("${CMAKE_CURRENT_LIST_DIR}/SortBench.cmake")
target_link_libraries(TetraVolumeBenchMethods PUBLIC TetraVolumeSortBench)

add_executable(tetra-bench tetra-bench.cxx)
target_link_libraries(tetra-bench PRIVATE TetraVolumeBench TetraVolumeSortBench)
target_compile_options(tetra-bench PRIVATE -Wall -Wextra)
vtk_module_autoinit(TARGETS TetraVolumeBenchMethods TetraVolumeBench tetra-bench MODULES ${_tv_bench_vtk})

# tetra-bench-<backend> (tetra-bench --backend <backend> execs it): the same sources, rendering
# with no X server (docs/design.md section 7) in windows of <window_lib> (<define> set), which
# comes FIRST on the link line so that its GL resolves ahead of VTK's GL libraries; tetra-bench
# itself never links it, and finds the executable beside itself.
function(tv_add_headless_bench backend suffix define window_lib)
  if (NOT TARGET ${window_lib})
    return ()
  endif ()
  set(_lib TetraVolumeBench${suffix})
  add_library(${_lib} STATIC ${_tv_bench_window_sources})
  target_compile_definitions(${_lib} PRIVATE ${define})
  target_link_libraries(${_lib} PUBLIC ${window_lib} TetraVolumeBenchMethods)
  target_compile_options(${_lib} PRIVATE -Wall -Wextra)
  add_executable(tetra-bench-${backend} tetra-bench.cxx)
  target_compile_definitions(tetra-bench-${backend} PRIVATE ${define})
  target_link_libraries(tetra-bench-${backend} PRIVATE ${window_lib} ${_lib}
    TetraVolumeSortBench ${CMAKE_DL_LIBS})
  target_compile_options(tetra-bench-${backend} PRIVATE -Wall -Wextra)
  vtk_module_autoinit(TARGETS ${_lib} tetra-bench-${backend} MODULES ${_tv_bench_vtk})
  add_dependencies(tetra-bench tetra-bench-${backend})
endfunction ()
# OSMesa (libOSMesa); EGL (a GPU through EGL, else Mesa's surfaceless llvmpipe).
tv_add_headless_bench(osmesa OSMesa TV_OSMESA TetraVolumeOSMesa)
tv_add_headless_bench(egl EGL TV_EGL TetraVolumeEGL)
# TestVisibilitySortInVTKMapper compares VTK's mapper with our sort to the reference (it inits
# its modules itself).
if (TARGET TestVisibilitySortInVTKMapper)
  target_link_libraries(TestVisibilitySortInVTKMapper PRIVATE TetraVolumeBench)
endif ()

# The image tests of VTK's mappers against the reference and the soak reuse the method classes.
foreach (_t IN LISTS TETRAVOLUME_BENCH_TESTS)
  if (TARGET ${_t})
    target_link_libraries(${_t} PRIVATE TetraVolumeBench VTK::opengl)
    vtk_module_autoinit(TARGETS ${_t} MODULES ${_tv_bench_vtk})
  endif ()
endforeach ()

# tetra-bench end to end: a small run, then the JSON checked for the design's fields,
# status ok, nan_pixels 0, the tet count and the reference's rmse 0 (check_bench_json.cmake).
add_test(NAME tetra-bench.json
  COMMAND "${CMAKE_COMMAND}" "-DBENCH=$<TARGET_FILE:tetra-bench>"
    "-DOUT=${CMAKE_CURRENT_BINARY_DIR}/tetra-bench-test.json"
    -P "${CMAKE_CURRENT_SOURCE_DIR}/check_bench_json.cmake")
set_tests_properties(tetra-bench.json PROPERTIES TIMEOUT 300)

# --suite features on one variant: its suite block, verdicts and failure table
# (check_features_suite.cmake).
add_test(NAME tetra-bench.features-suite
  COMMAND "${CMAKE_COMMAND}" "-DBENCH=$<TARGET_FILE:tetra-bench>"
    "-DOUT=${CMAKE_CURRENT_BINARY_DIR}/tetra-bench-features.json"
    "-DMD=${CMAKE_CURRENT_BINARY_DIR}/tetra-bench-features.md"
    -P "${CMAKE_CURRENT_SOURCE_DIR}/check_features_suite.cmake")
set_tests_properties(tetra-bench.features-suite PROPERTIES TIMEOUT 300)

# --backend egl with no X server: the JSON names the GL it ran on, rc-exact matches the
# reference (check_egl_bench.cmake).
if (TARGET tetra-bench-egl)
  add_test(NAME tetra-bench.egl
    COMMAND "${CMAKE_COMMAND}" "-DBENCH=$<TARGET_FILE:tetra-bench>"
      "-DOUT=${CMAKE_CURRENT_BINARY_DIR}/tetra-bench-egl.json"
      -P "${CMAKE_CURRENT_SOURCE_DIR}/check_egl_bench.cmake")
  set_tests_properties(tetra-bench.egl PROPERTIES
    ENVIRONMENT_MODIFICATION "DISPLAY=unset:" TIMEOUT 400 LABELS "headless")
endif ()

# The GPU bundle (./run gpu-bundle) staged from this build: its libraries close tetra-bench-egl's
# closure but glibc and GLVND, gpu-check.sh stops on llvmpipe unless allowed, and its quick run
# works from the bundle alone (Testing/Headless/Bundle/check-bundle-stage.sh).
if (TARGET tetra-bench-egl)
  add_test(NAME Headless.GPUBundle
    COMMAND bash "${CMAKE_SOURCE_DIR}/Testing/Headless/Bundle/check-bundle-stage.sh"
      "${CMAKE_BINARY_DIR}" "${CMAKE_CURRENT_BINARY_DIR}/gpu-bundle-check")
  set_tests_properties(Headless.GPUBundle PROPERTIES
    ENVIRONMENT_MODIFICATION "DISPLAY=unset:" TIMEOUT 300 LABELS "headless")
endif ()

# --backend osmesa renders the same images as the X backend (Xvfb here) with no X server.
if (TARGET tetra-bench-osmesa)
  add_executable(tetra-bench-compare tetra-bench-compare.cxx)
  target_link_libraries(tetra-bench-compare PRIVATE TetraVolume::Core nlohmann_json::nlohmann_json)
  target_compile_options(tetra-bench-compare PRIVATE -Wall -Wextra)
  target_include_directories(tetra-bench-compare PRIVATE "${CMAKE_SOURCE_DIR}/Testing/Support")
  set(_tv_osm "${CMAKE_CURRENT_BINARY_DIR}/osmesa-vs-x")
  file(MAKE_DIRECTORY "${_tv_osm}")
  add_test(NAME tetra-bench.osmesa.XRun
    COMMAND "${CMAKE_COMMAND}" -DMODE=x "-DBENCH=$<TARGET_FILE:tetra-bench>" "-DDIR=${_tv_osm}"
      -P "${CMAKE_CURRENT_SOURCE_DIR}/check_osmesa_bench.cmake")
  set_tests_properties(tetra-bench.osmesa.XRun PROPERTIES
    FIXTURES_SETUP tvBenchOSMesaX TIMEOUT 400 LABELS "headless")
  add_test(NAME tetra-bench.osmesa
    COMMAND "${CMAKE_COMMAND}" -DMODE=osmesa "-DBENCH=$<TARGET_FILE:tetra-bench>"
      "-DCOMPARE=$<TARGET_FILE:tetra-bench-compare>" "-DDIR=${_tv_osm}"
      -P "${CMAKE_CURRENT_SOURCE_DIR}/check_osmesa_bench.cmake")
  set_tests_properties(tetra-bench.osmesa PROPERTIES
    FIXTURES_REQUIRED tvBenchOSMesaX ENVIRONMENT_MODIFICATION "DISPLAY=unset:" TIMEOUT 400
    LABELS "headless")
endif ()


# montage.py (what ./run demo writes beside the images): the tiles of a small run checked
# pixel for pixel against the images they are made of (test_montage.py).
if (Python3_EXECUTABLE)
  add_test(NAME tetra-bench.montage
    COMMAND "${Python3_EXECUTABLE}" "${CMAKE_CURRENT_SOURCE_DIR}/test_montage.py"
      "$<TARGET_FILE:tetra-bench>" "${CMAKE_CURRENT_SOURCE_DIR}/montage.py"
      "${CMAKE_CURRENT_BINARY_DIR}/montage-test")
  set_tests_properties(tetra-bench.montage PROPERTIES TIMEOUT 300)
endif ()
