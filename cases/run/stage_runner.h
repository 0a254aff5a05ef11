// Runs one stage of a case: steps until a criterion holds or a limit is
// reached, records history, shows progress, and says how the stage ended.
#pragma once

#include <cases/io/json.h>
#include <cases/io/progress.h>
#include <cases/run/checkpointing.h>
#include <cases/run/stage_control.h>
#include <cases/run/stop_signals.h>

#include <dem/solver/simulation.h>

#include <chrono>
#include <functional>
#include <sstream>
#include <string>

namespace rockfill::cases
{
  /// Limits of a stage; 0 = no limit of that kind (not both).
  struct StageLimits
  {
    double        max_duration = 0.0; ///< simulated s
    unsigned long max_steps    = 0;
  };

  /// How a stage ended.
  struct StageOutcome
  {
    std::string   name;
    unsigned long steps      = 0;
    double        start_time = 0.0, end_time = 0.0; ///< simulated s
    double        wall_seconds  = 0.0;
    bool          criterion_met = false; ///< false: a limit ended it
    std::string   end_reason;

    Json
    to_json() const
    {
      Json j             = Json::object();
      j["name"]          = (name);
      j["steps"]         = (steps);
      j["start_time_s"]  = (start_time);
      j["end_time_s"]    = (end_time);
      j["wall_clock_s"]  = (wall_seconds);
      j["criterion_met"] = (criterion_met);
      j["end_reason"]    = (end_reason);
      return j;
    }
  };

  /// Fewer steps than this in a stage that ran to its limit: the time
  /// step is too coarse to resolve the stage (e.g. very soft contacts).
  inline constexpr unsigned long min_stage_steps = 10;

  /// A warning (StageControl::warn) for a stage that a limit ended after
  /// fewer than min_stage_steps steps, naming the step and the duration.
  template <int dim>
  void
  warn_if_short(const dem::Simulation<dim> &sim,
                const StageOutcome         &out,
                const StageControl         &control)
  {
    if (out.criterion_met || out.steps >= min_stage_steps || !control.warn)
      return;
    std::ostringstream msg;
    msg.precision(4);
    msg << "stage '" << out.name << "' took only " << out.steps
        << " time steps (" << out.end_reason << "): time step "
        << sim.time_step() << " s for a stage of "
        << out.end_time - out.start_time << " s (critical step "
        << sim.critical_step().dt
        << " s); its results are not resolved in time: check the contact "
           "stiffnesses and masses";
    control.warn(msg.str());
  }

  /**
   * @brief Steps `sim` until `done(sim)` (checked every `check_interval`
   * steps, on a step that computed diagnostics) or a limit.
   *
   * Before each step `wants_record(sim)` says whether the step should
   * compute diagnostics for `record(sim)`, called after it. `done` may be
   * empty-like (always false) for stages that run to their limit.
   */
  template <int dim, typename Done, typename WantsRecord, typename Record>
  StageOutcome
  run_stage(dem::Simulation<dim>               &sim,
            const std::string                  &name,
            const StageLimits                  &limits,
            const unsigned                      check_interval,
            const std::string                  &criterion_text,
            Done                              &&done,
            WantsRecord                       &&wants_record,
            Record                            &&record,
            const StageControl                 &control,
            const bool                          may_end_early = true,
            const std::function<std::string()> &status        = {})
  {
    using Clock = std::chrono::steady_clock;
    StageOutcome out;
    out.name       = name;
    out.start_time = sim.time();
    // a run with checkpoints: the stage is a resumable point; a resumed
    // run re-enters it here (model, steps and start time restored)
    Checkpointing *ckpt = control.checkpoints;
    struct Leave
    {
      Checkpointing *c;
      ~Leave()
      {
        if (c)
          c->leave_stage();
      }
    } leave{ckpt};
    if (ckpt)
      ckpt->enter_stage(name, sim, out.steps, out.start_time);
    const double t_end =
      limits.max_duration > 0 ? out.start_time + limits.max_duration : 0.0;
    Progress bar(
      name, t_end, limits.max_steps, may_end_early, control.progress);
    const auto t0 = Clock::now();
    for (;;)
      {
        if (limits.max_steps > 0 && out.steps >= limits.max_steps)
          {
            out.end_reason =
              "reached the step limit " + std::to_string(limits.max_steps);
            break;
          }
        if (t_end > 0 && sim.time() >= t_end)
          {
            out.end_reason = "reached the maximum duration";
            break;
          }
        const bool check =
          check_interval > 0 && out.steps % check_interval == 0;
        const bool rec = wants_record(sim);
        if (check || rec)
          sim.request_diagnostics();
        sim.step();
        ++out.steps;
        if (rec)
          record(sim);
        if (check && done(sim))
          {
            out.criterion_met = true;
            out.end_reason    = criterion_text;
            break;
          }
        bar.update(sim.time(), out.steps, status);
        // SIGINT/SIGTERM: the CLI ends the run (after a checkpoint, if
        // the scene has them); periodic checkpoints. The state here is the
        // start of the next iteration, where a resumed run continues
        if (ckpt)
          ckpt->poll(sim, out.steps);
        else
          throw_if_stop_requested();
      }
    out.end_time     = sim.time();
    out.wall_seconds = std::chrono::duration<double>(Clock::now() - t0).count();
    // a stage a limit ended says where it stood (stresses, ratio): the
    // figures of the warning in summary.json
    if (!out.criterion_met && status)
      {
        const std::string figures = status();
        if (!figures.empty())
          out.end_reason += " (" + figures + ")";
      }
    bar.finish(sim.time(), out.steps, out.end_reason);
    // the warning first: it explains a failure of the check below
    warn_if_short(sim, out, control);
    // the watchdog checks every N steps: a stage shorter than that would
    // otherwise end unchecked
    sim.check_now("at the end of stage '" + name + "'");
    return out;
  }
} // namespace rockfill::cases
