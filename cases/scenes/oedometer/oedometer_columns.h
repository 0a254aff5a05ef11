// The common columns of the oedometer's history.csv and stages.csv, by
// name (a cell's extra columns follow them).
#pragma once

#include <string>
#include <vector>

namespace rockfill::cases::oedometer_columns
{
  enum Column : unsigned
  {
    time = 0,
    stage,
    target_stress,
    top_stress,
    bottom_stress,
    axial_strain,
    void_ratio,
    void_ratio_members,
    lateral_stress,
    K0,
    broken_bonds_percent,
    n_fragments,
    coordination_number,
    unbalanced_ratio,
    kinetic_energy
  };

  /// the column names (with their units), in the order of Column
  inline const std::vector<std::string> &
  names()
  {
    static const std::vector<std::string> n = {"time_s",
                                               "stage",
                                               "target_stress_Pa",
                                               "top_stress_Pa",
                                               "bottom_stress_Pa",
                                               "axial_strain",
                                               "void_ratio",
                                               "void_ratio_members",
                                               "lateral_stress_Pa",
                                               "K0",
                                               "broken_bonds_percent",
                                               "n_fragments",
                                               "coordination_number",
                                               "unbalanced_ratio",
                                               "kinetic_energy_J"};
    return n;
  }
} // namespace rockfill::cases::oedometer_columns
