// The servo-and-hold stage control of the oedometers: one function for the
// rigid cell (specimen preparation, rigid-wall loading) and the FE cell of
// the coupled scene, through a small interface to the platens.
#pragma once

#include <cases/run/stage_control.h>

#include <cases/scenes/oedometer/specimen.h>

#include <dem/solver/simulation.h>

#include <functional>
#include <string>

namespace rockfill::cases
{
  /**
   * @brief The platens as servo_and_hold() sees them: what it reads and
   * the one thing it switches.
   *
   * - `top_stress`: the compressive stress on the top platen now, Pa (the
   *   step's contact forces over the face length x t);
   * - `hold(h)`: h = true stops the platens (the top one and any that
   *   follows it) and keeps them still; false gives them back to the servo
   *   (already set to the stage's target by the caller);
   * - `also_done` (optional): a further criterion that must hold, with the
   *   platens held, for the stage to end (the coupled scene's coupling
   *   residual);
   * - `status` (optional): the progress line's figures; `held` says
   *   whether the platens are held.
   */
  struct ServoPlatens
  {
    std::function<double(const dem::Simulation<2> &)> top_stress;
    std::function<void(bool)>                         hold;
    std::function<bool(const dem::Simulation<2> &)>   also_done;
    std::function<std::string(bool held)>             status;
    /// how a stage that met its criterion ended (StageOutcome::end_reason)
    std::string criterion_text =
      "stress within tolerance and unbalanced ratio below tolerance";
  };

  /**
   * @brief Servo and hold to `stress`: the servo drives the platens until
   * the top stress is within half of `stress_tolerance` (relative); then
   * they are held still while the specimen comes to rest (a servo that
   * never stops keeps disturbing a light, stiff specimen: its unbalanced
   * ratio then stalls far above the tolerance); if the held stress leaves
   * the tolerance (|err| >= stress_tolerance) the servo takes over again.
   * The stage ends when, held, the stress is within the tolerance, the
   * unbalanced-force ratio is below `ratio_tolerance` and `also_done`
   * holds, or at `max_duration` (simulated s). Checked every 200 steps
   * (run_stage()). The caller sets the servo's target and gives the
   * platens to it before the call (the stage starts servoing).
   */
  PipelineStage
  servo_and_hold(
    dem::Simulation<2>                                    &sim,
    const std::string                                     &name,
    double                                                 stress,
    const ServoPlatens                                    &platens,
    double                                                 stress_tolerance,
    double                                                 ratio_tolerance,
    double                                                 max_duration,
    const StageControl                                    &control,
    const std::function<void(dem::Simulation<2> &)>       &every_step   = {},
    const std::function<bool(const dem::Simulation<2> &)> &wants_record = {});
} // namespace rockfill::cases
