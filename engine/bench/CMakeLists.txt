# Benchmarks print figures; they are never timed tests. Build them with
#   cmake --build build/release --target benchmarks
add_executable(dem_bench dem_bench.cpp)
target_link_libraries(dem_bench PRIVATE dem terra CLI11::CLI11 fmt::fmt wheelsoil_options)

add_executable(wheel_bench wheel_bench.cpp)
target_link_libraries(wheel_bench PRIVATE dem terra CLI11::CLI11 fmt::fmt wheelsoil_options)

add_executable(layer_packing layer_packing.cpp)
target_link_libraries(layer_packing PRIVATE dem terra CLI11::CLI11 fmt::fmt wheelsoil_options)

# The cross-check against LIGGGHTS 3.8 (scripts/liggghts_crosscheck.py, CTest label liggghts).
add_executable(dem_crosscheck liggghts_crosscheck.cpp)
target_link_libraries(dem_crosscheck PRIVATE dem terra CLI11::CLI11 fmt::fmt wheelsoil_options)

add_custom_target(benchmarks DEPENDS dem_bench wheel_bench layer_packing dem_crosscheck)
