# A downstream project, as a user of an installed TetraVolume writes it:
#   cmake -S . -B b -DCMAKE_PREFIX_PATH=<prefix> && cmake --build b && b/tv-downstream <mesh.vtk>
# tv-downstream links the modules it uses (Core, IO, OpenGL); tv-downstream-compat is the same
# program linked through TetraVolume::TetraVolume, the one-module name of earlier versions.
cmake_minimum_required(VERSION 3.16)
project(TetraVolumeDownstream LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)

find_package(TetraVolume REQUIRED COMPONENTS Core IO OpenGL)
find_package(VTK REQUIRED COMPONENTS IOLegacy ImagingCore)

add_executable(tv-downstream main.cxx)
target_link_libraries(tv-downstream PRIVATE
  TetraVolume::Core TetraVolume::IO TetraVolume::OpenGL VTK::IOLegacy VTK::ImagingCore)
vtk_module_autoinit(TARGETS tv-downstream
  MODULES TetraVolume::Core TetraVolume::IO TetraVolume::OpenGL VTK::IOLegacy VTK::ImagingCore)

add_executable(tv-downstream-compat main.cxx)
target_link_libraries(tv-downstream-compat PRIVATE
  TetraVolume::TetraVolume VTK::IOLegacy VTK::ImagingCore)
vtk_module_autoinit(TARGETS tv-downstream-compat MODULES VTK::IOLegacy VTK::ImagingCore)
