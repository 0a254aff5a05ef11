// What the time loops of a run need from the run itself: whether to show
// progress lines and the run's checkpoints. It travels as an argument
// (from the RunContext), never through global state.
#pragma once

namespace rockfill::cases
{
  class Checkpointing;

  struct StageControl
  {
    bool           progress    = true;    ///< show progress lines
    Checkpointing *checkpoints = nullptr; ///< the run's checkpoints, or none
  };
} // namespace rockfill::cases
