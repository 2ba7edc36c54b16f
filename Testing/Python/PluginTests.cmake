# pvbatch tests of the ParaView plugin (included from Testing/Python/CMakeLists.txt when the
# plugin target exists). Serial first (its screenshot is the parallel test's reference).
find_program(TETRAVOLUME_PVBATCH pvbatch HINTS /usr/bin)
if (NOT TETRAVOLUME_PVBATCH)
  message(STATUS "TetraVolume: no pvbatch; plugin tests not added")
  return ()
endif ()
set(_tv_plugin_script "${CMAKE_CURRENT_SOURCE_DIR}/TestPluginTetraVolume.py")
set(_tv_plugin_serial_png "${_tv_py_temp}/TestPluginTetraVolume.png")
set(_tv_plugin_common --data "${CMAKE_SOURCE_DIR}/Testing/Data")

add_test(NAME Plugin.Serial
  COMMAND "${TETRAVOLUME_PVBATCH}" "${_tv_plugin_script}"
    --plugin "$<TARGET_FILE:TetraVolumePlugin>" ${_tv_plugin_common}
    --out "${_tv_plugin_serial_png}"
    --baseline "${CMAKE_SOURCE_DIR}/Testing/Baseline/TestPluginTetraVolume.png")
# PV_PLUGIN_PATH empty: LoadPlugin is what loads it here.
set_tests_properties(Plugin.Serial PROPERTIES
  ENVIRONMENT "PV_PLUGIN_PATH=" FIXTURES_SETUP tvPluginSerial TIMEOUT 180 LABELS "plugin")

add_test(NAME Plugin.Autoload
  COMMAND "${TETRAVOLUME_PVBATCH}" "${_tv_plugin_script}" ${_tv_plugin_common}
    --out "${_tv_py_temp}/TestPluginTetraVolumeAutoload.png")
set_tests_properties(Plugin.Autoload PROPERTIES
  ENVIRONMENT "PV_PLUGIN_PATH=${TETRAVOLUME_PLUGIN_DIR}" TIMEOUT 120 LABELS "plugin")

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
    ENVIRONMENT "PV_PLUGIN_PATH=;OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1"
    FIXTURES_REQUIRED tvPluginSerial PROCESSORS 2 TIMEOUT 240 LABELS "plugin;mpi")
else ()
  message(STATUS "TetraVolume: no mpiexec; Plugin.MPI2 not added")
endif ()
