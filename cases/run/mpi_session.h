// MPI for the commands that spread work over ranks when an MPI launcher
// started them (the crushing campaign's tests, a study's runs): started
// only then, this process's place among the ranks.
#pragma once

#include <memory>

namespace rockfill::cases
{
  /// This process's rank and the number of ranks (0 and 1 without MPI).
  struct MpiPlace
  {
    int rank = 0, size = 1;
  };

  /// The place of this process (0 of 1 when MPI is not initialised).
  MpiPlace
  mpi_place();

  /// The number of MPI ranks (1 without MPI).
  int
  mpi_ranks();

  /// MPI while it lives (no PETSc).
  class MpiSession
  {
  public:
    MpiSession();
    ~MpiSession();
    MpiSession(const MpiSession &) = delete;
    MpiSession &
    operator=(const MpiSession &) = delete;

    /// A session only when an MPI launcher started several ranks: OpenMPI
    /// (OMPI_COMM_WORLD_SIZE > 1), MPICH's Hydra and Slurm's PMI
    /// (PMI_SIZE > 1), or a PMIx launcher (PMIX_RANK).
    static std::unique_ptr<MpiSession>
    start_if_launched();
  };
} // namespace rockfill::cases
