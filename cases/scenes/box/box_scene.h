// Scene type `box`: loose disks settle under gravity in a box of rigid
// walls and are compressed by the top wall (servo or constant velocity).
#pragma once

#include <cases/io/csv.h>
#include <cases/io/output_folder.h>
#include <cases/run/stage_runner.h>
#include <cases/scenes/box/box_parameters.h>
#include <cases/scenes/scene.h>

#include <dem/builders/fragments.h>
#include <dem/builders/grain_builder.h>
#include <dem/builders/packing.h>
#include <dem/solver/simulation.h>

#include <deal.II/base/timer.h>

#include <memory>
#include <string>
#include <vector>

namespace rockfill::cases
{
  /**
   * @brief The `box` scene: the foundation's default scene and the dense
   * benchmark. Stages: settle (gravity, until the unbalanced-force ratio
   * is below tolerance or a limit), then compression by the top wall:
   * servo to a target stress (until stress and equilibrium tolerances
   * hold, or a limit) or constant velocity (for a fixed duration/steps).
   * With `grains/enabled`, every disk is an exo-disk replaced by a
   * crushable grain (grain builder), and the run records broken bonds,
   * fragments and the PSD at stage ends.
   */
  class BoxScene : public Scene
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

    using Parameters = BoxParameters;

  private:
    /// The walls' indices in Simulation::walls (counter-clockwise).
    enum WallIndex : unsigned
    {
      bottom = 0,
      right  = 1,
      top    = 2,
      left   = 3
    };

    /// What a run records: its timer, tables and snapshot series.
    struct Records
    {
      explicit Records(const std::vector<std::string> &history_columns);

      dealii::TimerOutput timer; ///< wall time per section
      CsvTable            history, stages, psd;
      SnapshotSeries members{"members"}, contacts{"contacts"}, walls{"walls"},
        bonds{"bonds"};
    };
    /// Mean contacts per member over the compression's history rows.
    struct ContactSamples
    {
      double        sum = 0.0;
      unsigned long n   = 0;
    };

    // --- building the model (prepare) ---
    /// the packing (random or from the file); sets the box height if 0
    dem::Packing<2>
    make_packing(const SceneInfo &info);
    /// the disks of the packing, each checked to lie in the box
    void
    add_disks(const dem::Packing<2> &pack);
    /// builds the grains from the packing's exo-disks
    void
    make_grains(const dem::Packing<2> &pack, const SceneInfo &info);
    /// the four walls, counter-clockwise
    void
    add_walls();

    // --- the stages (run) ---
    /// gravity until equilibrium or the stage's limit
    StageOutcome
    run_settle_stage(RunContext &ctx, Records &records);
    /// moves the top wall down onto the packing's surface
    void
    lower_top_wall();
    /// the top wall servo-controlled or moving at the compression velocity
    void
    set_top_wall_motion();
    /// the top wall to the target stress (servo) or for the stage's limit
    StageOutcome
    run_compression_stage(RunContext     &ctx,
                          Records        &records,
                          ContactSamples &samples);
    /// one step that computes the diagnostics
    void
    step_with_diagnostics();
    /// a step with diagnostics after a stage: the stage's row and PSD
    void
    end_stage(Records &records, unsigned stage);
    /// members, contacts, walls (and bonds) for ParaView
    void
    write_snapshot(RunContext &ctx, Records &records) const;
    /// the fragments' PSD (with fragment tracking)
    void
    record_psd(Records &records, unsigned stage) const;

    // --- the outputs (run) ---
    /// history.csv, stages.csv, psd.csv and the plots
    void
    write_tables(RunContext &ctx, Records &records) const;
    void
    write_plots(RunContext &ctx) const;
    void
    write_results(RunContext           &ctx,
                  const StageOutcome   &settle,
                  const StageOutcome   &compression,
                  double                top_wall_start,
                  const ContactSamples &samples) const;
    void
    write_counts(RunContext &ctx) const;
    void
    write_timings(RunContext &ctx, const Records &records) const;

    /// the history's column names (grain columns only with grains)
    std::vector<std::string>
    history_columns() const;
    /// one row of the history: the state after the current step
    std::vector<double>
    history_row(unsigned stage) const;
    double
    void_ratio() const;
    /// normal stress of a side wall over the specimen height, Pa
    double
    lateral_stress(unsigned wall) const;

    BoxParameters                         p_;
    SceneInfo                             info_;
    dem::Simulation<2>                    sim_;
    double                                solid_area_ = 0.0;
    std::vector<dem::GrainRecord>         grains_;
    std::unique_ptr<dem::FragmentTracker> fragments_;
    unsigned                              clumps_outside_ = 0;
  };
} // namespace rockfill::cases
