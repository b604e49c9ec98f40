# Generates version.hpp at build time (not only at configure time), so the
# commit a binary reports is the commit it was built from.
set(WHEELSOIL_VERSION_HEADER ${CMAKE_BINARY_DIR}/generated/wheelsoil/version.hpp)
add_custom_target(wheelsoil_version_header
  COMMAND ${CMAKE_COMMAND}
          -DSOURCE_DIR=${CMAKE_SOURCE_DIR}
          -DOUTPUT=${WHEELSOIL_VERSION_HEADER}
          -DPROJECT_VERSION=${PROJECT_VERSION}
          -P ${CMAKE_SOURCE_DIR}/cmake/WriteVersionHeader.cmake
  BYPRODUCTS ${WHEELSOIL_VERSION_HEADER}
  COMMENT "Recording version and git commit")
add_library(wheelsoil_version INTERFACE)
add_dependencies(wheelsoil_version wheelsoil_version_header)
target_include_directories(wheelsoil_version INTERFACE ${CMAKE_BINARY_DIR}/generated)
