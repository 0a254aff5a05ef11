// Replicates of a study: every variant run on the same N replicates
// (independent specimens or perturbed trajectories), and per variant the
// mean, standard deviation and 95 % interval of each metric, with the
// paired difference from the reference variant (cases/stats/ensemble.h,
// docs/physics.md §13).
#include <cases/study/study_steps.h>

#include <cases/stats/ensemble.h>
#include <cases/stats/seeds.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <iostream>

namespace rockfill::cases::study
{
  long
  replicate_seed(const unsigned long study_seed, const unsigned k)
  {
    return static_cast<long>(derived_seed(study_seed, k));
  }

  namespace
  {
    /// "r01".."r10" for ten replicates: the width of the largest number
    std::string
    replicate_label(const unsigned k, const unsigned n)
    {
      const int width = static_cast<int>(std::to_string(n).size());
      char      text[32];
      std::snprintf(text, sizeof text, "r%0*u", width, k + 1);
      return text;
    }
  } // namespace

  void
  expand_replicates(Study                                 &st,
                    const std::map<std::string, unsigned> &variant_replicates)
  {
    bool any = st.replicates > 1;
    for (const auto &[name, n] : variant_replicates)
      any = any || n > 1;
    if (!any)
      {
        for (auto &v : st.variants)
          v.reference_run = st.ref_index;
        return;
      }
    unsigned most = st.replicates;
    for (const auto &[name, n] : variant_replicates)
      most = std::max(most, n);
    std::vector<Variant> runs;
    for (std::size_t g = 0; g < st.variants.size(); ++g)
      {
        const Variant &file_variant = st.variants[g];
        const auto     it = variant_replicates.find(file_variant.name);
        Group          group;
        group.name = file_variant.name;
        group.replicates =
          it == variant_replicates.end() ? st.replicates : it->second;
        for (unsigned k = 0; k < group.replicates; ++k)
          {
            Variant    v     = file_variant;
            const auto label = replicate_label(k, most);
            v.name           = file_variant.name + " " + label;
            v.folder         = file_variant.folder + "." + label;
            v.group          = g;
            v.replicate      = k;
            if (st.replicate_mode == "specimens")
              {
                v.seed = replicate_seed(st.seed, k);
                v.overrides.push_back(
                  parse_override("scene/seed=" + std::to_string(v.seed)));
                v.overrides.back().origin =
                  "replicate " + std::to_string(k + 1) + " (study/seed)";
              }
            group.runs.push_back(runs.size());
            runs.push_back(std::move(v));
          }
        st.groups.push_back(std::move(group));
      }
    st.ref_group     = st.ref_index;
    const Group &ref = st.groups[st.ref_group];
    for (auto &v : runs)
      v.reference_run =
        v.replicate < ref.runs.size() ? ref.runs[v.replicate] : Variant::npos;
    st.ref_index = ref.runs.front();
    st.variants  = std::move(runs);
  }

  // ---------------------------------------------------------------------
  // the metrics of an ensemble
  // ---------------------------------------------------------------------

  namespace
  {
    /// The metrics of an ensemble (summary.json key or "error" or
    /// "wall_clock_s", and the name it is reported under): the scalars,
    /// the headline error (curve, analytic) and the wall-clock.
    std::vector<std::pair<std::string, std::string>>
    ensemble_metrics(const Study &st)
    {
      std::vector<std::pair<std::string, std::string>> m;
      for (const auto &key : st.scalars)
        m.emplace_back(key,
                       key.rfind("results/", 0) == 0 ? key.substr(8) : key);
      if (st.metric == "curve" || st.metric == "analytic")
        m.emplace_back("error", "error " + st.measure);
      m.emplace_back("wall_clock_s", "wall_clock_s");
      m.emplace_back("cpu_time_s", "cpu_time_s");
      return m;
    }

    /// The value of a metric of a run (NaN if the run has none).
    double
    metric_value(const Variant &v, const std::string &metric)
    {
      const double nan = std::nan("");
      if (!v.ok)
        return nan;
      if (metric == "wall_clock_s")
        return v.run_total;
      if (metric == "cpu_time_s")
        return v.run_cpu;
      if (metric == "error")
        return v.error_failure.empty() ? v.error : nan;
      const auto it = v.values.find(metric);
      return it == v.values.end() ? nan : it->second;
    }

