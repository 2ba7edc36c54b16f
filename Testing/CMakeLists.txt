# Tests, the scene registry, the benchmark and the demo.
find_package(GTest REQUIRED)
include(GoogleTest)

set(TETRAVOLUME_DATA_DIR "${CMAKE_CURRENT_SOURCE_DIR}/Data")
set(TETRAVOLUME_CACHE_DIR "${CMAKE_BINARY_DIR}/cache")
file(MAKE_DIRECTORY "${TETRAVOLUME_CACHE_DIR}")

# The named scenes of the design (section 3), one definition for tests, benchmark and demo.
# Testing/Support's sources (tvVisibilityOrderChecker: the brute-force order check of the sort
# tests and the benchmark) are compiled with it; the .c files there are preload libraries.
file(GLOB _tv_scene_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/Scenes/*.cxx"
  "${CMAKE_CURRENT_SOURCE_DIR}/Support/*.cxx")
add_library(TetraVolumeScenes STATIC ${_tv_scene_sources})
target_include_directories(TetraVolumeScenes PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/Scenes" "${CMAKE_CURRENT_SOURCE_DIR}/Support")
target_compile_definitions(TetraVolumeScenes PUBLIC
  TETRAVOLUME_DATA_DIR="${TETRAVOLUME_DATA_DIR}"
  TETRAVOLUME_CACHE_DIR="${TETRAVOLUME_CACHE_DIR}")
target_link_libraries(TetraVolumeScenes PUBLIC TetraVolume::Core TetraVolume::IO
  VTK::CommonCore VTK::CommonDataModel VTK::RenderingCore VTK::RenderingVolume
  VTK::IOParallel VTK::IOLegacy VTK::IOXML VTK::FiltersCore VTK::FiltersGeneral VTK::FiltersSources
  VTK::CommonComputationalGeometry)
target_compile_options(TetraVolumeScenes PRIVATE -Wall -Wextra)

# GoogleTest: each Testing/Cxx/Test*.cxx is one executable; ctest counts every TEST.
# The tests that use the benchmark's method classes: Benchmark/CMakeLists.txt links them with
# TetraVolumeBench and initializes the VTK modules those need (one vtk_module_autoinit a target).
set(TETRAVOLUME_BENCH_TESTS TestVTKMappersVsReference TestSoak)
file(GLOB _tv_tests CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/Cxx/Test*.cxx")
foreach (_t IN LISTS _tv_tests)
  get_filename_component(_name "${_t}" NAME_WE)
  add_executable(${_name} "${_t}")
  target_link_libraries(${_name} PRIVATE TetraVolumeScenes TetraVolume::OpenGL
    GTest::gtest GTest::gtest_main
    VTK::RenderingOpenGL2 VTK::RenderingVolumeOpenGL2 VTK::InteractionStyle VTK::RenderingFreeType
    VTK::IOImage VTK::IOParallelXML)
  target_compile_options(${_name} PRIVATE -Wall -Wextra)
  # VTK's OpenGL overrides: its render window and its own volume mappers (the tests compare
  # with vtkProjectedTetrahedraMapper). TetraVolume::OpenGL does not bring the latter: it
  # does not use them.
  if (NOT _name IN_LIST TETRAVOLUME_BENCH_TESTS)
    vtk_module_autoinit(TARGETS ${_name} MODULES VTK::RenderingOpenGL2 VTK::RenderingVolumeOpenGL2)
  endif ()
  # A loaded machine runs VTK's ZSweep on bluntfin (a minute a frame when idle) several times slower.
  # NO_PRETTY_VALUES: a parameterized case is named by its suite's name generator (or index),
  # not by a print of its value.
  gtest_discover_tests(${_name} DISCOVERY_TIMEOUT 300 NO_PRETTY_VALUES PROPERTIES TIMEOUT 1500)
endforeach ()

# Headless (OSMesa) before the benchmark, which links TetraVolumeOSMesa for --backend osmesa.
add_subdirectory(Headless)
add_subdirectory(Benchmark)
add_subdirectory(Python)
include(Downstream/DownstreamTest.cmake)

# Layout rule: Rendering/Core and IO include nothing from GL, Rendering/OpenGL or Module.
add_test(NAME Layout.CoreAndIOAreGLFree
  COMMAND "${CMAKE_COMMAND}" -DROOT=${CMAKE_SOURCE_DIR} -P "${CMAKE_CURRENT_SOURCE_DIR}/CheckGLFree.cmake")

# Formatting rule: every C++ file as clang-format leaves it with .clang-format (VTK's style).
# Checked with clang-format 14 (Debian 12's): other versions format some constructs
# differently, so without it the test reports itself skipped. `./run format` applies it.
find_program(TETRAVOLUME_CLANG_FORMAT NAMES clang-format-14)
add_test(NAME Layout.Formatted
  COMMAND "${CMAKE_COMMAND}" -DROOT=${CMAKE_SOURCE_DIR}
    "-DCLANG_FORMAT=${TETRAVOLUME_CLANG_FORMAT}" -P "${CMAKE_CURRENT_SOURCE_DIR}/CheckFormat.cmake")
set_tests_properties(Layout.Formatted PROPERTIES SKIP_REGULAR_EXPRESSION "CheckFormat: skipped")
