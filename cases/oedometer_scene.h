// Scene type `oedometer`: a specimen of crushable grains in a rigid cell,
// loaded in stages to 1 MPa and unloaded (the source paper's §3).
#pragma once

#include "dem_parameters.h"
#include "grain_parameters.h"
#include "humidity.h"
#include "output_folder.h"
#include "scene.h"
#include "specimen.h"

#include <dem/fragments.h>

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
    declare_parameters(dealii::ParameterHandler &prm) const override;
    void
    parse_parameters(dealii::ParameterHandler &prm) override;
    void
    prepare(const SceneInfo &info) override;
    void
    run(RunContext &context) override;

  private:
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
    write_plots(RunContext &ctx, const CsvTable &history, const CsvTable &stages,
                unsigned peak_stage);

    IntegrationParameters integration_;
    ContactParameters     contact_, walls_;
    GrainSceneParameters  grains_;
    SpecimenParameters    specimen_p_;
    // humidity
    double      relative_humidity_ = 1.0, temperature_ = 293.15;
    std::string calibration_text_;
    double      bond_stiffness_ = 0.0, suction_ = 0.0;
    // loading
    std::vector<double> stresses_, chain_stresses_;
    bool                both_platens_ = true, save_specimen_ = true;
    double              max_speed_ = 0.01, gain_ = 0.5, stress_tolerance_ = 0.01;
    double              servo_response_ = 1e-4, density_scaling_ = 1.0;
    double              ratio_tolerance_ = 1e-3, max_stage_duration_ = 2.0;
    double              history_interval_ = 1e-3;

    SceneInfo                             info_;
    Specimen                              specimen_;
    std::vector<PipelineStage>            pipeline_;
    std::unique_ptr<dem::FragmentTracker> fragments_;
    double        h0_ = 0.0, exo_area_ = 0.0, member_area_ = 0.0;
    unsigned long broken_at_start_ = 0;
  };
} // namespace rockfill::cases
