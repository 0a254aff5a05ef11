// The Catch2 main, compiled once for the dem and cases test executables
// (fem and coupling have their own, which start MPI and PETSc).
#define CATCH_CONFIG_MAIN
#include <catch2/catch.hpp>
