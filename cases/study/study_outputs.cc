// The outputs of a study: study.csv (one row per variant), study.json
// (the study, its metric's definition and every variant), the plot of
// error against wall-clock, and the table of results on stdout.
#include <cases/study/study_steps.h>

#include <cases/io/plot.h>
#include <cases/run/stop_signals.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <sstream>

namespace rockfill::cases::study
{
  std::string
  csv_text(const std::string &s)
  {
    if (s.find_first_of(",\"") == std::string::npos)
      return s;
    std::string q = "\"";
    for (const char c : s)
      q += c == '"' ? std::string("\"\"") : std::string(1, c);
    return q + "\"";
  }

  namespace
  {
    /// Wall-clock and error of every variant, and whether it is on the
    /// Pareto front of the two.
    struct TimeAndError
    {
      std::vector<double> time, error;
      std::vector<bool>   front;
    };

    TimeAndError
    time_and_error(const Study &st)
    {
      const std::size_t n = st.variants.size();
      TimeAndError      p;
      p.time.resize(n);
      p.error.resize(n);
      for (std::size_t k = 0; k < n; ++k)
        {
          p.time[k]  = st.variants[k].run_total;
          p.error[k] = st.variants[k].error;
        }
      p.front = pareto_front(p.time, p.error);
      return p;
    }

    /// the error measures, in the order of the first variant that has them
    std::vector<std::string>
    error_measures(const Study &st)
    {
      std::vector<std::string> measures;
      for (const auto &v : st.variants)
        for (const auto &[m, x] : v.errors)
          if (std::find(measures.begin(), measures.end(), m) == measures.end())
            measures.push_back(m);
      return measures;
    }

    /// "stress L2" -> "error_stress_l2"
    std::string
    error_column(std::string m)
    {
      for (auto &c : m)
        c = std::isalnum(static_cast<unsigned char>(c)) ? std::tolower(c) : '_';
      return "error_" + m;
    }

    /// one row per run: study.csv, or runs.csv of an ensemble (with the
    /// variant, replicate and seed or gravity of each run)
    void
    write_study_csv(OutputFolder       &folder,
                    const Study        &st,
                    const TimeAndError &p)
    {
      const auto measures = error_measures(st);
      const bool ens      = st.ensemble();
      folder.write(ens ? "runs.csv" : "study.csv", [&](std::ostream &o) {
        o.precision(10);
        if (ens)
          o << "study_variant,replicate,seed,gravity_m_per_s2,";
        o << "variant,status,reference,wall_clock_s,process_wall_clock_s,"
             "cpu_time_s,error";
        for (const auto &m : measures)
          o << "," << error_column(m);
        o << ",pareto\n";
        for (std::size_t k = 0; k < st.variants.size(); ++k)
          {
            const auto &v = st.variants[k];
            if (ens)
              o << csv_text(st.groups[v.group].name) << "," << v.replicate + 1
                << "," << v.seed << "," << v.gravity << ",";
            o << csv_text(v.name) << "," << variant_status(v) << ","
              << (v.reference_run == k) << "," << v.run_total << ","
              << v.wall_clock << "," << v.run_cpu << "," << v.error;
            for (const auto &m : measures)
              {
                const auto it = v.errors.find(m);
                o << "," << (it == v.errors.end() ? std::nan("") : it->second);
              }
            o << "," << int(p.front[k]) << "\n";
          }
      });
    }

    /// the plot's data: error > 0 only (log axes); the front in time order
    void
    write_plot_csv(OutputFolder &folder, const TimeAndError &p)
    {
      const auto              &t = p.time, &e = p.error;
      std::vector<std::size_t> order(t.size());
      for (std::size_t k = 0; k < t.size(); ++k)
        order[k] = k;
      std::sort(order.begin(), order.end(), [&](auto a, auto b) {
        return t[a] < t[b];
      });
      folder.write("study_plot.csv", [&](std::ostream &o) {
        o.precision(10);
        o << "wall_clock_s,error,pareto\n";
        for (const auto k : order)
          if (std::isfinite(t[k]) && std::isfinite(e[k]) && e[k] > 0)
            o << t[k] << "," << e[k] << "," << int(p.front[k]) << "\n";
      });
    }

