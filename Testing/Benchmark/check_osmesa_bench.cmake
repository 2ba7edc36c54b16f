# tetra-bench --backend osmesa against the same run under Xvfb (docs/design.md section 7).
#   MODE=x:      cmake -DMODE=x -DBENCH=tetra-bench -DDIR=folder -P check_osmesa_bench.cmake
#   MODE=osmesa: cmake -DMODE=osmesa -DBENCH=tetra-bench -DCOMPARE=tetra-bench-compare -DDIR=folder -P ...
# The x run (a ctest fixture, under xvfb-run) writes DIR/x.json and DIR/x/<method>.raw; the
# osmesa run (DISPLAY unset) writes DIR/osmesa.json and DIR/osmesa/, then tetra-bench-compare
# checks statuses, figures (within 1e-4) and the view-0 images (max_abs <= 1/255, rmse <= 0.1/255).
cmake_minimum_required(VERSION 3.19)
# VTK's projected tetrahedra and the two GPU mappers of the module (their exact modes).
set(_args --scene grid16 --method reference,vtk-projected-tetra,cp-exact,rc-exact --size 64 --frames 1)
if (MODE STREQUAL "x")
  file(REMOVE_RECURSE "${DIR}/x")
  file(MAKE_DIRECTORY "${DIR}/x")
  execute_process(COMMAND "${CMAKE_COMMAND}" -E env "TETRA_BENCH_DUMP=${DIR}/x"
    "${BENCH}" ${_args} --backend x --json "${DIR}/x.json" RESULT_VARIABLE _rc)
else ()
  if (DEFINED ENV{DISPLAY})
    message(FATAL_ERROR "DISPLAY is set ($ENV{DISPLAY}): this test runs with no X server")
  endif ()
  file(REMOVE_RECURSE "${DIR}/osmesa")
  file(MAKE_DIRECTORY "${DIR}/osmesa")
  execute_process(COMMAND "${CMAKE_COMMAND}" -E env "TETRA_BENCH_DUMP=${DIR}/osmesa"
    "${BENCH}" ${_args} --backend osmesa --json "${DIR}/osmesa.json" RESULT_VARIABLE _rc)
  if (_rc EQUAL 0)
    execute_process(COMMAND "${COMPARE}" "${DIR}/x.json" "${DIR}/x" "${DIR}/osmesa.json" "${DIR}/osmesa"
      --max-abs 0.00392 --rmse 0.000392 --figure-tol 1e-4 --backends x,osmesa RESULT_VARIABLE _rc)
  endif ()
endif ()
if (NOT _rc EQUAL 0)
  message(FATAL_ERROR "${MODE} run failed (${_rc})")
endif ()
