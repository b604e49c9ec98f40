# Fuzz targets (libFuzzer) for the study loader and units, the scene-file reader and
# the HDF5 bed and checkpoint readers. With -DWHEELSOIL_FUZZ=ON (clang, the `fuzz`
# preset) each is a libFuzzer binary fuzz_<name>; scripts/fuzz.sh runs them. In every
# build each is also a replay binary whose CTest test (label `fuzz`) runs the seed
# corpus and every input a fuzzer ever found a fault with (regressions/<name>/).
foreach(name study scene bed checkpoint)
  if(WHEELSOIL_FUZZ)
    add_executable(fuzz_${name} fuzz_${name}.cpp)
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
    set(replay fuzz_${name})
  else()
    add_executable(fuzz_${name}_replay fuzz_${name}.cpp replay_main.cpp)
    set(replay fuzz_${name}_replay)
  endif()
  target_link_libraries(${replay} PRIVATE campaign_core wheelsoil_options)
  add_test(NAME fuzz_replay.${name}
    COMMAND ${replay} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name} ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name})
  # under the sanitize preset, as scripts/fuzz.sh runs the targets
  set_tests_properties(fuzz_replay.${name} PROPERTIES LABELS fuzz TIMEOUT 300 ENVIRONMENT
    "ASAN_OPTIONS=allocator_may_return_null=1:fast_unwind_on_malloc=0;LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp")
endforeach()
