// The small oedometer shortened for the checkpoint tests (test_resume.cc,
// test_checkpoint_damage.cc).
#pragma once

#include <string>

namespace rockfill::testing
{
  /// The `rockfill run` arguments of the small oedometer shortened: 14
  /// grains, three stages, no plots, short preparation stages and loading
  /// stages of at most 0.01 s, a fast servo (0.5 m/s) that reaches the
  /// targets and holds the platens (about 4 s wall clock; equilibrium is
  /// not the point here), writing into folder `out`.
  inline std::string
  small_oedometer(const std::string &out)
  {
    return "run '" + std::string(ROCKFILL_SOURCE_DIR) +
           "/cases/oedometer_small.prm' --output '" + out +
           "' --set 'specimen/number of grains=14' --set specimen/width=0.11"
           " --set specimen/height=0.1 --set 'loading/stresses=1e5, 3e5, 1e5'"
           " --set 'loading/chain stresses=1e5, 3e5' --set "
           "output/progress=false --set output/plots=false"
           " --set 'specimen/expansion duration=0.01'"
           " --set 'specimen/max duration=0.01' --set 'loading/max stage "
           "duration=0.01' --set 'loading/max speed=0.5'";
  }
} // namespace rockfill::testing
