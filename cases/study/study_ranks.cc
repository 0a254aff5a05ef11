// A study spread over MPI ranks: `mpirun -np K rockfill study …` gives
// rank r the runs r, r + K, r + 2K, …; rank 0 writes the study's files
// once every rank's runs have ended (the folder is shared, as on one
// machine or a cluster's shared file system).
#include <cases/study/study_steps.h>

#include <mpi.h>

#include <iostream>
#include <vector>

namespace rockfill::cases::study
{
  void
  abort_all_ranks(const Ranks &ranks, const std::string &what)
  {
    if (ranks.size == 1)
      return;
    std::cerr << "rockfill study (rank " << ranks.rank << "): error: " << what
              << "; every rank stops\n"
              << std::flush;
    MPI_Abort(MPI_COMM_WORLD, 1);
  }

  int
  broadcast_from_root(const Ranks &ranks, int value)
  {
    if (ranks.size > 1)
      MPI_Bcast(&value, 1, MPI_INT, 0, MPI_COMM_WORLD);
    return value;
  }

  void
  share_run_outcomes(Study &st, const Ranks &ranks)
  {
    if (ranks.size == 1)
      return;
    // each run's outcome from the rank that ran it, zeros from the others:
    // a sum gives every rank every run's figures (a NaN stays a NaN)
    const std::size_t   n = st.variants.size();
    std::vector<double> x(4 * n, 0.0);
    for (std::size_t k = 0; k < n; ++k)
      if (ranks.mine(k))
        {
          const Variant &v = st.variants[k];
          x[4 * k]         = v.exit_status;
          x[4 * k + 1]     = v.wall_clock;
          x[4 * k + 2]     = v.started;
          x[4 * k + 3]     = v.reused;
        }
    MPI_Allreduce(MPI_IN_PLACE,
                  x.data(),
                  int(x.size()),
                  MPI_DOUBLE,
                  MPI_SUM,
                  MPI_COMM_WORLD);
    for (std::size_t k = 0; k < n; ++k)
      {
        Variant &v    = st.variants[k];
        v.exit_status = static_cast<int>(x[4 * k]);
        v.wall_clock  = x[4 * k + 1];
        v.started     = x[4 * k + 2] != 0.0;
        v.reused      = x[4 * k + 3] != 0.0;
      }
    int sig = st.stop_signal;
    MPI_Allreduce(MPI_IN_PLACE, &sig, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
    st.stop_signal = sig;
  }
} // namespace rockfill::cases::study
