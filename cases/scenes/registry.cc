// The scene types: one registration line each. A new scene type is a
// folder under cases/scenes/ and its line here.
#include <cases/scenes/registry.h>

#include <cases/input/input_error.h>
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
} // namespace rockfill::cases
