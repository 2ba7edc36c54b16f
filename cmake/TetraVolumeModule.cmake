# The sources of the TetraVolume::TetraVolume module (included from the generated module folder).
set(_tv "${TETRAVOLUME_SOURCE_DIR}")

# Public classes: one header and one source each.
set(_tv_core_classes
  vtkTetraMesh
  vtkTetraTransferFunction
  vtkTetraImageMetrics
)
set(_tv_io_classes
  vtkStructuredToTetrahedra
)
set(_tv_opengl_classes
)
# Plain (non-VTK) kernels shared by several classes: headers only, not wrapped.
set(_tv_private_headers
  "${_tv}/Rendering/Core/tvSegmentIntegration.h"
)
include("${_tv}/cmake/TetraVolumeSources.cmake" OPTIONAL)

set(_tv_sources)
set(_tv_headers)
foreach (_c IN LISTS _tv_core_classes)
  list(APPEND _tv_sources "${_tv}/Rendering/Core/${_c}.cxx")
  list(APPEND _tv_headers "${_tv}/Rendering/Core/${_c}.h")
endforeach ()
foreach (_c IN LISTS _tv_io_classes)
  list(APPEND _tv_sources "${_tv}/IO/${_c}.cxx")
  list(APPEND _tv_headers "${_tv}/IO/${_c}.h")
endforeach ()
foreach (_c IN LISTS _tv_opengl_classes)
  list(APPEND _tv_sources "${_tv}/Rendering/OpenGL/${_c}.cxx")
  list(APPEND _tv_headers "${_tv}/Rendering/OpenGL/${_c}.h")
endforeach ()
list(APPEND _tv_sources ${_tv_extra_sources})

# Shaders: embedded as strings with vtk_encode_string.
file(GLOB _tv_shader_files CONFIGURE_DEPENDS "${_tv}/Rendering/OpenGL/shaders/*.glsl")
set(_tv_shader_sources)
set(_tv_shader_headers)
foreach (_s IN LISTS _tv_shader_files)
  vtk_encode_string(
    INPUT "${_s}"
    EXPORT_SYMBOL "VTKTETRAVOLUME_NO_EXPORT"
    HEADER_OUTPUT _h
    SOURCE_OUTPUT _c)
  list(APPEND _tv_shader_sources "${_c}")
  list(APPEND _tv_shader_headers "${_h}")
endforeach ()

vtk_module_add_module(TetraVolume::TetraVolume
  SOURCES ${_tv_sources} ${_tv_shader_sources}
  HEADERS ${_tv_headers}
  PRIVATE_HEADERS ${_tv_private_headers} ${_tv_shader_headers})
vtk_module_include(TetraVolume::TetraVolume
  PUBLIC
    "$<BUILD_INTERFACE:${_tv}/Rendering/Core>"
    "$<BUILD_INTERFACE:${_tv}/Rendering/OpenGL>"
    "$<BUILD_INTERFACE:${_tv}/IO>"
  PRIVATE
    "${CMAKE_CURRENT_BINARY_DIR}"
    "${TETGEN_INCLUDE_DIR}")
vtk_module_definitions(TetraVolume::TetraVolume PRIVATE TETLIBRARY)
vtk_module_link(TetraVolume::TetraVolume PRIVATE "${TETGEN_LIBRARY}")
vtk_module_compile_options(TetraVolume::TetraVolume PRIVATE -Wall -Wextra)
