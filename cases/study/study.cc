// The error-against-run-time study: variants of a base scene run as
// separate `rockfill run` processes, compared with a reference variant.
#include <cases/study/study.h>

#include <cases/input/input_error.h>
#include <cases/input/scene_file.h>
#include <cases/io/csv.h>
#include <cases/io/json.h>
#include <cases/io/output_folder.h>
#include <cases/io/plot.h>
#include <cases/scenes/registry.h>

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <set>
#include <sstream>

extern char **environ;

namespace rockfill::cases
{
  namespace fs = std::filesystem;

  // ---------------------------------------------------------------------
  // CSV tables
  // ---------------------------------------------------------------------
  std::size_t
  CsvData::column(const std::string &name) const
  {
    for (std::size_t k = 0; k < columns.size(); ++k)
      if (columns[k] == name)
        return k;
    throw std::runtime_error("column '" + name + "' not found");
  }

  bool
  CsvData::has(const std::string &name) const
  {
    return std::find(columns.begin(), columns.end(), name) != columns.end();
  }

  CsvData
  CsvData::read(const std::string &path)
  {
    const CsvFile f = read_csv(path);
    CsvData       d;
    d.columns = f.columns;
    for (const auto &cells : f.rows)
      {
        std::vector<double> row;
        for (const auto &item : cells)
          {
            char        *end = nullptr;
            const double x   = std::strtod(item.c_str(), &end);
            row.push_back(end != item.c_str() ? x : std::nan(""));
          }
        row.resize(d.columns.size(), std::nan(""));
        d.rows.push_back(std::move(row));
      }
    return d;
  }

  // ---------------------------------------------------------------------
  // metrics
  // ---------------------------------------------------------------------
  namespace
  {
    /// Branch index of every row: a new branch where the stage targets
    /// change direction (loading -> unloading -> reloading ...).
    std::vector<int>
    branches(const CsvData &d, const CurveMetricSpec &spec)
    {
      std::vector<int> b(d.rows.size(), 0);
      if (!d.has(spec.stage_column) || !d.has(spec.target_column))
        return b;
      const auto cs = d.column(spec.stage_column),
                 ct = d.column(spec.target_column);
      // the targets of the stages in order of appearance
      std::map<long, double> target;
      for (const auto &r : d.rows)
        if (std::isfinite(r[cs]))
          target.emplace(std::lround(r[cs]), r[ct]);
      std::map<long, int> branch_of;
      int                 branch = 0, direction = 0;
      double              last = std::nan("");
      for (const auto &[stage, t] : target)
        {
          if (std::isfinite(last) && t != last)
            {
              const int dir = t > last ? 1 : -1;
              if (direction != 0 && dir != direction)
                ++branch;
              direction = dir;
            }
          branch_of[stage] = branch;
          last             = t;
        }
      for (std::size_t k = 0; k < d.rows.size(); ++k)
        if (std::isfinite(d.rows[k][cs]))
          b[k] = branch_of[std::lround(d.rows[k][cs])];
      return b;
    }
  } // namespace

