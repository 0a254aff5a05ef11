// The weibull command: strengths from CSV, statistics to JSON and a plot.
#include <cases/app/commands.h>
#include <cases/app/weibull_command.h>
#include <cases/io/csv.h>

#include <cases/input/input_error.h>
#include <cases/io/json.h>
#include <cases/io/output_folder.h>
#include <cases/io/plot.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>

namespace rockfill::cases
{
  std::vector<double>
  read_strength_column(const std::string &path, std::string &column)
  {
    const CsvFile f     = read_csv(path);
    const auto   &names = f.columns;
    int           idx   = column.empty() ? -1 : f.column(column);
    if (column.empty())
      {
        idx = names.size() == 1 ? 0 : f.column("sigma_f_Pa");
        if (idx < 0)
          throw InputError(
            "CSV file '" + path + "' has " + std::to_string(names.size()) +
            " columns and none named sigma_f_Pa; choose one with "
            "--column NAME");
      }
    else if (idx < 0)
      {
        std::string all;
        for (const auto &n : names)
          all += (all.empty() ? "" : ", ") + n;
        throw InputError("CSV file '" + path + "' has no column '" + column +
                         "' (columns: " + all + ")");
      }
    column = names[idx];
    std::vector<double> values;
    for (std::size_t r = 0; r < f.rows.size(); ++r)
      {
        const std::string where = f.where(r);
        if (static_cast<int>(f.rows[r].size()) <= idx)
          throw InputError(where + ": the row has no value in column '" +
                           column + "'");
        const std::string &cell = f.rows[r][idx];
        const double       v    = f.number(r, idx); // strict: no hex, no inf
        if (!(v > 0.0))
          throw InputError(where + ": '" + cell + "' in column '" + column +
                           "' is not positive (strengths must be > 0)");
        values.push_back(v);
      }
    if (values.size() < 3)
      throw InputError("CSV file '" + path + "' has " +
                       std::to_string(values.size()) + " value(s) in column '" +
                       column + "'; the Weibull statistics need at least 3");
    return values;
  }

  namespace
  {
    void
    check_not_all_equal(const std::vector<double> &values,
                        const std::string         &file,
                        const std::string         &column)
    {
      if (*std::min_element(values.begin(), values.end()) ==
          *std::max_element(values.begin(), values.end()))
        throw InputError("CSV file '" + file + "': all values in column '" +
                         column + "' are equal; no distribution to fit");
    }

    /// --output, else results/weibull_<file stem>
    std::string
    output_directory(const WeibullCommandOptions &o)
    {
      std::string out = o.output;
      if (out.empty())
        out = (std::filesystem::path("results") /
               ("weibull_" + std::filesystem::path(o.file).stem().string()))
                .string();
      return out;
    }

    Json
    fit_json(const WeibullFit &f)
    {
      Json j           = Json::object();
      j["sigma0"]      = (f.sigma0);
      j["sigma0_95ci"] = Json::array({f.sigma0_low, f.sigma0_high});
      j["m"]           = (f.m);
      j["m_95ci"]      = Json::array({f.m_low, f.m_high});
      return j;
    }

    void
    write_weibull_json(OutputFolder                &folder,
                       const WeibullCommandOptions &o,
                       const std::string           &column,
                       const WeibullReport         &rep)
    {
      Json j                       = Json::object();
      j["file"]                    = (o.file);
      j["column"]                  = (column);
      j["n"]                       = (rep.n);
      j["plotting_position"]       = (to_string(o.plotting));
      j["regression"]              = (fit_json(rep.regression));
      j["regression"]["r_squared"] = rep.regression.r_squared;
      j["maximum_likelihood"]      = (fit_json(rep.likelihood));
      JsonNode ks                  = JsonNode(j)["kolmogorov_smirnov"];
      ks.set("against", "the regression fit");
      ks.set("D_n", rep.ks_d);
      ks.set("p_value", rep.ks_p);
      // which law of D_n gave the p-value and the critical values
      ks.set("distribution", to_string(rep.ks_method));
      for (std::size_t k = 0; k < rep.ks_alpha.size(); ++k)
        {
          char key[32];
          std::snprintf(key,
                        sizeof key,
                        "critical_value_alpha_%.2f",
                        rep.ks_alpha[k]);
          ks.set(key, rep.ks_critical[k]);
        }
      folder.write("weibull.json",
                   [&](std::ostream &s) { s << j.dump(2) << "\n"; });
    }

