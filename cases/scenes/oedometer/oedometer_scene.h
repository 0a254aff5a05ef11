// Scene type `oedometer`: a specimen of crushable grains in a rigid cell,
// loaded in stages to 1 MPa and unloaded (the source paper's §3).
#pragma once

#include <cases/input/dem_parameters.h>
#include <cases/input/grain_parameters.h>
#include <cases/io/csv.h>
#include <cases/io/output_folder.h>
#include <cases/scenes/oedometer/humidity.h>
#include <cases/scenes/oedometer/specimen.h>
#include <cases/scenes/scene.h>

#include <dem/builders/fragments.h>

#include <functional>
#include <iosfwd>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace rockfill::cases
{
  /**
   * @brief The `oedometer` scene with rigid walls.
   *
   * The specimen comes from the generation pipeline (or a saved file); the
   * test properties are then switched in (contact law, walls, bond
   * stiffness from the humidity condition, final bond strengths) and the
   * platens are servo-controlled through the loading schedule; each stage
   * is held until the stress is within tolerance and the unbalanced-force
   * ratio below tolerance, or its maximum duration (reported).
   */
  class OedometerScene : public Scene
  {
  public:
    void
    declare_parameters(dealii::ParameterHandler &prm) override;
    void
    parse_parameters(dealii::ParameterHandler &prm) override;
    void
    prepare(const SceneInfo &info) override;
    void
    run(RunContext &context) override;
    /// run checkpoints: in the grain cycling of the preparation, in every
    /// loading stage and between the output files (cases/run/checkpointing.h)
    bool
    supports_checkpoints() const override
    {
      return true;
    }

  protected:
    /// What measure() reads from the cell: platen and lateral stresses
    /// and the cell's current size.
    struct CellState
    {
      double top_stress_Pa = 0.0, bottom_stress_Pa = 0.0,
             lateral_stress_Pa = 0.0;
      double height_m          = 0.0; ///< the platens' distance
      double width_m           = 0.0; ///< the side walls' distance
    };

    // ---- hooks of a scene with other walls (the coupled oedometer) ------
    /// builds the cell of the test after the test properties are in
    /// (rigid: the specimen's walls are the cell; nothing to do)
    virtual void
    setup_cell(RunContext &)
    {
    }
    /// the platen stresses, the lateral stress and the cell size now
    virtual CellState
    cell_state() const;
    /// runs one loading stage to `target` (rigid: cycle_to_stress)
    virtual PipelineStage
    run_to_stress(
      const std::string                                     &name,
      double                                                 target,
      const StageControl                                    &control,
      const std::function<void(dem::Simulation<2> &)>       &every_step,
      const std::function<bool(const dem::Simulation<2> &)> &wants_record);
    /// history columns after the common ones, and their values now
    virtual std::vector<std::string>
    extra_columns() const
    {
      return {};
    }
    virtual void
    measure_extra(std::vector<double> &) const
    {
    }
    /// called after the snapshot of stage 0 and of every stage end
    virtual void
    on_stage_end(RunContext &, unsigned /*stage*/, double /*target*/)
    {
    }
    /// called after the common outputs and results are written
    virtual void
    finish(RunContext &, bool /*plots*/, unsigned /*peak_stage*/)
    {
    }

    /// a subclass's own state in run checkpoints (after the common one)
    virtual void
    save_extra(std::ostream &) const
    {
    }
    virtual void
    load_extra(std::istream &)
    {
    }

    /// the common history columns and the extra ones
    std::vector<std::string>
    all_columns() const;
    /// switches the test properties in (after the specimen is made)
    void
    switch_to_test_properties();
    /// the measurements of the current state (one history row)
    std::vector<double>
    measure(unsigned stage, double target) const;
    /// grain coordination number: 2 x contacts between grains / grains
    double
    grain_coordination() const;
    void
    write_plots(RunContext     &ctx,
                const CsvTable &history,
                const CsvTable &stages,
                unsigned        peak_stage);

    IntegrationParameters integration_;
    ContactParameters     contact_;
    WallContactParameters walls_;
    GrainSceneParameters  grains_;
    SpecimenParameters    specimen_p_;
    // humidity (RH % -> bond stiffness per bond, N/m)
    double                   relative_humidity_percent_ = 100.0;
    std::map<double, double> calibration_ = {{100.0, 0.95e8}, {50.0, 1.1e8}};
    double                   relative_humidity_ = 1.0, temperature_ = 293.15;
    double                   bond_stiffness_ = 0.0, suction_ = 0.0;
    // loading
    std::vector<double> stresses_       = {1e5,
                                           2e5,
                                           3e5,
                                           4e5,
                                           5e5,
                                           6e5,
                                           7e5,
                                           8e5,
                                           9e5,
                                           1e6,
                                           9e5,
                                           8e5,
                                           7e5,
                                           6e5,
                                           5e5,
                                           4e5,
                                           3e5,
                                           2e5,
                                           1e5};
    std::vector<double> chain_stresses_ = {1e5, 5e5, 1e6};
    std::string         platens_        = "both";
    bool                both_platens_ = true, save_specimen_ = true;
    double max_speed_ = 0.01, gain_ = 0.5, stress_tolerance_ = 0.01;
    double servo_response_ = 1e-4, density_scaling_ = 1.0;
    double ratio_tolerance_ = 1e-3, max_stage_duration_ = 2.0;
    double history_interval_ = 1e-3;

    SceneInfo                             info_;
    Specimen                              specimen_;
    std::vector<PipelineStage>            pipeline_;
    std::unique_ptr<dem::FragmentTracker> fragments_;
    double        h0_ = 0.0, exo_area_ = 0.0, member_area_ = 0.0;
    unsigned long broken_at_start_ = 0;
    /// where the run is (kept in run checkpoints): 0 preparing the grains,
    /// 1 loading stage run_stage_ (0-based), 2 writing the outputs
    unsigned run_phase_ = 0, run_stage_ = 0;
  };
} // namespace rockfill::cases
