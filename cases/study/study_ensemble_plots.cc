// Pictures of an ensemble: each variant's mean loading-unloading curve
// with its 95 % band (curves.csv, curves.png), and the error against run
// time with 95 % error bars (ensemble_plot.csv, error_vs_time.png).
// Statistics as in study_ensemble.cc (docs/physics.md §13).
#include <cases/stats/ensemble.h>
#include <cases/study/study_steps.h>

#include <cases/io/plot.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <sstream>

namespace rockfill::cases::study
{
  namespace
  {
    /// The stage-end quantities of a curve: summary.json key, CSV stem and
    /// unit suffix.
    struct Quantity
    {
      const char *key, *stem, *unit;
    };
    constexpr Quantity curve_quantities[] = {
      {"top_stress_Pa", "top_stress", "_Pa"},
      {"axial_strain", "axial_strain", ""},
      {"void_ratio", "void_ratio", ""},
      {"K0", "K0", ""},
      {"broken_bonds_percent", "broken_bonds", "_percent"}};

    /// a stage end's value of `key` (NaN if absent)
    double
    stage_value(const Variant &v, const std::size_t s, const std::string &key)
    {
      if (!v.ok || s >= v.stage_ends.size())
        return std::nan("");
      const auto it = v.stage_ends[s].find(key);
      return it == v.stage_ends[s].end() ? std::nan("") : it->second;
    }

    /// the most stage ends a run of the group has (0: no curve)
    std::size_t
    stage_count(const Study &st, const Group &g)
    {
      std::size_t n = 0;
      for (const auto k : g.runs)
        if (st.variants[k].ok)
          n = std::max(n, st.variants[k].stage_ends.size());
      return n;
    }

    /// quantity `key` at stage end s of the group's runs, in replicate
    /// order (NaN where a run has none)
    std::vector<double>
    stage_values(const Study       &st,
                 const Group       &g,
                 const std::size_t  s,
                 const std::string &key)
    {
      std::vector<double> x;
      for (const auto k : g.runs)
        x.push_back(stage_value(st.variants[k], s, key));
      return x;
    }

    /// quantity `key` at stage end s over the group's runs
    EnsembleSummary
    stage_summary(const Study       &st,
                  const Group       &g,
                  const std::size_t  s,
                  const std::string &key)
    {
      return summarize(stage_values(st, g, s, key));
    }

    /// quantity `key` at stage end s: group g's paired difference from the
    /// reference group (replicate k against replicate k)
    PairedDifference
    stage_difference(const Study       &st,
                     const Group       &g,
                     const std::size_t  s,
                     const std::string &key)
    {
      return paired_difference(
        stage_values(st, g, s, key),
        stage_values(st, st.groups[st.ref_group], s, key));
    }

    /// whether the runs have stage ends with a stress and a strain
    bool
    has_curves(const Study &st)
    {
      for (const auto &g : st.groups)
        if (stage_count(st, g) > 0 &&
            std::isfinite(stage_summary(st, g, 0, "axial_strain").mean))
          return true;
      return false;
    }

    /// curves.csv's columns before the quantities: variant,
    /// variant_index, branch, stage, target_stress_Pa, n
    constexpr int leading_columns = 6;
    constexpr int n_quantities    = std::size(curve_quantities);

    /// column number (1-based) of quantity q's field f (0 mean, 1 std,
    /// 2 low, 3 high) in curves.csv
    int
    curve_column(const int q, const int f)
    {
      return leading_columns + 1 + 4 * q + f;
    }

    /// column number of quantity q's paired difference field f (0 mean,
    /// 1 low, 2 high), after every quantity's statistics
    int
    difference_column(const int q, const int f)
    {
      return leading_columns + 1 + 4 * n_quantities + 3 * q + f;
    }

