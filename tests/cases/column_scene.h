// The column scene of the study and plot tests: five 10 mm disks in a
// column pressed by the top wall at constant speed (no chaos; a run takes a
// second).
#pragma once

#include <string>

namespace rockfill::testing
{
  const std::string column_packing =
    "# x y r: five 10 mm disks in a column\n"
    "0.00525 0.0055 0.005\n0.00525 0.0160 0.005\n"
    "0.00525 0.0265 0.005\n0.00525 0.0370 0.005\n"
    "0.00525 0.0475 0.005\n";

  /// Five disks in a column pressed by the top wall at constant speed:
  /// no chaos, so the stress at a wall position converges with dt.
  const std::string column_scene = R"(
subsection scene
  set type = box
end
subsection contact
  set normal stiffness = 1e6
  set shear stiffness  = 1e6
  set friction         = 0.0
end
subsection walls
  set normal stiffness = 1e6
  set shear stiffness  = 1e6
  set friction         = 0.0
end
subsection integration
  set local damping = 0.3
end
subsection box
  set width  = 0.0105
  set height = 0.055
end
subsection packing
  set source = file
  set file   = column.txt
end
subsection settle
  set max duration               = 0.1
  set unbalanced ratio tolerance = 0
  set lower top wall             = false
end
subsection compression
  set mode         = velocity
  set velocity     = 0.05
  set max duration = 0.2
end
subsection output
  set plots    = false
  set progress = false
end
)";
} // namespace rockfill::testing
