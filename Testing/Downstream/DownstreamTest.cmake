# The install + find_package(TetraVolume) test (included from Testing/CMakeLists.txt).
if (TARGET TetraVolume::OpenGL)
  add_test(NAME TetraVolume.Downstream
    COMMAND "${CMAKE_COMMAND}"
      "-DBUILD_DIR=${CMAKE_BINARY_DIR}"
      "-DSOURCE_DIR=${CMAKE_CURRENT_LIST_DIR}"
      "-DPREFIX=${CMAKE_BINARY_DIR}/test-install"
      "-DWORK_DIR=${CMAKE_BINARY_DIR}/test-downstream"
      "-DVTK_DIR=${VTK_DIR}"
      "-DMESH=${CMAKE_CURRENT_LIST_DIR}/../Data/tetraMesh/tetraMesh.vtk"
      "-DTETS=160"
      "-DGENERATOR=${CMAKE_GENERATOR}"
      -P "${CMAKE_CURRENT_LIST_DIR}/RunDownstream.cmake")
  set_tests_properties(TetraVolume.Downstream PROPERTIES
    TIMEOUT 300 RUN_SERIAL ON LABELS "install"
    ENVIRONMENT "LD_LIBRARY_PATH=")
endif ()