    /// study.json's metric_definition: what the errors of the metric are
    void
    describe_metric(const JsonNode &doc, const Study &st)
    {
      if (st.metric == "curve")
        {
          doc.set("history",
                  st.history_file + ": " + st.curve.stress_column +
                    " against " + st.curve.strain_column);
          doc.set("branches",
                  "a new branch where the stage targets (" +
                    st.curve.target_column + " of " + st.curve.stage_column +
                    ") change direction");
          doc.set("stress_L2",
                  "sqrt(sum d_i^2 / sum s_ref(e_i)^2), d_i = s_i - s_ref(e_i), "
                  "s_ref interpolated linearly on the reference branch sorted "
                  "by strain; rows outside its strain range not compared");
          doc.set("stress_max",
                  "max |d_i| / max |s_ref(e_i)| (stress_max_Pa: max |d_i|)");
          doc.set("strain_L2",
                  st.stages_file + ": sqrt(sum (e_k - e_ref,k)^2 / sum "
                                   "e_ref,k^2) over the stage ends k");
          doc.set("strain_max",
                  "max |e_k - e_ref,k| / max |e_ref,k| (strain_max_abs: "
                  "max |e_k - e_ref,k|)");
        }
      else if (st.metric == "scalars")
        {
          JsonNode keys = doc["scalars"];
          keys.assign(Json::array());
          for (const auto &s : st.scalars)
            keys.push(s);
          doc.set("error",
                  "|x/x_ref - 1| per scalar; the headline error is " +
                    st.measure);
        }
      else
        doc.set("error",
                "|" + st.value_key + " / " + st.analytic_key +
                  " - 1| of each variant");
    }

    /// One line per variant that failed to run or whose error failed.
    Json
    failures(const Study &st)
    {
      Json list = Json::array();
      for (const auto &v : st.variants)
        if (!v.ok)
          list.push_back("variant '" + v.name + "': " + variant_status(v) +
                         (v.reason.empty() ? "" : ": " + v.reason));
        else if (!v.error_failure.empty())
          list.push_back("variant '" + v.name +
                         "': error not computed: " + v.error_failure);
      return list;
    }

    /// study.json's entry of a variant
    Json
    variant_json(const Variant &v, const bool pareto)
    {
      Json vj         = Json::object();
      vj["name"]      = (v.name);
      vj["folder"]    = ("variants/" + v.folder);
      vj["overrides"] = Json::object();
      for (const auto &a : v.overrides)
        vj["overrides"][a.path()] = a.value;
      vj["status"] = variant_status(v);
      if (!v.reason.empty())
        vj["reason"] = (v.reason);
      // whether its error against the reference was computed, and why not
      vj["error_status"] = !v.ok                   ? "not computed" :
                           v.error_failure.empty() ? "ok" :
                                                     "failed";
      if (!v.error_failure.empty())
        vj["error_reason"] = v.error_failure;
      vj["exit_status"]          = (v.exit_status);
      vj["wall_clock_s"]         = (v.run_total);
      vj["process_wall_clock_s"] = (v.wall_clock);
      vj["cpu_time_s"]           = (v.run_cpu);
      vj["reused"]               = (v.reused);
      vj["error"]                = (v.error);
      vj["errors"]               = Json::object();
      for (const auto &[m, x] : v.errors)
        vj["errors"][m] = x;
      vj["pareto"] = (pareto);
      return vj;
    }

    void
    write_study_json(OutputFolder       &folder,
                     const Study        &st,
                     const bool          timed,
                     const std::string  &command,
                     const std::string  &exe,
                     const TimeAndError &p)
    {
      Json j        = Json::object();
      j["program"]  = ("rockfill study");
      j["status"]   = st.status;
      j["failures"] = failures(st);
      if (!st.reason.empty())
        j["reason"] = st.reason;
      if (st.stop_signal != 0)
        j["stopped_by"] = signal_name(st.stop_signal);
      j["command"]       = (command);
      j["study_file"]    = (st.file);
      j["base_scene"]    = (st.base_scene);
      j["scene_type"]    = (st.base_type);
      j["executable"]    = (exe);
      j["reference"]     = (st.reference);
      j["metric"]        = (st.metric);
      j["error_measure"] = (st.measure);
      j["wall_clock_definition"] =
        ("wall_clock_s: the variant's own summary.json timings_s/total (scene "
         "parsing to the last file written); process_wall_clock_s adds the "
         "start-up of the rockfill process; cpu_time_s: its timings_s/cpu "
         "(user + system time of all its threads), the cost that stays "
         "comparable when runs share the cores");
      j["timing"] =
        (timed ? "variants run one at a time: wall-clocks comparable" :
                 "variants run " + std::to_string(st.jobs) + " at a time on " +
                   std::to_string(st.ranks) +
                   " MPI rank(s): wall-clocks NOT comparable (untimed; "
                   "cpu_time_s is)");
      j["jobs"]      = st.jobs;
      j["mpi_ranks"] = st.ranks;
      if (st.threads > 0)
        j["threads_per_run"] = st.threads;
      else
        j["threads_per_run"] = "default";
      describe_metric(JsonNode(j)["metric_definition"], st);
      // an ensemble: the study file's variants with their statistics, and
      // every run of every replicate under "runs"
      JsonNode vs = JsonNode(j)[st.ensemble() ? "runs" : "variants"];
      vs.assign(Json::array());
      for (std::size_t k = 0; k < st.variants.size(); ++k)
        vs.push(variant_json(st.variants[k], bool(p.front[k])));
      if (st.ensemble())
        {
          const Json e    = ensemble_json(st);
          j["replicates"] = e["replicates"];
          j["variants"]   = e["variants"];
        }
      folder.write("study.json",
                   [&](std::ostream &o) { o << j.dump(2) << "\n"; });
    }