    /// the mean target stress of each stage end of a group
    std::vector<double>
    targets_of(const Study &st, const Group &g)
    {
      std::vector<double> t;
      for (std::size_t s = 0; s < stage_count(st, g); ++s)
        t.push_back(stage_summary(st, g, s, "target_stress_Pa").mean);
      return t;
    }

    /// the most branches a group's curve has
    int
    branch_count(const Study &st)
    {
      int n = 1;
      for (const auto &g : st.groups)
        {
          const auto b = target_branches(targets_of(st, g));
          if (!b.empty())
            n = std::max(n, b.back() + 1);
        }
      return n;
    }

    void
    write_curves_csv(OutputFolder &folder, const Study &st)
    {
      folder.write("curves.csv", [&](std::ostream &o) {
        o.precision(10);
        o << "variant,variant_index,branch,stage,target_stress_Pa,n";
        for (const auto &q : curve_quantities)
          for (const char *f : {"_mean", "_std", "_ci95_low", "_ci95_high"})
            o << "," << q.stem << f << q.unit;
        for (const auto &q : curve_quantities)
          for (const char *f :
               {"_diff_mean", "_diff_ci95_low", "_diff_ci95_high"})
            o << "," << q.stem << f << q.unit;
        o << "\n";
        for (std::size_t g = 0; g < st.groups.size(); ++g)
          {
            const Group &group   = st.groups[g];
            const auto   targets = targets_of(st, group);
            const auto   branch  = target_branches(targets);
            auto         row     = [&](const std::size_t s, const int b) {
              const auto n = stage_summary(st, group, s, "axial_strain").n;
              o << csv_text(group.name) << "," << g << "," << b << "," << s
                << "," << targets[s] << "," << n;
              for (const auto &q : curve_quantities)
                {
                  const auto m = stage_summary(st, group, s, q.key);
                  o << "," << m.mean << "," << m.std << "," << m.ci_low << ","
                    << m.ci_high;
                }
              // against the reference: empty in the reference's rows
              for (const auto &q : curve_quantities)
                {
                  if (g == st.ref_group)
                    {
                      o << ",,,";
                      continue;
                    }
                  const auto d =
                    stage_difference(st, group, s, q.key).difference;
                  o << "," << d.mean << "," << d.ci_low << "," << d.ci_high;
                }
              o << "\n";
            };
            for (std::size_t s = 0; s < targets.size(); ++s)
              {
                // a branch's first stage end is also the last of the one
                // before (written twice), so that the curve is unbroken
                if (s > 0 && branch[s] != branch[s - 1])
                  row(s - 1, branch[s]);
                row(s, branch[s]);
              }
          }
      });
    }

    /// gnuplot's `using` part that keeps the rows of variant g only (and
    /// of branch b, if b >= 0)
    std::string
    of_variant(const std::size_t  g,
               const std::string &expression,
               const int          b = -1)
    {
      const std::string branch =
        b < 0 ? std::string() : " && $3 == " + std::to_string(b);
      return "($2 == " + std::to_string(g) + branch + " ? " + expression +
             " : 1/0)";
    }

    std::string
    col(const int q, const int f, const double scale)
    {
      std::ostringstream s;
      s << "(" << scale << " * $" << curve_column(q, f) << ")";
      return s.str();
    }

    /// the third panel: each variant's paired difference in axial strain
    /// from the reference (percentage points) against the stress, with its
    /// 95 % interval as bars
    void
    difference_panel(std::ostringstream &g, const Study &st)
    {
      g << "\nunset logscale x\nset key top left\n"
        << "set xlabel 'vertical stress (kPa)'\nset ylabel "
        << gnuplot_string("axial strain minus " + st.reference +
                          "'s, paired (percentage points)")
        << "\nset xzeroaxis lt -1\nplot ";
      bool first = true;
      for (std::size_t k = 0; k < st.groups.size(); ++k)
        if (k != st.ref_group)
          {
            g << (first ? "" : ", \\\n  ") << "'curves.csv' every ::1 using "
              << of_variant(k, col(0, 0, 1e-3)) << ":(100 * $"
              << difference_column(1, 0) << "):(100 * $"
              << difference_column(1, 1) << "):(100 * $"
              << difference_column(1, 2) << ") with yerrorlines pt 7 ps 0.6 lc "
              << k + 1 << " title " << gnuplot_string(st.groups[k].name);
            first = false;
          }
    }

