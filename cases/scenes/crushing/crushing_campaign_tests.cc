// The campaign's tests: drawn, run on threads and MPI ranks, gathered.
#include <cases/scenes/crushing/crushing_campaign_tests.h>

#include <cases/run/stop_signals.h>

#include <mpi.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <thread>

namespace rockfill::cases
{
  std::string
  SizeClass::label() const
  {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.1f-%.1f mm", 1e3 * d_min, 1e3 * d_max);
    return buf;
  }

  int
  status_code(const std::string &status)
  {
    return status == "ok" ? 0 : (status == "no split" ? 1 : 2);
  }

  namespace
  {
    /// splitmix64: a well-mixed seed for test k of a campaign
    std::uint64_t
    test_seed(const std::uint64_t scene_seed, const std::uint64_t k)
    {
      std::uint64_t z = scene_seed * 0x9e3779b97f4a7c15ULL + k + 1;
      z               = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
      z               = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
      return z ^ (z >> 31);
    }

    /// Runs tests[k] for every k of `mine` on `n_threads` workers; a test
    /// that throws is reported as failed.
    void
    run_on_threads(const CrushingSetup         &setup,
                   const unsigned               n_threads,
                   const bool                   keep_curves,
                   const std::vector<unsigned> &mine,
                   std::vector<CampaignTest>   &tests)
    {
      std::atomic<unsigned> next{0};
      auto                  worker = [&]() {
        for (;;)
          {
            const unsigned j = next.fetch_add(1);
            if (j >= mine.size() || stop_signal != 0)
              return;
            CampaignTest &t = tests[mine[j]];
            try
              {
                t.result = run_crushing_test(setup, t.d, t.seed, keep_curves);
              }
            catch (const std::exception &e)
              {
                t.result.d = t.d;
                t.result.status = std::string("failed: ") + e.what();
              }
          }
      };
      std::vector<std::thread> pool;
      for (unsigned w = 0; w < std::min<unsigned>(n_threads, mine.size()); ++w)
        pool.emplace_back(worker);
      for (auto &th : pool)
        th.join();
    }

    /// A test's record in the buffer the ranks share: these values, then
    /// the curve's points (n_curve_values each).
    enum SharedValue : unsigned
    {
      shared_index = 0,
      shared_d,
      shared_h0,
      shared_F_c,
      shared_F_f,
      shared_sigma_f,
      shared_displacement_at_F_f,
      shared_largest_fragment,
      shared_n_clumps,
      shared_n_bonds,
      shared_n_broken,
      shared_n_fragments,
      shared_steps,
      shared_wall_seconds,
      shared_status,
      shared_n_curve,
      n_shared_values
    };

    /// Appends the records of the tests `mine` to `buffer`.
    void
    pack_results(const std::vector<CampaignTest> &tests,
                 const std::vector<unsigned>     &mine,
                 std::vector<double>             &buffer)
    {
      for (const unsigned k : mine)
        {
          const auto &r = tests[k].result;
          buffer.insert(buffer.end(),
                        {double(k),
                         r.d,
                         r.h0,
                         r.F_c,
                         r.F_f,
                         r.sigma_f,
                         r.displacement_at_F_f,
                         r.largest_fragment,
                         double(r.n_clumps),
                         double(r.n_bonds),
                         double(r.n_broken),
                         double(r.n_fragments),
                         double(r.steps),
                         r.wall_seconds,
                         double(status_code(r.status)),
                         double(r.curve.size())});
          for (const auto &p : r.curve)
            buffer.insert(buffer.end(), p.begin(), p.end());
        }
    }

