# Formatting rule: every C++ source and header of the project is as clang-format leaves it, with
# the project's .clang-format (VTK's style). Run from ctest with -DROOT=<source dir>
# -DCLANG_FORMAT=<clang-format 14>. Other clang-format versions format some constructs
# differently, so the test is registered only where version 14 (Debian 12's) is found.
# `./run format` rewrites the files in place.
if (NOT ROOT)
  message(FATAL_ERROR "CheckFormat.cmake needs -DROOT")
endif ()
if (NOT CLANG_FORMAT)
  # ctest reports the test as skipped on this line (SKIP_REGULAR_EXPRESSION).
  message(STATUS "CheckFormat: skipped: clang-format-14 not found (./run deps installs it on "
    "Debian 12; other versions format some constructs differently)")
  return ()
endif ()
file(GLOB_RECURSE _files LIST_DIRECTORIES false
  "${ROOT}/Rendering/*.cxx" "${ROOT}/Rendering/*.h"
  "${ROOT}/IO/*.cxx" "${ROOT}/IO/*.h"
  "${ROOT}/Module/*.cxx" "${ROOT}/Module/*.h"
  "${ROOT}/Testing/*.cxx" "${ROOT}/Testing/*.h")
list(LENGTH _files _n)
if (_n LESS 50)
  message(FATAL_ERROR "CheckFormat: only ${_n} C++ files found under ${ROOT}; the globs are wrong")
endif ()
set(_bad)
foreach (_f IN LISTS _files)
  execute_process(COMMAND "${CLANG_FORMAT}" --style=file --dry-run -Werror "${_f}"
    RESULT_VARIABLE _rc OUTPUT_QUIET ERROR_VARIABLE _err)
  if (NOT _rc EQUAL 0)
    file(RELATIVE_PATH _rel "${ROOT}" "${_f}")
    list(APPEND _bad "${_rel}")
  endif ()
endforeach ()
if (_bad)
  list(LENGTH _bad _nb)
  string(REPLACE ";" "\n  " _list "${_bad}")
  message(FATAL_ERROR "CheckFormat: ${_nb} of ${_n} files are not formatted with .clang-format "
    "(run ./run format):\n  ${_list}")
endif ()
message(STATUS "CheckFormat: ${_n} files formatted")
