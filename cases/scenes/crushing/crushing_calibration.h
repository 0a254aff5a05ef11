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
    unsigned campaigns        = 1; ///< independent campaigns per iteration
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
  /// The mean sigma0 and m of campaigns' fits (the calibration's target
  /// is a campaign's expected fit).
  WeibullFit
  mean_fit(const std::vector<WeibullFit> &fits);

  class BondStrengthCalibration
  {
  public:
    explicit BondStrengthCalibration(const CalibrationParameters &parameters);

    /// Records the fits of the campaigns of `iteration` (run with
    /// `grains`, in `seconds`) and compares their mean with the targets;
    /// true when no further iteration is to run, after setting
    /// results/calibration (and a warning if the tolerances were not met).
    bool
    finished(unsigned                       iteration,
             const std::vector<WeibullFit> &fits,
             const GrainSceneParameters    &grains,
             double                         seconds,
             RunContext                    &ctx);

    /// The bond strengths of the next campaign.
    void
    adjust(const WeibullFit &fit, GrainSceneParameters &grains);

    /// calibration.csv, or results/calibration saying it did not run.
    void
    write(RunContext &ctx) const;

    /// material.prm: the calibrated grain material (grain_material.h),
    /// `grains` with the clump size ratio the campaign used; nothing if
    /// the calibration did not run. The file's comments say what it was
    /// calibrated on and whether the tolerances were met.
    void
    write_material(RunContext                 &ctx,
                   const GrainSceneParameters &grains,
                   unsigned                    n_tests) const;

  private:
    static std::vector<std::string>
    table_columns(const CalibrationParameters &p);

    const CalibrationParameters &p_;
    CsvTable                     table_;
    double                       prev_spread_ = -1.0, prev_m_ = -1.0;
    WeibullFit                   last_fit_;
    bool                         converged_ = false;
  };
} // namespace rockfill::cases
