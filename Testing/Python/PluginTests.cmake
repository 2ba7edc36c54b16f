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
# on 2 ranks. RMSE <= 0.005 (the script's default). Pixels off by > 2/255: at most 3% here,
# not the script's 0.5%: measured 1.4% to 1.6% (np 2) and 2.2% (np 3). The cells are split
# conformingly at the kd-tree planes (tvPlaneSplit), which changed the image by at most
# 4/255 on 0.01% of the pixels: the pixels off are along the silhouettes of the shell's
# skins, not at the planes, and come from the parallel render itself (docs/usage.md).
# Plugin.MPI3.Pvtu renders 5 times per Method in one mpirun, each time with a new view and
# representation (the redistribution crash it guards against struck about one run in four).
# mpirun --timeout and the ctest TIMEOUT turn a hang into a failure (bounds of a few minutes:
# a loaded 2-core machine ran the whole of Plugin.MPI3.Pvtu in about 240 s).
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
        --out "${_tv_py_temp}" --bad-max 0.03 ${ARGN})
    math(EXPR _ctest_timeout "${timeout} + 30")
    set_tests_properties("${name}" PROPERTIES ENVIRONMENT "${_tv_par_env}"
      FIXTURES_REQUIRED tvPluginParallel PROCESSORS 2 TIMEOUT ${_ctest_timeout}
      LABELS "plugin;mpi")
  endfunction ()
  tetravolume_add_parallel_test(Plugin.MPI2.Pvtu 2 300 --source pvtu)
  tetravolume_add_parallel_test(Plugin.MPI2.Pvtu.CPU 2 300 --source pvtu
    --method cpu_ray_cast --method auto)
  tetravolume_add_parallel_test(Plugin.MPI3.Pvtu 3 420 --source pvtu --repeat 5)
  tetravolume_add_parallel_test(Plugin.MPI3.Dealt 3 300 --source dealt --method cell_projection)
endif ()
