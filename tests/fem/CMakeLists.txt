# Tests of fem/ (deal.II + PETSc): analytic solutions, consistent loads,
# factorisation reuse, and one MPI test on two ranks. fem tests need MPI and
# PETSc initialised, so they have their own Catch2 main (fem_test_main.cc).
file(GLOB FEM_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cc)
add_executable(fem_tests ${CMAKE_SOURCE_DIR}/tests/test_names.cc fem_test_main.cc ${FEM_TEST_SOURCES})
target_link_libraries(fem_tests PRIVATE rockfill_fem Catch2::Catch2)

# Every visible TEST_CASE becomes one serial ctest test. Hidden cases ([.mpi],
# [.benchmark]) are not discovered.
catch_discover_tests(fem_tests TEST_PREFIX "fem/"
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})

# The [mpi] cases on two ranks (CI runs as root).
add_test(NAME fem/mpi_two_ranks
  COMMAND mpirun --allow-run-as-root --oversubscribe -np 2
          $<TARGET_FILE:fem_tests> "[mpi]"
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(fem/mpi_two_ranks PROPERTIES TIMEOUT 300 PROCESSORS 2)
