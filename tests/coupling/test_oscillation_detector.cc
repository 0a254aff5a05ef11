// The growing-oscillation detector on hand-made increment sequences.
#include <coupling/oscillation_detector.h>

#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

using rockfill::coupling::OscillationDetector;

namespace
{
  // Feeds d_k = factor^k v, k = 0, 1, ..., n-1; returns the first k at
  // which the detector fires, or -1.
  int
  first_alarm(OscillationDetector &detector,
              const double         factor,
              const int            n,
              const double         amplitude = 1e-3,
              const double         floor     = 1e-9)
  {
    const std::vector<double> v = {0.6, -0.8, 0.0};
    for (int k = 0; k < n; ++k)
      {
        std::vector<double> d(v.size());
        for (std::size_t i = 0; i < v.size(); ++i)
          d[i] = amplitude * std::pow(factor, k) * v[i];
        if (detector.add(d, floor))
          return k;
      }
    return -1;
  }
} // namespace

TEST_CASE("oscillation detector: a mode amplified by -1.5 per exchange "
          "fires after the window",
          "[oscillation]")
{
  // Increment k >= 1 reverses and grows, so after increment k the run is
  // k long and grew by 1.5^k: window 6 and 1.5^6 = 11.4 >= 4 fire at k = 6.
  OscillationDetector detector(6);
  CHECK(first_alarm(detector, -1.5, 50) == 6);
  CHECK(detector.run_length() == 6);
  CHECK(detector.run_growth() == Approx(std::pow(1.5, 6)).epsilon(1e-12));

  // -1.1 per exchange: the window is full at k = 6 but the growth 1.1^k
  // reaches 4 only at k = ceil(ln 4 / ln 1.1) = 15.
  OscillationDetector slow(6);
  CHECK(first_alarm(slow, -1.1, 50) == 15);
}

TEST_CASE("oscillation detector: decaying, monotone, tiny or switched-off "
          "sequences never fire",
          "[oscillation]")
{
  OscillationDetector decaying(6), monotone(6), tiny(6), off(0);
  CHECK(first_alarm(decaying, -0.8, 200) == -1);
  CHECK(first_alarm(monotone, 1.5, 40) == -1);
  CHECK(first_alarm(off, -2.0, 40) == -1);
  // Below the floor nothing counts: 1e-3 1.5^k < 1 up to k = 17, so the
  // run starts at k = 18 and is 6 long at k = 23.
  CHECK(first_alarm(tiny, -1.5, 23, 1e-3, 1.0) == -1);
  tiny.reset();
  CHECK(first_alarm(tiny, -1.5, 40, 1e-3, 1.0) == 23);
}
