// Calibration of the bond strengths: campaigns are repeated with scaled
// bond strengths (and an adjusted bond-strength modulus) until the pooled
// regression fit matches the targets.
#pragma once

#include <cases/input/grain_parameters.h>
#include <cases/io/csv.h>
#include <cases/scenes/scene.h>
#include <cases/stats/weibull.h>

#include <deal.II/base/parameter_handler.h>

namespace rockfill::cases
{
  /// Subsection `calibration` of the crushing campaign.
  struct CalibrationParameters
  {
    bool     enabled = false, calibrate_modulus = true;
    double   target_sigma0 = 5.33e6, target_m = 2.43;
    unsigned max_iterations   = 8;
    double   tolerance_sigma0 = 0.02, tolerance_m = 0.05;

    /// Declares and binds the subsection (the struct must outlive prm).
    void
    declare(dealii::ParameterHandler &prm);
  };

  /**
   * @brief The calibration of the bond strengths (docs/physics.md §6):
   * after each campaign the pooled fit is recorded; until it is within the
   * tolerances of the targets (or the campaigns run out), both bond
   * strengths are scaled by sigma0_target/sigma0_fit and, with `calibrate
   * modulus`, the Weibull modulus of the bond strengths takes a secant
   * step on ln m. Disabled, it records the one campaign's fit.
   */
  class BondStrengthCalibration
  {
  public:
    explicit BondStrengthCalibration(const CalibrationParameters &parameters);

    /// Records the fit of campaign `iteration` (run with `grains`, in
    /// `seconds`); true when no further campaign is to run, after setting
    /// results/calibration (and a warning if the tolerances were not met).
    bool
    finished(unsigned                    iteration,
             const WeibullFit           &fit,
             const GrainSceneParameters &grains,
             double                      seconds,
             RunContext                 &ctx);

    /// The bond strengths of the next campaign.
    void
    adjust(const WeibullFit &fit, GrainSceneParameters &grains);

    /// calibration.csv, or results/calibration saying it did not run.
    void
    write(RunContext &ctx) const;

  private:
    const CalibrationParameters &p_;
    CsvTable                     table_;
    double                       prev_spread_ = -1.0, prev_m_ = -1.0;
  };
} // namespace rockfill::cases
