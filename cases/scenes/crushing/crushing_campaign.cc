// The crushing campaign: parameters, and the run from the tests to the
// statistics, the calibration and the plots.
#include <cases/input/parameter_binding.h>
#include <cases/scenes/crushing/crushing_campaign.h>

#include <cases/input/input_error.h>
#include <cases/scenes/crushing/crushing_campaign_outputs.h>
#include <cases/scenes/crushing/crushing_campaign_plots.h>
#include <cases/stats/seeds.h>

#include <dem/io/text_input.h>

#include <chrono>
#include <memory>
#include <stdexcept>

namespace rockfill::cases
{
  using dealii::ParameterHandler;
  namespace Patterns = dealii::Patterns;
  using Clock        = std::chrono::steady_clock;

  namespace
  {
    double
    seconds_since(const Clock::time_point t0)
    {
      return std::chrono::duration<double>(Clock::now() - t0).count();
    }

    /// "d_min-d_max" (or "d_min:d_max") as two strict numbers: every
    /// separator is tried, so that "1e-3-2e-3" reads as 1e-3 and 2e-3.
    bool
    split_size_class(const std::string &item, SizeClass &c)
    {
      for (auto sep = item.find_first_of("-:", 1); sep != std::string::npos;
           sep      = item.find_first_of("-:", sep + 1))
        {
               const auto lo = dem::parse_finite(item.substr(0, sep));
               const auto hi = dem::parse_finite(item.substr(sep + 1));
               if (lo && hi)
            {
                   c.d_min = *lo;
                   c.d_max = *hi;
                   return true;
            }
        }
      return false;
    }

    /// The size classes of campaign/size classes ('d_min-d_max' in m).
    std::vector<SizeClass>
    parse_size_classes(const std::vector<std::string> &items, ErrorList &errors)
    {
      std::vector<SizeClass> classes;
      for (std::string item : items)
        {
          const auto b = item.find_first_not_of(" \t"),
                     e = item.find_last_not_of(" \t");
          if (b == std::string::npos)
            continue;
          item = item.substr(b, e - b + 1);
          SizeClass c;
          if (!split_size_class(item, c))
            {
              errors.add("campaign/size classes: '" + item +
                         "' is not 'd_min-d_max' in metres (two finite "
                         "decimal numbers)");
              continue;
            }
          // the grains are built as grain/diameter is: 1e-4 .. 10 m
          if (!(c.d_min > 0.0) || !(c.d_max >= c.d_min))
            errors.add("campaign/size classes: '" + item +
                       "' needs 0 < d_min <= d_max");
          else if (c.d_min < 1e-4 || c.d_max > 10.0)
            errors.add("campaign/size classes: '" + item +
                       "' is outside 1e-4 .. 10 m (grain/diameter's range)");
          classes.push_back(c);
        }
      return classes;
    }

    /// The regression fit of the tests with a major split.
    WeibullFit
    pooled_fit(const std::vector<CampaignTest> &tests,
               const PlottingPosition           plotting)
    {
      std::vector<double> pooled;
      for (const auto &t : tests)
        if (t.result.status == "ok")
          pooled.push_back(t.result.sigma_f);
      if (pooled.size() < 3)
        throw dem::SimulationError("crushing campaign: fewer than 3 tests "
                                   "ended with a major split; no statistics");
      return weibull_regression(pooled, plotting);
    }
  } // namespace

  std::uint64_t
  campaign_seed(const std::uint64_t scene_seed, const unsigned k)
  {
    // the seeds the calibration has derived from the first (k + 0x50: apart
    // from those a study derives from the same seed)
    return k == 0 ? scene_seed : derived_seed(scene_seed, k + 0x50ULL);
  }

  void
  CampaignParameters::declare(ParameterHandler &prm)
  {
    prm.enter_subsection("campaign");
    bind_parameter(prm,
                   "size classes",
                   size_classes,
                   "Size classes as d_min-d_max in m, comma separated (the "
                   "paper's four classes by default); diameters uniform in "
                   "each class",
                   Patterns::List(Patterns::Anything(), 1));
    bind_parameter(prm,
                   "tests per class",
                   tests_per_class,
                   "Number of tests in each size class",
                   Patterns::Integer(3, 100000));
    bind_parameter(prm,
                   "threads",
                   threads,
                   "Worker threads; 0 = all cores",
                   Patterns::Integer(0, 1024));
    bind_parameter(
      prm,
      "plotting position",
      plotting,
      "Plotting position of the regression fit: mean rank S = 1 - "
      "i/(N+1), median rank 1 - (i-0.3)/(N+0.4), Hazen 1 - (i-0.5)/N",
      Patterns::Selection("mean rank|median rank|hazen"));
    prm.leave_subsection();
  }

