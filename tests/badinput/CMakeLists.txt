# The bad-input corpus: one CTest test (label `badinput`) per line of cases.tsv, each
# a file under cases/ that `campaign` must refuse with the exit code the line gives,
# a message naming the file, line and key, and the database and work dir left
# byte-identical (run_case.py says how it checks).
find_package(Python3 REQUIRED COMPONENTS Interpreter)
file(STRINGS ${CMAKE_CURRENT_SOURCE_DIR}/cases.tsv lines)
set(case_count 0)
foreach(line IN LISTS lines)
  if(line MATCHES "^#" OR line STREQUAL "")
    continue()
  endif()
  string(REPLACE "\t" ";" fields "${line}")
  list(LENGTH fields n)
  if(n LESS 4)
    message(FATAL_ERROR "tests/badinput/cases.tsv: a line with ${n} fields: ${line}")
  endif()
  list(GET fields 0 name)
  list(GET fields 1 case_file)
  list(GET fields 2 code)
  list(GET fields 3 arguments)
  set(expect "")
  if(n GREATER 4)
    list(GET fields 4 expect)
  endif()
  if(NOT EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${case_file})
    message(FATAL_ERROR "tests/badinput/cases.tsv: ${name}: no file ${case_file}")
  endif()
  add_test(NAME badinput.${name}
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/run_case.py
            --campaign $<TARGET_FILE:campaign> --source ${CMAKE_SOURCE_DIR}
            --sandbox ${CMAKE_CURRENT_BINARY_DIR}/sandbox/${name}
            --case ${case_file} --exit ${code} --args "${arguments}" --expect "${expect}")
  set_tests_properties(badinput.${name} PROPERTIES LABELS badinput TIMEOUT 120)
  math(EXPR case_count "${case_count} + 1")
endforeach()
message(STATUS "badinput: ${case_count} cases")
