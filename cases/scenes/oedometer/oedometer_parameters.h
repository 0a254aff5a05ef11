// The parameters of the oedometer scenes (rigid and FE cell): the test's
// properties, humidity and loading schedule.
#pragma once

#include <cases/input/dem_parameters.h>
#include <cases/input/grain_parameters.h>
#include <cases/input/input_error.h>
#include <cases/scenes/oedometer/specimen.h>

#include <deal.II/base/parameter_handler.h>

#include <map>
#include <string>
#include <vector>

namespace rockfill::cases
{
  /**
   * @brief subsection `humidity`: the relative humidity of the test and
   * the bond stiffness calibrated for it (docs/physics.md §8).
   */
  struct HumidityParameters
  {
    double                   relative_humidity_percent = 100.0;
    std::map<double, double> calibration = {{100.0, 0.95e8}, {50.0, 1.1e8}};
    double                   temperature = 293.15; ///< K
    // derived by derive()
    double relative_humidity = 1.0; ///< fraction
    double bond_stiffness    = 0.0; ///< per bond, N/m
    double suction           = 0.0; ///< Pa

    void
    declare(dealii::ParameterHandler &prm);
    /// the derived values (errors: an uncalibrated humidity)
    void
    derive(ErrorList &errors);
  };

  /**
   * @brief subsections `loading` and `recording`: the stage schedule, the
   * servo and the hold criteria of the test.
   */
  struct LoadingParameters
  {
    std::vector<double> stresses       = {1e5,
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
    std::vector<double> chain_stresses = {1e5, 5e5, 1e6};
    std::string         platens        = "both";
    bool                both_platens = true, save_specimen = true;
    double              max_speed = 0.01, gain = 0.5, stress_tolerance = 0.01;
    double              servo_response = 1e-4, density_scaling = 1.0;
    double              ratio_tolerance = 1e-3, max_stage_duration = 2.0;
    double              history_interval = 1e-3; ///< s, subsection `recording`

    void
    declare(dealii::ParameterHandler &prm);
  };

  /// Everything an oedometer scene reads, with the cross-checks.
  struct OedometerParameters
  {
    IntegrationParameters integration;
    ContactParameters     contact;
    WallContactParameters walls;
    GrainSceneParameters  grains;
    SpecimenParameters    specimen;
    HumidityParameters    humidity;
    LoadingParameters     loading;

    void
    declare(dealii::ParameterHandler &prm);
    /// derived values and cross-checks (errors)
    void
    parse(ErrorList &errors);
  };
} // namespace rockfill::cases