    /// the metric's values over the replicates of a group (NaN where a run
    /// has none), in replicate order
    std::vector<double>
    values_of(const Study &st, const Group &g, const std::string &metric)
    {
      std::vector<double> x;
      for (const auto k : g.runs)
        x.push_back(metric_value(st.variants[k], metric));
      return x;
    }

    /// A metric of one variant: its replicates' statistics and, for a
    /// non-reference variant and a metric other than the error (which is
    /// already against the reference), the paired comparison.
    struct MetricStats
    {
      std::string         key, name;
      std::vector<double> values;
      EnsembleSummary     summary;
      bool                compared = false;
      PairedDifference    difference;
      RelativeBias        bias;
    };

    /// Every metric of variant g, computed once for study.json, study.csv
    /// and the table on stdout.
    std::vector<MetricStats>
    group_stats(const Study &st, const std::size_t g)
    {
      std::vector<MetricStats> out;
      for (const auto &[key, name] : ensemble_metrics(st))
        {
          MetricStats m;
          m.key      = key;
          m.name     = name;
          m.values   = values_of(st, st.groups[g], key);
          m.summary  = summarize(m.values);
          m.compared = g != st.ref_group && key != "error";
          if (m.compared)
            {
              const auto r = values_of(st, st.groups[st.ref_group], key);
              m.difference = paired_difference(m.values, r);
              m.bias       = relative_bias(m.values, r, 0.01);
            }
          out.push_back(std::move(m));
        }
      return out;
    }

  } // namespace

  EnsembleSummary
  metric_summary(const Study       &st,
                 const std::size_t  g,
                 const std::string &metric)
  {
    return summarize(values_of(st, st.groups[g], metric));
  }

  namespace
  {
    Json
    interval(const double lo, const double hi)
    {
      return Json::array({lo, hi});
    }

    Json
    summary_json(const EnsembleSummary &s)
    {
      return {{"mean", s.mean},
              {"std", s.std},
              {"ci95", interval(s.ci_low, s.ci_high)},
              {"n", s.n}};
    }

    /// the paired comparison of one metric with the reference's
    Json
    difference_json(const MetricStats &m)
    {
      const PairedDifference &d = m.difference;
      const RelativeBias     &b = m.bias;
      Json                    j = summary_json(d.difference);
      j["p_value"]              = d.p_value;
      j["resolved"]             = d.resolved;
      j["relative_bias"]        = summary_json(b.bias);
      j["relative_bias"]["below_1_percent_with_95_percent_confidence"] =
        b.below_tolerance;
      j["relative_bias"]["replicates_to_resolve_1_percent"] =
        b.replicates_to_resolve;
      return j;
    }

    Json
    run_entry(const Study &st, const Variant &v)
    {
      Json r = {{"name", v.name},
                {"folder", "variants/" + v.folder},
                {"replicate", v.replicate + 1},
                {"status", variant_status(v)},
                {"wall_clock_s", v.run_total},
                {"cpu_time_s", v.run_cpu}};
      if (st.replicate_mode == "specimens")
        r["seed"] = v.seed;
      else
        r["gravity_m_per_s2"] = v.gravity;
      return r;
    }
  } // namespace

  Json
  ensemble_json(const Study &st)
  {
    Json out          = Json::object();
    out["replicates"] = {
      {"replicates", st.replicates},
      {"mode", st.replicate_mode},
      {"seed", st.seed},
      {"pairing",
       "paired: replicate k of every variant " +
         std::string(st.replicate_mode == "specimens" ?
                       "is built from the same seed (scene/seed) " :
                       "has the same gravity perturbation ") +
         "so each variant's differences from the reference are taken "
         "replicate by replicate"},
      {"perturbation",
       st.replicate_mode == "specimens" ?
         "scene/seed of replicate k derived from study/seed (splitmix64)" :
         "integration/gravity times (1 + 1e-9 k) in replicate k = 0, 1, ..."},
      {"statistics",
       "mean; std with n - 1; ci95 = mean -/+ t(0.975, n - 1) std / sqrt(n); "
       "differences paired, p_value of the two-sided paired t-test, resolved "
       "= ci95 excludes 0; relative_bias = x/x_ref - 1 per replicate"}};
    Json list = Json::array();
    for (std::size_t g = 0; g < st.groups.size(); ++g)
      {
        const Group &group = st.groups[g];
        Json         v     = {{"name", group.name},
                              {"reference", g == st.ref_group},
                              {"replicates", group.replicates}};
        Json         runs  = Json::array();
        for (const auto k : group.runs)
          runs.push_back(run_entry(st, st.variants[k]));
        v["runs"] = runs;
        for (const auto &m : group_stats(st, g))
          {
            v["metrics"][m.name]           = summary_json(m.summary);
            v["metrics"][m.name]["values"] = m.values;
            if (m.compared)
              v["difference_vs_reference"][m.name] = difference_json(m);
          }
        list.push_back(v);
      }
    out["variants"] = list;
    return out;
  }

