# Label `slurm`: `campaign run --executor slurm` against a real slurmctld, slurmd and
# munged (scripts/local-slurm.sh start; .ci/run starts and stops them). Not in the
# default test preset, which must pass without a scheduler. The tests share the one
# local node, so they run one at a time (RESOURCE_LOCK).
file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/tmp)
add_executable(test_slurm_executor test_slurm_executor.cpp)
target_link_libraries(test_slurm_executor PRIVATE test_main campaign_core wheelsoil_options)
add_dependencies(test_slurm_executor campaign)
target_include_directories(test_slurm_executor PRIVATE ${CMAKE_SOURCE_DIR}/tests/campaign)
target_compile_definitions(test_slurm_executor PRIVATE
  WHEELSOIL_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  WHEELSOIL_TEST_TMP="${CMAKE_CURRENT_BINARY_DIR}/tmp"
  CAMPAIGN_EXE="$<TARGET_FILE:campaign>")
catch_discover_tests(test_slurm_executor EXTRA_ARGS -w NoTests
  PROPERTIES LABELS slurm RESOURCE_LOCK local_slurm_node TIMEOUT 600)
