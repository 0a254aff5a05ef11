// The crushing campaign: tests in parallel, statistics, calibration.
#include <cases/input/parameter_binding.h>
#include <cases/io/csv.h>
#include <cases/scenes/crushing/crushing_campaign.h>

#include <cases/input/input_error.h>
#include <cases/io/plot.h>
#include <cases/run/stop_signals.h>

#include <mpi.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <mutex>
#include <random>
#include <sstream>
#include <thread>

namespace rockfill::cases
{
  using dealii::ParameterHandler;
  namespace Patterns = dealii::Patterns;

  std::string
  SizeClass::label() const
  {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.1f-%.1f mm", 1e3 * d_min, 1e3 * d_max);
    return buf;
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

    /// The paper's Tables 1 and 2 (shared/reference/paper-data.md).
    struct PaperClass
    {
      double d_min, d_max, sigma0, m, d30;
    };
    const PaperClass paper_table[] = {{0.0095, 0.0191, 6.95e6, 2.29, 0.12},
                                      {0.0191, 0.0254, 4.39e6, 3.21, 0.21},
                                      {0.0254, 0.0381, 4.90e6, 2.58, 0.10},
                                      {0.0381, 0.0504, 4.73e6, 2.20, 0.14}};
    const double     paper_pooled_sigma0 = 5.33e6, paper_pooled_m = 2.43;

    int
    mpi_env(const char *a, const char *b)
    {
      for (const char *name : {a, b})
        if (const char *v = std::getenv(name))
          return std::atoi(v);
      return -1;
    }

    Json
    fit_json(const WeibullFit &f)
    {
      Json j              = Json::object();
      j["sigma0_Pa"]      = (f.sigma0);
      j["sigma0_95ci_Pa"] = Json::array({f.sigma0_low, f.sigma0_high});
      j["m"]              = (f.m);
      j["m_95ci"]         = Json::array({f.m_low, f.m_high});
      if (f.method == "regression")
        j["r_squared"] = (f.r_squared);
      return j;
    }

    Json
    report_json(const WeibullReport &r)
    {
      Json j                  = Json::object();
      j["n"]                  = (r.n);
      j["regression"]         = (fit_json(r.regression));
      j["maximum_likelihood"] = (fit_json(r.likelihood));
      JsonNode ks             = JsonNode(j)["kolmogorov_smirnov"];
      ks.set("against", "the regression fit");
      ks.set("D_n", r.ks_d);
      ks.set("p_value_exact", r.ks_p);
      JsonNode crit = ks["critical_values"];
      for (std::size_t k = 0; k < r.ks_alpha.size(); ++k)
        {
          char key[32];
          std::snprintf(key, sizeof key, "alpha_%.2f", r.ks_alpha[k]);
          crit.set(key, r.ks_critical[k]);
        }
      ks.set("note",
             "parameters fitted from the same sample: the critical "
             "values are conservative (Lilliefors)");
      return j;
    }
  } // namespace

  void
  CrushingCampaignScene::declare_parameters(ParameterHandler &prm)
  {
    setup_.declare(prm);
    prm.enter_subsection("campaign");
    bind_parameter(prm,
                   "size classes",
                   size_classes_,
                   "Size classes as d_min-d_max in m, comma separated (the "
                   "paper's four classes by default); diameters uniform in "
                   "each class",
                   Patterns::List(Patterns::Anything(), 1));
    bind_parameter(prm,
                   "tests per class",
                   tests_per_class_,
                   "Number of tests in each size class",
                   Patterns::Integer(3, 100000));
    bind_parameter(prm,
                   "threads",
                   threads_,
                   "Worker threads; 0 = all cores",
                   Patterns::Integer(0, 1024));
    bind_parameter(
      prm,
      "plotting position",
      plotting_name_,
      "Plotting position of the regression fit: mean rank S = 1 - "
      "i/(N+1), median rank 1 - (i-0.3)/(N+0.4), Hazen 1 - (i-0.5)/N",
      Patterns::Selection("mean rank|median rank|hazen"));
    prm.leave_subsection();
    prm.enter_subsection("calibration");
    bind_parameter(prm,
                   "enabled",
                   calibrate_,
                   "Calibrate the bond strengths so that the pooled "
                   "campaign's regression sigma0 and m match the targets",
                   Patterns::Bool());
    bind_parameter(
      prm,
      "target sigma0",
      target_sigma0_,
      "Target pooled characteristic strength (Pa; paper: 5.33 MPa)",
      Patterns::Double(1.0, 1e12));
    bind_parameter(prm,
                   "target m",
                   target_m_,
                   "Target pooled Weibull modulus (paper: 2.43)",
                   Patterns::Double(0.1, 1000.0));
    bind_parameter(prm,
                   "calibrate modulus",
                   calibrate_modulus_,
                   "Also adjust the Weibull modulus of the bond strengths "
                   "(grains/strength spread, needs strength distribution "
                   "= weibull) to match the target m",
                   Patterns::Bool());
    bind_parameter(prm,
                   "max iterations",
                   max_iterations_,
                   "Most campaigns run by the calibration",
                   Patterns::Integer(1, 100));
    bind_parameter(prm,
                   "tolerance sigma0",
                   tolerance_sigma0_,
                   "Relative tolerance on sigma0",
                   Patterns::Double(1e-6, 1.0));
    bind_parameter(prm,
                   "tolerance m",
                   tolerance_m_,
                   "Relative tolerance on m",
                   Patterns::Double(1e-6, 1.0));
    prm.leave_subsection();
  }

