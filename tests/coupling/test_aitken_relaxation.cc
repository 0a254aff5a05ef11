// Aitken's dynamic relaxation factor against hand-computed sequences.
#include <coupling/aitken_relaxation.h>

#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

using rockfill::coupling::AitkenRelaxation;

TEST_CASE("aitken: on a linear scalar map the second factor is 1/(1+a) "
          "and lands on the fixed point",
          "[aitken]")
{
  // G(u) = -a u + b, a = 3, b = 4: fixed point u* = b/(1+a) = 1.
  // u0 = 0, omega_0 = 0.5: r0 = 4, u1 = 2; r1 = G(2) - 2 = -4;
  // omega_1 = -0.5 * 4 * (-8) / 64 = 0.25 = 1/(1+a); u2 = 2 - 1 = 1 = u*.
  const double     a = 3, b = 4;
  auto             G = [&](const double u) { return -a * u + b; };
  AitkenRelaxation aitken(0.5, 0.01, 1.0);
  double           u  = 0;
  const double     w0 = aitken.next({G(u) - u});
  CHECK(w0 == 0.5);
  u += w0 * (G(u) - u);
  CHECK(u == 2.0);
  const double w1 = aitken.next({G(u) - u});
  CHECK(w1 == Approx(1.0 / (1.0 + a)).epsilon(1e-15));
  u += w1 * (G(u) - u);
  CHECK(u == Approx(b / (1 + a)).epsilon(1e-15));
  CHECK(aitken.last() == w1);
}

TEST_CASE("aitken: vector residuals, the bounds, and the drift and shape "
          "guards",
          "[aitken]")
{
  // r0 = (1, 2), r1 = (-1, -1) (cos^2 = 9/10): r0.(r1 - r0) = 1(-2) +
  // 2(-3) = -8, |r1 - r0|^2 = 4 + 9 = 13: omega_1 = -omega_0 (-8/13) =
  // 4/13 for omega_0 = 0.5.
  {
    AitkenRelaxation aitken(0.5, 0.01, 1.0);
    aitken.next({1.0, 2.0});
    CHECK(aitken.next({-1.0, -1.0}) == Approx(4.0 / 13.0).epsilon(1e-15));
  }
  // a = 0.1: the unbounded factor 1/1.1 is clamped to the maximum 0.5
  {
    AitkenRelaxation aitken(0.3, 0.01, 0.5);
    double           u = 0;
    auto             G = [](const double x) { return -0.1 * x + 1.0; };
    u += aitken.next({G(u) - u}) * (G(u) - u);
    CHECK(aitken.next({G(u) - u}) == 0.5);
  }
  // a = 1000: 1/1001 is clamped to the minimum 0.01
  {
    AitkenRelaxation aitken(0.5, 0.01, 1.0);
    double           u = 0;
    auto             G = [](const double x) { return -1000 * x + 1.0; };
    u += aitken.next({G(u) - u}) * (G(u) - u);
    CHECK(aitken.next({G(u) - u}) == 0.01);
  }
  // equal residuals (a steady drift) carry no information: omega is kept
  {
    AitkenRelaxation aitken(0.5, 0.01, 1.0);
    aitken.next({1.0, -2.0});
    CHECK(aitken.next({1.0, -2.0}) == 0.5);
    aitken.reset();
    CHECK(aitken.next({7.0, 7.0}) == 0.5);
  }
  // drift guard: r1 = 1.2 r0 (grew along itself) gives the raw factor
  // -0.5 * 1 * 0.2 / 0.04 = -2.5 < 0: kept
  {
    AitkenRelaxation aitken(0.5, 0.01, 1.0);
    aitken.next({1.0, 0.0});
    CHECK(aitken.next({1.2, 0.0}) == 0.5);
  }
  // shape guard: r1 orthogonal to r0 (|cos| < 1/2) would halve omega
  // (raw -0.5 * (-1)/2 = 0.25); it carries no secant information: kept
  {
    AitkenRelaxation aitken(0.5, 0.01, 1.0);
    aitken.next({1.0, 0.0});
    CHECK(aitken.next({0.0, 1.0}) == 0.5);
    // at 60 degrees (|cos| = 1/2) it is used: r0 = (1, 0), r1 = (1/2, s),
    // s = sqrt(3)/2: r0.(r1 - r0) = -1/2, |r1 - r0|^2 = 1/4 + 3/4 = 1,
    // omega = 0.5 * 0.5 = 0.25
    AitkenRelaxation at60(0.5, 0.01, 1.0);
    at60.next({1.0, 0.0});
    CHECK(at60.next({0.5, std::sqrt(3.0) / 2}) == Approx(0.25).epsilon(1e-12));
  }
  CHECK_THROWS_AS(AitkenRelaxation(0.5, 0.6, 1.0), std::invalid_argument);
}
