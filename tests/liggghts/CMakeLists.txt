# The cross-check against LIGGGHTS 3.8, the paper's engine (PAPER.md §1b). Slow-ish
# (about a minute) and needs `liggghts` (apt-get install liggghts), so it carries the
# label `liggghts`, which the default test presets exclude. Run it with
#   ctest --preset liggghts          (.ci/run does, after installing liggghts)
# It exits 77 (skipped) when liggghts is not installed.
find_package(Python3 COMPONENTS Interpreter)
if(NOT Python3_Interpreter_FOUND)
  message(STATUS "liggghts_crosscheck: no Python 3 interpreter, test not added")
  return()
endif()
find_program(WHEELSOIL_LIGGGHTS_EXECUTABLE liggghts)
if(NOT WHEELSOIL_LIGGGHTS_EXECUTABLE)
  set(WHEELSOIL_LIGGGHTS_EXECUTABLE liggghts)
endif()

add_test(NAME liggghts_crosscheck
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_SOURCE_DIR}/scripts/liggghts_crosscheck.py
          --dem-crosscheck $<TARGET_FILE:dem_crosscheck>
          --liggghts ${WHEELSOIL_LIGGGHTS_EXECUTABLE}
          --workdir ${CMAKE_CURRENT_BINARY_DIR}/work
          --results ${CMAKE_CURRENT_BINARY_DIR}/liggghts_crosscheck.md)
set_tests_properties(liggghts_crosscheck PROPERTIES
  LABELS liggghts
  SKIP_RETURN_CODE 77
  TIMEOUT 1800)
