# campaign_core: studies, store, runner, reports; the `campaign` executable is a thin main over it.
add_library(campaign_core STATIC
  cli/app.cpp
  cli/exit_codes.cpp
  cli/output_path.cpp
  cli/cancel_command.cpp
  cli/export_command.cpp
  cli/plan_command.cpp
  cli/plot_command.cpp
  cli/query_command.cpp
  cli/report_command.cpp
  cli/run_command.cpp
  cli/run_one_command.cpp
  cli/status_command.cpp
  cli/worker_command.cpp
  plot/accuracy_cost.cpp
  plot/data.cpp
  plot/maps.cpp
  plot/registry.cpp
  plot/render.cpp
  plot/series.cpp
  plot/slip_curve.cpp
  plot/spreads.cpp
  report/accuracy_cost.cpp
  report/html/html_table.cpp
  report/html/inline_svg.cpp
  report/html/report_figures.cpp
  report/html/report_model.cpp
  report/html/report_page.cpp
  report/html/study_report.cpp
  report/paper_tables.cpp
  report/replicates.cpp
  report/table.cpp
  run/coordinator.cpp
  run/coordinator_lock.cpp
  run/cost_model.cpp
  run/ingest.cpp
  run/local_executor.cpp
  run/outcome.cpp
  run/progress_line.cpp
  run/run_scene.cpp
  scene/scene_checks.cpp
  run/run_status.cpp
  run/slurm_client.cpp
  run/slurm_executor.cpp
  run/slurm_jobs.cpp
  run/subprocess.cpp
  run/work_plan.cpp
  scene/scene_file.cpp
  store/campaign_store.cpp
  store/database_file.cpp
  store/schema.cpp
  store/scheduler_jobs.cpp
  store/series_samples.cpp
  store/sqlite_db.cpp
  study/replicates.cpp
  study/study.cpp
  study/units.cpp
  study/yaml_doc.cpp
)
target_include_directories(campaign_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(campaign_core
  PUBLIC dem dem_io terra SQLite::SQLite3 yaml-cpp CLI11::CLI11 fmt::fmt wheelsoil_version
  PRIVATE wheelsoil_options)

add_executable(campaign main.cpp)
target_link_libraries(campaign PRIVATE campaign_core wheelsoil_options)