  void
  CrushingCampaignScene::parse_parameters(ParameterHandler &)
  {
    ErrorList errors;
    errors.collect([&] { setup_.check(); });
    plotting_ = plotting_position_from_string(plotting_name_);
    classes_.clear();
    for (std::string item : size_classes_)
      {
        const auto b = item.find_first_not_of(" \t"),
                   e = item.find_last_not_of(" \t");
        if (b == std::string::npos)
          continue;
        item            = item.substr(b, e - b + 1);
        const auto dash = item.find_first_of("-:", 1);
        SizeClass  c;
        try
          {
            if (dash == std::string::npos)
              throw std::invalid_argument(item);
            std::size_t used = 0;
            c.d_min          = std::stod(item.substr(0, dash), &used);
            c.d_max          = std::stod(item.substr(dash + 1));
          }
        catch (const std::exception &)
          {
            errors.add("campaign/size classes: '" + item +
                       "' is not 'd_min-d_max' in metres");
            continue;
          }
        if (!(c.d_min > 0.0) || !(c.d_max >= c.d_min))
          errors.add("campaign/size classes: '" + item +
                     "' needs 0 < d_min <= d_max");
        classes_.push_back(c);
      }
    if (classes_.empty())
      errors.add("campaign/size classes: no class given");
    if (calibrate_ && calibrate_modulus_ &&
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
  CrushingCampaignScene::run_tests(const bool keep_curves) const
  {
    std::vector<Test> tests;
    for (unsigned c = 0; c < classes_.size(); ++c)
      for (unsigned k = 0; k < tests_per_class_; ++k)
        {
          Test t;
          t.index      = tests.size();
          t.size_class = c;
          t.seed       = test_seed(info_.seed, t.index);
          std::mt19937_64 rng(t.seed ^ 0xd1b54a32d192ed03ULL);
          t.d = std::uniform_real_distribution<double>(classes_[c].d_min,
                                                       classes_[c].d_max)(rng);
          tests.push_back(t);
        }

    // MPI ranks (when started with mpirun) take every size-th test
    int rank = 0, size = 1;
    int mpi_ready = 0;
    MPI_Initialized(&mpi_ready);
    if (mpi_ready)
      {
        MPI_Comm_rank(MPI_COMM_WORLD, &rank);
        MPI_Comm_size(MPI_COMM_WORLD, &size);
      }
    std::vector<unsigned> mine;
    for (unsigned k = rank; k < tests.size(); k += size)
      mine.push_back(k);

    const unsigned n_threads =
      threads_ > 0 ? threads_ :
                     std::max(1u, std::thread::hardware_concurrency());
    std::atomic<unsigned> next{0};
    std::mutex            report;
    auto                  worker = [&]() {
      for (;;)
        {
          const unsigned j = next.fetch_add(1);
          if (j >= mine.size() || stop_signal != 0)
            return;
          Test &t = tests[mine[j]];
          try
            {
              t.result = run_crushing_test(setup_, t.d, t.seed, keep_curves);
            }
          catch (const std::exception &e)
            {
              t.result.d      = t.d;
              t.result.status = std::string("failed: ") + e.what();
            }
        }
    };
    std::vector<std::thread> pool;
    for (unsigned w = 0; w < std::min<unsigned>(n_threads, mine.size()); ++w)
      pool.emplace_back(worker);
    for (auto &th : pool)
      th.join();
    // SIGINT/SIGTERM: the tests under way stopped, none was started after
    throw_if_stop_requested();

    if (size > 1)
      {
        // gather the scalar results and the curves
        constexpr int       nv = 14;
        std::vector<double> local;
        for (const unsigned k : mine)
          {
            const auto  &r = tests[k].result;
            const double status =
              r.status == "ok" ? 0 : (r.status == "no split" ? 1 : 2);
            local.insert(local.end(),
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
                          status,
                          double(r.curve.size())});
            for (const auto &p : r.curve)
              local.insert(local.end(), p.begin(), p.end());
          }
        // every rank gets every result, so that all take the same decisions
        int              n_local = local.size();
        std::vector<int> counts(size), offsets(size);
        MPI_Allgather(
          &n_local, 1, MPI_INT, counts.data(), 1, MPI_INT, MPI_COMM_WORLD);
        int total = 0;
        for (int r = 0; r < size; ++r)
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
        for (std::size_t p = 0; p < all.size();)
          {
            auto &r = tests[static_cast<unsigned>(all[p])].result;
            r.d = all[p + 1], r.h0 = all[p + 2], r.F_c = all[p + 3],
            r.F_f     = all[p + 4];
            r.sigma_f = all[p + 5], r.displacement_at_F_f = all[p + 6];
            r.largest_fragment = all[p + 7];
            r.n_clumps = all[p + 8], r.n_bonds = all[p + 9],
            r.n_broken    = all[p + 10];
            r.n_fragments = all[p + 11], r.steps = all[p + 12];
            r.wall_seconds         = all[p + 13];
            const int status       = all[p + nv];
            r.status               = status == 0 ? "ok" :
                                                   (status == 1 ? "no split" :
                                                                  "failed (on another rank)");
            const unsigned n_curve = all[p + nv + 1];
            p += nv + 2;
            r.curve.clear();
            for (unsigned q = 0; q < n_curve; ++q, p += 4)
              r.curve.push_back({all[p], all[p + 1], all[p + 2], all[p + 3]});
          }
      }
    return tests;
  }

  void
  CrushingCampaignScene::run(RunContext &ctx)
  {
    using Clock   = std::chrono::steady_clock;
    const auto t0 = Clock::now();

    // MPI only when started with mpirun (several ranks); no PETSc
    struct MpiSession
    {
      MpiSession()
      {
        int provided = 0;
        MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
      }
      ~MpiSession()
      {
        MPI_Finalize();
      }
    };
    std::unique_ptr<MpiSession> mpi;
    if (mpi_env("OMPI_COMM_WORLD_SIZE", "PMI_SIZE") > 1)
      mpi = std::make_unique<MpiSession>();
    const bool root = !ctx.info.mpi_worker;

    // --- calibration: scale the bond strengths, adjust their modulus -------
    JsonNode          cal_json = ctx.results()["calibration"];
    std::vector<Test> tests;
    CsvTable          cal_table({"iteration",
                                 "bond_tensile_strength_Pa",
                                 "bond_shear_strength_Pa",
                                 "bond_strength_modulus",
                                 "sigma0_Pa",
                                 "m",
                                 "wall_clock_s"});
    const unsigned    iterations  = calibrate_ ? max_iterations_ : 1;
    double            prev_spread = -1.0, prev_m = -1.0;
    for (unsigned it = 0; it < iterations; ++it)
      {
        const auto ti = Clock::now();
        tests         = run_tests(true);
        std::vector<double> pooled;
        for (const auto &t : tests)
          if (t.result.status == "ok")
            pooled.push_back(t.result.sigma_f);
        if (pooled.size() < 3)
          throw dem::SimulationError("crushing campaign: fewer than 3 tests "
                                     "ended with a major split; no statistics");
        const auto fit = weibull_regression(pooled, plotting_);
        cal_table.add_row(
          {double(it),
           setup_.grains.tensile_strength,
           setup_.grains.shear_strength,
           setup_.grains.spread,
           fit.sigma0,
           fit.m,
           std::chrono::duration<double>(Clock::now() - ti).count()});
        if (!calibrate_)
          break;
        const double e_s  = fit.sigma0 / target_sigma0_ - 1.0;
        const double e_m  = fit.m / target_m_ - 1.0;
        const bool   done = std::abs(e_s) < tolerance_sigma0_ &&
                          (!calibrate_modulus_ || std::abs(e_m) < tolerance_m_);
        if (done || it + 1 == iterations)
          {
            cal_json.set("converged", done);
            cal_json.set("iterations", it + 1);
            cal_json.set("bond_tensile_strength_Pa",
                         setup_.grains.tensile_strength);
            cal_json.set("bond_shear_strength_Pa",
                         setup_.grains.shear_strength);
            cal_json.set("bond_strength_modulus", setup_.grains.spread);
            cal_json.set("sigma0_Pa", fit.sigma0);
            cal_json.set("m", fit.m);
            cal_json.set("residual_sigma0", e_s);
            cal_json.set("residual_m", e_m);
            if (!done)
              ctx.summary["warnings"].push("calibration did not reach its "
                                           "tolerances in max iterations");
            break;
          }
        // sigma0 scales with the bond strength (brittle, linear elastic up
        // to failure: measured 13.4 -> 52.5 MPa for 5 -> 20 MPa bonds)
        const double f = target_sigma0_ / fit.sigma0;
        setup_.grains.tensile_strength *= f;
        setup_.grains.shear_strength *= f;
        if (calibrate_modulus_)
          {
            // secant on log m against log(bond modulus); first step
            // proportional
            double next = setup_.grains.spread * target_m_ / fit.m;
            if (prev_spread > 0.0 && std::abs(std::log(fit.m / prev_m)) > 1e-6)
              {
                const double slope =
                  std::log(fit.m / prev_m) /
                  std::log(setup_.grains.spread / prev_spread);
                if (slope > 0.05)
                  next = setup_.grains.spread *
                         std::exp(std::log(target_m_ / fit.m) / slope);
              }
            prev_spread          = setup_.grains.spread;
            prev_m               = fit.m;
            setup_.grains.spread = std::clamp(next, 0.2, 1000.0);
          }
      }
    if (!root)
      return;
    if (!calibrate_)
      ctx.results().set("calibration", "not run (calibration/enabled = false)");
    else
      ctx.output.write("calibration.csv",
                       [&](std::ostream &o) { cal_table.write(o); });

    // --- tables -----------------------------------------------------------
    CsvTable table({"test",
                    "class",
                    "d_m",
                    "h0_m",
                    "F_c_N",
                    "F_f_N",
                    "sigma_f_Pa",
                    "displacement_at_F_f_m",
                    "largest_fragment_mass_fraction",
                    "fragments",
                    "clumps",
                    "bonds",
                    "broken_bonds",
                    "steps",
                    "wall_clock_s",
                    "status"});
    CsvTable curves({"test", "class", "platen_displacement_m", "force_N"});
    JsonNode failed = ctx.results()["failed_tests"];
    failed.assign(Json::array());
    double cpu_seconds = 0.0;
    for (const auto &t : tests)
      {
        const auto &r = t.result;
        const int   status =
          r.status == "ok" ? 0 : (r.status == "no split" ? 1 : 2);
        table.add_row({double(t.index),
                       double(t.size_class),
                       r.d,
                       r.h0,
                       r.F_c,
                       r.F_f,
                       r.sigma_f,
                       r.displacement_at_F_f,
                       r.largest_fragment,
                       double(r.n_fragments),
                       double(r.n_clumps),
                       double(r.n_bonds),
                       double(r.n_broken),
                       double(r.steps),
                       r.wall_seconds,
                       double(status)});
        for (const auto &p : r.curve)
          curves.add_row({double(t.index), double(t.size_class), p[0], p[1]});
        cpu_seconds += r.wall_seconds;
        if (status != 0)
          {
            Json f      = Json::object();
            f["test"]   = (t.index);
            f["d_m"]    = (r.d);
            f["status"] = (r.status);
            failed.push(f);
          }
      }
    ctx.output.write("tests.csv", [&](std::ostream &o) { table.write(o); });
    ctx.output.write("curves.csv", [&](std::ostream &o) { curves.write(o); });

    // --- statistics per class and pooled ------------------------------------
    JsonNode stats = ctx.results()["statistics"];
    stats.set("plotting_position", to_string(plotting_));
    stats.set("strength", "sigma_f = F_f/(h0 t), t = 1 m");
    CsvTable            survival({"class",
                                  "sigma_f_Pa",
                                  "survival",
                                  "sigma_over_sigma0",
                                  "ln_sigma",
                                  "lnln_inv_survival"});
    std::vector<double> class_d, class_s0;
    std::vector<double> pooled;
    JsonNode            per_class = stats["classes"];
    per_class.assign(Json::array());
    for (unsigned c = 0; c < classes_.size(); ++c)
      {
        std::vector<double> s, d;
        for (const auto &t : tests)
          if (t.size_class == c && t.result.status == "ok")
            {
              s.push_back(t.result.sigma_f);
              d.push_back(t.result.d);
              pooled.push_back(t.result.sigma_f);
            }
        Json j        = Json::object();
        j["class"]    = (classes_[c].label());
        j["tests_ok"] = (static_cast<unsigned>(s.size()));
        if (s.size() >= 3)
          {
            const auto rep  = weibull_report(s, plotting_);
            j["statistics"] = (report_json(rep));
            double dm       = 0.0;
            for (const double v : d)
              dm += v / d.size();
            j["mean_d_m"] = (dm);
            class_d.push_back(dm);
            class_s0.push_back(rep.regression.sigma0);
            std::sort(s.begin(), s.end());
            for (unsigned i = 0; i < s.size(); ++i)
              {
                const double S = survival_at_rank(i + 1, s.size(), plotting_);
                survival.add_row({double(c),
                                  s[i],
                                  S,
                                  s[i] / rep.regression.sigma0,
                                  std::log(s[i]),
                                  std::log(std::log(1.0 / S))});
              }
          }
        for (const auto &p : paper_table)
          if (std::abs(p.d_min - classes_[c].d_min) < 1e-6 &&
              std::abs(p.d_max - classes_[c].d_max) < 1e-6)
            {
              JsonNode pj = JsonNode(j)["paper"];
              pj.set("sigma0_Pa", p.sigma0);
              pj.set("m", p.m);
              pj.set("D_30", p.d30);
            }
        per_class.push(j);
      }
    if (pooled.size() >= 3)
      {
        const auto rep = weibull_report(pooled, plotting_);
        JsonNode   pj  = stats["pooled"];
        pj.assign(report_json(rep));
        pj["paper"].set("sigma0_Pa", paper_pooled_sigma0);
        pj["paper"].set("m", paper_pooled_m);
        std::sort(pooled.begin(), pooled.end());
        for (unsigned i = 0; i < pooled.size(); ++i)
          {
            const double S = survival_at_rank(i + 1, pooled.size(), plotting_);
            survival.add_row({-1.0,
                              pooled[i],
                              S,
                              pooled[i] / rep.regression.sigma0,
                              std::log(pooled[i]),
                              std::log(std::log(1.0 / S))});
          }
        if (class_d.size() >= 2)
          {
            const auto se = size_effect(class_d, class_s0);
            JsonNode   sj = stats["size_effect"];
            sj.set("exponent", se.exponent);
            sj.set("exponent_95ci", Json::array());
            sj["exponent_95ci"].push(se.exponent_low);
            sj["exponent_95ci"].push(se.exponent_high);
            sj.set("r_squared", se.r_squared);
            sj.set("minus_3_over_m", -3.0 / rep.regression.m);
            sj.set("minus_2_over_m", -2.0 / rep.regression.m);
            sj.set("note",
                   "sigma0 of each class against its mean d (log-log); "
                   "-3/m is the 3D volume scaling (McDowell & Bolton), "
                   "-2/m the 2D area analogue");
          }
      }
    ctx.output.write("survival.csv",
                     [&](std::ostream &o) { survival.write(o); });

    // --- plots like the paper's Figures 2, 4 and 5 ---------------------------
    if (ctx.info.plots)
      {
        std::string msg;
        bool        ok = true;
        // curves of the first test of each class (Fig. 2)
        CsvTable first({"class", "platen_displacement_m", "force_N"});
        PlotSpec fd{"force_displacement.png",
                    "Force-displacement curves (first test of each class)",
                    "platen displacement (m)",
                    "force (N per m thickness)",
                    {}};
        for (unsigned c = 0; c < classes_.size(); ++c)
          {
            const std::string name = "curve_class" + std::to_string(c) + ".csv";
            CsvTable          one({"platen_displacement_m", "force_N"});
            for (const auto &t : tests)
              if (t.size_class == c)
                {
                  for (const auto &p : t.result.curve)
                    one.add_row({p[0], p[1]});
                  break;
                }
            ctx.output.write(name, [&](std::ostream &o) { one.write(o); });
            fd.series.push_back(
              {name, "platen_displacement_m", "force_N", classes_[c].label()});
          }
        ok = make_plot(ctx.output, fd, msg) && ok;
        // survival per class (Fig. 4) and normalised (Fig. 5)
        PlotSpec surv{"survival.png",
                      "Survival probability per size class",
                      "sigma_f (Pa)",
                      "survival probability",
                      {}};
        PlotSpec norm{"survival_normalised.png",
                      "Normalised survival",
                      "sigma_f / sigma_0",
                      "survival probability",
                      {}};
        PlotSpec wb{"weibull.png",
                    "Weibull plot (pooled) with its regression line",
                    "ln sigma_f",
                    "ln ln (1/S)",
                    {}};
        for (unsigned c = 0; c < classes_.size(); ++c)
          {
            const std::string name =
              "survival_class" + std::to_string(c) + ".csv";
            CsvTable one(survival.columns());
            for (const auto &row : survival.rows())
              if (row[0] == c)
                one.add_row(row);
            ctx.output.write(name, [&](std::ostream &o) { one.write(o); });
            surv.series.push_back({name,
                                   "sigma_f_Pa",
                                   "survival",
                                   classes_[c].label(),
                                   "linespoints"});
            norm.series.push_back({name,
                                   "sigma_over_sigma0",
                                   "survival",
                                   classes_[c].label(),
                                   "linespoints"});
          }
        {
          CsvTable pooled_rows(survival.columns());
          for (const auto &row : survival.rows())
            if (row[0] < 0)
              pooled_rows.add_row(row);
          // the fitted line: y = m ln(s/sigma0), on a few points
          CsvTable line({"ln_sigma", "fit"});
          if (pooled_rows.n_rows() > 0)
            {
              const auto   fit = weibull_regression(pooled, plotting_);
              const double x0  = pooled_rows.rows().front()[4];
              const double x1  = pooled_rows.rows().back()[4];
              for (int k = 0; k <= 20; ++k)
                {
                  const double x = x0 + (x1 - x0) * k / 20.0;
                  line.add_row({x, fit.m * (x - std::log(fit.sigma0))});
                }
            }
          ctx.output.write("survival_pooled.csv",
                           [&](std::ostream &o) { pooled_rows.write(o); });
          ctx.output.write("weibull_line.csv",
                           [&](std::ostream &o) { line.write(o); });
          wb.series.push_back({"survival_pooled.csv",
                               "ln_sigma",
                               "lnln_inv_survival",
                               "tests",
                               "points pt 7"});
          wb.series.push_back(
            {"weibull_line.csv", "ln_sigma", "fit", "regression"});
        }
        ok = make_plot(ctx.output, surv, msg) && ok;
        ok = make_plot(ctx.output, norm, msg) && ok;
        ok = make_plot(ctx.output, wb, msg) && ok;
        if (class_d.size() >= 2)
          {
            CsvTable se({"mean_d_m", "sigma0_Pa"});
            for (std::size_t k = 0; k < class_d.size(); ++k)
              se.add_row({class_d[k], class_s0[k]});
            ctx.output.write("size_effect.csv",
                             [&](std::ostream &o) { se.write(o); });
            PlotSpec sp{"size_effect.png",
                        "Size effect: sigma_0 against d",
                        "mean d (m)",
                        "sigma_0 (Pa)",
                        {}};
            sp.log_x = sp.log_y = true;
            sp.series.push_back({"size_effect.csv",
                                 "mean_d_m",
                                 "sigma0_Pa",
                                 "classes",
                                 "linespoints pt 7"});
            ok = make_plot(ctx.output, sp, msg) && ok;
          }
        if (!ok)
          ctx.summary["warnings"].push(msg);
      }

    JsonNode counts = ctx.summary["counts"];
    counts.set("tests", static_cast<unsigned>(tests.size()));
    counts.set("tests_failed",
               static_cast<unsigned>(
                 std::count_if(tests.begin(), tests.end(), [](const Test &t) {
                   return t.result.status != "ok";
                 })));
    JsonNode t = ctx.summary["timings_s"];
    t.set("campaign_wall_clock",
          std::chrono::duration<double>(Clock::now() - t0).count());
    t.set("sum_of_test_times", cpu_seconds);
    int size = 1, ready = 0;
    MPI_Initialized(&ready);
    if (ready)
      MPI_Comm_size(MPI_COMM_WORLD, &size);
    ctx.summary["parallel"].set("threads_per_rank",
                                threads_ > 0 ?
                                  threads_ :
                                  std::thread::hardware_concurrency());
    ctx.summary["parallel"].set("mpi_ranks", size);
  }
} // namespace rockfill::cases
