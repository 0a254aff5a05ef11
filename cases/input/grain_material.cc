// Grain material files: reading (checked as a scene's grains are),
// expanding into a scene's assignments, writing.
#include <cases/input/grain_material.h>

#include <cases/input/input_error.h>
#include <cases/input/parameter_binding.h>

#include <algorithm>
#include <filesystem>
#include <set>

namespace rockfill::cases
{
  namespace
  {
    const std::vector<std::string> required_keys = {"member radius ratio",
                                                    "clump size ratio",
                                                    "bond radius multiplier",
                                                    "bond stiffness unit",
                                                    "bond normal stiffness",
                                                    "bond shear stiffness",
                                                    "bond tensile strength",
                                                    "bond shear strength",
                                                    "strength distribution",
                                                    "strength spread"};
    const std::vector<std::string> optional_keys = {"clump size measure"};

    /// Parameters of a scene that a material replaces besides its own
    /// keys: the absolute clump size and the crushing scenes' own relative
    /// clump size (the material's clump size ratio sets them).
    const std::vector<std::string> replaced_paths = {
      "grains/clump size",
      "crushing/clump size mode",
      "crushing/clump size ratio"};

    bool
    is_material_key(const std::string &key)
    {
      const auto &k = grain_material_keys();
      return std::find(k.begin(), k.end(), key) != k.end();
    }

    /// every line of `e` after `prefix`
    InputError
    prefixed(const std::string &prefix, const InputError &e)
    {
      std::vector<std::string> lines;
      for (const auto &line : e.lines())
        lines.push_back(prefix + line);
      return InputError(lines);
    }

    /// the material's own checks, as a scene checks its grains
    void
    check_material(const std::string             &path,
                   const std::vector<Assignment> &a,
                   ErrorList                     &errors)
    {
      dealii::ParameterHandler prm;
      GrainSceneParameters     g;
      g.declare(prm);
      errors.collect([&] {
        apply_assignments(prm, a);
        g.check(true);
      });
      if (g.clump_size_ratio <= 0.0)
        errors.add(path + ": grains/clump size ratio must be > 0 (a material's "
                          "clumps scale with its grains)");
    }
  } // namespace

  const std::vector<std::string> &
  grain_material_keys()
  {
    static const std::vector<std::string> keys = [] {
      auto k = required_keys;
      k.insert(k.end(), optional_keys.begin(), optional_keys.end());
      return k;
    }();
    return keys;
  }

  std::vector<Assignment>
  read_grain_material(const std::string &path)
  {
    std::vector<Assignment> a;
    try
      {
        a = read_scene_file(path);
      }
    catch (const InputError &e)
      {
        throw prefixed("grains/material file: ", e);
      }
    ErrorList             errors;
    std::set<std::string> seen;
    std::string           distribution = "constant";
    for (const auto &x : a)
      if (x.subsections != std::vector<std::string>{"grains"} ||
          !is_material_key(x.name))
        errors.add(x.origin + ": '" + x.path() +
                   "' is not a property of a grain material (a material "
                   "file holds subsection grains with: member radius ratio, "
                   "clump size ratio, bond radius multiplier, the bond "
                   "stiffness and strengths, strength distribution and "
                   "spread, clump size measure)");
      else
        {
          seen.insert(x.name);
          if (x.name == "strength distribution")
            distribution = x.value;
        }
    for (const auto &k : required_keys)
      if (seen.count(k) == 0 &&
          !(k == "strength spread" && distribution == "constant"))
        errors.add(
          path + ": grains/" + k +
          " is missing (a material names every property" +
          (k == "strength spread" ?
             "; strength distribution = " + distribution + " needs its spread" :
             std::string()) +
          ")");
    if (errors.empty())
      check_material(path, a, errors);
    try
      {
        errors.throw_if_any();
      }
    catch (const InputError &e)
      {
        throw prefixed("grains/material file: ", e);
      }
    return a;
  }

  void
  expand_grain_material(std::vector<Assignment> &a,
                        const std::string       &directory)
  {
    const std::string file = assigned_value(a, "grains/material file", "");
    if (file.empty())
      return;
    const auto path =
      std::filesystem::path(file).is_absolute() || directory.empty() ?
        std::filesystem::path(file) :
        std::filesystem::path(directory) / file;
    const std::string origin = path.string() + ":";
    for (const auto &x : a)
      if (x.origin.rfind(origin, 0) == 0)
        return; // already expanded (a checkpoint's assignments)
    const auto material = read_grain_material(path.string());
    ErrorList  errors;
    for (const auto &x : a)
      {
        const bool own = x.subsections == std::vector<std::string>{"grains"} &&
                         is_material_key(x.name);
        if (own ||
            std::find(replaced_paths.begin(), replaced_paths.end(), x.path()) !=
              replaced_paths.end())
          errors.add(
            x.origin + ": parameter '" + x.path() +
            "' is set by the material (grains/material file = " + file +
            "); remove it here, or change the material file: "
            "the grains are one calibrated material");
      }
    errors.throw_if_any();
    a.insert(a.end(), material.begin(), material.end());
  }

  void
  write_grain_material(std::ostream               &out,
                       const GrainSceneParameters &g,
                       const std::string          &header)
  {
    const auto set = [&](const std::string &key, const std::string &value) {
      out << "  set " << key << " = " << value << "\n";
    };
    out << header << "subsection grains\n";
    set("member radius ratio", default_text(g.builder.member_ratio));
    set("clump size ratio", default_text(g.clump_size_ratio));
    set("clump size measure", g.size_measure);
    set("bond radius multiplier", default_text(g.radius_multiplier));
    set("bond stiffness unit", g.stiffness_unit);
    set("bond normal stiffness", default_text(g.normal_stiffness));
    set("bond shear stiffness", default_text(g.shear_stiffness));
    set("bond tensile strength", default_text(g.tensile_strength));
    set("bond shear strength", default_text(g.shear_strength));
    set("strength distribution", g.distribution);
    set("strength spread", default_text(g.spread));
    out << "end\n";
  }
} // namespace rockfill::cases
