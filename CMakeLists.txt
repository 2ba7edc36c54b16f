cmake_minimum_required(VERSION 3.16)
project(TetraVolume VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if (NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif ()

option(BUILD_SHARED_LIBS "Build shared libraries (the ParaView plugin needs them)" ON)
option(TETRAVOLUME_WRAP_PYTHON "Python wrapping (package tetravolume)" ON)
option(TETRAVOLUME_BUILD_PLUGIN "ParaView plugin" ON)
option(TETRAVOLUME_BUILD_TESTING "Unit, image and scripted tests" ON)

# VTK: ParaView's own (Debian's paraview-dev) or any VTK >= 9.1 through VTK_DIR.
# hdf5 and netcdf are optional components that nothing here uses: naming them makes VTK's
# package find HDF5 and NetCDF, which VTK 9.3 (ParaView 5.13) needs for targets it links
# transitively (without them, generation stops at "VTK::hdf5 contains hdf5::hdf5 but the
# target was not found").
find_package(VTK 9.1 REQUIRED COMPONENTS
  CommonCore CommonDataModel CommonExecutionModel CommonMath CommonMisc CommonSystem CommonTransforms
  FiltersCore FiltersGeneral FiltersGeometry IOLegacy IOXML IOXMLParser IOImage IOParallel IOParallelXML ImagingCore
  RenderingCore RenderingVolume RenderingOpenGL2 RenderingVolumeOpenGL2 glew opengl
  ChartsCore ViewsContext2D RenderingContext2D RenderingContextOpenGL2
  RenderingFreeType InteractionStyle FiltersSources CommonComputationalGeometry
  OPTIONAL_COMPONENTS hdf5 netcdf)
message(STATUS "TetraVolume: VTK ${VTK_VERSION} from ${VTK_DIR}")

# TetGen (Debian libtet1.5-dev): library built with TETLIBRARY.
find_path(TETGEN_INCLUDE_DIR tetgen.h REQUIRED)
find_library(TETGEN_LIBRARY NAMES tet REQUIRED)

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bin")
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/lib")
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/lib")
include(GNUInstallDirs)

# Three VTK modules, each in the folder of its vtk.module (docs/design.md, "Modules"):
#   TetraVolume::Core    Rendering/Core    GL-free kernels and classes
#   TetraVolume::IO      IO                readers, writers, TetGen meshing (TetGen private)
#   TetraVolume::OpenGL  Rendering/OpenGL  the mappers and their shaders (depends on Core)
# as VTK separates RenderingVolume from RenderingVolumeOpenGL2: the dependencies each
# vtk.module lists are all its sources can link against.
include(cmake/TetraVolumeModule.cmake)
vtk_module_scan(
  MODULE_FILES
    "${CMAKE_SOURCE_DIR}/Rendering/Core/vtk.module"
    "${CMAKE_SOURCE_DIR}/IO/vtk.module"
    "${CMAKE_SOURCE_DIR}/Rendering/OpenGL/vtk.module"
  REQUEST_MODULES TetraVolume::Core TetraVolume::IO TetraVolume::OpenGL
  PROVIDES_MODULES _tv_modules
  HIDE_MODULES_FROM_CACHE ON)
vtk_module_build(
  MODULES ${_tv_modules}
  INSTALL_EXPORT TetraVolume
  CMAKE_DESTINATION "${CMAKE_INSTALL_LIBDIR}/cmake/TetraVolume"
  HEADERS_DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}/TetraVolume"
  VERSION "${PROJECT_VERSION}")
set(TETRAVOLUME_MODULES ${_tv_modules})

include(cmake/TetraVolumeInstall.cmake)
if (TETRAVOLUME_WRAP_PYTHON)
  include(cmake/TetraVolumePython.cmake)
endif ()
if (TETRAVOLUME_BUILD_PLUGIN)
  include(Module/Plugin.cmake)
endif ()
if (TETRAVOLUME_BUILD_TESTING)
  enable_testing()
  add_subdirectory(Testing)
endif ()
