// MPI started when a launcher started several ranks.
#include <cases/run/mpi_session.h>

#include <mpi.h>

#include <cstdlib>

namespace rockfill::cases
{
  namespace
  {
    int
    mpi_env(const char *a, const char *b)
    {
      for (const char *name : {a, b})
        if (const char *v = std::getenv(name))
          return std::atoi(v);
      return -1;
    }
  } // namespace

  MpiPlace
  mpi_place()
  {
    MpiPlace place;
    int      mpi_ready = 0;
    MPI_Initialized(&mpi_ready);
    if (mpi_ready)
      {
        MPI_Comm_rank(MPI_COMM_WORLD, &place.rank);
        MPI_Comm_size(MPI_COMM_WORLD, &place.size);
      }
    return place;
  }

  int
  mpi_ranks()
  {
    return mpi_place().size;
  }

  MpiSession::MpiSession()
  {
    int provided = 0;
    MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
  }

  MpiSession::~MpiSession()
  {
    MPI_Finalize();
  }

  std::unique_ptr<MpiSession>
  MpiSession::start_if_launched()
  {
    if (mpi_env("OMPI_COMM_WORLD_SIZE", "PMI_SIZE") > 1 ||
        std::getenv("PMIX_RANK") != nullptr)
      return std::make_unique<MpiSession>();
    return nullptr;
  }
} // namespace rockfill::cases
