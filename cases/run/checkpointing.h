// Checkpoints of a whole run (`--checkpoint-every`, SIGINT/SIGTERM,
// `rockfill resume`): when they are written, what a file holds, and how a
// resumed run re-enters the stage it was in.
#pragma once

#include <cases/input/scene_file.h>
#include <cases/io/json.h>
#include <cases/run/run_hooks.h>

#include <dem/solver/simulation.h>

#include <chrono>
#include <functional>
#include <iosfwd>
#include <string>
#include <vector>

namespace rockfill::cases
{
  /**
   * @brief Where a run stood in a stage (run_stage()) when a checkpoint
   * was written: the stage's name, its steps so far, its start time, the
   * flags of its control (servo and hold: held or not) and the complete
   * DEM model that the stage steps.
   */
  struct StageCursor
  {
    bool              in_stage = false;
    std::string       name;
    unsigned long     steps      = 0;
    double            start_time = 0.0; ///< simulated s
    std::vector<char> flags;
    std::string       sim; ///< dem::save_checkpoint() of the stage's model
  };

  /// What `rockfill resume` needs to rebuild the scene (CLI-level state).
  struct RunRecord
  {
    std::string             scene_type, scene_file, scene_directory, scene_name;
    unsigned long           seed     = 1;
    bool                    plots    = true;
    bool                    progress = true;
    double                  every_s  = 0.0;
    std::vector<Assignment> assignments; ///< scene file and --set, in order
    unsigned                n_resumes = 0;
  };

  /**
   * @brief The checkpoints of one run.
   *
   * A scene that supports them sets `writer` while it is at a point it can
   * resume from, and clears it elsewhere. The time loops (run_stage())
   * call poll() after every step: a stop signal then writes a checkpoint
   * (if a writer is set) and throws StopRequested; without a writer the
   * stop waits for the next point with one (scenes with checkpoints) or is
   * thrown at once (scenes without). Every `every_s` wall-clock seconds a
   * checkpoint is written too. Files go to PATH.tmp and are renamed.
   *
   * File: a text line "rockfill-run-checkpoint VERSION length=N
   * crc32=X", then N bytes: one Boost binary archive of the RunRecord, the
   * summary.json tree, the stage cursor and the scene's own state
   * (scene_state()). The length and CRC-32 are checked before the archive
   * is decoded (dem/io/checkpoint_frame.h).
   *
   * `hooks` (empty in production) are called at every poll: the tests'
   * stop points (cases/run/run_hooks.h).
   */
  class Checkpointing
  {
  public:
    /// `path`: the checkpoint file (DIR/checkpoint.bin).
    Checkpointing(std::string path, RunRecord record, Json &summary);

    /// Writes the scene's state now (set by a scene that supports
    /// checkpoints; empty: not at a resumable point).
    std::function<void(std::ostream &)> writer;
    /// The scene supports checkpoints (a stop then waits for a writer).
    bool supported = false;
    /// Called after each checkpoint (the CLI updates summary.json).
    std::function<void()> on_written;
    /// Injected callbacks (the tests' stop points; empty in production).
    RunHooks hooks;

    RunRecord &
    record()
    {
      return record_;
    }
    const std::string &
    path() const
    {
      return path_;
    }
    unsigned long
    n_written() const
    {
      return n_written_;
    }

    // ---- a resumed run ----------------------------------------------------
    /**
     * @brief Reads a checkpoint file: the RunRecord and summary tree are
     * returned, the cursor and scene state kept for the resumed scene.
     * Throws InputError naming the file for a missing file, one that is
     * not a regular file (a FIFO), a foreign one, another layout version,
     * a wrong length or CRC-32, an archive that does not decode, or parts
     * that are impossible (the stage's model is decoded and checked as a
     * whole, dem::check_model()). Nothing is restored before all passed.
     */
    static void
    read(const std::string &path,
         RunRecord         &record,
         Json              &summary,
         StageCursor       &cursor,
         std::string       &scene_state);

    /// Makes this run a resumed one (from read()'s cursor and state).
    void
    set_resume(StageCursor cursor, std::string scene_state);

    /// True while the scene still has to restore its state.
    bool
    resuming() const
    {
      return resuming_;
    }
    /// The scene's state of the checkpoint (a scene reads it once).
    const std::string &
    scene_state() const
    {
      return scene_state_;
    }
    /// The scene has restored its state; the stage cursor, if any, waits
    /// for its stage.
    void
    scene_restored()
    {
      resuming_ = false;
    }

    // ---- called by run_stage() ----------------------------------------------
    /**
     * @brief A stage begins. If a resumed run's cursor waits for it, `sim`
     * is restored from the cursor, `steps`/`start_time` are set and the
     * flags registered with stage_flags() are restored (returns true).
     * Throws std::runtime_error if the cursor waits for another stage.
     */
    bool
    enter_stage(const std::string  &name,
                dem::Simulation<2> &sim,
                unsigned long      &steps,
                double             &start_time);
    /// The stage ended (normally or not).
    void
    leave_stage();
    /// After a step: stop signal, periodic checkpoint, hooks.after_poll.
    void
    poll(const dem::Simulation<2> &sim, unsigned long steps);
    /// Outside a stage (outputs): stop signal only.
    void
    poll();
    /// The flags of the next stage's control (kept and restored with it).
    void
    stage_flags(std::vector<bool *> flags)
    {
      flags_ = std::move(flags);
    }

  private:
    void
    write(const dem::Simulation<2> *sim, unsigned long steps);
    void
    check_stop(const dem::Simulation<2> *sim, unsigned long steps);

    std::string                           path_;
    RunRecord                             record_;
    Json                                 &summary_;
    unsigned long                         n_written_ = 0;
    std::chrono::steady_clock::time_point last_;
    // the stage in progress
    bool                live_in_stage_ = false;
    std::string         live_name_;
    double              live_start_ = 0.0;
    std::vector<bool *> flags_;
    // a resumed run
    bool          resuming_ = false;
    StageCursor   pending_;
    bool          pending_active_ = false;
    std::string   scene_state_;
    unsigned long n_polls_ = 0;
  };

} // namespace rockfill::cases