  void
  curve_stress_error(const CsvData         &reference,
                     const CsvData         &variant,
                     const CurveMetricSpec &spec,
                     CurveError            &e)
  {
    const auto rx = reference.column(spec.strain_column),
               ry = reference.column(spec.stress_column);
    const auto vx = variant.column(spec.strain_column),
               vy = variant.column(spec.stress_column);
    // the reference branches, points sorted by strain
    const auto rb = branches(reference, spec), vb = branches(variant, spec);
    std::map<int, std::vector<std::pair<double, double>>> ref;
    for (std::size_t k = 0; k < reference.rows.size(); ++k)
      {
        const auto &r = reference.rows[k];
        if (std::isfinite(r[rx]) && std::isfinite(r[ry]))
          ref[rb[k]].emplace_back(r[rx], r[ry]);
      }
    for (auto &[b, pts] : ref)
      std::stable_sort(pts.begin(),
                       pts.end(),
                       [](const auto &a, const auto &c) {
                         return a.first < c.first;
                       });
    double sum_d2 = 0.0, sum_r2 = 0.0, max_d = 0.0, max_r = 0.0;
    e.n_matched = e.n_outside = 0;
    for (std::size_t k = 0; k < variant.rows.size(); ++k)
      {
        const auto &r  = variant.rows[k];
        const auto  it = ref.find(vb[k]);
        if (!std::isfinite(r[vx]) || !std::isfinite(r[vy]) || it == ref.end() ||
            it->second.size() < 2 || r[vx] < it->second.front().first ||
            r[vx] > it->second.back().first)
          {
            ++e.n_outside;
            continue;
          }
        const auto &pts = it->second;
        // first reference point with strain >= eps (linear interpolation)
        const auto hi = std::lower_bound(pts.begin(),
                                         pts.end(),
                                         r[vx],
                                         [](const auto &p, const double x) {
                                           return p.first < x;
                                         });
        double     s_ref;
        if (hi == pts.begin() || hi->first == r[vx])
          s_ref = hi->second; // a reference point itself: exact
        else
          {
            const auto   lo = hi - 1;
            const double w  = hi->first > lo->first ?
                                (r[vx] - lo->first) / (hi->first - lo->first) :
                                1.0;
            s_ref           = lo->second + w * (hi->second - lo->second);
          }
        const double d = r[vy] - s_ref;
        sum_d2 += d * d;
        sum_r2 += s_ref * s_ref;
        max_d = std::max(max_d, std::abs(d));
        max_r = std::max(max_r, std::abs(s_ref));
        ++e.n_matched;
      }
    const double nan = std::nan("");
    e.stress_l2 =
      sum_r2 > 0 ? std::sqrt(sum_d2 / sum_r2) : (e.n_matched ? 0.0 : nan);
    e.stress_max_Pa = e.n_matched ? max_d : nan;
    e.stress_max    = max_r > 0 ? max_d / max_r : (e.n_matched ? 0.0 : nan);
  }

  void
  curve_stage_error(const CsvData         &reference,
                    const CsvData         &variant,
                    const CurveMetricSpec &spec,
                    CurveError            &e)
  {
    const auto rs = reference.column(spec.stage_column),
               rx = reference.column(spec.strain_column);
    const auto vs = variant.column(spec.stage_column),
               vx = variant.column(spec.strain_column);
    std::map<long, double> ref;
    for (const auto &r : reference.rows)
      ref[std::lround(r[rs])] = r[rx];
    double sum_d2 = 0.0, sum_r2 = 0.0, max_d = 0.0, max_r = 0.0;
    e.n_stages = 0;
    for (const auto &r : variant.rows)
      {
        const auto it = ref.find(std::lround(r[vs]));
        if (it == ref.end() || !std::isfinite(r[vx]) ||
            !std::isfinite(it->second))
          continue;
        const double d = r[vx] - it->second;
        sum_d2 += d * d;
        sum_r2 += it->second * it->second;
        max_d = std::max(max_d, std::abs(d));
        max_r = std::max(max_r, std::abs(it->second));
        ++e.n_stages;
      }
    const double nan = std::nan("");
    e.strain_l2 =
      sum_r2 > 0 ? std::sqrt(sum_d2 / sum_r2) : (e.n_stages ? 0.0 : nan);
    e.strain_max     = max_r > 0 ? max_d / max_r : (e.n_stages ? 0.0 : nan);
    e.strain_max_abs = e.n_stages ? max_d : nan;
    // a variant that stopped early misses stages: not comparable
    if (e.n_stages < ref.size())
      e.strain_l2 = e.strain_max = e.strain_max_abs = nan;
  }

  double
  relative_difference(const double value, const double reference)
  {
    if (!std::isfinite(value) || !std::isfinite(reference))
      return std::nan("");
    return reference != 0.0 ? std::abs(value / reference - 1.0) :
                              std::abs(value);
  }

  std::vector<bool>
  pareto_front(const std::vector<double> &time,
               const std::vector<double> &error)
  {
    std::vector<bool> front(time.size(), false);
    for (std::size_t i = 0; i < time.size(); ++i)
      {
        if (!std::isfinite(time[i]) || !std::isfinite(error[i]))
          continue;
        bool dominated = false;
        for (std::size_t j = 0; j < time.size() && !dominated; ++j)
          dominated = j != i && std::isfinite(time[j]) &&
                      std::isfinite(error[j]) && time[j] <= time[i] &&
                      error[j] <= error[i] &&
                      (time[j] < time[i] || error[j] < error[i]);
        front[i] = !dominated;
      }
    return front;
  }