    /// log-log plot, the Pareto front joined, the reference as a line
    void
    write_plot(OutputFolder       &folder,
               const Study        &st,
               const TimeAndError &p,
               const bool          timed)
    {
      const auto        &t = p.time, &e = p.error;
      std::ostringstream g;
      // names come from the study file: data in single-quoted strings
      // (gnuplot_string), never in double quotes, where backticks run
      g << "set grid\nset logscale xy\nset key outside right top\n"
        << "set title "
        << gnuplot_string("Study " + st.name + ": error (" + st.measure +
                          ") against wall-clock" +
                          (timed ? "" : " (untimed: parallel runs)"))
        << "\nset xlabel 'wall-clock (s)'\nset ylabel "
        << gnuplot_string("error against reference (" + st.measure + ")")
        << "\n";
      if (std::isfinite(t[st.ref_index]))
        g << "set arrow from " << t[st.ref_index] << ", graph 0 to "
          << t[st.ref_index] << ", graph 1 nohead dt 2 lc rgb 'gray40'\n"
          << "set label "
          << gnuplot_string("reference " + st.reference + " (error 0)")
          << " at " << t[st.ref_index] << ", graph 0.95 right offset -0.5,0\n";
      for (std::size_t k = 0; k < t.size(); ++k)
        if (std::isfinite(t[k]) && std::isfinite(e[k]) && e[k] > 0)
          g << "set label " << gnuplot_string(st.variants[k].name) << " at "
            << t[k] << "," << e[k] << " offset 0.7,0.5 font ',9'\n";
      g << "plot 'study_plot.csv' every ::1 using 1:2 with points pt 7 ps 1.3 "
           "lc rgb 'gray50' title 'variants', \\\n"
           "  '' every ::1 using 1:($3 > 0 ? $2 : 1/0) with linespoints pt 6 "
           "ps 2 lw 2 "
           "lc rgb 'red' title 'Pareto front'\n";
      std::string msg;
      if (!make_custom_plot(folder, "error_vs_time.png", g.str(), msg))
        std::cerr << "rockfill study: " << msg << "\n";
    }
  } // namespace

  void
  write_outputs(const Study       &st,
                OutputFolder      &folder,
                const bool         timed,
                const std::string &command,
                const std::string &exe)
  {
    const TimeAndError p = time_and_error(st);
    write_study_csv(folder, st, p);
    if (st.ensemble())
      write_ensemble_csv(folder, st);
    write_plot_csv(folder, p);
    write_study_json(folder, st, timed, command, exe, p);
    // a plot needs a point: without one gnuplot fails on an empty table
    bool any = false;
    for (std::size_t k = 0; k < p.time.size(); ++k)
      any = any || (std::isfinite(p.time[k]) && std::isfinite(p.error[k]) &&
                    p.error[k] > 0);
    if (st.ensemble())
      {
        write_ensemble_curves(folder, st);
        if (!write_ensemble_error_plot(folder, st, timed))
          std::cout << "rockfill study: no variant has a mean error above 0: "
                       "no error_vs_time.png\n";
      }
    else if (any)
      write_plot(folder, st, p, timed);
    else
      std::cout << "rockfill study: no variant has a finite error above 0: "
                   "no error_vs_time.png\n";
  }

  bool
  print_results(const Study &st, const bool timed, const std::string &out_dir)
  {
    std::cout << "rockfill study: " << (timed ? "timed" : "untimed (parallel)")
              << " results (error = " << st.measure << " against '"
              << st.reference << "'):\n";
    std::printf("  %-24s %-11s %12s %12s %s\n",
                "variant",
                "status",
                "wall_clock_s",
                "error",
                "pareto");
    const auto front  = time_and_error(st).front;
    bool       all_ok = true;
    for (std::size_t k = 0; k < st.variants.size(); ++k)
      {
        const auto &v = st.variants[k];
        all_ok        = all_ok && v.ok;
        std::printf("  %-24s %-11s %12.4g %12.4g %s%s\n",
                    v.name.c_str(),
                    variant_status(v).c_str(),
                    v.run_total,
                    v.error,
                    front[k] ? "*" : "",
                    v.reference_run == k ? " (reference)" : "");
        if (!v.ok)
          std::printf("      reason: %s\n", v.reason.c_str());
        else if (!v.error_failure.empty())
          std::printf("      error not computed: %s\n",
                      v.error_failure.c_str());
      }
    std::fflush(stdout);
    if (st.ensemble())
      print_ensemble(st);
    std::cout << "rockfill study: results in " << out_dir
              << "/: study.csv study.json "
              << (st.ensemble() ? "runs.csv " : "")
              << "error_vs_time.png variants/\n";
    if (st.status != "ok")
      std::cout << "rockfill study: status " << st.status
                << (st.stop_signal ? " (" + signal_name(st.stop_signal) + ")" :
                                     std::string())
                << "; study.json lists the failures\n";
    return all_ok;
  }
} // namespace rockfill::cases::study
