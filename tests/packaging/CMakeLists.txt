# Every library, include folder and header the build takes from the system comes from a package that
# scripts/debian-packages.txt brings in (what a fresh machine installs), checked in seconds against
# this build tree and the dpkg database. The other two tests show the check failing: the list without
# a package the build needs must fail, naming exactly that package (python3-matplotlib goes too in
# the BLAS/LAPACK case: through python3-scipy it pulls in libblas-dev | libblas.so on its own).
set(_check ${CMAKE_CURRENT_SOURCE_DIR}/debian_packages_test.sh)
add_test(NAME packaging_debian_packages COMMAND bash ${_check} ${CMAKE_BINARY_DIR})
add_test(NAME packaging_check_catches_missing_gmock
  COMMAND bash ${_check} ${CMAKE_BINARY_DIR} --without libgmock-dev --expect libgmock-dev)
add_test(NAME packaging_check_catches_missing_lapack_blas
  COMMAND bash ${_check} ${CMAKE_BINARY_DIR}
    --without "liblapack-dev libblas-dev python3-matplotlib" --expect "liblapack-dev libblas-dev")
set_tests_properties(packaging_debian_packages packaging_check_catches_missing_gmock
  packaging_check_catches_missing_lapack_blas
  PROPERTIES LABELS packaging TIMEOUT 60 SKIP_RETURN_CODE 77)
