# wheelsoil_common: what every layer shares and nothing depends on: the one error
# type (header-only, so dem uses it without linking), checksums, atomic files.
add_library(wheelsoil_common STATIC
  common/atomic_file.cpp
)
target_include_directories(wheelsoil_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(wheelsoil_common PRIVATE wheelsoil_options)

# dem: the DEM core. Knows nothing of YAML, SQLite or processes.
add_library(dem STATIC
  dem/material.cpp
  dem/scene.cpp
  dem/neighbors.cpp
  dem/bodies.cpp
  dem/forces.cpp
  dem/candidate_filter.cpp
  dem/contact_batch.cpp
  dem/integrate.cpp
  dem/guards.cpp
  dem/sleeping.cpp dem/sleep_wake_region.cpp
  dem/energy_ledger.cpp
  dem/world.cpp
)
target_include_directories(dem PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(dem PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX PRIVATE hwy::hwy wheelsoil_options)

# terra: the wheel-soil scenes, ordinary users of the dem API (PAPER.md §3-6).
add_library(terra STATIC
  terra/lattice_pour.cpp
  terra/wheel.cpp
  terra/window_stats.cpp terra/time_series.cpp terra/snapshot.cpp
  terra/settle.cpp
  terra/soil_bed.cpp
  terra/bed_file.cpp terra/checkpoint_file.cpp
  terra/wheel_test.cpp terra/wheel_test_stepping.cpp terra/wheel_test_stats.cpp
  terra/early_stop.cpp
)
target_include_directories(terra PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(terra PUBLIC dem dem_io PRIVATE wheelsoil_options)

# dem_io: HDF5 files (beds, checkpoints, time series, snapshots).
add_library(dem_io STATIC
  io/hdf5_file.cpp
  io/sealed_file.cpp
)
target_include_directories(dem_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_include_directories(dem_io SYSTEM PUBLIC ${HDF5_INCLUDE_DIRS})
target_link_libraries(dem_io PUBLIC ${HDF5_C_LIBRARIES} wheelsoil_common PRIVATE wheelsoil_options)
target_compile_definitions(dem_io PUBLIC ${HDF5_C_DEFINITIONS})

add_subdirectory(bench)
