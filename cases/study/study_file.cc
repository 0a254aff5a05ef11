// The study file: subsection study (the base scene, the reference, the
// metric...), subsection all variants and one subsection per variant,
// read and checked with one line per problem.
#include <cases/study/study_steps.h>

#include <deal.II/base/utilities.h>

#include <cases/app/loaded_scene.h>
#include <cases/input/input_error.h>
#include <cases/input/parameter_binding.h>
#include <cases/input/scene_file.h>
#include <cases/scenes/registry.h>

#include <dem/io/text_input.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>

namespace rockfill::cases::study
{
  namespace fs = std::filesystem;

  namespace
  {
    std::string
    folder_name(const std::string &name)
    {
      std::string s;
      for (const char c : name)
        s +=
          std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '-' ?
            c :
            '_';
      return s;
    }

    /// "sub/sub/name" of an override set inside a variant subsection
    Assignment
    as_override(const Assignment &a)
    {
      Assignment o = parse_override(a.name + "=" + a.value);
      o.origin     = a.origin;
      return o;
    }

    /// the non-empty items of a comma-separated list, trimmed
    std::vector<std::string>
    split_list(const std::string &text)
    {
      std::vector<std::string> out;
      for (auto &item : dealii::Utilities::split_string_list(text, ','))
        if (!item.empty())
          out.push_back(std::move(item));
      return out;
    }

    const std::set<std::string> study_keys = {
      "base scene",   "reference",     "metric",         "error measure",
      "history file", "stages file",   "strain column",  "stress column",
      "stage column", "target column", "scalars",        "value key",
      "analytic key", "parallel jobs", "variant plots",  "output directory",
      "name",         "replicates",    "replicate mode", "seed"};

    /// The parameters of subsection study as given, and where.
    struct StudySettings
    {
      std::map<std::string, std::string> values, origin;
      /// 'set replicates = N' of a variant: its text and where
      std::map<std::string, std::pair<std::string, std::string>>
        variant_replicates;

      std::string
      get(const std::string &key, const std::string &fallback) const
      {
        const auto it = values.find(key);
        return it == values.end() ? fallback : it->second;
      }

      std::string
      origin_of(const std::string &key) const
      {
        const auto it = origin.find(key);
        return it == origin.end() ? std::string() : it->second;
      }
    };

    // ---- the statements -------------------------------------------------

    void
    add_study_parameter(const Assignment &a,
                        StudySettings    &settings,
                        ErrorList        &errors)
    {
      if (!study_keys.count(a.name))
        {
          std::string allowed;
          for (const auto &k : study_keys)
            allowed += (allowed.empty() ? "" : ", ") + k;
          errors.add(a.origin + ": unknown parameter 'study/" + a.name +
                     "'; allowed: " + allowed);
        }
      settings.values[a.name] = a.value;
      settings.origin[a.name] = a.origin;
    }

    /// Why a variant name cannot name its folder under variants/ (empty:
    /// it can): the name must not lead out of variants/ ("..", "/...") nor
    /// hide its folder (".name"), nor carry control characters into file
    /// names, logs and the plot.
    std::string
    variant_name_problem(const std::string &name)
    {
      if (name.empty())
        return "is empty";
      if (name[0] == '.')
        return "starts with '.'";
      for (const char c : name)
        {
          const auto u = static_cast<unsigned char>(c);
          if (c == '/' || c == '\\')
            return std::string("contains '") + c + "'";
          if (u < 0x20 || u == 0x7f)
            return "contains a control character (code " + std::to_string(u) +
                   ")";
        }
      return "";
    }

    /// The name with its control characters as \xNN (for a message).
    std::string
    printable(const std::string &name)
    {
      std::string out;
      for (const char c : name)
        {
          const auto u = static_cast<unsigned char>(c);
          if (u < 0x20 || u == 0x7f)
            {
              char hex[8];
              std::snprintf(hex, sizeof hex, "\\x%02x", u);
              out += hex;
            }
          else
            out += c;
        }
      return out;
    }

