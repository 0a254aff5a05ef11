// Callbacks a caller of the commands can inject into a run (the tests'
// stop points); a production run has none.
#pragma once

#include <functional>
#include <string>

namespace rockfill::cases
{
  /**
   * @brief What a run calls at its resumable points; every member may be
   * empty (the default: no hook).
   *
   * - `after_poll(n, held)`: after the n-th poll of the time loops of a run
   *   with checkpoints (n counts from 1; `held`: the stage's first control
   *   flag is set, for servo and hold the platens are held);
   * - `before_rename(name)`: an output file `name` is complete under its
   *   temporary name and about to be renamed into place.
   * The tests raise SIGTERM from them to stop a run at an exact point
   * (tests/cases/run/stop_trigger_driver.cc).
   */
  struct RunHooks
  {
    std::function<void(unsigned long n, bool held)> after_poll;
    std::function<void(const std::string &name)>    before_rename;
  };
} // namespace rockfill::cases
