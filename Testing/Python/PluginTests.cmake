# pvbatch tests of the ParaView plugin (included from Testing/Python/CMakeLists.txt when the
# plugin target exists). Serial first (its screenshot is the parallel test's reference).
find_program(TETRAVOLUME_PVBATCH pvbatch HINTS /usr/bin)
if (NOT TETRAVOLUME_PVBATCH)
  message(STATUS "TetraVolume: no pvbatch; plugin tests not added")
  return ()
endif ()
set(_tv_plugin_script "${CMAKE_CURRENT_SOURCE_DIR}/TestPluginTetraVolume.py")
# ParaView 5.11 exchanges data between ranks as raw appended XML, which an expat with reparse
# deferral (Debian 12's libexpat1 2.5.0-1+deb12u2) cannot parse; the parallel tests preload
# the library that turns it off, as a parallel user must (Testing/Support/tvExpatNoReparseDeferral.c).
add_library(tvExpatNoReparseDeferral SHARED "${CMAKE_SOURCE_DIR}/Testing/Support/tvExpatNoReparseDeferral.c")
target_link_libraries(tvExpatNoReparseDeferral PRIVATE ${CMAKE_DL_LIBS})
set_target_properties(tvExpatNoReparseDeferral PROPERTIES LIBRARY_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/lib")
set(_tv_expat_preload "LD_PRELOAD=$<TARGET_FILE:tvExpatNoReparseDeferral>")
set(_tv_plugin_serial_png "${_tv_py_temp}/TestPluginTetraVolume.png")
set(_tv_plugin_common --data "${CMAKE_SOURCE_DIR}/Testing/Data")

add_test(NAME Plugin.Serial
  COMMAND "${TETRAVOLUME_PVBATCH}" "${_tv_plugin_script}"
    --plugin "$<TARGET_FILE:TetraVolumePlugin>" ${_tv_plugin_common}
    --out "${_tv_plugin_serial_png}"
    --baseline "${CMAKE_SOURCE_DIR}/Testing/Baseline/TestPluginTetraVolume.png")
# PV_PLUGIN_PATH empty: LoadPlugin is what loads it here.
set_tests_properties(Plugin.Serial PROPERTIES
  ENVIRONMENT "PV_PLUGIN_PATH=" FIXTURES_SETUP tvPluginSerial TIMEOUT 300 LABELS "plugin")

add_test(NAME Plugin.Autoload
  COMMAND "${TETRAVOLUME_PVBATCH}" "${_tv_plugin_script}" ${_tv_plugin_common}
    --out "${_tv_py_temp}/TestPluginTetraVolumeAutoload.png")
set_tests_properties(Plugin.Autoload PROPERTIES
  ENVIRONMENT "PV_PLUGIN_PATH=${TETRAVOLUME_PLUGIN_DIR}" TIMEOUT 240 LABELS "plugin")

# mpirun -np 2 pvbatch: Debian's mpi-default-bin is Open MPI, which refuses root without
# --allow-run-as-root (and the two OMPI_ variables) and needs --oversubscribe where fewer
# than 2 slots are free.
find_program(TETRAVOLUME_MPIEXEC NAMES mpiexec mpirun)
if (TETRAVOLUME_MPIEXEC)
  execute_process(COMMAND "${TETRAVOLUME_MPIEXEC}" --version
    OUTPUT_VARIABLE _tv_mpi_version ERROR_QUIET)
  set(_tv_mpi_flags)
  if (_tv_mpi_version MATCHES "Open MPI|OpenRTE")
    set(_tv_mpi_flags --allow-run-as-root --oversubscribe)
  endif ()
  add_test(NAME Plugin.MPI2
    COMMAND "${TETRAVOLUME_MPIEXEC}" ${_tv_mpi_flags} -np 2
      "${TETRAVOLUME_PVBATCH}" "${_tv_plugin_script}"
      --plugin "$<TARGET_FILE:TetraVolumePlugin>" ${_tv_plugin_common}
      --parallel --reference "${_tv_plugin_serial_png}"
      --out "${_tv_py_temp}/TestPluginTetraVolumeMPI2.png")
  set_tests_properties(Plugin.MPI2 PROPERTIES
    ENVIRONMENT "PV_PLUGIN_PATH=;OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;${_tv_expat_preload}"
    FIXTURES_REQUIRED tvPluginSerial PROCESSORS 2 TIMEOUT 400 LABELS "plugin;mpi")
else ()
  message(STATUS "TetraVolume: no mpiexec; Plugin.MPI2 not added")
endif ()

# Data distributed before the view sees it (TestPluginParallel.py): a torus shell written as
# a .pvtu of 3 pieces interleaved in runs of 7 cells, read in parallel, or dealt out over the
# ranks by a Programmable Source; each Method against the serial image of the whole mesh
# (200x200). Plugin.Parallel.Data (serial) also checks the CPU Ray Cast window against the
# exact reference (the tetravolume package's vtkTetraReferenceRenderer) and that Auto on a
# software GL draws with the CPU ray caster; Plugin.MPI2.Pvtu.CPU runs CPU Ray Cast and Auto
# on 2 ranks, Plugin.MPI3.Dealt Cell Projection and CPU Ray Cast on 3. Bounds: the script's defaults, RMSE <= 0.005 and at most 0.5% of the pixels off
# by > 2/255. The views render with FXAA off: ParaView 5.11 applies the view's FXAA (on by
# default) to the composited image of a parallel render and not to a serial one, which was
# the whole of the earlier 1.4% to 2.2% of pixels off, along the silhouettes. Measured
# without it (a 2-core machine, load 9 to 12): np 2 GPU methods rmse 0.00052, max 12/255,
# 0.06% of pixels off; np 3 rmse 0.00135, max 18/255, 0.33% (along one kd-tree plane and a
# stretch of silhouette); CPU Ray Cast np 2 rmse 0.00036, max 2/255, 0%.
# Plugin.MPI3.Pvtu renders 10 times per Method (Ray Cast and Cell Projection) in one mpirun,
# each time with a new view and representation (the redistribution crash it guards against
# struck about one run in four). mpirun --timeout and the ctest TIMEOUT turn a hang into a
# failure (bounds of a few minutes: a loaded 2-core machine ran 10 repeats in about 200 s).
set(_tv_par_script "${CMAKE_CURRENT_SOURCE_DIR}/TestPluginParallel.py")
set(_tv_par_dir "${_tv_py_temp}/PluginParallel")
add_test(NAME Plugin.Parallel.Data
  COMMAND "${TETRAVOLUME_PVBATCH}" "${_tv_par_script}"
    --plugin "$<TARGET_FILE:TetraVolumePlugin>" --write "${_tv_par_dir}")
set_tests_properties(Plugin.Parallel.Data PROPERTIES
  ENVIRONMENT "PV_PLUGIN_PATH=;PYTHONPATH=${CMAKE_BINARY_DIR}/${TETRAVOLUME_PYTHON_DESTINATION}"
  FIXTURES_SETUP tvPluginParallel TIMEOUT 300 LABELS "plugin")
if (TETRAVOLUME_MPIEXEC)
  set(_tv_par_env "PV_PLUGIN_PATH=;OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;${_tv_expat_preload}")
  function (tetravolume_add_parallel_test name np timeout)
    add_test(NAME "${name}"
      COMMAND "${TETRAVOLUME_MPIEXEC}" ${_tv_mpi_flags} --timeout ${timeout} -np ${np}
        "${TETRAVOLUME_PVBATCH}" "${_tv_par_script}"
        --plugin "$<TARGET_FILE:TetraVolumePlugin>" --parallel "${_tv_par_dir}"
        --out "${_tv_py_temp}" ${ARGN})
    math(EXPR _ctest_timeout "${timeout} + 30")
    set_tests_properties("${name}" PROPERTIES ENVIRONMENT "${_tv_par_env}"
      FIXTURES_REQUIRED tvPluginParallel PROCESSORS 2 TIMEOUT ${_ctest_timeout}
      LABELS "plugin;mpi")
  endfunction ()
  tetravolume_add_parallel_test(Plugin.MPI2.Pvtu 2 300 --source pvtu)
  tetravolume_add_parallel_test(Plugin.MPI2.Pvtu.CPU 2 300 --source pvtu
    --method cpu_ray_cast --method auto)
  tetravolume_add_parallel_test(Plugin.MPI3.Pvtu 3 600 --source pvtu --repeat 10)
  tetravolume_add_parallel_test(Plugin.MPI3.Dealt 3 300 --source dealt --method cell_projection
    --method cpu_ray_cast)
endif ()
