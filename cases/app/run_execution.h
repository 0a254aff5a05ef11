// Running a prepared scene into its output folder: summary.json before and
// after, the run's status and exit status, its resources and files. Shared
// by `run` and `resume`.
#pragma once

#include <cases/app/loaded_scene.h>
#include <cases/io/json.h>
#include <cases/io/output_folder.h>
#include <cases/run/checkpointing.h>
#include <cases/scenes/scene.h>

#include <chrono>

namespace rockfill::cases
{
  /**
   * @brief Runs `s` (prepared) into `folder`; `summary` is the whole
   * summary.json document (written now, at every checkpoint and at the
   * end), `checkpoints` the run's checkpoints or null. Returns the exit
   * status: 0 ok, 1 failed (summary.json says why), 128 + the signal when
   * SIGINT or SIGTERM stopped it.
   */
  /// When a run started: the wall-clock, and the CPU time (user + system,
  /// all threads) the process had used by then.
  struct RunStart
  {
    std::chrono::steady_clock::time_point wall;
    double                                cpu_s = 0.0;
    static RunStart
    now();
  };

  int
  execute_run(LoadedScene     &s,
              const SceneInfo &info,
              OutputFolder    &folder,
              Json            &summary,
              Checkpointing   *checkpoints,
              const RunStart  &start,
              double           prepare_s);
} // namespace rockfill::cases
