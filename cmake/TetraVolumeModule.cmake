# tetravolume_add_module(<module>): the sources of one TetraVolume module, globbed from the folder
# that holds its vtk.module (Rendering/Core, IO, Rendering/OpenGL; each folder's CMakeLists.txt
# calls this, as vtk_module_build adds the folder of each module).
#
# Public classes: one header and one source each, named after the class (vtk*.h / vtk*.cxx),
# installed and wrapped. Plain kernels shared by several classes (tv*.h / tv*.cxx) are private
# headers: seen by the other modules and the tests of this build (the folder is on the build
# interface's include path), neither installed nor wrapped. Shaders (shaders/*.glsl, if the
# folder has them) are embedded as strings with vtk_encode_string.
#
# Every module links with --no-undefined: a symbol that the module's own vtk.module
# dependencies do not provide (a GL call or a vtkOpenGL* class in Core, say) fails the link of
# that module, not of whatever executable links it later.
include_guard(GLOBAL)

function (tetravolume_add_module module)
  set(_dir "${CMAKE_CURRENT_SOURCE_DIR}")
  file(GLOB _sources CONFIGURE_DEPENDS "${_dir}/vtk*.cxx" "${_dir}/tv*.cxx")
  file(GLOB _headers CONFIGURE_DEPENDS "${_dir}/vtk*.h")
  file(GLOB _private_headers CONFIGURE_DEPENDS "${_dir}/tv*.h")

  file(GLOB _shader_files CONFIGURE_DEPENDS "${_dir}/shaders/*.glsl")
  foreach (_s IN LISTS _shader_files)
    vtk_encode_string(
      INPUT "${_s}"
      HEADER_OUTPUT _h
      SOURCE_OUTPUT _c)
    list(APPEND _sources "${_c}")
    list(APPEND _private_headers "${_h}")
  endforeach ()

  vtk_module_add_module(${module}
    SOURCES ${_sources}
    HEADERS ${_headers}
    PRIVATE_HEADERS ${_private_headers})
  vtk_module_compile_options(${module} PRIVATE -Wall -Wextra)
  # No fused multiply-adds where the build's flags would allow them (-march=native, say): the
  # CPU ray caster's walk relies on a vertex being transformed alike in every inlined copy
  # (tvCPUWalk.h), which a compiler free to fuse does not promise.
  if (CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    vtk_module_compile_options(${module} PRIVATE -ffp-contract=off)
  endif ()
  vtk_module_link_options(${module} PRIVATE "LINKER:--no-undefined")
endfunction ()
