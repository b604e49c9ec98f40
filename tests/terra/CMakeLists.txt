# terra (wheel-soil scene) tests; one executable per topic.
wheelsoil_add_test(test_soil_bed LABEL terra SOURCES test_soil_bed.cpp LIBS terra)
