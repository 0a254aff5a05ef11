// Kelvin suction and the humidity calibration against hand values.
#include <cases/input/input_error.h>
#include <cases/scenes/oedometer/humidity.h>

#include <catch2/catch.hpp>

#include <cmath>

using namespace rockfill::cases;

TEST_CASE("Kelvin suction against the table of docs/physics.md §7",
          "[humidity]")
{
  CHECK(kelvin_suction(1.0) == 0.0);
  CHECK(kelvin_suction(0.99) == Approx(1.36e6).epsilon(0.005));
  CHECK(kelvin_suction(0.90) == Approx(14.2e6).epsilon(0.005));
  CHECK(kelvin_suction(0.50) == Approx(93.6e6).epsilon(0.001));
  CHECK(kelvin_suction(0.10) == Approx(311e6).epsilon(0.002));
}

TEST_CASE("bond stiffness interpolated in suction, refused outside",
          "[humidity]")
{
  const HumidityCalibration c({{100.0, 0.95e8}, {50.0, 1.1e8}});
  CHECK(c.value_at(1.0) == Approx(0.95e8));
  CHECK(c.value_at(0.5) == Approx(1.1e8));
  // RH = 75 %: psi = 38.9 MPa of 93.6 MPa -> 0.95e8 + 0.4156 x 0.15e8
  const double f = std::log(0.75) / std::log(0.5);
  CHECK(c.value_at(0.75) == Approx(0.95e8 + f * 0.15e8).epsilon(1e-12));
  CHECK_THROWS_AS(c.value_at(0.3), InputError);
  // a malformed text is refused by the scene's pattern (the bad-input
  // corpus: oedometer_malformed_calibration.prm); out-of-range points here
  using Points = std::map<double, double>;
  CHECK_THROWS_AS(HumidityCalibration(Points{{100.0, -0.95e8}}), InputError);
  CHECK_THROWS_AS(HumidityCalibration(Points{{130.0, 1e8}}), InputError);
  CHECK_THROWS_AS(HumidityCalibration(Points{}), InputError);
}
