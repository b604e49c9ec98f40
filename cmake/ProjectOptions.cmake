# Compiler flags shared by every target, through one interface library.
add_library(wheelsoil_options INTERFACE)
target_compile_options(wheelsoil_options INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion
  $<$<BOOL:${WHEELSOIL_WERROR}>:-Werror>
  # sqrt without the errno branch; unlike -ffast-math it keeps IEEE results and isfinite()
  -fno-math-errno
  # no fused multiply-add: a * b + c rounds twice everywhere, so the vectorised contact
  # evaluator (AVX2/AVX-512 targets, which have FMA) gives the scalar reference's bits,
  # and so does -march=native
  -ffp-contract=off)

if(WHEELSOIL_NATIVE)
  target_compile_options(wheelsoil_options INTERFACE -march=native)
endif()

if(WHEELSOIL_SANITIZE)
  target_compile_options(wheelsoil_options INTERFACE
    -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  target_link_options(wheelsoil_options INTERFACE -fsanitize=address,undefined)
  # GCC 12 under ASan reports -Wmaybe-uninitialized inside libstdc++'s std::regex
  # (a false positive the optimised build does not see); keep -Werror for the rest.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    target_compile_options(wheelsoil_options INTERFACE -Wno-maybe-uninitialized)
  endif()
endif()

if(WHEELSOIL_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "WHEELSOIL_FUZZ needs clang (cmake --preset fuzz)")
  endif()
  # every library instrumented for coverage; the fuzz executables link libFuzzer's main
  target_compile_options(wheelsoil_options INTERFACE
    -fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined -g)
  target_link_options(wheelsoil_options INTERFACE -fsanitize=address,undefined)
endif()
