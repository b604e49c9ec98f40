# campaign_core tests.
wheelsoil_add_test(test_sqlite_db LABEL campaign SOURCES test_sqlite_db.cpp LIBS campaign_core)
wheelsoil_add_test(test_yaml_doc LABEL campaign SOURCES test_yaml_doc.cpp LIBS campaign_core)
wheelsoil_add_test(test_cli_app LABEL campaign SOURCES test_cli_app.cpp LIBS campaign_core)
# One test runs the real executable, to check main()'s exit codes and streams.
add_dependencies(test_cli_app campaign)
target_compile_definitions(test_cli_app PRIVATE
  CAMPAIGN_EXE="$<TARGET_FILE:campaign>"
  PROJECT_VERSION_FROM_CMAKE="${PROJECT_VERSION}")
wheelsoil_add_test(test_run_one LABEL campaign SOURCES test_run_one.cpp LIBS campaign_core)
wheelsoil_add_test(test_study LABEL campaign SOURCES test_study.cpp LIBS campaign_core)
wheelsoil_add_test(test_replicates LABEL campaign SOURCES test_replicates.cpp LIBS campaign_core)
wheelsoil_add_test(test_campaign_store LABEL campaign SOURCES test_campaign_store.cpp LIBS campaign_core)
# Runs the real executable as a subprocess (workers are processes too).
wheelsoil_add_test(test_campaign_run LABEL campaign SOURCES test_campaign_run.cpp LIBS campaign_core)
add_dependencies(test_campaign_run campaign)
target_compile_definitions(test_campaign_run PRIVATE CAMPAIGN_EXE="$<TARGET_FILE:campaign>")
# Runs gnuplot (installed by scripts/install-deps.sh) on figures of known rows.
wheelsoil_add_test(test_campaign_plot LABEL campaign SOURCES test_campaign_plot.cpp LIBS campaign_core)
# --executor slurm without a scheduler: job scripts, parsing, and a fake sbatch on PATH.
wheelsoil_add_test(test_slurm_jobs LABEL campaign SOURCES test_slurm_jobs.cpp LIBS campaign_core)
# campaign report on known rows (gnuplot draws its figures, as for campaign plot).
wheelsoil_add_test(test_campaign_report LABEL campaign SOURCES test_campaign_report.cpp LIBS campaign_core)
# The report in headless chromium (label browser: ctest --preset browser; chromium from
# WHEELSOIL_WITH_BROWSER=1 scripts/install-deps.sh, as .ci/run installs it).
wheelsoil_add_test(test_report_browser LABEL browser SOURCES test_report_browser.cpp LIBS campaign_core)
# Damaged, edited and foreign cached files: named, moved aside, rebuilt or rerun.
wheelsoil_add_test(test_integrity LABEL campaign SOURCES test_integrity.cpp LIBS campaign_core)
