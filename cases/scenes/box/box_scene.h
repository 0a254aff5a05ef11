// Scene type `box`: loose disks settle under gravity in a box of rigid
// walls and are compressed by the top wall (servo or constant velocity).
#pragma once

#include <cases/input/dem_parameters.h>
#include <cases/input/grain_parameters.h>
#include <cases/scenes/scene.h>

#include <dem/builders/fragments.h>
#include <dem/builders/grain_builder.h>
#include <dem/builders/packing.h>
#include <dem/solver/simulation.h>

#include <memory>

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

    struct Parameters
    {
      ContactParameters     contact;
      IntegrationParameters integration;
      // box
      double                width = 0.1, height = 0.2;
      WallContactParameters wall;
      // packing
      std::string source  = "random", file;
      unsigned    n_disks = 300;
      double      r_min = 0.002, r_max = 0.004, density = 2650.0;
      double      fill_height = 0.0;
      // settle
      double        settle_duration = 1.0;
      unsigned long settle_steps    = 0;
      double        settle_ratio    = 1e-3;
      bool          lower_top_wall  = true;
      // compression
      std::string   mode          = "servo";
      double        target_stress = 1e5, stress_tolerance = 0.01;
      double        compression_ratio = 1e-3;
      double        gain = 0.5, max_speed = 0.05, velocity = 0.01;
      double        compression_duration = 1.0;
      unsigned long compression_steps    = 0;
      // recording
      unsigned rows_per_stage = 200;
      // crushable grains (off: plain disks, no bonds)
      GrainSceneParameters grains;
    };

  private:
    /// the history's column names (grain columns only with grains)
    std::vector<std::string>
    history_columns() const;
    /// one row of the history: the state after the current step
    std::vector<double>
    history_row(unsigned stage) const;
    /// builds the grains from the packing's exo-disks
    void
    make_grains(const dem::Packing<2> &pack, const SceneInfo &info);
    double
    void_ratio() const;
    /// normal stress of a side wall over the specimen height, Pa
    double
    lateral_stress(unsigned wall) const;

    Parameters                            p_;
    SceneInfo                             info_;
    dem::Simulation<2>                    sim_;
    double                                solid_area_ = 0.0;
    std::vector<dem::GrainRecord>         grains_;
    std::unique_ptr<dem::FragmentTracker> fragments_;
    unsigned                              clumps_outside_ = 0;
  };
} // namespace rockfill::cases
