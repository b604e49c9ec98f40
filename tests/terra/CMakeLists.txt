# terra (wheel-soil scene) tests; one executable per topic.
wheelsoil_add_test(test_soil_bed LABEL terra SOURCES test_soil_bed.cpp LIBS terra)
wheelsoil_add_test(test_window_stats LABEL terra SOURCES test_window_stats.cpp LIBS terra)
wheelsoil_add_test(test_time_series LABEL terra SOURCES test_time_series.cpp LIBS terra)
wheelsoil_add_test(test_snapshot LABEL terra SOURCES test_snapshot.cpp LIBS terra)
wheelsoil_add_test(test_wheel LABEL terra SOURCES test_wheel.cpp LIBS terra)
wheelsoil_add_test(test_measurements LABEL terra SOURCES test_measurements.cpp LIBS terra)
wheelsoil_add_test(test_wheel_experiments LABEL terra SOURCES test_wheel_experiments.cpp LIBS terra)
