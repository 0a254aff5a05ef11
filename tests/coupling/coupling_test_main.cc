// Catch2 main of the coupling tests: MPI and PETSc are initialised around
// the session (the library itself never does).
#define CATCH_CONFIG_RUNNER
#include <catch2/catch.hpp>

#include <deal.II/base/mpi.h>

int
main(int argc, char *argv[])
{
  // One thread per rank: the tests share the two cores of CI.
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  return Catch::Session().run(argc, argv);
}
