// Loading a scene: its file, its type, its parameters.
#include <cases/app/loaded_scene.h>

#include <cases/input/grain_material.h>
#include <cases/input/input_error.h>
#include <cases/scenes/registry.h>

#include <filesystem>

namespace rockfill::cases
{
  void
  LoadedScene::load(const std::string              &scene_file,
                    const std::vector<std::string> &sets)
  {
    std::vector<Assignment> a;
    if (!scene_file.empty())
      {
        // read_scene_file names a missing file, a FIFO, a device
        a = read_scene_file(scene_file);
      }
    for (const auto &text : sets)
      a.push_back(parse_override(text));
    // the type first: the order of evaluation of arguments is unspecified
    const std::string t =
      assigned_value(a, "scene/type", scene_types().front());
    load(t,
         std::move(a),
         std::filesystem::path(scene_file).parent_path().string());
  }

  void
  LoadedScene::load(const std::string      &scene_type,
                    std::vector<Assignment> a,
                    const std::string      &directory)
  {
    expand_grain_material(a, directory);
    type  = scene_type;
    scene = create_scene(type);
    common.declare(prm);
    scene->declare_parameters(prm);
    apply_assignments(prm, a);
    assignments = std::move(a);
  }
} // namespace rockfill::cases