    /// Sets the results of the tests recorded in `buffer`.
    void
    unpack_results(const std::vector<double> &all,
                   std::vector<CampaignTest> &tests)
    {
      for (std::size_t p = 0; p < all.size();)
        {
          const double *v = &all[p];
          auto &r   = tests[static_cast<unsigned>(v[shared_index])].result;
          r.d       = v[shared_d];
          r.h0      = v[shared_h0];
          r.F_c     = v[shared_F_c];
          r.F_f     = v[shared_F_f];
          r.sigma_f = v[shared_sigma_f];
          r.displacement_at_F_f  = v[shared_displacement_at_F_f];
          r.largest_fragment     = v[shared_largest_fragment];
          r.n_clumps             = v[shared_n_clumps];
          r.n_bonds              = v[shared_n_bonds];
          r.n_broken             = v[shared_n_broken];
          r.n_fragments          = v[shared_n_fragments];
          r.steps                = v[shared_steps];
          r.wall_seconds         = v[shared_wall_seconds];
          const int status       = v[shared_status];
          r.status               = status == 0 ?
                                     "ok" :
                                     (status == 1 ? "no split" : "failed (on another rank)");
          const unsigned n_curve = v[shared_n_curve];
          p += n_shared_values;
          r.curve.clear();
          for (unsigned q = 0; q < n_curve; ++q, p += n_curve_values)
            r.curve.push_back({all[p + curve_travel],
                               all[p + curve_force],
                               all[p + curve_broken_bonds],
                               all[p + curve_largest_fragment]});
        }
    }

    /// Every rank gets every result (the scalars and the curves), so that
    /// all take the same decisions.
    void
    share_results(const int                    n_ranks,
                  const std::vector<unsigned> &mine,
                  std::vector<CampaignTest>   &tests)
    {
      std::vector<double> local;
      pack_results(tests, mine, local);
      int              n_local = local.size();
      std::vector<int> counts(n_ranks), offsets(n_ranks);
      MPI_Allgather(
        &n_local, 1, MPI_INT, counts.data(), 1, MPI_INT, MPI_COMM_WORLD);
      int total = 0;
      for (int r = 0; r < n_ranks; ++r)
        {
          offsets[r] = total;
          total += counts[r];
        }
      std::vector<double> all(total);
      MPI_Allgatherv(local.data(),
                     n_local,
                     MPI_DOUBLE,
                     all.data(),
                     counts.data(),
                     offsets.data(),
                     MPI_DOUBLE,
                     MPI_COMM_WORLD);
      unpack_results(all, tests);
    }
  } // namespace

  std::vector<CampaignTest>
  draw_campaign_tests(const std::vector<SizeClass> &classes,
                      const unsigned                tests_per_class,
                      const std::uint64_t           scene_seed)
  {
    std::vector<CampaignTest> tests;
    for (unsigned c = 0; c < classes.size(); ++c)
      for (unsigned k = 0; k < tests_per_class; ++k)
        {
          CampaignTest t;
          t.index      = tests.size();
          t.size_class = c;
          t.seed       = test_seed(scene_seed, t.index);
          std::mt19937_64 rng(t.seed ^ 0xd1b54a32d192ed03ULL);
          t.d = std::uniform_real_distribution<double>(classes[c].d_min,
                                                       classes[c].d_max)(rng);
          tests.push_back(t);
        }
    return tests;
  }

  void
  run_campaign_tests(const CrushingSetup       &setup,
                     const unsigned             threads,
                     const bool                 keep_curves,
                     std::vector<CampaignTest> &tests)
  {
    // MPI ranks (when started with mpirun) take every size-th test
    const MpiPlace        place = mpi_place();
    std::vector<unsigned> mine;
    for (unsigned k = place.rank; k < tests.size(); k += place.size)
      mine.push_back(k);

    const unsigned n_threads =
      threads > 0 ? threads : std::max(1u, std::thread::hardware_concurrency());
    run_on_threads(setup, n_threads, keep_curves, mine, tests);
    // SIGINT/SIGTERM: the tests under way stopped, none was started after
    throw_if_stop_requested();
    if (place.size > 1)
      share_results(place.size, mine, tests);
  }

} // namespace rockfill::cases
