# Python wrapping of the three modules (TetraVolume::Core, ::IO, ::OpenGL) into the package
# `tetravolume`, one extension module each (tetravolume.vtkTetraVolumeCore, ...IO, ...OpenGL),
# whose classes tetravolume/__init__.py gathers; and the install rules that make the build
# usable from a prefix (libraries, headers, CMake package, Python).
#
# Build tree:   build/lib/python3.11/site-packages/tetravolume/{__init__.py,vtkTetraVolume*.so}
# Install tree: <prefix>/lib/python3.11/site-packages/tetravolume/...
# `./run env` prints the PYTHONPATH / LD_LIBRARY_PATH / PV_PLUGIN_PATH for the build tree.
#
# Every public header of the modules (Rendering/Core, Rendering/OpenGL, IO: vtk*.h) is wrapped;
# a class added there later (the GPU mappers) is wrapped with no change here. Members the
# wrapper cannot express (nested structs such as vtkTetraMesh::Report, std::vector, raw
# pointers without a size hint, constexpr arrays) are skipped by vtkWrapPython; the class
# itself stays importable. Testing/Python/TestTetraVolumeImport.py checks that.

# The Python of ParaView's vtkmodules is Debian's /usr/bin/python3 (3.11), not whatever
# `python3` the PATH finds first (a pyenv Python would give an ABI-mismatched module).
if (NOT DEFINED Python3_EXECUTABLE AND EXISTS "/usr/bin/python3")
  set(Python3_EXECUTABLE "/usr/bin/python3" CACHE FILEPATH "Python for the tetravolume package")
endif ()
find_package(VTK REQUIRED COMPONENTS Python WrappingPythonCore)

vtk_module_python_default_destination(TETRAVOLUME_PYTHON_DESTINATION)
set(TETRAVOLUME_PYTHON_DESTINATION "${TETRAVOLUME_PYTHON_DESTINATION}" CACHE INTERNAL "")
set(TETRAVOLUME_PYTHON_PACKAGE_DIR "${CMAKE_BINARY_DIR}/${TETRAVOLUME_PYTHON_DESTINATION}/tetravolume"
  CACHE INTERNAL "tetravolume package in the build tree")

vtk_module_wrap_python(
  MODULES ${TETRAVOLUME_MODULES}
  TARGET TetraVolume::TetraVolumePython
  WRAPPED_MODULES _tv_wrapped_modules
  PYTHON_PACKAGE "tetravolume"
  MODULE_DESTINATION "${TETRAVOLUME_PYTHON_DESTINATION}"
  LIBRARY_DESTINATION "${CMAKE_INSTALL_LIBDIR}"
  CMAKE_DESTINATION "${CMAKE_INSTALL_LIBDIR}/cmake/TetraVolume"
  HEADERS_DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}/TetraVolume"
  INSTALL_HEADERS OFF
  BUILD_STATIC OFF
  INTERPRETER DISABLE)
if (NOT _tv_wrapped_modules)
  message(FATAL_ERROR "TetraVolume: vtk_module_wrap_python wrapped nothing")
endif ()

# The package's __init__.py: the three wrapped modules plus the VTK rendering modules whose
# object factories the mappers need (OpenGL2 render window, volume mappers).
configure_file("${CMAKE_SOURCE_DIR}/cmake/tetravolume_init.py"
  "${TETRAVOLUME_PYTHON_PACKAGE_DIR}/__init__.py" COPYONLY)
configure_file("${CMAKE_SOURCE_DIR}/cmake/tetravolume_meshfile.py"
  "${TETRAVOLUME_PYTHON_PACKAGE_DIR}/meshfile.py" COPYONLY)
install(FILES "${TETRAVOLUME_PYTHON_PACKAGE_DIR}/__init__.py" "${TETRAVOLUME_PYTHON_PACKAGE_DIR}/meshfile.py"
  DESTINATION "${TETRAVOLUME_PYTHON_DESTINATION}/tetravolume"
  COMPONENT python)

include("${CMAKE_CURRENT_LIST_DIR}/TetraVolumeInstall.cmake")