  namespace
  {
    /// "axial_strain_at_peak" -> a CSV column stem
    std::string
    column_stem(std::string name)
    {
      for (auto &c : name)
        c = std::isalnum(static_cast<unsigned char>(c)) ? std::tolower(c) : '_';
      return name;
    }
  } // namespace

  void
  write_ensemble_csv(OutputFolder &folder, const Study &st)
  {
    const auto metrics = ensemble_metrics(st);
    folder.write("study.csv", [&](std::ostream &o) {
      o.precision(10);
      o << "variant,reference,replicates";
      for (const auto &[key, name] : metrics)
        {
          const auto c = column_stem(name);
          o << "," << c << "_mean," << c << "_std," << c << "_ci95_low," << c
            << "_ci95_high," << c << "_n";
          if (key == "error")
            continue;
          o << "," << c << "_diff_mean," << c << "_diff_ci95_low," << c
            << "_diff_ci95_high," << c << "_p_value," << c << "_resolved," << c
            << "_bias_mean," << c << "_bias_ci95_low," << c
            << "_bias_ci95_high," << c << "_bias_below_1_percent," << c
            << "_replicates_for_1_percent";
        }
      o << "\n";
      for (std::size_t g = 0; g < st.groups.size(); ++g)
        {
          const Group &group = st.groups[g];
          o << csv_text(group.name) << "," << int(g == st.ref_group) << ","
            << group.replicates;
          for (const auto &m : group_stats(st, g))
            {
              const auto &s = m.summary;
              o << "," << s.mean << "," << s.std << "," << s.ci_low << ","
                << s.ci_high << "," << s.n;
              if (m.key == "error")
                continue;
              if (!m.compared) // the reference's own row
                {
                  o << std::string(10, ',');
                  continue;
                }
              const auto &d = m.difference;
              const auto &b = m.bias;
              o << "," << d.difference.mean << "," << d.difference.ci_low << ","
                << d.difference.ci_high << "," << d.p_value << ","
                << int(d.resolved) << "," << b.bias.mean << "," << b.bias.ci_low
                << "," << b.bias.ci_high << "," << int(b.below_tolerance) << ","
                << b.replicates_to_resolve;
            }
          o << "\n";
        }
    });
  }

  void
  print_ensemble(const Study &st)
  {
    std::printf("rockfill study: %u replicates per variant (%s; paired: "
                "replicate k of every variant shares its %s), 95 %% "
                "intervals:\n",
                st.replicates,
                st.replicate_mode.c_str(),
                st.replicate_mode == "specimens" ? "seed" :
                                                   "gravity perturbation");
    std::printf("  %-20s %-30s %3s %12s %25s %25s %9s %s\n",
                "variant",
                "metric",
                "n",
                "mean",
                "95 % interval",
                "difference vs reference",
                "p",
                "resolved");
    for (std::size_t g = 0; g < st.groups.size(); ++g)
      for (const auto &m : group_stats(st, g))
        {
          const auto &s = m.summary;
          char        ci[64], diff[64] = "", p[32] = "";
          std::snprintf(ci, sizeof ci, "[%.4g, %.4g]", s.ci_low, s.ci_high);
          const char *res = "";
          if (m.compared)
            {
              const auto &d = m.difference;
              std::snprintf(diff,
                            sizeof diff,
                            "%.3g [%.3g, %.3g]",
                            d.difference.mean,
                            d.difference.ci_low,
                            d.difference.ci_high);
              std::snprintf(p, sizeof p, "%.3g", d.p_value);
              res = d.resolved ? "yes" : "no";
            }
          std::printf("  %-20s %-30s %3u %12.5g %25s %25s %9s %s\n",
                      g == st.ref_group ?
                        (st.groups[g].name + " (ref)").c_str() :
                        st.groups[g].name.c_str(),
                      m.name.c_str(),
                      s.n,
                      s.mean,
                      ci,
                      diff,
                      p,
                      res);
        }
    std::fflush(stdout);
  }
} // namespace rockfill::cases::study
