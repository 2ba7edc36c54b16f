# The sources of the TetraVolume::TetraVolume module (included from the generated module folder).
set(_tv "${TETRAVOLUME_SOURCE_DIR}")

# Public classes: one header and one source each, named after the class (vtk*.h / vtk*.cxx).
# Plain kernels shared by several classes (tv*.h / tv*.cxx) are private and not wrapped.
set(_tv_sources)
set(_tv_headers)
set(_tv_private_headers)
foreach (_dir IN ITEMS Rendering/Core IO Rendering/OpenGL)
  file(GLOB _cxx CONFIGURE_DEPENDS "${_tv}/${_dir}/vtk*.cxx" "${_tv}/${_dir}/tv*.cxx")
  file(GLOB _h CONFIGURE_DEPENDS "${_tv}/${_dir}/vtk*.h")
  file(GLOB _ph CONFIGURE_DEPENDS "${_tv}/${_dir}/tv*.h")
  list(APPEND _tv_sources ${_cxx})
  list(APPEND _tv_headers ${_h})
  list(APPEND _tv_private_headers ${_ph})
endforeach ()

# Shaders: embedded as strings with vtk_encode_string.
file(GLOB _tv_shader_files CONFIGURE_DEPENDS "${_tv}/Rendering/OpenGL/shaders/*.glsl")
set(_tv_shader_sources)
set(_tv_shader_headers)
foreach (_s IN LISTS _tv_shader_files)
  vtk_encode_string(
    INPUT "${_s}"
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
