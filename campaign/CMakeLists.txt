# campaign_core: studies, store, runner; the `campaign` executable is a thin main over it.
add_library(campaign_core STATIC
  store/sqlite_db.cpp
  study/yaml_doc.cpp
  cli/app.cpp
  cli/run_one_command.cpp
  scene/scene_file.cpp
)
target_include_directories(campaign_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(campaign_core
  PUBLIC dem dem_io terra SQLite::SQLite3 yaml-cpp CLI11::CLI11 fmt::fmt wheelsoil_version
  PRIVATE wheelsoil_options)

add_executable(campaign main.cpp)
target_link_libraries(campaign PRIVATE campaign_core wheelsoil_options)
