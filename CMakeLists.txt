cmake_minimum_required(VERSION 3.25)
project(wheelsoil VERSION 0.1.0
        DESCRIPTION "Wheel-soil interaction with the discrete element method, run as campaigns"
        LANGUAGES C CXX)

# Release by default: these are physics runs, a Debug build is ~20x slower.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# Portable by default: soil-bed caches and results travel between machines, and
# -march=native can change floating-point results (FMA contraction).
option(WHEELSOIL_NATIVE "Optimise for this machine's CPU (-march=native)" OFF)
option(WHEELSOIL_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
# libFuzzer targets (tests/fuzz/, scripts/fuzz.sh): needs clang; implies the sanitizers.
option(WHEELSOIL_FUZZ "Build the libFuzzer targets (clang) with ASan and UBSan" OFF)
# CI sets CI=true; warnings are errors there so they cannot pile up.
if(DEFINED ENV{CI} AND "$ENV{CI}" STREQUAL "true")
  set(_werror_default ON)
else()
  set(_werror_default OFF)
endif()
option(WHEELSOIL_WERROR "Treat compiler warnings as errors" ${_werror_default})

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(ProjectOptions)

# Dependencies: all from Debian 12's packages (scripts/install-deps.sh).
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(SQLite3 REQUIRED)
find_package(yaml-cpp 0.7 REQUIRED)
find_package(HDF5 1.10 REQUIRED COMPONENTS C)
find_package(Catch2 2.13 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
# Google Highway: the vectorised contact evaluator, one binary for every x86 SIMD level
find_package(hwy 1.0 REQUIRED)

include(GitVersion)

add_subdirectory(engine)
add_subdirectory(campaign)

include(CTest)
if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