  // ---------------------------------------------------------------------
  // the study file
  // ---------------------------------------------------------------------
  namespace
  {
    struct Variant
    {
      std::string             name, folder;
      std::vector<Assignment> overrides; ///< with the study file as origin
      // results
      int         exit_status = -1;
      bool        reused      = false; ///< read back (--reuse), not run
      bool        ok          = false;
      std::string reason;
      double      wall_clock = std::nan(""), run_total = std::nan("");
      std::map<std::string, double> errors; ///< measure -> value
      double error = std::nan("");          ///< the headline measure
    };

    struct Study
    {
      std::string     file, directory, name, base_scene, base_type, reference;
      std::string     metric       = "auto", measure, output;
      std::string     history_file = "history.csv", stages_file = "stages.csv";
      CurveMetricSpec curve;
      std::vector<std::string> scalars;
      std::string              value_key, analytic_key;
      unsigned                 jobs  = 1;
      bool                     plots = false;
      std::vector<Assignment>  common;
      std::vector<Variant>     variants;
      std::size_t              ref_index = 0;
    };

    /// a CSV field: quoted (RFC 4180) if it holds a comma or a quote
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

    std::vector<std::string>
    split_list(const std::string &text)
    {
      std::vector<std::string> out;
      std::stringstream        s(text);
      std::string              item;
      while (std::getline(s, item, ','))
        {
          const auto b = item.find_first_not_of(" \t");
          if (b == std::string::npos)
            continue;
          out.push_back(item.substr(b, item.find_last_not_of(" \t") - b + 1));
        }
      return out;
    }

    const std::set<std::string> study_keys = {"base scene",
                                              "reference",
                                              "metric",
                                              "error measure",
                                              "history file",
                                              "stages file",
                                              "strain column",
                                              "stress column",
                                              "stage column",
                                              "target column",
                                              "scalars",
                                              "value key",
                                              "analytic key",
                                              "parallel jobs",
                                              "variant plots",
                                              "output directory",
                                              "name"};

