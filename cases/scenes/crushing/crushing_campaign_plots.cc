// The crushing campaign's plots and the CSV files they draw.
#include <cases/scenes/crushing/crushing_campaign_plots.h>

#include <cases/io/plot.h>

#include <cmath>

namespace rockfill::cases
{
  namespace
  {
    /// curves of the first test of each class (Fig. 2)
    bool
    plot_force_displacement(OutputFolder                    &output,
                            const std::vector<CampaignTest> &tests,
                            const std::vector<SizeClass>    &classes,
                            std::string                     &msg)
    {
      PlotSpec fd{"force_displacement.png",
                  "Force-displacement curves (first test of each class)",
                  "platen displacement (m)",
                  "force (N per m thickness)",
                  {}};
      for (unsigned c = 0; c < classes.size(); ++c)
        {
          const std::string name = "curve_class" + std::to_string(c) + ".csv";
          CsvTable          one({"platen_displacement_m", "force_N"});
          for (const auto &t : tests)
            if (t.size_class == c)
              {
                for (const auto &p : t.result.curve)
                  one.add_row({p[curve_travel], p[curve_force]});
                break;
              }
          output.write(name, [&](std::ostream &o) { one.write(o); });
          fd.series.push_back(
            {name, "platen_displacement_m", "force_N", classes[c].label()});
        }
      return make_plot(output, fd, msg);
    }

    /// survival_class<c>.csv, drawn by `surv` (Fig. 4) and `norm` (Fig. 5)
    void
    write_class_survival(OutputFolder                 &output,
                         const CsvTable               &survival,
                         const std::vector<SizeClass> &classes,
                         PlotSpec                     &surv,
                         PlotSpec                     &norm)
    {
      for (unsigned c = 0; c < classes.size(); ++c)
        {
          const std::string name =
            "survival_class" + std::to_string(c) + ".csv";
          CsvTable one(survival.columns());
          for (const auto &row : survival.rows())
            if (row[survival_class] == c)
              one.add_row(row);
          output.write(name, [&](std::ostream &o) { one.write(o); });
          surv.series.push_back({name,
                                 "sigma_f_Pa",
                                 "survival",
                                 classes[c].label(),
                                 "linespoints"});
          norm.series.push_back({name,
                                 "sigma_over_sigma0",
                                 "survival",
                                 classes[c].label(),
                                 "linespoints"});
        }
    }

    /// survival_pooled.csv and weibull_line.csv, drawn by `wb`
    void
    write_pooled_survival(OutputFolder             &output,
                          const CampaignStatistics &stats,
                          const PlottingPosition    plotting,
                          PlotSpec                 &wb)
    {
      CsvTable pooled_rows(stats.survival.columns());
      for (const auto &row : stats.survival.rows())
        if (row[survival_class] < 0)
          pooled_rows.add_row(row);
      // the fitted line: y = m ln(s/sigma0), on a few points
      CsvTable line({"ln_sigma", "fit"});
      if (pooled_rows.n_rows() > 0)
        {
          const auto   fit = weibull_regression(stats.pooled, plotting);
          const double x0  = pooled_rows.rows().front()[survival_ln_sigma];
          const double x1  = pooled_rows.rows().back()[survival_ln_sigma];
          for (int k = 0; k <= 20; ++k)
            {
              const double x = x0 + (x1 - x0) * k / 20.0;
              line.add_row({x, fit.m * (x - std::log(fit.sigma0))});
            }
        }
      output.write("survival_pooled.csv",
                   [&](std::ostream &o) { pooled_rows.write(o); });
      output.write("weibull_line.csv", [&](std::ostream &o) { line.write(o); });
      wb.series.push_back({"survival_pooled.csv",
                           "ln_sigma",
                           "lnln_inv_survival",
                           "tests",
                           "points pt 7"});
      wb.series.push_back(
        {"weibull_line.csv", "ln_sigma", "fit", "regression"});
    }

    /// survival per class (Fig. 4) and normalised (Fig. 5); the pooled
    /// Weibull plot with its regression line
    bool
    plot_survival(OutputFolder                 &output,
                  const CampaignStatistics     &stats,
                  const std::vector<SizeClass> &classes,
                  const PlottingPosition        plotting,
                  std::string                  &msg)
    {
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
      write_class_survival(output, stats.survival, classes, surv, norm);
      write_pooled_survival(output, stats, plotting, wb);
      bool ok = make_plot(output, surv, msg);
      ok      = make_plot(output, norm, msg) && ok;
      ok      = make_plot(output, wb, msg) && ok;
      return ok;
    }

    /// sigma0 of the classes against their mean d, log-log
    bool
    plot_size_effect(OutputFolder             &output,
                     const CampaignStatistics &stats,
                     std::string              &msg)
    {
      CsvTable se({"mean_d_m", "sigma0_Pa"});
      for (std::size_t k = 0; k < stats.class_d.size(); ++k)
        se.add_row({stats.class_d[k], stats.class_s0[k]});
      output.write("size_effect.csv", [&](std::ostream &o) { se.write(o); });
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
      return make_plot(output, sp, msg);
    }
  } // namespace

  void
  write_campaign_plots(RunContext                      &ctx,
                       const std::vector<CampaignTest> &tests,
                       const std::vector<SizeClass>    &classes,
                       const CampaignStatistics        &stats,
                       const PlottingPosition           plotting)
  {
    std::string msg;
    bool        ok = true;
    ok = plot_force_displacement(ctx.output, tests, classes, msg) && ok;
    ok = plot_survival(ctx.output, stats, classes, plotting, msg) && ok;
    if (stats.class_d.size() >= 2)
      ok = plot_size_effect(ctx.output, stats, msg) && ok;
    if (!ok)
      ctx.summary["warnings"].push(msg);
  }
} // namespace rockfill::cases
