// Calibration of the bond strengths of the crushing campaign.
#include <cases/scenes/crushing/crushing_calibration.h>

#include <cases/input/grain_material.h>
#include <cases/input/parameter_binding.h>

#include <algorithm>
#include <cmath>
#include <sstream>

namespace rockfill::cases
{
  using dealii::ParameterHandler;
  namespace Patterns = dealii::Patterns;

  void
  CalibrationParameters::declare(ParameterHandler &prm)
  {
    prm.enter_subsection("calibration");
    bind_parameter(prm,
                   "enabled",
                   enabled,
                   "Calibrate the bond strengths so that the pooled "
                   "campaign's regression sigma0 and m match the targets",
                   Patterns::Bool());
    bind_parameter(
      prm,
      "target sigma0",
      target_sigma0,
      "Target pooled characteristic strength (Pa; paper: 5.33 MPa)",
      Patterns::Double(1.0, 1e12));
    bind_parameter(prm,
                   "target m",
                   target_m,
                   "Target pooled Weibull modulus (paper: 2.43)",
                   Patterns::Double(0.1, 1000.0));
    bind_parameter(prm,
                   "calibrate modulus",
                   calibrate_modulus,
                   "Also adjust the Weibull modulus of the bond strengths "
                   "(grains/strength spread, needs strength distribution "
                   "= weibull) to match the target m",
                   Patterns::Bool());
    bind_parameter(prm,
                   "max iterations",
                   max_iterations,
                   "Most campaigns run by the calibration",
                   Patterns::Integer(1, 100));
    bind_parameter(prm,
                   "campaigns",
                   campaigns,
                   "Independent campaigns per iteration (the scene seed's, "
                   "then seeds derived from it): the calibration matches "
                   "the mean of their fits, so that it is not tuned to one "
                   "seed",
                   Patterns::Integer(1, 64));
    bind_parameter(prm,
                   "tolerance sigma0",
                   tolerance_sigma0,
                   "Relative tolerance on sigma0",
                   Patterns::Double(1e-6, 1.0));
    bind_parameter(prm,
                   "tolerance m",
                   tolerance_m,
                   "Relative tolerance on m",
                   Patterns::Double(1e-6, 1.0));
    prm.leave_subsection();
  }

  BondStrengthCalibration::BondStrengthCalibration(
    const CalibrationParameters &parameters)
      : p_(parameters)
      , table_(table_columns(parameters))
  {
  }

  std::vector<std::string>
  BondStrengthCalibration::table_columns(const CalibrationParameters &p)
  {
    std::vector<std::string> c = {"iteration",
                                  "bond_tensile_strength_Pa",
                                  "bond_shear_strength_Pa",
                                  "bond_strength_modulus",
                                  "sigma0_Pa",
                                  "m",
                                  "campaigns"};
    // the campaigns' scatter, where there are two or more
    if (p.enabled && p.campaigns > 1)
      c.insert(c.end(), {"sigma0_std_Pa", "m_std"});
    c.push_back("wall_clock_s");
    return c;
  }

  WeibullFit
  mean_fit(const std::vector<WeibullFit> &fits)
  {
    WeibullFit f = fits.front();
    f.sigma0 = f.m = 0.0;
    for (const auto &x : fits)
      {
        f.sigma0 += x.sigma0 / fits.size();
        f.m += x.m / fits.size();
      }
    return f;
  }

  namespace
  {
    /// sample standard deviation (n - 1) of a member of the fits; NaN for
    /// one fit
    template <typename Member>
    double
    spread_of(const std::vector<WeibullFit> &fits, Member member)
    {
      if (fits.size() < 2)
        return std::nan("");
      double mean = 0.0, s = 0.0;
      for (const auto &f : fits)
        mean += f.*member / fits.size();
      for (const auto &f : fits)
        s += (f.*member - mean) * (f.*member - mean);
      return std::sqrt(s / (fits.size() - 1));
    }
  } // namespace

