// The errors of a study's variants: each variant's summary.json read back
// (status, reason, run time), its error against the reference computed
// with the study's metric (curve, scalars or analytic; study_metrics.cc).
#include <cases/study/study_steps.h>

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
          v.reason =
            summary.contains("reason") && summary["reason"].is_string() ?
              summary["reason"].get<std::string>() :
              std::string();
          v.run_total = json_number(summary, "timings_s/total");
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
      v.errors = {{"stress L2", e.stress_l2},
                  {"stress max", e.stress_max},
                  {"stress max Pa", e.stress_max_Pa},
                  {"strain L2", e.strain_l2},
                  {"strain max", e.strain_max},
                  {"strain max abs", e.strain_max_abs},
                  {"matched rows", double(e.n_matched)},
                  {"rows outside", double(e.n_outside)}};
      v.error  = v.errors[st.measure];
    }

    /// metric scalars: the relative difference of each summary.json key
    /// from the reference's; the headline error the largest or one of them.
    void
    scalar_errors(const Study &st,
                  const Json  &summary,
                  const Json  &ref_summary,
                  Variant     &v)
    {
      double worst = 0.0;
      for (const auto &key : st.scalars)
        {
          const double d = relative_difference(json_number(summary, key),
                                               json_number(ref_summary, key));
          v.errors[key]  = d;
          v.errors[key + " value"] = json_number(summary, key);
          worst                    = std::isnan(d) ? d : std::max(worst, d);
        }
      v.error = st.measure == "max" ? worst : v.errors[st.measure];
    }

    /// metric analytic: the computed value against the analytic one, both
    /// in the variant's own summary.json.
    void
    analytic_error(const Study &st, const Json &summary, Variant &v)
    {
      v.error = relative_difference(json_number(summary, st.value_key),
                                    json_number(summary, st.analytic_key));
      v.errors["analytic"] = v.error;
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
      summaries[k] =
        read_variant_summary(st.variants[k], folder(st.variants[k]));
    const Variant &ref = st.variants[st.ref_index];
    for (std::size_t k = 0; k < st.variants.size(); ++k)
      {
        Variant &v = st.variants[k];
        if (!v.ok || (!ref.ok && st.metric != "analytic"))
          continue;
        try
          {
            if (st.metric == "curve")
              curve_errors(st, folder(ref), folder(v), v);
            else if (st.metric == "scalars")
              scalar_errors(st, summaries[k], summaries[st.ref_index], v);
            else
              analytic_error(st, summaries[k], v);
          }
        catch (const std::exception &e)
          {
            v.reason = std::string("error not computed: ") + e.what();
          }
      }
  }
} // namespace rockfill::cases::study
