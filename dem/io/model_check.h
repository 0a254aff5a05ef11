// The consistency of a restored DEM model as a whole: a checkpoint whose
// frame and archive are intact can still describe an impossible model (a
// member of a body that does not exist, a bond to member 10^9, a NaN
// position); such a model would crash or silently compute nonsense, so it
// is refused before it is used.
#pragma once

#include <dem/solver/simulation.h>

namespace rockfill::dem
{
  /**
   * @brief Throws CheckpointError (dem/io/checkpoint_frame.h) listing every
   * impossibility found in `sim` (at most a few lines): array sizes that do
   * not agree, member/body/partner/bond/wall indices out of range, positions,
   * velocities, forces and histories that are not finite, radii, masses and
   * inertias that are not positive, an unknown wall motion or bond state.
   */
  void
  check_model(const Simulation<2> &sim);
} // namespace rockfill::dem
