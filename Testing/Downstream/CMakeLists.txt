# A downstream project, as a user of an installed TetraVolume writes it:
#   cmake -S . -B b -DCMAKE_PREFIX_PATH=<prefix> && cmake --build b && b/tv-downstream <mesh.vtk>
cmake_minimum_required(VERSION 3.16)
project(TetraVolumeDownstream LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)

find_package(TetraVolume REQUIRED)
find_package(VTK REQUIRED COMPONENTS IOLegacy)

add_executable(tv-downstream main.cxx)
target_link_libraries(tv-downstream PRIVATE TetraVolume::TetraVolume VTK::IOLegacy)
vtk_module_autoinit(TARGETS tv-downstream MODULES TetraVolume::TetraVolume VTK::IOLegacy)
