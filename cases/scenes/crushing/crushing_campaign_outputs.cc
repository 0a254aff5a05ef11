// The crushing campaign's tables and statistics.
#include <cases/scenes/crushing/crushing_campaign_outputs.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <thread>

namespace rockfill::cases
{
  namespace
  {
    /// The source paper's Tables 1 and 2, as printed there.
    struct PaperClass
    {
      double d_min, d_max, sigma0, m, d30;
    };
    const PaperClass paper_table[] = {{0.0095, 0.0191, 6.95e6, 2.29, 0.12},
                                      {0.0191, 0.0254, 4.39e6, 3.21, 0.21},
                                      {0.0254, 0.0381, 4.90e6, 2.58, 0.10},
                                      {0.0381, 0.0504, 4.73e6, 2.20, 0.14}};
    const double     paper_pooled_sigma0 = 5.33e6, paper_pooled_m = 2.43;

    const std::vector<std::string> test_columns = {
      "test",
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
      "status"};
    const std::vector<std::string> survival_columns = {"class",
                                                       "sigma_f_Pa",
                                                       "survival",
                                                       "sigma_over_sigma0",
                                                       "ln_sigma",
                                                       "lnln_inv_survival"};

    /// A test's row of tests.csv.
    std::vector<double>
    test_row(const CampaignTest &t)
    {
      const auto &r = t.result;
      return {double(t.index),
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
              double(status_code(r.status))};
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

    /// The rows of survival.csv of one class (or the pool): the sorted
    /// strengths s with their survival at their rank.
    void
    add_survival_rows(CsvTable                  &survival,
                      const double               size_class,
                      const std::vector<double> &s,
                      const double               sigma0,
                      const PlottingPosition     plotting)
    {
      for (unsigned i = 0; i < s.size(); ++i)
        {
          const double S = survival_at_rank(i + 1, s.size(), plotting);
          survival.add_row({size_class,
                            s[i],
                            S,
                            s[i] / sigma0,
                            std::log(s[i]),
                            std::log(std::log(1.0 / S))});
        }
    }

    /// The paper's values for a class that is one of its four.
    void
    add_paper_values(Json &j, const SizeClass &size_class)
    {
      for (const auto &p : paper_table)
        if (std::abs(p.d_min - size_class.d_min) < 1e-6 &&
            std::abs(p.d_max - size_class.d_max) < 1e-6)
          {
            JsonNode pj = JsonNode(j)["paper"];
            pj.set("sigma0_Pa", p.sigma0);
            pj.set("m", p.m);
            pj.set("D_30", p.d30);
          }
    }

    /// The statistics of class c (with 3 or more splits: the fits, its
    /// mean d and its survival rows); its strengths join the pool.
    Json
    class_statistics(const unsigned                   c,
                     const SizeClass                 &size_class,
                     const std::vector<CampaignTest> &tests,
                     const PlottingPosition           plotting,
                     CampaignStatistics              &out)
    {
      std::vector<double> s, d;
      for (const auto &t : tests)
        if (t.size_class == c && t.result.status == "ok")
          {
            s.push_back(t.result.sigma_f);
            d.push_back(t.result.d);
            out.pooled.push_back(t.result.sigma_f);
          }
      Json j        = Json::object();
      j["class"]    = (size_class.label());
      j["tests_ok"] = (static_cast<unsigned>(s.size()));
      if (s.size() >= 3)
        {
          const auto rep  = weibull_report(s, plotting);
          j["statistics"] = (report_json(rep));
          double dm       = 0.0;
          for (const double v : d)
            dm += v / d.size();
          j["mean_d_m"] = (dm);
          out.class_d.push_back(dm);
          out.class_s0.push_back(rep.regression.sigma0);
          std::sort(s.begin(), s.end());
          add_survival_rows(
            out.survival, double(c), s, rep.regression.sigma0, plotting);
        }
      add_paper_values(j, size_class);
      return j;
    }

    /// sigma0 of the classes against their mean d (docs/physics.md §6).
    void
    write_size_effect(JsonNode                  sj,
                      const CampaignStatistics &stats,
                      const double              pooled_m)
    {
      const auto se = size_effect(stats.class_d, stats.class_s0);
      sj.set("exponent", se.exponent);
      sj.set("exponent_95ci", Json::array());
      sj["exponent_95ci"].push(se.exponent_low);
      sj["exponent_95ci"].push(se.exponent_high);
      sj.set("r_squared", se.r_squared);
      sj.set("minus_3_over_m", -3.0 / pooled_m);
      sj.set("minus_2_over_m", -2.0 / pooled_m);
      sj.set("note",
             "sigma0 of each class against its mean d (log-log); "
             "-3/m is the 3D volume scaling (McDowell & Bolton), "
             "-2/m the 2D area analogue");
    }

    /// The pooled fits, the pool's survival rows, the size effect.
    void
    pooled_statistics(JsonNode               stats,
                      const PlottingPosition plotting,
                      CampaignStatistics    &out)
    {
      const auto rep = weibull_report(out.pooled, plotting);
      JsonNode   pj  = stats["pooled"];
      pj.assign(report_json(rep));
      pj["paper"].set("sigma0_Pa", paper_pooled_sigma0);
      pj["paper"].set("m", paper_pooled_m);
      std::sort(out.pooled.begin(), out.pooled.end());
      add_survival_rows(out.survival,
                        pooled_class,
                        out.pooled,
                        rep.regression.sigma0,
                        plotting);
      if (out.class_d.size() >= 2)
        write_size_effect(stats["size_effect"], out, rep.regression.m);
    }
  } // namespace