    /// stress (kPa) against strain (%) with the strain's 95 % interval as
    /// bars; void ratio against log stress with its 95 % band; the paired
    /// strain difference from the reference
    void
    write_curves_png(OutputFolder &folder, const Study &st)
    {
      std::ostringstream g;
      // the terminal as make_custom_plot sets it, wider for three panels
      g << "set terminal pngcairo size 1800,560 noenhanced\n"
        << "set multiplot layout 1,3 title "
        << gnuplot_string("Study " + st.name +
                          ": mean of the replicates, 95 % intervals (" +
                          std::to_string(st.replicates) + " replicates)")
        << "\nset grid\nset key top left\n"
        << "set xlabel 'axial strain (%)'\nset ylabel 'vertical stress (kPa)'\n"
        << "plot ";
      for (std::size_t k = 0; k < st.groups.size(); ++k)
        g << (k ? ", \\\n  " : "") << "'curves.csv' every ::1 using "
          << of_variant(k, col(1, 0, 100.0)) << ":" << col(0, 0, 1e-3) << ":"
          << col(1, 2, 100.0) << ":" << col(1, 3, 100.0)
          << " with xerrorlines pt 7 ps 0.6 lc " << k + 1 << " title "
          << gnuplot_string(st.groups[k].name);
      g << "\nset logscale x\nset key top right\n"
        << "set xlabel 'vertical stress (kPa)'\nset ylabel 'void ratio'\n"
        << "plot ";
      // the band of each branch apart: its stresses are monotonic
      const int n_branches = branch_count(st);
      for (std::size_t k = 0; k < st.groups.size(); ++k)
        {
          for (int b = 0; b < n_branches; ++b)
            g << (k + b ? ", \\\n  " : "") << "'curves.csv' every ::1 using "
              << of_variant(k, col(0, 0, 1e-3), b) << ":" << col(2, 2, 1.0)
              << ":" << col(2, 3, 1.0)
              << " with filledcurves fs transparent solid 0.25 noborder lc "
              << k + 1 << " notitle";
          g << ", \\\n  '' every ::1 using " << of_variant(k, col(0, 0, 1e-3))
            << ":" << col(2, 0, 1.0) << " with linespoints pt 7 ps 0.6 lc "
            << k + 1 << " title " << gnuplot_string(st.groups[k].name);
        }
      if (st.groups.size() > 1)
        difference_panel(g, st);
      g << "\nunset multiplot\n";
      std::string msg;
      if (!make_custom_plot(folder, "curves.png", g.str(), msg))
        std::cerr << "rockfill study: " << msg << "\n";
    }
  } // namespace

  void
  write_ensemble_curves(OutputFolder &folder, const Study &st)
  {
    if (!has_curves(st))
      return;
    write_curves_csv(folder, st);
    write_curves_png(folder, st);
  }

  namespace
  {
    /// the run time of the error plot: the wall-clock if the runs ran one
    /// at a time, else the CPU time (comparable when runs share the cores)
    std::string
    time_metric(const bool timed)
    {
      return timed ? "wall_clock_s" : "cpu_time_s";
    }

    /// each variant's run time (wall-clock if timed, else CPU time) and
    /// error over its replicates
    struct TimeAndErrorSummary
    {
      EnsembleSummary time, error;
      /// drawn on log axes: an error above 0 and a run time
      bool
      drawable() const
      {
        return error.mean > 0 && std::isfinite(time.mean);
      }
    };