    /// Variant `name`, made on its first statement.
    Variant &
    variant_named(const std::string &name,
                  const std::string &origin,
                  Study             &st,
                  ErrorList         &errors)
    {
      auto it = std::find_if(st.variants.begin(),
                             st.variants.end(),
                             [&](const Variant &v) { return v.name == name; });
      if (it != st.variants.end())
        return *it;
      const std::string problem = variant_name_problem(name);
      if (!problem.empty())
        errors.add(origin + ": variant name '" + printable(name) + "' " +
                   problem +
                   "; allowed: printable characters except '/' and "
                   "'\\', not starting with '.' (the name gives the "
                   "variant's folder under variants/)");
      st.variants.push_back({});
      st.variants.back().name = name;
      return st.variants.back();
    }

    /// An override of variant `name`.
    void
    add_variant_override(const Assignment  &a,
                         const std::string &name,
                         Study             &st,
                         ErrorList         &errors)
    {
      Variant &v = variant_named(name, a.origin, st, errors);
      try
        {
          v.overrides.push_back(as_override(a));
        }
      catch (const InputError &e)
        {
          errors.add(a.origin + ": " + e.what());
        }
    }

    /// A statement of the study file to the study, all variants or its
    /// variant.
    void
    add_statement(const Assignment &a,
                  Study            &st,
                  StudySettings    &settings,
                  ErrorList        &errors)
    {
      const std::string top =
        a.subsections.empty() ? "" : a.subsections.front();
      if (a.subsections.size() == 1 && top == "study")
        add_study_parameter(a, settings, errors);
      else if (a.subsections.size() == 1 && top == "all variants")
        st.common.push_back(as_override(a));
      else if (a.subsections.size() == 1 && top.rfind("variant ", 0) == 0 &&
               a.name == "replicates")
        {
          // the variant's own replicate count, not a scene parameter
          settings.variant_replicates[top.substr(8)] = {a.value, a.origin};
          variant_named(top.substr(8), a.origin, st, errors);
        }
      else if (a.subsections.size() == 1 && top.rfind("variant ", 0) == 0)
        add_variant_override(a, top.substr(8), st, errors);
      else
        errors.add(a.origin + ": '" + a.path() +
                   "' is outside the study's subsections; allowed: "
                   "'subsection study', 'subsection all variants', "
                   "'subsection variant NAME' (overrides as "
                   "'set sub/parameter = value')");
    }

    // ---- the settings of subsection study -------------------------------

    void
    settle_base_scene(Study               &st,
                      const StudySettings &settings,
                      const std::string   &path,
                      const std::string   &base_override,
                      ErrorList           &errors)
    {
      const std::string base =
        base_override.empty() ? settings.get("base scene", "") : base_override;
      if (!base_override.empty())
        {
          // --base: relative to the working folder
          st.base_scene = base;
          if (!fs::is_regular_file(base))
            errors.add("--base '" + base + "': no such file");
        }
      else if (base.empty())
        errors.add(path +
                   ": parameter 'study/base scene' is missing (the scene "
                   "file whose variants are run)");
      else
        {
          st.base_scene =
            fs::path(base).is_absolute() || st.directory.empty() ?
              base :
              (fs::path(st.directory) / base).lexically_normal().string();
          if (!fs::is_regular_file(st.base_scene))
            errors.add(settings.origin_of("base scene") +
                       ": parameter 'study/base scene' = '" + base +
                       "': no such file (" + st.base_scene + ")");
        }
    }

    void
    settle_reference(Study               &st,
                     const StudySettings &settings,
                     const std::string   &path,
                     ErrorList           &errors)
    {
      st.reference = settings.get("reference", "");
      if (st.reference.empty())
        {
          errors.add(path +
                     ": parameter 'study/reference' is missing (the name of "
                     "the most accurate variant)");
          return;
        }
      const auto it =
        std::find_if(st.variants.begin(),
                     st.variants.end(),
                     [&](const Variant &v) { return v.name == st.reference; });
      if (it == st.variants.end())
        {
          std::string names;
          for (const auto &v : st.variants)
            names += (names.empty() ? "" : ", ") + v.name;
          errors.add(settings.origin_of("reference") +
                     ": parameter 'study/reference' = '" + st.reference +
                     "' is not a variant; variants: " + names);
        }
      else
        st.ref_index = it - st.variants.begin();
    }

