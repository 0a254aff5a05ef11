// What every scene has: its file's folder, and the parameters `scene` and
// `output`.
#include <cases/scenes/scene.h>

#include <cases/input/parameter_binding.h>
#include <cases/scenes/registry.h>

#include <filesystem>

namespace rockfill::cases
{
  std::string
  SceneInfo::resolve(const std::string &path) const
  {
    const std::filesystem::path p(path);
    if (p.is_absolute() || directory.empty())
      return p.string();
    return (std::filesystem::path(directory) / p).lexically_normal().string();
  }

  void
  CommonParameters::declare(dealii::ParameterHandler &prm)
  {
    namespace Patterns = dealii::Patterns;
    std::string types;
    for (const auto &t : scene_types())
      types += (types.empty() ? "" : "|") + t;
    type = scene_types().front();
    prm.enter_subsection("scene");
    bind_parameter(
      prm,
      "type",
      type,
      "What the scene is: box = disks (or grains) settling in a box and "
      "compressed by the top wall; crushing = one single-particle crushing "
      "test between rigid platens; crushing campaign = size classes of "
      "tests and their Weibull statistics; oedometer = a specimen of "
      "grains loaded in a rigid cell; oedometer coupled = the same in a "
      "cell of deformable FE bodies",
      Patterns::Selection(types));
    bind_parameter(
      prm,
      "name",
      name,
      "Name of the run; the default output folder is results/<name>. "
      "Empty = the scene file's name",
      Patterns::Anything());
    bind_parameter(
      prm,
      "seed",
      seed,
      "Seed of every random choice of the scene (same seed, same run)",
      Patterns::Integer(0));
    prm.leave_subsection();
    prm.enter_subsection("output");
    bind_parameter(
      prm,
      "directory",
      directory,
      "Output folder; empty = results/<scene name> (the --output option "
      "overrides it)",
      Patterns::Anything());
    bind_parameter(
      prm, "plots", plots, "Write PNG plots (needs gnuplot)", Patterns::Bool());
    bind_parameter(prm,
                   "progress",
                   progress,
                   "Show a progress line on stderr while running",
                   Patterns::Bool());
    prm.leave_subsection();
  }
} // namespace rockfill::cases
