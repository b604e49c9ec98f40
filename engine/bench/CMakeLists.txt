# Benchmarks print figures; they are never timed tests. Build them with
#   cmake --build build/release --target benchmarks
add_executable(dem_bench dem_bench.cpp)
target_link_libraries(dem_bench PRIVATE dem terra CLI11::CLI11 fmt::fmt wheelsoil_options)
add_custom_target(benchmarks DEPENDS dem_bench)
