// Relative humidity, suction (Kelvin's law) and the bond stiffness
// calibrated for a humidity condition.
#pragma once

#include <map>
#include <string>
#include <vector>

namespace rockfill::cases
{
  /**
   * @brief Total suction from Kelvin's law, psi = -(rho_w R T / M_w) ln(RH)
   * (docs/physics.md §7), in Pa; RH as a fraction in (0, 1], T in K.
   * rho_w = 998.2 kg/m^3, R = 8.3145 J/(mol K), M_w = 0.018015 kg/mol
   * (135.05 MPa prefactor at 20 °C).
   */
  double
  kelvin_suction(double relative_humidity, double temperature_K = 293.15);

  /**
   * @brief Bond stiffness calibrated at some humidity conditions, and
   * interpolated between them.
   *
   * The interpolation is linear in suction psi (equivalently in ln RH,
   * Kelvin), not in log-suction: the saturated condition RH = 100 % has
   * psi = 0, where log-suction is undefined. Outside the calibrated range
   * the stiffness is refused (InputError naming the range).
   */
  class HumidityCalibration
  {
  public:
    struct Point
    {
      double relative_humidity; ///< fraction
      double value;             ///< the calibrated quantity
    };

    /// Points RH% -> value (at least one; 0 < RH <= 100, value > 0:
    /// InputError otherwise), as the scene's `humidity/calibration` map.
    explicit HumidityCalibration(const std::map<double, double> &points,
                                 double temperature_K = 293.15);

    /// The value at a relative humidity (fraction).
    double
    value_at(double relative_humidity) const;

    double
    min_relative_humidity() const;
    double
    max_relative_humidity() const;

  private:
    std::vector<Point> points_; ///< sorted by suction (RH descending)
    double             temperature_ = 293.15;
  };
} // namespace rockfill::cases
