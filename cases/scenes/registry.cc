// The scene types: one registration line each. A new scene type is a
// folder under cases/scenes/ and its line here.
#include <cases/scenes/registry.h>

#include <cases/input/input_error.h>
#include <cases/input/parameter_binding.h>
#include <cases/scenes/box/box_scene.h>
#include <cases/scenes/crushing/crushing_campaign.h>
#include <cases/scenes/crushing/crushing_scene.h>
#include <cases/scenes/oedometer/oedometer_scene.h>
#include <cases/scenes/oedometer/rigid_cell.h>
#ifdef ROCKFILL_WITH_COUPLING
#include <cases/scenes/oedometer/fe_cell.h>
#endif

#include <functional>
#include <utility>

namespace rockfill::cases
{
  namespace
  {
    template <class S>
    std::unique_ptr<Scene>
    make()
    {
      return std::make_unique<S>();
    }

    /// the oedometer scene with a cell of type C
    template <class C>
    std::unique_ptr<Scene>
    make_oedometer()
    {
      return std::make_unique<OedometerScene>(std::make_unique<C>());
    }

    /// `scene/type` -> the scene, in the order of the selection (the first
    /// is the default).
    const std::vector<std::pair<std::string, std::unique_ptr<Scene> (*)()>> &
    registry()
    {
      static const std::vector<
        std::pair<std::string, std::unique_ptr<Scene> (*)()>>
        r = {
          {"box", make<BoxScene>},
          {"crushing", make<CrushingScene>},
          {"crushing campaign", make<CrushingCampaignScene>},
          {"oedometer", make_oedometer<RigidCell>},
#ifdef ROCKFILL_WITH_COUPLING
          {"oedometer coupled", make_oedometer<FeCell>},
#endif
        };
      return r;
    }
  } // namespace

  std::vector<std::string>
  scene_types()
  {
    std::vector<std::string> t;
    for (const auto &e : registry())
      t.push_back(e.first);
    return t;
  }

  std::unique_ptr<Scene>
  create_scene(const std::string &type)
  {
    for (const auto &e : registry())
      if (e.first == type)
        return e.second();
    std::string allowed;
    for (const auto &t : scene_types())
      allowed += (allowed.empty() ? "" : "|") + t;
    throw InputError("parameter 'scene/type' = '" + type +
                     "' is not a scene type" +
#ifndef ROCKFILL_WITH_COUPLING
                     (type == "oedometer coupled" ?
                        std::string(" of this build (configured with "
                                    "-DROCKFILL_WITH_COUPLING=OFF)") :
                        std::string()) +
#endif
                     "; allowed: " + allowed);
  }

  /// `scene/type` selects one of the registered types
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
      "Name of the run; the default output folder is results/<name>: "
      "1 to 100 ASCII letters, digits, '-', '_' and '.', not starting "
      "with '.'. Empty = the scene file's name",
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