  double
  write_test_tables(RunContext &ctx, const std::vector<CampaignTest> &tests)
  {
    CsvTable table(test_columns);
    CsvTable curves({"test", "class", "platen_displacement_m", "force_N"});
    JsonNode failed = ctx.results()["failed_tests"];
    failed.assign(Json::array());
    double cpu_seconds = 0.0;
    for (const auto &t : tests)
      {
        const auto &r = t.result;
        table.add_row(test_row(t));
        for (const auto &p : r.curve)
          curves.add_row({double(t.index),
                          double(t.size_class),
                          p[curve_travel],
                          p[curve_force]});
        cpu_seconds += r.wall_seconds;
        if (status_code(r.status) != 0)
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
    return cpu_seconds;
  }

  CampaignStatistics
  write_statistics(RunContext                      &ctx,
                   const std::vector<CampaignTest> &tests,
                   const std::vector<SizeClass>    &classes,
                   const PlottingPosition           plotting)
  {
    JsonNode stats = ctx.results()["statistics"];
    stats.set("plotting_position", to_string(plotting));
    stats.set("strength", "sigma_f = F_f/(h0 t), t = 1 m");
    CampaignStatistics out{CsvTable(survival_columns), {}, {}, {}};
    JsonNode           per_class = stats["classes"];
    per_class.assign(Json::array());
    for (unsigned c = 0; c < classes.size(); ++c)
      per_class.push(class_statistics(c, classes[c], tests, plotting, out));
    if (out.pooled.size() >= 3)
      pooled_statistics(stats, plotting, out);
    ctx.output.write("survival.csv",
                     [&](std::ostream &o) { out.survival.write(o); });
    return out;
  }

  void
  write_campaign_counts(RunContext                      &ctx,
                        const std::vector<CampaignTest> &tests,
                        const double                     campaign_seconds,
                        const double                     sum_of_test_seconds,
                        const unsigned                   threads)
  {
    JsonNode counts = ctx.summary["counts"];
    counts.set("tests", static_cast<unsigned>(tests.size()));
    counts.set("tests_failed",
               static_cast<unsigned>(std::count_if(
                 tests.begin(), tests.end(), [](const CampaignTest &t) {
                   return t.result.status != "ok";
                 })));
    JsonNode t = ctx.summary["timings_s"];
    t.set("campaign_wall_clock", campaign_seconds);
    t.set("sum_of_test_times", sum_of_test_seconds);
    ctx.summary["parallel"].set("threads_per_rank",
                                threads > 0 ?
                                  threads :
                                  std::thread::hardware_concurrency());
    ctx.summary["parallel"].set("mpi_ranks", mpi_ranks());
  }
} // namespace rockfill::cases