    Study
    read_study(const std::string &path, const std::string &base_override)
    {
      if (!fs::is_regular_file(path))
        throw InputError("study file '" + path +
                         "' does not exist or is not a file");
      const auto all = read_scene_file(path);
      Study      st;
      st.file      = path;
      st.directory = fs::path(path).parent_path().string();
      st.name      = fs::path(path).stem().string();
      ErrorList                          errors;
      std::map<std::string, std::string> values;
      std::map<std::string, std::string> origin;
      std::vector<std::string>           order;
      for (const auto &a : all)
        {
          const std::string top =
            a.subsections.empty() ? "" : a.subsections.front();
          if (a.subsections.size() == 1 && top == "study")
            {
              if (!study_keys.count(a.name))
                {
                  std::string allowed;
                  for (const auto &k : study_keys)
                    allowed += (allowed.empty() ? "" : ", ") + k;
                  errors.add(a.origin + ": unknown parameter 'study/" + a.name +
                             "'; allowed: " + allowed);
                }
              values[a.name] = a.value;
              origin[a.name] = a.origin;
            }
          else if (a.subsections.size() == 1 && top == "all variants")
            st.common.push_back(as_override(a));
          else if (a.subsections.size() == 1 && top.rfind("variant ", 0) == 0)
            {
              const std::string name = top.substr(8);
              auto              it =
                std::find_if(st.variants.begin(),
                             st.variants.end(),
                             [&](const Variant &v) { return v.name == name; });
              if (it == st.variants.end())
                {
                  st.variants.push_back({});
                  st.variants.back().name = name;
                  it                      = st.variants.end() - 1;
                }
              try
                {
                  it->overrides.push_back(as_override(a));
                }
              catch (const InputError &e)
                {
                  errors.add(a.origin + ": " + e.what());
                }
            }
          else
            errors.add(a.origin + ": '" + a.path() +
                       "' is outside the study's subsections; allowed: "
                       "'subsection study', 'subsection all variants', "
                       "'subsection variant NAME' (overrides as "
                       "'set sub/parameter = value')");
        }
      // empty variant subsections set nothing and are invisible to the
      // reader: the reference must still name a variant that sets something
      auto get = [&](const std::string &k, const std::string &fallback) {
        const auto it = values.find(k);
        return it == values.end() ? fallback : it->second;
      };
      const std::string base =
        base_override.empty() ? get("base scene", "") : base_override;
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
            errors.add(origin["base scene"] +
                       ": parameter 'study/base scene' = '" + base +
                       "': no such file (" + st.base_scene + ")");
        }
      if (st.variants.size() < 2)
        errors.add(path +
                   ": a study needs at least two variants ('subsection "
                   "variant NAME' with overrides); found " +
                   std::to_string(st.variants.size()));
      st.reference = get("reference", "");
      if (st.reference.empty())
        errors.add(path +
                   ": parameter 'study/reference' is missing (the name of "
                   "the most accurate variant)");
      else
        {
          const auto it = std::find_if(st.variants.begin(),
                                       st.variants.end(),
                                       [&](const Variant &v) {
                                         return v.name == st.reference;
                                       });
          if (it == st.variants.end())
            {
              std::string names;
              for (const auto &v : st.variants)
                names += (names.empty() ? "" : ", ") + v.name;
              errors.add(origin["reference"] +
                         ": parameter 'study/reference' = '" + st.reference +
                         "' is not a variant; variants: " + names);
            }
          else
            st.ref_index = it - st.variants.begin();
        }
      st.metric = get("metric", "auto");
      if (st.metric != "auto" && st.metric != "curve" &&
          st.metric != "scalars" && st.metric != "analytic")
        errors.add(origin["metric"] + ": parameter 'study/metric' = '" +
                   st.metric +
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
      {
        const std::string j   = get("parallel jobs", "1");
        char             *end = nullptr;
        const long        n   = std::strtol(j.c_str(), &end, 10);
        if (end == j.c_str() || *end != '\0' || n < 1 || n > 256)
          errors.add(origin["parallel jobs"] +
                     ": parameter 'study/parallel jobs' = '" + j +
                     "' is not allowed; allowed: an integer 1..256 (1 = one "
                     "variant at a time, timed)");
        else
          st.jobs = n;
      }
      {
        const std::string p = get("variant plots", "false");
        if (p != "true" && p != "false")
          errors.add(origin["variant plots"] +
                     ": parameter 'study/variant plots' = '" + p +
                     "' is not allowed; allowed: true, false");
        st.plots = p == "true";
      }
      std::set<std::string> folders;
      for (auto &v : st.variants)
        {
          v.folder = folder_name(v.name);
          if (!folders.insert(v.folder).second)
            errors.add(path + ": variant '" + v.name +
                       "' has the folder name '" + v.folder +
                       "' of another variant; rename it");
        }
      errors.throw_if_any();
      return st;
    }