    /// The metric, the files and columns it reads, the output directory
    /// and the name.
    void
    read_metric_settings(Study               &st,
                         const StudySettings &settings,
                         ErrorList           &errors)
    {
      const auto get = [&](const std::string &k, const std::string &fallback) {
        return settings.get(k, fallback);
      };
      st.metric = get("metric", "auto");
      if (st.metric != "auto" && st.metric != "curve" &&
          st.metric != "scalars" && st.metric != "analytic")
        errors.add(settings.origin_of("metric") +
                   ": parameter 'study/metric' = '" + st.metric +
                   "' is not allowed; allowed: auto, curve, scalars, analytic");
      st.measure             = get("error measure", "");
      st.history_file        = get("history file", st.history_file);
      st.stages_file         = get("stages file", st.stages_file);
      st.curve.strain_column = get("strain column", "");
      st.curve.stress_column = get("stress column", "");
      st.curve.stage_column  = get("stage column", st.curve.stage_column);
      st.curve.target_column = get("target column", st.curve.target_column);
      st.scalars             = split_list(get("scalars", ""));
      st.value_key           = get("value key", "");
      st.analytic_key        = get("analytic key", "");
      st.output              = get("output directory", "");
      st.name                = get("name", st.name);
    }

    /// An integer lo..hi from a study file's text (false: it is not one).
    bool
    integer_in(const std::string &text,
               const long         lo,
               const long         hi,
               long              &value)
    {
      char *end = nullptr;
      errno     = 0;
      value     = std::strtol(text.c_str(), &end, 10);
      return end != text.c_str() && *end == '\0' && errno == 0 && value >= lo &&
             value <= hi;
    }

    void
    read_parallel_jobs(Study               &st,
                       const StudySettings &settings,
                       ErrorList           &errors)
    {
      const std::string j = settings.get("parallel jobs", "1");
      long              n = 1;
      if (!integer_in(j, 1, 256, n))
        errors.add(settings.origin_of("parallel jobs") +
                   ": parameter 'study/parallel jobs' = '" + j +
                   "' is not allowed; allowed: an integer 1..256 (1 = one "
                   "variant at a time, timed)");
      else
        st.jobs = n;
    }

    /// replicates (study and per variant), replicate mode, seed
    void
    read_replicates(Study                           &st,
                    const StudySettings             &settings,
                    std::map<std::string, unsigned> &per_variant,
                    ErrorList                       &errors)
    {
      constexpr long max_replicates = 10000;
      long           n              = 1;
      const auto     allowed        = "; allowed: an integer 1.." +
                           std::to_string(max_replicates) +
                           " (runs of every variant on independent "
                           "specimens or perturbed trajectories)";
      const std::string text = settings.get("replicates", "1");
      if (!integer_in(text, 1, max_replicates, n))
        errors.add(settings.origin_of("replicates") +
                   ": parameter 'study/replicates' = '" + text +
                   "' is not allowed" + allowed);
      st.replicates = static_cast<unsigned>(std::max(1L, n));
      for (const auto &[name, vo] : settings.variant_replicates)
        {
          long m = 1;
          if (!integer_in(vo.first, 1, max_replicates, m))
            errors.add(vo.second + ": parameter 'replicates' = '" + vo.first +
                       "' of variant '" + name + "' is not allowed" + allowed);
          per_variant[name] = static_cast<unsigned>(std::max(1L, m));
        }
      // every replicate of a variant is compared with the reference's run
      // of the same replicate: the reference needs at least as many
      const auto     ref = per_variant.find(st.reference);
      const unsigned n_ref =
        ref == per_variant.end() ? st.replicates : ref->second;
      for (const auto &v : st.variants)
        {
          const auto     it = per_variant.find(v.name);
          const unsigned nv =
            it == per_variant.end() ? st.replicates : it->second;
          if (nv > n_ref)
            errors.add(st.file + ": variant '" + v.name + "' has " +
                       std::to_string(nv) + " replicates, the reference '" +
                       st.reference + "' only " + std::to_string(n_ref) +
                       "; allowed: at most the reference's (each replicate "
                       "is compared with the reference's run of the same "
                       "replicate)");
        }
      st.replicate_mode = settings.get("replicate mode", "specimens");
      if (st.replicate_mode != "specimens" &&
          st.replicate_mode != "trajectories")
        errors.add(settings.origin_of("replicate mode") +
                   ": parameter 'study/replicate mode' = '" +
                   st.replicate_mode +
                   "' is not allowed; allowed: specimens (independent "
                   "specimens from seeds derived from study/seed), "
                   "trajectories (one specimen, gravity perturbed by 1e-9 k "
                   "relative in replicate k)");
      const std::string seed = settings.get("seed", "1");
      long              sd   = 1;
      if (!integer_in(seed, 0, 2147483646L, sd))
        errors.add(settings.origin_of("seed") + ": parameter 'study/seed' = '" +
                   seed +
                   "' is not allowed; allowed: an integer 0..2147483646 (the "
                   "source of the replicates' seeds)");
      st.seed = static_cast<unsigned long>(std::max(0L, sd));
    }

