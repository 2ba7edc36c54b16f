# tetra-bench (DESIGN section 6) and the method classes it shares with the image tests.
find_package(CLI11 QUIET CONFIG)
find_path(CLI11_INCLUDE_DIR CLI/CLI.hpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

set(_tv_bench_vtk
  VTK::CommonCore VTK::CommonDataModel VTK::CommonSystem VTK::FiltersCore
  VTK::RenderingCore VTK::RenderingVolume VTK::RenderingOpenGL2 VTK::RenderingVolumeOpenGL2
  VTK::ChartsCore VTK::ViewsContext2D VTK::RenderingContext2D VTK::RenderingContextOpenGL2
  VTK::RenderingFreeType VTK::IOImage VTK::InteractionStyle)

# The methods (one class each, tvBench*.cxx) and the harness: a small static library.
file(GLOB _tv_bench_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/tvBench*.cxx")
add_library(TetraVolumeBench STATIC ${_tv_bench_sources})
target_include_directories(TetraVolumeBench PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}" "${CLI11_INCLUDE_DIR}")
target_link_libraries(TetraVolumeBench PUBLIC TetraVolumeScenes TetraVolume::TetraVolume
  nlohmann_json::nlohmann_json ${_tv_bench_vtk})
target_compile_options(TetraVolumeBench PRIVATE -Wall -Wextra)

include("${CMAKE_CURRENT_LIST_DIR}/SortBench.cmake")

add_executable(tetra-bench tetra-bench.cxx)
target_link_libraries(tetra-bench PRIVATE TetraVolumeBench TetraVolumeSortBench)
target_compile_options(tetra-bench PRIVATE -Wall -Wextra)
vtk_module_autoinit(TARGETS TetraVolumeBench tetra-bench MODULES ${_tv_bench_vtk})

# The image tests of VTK's mappers against the reference reuse the method classes.
if (TARGET TestVTKMappersVsReference)
  target_link_libraries(TestVTKMappersVsReference PRIVATE TetraVolumeBench)
  vtk_module_autoinit(TARGETS TestVTKMappersVsReference MODULES ${_tv_bench_vtk})
endif ()
# TestVisibilitySortInVTKMapper compares VTK's mapper with our sort to the reference (it inits
# its modules itself).
if (TARGET TestVisibilitySortInVTKMapper)
  target_link_libraries(TestVisibilitySortInVTKMapper PRIVATE TetraVolumeBench)
endif ()

# tetra-bench end to end: a small run, then the JSON checked for the design's fields,
# status ok, nan_pixels 0, the tet count and the reference's rmse 0 (check_bench_json.cmake).
add_test(NAME tetra-bench.json
  COMMAND "${CMAKE_COMMAND}" "-DBENCH=$<TARGET_FILE:tetra-bench>"
    "-DOUT=${CMAKE_CURRENT_BINARY_DIR}/tetra-bench-test.json"
    -P "${CMAKE_CURRENT_SOURCE_DIR}/check_bench_json.cmake")
set_tests_properties(tetra-bench.json PROPERTIES TIMEOUT 300)
