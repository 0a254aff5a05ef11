// The cell of an oedometer test: what the scene's flow asks of it. The
// rigid cell (the specimen's own walls) and the FE cell (four deformable
// deal.II bodies coupled to the DEM) implement it.
#pragma once

#include <cases/scenes/oedometer/specimen.h>
#include <cases/scenes/scene.h>

#include <dem/laws/linear_contact.h>

#include <functional>
#include <iosfwd>
#include <string>
#include <vector>

namespace rockfill::cases
{
  class ErrorList;

  /// What the measurements read from the cell.
  struct CellState
  {
    double top_stress_Pa = 0.0, bottom_stress_Pa = 0.0, lateral_stress_Pa = 0.0;
    double height_m = 0.0; ///< the platens' distance
    double width_m  = 0.0; ///< the side walls' distance
  };

  /// The scene's settings a cell drives its stages with.
  struct CellSettings
  {
    bool               both_platens     = true;
    double             gain             = 0.5;
    double             max_speed        = 0.01; ///< m/s
    double             servo_response   = 1e-4; ///< s
    double             stress_tolerance = 0.01, ratio_tolerance = 1e-3;
    double             max_stage_duration = 2.0; ///< simulated s
    double             prep_stress = 5e3; ///< Pa, the specimen's last stress
    dem::LinearContact wall_law;          ///< member-wall contacts in the test
  };

  using StepHook   = std::function<void(dem::Simulation<2> &)>;
  using RecordWish = std::function<bool(const dem::Simulation<2> &)>;

  /**
   * @brief The cell around the specimen of an oedometer test.
   *
   * The scene calls attach() once its parameters are read, build() when
   * the test properties are in (after the specimen is made), then per
   * stage run_to_stress() and stage_end(), state() and measure_extra()
   * for every measurement, and finish() after the common outputs. A run
   * checkpoint keeps the cell's own state through save() and load().
   */
  class OedometerCell
  {
  public:
    virtual ~OedometerCell() = default;

    /// the cell's own parameters (after the scene's)
    virtual void
    declare_parameters(dealii::ParameterHandler &)
    {
    }
    virtual void
    parse_parameters(dealii::ParameterHandler &, ErrorList &)
    {
    }
    /// the specimen the cell holds, and the settings of its stages
    virtual void
    attach(Specimen &specimen, const CellSettings &settings) = 0;
    /// builds the cell of the test (the test properties are in)
    virtual void
    build(RunContext &)
    {
    }
    /// the platen stresses, the lateral stress and the cell size now
    virtual CellState
    state() const = 0;
    /// one loading stage to `target`, Pa
    virtual PipelineStage
    run_to_stress(const std::string  &name,
                  double              target,
                  const StageControl &control,
                  const StepHook     &every_step,
                  const RecordWish   &wants_record) = 0;
    /// history columns after the common ones, and their values now
    virtual std::vector<std::string>
    extra_columns() const
    {
      return {};
    }
    virtual void
    measure_extra(double /*h0*/, std::vector<double> &) const
    {
    }
    /// after the snapshot of stage 0 and of every stage end
    virtual void
    stage_end(RunContext &, unsigned /*stage*/, double /*target*/)
    {
    }
    /// after the common outputs and results are written
    virtual void
    finish(RunContext &, unsigned /*peak_stage*/)
    {
    }
    /// the cell's state in run checkpoints; `in_stage`: the checkpoint was
    /// taken in a loading stage
    virtual void
    save(std::ostream &) const
    {
    }
    virtual void
    load(std::istream &, bool /*in_stage*/)
    {
    }
  };
} // namespace rockfill::cases