    void
    read_variant_plots(Study               &st,
                       const StudySettings &settings,
                       ErrorList           &errors)
    {
      const std::string p = settings.get("variant plots", "false");
      if (p != "true" && p != "false")
        errors.add(settings.origin_of("variant plots") +
                   ": parameter 'study/variant plots' = '" + p +
                   "' is not allowed; allowed: true, false");
      st.plots = p == "true";
    }

    void
    settle_folders(Study &st, const std::string &path, ErrorList &errors)
    {
      std::set<std::string> folders;
      for (auto &v : st.variants)
        {
          v.folder = folder_name(v.name);
          if (!folders.insert(v.folder).second)
            errors.add(path + ": variant '" + v.name +
                       "' has the folder name '" + v.folder +
                       "' of another variant; rename it");
        }
    }

    // ---- the variants' scenes and the metric ----------------------------

    /// A variant's scene read, checked and built as `rockfill run` does
    /// before it writes anything (parse_parameters, prepare: a packing
    /// file, a time step above the critical one...), so that a variant
    /// that cannot start is bad input of the study. Sets its scene name
    /// and type; InputError for every problem.
    /// A parameter of the parsed scene ("" if the scene has none).
    std::string
    scene_parameter(dealii::ParameterHandler &prm,
                    const std::string        &subsection,
                    const std::string        &name)
    {
      bool entered = false;
      try
        {
          prm.enter_subsection(subsection);
          entered                 = true;
          const std::string value = prm.get(name);
          prm.leave_subsection();
          return value;
        }
      catch (const std::exception &)
        {
          if (entered)
            prm.leave_subsection();
          return "";
        }
    }

    /// What replicates need of a scene: mode specimens a specimen built
    /// from the seed, mode trajectories a gravity to perturb (its value
    /// goes to v.gravity).
    void
    check_replicate_mode(const Study              &st,
                         dealii::ParameterHandler &prm,
                         Variant                  &v)
    {
      if (!st.ensemble())
        return;
      if (st.replicate_mode == "specimens")
        {
          for (const auto *sub : {"specimen", "packing"})
            if (scene_parameter(prm, sub, "source") == "file")
              throw InputError(
                std::string("study/replicate mode = specimens needs a "
                            "specimen built from the seed, but ") +
                sub +
                "/source = file reads one specimen for every replicate; "
                "use 'replicate mode = trajectories' (one specimen, "
                "perturbed trajectories) or a generated specimen");
          return;
        }
      const std::string g = scene_parameter(prm, "integration", "gravity");
      v.gravity           = g.empty() ? 0.0 : std::strtod(g.c_str(), nullptr);
      if (!(v.gravity != 0.0))
        throw InputError(
          "study/replicate mode = trajectories perturbs integration/gravity "
          "by 1e-9 k (relative) in replicate k, but the scene has " +
          (g.empty() ? std::string("no such parameter") :
                       "integration/gravity = " + g) +
          "; use 'replicate mode = specimens'");
    }