    /// The points of the Weibull plot and the regression line.
    void
    write_plot_tables(OutputFolder              &folder,
                      const std::vector<double> &values,
                      const WeibullReport       &rep,
                      const PlottingPosition     plotting)
    {
      std::vector<double> sorted = values;
      std::sort(sorted.begin(), sorted.end());
      CsvTable pts({"ln_strength", "lnln_inv_survival"}),
        line({"ln_strength", "fit"});
      for (unsigned i = 0; i < sorted.size(); ++i)
        {
          const double S = survival_at_rank(i + 1, sorted.size(), plotting);
          pts.add_row({std::log(sorted[i]), std::log(std::log(1.0 / S))});
        }
      for (int k = 0; k <= 20; ++k)
        {
          const double x =
            std::log(sorted.front()) +
            (std::log(sorted.back()) - std::log(sorted.front())) * k / 20.0;
          line.add_row(
            {x, rep.regression.m * (x - std::log(rep.regression.sigma0))});
        }
      folder.write("weibull_points.csv",
                   [&](std::ostream &s) { pts.write(s); });
      folder.write("weibull_line.csv", [&](std::ostream &s) { line.write(s); });
    }

    void
    write_weibull_plot(OutputFolder &folder, const std::string &column)
    {
      std::string msg;
      PlotSpec    spec{"weibull.png",
                    "Weibull plot of " + column,
                    "ln strength",
                    "ln ln (1/S)",
                    {}};
      spec.series.push_back({"weibull_points.csv",
                             "ln_strength",
                             "lnln_inv_survival",
                             "data",
                             "points pt 7"});
      spec.series.push_back(
        {"weibull_line.csv", "ln_strength", "fit", "regression"});
      if (!make_plot(folder, spec, msg))
        std::cerr << "rockfill: warning: " << msg << "\n";
    }

    void
    print_report(const WeibullReport &rep,
                 const std::string   &column,
                 const std::string   &folder)
    {
      std::printf(
        "rockfill weibull: %u values of '%s'\n"
        "  regression: sigma0 = %.6g [%.6g, %.6g], m = %.4g [%.4g, %.4g]\n"
        "  max. likelihood: sigma0 = %.6g [%.6g, %.6g], m = %.4g [%.4g, "
        "%.4g]\n"
        "  KS: D_n = %.4f, p = %.4f (critical 0.20: %.4f, 0.10: %.4f, 0.05: "
        "%.4f)\n"
        "  KS distribution: %s\n"
        "  results in %s/ (weibull.json, weibull.png, summary.json)\n",
        rep.n,
        column.c_str(),
        rep.regression.sigma0,
        rep.regression.sigma0_low,
        rep.regression.sigma0_high,
        rep.regression.m,
        rep.regression.m_low,
        rep.regression.m_high,
        rep.likelihood.sigma0,
        rep.likelihood.sigma0_low,
        rep.likelihood.sigma0_high,
        rep.likelihood.m,
        rep.likelihood.m_low,
        rep.likelihood.m_high,
        rep.ks_d,
        rep.ks_p,
        rep.ks_critical[0],
        rep.ks_critical[1],
        rep.ks_critical[2],
        to_string(rep.ks_method).c_str(),
        folder.c_str());
    }
  } // namespace

  namespace
  {
    /// The folder's record: what ran, on what, and how it ended.
    void
    write_summary(OutputFolder                &folder,
                  const WeibullCommandOptions &o,
                  const std::string           &name,
                  const std::string           &status,
                  const std::string           &reason)
    {
      Json j       = Json::object();
      j["program"] = "rockfill weibull";
      j["version"] = version_text();
      j["status"]  = status;
      if (!reason.empty())
        j["reason"] = reason;
      j["scene"]   = {{"file", o.file}, {"name", name}, {"type", "weibull"}};
      j["command"] = o.command_line;
      folder.write("summary.json",
                   [&](std::ostream &s) { s << j.dump(2) << "\n"; });
    }

    std::unique_ptr<OutputFolder>
    open_output_folder(const std::string &out_dir)
    {
      try
        {
          return std::make_unique<OutputFolder>(out_dir);
        }
      catch (const std::exception &e)
        {
          throw InputError(std::string("--output: ") + e.what());
        }
    }
  } // namespace

  int
  run_weibull_command(const WeibullCommandOptions &o)
  {
    std::string column = o.column;
    const auto  values = read_strength_column(o.file, column);
    check_not_all_equal(values, o.file, column);
    const auto rep = weibull_report(values, o.plotting);
    // the folder check of `rockfill run`: the same CSV's earlier results
    // are replaced, another run's are not without --force
    const std::string out  = output_directory(o);
    const std::string name = std::filesystem::path(o.file).stem().string();
    OutputFolder::check_reusable(out, name, "weibull", o.force);

    // --- from here on, things are written --------------------------------
    const auto folder = open_output_folder(out);
    folder->clear_earlier_results();
    try
      {
        write_weibull_json(*folder, o, column, rep);
        write_plot_tables(*folder, values, rep, o.plotting);
        if (o.plots)
          write_weibull_plot(*folder, column);
        write_summary(*folder, o, name, "ok", "");
      }
    catch (const std::exception &e)
      {
        try
          {
            write_summary(*folder, o, name, "failed", e.what());
          }
        catch (const std::exception &)
          {
            // the reason is on stderr (exit status 1)
          }
        throw;
      }
    print_report(rep, column, folder->path());
    return 0;
  }
} // namespace rockfill::cases