    std::vector<TimeAndErrorSummary>
    time_and_error_summaries(const Study &st, const bool timed)
    {
      std::vector<TimeAndErrorSummary> p;
      for (std::size_t g = 0; g < st.groups.size(); ++g)
        p.push_back({metric_summary(st, g, time_metric(timed)),
                     metric_summary(st, g, "error")});
      return p;
    }

    /// one row per variant of the mean time and error with their 95 %
    /// intervals
    void
    write_ensemble_plot_csv(OutputFolder                           &folder,
                            const Study                            &st,
                            const bool                              timed,
                            const std::vector<TimeAndErrorSummary> &p)
    {
      folder.write("ensemble_plot.csv", [&](std::ostream &o) {
        o.precision(10);
        o << "variant," << time_metric(timed) << "_mean," << time_metric(timed)
          << "_ci95_low," << time_metric(timed)
          << "_ci95_high,error_mean,error_ci95_low,error_ci95_high\n";
        for (std::size_t g = 0; g < st.groups.size(); ++g)
          {
            const auto &t = p[g].time, &e = p[g].error;
            o << csv_text(st.groups[g].name) << "," << t.mean << "," << t.ci_low
              << "," << t.ci_high << "," << e.mean << "," << e.ci_low << ","
              << e.ci_high << "\n";
          }
      });
    }
  } // namespace

  bool
  write_ensemble_error_plot(OutputFolder &folder,
                            const Study  &st,
                            const bool    timed)
  {
    const auto p = time_and_error_summaries(st, timed);
    write_ensemble_plot_csv(folder, st, timed, p);
    bool any = false;
    for (std::size_t k = 0; k < p.size(); ++k)
      any = any || (k != st.ref_group && p[k].drawable());
    if (!any)
      return false;
    const auto        &ref = p[st.ref_group].time;
    std::ostringstream g;
    g << "set grid\nset logscale xy\n"
      << "set key outside right top\nset title "
      << gnuplot_string(
           "Study " + st.name + ": error (" + st.measure + ") against " +
           (timed ? "wall-clock" : "CPU time (parallel runs)") + ", means of " +
           std::to_string(st.replicates) + " replicates, 95 % intervals")
      << "\nset xlabel '" << (timed ? "wall-clock" : "CPU time")
      << " per run (s)'\nset ylabel "
      << gnuplot_string("error against reference (" + st.measure + ")") << "\n";
    if (std::isfinite(ref.mean))
      g << "set arrow from " << ref.mean << ", graph 0 to " << ref.mean
        << ", graph 1 nohead dt 2 lc rgb 'gray40'\nset label "
        << gnuplot_string("reference " + st.reference + " (error 0)") << " at "
        << ref.mean << ", graph 0.95 right offset -0.5,0\n";
    for (std::size_t k = 0; k < p.size(); ++k)
      if (k != st.ref_group && p[k].drawable())
        g << "set label " << gnuplot_string(st.groups[k].name) << " at "
          << p[k].time.mean << "," << p[k].error.mean
          << " offset 0.7,0.5 font ',9'\n";
    // a lower bound at or below 0 cannot be drawn on log axes: drawn at
    // a thousandth of the mean (ensemble_plot.csv has the true bound)
    g << "plot 'ensemble_plot.csv' every ::1 using 2:($5 > 0 ? $5 : 1/0):($3 > "
         "0 ? $3 : $2):"
         "($4 > 0 ? $4 : $2):($6 > 0 ? $6 : $5 / 1000):($7 > 0 ? $7 : $5) "
         "with xyerrorbars pt 7 ps 1.2 lc rgb 'red' title 'variants (mean, "
         "95 % intervals)'\n";
    std::string msg;
    if (!make_custom_plot(folder, "error_vs_time.png", g.str(), msg))
      std::cerr << "rockfill study: " << msg << "\n";
    return true;
  }
} // namespace rockfill::cases::study