    /// A variant's scene read, checked and built as `rockfill run` does
    /// before it writes anything (parse_parameters, prepare: a packing
    /// file, a time step above the critical one...), so that a variant
    /// that cannot start is bad input of the study. Sets its scene name
    /// and type; InputError for every problem.
    void
    check_variant_scene(const std::vector<Assignment> &base,
                        const Study                   &st,
                        Variant                       &v)
    {
      auto a = base;
      a.insert(a.end(), st.common.begin(), st.common.end());
      a.insert(a.end(), v.overrides.begin(), v.overrides.end());
      if (!st.plots)
        a.push_back(parse_override("output/plots=false"));
      LoadedScene s;
      // the type first: the order of evaluation of arguments is unspecified
      // (std::move(a) could empty a before assigned_value reads it)
      const std::string type =
        assigned_value(a, "scene/type", scene_types().front());
      s.load(type,
             std::move(a),
             fs::path(st.base_scene).parent_path().string());
      s.scene->parse_parameters(s.prm);
      check_replicate_mode(st, s.prm, v);
      SceneInfo info;
      info.file      = st.base_scene;
      info.directory = fs::path(st.base_scene).parent_path().string();
      info.name      = s.common.name.empty() ?
                         fs::path(st.base_scene).stem().string() :
                         s.common.name;
      info.seed      = s.common.seed;
      info.plots     = s.common.plots;
      info.progress  = false;
      try
        {
          s.scene->prepare(info);
        }
      catch (const InputError &)
        {
          throw;
        }
      catch (const std::exception &e)
        {
          throw InputError(std::string("the scene cannot be built: ") +
                           e.what());
        }
      v.scene_name = info.name;
      v.scene_type = s.type;
    }

    /// The replicates after the first of each variant: its scene name and
    /// type (their scenes differ in the seed or gravity only); mode
    /// trajectories: gravity g (1 + 1e-9 k) in replicate k.
    void
    settle_replicate_runs(Study &st)
    {
      for (const auto &g : st.groups)
        {
          const Variant &first = st.variants[g.runs.front()];
          for (std::size_t k = 1; k < g.runs.size(); ++k)
            {
              Variant &v   = st.variants[g.runs[k]];
              v.scene_name = first.scene_name;
              v.scene_type = first.scene_type;
              if (st.replicate_mode != "trajectories")
                continue;
              v.gravity = first.gravity * (1.0 + gravity_perturbation(k));
              v.overrides.push_back(parse_override("integration/gravity=" +
                                                   default_text(v.gravity)));
              v.overrides.back().origin = "replicate " + std::to_string(k + 1);
            }
        }
    }

    void
    check_variant_scenes(Study &st)
    {
      const auto base = read_scene_file(st.base_scene);
      ErrorList  errors;
      for (auto &v : st.variants)
        try
          {
            // replicates differ from their first in the seed or gravity
            // only: one check per variant of the study file
            if (st.ensemble() && v.replicate > 0)
              continue;
            check_variant_scene(base, st, v);
            st.base_type = v.scene_type;
          }
        catch (const InputError &e)
          {
            const std::string name =
              st.ensemble() ? st.groups[v.group].name : v.name;
            for (const auto &l : e.lines())
              errors.add("variant '" + name + "': " + l);
          }
      errors.throw_if_any();
      settle_replicate_runs(st);
    }

    /// metric auto: curve for the oedometer and the box, else scalars
    void
    settle_automatic_metric(Study &st)
    {
      const std::string &type = st.base_type;
      if (st.metric == "auto")
        {
          if (type == "oedometer" || type == "box")
            st.metric = "curve";
          else if (type == "crushing campaign")
            st.metric = "scalars";
          else
            st.metric = "scalars";
        }
    }

    void
    settle_curve_metric(Study &st, ErrorList &errors)
    {
      const bool box = st.base_type == "box";
      if (st.curve.strain_column.empty())
        st.curve.strain_column = box ? "top_wall_y_m" : "axial_strain";
      if (st.curve.stress_column.empty())
        st.curve.stress_column = box ? "top_wall_stress_Pa" : "top_stress_Pa";
      if (st.measure.empty())
        st.measure = "stress L2";
      const std::set<std::string> ok = {"stress L2",
                                        "stress max",
                                        "strain L2",
                                        "strain max"};
      if (!ok.count(st.measure))
        errors.add(st.file + ": parameter 'study/error measure' = '" +
                   st.measure +
                   "' is not allowed for metric curve; allowed: stress L2, "
                   "stress max, strain L2, strain max");
    }

