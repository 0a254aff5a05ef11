// Catch2 main of the fem tests: MPI and PETSc are initialised around the
// session (the library itself never does), PETSc event logging is on so that
// tests can read PETSc's own count of factorisations.
#define CATCH_CONFIG_RUNNER
#include <catch2/catch.hpp>

#include <deal.II/base/mpi.h>

#include <petsclog.h>

int
main(int argc, char *argv[])
{
  // One thread per rank: two ranks share the two cores of CI.
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  PetscLogDefaultBegin();
  return Catch::Session().run(argc, argv);
}
