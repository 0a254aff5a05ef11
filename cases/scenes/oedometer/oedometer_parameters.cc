// The parameters of the oedometer scenes: declarations, derived values
// and the cross-checks of the schedule and the specimen.
#include <cases/input/parameter_binding.h>
#include <cases/scenes/oedometer/humidity.h>
#include <cases/scenes/oedometer/oedometer_parameters.h>

#include <cmath>
#include <sstream>

namespace rockfill::cases
{
  using dealii::ParameterHandler;
  namespace Patterns = dealii::Patterns;

  namespace
  {
    /// The schedule's order: strictly rising to its peak (loading), then
    /// strictly falling (unloading); chain stresses are loading stages.
    void
    check_schedule(const std::vector<double> &stresses,
                   const std::vector<double> &chains,
                   ErrorList                 &errors)
    {
      std::size_t peak = 0;
      for (std::size_t k = 0; k < stresses.size(); ++k)
        if (stresses[k] > stresses[peak])
          peak = k;
      for (std::size_t k = 1; k < stresses.size(); ++k)
        {
          const bool rising = k <= peak;
          if (rising ? !(stresses[k] > stresses[k - 1]) :
                       !(stresses[k] < stresses[k - 1]))
            {
              std::ostringstream m;
              m << "loading/stresses: stage " << k + 1 << " = " << stresses[k]
                << " Pa after " << stresses[k - 1]
                << " Pa is out of order; allowed: "
                << "strictly rising to the peak " << stresses[peak]
                << " Pa (loading), then strictly falling (unloading)";
              errors.add(m.str());
              break;
            }
        }
      for (const double c : chains)
        {
          bool found = false;
          for (std::size_t k = 0; k <= peak && k < stresses.size(); ++k)
            found = found || std::abs(c - stresses[k]) <= 1e-9 * c;
          if (!found)
            {
              std::ostringstream m;
              m << "loading/chain stresses: " << c
                << " Pa is not a loading stage of loading/stresses";
              errors.add(m.str());
            }
        }
    }

    /// The grains' area (each at least pi d_min^2/4) below the densest
    /// random packing of disks, about 0.82 of the cell (Berryman 1983).
    void
    check_specimen_area(const SpecimenParameters &sp, ErrorList &errors)
    {
      if (sp.source == "generate")
        {
          const double solids = sp.n_grains * M_PI * 0.25 * sp.d_min * sp.d_min;
          const double cell   = sp.width * sp.height;
          if (solids > 0.82 * cell)
            {
              std::ostringstream m;
              m << "specimen/number of grains = " << sp.n_grains
                << ": even at specimen/minimum diameter they cover "
                << solids / cell << " of the " << sp.width << " x " << sp.height
                << " m cell; allowed: at most 0.82 (random close packing of "
                   "disks)";
              errors.add(m.str());
            }
        }
    }

  } // namespace

  void
  HumidityParameters::declare(ParameterHandler &prm)
  {
    prm.enter_subsection("humidity");
    bind_parameter(
      prm,
      "relative humidity",
      relative_humidity_percent,
      "Relative humidity of the test (%); selects the bond stiffness "
      "calibrated for it (grains/bond ... stiffness is not used by this "
      "scene)",
      Patterns::Double(0.01, 100.0));
    bind_parameter(
      prm,
      "calibration",
      calibration,
      "Bond normal and shear stiffness (N/m per bond) at calibrated "
      "humidities, as RH%:stiffness (the paper's Table 4; higher suction, "
      "i.e. RH 50 %, taken as the stiffer). Other RH values are "
      "interpolated linearly in suction and refused outside the "
      "calibrated range",
      Patterns::Map(Patterns::Double(), Patterns::Double(), 1));
    bind_parameter(prm,
                   "temperature",
                   temperature,
                   "Temperature of Kelvin's law (K)",
                   Patterns::Double(200.0, 400.0));
    prm.leave_subsection();
  }

  void
  HumidityParameters::derive(ErrorList &errors)
  {
    relative_humidity = relative_humidity_percent / 100.0;
    errors.collect([&] {
      const auto cal = HumidityCalibration(calibration, temperature);
      bond_stiffness = cal.value_at(relative_humidity);
      suction        = kelvin_suction(relative_humidity, temperature);
    });
  }

