# The Debian package (cpack -G DEB in the build folder; scripts/package.sh; docs/packaging.md): everything
# `cmake --install` installs, under /usr. Its run-time dependencies come from dpkg-shlibdeps (the shared
# libraries the program links); the -dev packages a find_package(trellis) consumer needs are recommended.
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME trellis)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_CONTACT "trellis maintainers <trellis@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "block-diagram dataflow runtime for human-robot shared control")
set(CPACK_PACKAGE_DESCRIPTION "trellis runs YAML graphs of blocks: simulation with SUNDIALS, deployment with
Cyclone DDS. The package holds the trellis program, the static libraries with their headers and CMake package
(find_package(trellis)), the paper's graphs in /usr/share/trellis/graphs and the documentation.")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)          # trellis_<version>_<arch>.deb
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
# The plots' font is opened by path (io/plot/figure.h), not linked.
set(CPACK_DEBIAN_PACKAGE_DEPENDS "fonts-dejavu-core")
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS
    "cmake, g++, libeigen3-dev, libyaml-cpp-dev, libsundials-dev, libcairo2-dev, libssl-dev, cyclonedds-dev")
include(CPack)
