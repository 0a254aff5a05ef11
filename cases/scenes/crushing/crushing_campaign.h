// Scene type `crushing campaign`: many single-particle crushing tests per
// size class, run in parallel, with Weibull statistics, the KS test, the
// size effect and an optional calibration of the bond strengths.
#pragma once

#include <cases/scenes/crushing/crushing_test.h>
#include <cases/scenes/scene.h>
#include <cases/stats/weibull.h>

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

  /**
   * @brief The `crushing campaign` scene (the source paper's 120 tests,
   * Tables 1 and 2). Tests run on all cores (std::thread) and, when
   * started with mpirun, over the MPI ranks too (rank 0 gathers and
   * writes); every test has its own seed, derived from the scene seed and
   * the test's index, so the campaign is the same whatever the number of
   * threads or ranks.
   */
  class CrushingCampaignScene : public Scene
  {
  public:
    void
    declare_parameters(dealii::ParameterHandler &prm) override;
    void
    parse_parameters(dealii::ParameterHandler &prm) override;
    void
    prepare(const SceneInfo &info) override;
    void
    run(RunContext &context) override;

    /// One test of the campaign and its result.
    struct Test
    {
      unsigned       index = 0, size_class = 0;
      std::uint64_t  seed = 0;
      double         d    = 0.0;
      CrushingResult result;
    };

  private:
    /// Runs all tests with the current setup (threads and MPI ranks);
    /// every rank ends with every result.
    std::vector<Test>
    run_tests(bool keep_curves) const;

    CrushingSetup            setup_;
    std::vector<std::string> size_classes_  = {"0.0095-0.0191",
                                               "0.0191-0.0254",
                                               "0.0254-0.0381",
                                               "0.0381-0.0504"};
    std::string              plotting_name_ = "mean rank";
    std::vector<SizeClass>   classes_;
    unsigned                 tests_per_class_ = 30;
    unsigned                 threads_         = 0;
    PlottingPosition         plotting_        = PlottingPosition::mean_rank;
    // calibration
    bool      calibrate_ = false, calibrate_modulus_ = true;
    double    target_sigma0_ = 5.33e6, target_m_ = 2.43;
    unsigned  max_iterations_   = 8;
    double    tolerance_sigma0_ = 0.02, tolerance_m_ = 0.05;
    SceneInfo info_;
  };
} // namespace rockfill::cases
