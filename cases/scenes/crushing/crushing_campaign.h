// Scene type `crushing campaign`: many single-particle crushing tests per
// size class, run in parallel, with Weibull statistics, the KS test, the
// size effect and an optional calibration of the bond strengths.
#pragma once

#include <cases/scenes/crushing/crushing_calibration.h>
#include <cases/scenes/crushing/crushing_campaign_tests.h>
#include <cases/scenes/crushing/crushing_test.h>
#include <cases/scenes/scene.h>
#include <cases/stats/weibull.h>

#include <string>
#include <vector>

namespace rockfill::cases
{
  /// Subsection `campaign`: the size classes and how the tests run.
  struct CampaignParameters
  {
    std::vector<std::string> size_classes    = {"0.0095-0.0191",
                                                "0.0191-0.0254",
                                                "0.0254-0.0381",
                                                "0.0381-0.0504"};
    unsigned                 tests_per_class = 30;
    unsigned                 threads         = 0; ///< 0 = all cores
    std::string              plotting        = "mean rank";

    /// Declares and binds the subsection (the struct must outlive prm).
    void
    declare(dealii::ParameterHandler &prm);
  };

  /**
   * @brief The `crushing campaign` scene (the source paper's 120 tests,
   * Tables 1 and 2). Tests run on all cores (std::thread) and, when
   * started with mpirun, over the MPI ranks too (rank 0 gathers and
   * writes); every test has its own seed, derived from the scene seed and
   * the test's index, so the campaign is the same whatever the number of
   * threads or ranks.
   */
  /// The seed of campaign k (0-based) of a calibration: the scene seed
  /// for k = 0, then seeds derived from it (0 <= seed < 2^31 - 1).
  std::uint64_t
  campaign_seed(std::uint64_t scene_seed, unsigned k);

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
    using Test = CampaignTest;

  private:
    /// Runs all tests with the current setup (threads and MPI ranks);
    /// every rank ends with every result.
    std::vector<Test>
    run_tests(bool keep_curves, std::uint64_t seed) const;
    /// Runs campaigns until the calibration is finished (one campaign
    /// without calibration); the tests of the last one.
    std::vector<Test>
    run_calibrated_campaigns(RunContext              &ctx,
                             BondStrengthCalibration &calibration);

    /// The grains of the last campaign as a grain material: its clump
    /// size as a ratio of the grain's diameter.
    GrainSceneParameters
    calibrated_material() const;

    CrushingSetup          setup_;
    CampaignParameters     campaign_;
    CalibrationParameters  calibration_;
    std::vector<SizeClass> classes_;
    PlottingPosition       plotting_ = PlottingPosition::mean_rank;
    SceneInfo              info_;
  };
} // namespace rockfill::cases