    /// The summary.json keys an ensemble reports when study/scalars is
    /// not given: the scene's headline results.
    void
    settle_ensemble_scalars(Study &st, ErrorList &errors)
    {
      const std::string &type = st.base_type;
      if (!st.scalars.empty())
        return;
      if (type == "oedometer" || type == "oedometer coupled")
        st.scalars = {"results/axial_strain_at_peak",
                      "results/broken_bonds_percent_at_peak",
                      "results/K0_at_peak"};
      else if (type == "crushing campaign")
        st.scalars = {"results/statistics/pooled/regression/sigma0_Pa",
                      "results/statistics/pooled/regression/m"};
      else if (type == "crushing")
        st.scalars = {"results/F_f_N"};
      else
        errors.add(st.file + ": parameter 'study/scalars' is missing: the "
                             "summary.json keys whose replicate statistics "
                             "the study reports (e.g. results/peak_stress_Pa)");
    }

    void
    settle_scalars_metric(Study &st, ErrorList &errors)
    {
      const std::string &type = st.base_type;
      if (st.scalars.empty() && type == "crushing campaign")
        st.scalars = {"results/statistics/pooled/regression/sigma0_Pa",
                      "results/statistics/pooled/regression/m"};
      if (st.scalars.empty() && type == "crushing")
        st.scalars = {"results/F_f_N"};
      if (st.scalars.empty())
        errors.add(st.file + ": parameter 'study/scalars' is missing: the "
                             "summary.json keys to compare (e.g. "
                             "results/peak_stress_Pa)");
      if (st.measure.empty())
        st.measure = "max";
      if (st.measure != "max" &&
          !std::count(st.scalars.begin(), st.scalars.end(), st.measure))
        errors.add(st.file + ": parameter 'study/error measure' = '" +
                   st.measure +
                   "' is not allowed for metric scalars; allowed: max (the "
                   "largest relative difference) or one of the scalars");
    }

    void
    settle_analytic_metric(Study &st, ErrorList &errors)
    {
      if (st.value_key.empty() || st.analytic_key.empty())
        errors.add(st.file + ": metric analytic needs 'study/value key' and "
                             "'study/analytic key' (summary.json paths of the "
                             "computed value and of the analytic solution)");
      st.measure = "analytic";
    }
  } // namespace

  Study
  read_study(const std::string &path, const std::string &base_override)
  {
    try
      {
        // a FIFO or device is refused before it is opened
        dem::require_regular_file(path, "study file");
      }
    catch (const dem::InputFileError &e)
      {
        throw InputError(e.what());
      }
    const auto all = read_scene_file(path);
    Study      st;
    st.file      = path;
    st.directory = fs::path(path).parent_path().string();
    st.name      = fs::path(path).stem().string();
    ErrorList     errors;
    StudySettings settings;
    for (const auto &a : all)
      add_statement(a, st, settings, errors);
    // empty variant subsections set nothing and are invisible to the
    // reader: the reference must still name a variant that sets something
    settle_base_scene(st, settings, path, base_override, errors);
    if (st.variants.size() < 2)
      errors.add(path +
                 ": a study needs at least two variants ('subsection "
                 "variant NAME' with overrides); found " +
                 std::to_string(st.variants.size()));
    settle_reference(st, settings, path, errors);
    read_metric_settings(st, settings, errors);
    read_parallel_jobs(st, settings, errors);
    read_variant_plots(st, settings, errors);
    std::map<std::string, unsigned> per_variant;
    read_replicates(st, settings, per_variant, errors);
    settle_folders(st, path, errors);
    errors.throw_if_any();
    expand_replicates(st, per_variant);
    return st;
  }

  void
  validate(Study &st)
  {
    check_variant_scenes(st);
    settle_automatic_metric(st);
    ErrorList errors;
    if (st.metric == "curve")
      settle_curve_metric(st, errors);
    else if (st.metric == "scalars")
      settle_scalars_metric(st, errors);
    else // analytic
      settle_analytic_metric(st, errors);
    if (st.ensemble())
      settle_ensemble_scalars(st, errors);
    errors.throw_if_any();
  }
} // namespace rockfill::cases::study
