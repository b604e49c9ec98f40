# HDF5 wrapper tests.
wheelsoil_add_test(test_hdf5_file LABEL io SOURCES test_hdf5_file.cpp LIBS dem_io)
wheelsoil_add_test(test_sealed_file LABEL io SOURCES test_sealed_file.cpp LIBS dem_io)
