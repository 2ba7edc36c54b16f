# Scripted regression tests in VTK's style (vtkmodules.test.Testing), run with the Python of
# ParaView's vtkmodules against the tetravolume package of this build.
#
# Test*.py that take --mapper run once per mapper in tvtesting.MAPPERS: VTK's own
# unstructured-grid mappers and the TetraVolume ones. A mapper this build does not have exits
# with 125, which ctest reports as "Not Run" (SKIP_RETURN_CODE), with the reason in the log.
# When a mapper class lands in the module it is tested here with no CMake change; its
# baselines (Testing/Baseline/TestTetraVolumeRender_<mapper>{,_edit}.png) must be added from
# a reviewed run (the failing test writes its image to build/Testing/Temporary).
if (NOT TARGET TetraVolumePython)
  return ()
endif ()

set(_tv_py_exe "${Python3_EXECUTABLE}")
set(_tv_py_env
  "PYTHONPATH=${CMAKE_BINARY_DIR}/${TETRAVOLUME_PYTHON_DESTINATION}:${CMAKE_CURRENT_SOURCE_DIR}"
  "LD_LIBRARY_PATH=${CMAKE_BINARY_DIR}/lib"
  "TETRAVOLUME_SOURCE_DIR=${CMAKE_SOURCE_DIR}"
  "VTK_DEBUG_LEAKS=0")
set(_tv_py_temp "${CMAKE_BINARY_DIR}/Testing/Temporary")
file(MAKE_DIRECTORY "${_tv_py_temp}")
set(_tv_py_args
  -D "${CMAKE_SOURCE_DIR}/Testing/Data"
  -B "${CMAKE_SOURCE_DIR}/Testing/Baseline"
  -T "${_tv_py_temp}")

# The mapper classes the parametrised tests run with (any of tvtesting.MAPPERS). VTK's Bunyk
# ray caster and ZSweep mappers are left out of ctest for time (4 to 9 s each on this
# machine); their baselines are committed and they pass when run by hand with --mapper.
set(TETRAVOLUME_TEST_MAPPERS
  vtkProjectedTetrahedraMapper
  vtkTetraVolumeMapper vtkOpenGLCellProjectionMapper vtkOpenGLTetraRayCastMapper)

function (tetravolume_add_python_test name script)
  add_test(NAME "${name}"
    COMMAND "${_tv_py_exe}" "${CMAKE_CURRENT_SOURCE_DIR}/${script}" ${ARGN} ${_tv_py_args}
    WORKING_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}")
  set_tests_properties("${name}" PROPERTIES
    ENVIRONMENT "${_tv_py_env}"
    SKIP_RETURN_CODE 125
    TIMEOUT 300
    LABELS "python")
endfunction ()

tetravolume_add_python_test(Python.TetraVolumeImport TestTetraVolumeImport.py)
tetravolume_add_python_test(Python.TetraMesh TestTetraMeshPython.py)
tetravolume_add_python_test(Python.StructuredToTetrahedra TestStructuredToTetrahedra.py)
tetravolume_add_python_test(Python.Example TestExampleScript.py)
tetravolume_add_python_test(Python.UserDataTemplate TestUserDataTemplate.py)
if (TARGET tetra-bench)
  tetravolume_add_python_test(Python.MeshFiles TestMeshFiles.py --bench $<TARGET_FILE:tetra-bench>)
else ()
  tetravolume_add_python_test(Python.MeshFiles TestMeshFiles.py)
endif ()
foreach (_m IN LISTS TETRAVOLUME_TEST_MAPPERS)
  tetravolume_add_python_test(Python.Render.${_m} TestTetraVolumeRender.py --mapper ${_m})
endforeach ()

# The ParaView plugin's pvbatch tests (Module/) are scripted tests too.
if (TARGET TetraVolumePlugin)
  include("${CMAKE_CURRENT_SOURCE_DIR}/PluginTests.cmake")
endif ()
