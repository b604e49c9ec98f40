# Label `chaos` (ctest --preset chaos; .ci/run runs it): scripts/chaos.py on the smooth slip
# sweep's smoke preset, a fixed seed, one check per test. Not in the default test preset: the
# checks kill processes at moments of wall time and mount a tmpfs (root; skipped otherwise).
find_package(Python3 REQUIRED COMPONENTS Interpreter)

# The fault injection (kill_at_write.c says how): loaded with LD_PRELOAD by chaos.py only.
# No project flags: never sanitized (ASan must come first in a process), never in a product.
add_library(kill_at_write SHARED kill_at_write.c)
target_link_libraries(kill_at_write PRIVATE ${CMAKE_DL_LIBS})
target_compile_options(kill_at_write PRIVATE -Wall -Wextra $<$<BOOL:${WHEELSOIL_WERROR}>:-Werror>)

set(chaos_args --campaign $<TARGET_FILE:campaign> --shim $<TARGET_FILE:kill_at_write>
    --study ${CMAKE_SOURCE_DIR}/studies/smooth_slip_sweep.yaml --preset smoke --seed 16)
foreach(check kills stopped full-disk race)
  string(REPLACE "-" "_" name ${check})
  add_test(NAME chaos.${name}
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_SOURCE_DIR}/scripts/chaos.py ${check} ${chaos_args}
            --kills 8 --timeout 10 --races 6 --dir ${CMAKE_CURRENT_BINARY_DIR}/sandbox/${name})
  # one at a time: each kills at moments of wall time, which a neighbour's load would shift
  set_tests_properties(chaos.${name} PROPERTIES LABELS chaos TIMEOUT 600 SKIP_RETURN_CODE 77
                       RESOURCE_LOCK chaos ENVIRONMENT OMP_WAIT_POLICY=PASSIVE)
endforeach()
