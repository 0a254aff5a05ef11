// Scene types `oedometer` and `oedometer coupled`: a specimen of crushable
// grains in a cell (rigid, or of FE bodies), loaded in stages to 1 MPa and
// unloaded (the source paper's §3).
#pragma once

#include <cases/io/csv.h>
#include <cases/io/output_folder.h>
#include <cases/scenes/oedometer/oedometer_cell.h>
#include <cases/scenes/oedometer/oedometer_parameters.h>
#include <cases/scenes/oedometer/specimen.h>
#include <cases/scenes/scene.h>

#include <dem/builders/fragments.h>

#include <memory>
#include <set>
#include <string>
#include <vector>

namespace rockfill::cases
{
  /**
   * @brief The oedometer scene, its cell a part (RigidCell or FeCell).
   *
   * The specimen comes from the generation pipeline (or a saved file); the
   * test properties are then switched in (contact law, walls, bond
   * stiffness from the humidity condition, final bond strengths), the
   * cell is built and its platens are servo-controlled through the
   * loading schedule; each stage is held until the stress is within
   * tolerance and the unbalanced-force ratio below tolerance, or its
   * maximum duration (reported).
   */
  class OedometerScene : public Scene
  {
  public:
    explicit OedometerScene(std::unique_ptr<OedometerCell> cell);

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

  private:
    /// The tables and snapshot series of a run.
    struct Records
    {
      explicit Records(const std::vector<std::string> &columns);
      CsvTable       history, stages, psd;
      SnapshotSeries members{"members"}, contacts{"contacts"}, bonds{"bonds"},
        walls{"walls"};
    };
    /// Where the test is (kept in run checkpoints).
    struct Progress
    {
      /// 0 preparing the grains, 1 loading stage `stage` (0-based), 2
      /// writing the outputs
      unsigned         phase = 0, stage = 0;
      double           next_record = 0.0, e0 = 0.0;
      std::set<double> chains_left; ///< chain stresses not yet written
      double           h0 = 0.0, exo_area = 0.0, member_area = 0.0;
      unsigned long    broken_at_start = 0;
      bool             resumed = false; ///< this process resumed a checkpoint
      /// the schedule's throughput in this process (benchmarks)
      unsigned long loading_steps = 0;
      double        loading_wall  = 0.0;
    };

    // the flow of run()
    void
    restore_or_start(RunContext &ctx);
    void
    make_the_specimen(RunContext &ctx);
    void
    start_the_test(RunContext &ctx);
    /// runs the stages left; returns the peak stage (1-based)
    unsigned
    run_schedule(RunContext &ctx);
    void
    run_loading_stage(RunContext &ctx, unsigned k, bool loading);
    void
    write_outputs(RunContext &ctx, unsigned peak_stage);

    // pieces
    template <class Archive>
    void
    serialize_state(Archive &ar, RunContext &ctx);
    void
    enable_checkpoints(RunContext &ctx);
    void
    track_fragments();
    void
    snapshot(RunContext &ctx);
    /// the stage's row of stages.csv, after the watchdog's checks; throws
    /// dem::SimulationError if the state is not physical
    void
    add_stage_row(unsigned stage, double target);
    void
    record_pipeline(RunContext &ctx) const;
    void
    write_specimen_summary(RunContext &ctx) const;
    void
    record_stage(RunContext          &ctx,
                 unsigned             k,
                 const PipelineStage &st,
                 double               wall_s) const;
    void
    write_psd(RunContext &ctx, unsigned stage, double target);
    void
    write_chains(RunContext &ctx, double stress) const;
    void
    write_results(RunContext &ctx, unsigned peak_stage) const;
    void
    write_plots(RunContext &ctx, unsigned peak_stage) const;
    /// loading.csv, unloading.csv and the stage ends of both branches
    void
    write_branch_tables(RunContext &ctx, unsigned peak_stage) const;
    bool
    plot_psd(RunContext &ctx, unsigned peak_stage, std::string &msg) const;
    /// switches the test properties in (after the specimen is made)
    void
    switch_to_test_properties();
    /// the common history columns and the cell's
    std::vector<std::string>
    all_columns() const;
    /// the measurements of the current state (one history row)
    std::vector<double>
    measure(unsigned stage, double target) const;
    /// grain coordination number: 2 x contacts between grains / grains
    double
    grain_coordination() const;
    CellSettings
    cell_settings() const;

    OedometerParameters                   p_;
    std::unique_ptr<OedometerCell>        cell_;
    SceneInfo                             info_;
    Specimen                              specimen_;
    std::vector<PipelineStage>            pipeline_;
    std::unique_ptr<dem::FragmentTracker> fragments_;
    std::unique_ptr<Records>              records_;
    Progress                              at_;
  };
} // namespace rockfill::cases
