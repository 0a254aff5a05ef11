// A scene file read, its scene type created and its parameters declared
// and set: what `run`, `resume` and `print-parameters` start from.
#pragma once

#include <cases/input/scene_file.h>
#include <cases/scenes/scene.h>

#include <deal.II/base/parameter_handler.h>

#include <memory>
#include <string>
#include <vector>

namespace rockfill::cases
{
  /// The parameters of a scene: read, declared for its type, applied.
  struct LoadedScene
  {
    std::unique_ptr<Scene>   scene;
    CommonParameters         common; ///< outlives prm (bound to it)
    dealii::ParameterHandler prm;
    std::string              type;
    std::vector<Assignment>  assignments; ///< scene file, then --set

    /// Reads `scene_file` (empty: none) and the --set overrides, creates the
    /// scene of its type, declares and sets its parameters. InputError
    /// naming every problem.
    void
    load(const std::string &scene_file, const std::vector<std::string> &sets);

    /// The same from assignments (a checkpoint's, a study variant's); a
    /// grains/material file among them is read relative to `directory`
    /// (the scene file's folder) unless they hold its properties already.
    void
    load(const std::string      &type,
         std::vector<Assignment> assignments,
         const std::string      &directory = "");
  };
} // namespace rockfill::cases
