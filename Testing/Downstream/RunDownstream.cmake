# ctest driver (cmake -P): install the build into a prefix, then configure, build and run the
# downstream project against it. Variables: BUILD_DIR, SOURCE_DIR, PREFIX, WORK_DIR, VTK_DIR,
# MESH, TETS, GENERATOR.
foreach (_v IN ITEMS BUILD_DIR SOURCE_DIR PREFIX WORK_DIR VTK_DIR MESH TETS GENERATOR)
  if (NOT DEFINED ${_v})
    message(FATAL_ERROR "RunDownstream: ${_v} not set")
  endif ()
endforeach ()

function (tv_run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE _rc OUTPUT_VARIABLE _out ERROR_VARIABLE _err)
  message("${_out}${_err}")
  if (NOT _rc EQUAL 0)
    message(FATAL_ERROR "failed (${_rc}): ${ARGN}")
  endif ()
endfunction ()

file(REMOVE_RECURSE "${PREFIX}" "${WORK_DIR}")
tv_run("${CMAKE_COMMAND}" --install "${BUILD_DIR}" --prefix "${PREFIX}")
foreach (_f IN ITEMS
    lib/cmake/TetraVolume/TetraVolumeConfig.cmake
    lib/cmake/TetraVolume/TetraVolume-targets.cmake
    include/TetraVolume/vtkTetraMesh.h
    include/TetraVolume/vtkTetraVolumeCoreModule.h
    include/TetraVolume/vtkTetraVolumeIOModule.h
    include/TetraVolume/vtkTetraVolumeOpenGLModule.h
    include/TetraVolume/vtkTetraVolumeMapper.h)
  if (NOT EXISTS "${PREFIX}/${_f}")
    message(FATAL_ERROR "install is missing ${_f}")
  endif ()
endforeach ()
tv_run("${CMAKE_COMMAND}" -S "${SOURCE_DIR}" -B "${WORK_DIR}" -G "${GENERATOR}"
  -DCMAKE_BUILD_TYPE=Release "-DCMAKE_PREFIX_PATH=${PREFIX}" "-DVTK_DIR=${VTK_DIR}")
tv_run("${CMAKE_COMMAND}" --build "${WORK_DIR}")
# The installed library is found through the executable's RUNPATH (install prefix), not the
# build tree: the test's environment has no LD_LIBRARY_PATH into the build.
tv_run("${WORK_DIR}/tv-downstream" "${MESH}" "${TETS}")
tv_run("${WORK_DIR}/tv-downstream-compat" "${MESH}" "${TETS}")
