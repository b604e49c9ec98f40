/* Shows an HDF5 defect with its C API alone (README.md): opens the file given and asks
 * whether the root group has the attributes a bed reader looks up. Under ASan,
 * libhdf5 1.10.8 reads past a buffer while decoding the crafted attribute messages. */
#include <hdf5.h>
#include <stdio.h>

int main(int argc, char** argv) {
  if (argc != 2) return 2;
  H5Eset_auto2(H5E_DEFAULT, NULL, NULL);
  const hid_t file = H5Fopen(argv[1], H5F_ACC_RDONLY, H5P_DEFAULT);
  if (file < 0) return 1;
  const char* names[] = {"width", "length", "depth", "profile_amplitude", "profile_wavenumber"};
  for (int i = 0; i < 5; ++i)
    printf("%s: %d\n", names[i], (int)H5Aexists_by_name(file, "/", names[i], H5P_DEFAULT));
  H5Fclose(file);
  return 0;
}
