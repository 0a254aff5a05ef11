# Tests of coupling/ (DEM + deal.II/PETSc): kernels of the relaxation and the
# instability detector, the boundary adapter against hand derivations and
# the FE's own consistent loads, and small coupled systems against analytic
# and rigid-wall references. They need MPI and PETSc initialised, so they
# have their own Catch2 main (coupling_test_main.cc).
file(GLOB COUPLING_TEST_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cc)
add_executable(coupling_tests ${CMAKE_SOURCE_DIR}/tests/test_names.cc coupling_test_main.cc ${COUPLING_TEST_SOURCES})
target_link_libraries(coupling_tests PRIVATE rockfill_coupling Catch2::Catch2)

# Every visible TEST_CASE becomes one serial ctest test; hidden cases
# ([.study], [.benchmark]) are run by hand.
catch_discover_tests(coupling_tests TEST_PREFIX "coupling/"
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
