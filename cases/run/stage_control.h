// What the time loops of a run need from the run itself: whether to show
// progress lines, the run's checkpoints and where its warnings go. It
// travels as an argument (from the RunContext), never through global state.
#pragma once

#include <functional>
#include <string>

namespace rockfill::cases
{
  class Checkpointing;

  struct StageControl
  {
    bool           progress    = true;    ///< show progress lines
    Checkpointing *checkpoints = nullptr; ///< the run's checkpoints, or none
    /// a warning for summary.json (empty: the stage runs before the run's
    /// summary exists, e.g. while a scene is prepared)
    std::function<void(const std::string &)> warn;
  };
} // namespace rockfill::cases
