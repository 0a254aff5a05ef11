// The errors of a study's variants: each variant's summary.json read back
// (status, reason, run time), its error against the reference computed
// with the study's metric (curve, scalars or analytic; study_metrics.cc).
#include <cases/study/study_steps.h>

#include <cases/run/stop_signals.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace rockfill::cases::study
{
  namespace fs = std::filesystem;

  Json
  read_summary(const fs::path &file)
  {
    std::ifstream in(file);
    if (!in)
      throw std::runtime_error("cannot read " + file.string());
    return Json::parse(in);
  }

  std::string
  variant_status(const Variant &v)
  {
    return !v.started                    ? "not run" :
           v.ok                          ? "ok" :
           v.run_status == "interrupted" ? "interrupted" :
                                           "failed";
  }

  namespace
  {
    /// A number at a '/'-separated path of summary.json (NaN if absent).
    double
    json_number(const Json &tree, const std::string &key)
    {
      const Json *node = &tree;
      std::size_t from = 0;
      while (node && from <= key.size())
        {
          const auto        to   = std::min(key.find('/', from), key.size());
          const std::string part = key.substr(from, to - from);
          // a number indexes an array (results/statistics/classes/0/...)
          const bool index =
            !part.empty() &&
            part.find_first_not_of("0123456789") == std::string::npos;
          if (node->is_array() && index && part.size() < 9 &&
              std::stoul(part) < node->size())
            node = &(*node)[std::stoul(part)];
          else
            node = node->is_object() && node->contains(part) ? &(*node)[part] :
                                                               nullptr;
          from = to + 1;
        }
      if (node && node->is_number())
        return node->get<double>();
      if (node && node->is_string())
        {
          const std::string v   = node->get<std::string>();
          char             *end = nullptr;
          const double      x   = std::strtod(v.c_str(), &end);
          return end != v.c_str() ? x : std::nan("");
        }
      return std::nan("");
    }

    /// The numbers of each stage end of summary.json's `stages`, if any.
    void
    read_stage_ends(Variant &v, const Json &summary)
    {
      v.stage_ends.clear();
      if (!summary.contains("stages") || !summary["stages"].is_array())
        return;
      for (const auto &stage : summary["stages"])
        {
          std::map<std::string, double> numbers;
          if (stage.is_object())
            for (const auto &[key, x] : stage.items())
              if (x.is_number())
                numbers[key] = x.get<double>();
          v.stage_ends.push_back(std::move(numbers));
        }
    }

    /// The summary.json of a variant (null if unreadable); sets its status,
    /// the reason of a failure and its run time.
    Json
    read_variant_summary(Variant &v, const fs::path &folder)
    {
      Json summary;
      try
        {
          summary                  = read_summary(folder / "summary.json");
          const std::string status = summary.value("status", std::string());
          v.ok                     = status == "ok";
          v.run_status             = status;
          v.reason =
            summary.contains("reason") && summary["reason"].is_string() ?
              summary["reason"].get<std::string>() :
              std::string();
          v.run_total = json_number(summary, "timings_s/total");
          v.run_cpu   = json_number(summary, "timings_s/cpu");
          read_stage_ends(v, summary);
          if (!v.ok && v.reason.empty())
            v.reason = "status '" + status + "'";
        }
      catch (const std::exception &e)
        {
          v.ok     = false;
          v.reason = "no readable summary.json (exit status " +
                     std::to_string(v.exit_status) + "; see logs/" + v.folder +
                     ".log)";
        }
      return summary;
    }

    /// metric curve: the history and stage-end tables of the variant's
    /// folder against the reference's.
    void
    curve_errors(const Study    &st,
                 const fs::path &ref,
                 const fs::path &folder,
                 Variant        &v)
    {
      CurveError e;
      curve_stress_error(CsvData::read((ref / st.history_file).string()),
                         CsvData::read((folder / st.history_file).string()),
                         st.curve,
                         e);
      if (fs::exists(ref / st.stages_file))
        curve_stage_error(CsvData::read((ref / st.stages_file).string()),
                          CsvData::read((folder / st.stages_file).string()),
                          st.curve,
                          e);
      else
        e.strain_l2 = e.strain_max = e.strain_max_abs = std::nan("");
      if (e.n_matched == 0)
        throw std::runtime_error("no row of " + st.history_file +
                                 " lies in the reference's range "
                                 "of " +
                                 st.curve.strain_column);
      v.errors = {{"stress L2", e.stress_l2},
                  {"stress max", e.stress_max},
                  {"stress max Pa", e.stress_max_Pa},
                  {"strain L2", e.strain_l2},
                  {"strain max", e.strain_max},
                  {"strain max abs", e.strain_max_abs},
                  {"matched rows", double(e.n_matched)},
                  {"rows outside", double(e.n_outside)}};
      v.error  = v.errors[st.measure];
      if (!std::isfinite(v.error))
        throw std::runtime_error("error measure '" + st.measure +
                                 "' is not a number (" + st.stages_file +
                                 " of the reference or of the variant "
                                 "missing or without matching stages)");
    }

    /// metric scalars: the relative difference of each summary.json key
    /// from the reference's; the headline error the largest or one of them.
    void
    scalar_errors(const Study &st,
                  const Json  &summary,
                  const Json  &ref_summary,
                  Variant     &v)
    {
      double      worst = 0.0;
      std::string missing;
      for (const auto &key : st.scalars)
        {
          const double x           = json_number(summary, key),
                       r           = json_number(ref_summary, key);
          const double d           = relative_difference(x, r);
          v.errors[key]            = d;
          v.errors[key + " value"] = x;
          worst                    = std::isnan(d) ? d : std::max(worst, d);
          if (!std::isfinite(x) || !std::isfinite(r))
            missing += std::string(missing.empty() ? "" : "; ") + "scalar '" +
                       key + "': no finite number in summary.json of " +
                       (!std::isfinite(x) ? "the variant" : "the reference");
        }
      v.error = st.measure == "max" ? worst : v.errors[st.measure];
      if (!missing.empty())
        throw std::runtime_error(missing);
    }

    /// metric analytic: the computed value against the analytic one, both
    /// in the variant's own summary.json.
    void
    analytic_error(const Study &st, const Json &summary, Variant &v)
    {
      const double x       = json_number(summary, st.value_key),
                   a       = json_number(summary, st.analytic_key);
      v.error              = relative_difference(x, a);
      v.errors["analytic"] = v.error;
      if (!std::isfinite(x) || !std::isfinite(a))
        throw std::runtime_error(
          "no finite number at '" +
          (!std::isfinite(x) ? st.value_key : st.analytic_key) +
          "' in the variant's summary.json");
    }
  } // namespace

  void
  compute_errors(Study &st, const std::string &out_dir)
  {
    auto folder = [&](const Variant &v) {
      return fs::path(out_dir) / "variants" / v.folder;
    };
    std::vector<Json> summaries(st.variants.size());
    for (std::size_t k = 0; k < st.variants.size(); ++k)
      {
        Variant &v = st.variants[k];
        if (v.started)
          summaries[k] = read_variant_summary(v, folder(v));
        else
          v.reason = st.stop_signal != 0 ?
                       "the study was stopped by " +
                         signal_name(st.stop_signal) + " before it started" :
                       std::string("the study stopped before it started");
      }
    for (std::size_t k = 0; k < st.variants.size(); ++k)
      {
        Variant &v = st.variants[k];
        if (!v.ok)
          continue; // its status and reason say why
        if (st.ensemble())
          for (const auto &key : st.scalars)
            v.values[key] = json_number(summaries[k], key);
        if (v.reference_run == Variant::npos)
          {
            v.error_failure = "the reference variant has no replicate " +
                              std::to_string(v.replicate + 1);
            continue;
          }
        const Variant &ref = st.variants[v.reference_run];
        if (!ref.ok && st.metric != "analytic")
          {
            v.error_failure =
              "the reference variant '" + ref.name + "' has no results";
            continue;
          }
        try
          {
            if (st.metric == "curve")
              curve_errors(st, folder(ref), folder(v), v);
            else if (st.metric == "scalars")
              scalar_errors(st, summaries[k], summaries[v.reference_run], v);
            else
              analytic_error(st, summaries[k], v);
          }
        catch (const std::exception &e)
          {
            v.error_failure =
              std::string("metric ") + st.metric + ": " + e.what();
          }
      }
  }
} // namespace rockfill::cases::study
