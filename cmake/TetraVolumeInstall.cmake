# Install tree: the libraries and headers (vtk_module_build's rules), plus a CMake package so
# that a downstream project does
#   find_package(TetraVolume REQUIRED)
#   target_link_libraries(app PRIVATE TetraVolume::OpenGL)   # or TetraVolume::Core, ::IO
# TetraVolume::TetraVolume, the one module of earlier versions, is an INTERFACE target that
# links all three. (VTK_DIR / ParaView's VTK is found through the VTK_DIR recorded at build
# time unless the downstream project sets its own.) Testing/Downstream is such a project (ctest).
include_guard(GLOBAL)
include(CMakePackageConfigHelpers)

set(_tv_cmake_dest "${CMAKE_INSTALL_LIBDIR}/cmake/TetraVolume")
set(TETRAVOLUME_VTK_DIR_HINT "${VTK_DIR}")
# The compatibility target: all three modules under the old name, exported with them.
add_library(TetraVolume INTERFACE)
target_link_libraries(TetraVolume INTERFACE ${TETRAVOLUME_MODULES})
add_library(TetraVolume::TetraVolume ALIAS TetraVolume)
install(TARGETS TetraVolume EXPORT TetraVolume COMPONENT development)

# The VTK components the package must find: the modules' own dependencies, as their vtk.module
# files list them (so a dependency added there later needs no change here).
set(TETRAVOLUME_VTK_COMPONENTS)
foreach (_m IN LISTS TETRAVOLUME_MODULES)
  get_property(_tv_deps GLOBAL PROPERTY "_vtk_module_${_m}_depends")
  get_property(_tv_pdeps GLOBAL PROPERTY "_vtk_module_${_m}_private_depends")
  foreach (_d IN LISTS _tv_deps _tv_pdeps)
    if (_d MATCHES "^VTK::(.+)$")
      list(APPEND TETRAVOLUME_VTK_COMPONENTS "${CMAKE_MATCH_1}")
    endif ()
  endforeach ()
endforeach ()
list(REMOVE_DUPLICATES TETRAVOLUME_VTK_COMPONENTS)
list(JOIN TETRAVOLUME_VTK_COMPONENTS " " TETRAVOLUME_VTK_COMPONENTS)
configure_package_config_file(
  "${CMAKE_CURRENT_LIST_DIR}/TetraVolumeConfig.cmake.in"
  "${CMAKE_BINARY_DIR}/${_tv_cmake_dest}/TetraVolumeConfig.cmake"
  INSTALL_DESTINATION "${_tv_cmake_dest}")
write_basic_package_version_file(
  "${CMAKE_BINARY_DIR}/${_tv_cmake_dest}/TetraVolumeConfigVersion.cmake"
  VERSION "${PROJECT_VERSION}"
  COMPATIBILITY SameMinorVersion)
install(FILES
  "${CMAKE_BINARY_DIR}/${_tv_cmake_dest}/TetraVolumeConfig.cmake"
  "${CMAKE_BINARY_DIR}/${_tv_cmake_dest}/TetraVolumeConfigVersion.cmake"
  DESTINATION "${_tv_cmake_dest}"
  COMPONENT development)
