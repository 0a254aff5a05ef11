// Kelvin suction and the humidity calibration of bond stiffness.
#include <cases/scenes/oedometer/humidity.h>

#include <cases/input/input_error.h>

#include <algorithm>
#include <cmath>
#include <sstream>

namespace rockfill::cases
{
  double
  kelvin_suction(const double rh, const double T)
  {
    // psi = -(rho_w R T / M_w) ln(RH)   (docs/physics.md §7)
    constexpr double rho_w = 998.2, R = 8.3145, M_w = 0.018015;
    return -(rho_w * R * T / M_w) * std::log(rh);
  }

  HumidityCalibration::HumidityCalibration(
    const std::map<double, double> &points,
    const double                    T)
      : temperature_(T)
  {
    for (const auto &[rh_percent, v] : points)
      {
        if (!(rh_percent > 0.0 && rh_percent <= 100.0) || !(v > 0.0))
          {
            std::ostringstream m;
            m << "humidity/calibration: '" << rh_percent << ":" << v
              << "' is not 'RH%:value' with 0 < RH <= 100 and value > 0";
            throw InputError(m.str());
          }
        points_.push_back({rh_percent / 100.0, v});
      }
    if (points_.empty())
      throw InputError("humidity/calibration: no calibration point given");
    // by suction: RH descending
    std::sort(points_.begin(),
              points_.end(),
              [](const Point &a, const Point &b) {
                return a.relative_humidity > b.relative_humidity;
              });
  }

  double
  HumidityCalibration::min_relative_humidity() const
  {
    return points_.back().relative_humidity;
  }

  double
  HumidityCalibration::max_relative_humidity() const
  {
    return points_.front().relative_humidity;
  }

  double
  HumidityCalibration::value_at(const double rh) const
  {
    const double lo = min_relative_humidity(), hi = max_relative_humidity();
    if (rh < lo * (1 - 1e-12) || rh > hi * (1 + 1e-12))
      {
        std::ostringstream msg;
        msg << "humidity/relative humidity = " << 100 * rh
            << " % is outside the calibrated range " << 100 * lo << " - "
            << 100 * hi << " % (humidity/calibration)";
        throw InputError(msg.str());
      }
    if (points_.size() == 1)
      return points_.front().value;
    const double psi = kelvin_suction(rh, temperature_);
    for (std::size_t k = 0; k + 1 < points_.size(); ++k)
      {
        const double p0 =
          kelvin_suction(points_[k].relative_humidity, temperature_);
        const double p1 =
          kelvin_suction(points_[k + 1].relative_humidity, temperature_);
        if (psi <= p1 || k + 2 == points_.size())
          {
            // linear in suction between the two calibrated points
            const double f = (p1 > p0) ? (psi - p0) / (p1 - p0) : 0.0;
            return points_[k].value +
                   std::clamp(f, 0.0, 1.0) *
                     (points_[k + 1].value - points_[k].value);
          }
      }
    return points_.back().value;
  }
} // namespace rockfill::cases