    /// Reads every variant's scene as `rockfill run` would (bad overrides
    /// are bad input of the study) and settles the metric.
    void
    validate(Study &st)
    {
      const auto base = read_scene_file(st.base_scene);
      ErrorList  errors;
      for (const auto &v : st.variants)
        {
          auto a = base;
          a.insert(a.end(), st.common.begin(), st.common.end());
          a.insert(a.end(), v.overrides.begin(), v.overrides.end());
          try
            {
              const std::string type =
                assigned_value(a, "scene/type", scene_types().front());
              auto                     scene = create_scene(type);
              CommonParameters         common;
              dealii::ParameterHandler prm;
              common.declare(prm);
              scene->declare_parameters(prm);
              apply_assignments(prm, a);
              scene->parse_parameters(prm);
              st.base_type = type;
            }
          catch (const InputError &e)
            {
              for (const auto &l : e.lines())
                errors.add("variant '" + v.name + "': " + l);
            }
        }
      errors.throw_if_any();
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
      if (st.metric == "curve")
        {
          const bool box = type == "box";
          if (st.curve.strain_column.empty())
            st.curve.strain_column = box ? "top_wall_y_m" : "axial_strain";
          if (st.curve.stress_column.empty())
            st.curve.stress_column =
              box ? "top_wall_stress_Pa" : "top_stress_Pa";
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
      else if (st.metric == "scalars")
        {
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
      else // analytic
        {
          if (st.value_key.empty() || st.analytic_key.empty())
            errors.add(st.file +
                       ": metric analytic needs 'study/value key' and "
                       "'study/analytic key' (summary.json paths of the "
                       "computed value and of the analytic solution)");
          st.measure = "analytic";
        }
      errors.throw_if_any();
    }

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

    /// summary.json of a variant's folder (InputError-free: throws
    /// std::exception when missing or not JSON).
    Json
    read_summary(const fs::path &file)
    {
      std::ifstream in(file);
      if (!in)
        throw std::runtime_error("cannot read " + file.string());
      return Json::parse(in);
    }

    // ---- running the variants ---------------------------------------------
    struct Process
    {
      pid_t                                 pid = -1;
      std::size_t                           variant;
      std::chrono::steady_clock::time_point start;
    };

    pid_t
    spawn(const std::vector<std::string> &args, const std::string &log)
    {
      std::vector<char *> argv;
      for (const auto &a : args)
        argv.push_back(const_cast<char *>(a.c_str()));
      argv.push_back(nullptr);
      posix_spawn_file_actions_t fa;
      posix_spawn_file_actions_init(&fa);
      posix_spawn_file_actions_addopen(
        &fa, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      posix_spawn_file_actions_adddup2(&fa, 1, 2);
      pid_t     pid = -1;
      const int rc =
        posix_spawn(&pid, argv[0], &fa, nullptr, argv.data(), environ);
      posix_spawn_file_actions_destroy(&fa);
      if (rc != 0)
        throw std::runtime_error("cannot start " + args[0]);
      return pid;
    }

    /// Whether a variant's folder holds a finished run (summary.json status
    /// ok) that the same command wrote: `rockfill study --reuse` reads such
    /// a variant back instead of running it again.
    bool
    finished_by(const std::string &dir,
                const std::string &command_file,
                const std::string &command)
    {
      std::ifstream in(command_file);
      if (!in)
        return false;
      std::stringstream old;
      old << in.rdbuf();
      if (old.str() != command)
        return false;
      try
        {
          const Json t = read_summary(fs::path(dir) / "summary.json");
          return t.value("status", std::string()) == "ok";
        }
      catch (const std::exception &)
        {
          return false;
        }
    }

    void
    run_variants(Study             &st,
                 const std::string &exe,
                 const std::string &out_dir,
                 const bool         quiet,
                 const bool         reuse)
    {
      using Clock = std::chrono::steady_clock;
      std::vector<Process> running;
      std::size_t          next = 0, done = 0;
      const std::size_t    n      = st.variants.size();
      auto                 finish = [&](const Process &p, const int raw) {
        Variant &v = st.variants[p.variant];
        v.wall_clock =
          std::chrono::duration<double>(Clock::now() - p.start).count();
        v.exit_status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
        ++done;
        if (!quiet)
          std::cout << "rockfill study: [" << done << "/" << n << "] variant '"
                    << v.name << "': exit " << v.exit_status << ", "
                    << v.wall_clock << " s\n"
                    << std::flush;
      };
      while (done < n)
        {
          while (next < n && running.size() < st.jobs)
            {
              Variant          &v = st.variants[next];
              const std::string dir =
                (fs::path(out_dir) / "variants" / v.folder).string();
              // the variant's folder is rockfill run's own (it refuses a
              // folder with foreign files): the log and command go beside
              const fs::path logs = fs::path(out_dir) / "logs";
              fs::create_directories(logs);
              std::vector<std::string> args = {
                exe, "run", st.base_scene, "--output", dir, "--quiet"};
              // variants at once share the cores: one thread each (several
              // multithreaded runs on the same cores wait at every barrier)
              if (st.jobs > 1)
                {
                  args.push_back("--threads");
                  args.push_back("1");
                }
              auto add = [&](const Assignment &a) {
                args.push_back("--set");
                args.push_back(a.path() + "=" + a.value);
              };
              for (const auto &a : st.common)
                add(a);
              for (const auto &a : v.overrides)
                add(a);
              if (!st.plots)
                args.insert(args.end(), {"--set", "output/plots=false"});
              std::string command;
              for (const auto &a : args)
                command += "'" + a + "' ";
              command += "\n";
              const fs::path command_file = logs / (v.folder + ".command.txt");
              if (reuse && finished_by(dir, command_file.string(), command))
                {
                  // its figures (wall-clock from its own summary.json) are
                  // read back by compute_errors()
                  v.exit_status = 0;
                  v.reused      = true;
                  ++done;
                  ++next;
                  if (!quiet)
                    std::cout << "rockfill study: [" << done << "/" << n
                              << "] variant '" << v.name
                              << "': reused (finished by the same command)\n"
                              << std::flush;
                  continue;
                }
              {
                std::ofstream cmd(command_file);
                cmd << command;
              }
              running.push_back(
                {spawn(args, (logs / (v.folder + ".log")).string()),
                 next,
                 Clock::now()});
              ++next;
            }
          if (running.empty())
            continue; // every variant left was reused
          int         raw = 0;
          const pid_t pid = waitpid(-1, &raw, 0);
          if (pid < 0)
            throw std::runtime_error("waitpid failed");
          const auto it =
            std::find_if(running.begin(), running.end(), [&](const Process &p) {
              return p.pid == pid;
            });
          if (it == running.end())
            continue;
          finish(*it, raw);
          running.erase(it);
        }
    }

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
          try
            {
              summaries[k] = read_summary(folder(v) / "summary.json");
              const std::string status =
                summaries[k].value("status", std::string());
              v.ok        = status == "ok";
              v.reason    = summaries[k].contains("reason") &&
                             summaries[k]["reason"].is_string() ?
                              summaries[k]["reason"].get<std::string>() :
                              std::string();
              v.run_total = json_number(summaries[k], "timings_s/total");
              if (!v.ok && v.reason.empty())
                v.reason = "status '" + status + "'";
            }
          catch (const std::exception &e)
            {
              v.ok     = false;
              v.reason = "no readable summary.json (exit status " +
                         std::to_string(v.exit_status) + "; see logs/" +
                         v.folder + ".log)";
            }
        }
      const Variant &ref = st.variants[st.ref_index];
      for (std::size_t k = 0; k < st.variants.size(); ++k)
        {
          Variant &v = st.variants[k];
          if (!v.ok || (!ref.ok && st.metric != "analytic"))
            continue;
          try
            {
              if (st.metric == "curve")
                {
                  CurveError e;
                  curve_stress_error(
                    CsvData::read((folder(ref) / st.history_file).string()),
                    CsvData::read((folder(v) / st.history_file).string()),
                    st.curve,
                    e);
                  if (fs::exists(folder(ref) / st.stages_file))
                    curve_stage_error(
                      CsvData::read((folder(ref) / st.stages_file).string()),
                      CsvData::read((folder(v) / st.stages_file).string()),
                      st.curve,
                      e);
                  else
                    e.strain_l2 = e.strain_max = e.strain_max_abs =
                      std::nan("");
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
              else if (st.metric == "scalars")
                {
                  double worst = 0.0;
                  for (const auto &key : st.scalars)
                    {
                      const double d =
                        relative_difference(json_number(summaries[k], key),
                                            json_number(summaries[st.ref_index],
                                                        key));
                      v.errors[key]            = d;
                      v.errors[key + " value"] = json_number(summaries[k], key);
                      worst = std::isnan(d) ? d : std::max(worst, d);
                    }
                  v.error = st.measure == "max" ? worst : v.errors[st.measure];
                }
              else
                {
                  v.error =
                    relative_difference(json_number(summaries[k], st.value_key),
                                        json_number(summaries[k],
                                                    st.analytic_key));
                  v.errors["analytic"] = v.error;
                }
            }
          catch (const std::exception &e)
            {
              v.reason = std::string("error not computed: ") + e.what();
            }
        }
    }

    void
    write_outputs(Study             &st,
                  OutputFolder      &folder,
                  const bool         timed,
                  const std::string &command,
                  const std::string &exe)
    {
      const std::size_t   n = st.variants.size();
      std::vector<double> t(n), e(n);
      for (std::size_t k = 0; k < n; ++k)
        {
          t[k] = st.variants[k].run_total;
          e[k] = st.variants[k].error;
        }
      const auto front = pareto_front(t, e);
      // the error measures, in the order of the first variant that has them
      std::vector<std::string> measures;
      for (const auto &v : st.variants)
        for (const auto &[m, x] : v.errors)
          if (std::find(measures.begin(), measures.end(), m) == measures.end())
            measures.push_back(m);
      auto column = [](std::string m) {
        for (auto &c : m)
          c =
            std::isalnum(static_cast<unsigned char>(c)) ? std::tolower(c) : '_';
        return "error_" + m;
      };
      folder.write("study.csv", [&](std::ostream &o) {
        o.precision(10);
        o << "variant,status,reference,wall_clock_s,process_wall_clock_s,error";
        for (const auto &m : measures)
          o << "," << column(m);
        o << ",pareto\n";
        for (std::size_t k = 0; k < n; ++k)
          {
            const auto &v = st.variants[k];
            o << csv_text(v.name) << "," << (v.ok ? "ok" : "failed") << ","
              << (k == st.ref_index) << "," << v.run_total << ","
              << v.wall_clock << "," << v.error;
            for (const auto &m : measures)
              {
                const auto it = v.errors.find(m);
                o << "," << (it == v.errors.end() ? std::nan("") : it->second);
              }
            o << "," << int(front[k]) << "\n";
          }
      });
      // the plot's data: error > 0 only (log axes); the front in time order
      std::vector<std::size_t> order(n);
      for (std::size_t k = 0; k < n; ++k)
        order[k] = k;
      std::sort(order.begin(), order.end(), [&](auto a, auto b) {
        return t[a] < t[b];
      });
      folder.write("study_plot.csv", [&](std::ostream &o) {
        o.precision(10);
        o << "wall_clock_s,error,pareto\n";
        for (const auto k : order)
          if (std::isfinite(t[k]) && std::isfinite(e[k]) && e[k] > 0)
            o << t[k] << "," << e[k] << "," << int(front[k]) << "\n";
      });

      Json j             = Json::object();
      j["program"]       = ("rockfill study");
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
         "start-up of the rockfill process");
      j["timing"] =
        (timed ? "variants run one at a time: wall-clocks comparable" :
                 "variants run " + std::to_string(st.jobs) +
                   " at a time: wall-clocks NOT comparable (untimed)");
      JsonNode doc = JsonNode(j)["metric_definition"];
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
      JsonNode vs = JsonNode(j)["variants"];
      vs.assign(Json::array());
      for (std::size_t k = 0; k < n; ++k)
        {
          const auto &v   = st.variants[k];
          Json        vj  = Json::object();
          vj["name"]      = (v.name);
          vj["folder"]    = ("variants/" + v.folder);
          vj["overrides"] = Json::object();
          for (const auto &a : v.overrides)
            vj["overrides"][a.path()] = a.value;
          vj["status"] = (v.ok ? "ok" : "failed");
          if (!v.reason.empty())
            vj["reason"] = (v.reason);
          vj["exit_status"]          = (v.exit_status);
          vj["wall_clock_s"]         = (v.run_total);
          vj["process_wall_clock_s"] = (v.wall_clock);
          vj["reused"]               = (v.reused);
          vj["error"]                = (v.error);
          vj["errors"]               = Json::object();
          for (const auto &[m, x] : v.errors)
            vj["errors"][m] = x;
          vj["pareto"] = (bool(front[k]));
          vs.push(vj);
        }
      folder.write("study.json",
                   [&](std::ostream &o) { o << j.dump(2) << "\n"; });

      // log-log plot, the Pareto front joined, the reference as a line
      std::ostringstream g;
      g << "set grid\nset logscale xy\nset key outside right top\n"
        << "set title 'Study " << st.name << ": error (" << st.measure
        << ") against wall-clock" << (timed ? "" : " (untimed: parallel runs)")
        << "'\n"
        << "set xlabel 'wall-clock (s)'\nset ylabel 'error against reference ("
        << st.measure << ")'\n";
      if (std::isfinite(t[st.ref_index]))
        g << "set arrow from " << t[st.ref_index] << ", graph 0 to "
          << t[st.ref_index] << ", graph 1 nohead dt 2 lc rgb 'gray40'\n"
          << "set label 'reference " << st.reference << " (error 0)' at "
          << t[st.ref_index] << ", graph 0.95 right offset -0.5,0\n";
      for (std::size_t k = 0; k < n; ++k)
        if (std::isfinite(t[k]) && std::isfinite(e[k]) && e[k] > 0)
          g << "set label " << Json(st.variants[k].name).dump() << " at "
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

  int
  run_study(const StudyOptions &o)
  {
    {
      const std::string      &file = o.file, &output = o.output;
      std::vector<Assignment> sets;
      for (const auto &text : o.sets)
        sets.push_back(parse_override(text));
      const bool         quiet = o.quiet, reuse = o.reuse;
      const long         jobs = o.jobs;
      const std::string &base = o.base;
      Study              st   = read_study(file, base);
      // --set: after the study's own 'all variants' overrides
      st.common.insert(st.common.end(), sets.begin(), sets.end());
      validate(st);
      if (jobs > 0)
        st.jobs = jobs;
      const bool  timed = st.jobs == 1;
      std::string out_dir =
        !output.empty()    ? output :
        !st.output.empty() ? st.output :
                             (fs::path("results") / st.name).string();
      const std::string &exe = o.executable;

      // --- from here on, things are written ------------------------------
      std::unique_ptr<OutputFolder> folder;
      try
        {
          folder = std::make_unique<OutputFolder>(out_dir);
        }
      catch (const std::exception &e)
        {
          throw InputError(std::string("--output/study/output directory: ") +
                           e.what());
        }
      out_dir = folder->path();
      if (!quiet)
        std::cout
          << "rockfill study: " << st.variants.size() << " variants of "
          << st.base_scene << " (" << st.base_type << "), reference '"
          << st.reference << "', metric " << st.metric << " (" << st.measure
          << ")\nrockfill study: "
          << (timed ? "variants run one at a time, so that their wall-clocks "
                      "are comparable" :
                      "variants run " + std::to_string(st.jobs) +
                        " at a time: wall-clocks are NOT comparable (untimed)")
          << "\n"
          << std::flush;
      run_variants(st, exe, out_dir, quiet, reuse);
      compute_errors(st, out_dir);
      write_outputs(st, *folder, timed, o.command_line, exe);

      bool all_ok = true;
      std::cout << "rockfill study: "
                << (timed ? "timed" : "untimed (parallel)")
                << " results (error = " << st.measure << " against '"
                << st.reference << "'):\n";
      std::printf("  %-24s %-7s %12s %12s %s\n",
                  "variant",
                  "status",
                  "wall_clock_s",
                  "error",
                  "pareto");
      const auto front = [&] {
        std::vector<double> t, e;
        for (const auto &v : st.variants)
          {
            t.push_back(v.run_total);
            e.push_back(v.error);
          }
        return pareto_front(t, e);
      }();
      for (std::size_t k = 0; k < st.variants.size(); ++k)
        {
          const auto &v = st.variants[k];
          all_ok        = all_ok && v.ok;
          std::printf("  %-24s %-7s %12.4g %12.4g %s%s\n",
                      v.name.c_str(),
                      v.ok ? "ok" : "failed",
                      v.run_total,
                      v.error,
                      front[k] ? "*" : "",
                      k == st.ref_index ? " (reference)" : "");
          if (!v.ok)
            std::printf("      reason: %s\n", v.reason.c_str());
        }
      std::fflush(stdout);
      std::cout << "rockfill study: results in " << out_dir
                << "/: study.csv study.json error_vs_time.png variants/\n";
      return all_ok ? 0 : 1;
    }
  }
} // namespace rockfill::cases
