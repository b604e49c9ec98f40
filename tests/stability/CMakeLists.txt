# The hard-case stability suite (issue #16): the cases (hard_cases.*), their tests at small
# size (label stability, `ctest --preset stability`), and stability_suite, which runs them
# at the sizes of studies/stability.yaml (results/stability.md).
add_library(stability_cases STATIC hard_cases.cpp)
target_link_libraries(stability_cases PUBLIC terra PRIVATE wheelsoil_options)
wheelsoil_add_test(test_hard_impacts LABEL stability SOURCES test_hard_impacts.cpp LIBS stability_cases)
wheelsoil_add_test(test_hard_beds LABEL stability SOURCES test_hard_beds.cpp LIBS stability_cases)
wheelsoil_add_test(test_hard_wheel LABEL stability SOURCES test_hard_wheel.cpp LIBS stability_cases)
wheelsoil_add_test(test_hard_dashpots LABEL stability SOURCES test_hard_dashpots.cpp LIBS stability_cases)
add_executable(stability_suite stability_suite.cpp)
target_link_libraries(stability_suite PRIVATE stability_cases campaign_core wheelsoil_options)
