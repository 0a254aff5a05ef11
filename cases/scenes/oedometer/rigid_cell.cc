// The rigid cell of the `oedometer` scene (the source paper's §3.3-3.4).
#include <cases/scenes/oedometer/rigid_cell.h>

namespace rockfill::cases
{
  void
  RigidCell::attach(Specimen &specimen, const CellSettings &settings)
  {
    specimen_ = &specimen;
    settings_ = settings;
  }

  CellState
  RigidCell::state() const
  {
    const auto &sim = specimen_->sim;
    CellState   c;
    c.height_m         = specimen_->gap();
    c.width_m          = specimen_->width;
    c.top_stress_Pa    = sim.walls[top_wall].stress();
    c.bottom_stress_Pa = sim.walls[bottom_wall].stress();
    // lateral stress over the specimen height, per thickness t = 1 m
    c.lateral_stress_Pa = 0.5 *
                          (sim.walls[left_wall].normal_force() +
                           sim.walls[right_wall].normal_force()) /
                          (c.height_m * dem::thickness_2d);
    return c;
  }

  PipelineStage
  RigidCell::run_to_stress(const std::string  &name,
                           const double        target,
                           const StageControl &control,
                           const StepHook     &every_step,
                           const RecordWish   &wants_record)
  {
    const CellSettings &s = settings_;
    return cycle_to_stress(specimen_->sim,
                           name,
                           target,
                           s.both_platens,
                           s.gain,
                           s.max_speed,
                           s.servo_response,
                           s.stress_tolerance,
                           s.ratio_tolerance,
                           s.max_stage_duration,
                           control,
                           every_step,
                           wants_record);
  }
} // namespace rockfill::cases