  bool
  BondStrengthCalibration::finished(const unsigned                 it,
                                    const std::vector<WeibullFit> &fits,
                                    const GrainSceneParameters    &grains,
                                    const double                   seconds,
                                    RunContext                    &ctx)
  {
    const WeibullFit    fit = mean_fit(fits);
    std::vector<double> row = {double(it),
                               grains.tensile_strength,
                               grains.shear_strength,
                               grains.spread,
                               fit.sigma0,
                               fit.m,
                               double(fits.size())};
    if (fits.size() > 1)
      row.insert(row.end(),
                 {spread_of(fits, &WeibullFit::sigma0),
                  spread_of(fits, &WeibullFit::m)});
    row.push_back(seconds);
    table_.add_row(row);
    if (!p_.enabled)
      return true;
    last_fit_         = fit;
    const double e_s  = fit.sigma0 / p_.target_sigma0 - 1.0;
    const double e_m  = fit.m / p_.target_m - 1.0;
    const bool   done = std::abs(e_s) < p_.tolerance_sigma0 &&
                      (!p_.calibrate_modulus || std::abs(e_m) < p_.tolerance_m);
    if (!done && it + 1 < p_.max_iterations)
      return false;
    converged_        = done;
    JsonNode cal_json = ctx.results()["calibration"];
    cal_json.set("converged", done);
    cal_json.set("iterations", it + 1);
    cal_json.set("bond_tensile_strength_Pa", grains.tensile_strength);
    cal_json.set("bond_shear_strength_Pa", grains.shear_strength);
    cal_json.set("bond_strength_modulus", grains.spread);
    cal_json.set("sigma0_Pa", fit.sigma0);
    cal_json.set("m", fit.m);
    cal_json.set("residual_sigma0", e_s);
    cal_json.set("residual_m", e_m);
    cal_json.set("campaigns", static_cast<unsigned>(fits.size()));
    if (fits.size() > 1)
      {
        cal_json.set("sigma0_std_Pa", spread_of(fits, &WeibullFit::sigma0));
        cal_json.set("m_std", spread_of(fits, &WeibullFit::m));
      }
    if (!done)
      ctx.summary["warnings"].push("calibration did not reach its "
                                   "tolerances in max iterations");
    return true;
  }

  void
  BondStrengthCalibration::adjust(const WeibullFit     &fit,
                                  GrainSceneParameters &grains)
  {
    // sigma0 scales with the bond strength (brittle, linear elastic up
    // to failure: measured 13.4 -> 52.5 MPa for 5 -> 20 MPa bonds)
    const double f = p_.target_sigma0 / fit.sigma0;
    grains.tensile_strength *= f;
    grains.shear_strength *= f;
    if (!p_.calibrate_modulus)
      return;
    // secant on log m against log(bond modulus); first step proportional
    double next = grains.spread * p_.target_m / fit.m;
    if (prev_spread_ > 0.0 && std::abs(std::log(fit.m / prev_m_)) > 1e-6)
      {
        const double slope =
          std::log(fit.m / prev_m_) / std::log(grains.spread / prev_spread_);
        if (slope > 0.05)
          next =
            grains.spread * std::exp(std::log(p_.target_m / fit.m) / slope);
      }
    prev_spread_  = grains.spread;
    prev_m_       = fit.m;
    grains.spread = std::clamp(next, 0.2, 1000.0);
  }

  void
  BondStrengthCalibration::write_material(RunContext                 &ctx,
                                          const GrainSceneParameters &grains,
                                          const unsigned n_tests) const
  {
    if (!p_.enabled)
      return;
    std::ostringstream h;
    h.precision(6);
    h << "# Grain material calibrated by rockfill run " << ctx.info.file
      << " (scene/seed = " << ctx.info.seed << "): the bond strengths\n"
      << "# were scaled until the mean pooled regression fit of "
      << p_.campaigns << " campaign(s) of " << n_tests
      << " crushing tests\n# matched sigma0 = " << p_.target_sigma0
      << " Pa and m = " << p_.target_m << " (fit: sigma0 = " << last_fit_.sigma0
      << " Pa, m = " << last_fit_.m << "; tolerances "
      << (converged_ ? "met" : "NOT met") << ").\n"
      << "# Read by grains/material file (docs/user-guide.md, grain "
         "materials).\n";
    ctx.output.write("material.prm", [&](std::ostream &o) {
      write_grain_material(o, grains, h.str());
    });
    ctx.results()["calibration"].set("material_file", "material.prm");
  }

  void
  BondStrengthCalibration::write(RunContext &ctx) const
  {
    if (!p_.enabled)
      ctx.results().set("calibration", "not run (calibration/enabled = false)");
    else
      ctx.output.write("calibration.csv",
                       [&](std::ostream &o) { table_.write(o); });
  }
} // namespace rockfill::cases