  void
  CrushingCampaignScene::declare_parameters(ParameterHandler &prm)
  {
    setup_.declare(prm);
    campaign_.declare(prm);
    calibration_.declare(prm);
  }

  void
  CrushingCampaignScene::parse_parameters(ParameterHandler &)
  {
    ErrorList errors;
    errors.collect([&] { setup_.check(); });
    plotting_ = plotting_position_from_string(campaign_.plotting);
    classes_  = parse_size_classes(campaign_.size_classes, errors);
    if (classes_.empty())
      errors.add("campaign/size classes: no class given");
    if (calibration_.enabled && setup_.grains.clump_size_ratio == 0.0 &&
        setup_.clump_size_mode != "relative")
      errors.add("calibration/enabled = true needs clumps relative to the "
                 "grain (crushing/clump size mode = relative or grains/clump "
                 "size ratio > 0): a grain material's clumps scale with its "
                 "grains");
    if (calibration_.enabled && calibration_.calibrate_modulus &&
        setup_.grains.distribution != "weibull")
      errors.add("calibration/calibrate modulus = true needs grains/strength "
                 "distribution = weibull (its modulus is what is adjusted)");
    errors.throw_if_any();
  }

  void
  CrushingCampaignScene::prepare(const SceneInfo &info)
  {
    info_ = info;
  }

  std::vector<CrushingCampaignScene::Test>
  CrushingCampaignScene::run_tests(const bool          keep_curves,
                                   const std::uint64_t seed) const
  {
    std::vector<Test> tests =
      draw_campaign_tests(classes_, campaign_.tests_per_class, seed);
    run_campaign_tests(setup_, campaign_.threads, keep_curves, tests);
    return tests;
  }

  std::vector<CrushingCampaignScene::Test>
  CrushingCampaignScene::run_calibrated_campaigns(
    RunContext              &ctx,
    BondStrengthCalibration &calibration)
  {
    // calibration/campaigns independent campaigns per iteration: the
    // scene seed's, then seeds derived from it; the calibration matches
    // the mean of their fits (the paper's figures are one campaign's fit:
    // the mean estimates its expectation, not one seed's sample)
    const unsigned n_campaigns =
      calibration_.enabled ? calibration_.campaigns : 1;
    for (unsigned it = 0;; ++it)
      {
        const auto              ti = Clock::now();
        std::vector<Test>       first;
        std::vector<WeibullFit> fits;
        for (unsigned k = 0; k < n_campaigns; ++k)
          {
            std::vector<Test> tests =
              run_tests(k == 0, campaign_seed(info_.seed, k));
            fits.push_back(pooled_fit(tests, plotting_));
            if (k == 0)
              first = std::move(tests);
          }
        if (calibration.finished(
              it, fits, setup_.grains, seconds_since(ti), ctx))
          return first;
        calibration.adjust(mean_fit(fits), setup_.grains);
      }
  }

  GrainSceneParameters
  CrushingCampaignScene::calibrated_material() const
  {
    GrainSceneParameters g = setup_.grains;
    // the clumps as the tests built them (crushing_test.cc): a ratio of
    // the grain's diameter
    if (g.clump_size_ratio == 0.0 && setup_.clump_size_mode == "relative")
      g.clump_size_ratio = setup_.clump_size_ratio;
    return g;
  }

  void
  CrushingCampaignScene::run(RunContext &ctx)
  {
    const auto t0 = Clock::now();
    // MPI only when started with mpirun (several ranks); no PETSc
    const auto mpi = MpiSession::start_if_launched();

    BondStrengthCalibration calibration(calibration_);
    const std::vector<Test> tests = run_calibrated_campaigns(ctx, calibration);
    if (ctx.info.mpi_worker)
      return; // rank 0 writes
    calibration.write(ctx);
    calibration.write_material(ctx, calibrated_material(), tests.size());

    const double             cpu_seconds = write_test_tables(ctx, tests);
    const CampaignStatistics stats =
      write_statistics(ctx, tests, classes_, plotting_);
    if (ctx.info.plots)
      write_campaign_plots(ctx, tests, classes_, stats, plotting_);
    write_campaign_counts(
      ctx, tests, seconds_since(t0), cpu_seconds, campaign_.threads);
  }
} // namespace rockfill::cases
