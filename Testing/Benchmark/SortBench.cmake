# The visibility sort benchmark: a library for tetra-bench (--sort calls
# tvRunSortBench) and the standalone tetra-sort-bench. Include this file from
# Testing/Benchmark/CMakeLists.txt: include(${CMAKE_CURRENT_LIST_DIR}/SortBench.cmake)
find_package(nlohmann_json REQUIRED)
find_package(CLI11 REQUIRED)

add_library(TetraVolumeSortBench STATIC "${CMAKE_CURRENT_LIST_DIR}/tvSortBench.cxx")
target_include_directories(TetraVolumeSortBench PUBLIC "${CMAKE_CURRENT_LIST_DIR}")
target_link_libraries(TetraVolumeSortBench PUBLIC TetraVolumeScenes TetraVolume::Core
  VTK::CommonCore VTK::RenderingCore nlohmann_json::nlohmann_json)
target_compile_options(TetraVolumeSortBench PRIVATE -Wall -Wextra)

add_executable(tetra-sort-bench "${CMAKE_CURRENT_LIST_DIR}/tetra-sort-bench.cxx")
target_link_libraries(tetra-sort-bench PRIVATE TetraVolumeSortBench CLI11::CLI11)
target_compile_options(tetra-sort-bench PRIVATE -Wall -Wextra)
set_target_properties(tetra-sort-bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bin")