  void
  LoadingParameters::declare(ParameterHandler &prm)
  {
    prm.enter_subsection("loading");
    bind_parameter(
      prm,
      "stresses",
      stresses,
      "Target axial stresses of the stages (Pa), in order: ten stages of "
      "100 kPa to 1 MPa, then unloading",
      Patterns::List(Patterns::Double(), 1));
    bind_parameter(
      prm,
      "platens",
      platens,
      "both: top and bottom platens move towards each other (the bottom "
      "mirrors the servo-controlled top); top: only the top platen moves",
      Patterns::Selection("both|top"));
    bind_parameter(prm,
                   "max speed",
                   max_speed,
                   "Speed cap of the platens (m/s; 0.01 in the paper after "
                   "its rate study)",
                   Patterns::Double(1e-9, 100.0));
    bind_parameter(prm,
                   "gain factor",
                   gain,
                   "Servo gain alpha: v = alpha (F_target - F)/(K dt)",
                   Patterns::Double(1e-6, 1.0));
    bind_parameter(prm,
                   "density scaling",
                   density_scaling,
                   "Inertial masses are this many times the real ones in "
                   "the test (1 = none; a speed knob for quasi-static tests, "
                   "see the error-against-run-time studies)",
                   Patterns::Double(1.0, 1e8));
    bind_parameter(prm,
                   "servo response time",
                   servo_response,
                   "First-order lag of the platen speed (s); 0 = the servo "
                   "speed is applied at once",
                   Patterns::Double(0.0, 10.0));
    bind_parameter(prm,
                   "stress tolerance",
                   stress_tolerance,
                   "A stage holds until |stress/target - 1| is below this...",
                   Patterns::Double(1e-6, 1.0));
    bind_parameter(prm,
                   "unbalanced ratio tolerance",
                   ratio_tolerance,
                   "... and the unbalanced-force ratio is below this",
                   Patterns::Double(1e-12, 1.0));
    bind_parameter(prm,
                   "max stage duration",
                   max_stage_duration,
                   "Longest stage (simulated s); a stage ended by it is "
                   "reported as not in equilibrium",
                   Patterns::Double(1e-6, 1e6));
    bind_parameter(prm,
                   "save specimen",
                   save_specimen,
                   "Write the generated specimen to specimen.txt (read it "
                   "back with specimen/source = file)",
                   Patterns::Bool());
    bind_parameter(
      prm,
      "chain stresses",
      chain_stresses,
      "Loading stages whose contact-force chains are plotted (Pa; the "
      "paper's Figure 7)",
      Patterns::List(Patterns::Double()));
    prm.leave_subsection();
    prm.enter_subsection("recording");
    bind_parameter(prm,
                   "history interval",
                   history_interval,
                   "Simulated time between history rows (s)",
                   Patterns::Double(1e-9, 1e6));
    prm.leave_subsection();
  }

  void
  OedometerParameters::declare(ParameterHandler &prm)
  {
    integration.declare(prm);
    contact.declare(prm, "member-member contacts in the test");
    walls.declare(prm, "walls", "member-wall contacts in the test");
    grains.declare(prm);
    specimen.declare(prm);
    humidity.declare(prm);
    loading.declare(prm);
  }

  namespace
  {
    /// A grain material is calibrated at one bond stiffness: the one the
    /// scene's humidity gives (the oedometer's bonds take the humidity's).
    void
    check_material_humidity(const GrainSceneParameters &grains,
                            const HumidityParameters   &humidity,
                            ErrorList                  &errors)
    {
      if (grains.material_file.empty() || !(humidity.bond_stiffness > 0.0))
        return;
      const double k    = humidity.bond_stiffness;
      const bool   same = grains.stiffness_unit == "per bond" &&
                        std::abs(grains.normal_stiffness / k - 1.0) <= 1e-9 &&
                        std::abs(grains.shear_stiffness / k - 1.0) <= 1e-9;
      if (!same)
        {
          std::ostringstream m;
          m << "grains/material file = " << grains.material_file
            << " was calibrated at bond stiffness " << grains.normal_stiffness
            << " N/m (" << grains.stiffness_unit << "); humidity/relative "
            << "humidity = " << humidity.relative_humidity_percent << " gives "
            << k
            << " N/m per bond: use the material calibrated at this "
               "humidity";
          errors.add(m.str());
        }
    }
  } // namespace

  void
  OedometerParameters::parse(ErrorList &errors)
  {
    errors.collect([&] { grains.check(true); });
    errors.collect([&] { specimen.check(); });
    loading.both_platens = loading.platens == "both";
    check_schedule(loading.stresses, loading.chain_stresses, errors);
    check_specimen_area(specimen, errors);
    for (const double s : loading.stresses)
      if (!(s > 0.0))
        errors.add("loading/stresses: " + std::to_string(s) +
                   " Pa is not positive");
    humidity.derive(errors);
    check_material_humidity(grains, humidity, errors);
    specimen.prep.both_platens   = loading.both_platens;
    specimen.prep.servo_gain     = loading.gain;
    specimen.prep.servo_response = loading.servo_response;
  }
} // namespace rockfill::cases
