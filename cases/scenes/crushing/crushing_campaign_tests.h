// The tests of a crushing campaign: drawn from the size classes, run on
// all cores and, when started with mpirun, over the MPI ranks, every rank
// ending with every result.
#pragma once

#include <cases/run/mpi_session.h>
#include <cases/scenes/crushing/crushing_test.h>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace rockfill::cases
{
  /// One size class of the campaign: diameters uniform in [d_min, d_max].
  struct SizeClass
  {
    double d_min = 0.0, d_max = 0.0; ///< m
    std::string
    label() const;
  };

  /// One test of the campaign and its result.
  struct CampaignTest
  {
    unsigned       index = 0, size_class = 0;
    std::uint64_t  seed = 0;
    double         d    = 0.0;
    CrushingResult result;
  };

  /// A test's status as a number (tests.csv): 0 ok, 1 no split, 2 failed.
  int
  status_code(const std::string &status);

  /**
   * @brief The campaign's tests, `tests_per_class` of each class in turn.
   * Every test has its own seed, derived from the scene seed and the
   * test's index, and its diameter drawn with it, so the campaign is the
   * same whatever the number of threads or ranks.
   */
  std::vector<CampaignTest>
  draw_campaign_tests(const std::vector<SizeClass> &classes,
                      unsigned                      tests_per_class,
                      std::uint64_t                 scene_seed);

  /**
   * @brief Runs every test with `setup` on `threads` worker threads (0 =
   * all cores); MPI ranks, when MPI is initialised, take every size-th
   * test and share their results, so that every rank ends with every
   * result. Throws if a stop was requested.
   */
  void
  run_campaign_tests(const CrushingSetup       &setup,
                     unsigned                   threads,
                     bool                       keep_curves,
                     std::vector<CampaignTest> &tests);
} // namespace rockfill::cases
