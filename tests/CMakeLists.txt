include(Catch)

# One Catch2 main, compiled once, shared by every test executable.
add_library(test_main STATIC test_main.cpp)
target_link_libraries(test_main PUBLIC Catch2::Catch2)

# wheelsoil_add_test(<name> LABEL <label> SOURCES <files...> LIBS <libs...>)
function(wheelsoil_add_test name)
  cmake_parse_arguments(T "" "LABEL" "SOURCES;LIBS" ${ARGN})
  file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/tmp)
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE test_main ${T_LIBS} wheelsoil_options)
  target_compile_definitions(${name} PRIVATE
    WHEELSOIL_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
    WHEELSOIL_TEST_TMP="${CMAKE_CURRENT_BINARY_DIR}/tmp")
  # -w NoTests: a name CTest mangles (a ";" splits it) then fails instead of passing empty
  catch_discover_tests(${name} EXTRA_ARGS -w NoTests PROPERTIES LABELS ${T_LABEL})
endfunction()

add_subdirectory(engine)
add_subdirectory(terra)
add_subdirectory(io)
add_subdirectory(campaign)
add_subdirectory(liggghts)
add_subdirectory(badinput)
add_subdirectory(fuzz)
add_subdirectory(slurm)
add_subdirectory(stability)
add_subdirectory(chaos)
