// The servo-and-hold stage control shared by the rigid and coupled
// oedometers.
#include <cases/run/servo_hold.h>

#include <cases/run/checkpointing.h>
#include <cases/run/stage_runner.h>

#include <cmath>

namespace rockfill::cases
{
  PipelineStage
  servo_and_hold(dem::Simulation<2>                              &sim,
                 const std::string                               &name,
                 const double                                     stress,
                 const ServoPlatens                              &platens,
                 const double                                     stol,
                 const double                                     rtol,
                 const double                                     max_duration,
                 const StageControl                              &control,
                 const std::function<void(dem::Simulation<2> &)> &every_step,
                 const std::function<bool(const dem::Simulation<2> &)> &wants)
  {
    bool       held = false;
    const auto hold = [&](const bool h) {
      held = h;
      platens.hold(h);
    };
    // a run checkpoint keeps the flag; a resumed stage gets it back
    if (Checkpointing *c = control.checkpoints)
      c->stage_flags({&held});
    const auto out = run_stage(
      sim,
      name,
      StageLimits{max_duration, 0},
      200,
      platens.criterion_text,
      [&](const dem::Simulation<2> &s) {
        const double err = std::abs(platens.top_stress(s) / stress - 1.0);
        if (!held)
          {
            if (err < 0.5 * stol)
              hold(true);
            return false;
          }
        if (err >= stol)
          {
            hold(false);
            return false;
          }
        return s.diagnostics().unbalanced_ratio < rtol &&
               (!platens.also_done || platens.also_done(s));
      },
      [&](const dem::Simulation<2> &s) { return wants && wants(s); },
      [&](dem::Simulation<2> &s) {
        if (every_step)
          every_step(s);
      },
      control,
      true,
      [&]() { return platens.status ? platens.status(held) : std::string(); });
    return PipelineStage::of(out);
  }
} // namespace rockfill::cases
