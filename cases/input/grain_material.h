// A grain material file: the properties of crushable grains (member and
// clump sizes, bond stiffness, bond strengths and their distribution)
// that the crushing calibration writes and the crushing and oedometer
// scenes read, so that the oedometer's grains are the calibrated ones.
#pragma once

#include <cases/input/grain_parameters.h>
#include <cases/input/scene_file.h>

#include <ostream>
#include <string>
#include <vector>

namespace rockfill::cases
{
  /// The parameters of subsection `grains` a material file holds: the
  /// required ones, then the optional ones.
  const std::vector<std::string> &
  grain_material_keys();

  /**
   * @brief Reads a material file: `subsection grains` with the material's
   * properties only (grain_material_keys()), each one required but
   * `strength spread` with strength distribution = constant and the clump
   * size tolerance and measure. The material is checked as a scene's
   * grains are (a member ratio that leaves one member per grain, a
   * strength distribution without its spread, a clump size ratio of 0).
   * Missing, unreadable or malformed: InputError naming the file, every
   * problem at once.
   */
  std::vector<Assignment>
  read_grain_material(const std::string &path);

  /**
   * @brief If the assignments set `grains/material file`, adds the
   * material's properties to them (its path relative to `directory`, the
   * scene file's folder). A property the scene sets itself as well is
   * refused (InputError naming both): one material, no silent mix.
   * Assignments that already hold the material's (a checkpoint's) are left
   * as they are.
   */
  void
  expand_grain_material(std::vector<Assignment> &assignments,
                        const std::string       &directory);

  /// Writes `grains` as a material file (subsection grains), after
  /// `header` (comment lines: what it was calibrated on).
  void
  write_grain_material(std::ostream               &out,
                       const GrainSceneParameters &grains,
                       const std::string          &header);
} // namespace rockfill::cases
