// The crushing campaign's tables and statistics: tests.csv, curves.csv,
// survival.csv, and in summary.json the Weibull fits per class and pooled
// with the KS test, the size effect, the counts and the timings.
#pragma once

#include <cases/io/csv.h>
#include <cases/scenes/crushing/crushing_campaign_tests.h>
#include <cases/scenes/scene.h>
#include <cases/stats/weibull.h>

#include <cstddef>
#include <vector>

namespace rockfill::cases
{
  /// The columns of survival.csv, by index.
  enum SurvivalColumn : std::size_t
  {
    survival_class = 0,    ///< the size class, pooled_class for the pool
    survival_sigma_f,      ///< Pa
    survival_probability,  ///< S at the strength's rank
    survival_normalised,   ///< sigma_f/sigma0 (regression)
    survival_ln_sigma,     ///< ln sigma_f
    survival_lnln_survival ///< ln ln (1/S)
  };

  /// The size class of survival.csv's rows of the pooled tests.
  constexpr double pooled_class = -1.0;

  /// What the statistics give the plots.
  struct CampaignStatistics
  {
    CsvTable survival; ///< survival.csv: the classes', then the pool's rows
    /// mean d and regression sigma0 of each class with 3 or more splits
    std::vector<double> class_d, class_s0;
    /// the strengths of the tests with a major split (sorted if 3 or more)
    std::vector<double> pooled;
  };

  /// tests.csv, curves.csv and results/failed_tests; returns the sum of
  /// the tests' wall-clock times.
  double
  write_test_tables(RunContext &ctx, const std::vector<CampaignTest> &tests);

  /// results/statistics (per class, pooled, size effect) and survival.csv.
  CampaignStatistics
  write_statistics(RunContext                      &ctx,
                   const std::vector<CampaignTest> &tests,
                   const std::vector<SizeClass>    &classes,
                   PlottingPosition                 plotting);

  /// counts, timings_s and parallel in summary.json.
  void
  write_campaign_counts(RunContext                      &ctx,
                        const std::vector<CampaignTest> &tests,
                        double                           campaign_seconds,
                        double                           sum_of_test_seconds,
                        unsigned                         threads);
} // namespace rockfill::cases
