// The oscillation detector on hand-made increment sequences.
#include <coupling/oscillation_detector.h>

#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

using rockfill::coupling::OscillationDetector;
using Verdict = OscillationDetector::Verdict;

namespace
{
  // Feeds d_k = amplitude factor^k v, k = 0, 1, ..., n-1, with the given
  // reference size of U; returns the first k at which the detector fires
  // (and what it found), or -1.
  std::pair<int, Verdict>
  first_alarm(OscillationDetector &detector,
              const double         factor,
              const int            n,
              const double         amplitude = 1e-3,
              const double         floor     = 1e-9,
              const double         reference = 1e9)
  {
    const std::vector<double> v = {0.6, -0.8, 0.0};
    for (int k = 0; k < n; ++k)
      {
        std::vector<double> d(v.size());
        for (std::size_t i = 0; i < v.size(); ++i)
          d[i] = amplitude * std::pow(factor, k) * v[i];
        const Verdict verdict = detector.add(d, floor, reference);
        if (verdict != Verdict::none)
          return {k, verdict};
      }
    return {-1, Verdict::none};
  }
} // namespace

TEST_CASE("oscillation detector: a mode amplified by -1.5 per exchange "
          "fires after the window",
          "[oscillation]")
{
  // Increment k >= 1 reverses and grows, so after increment k the run is
  // k long and grew by 1.5^k: window 6 and 1.5^6 = 11.4 >= 4 fire at k = 6.
  OscillationDetector detector(6);
  CHECK(first_alarm(detector, -1.5, 50) == std::make_pair(6, Verdict::growing));
  CHECK(detector.run_length() == 6);
  CHECK(detector.run_growth() == Approx(std::pow(1.5, 6)).epsilon(1e-12));

  // -1.1 per exchange: the window is full at k = 6 but the growth 1.1^k
  // reaches 4 only at k = ceil(ln 4 / ln 1.1) = 15.
  OscillationDetector slow(6);
  CHECK(first_alarm(slow, -1.1, 50) == std::make_pair(15, Verdict::growing));
}

TEST_CASE("oscillation detector: a flip-flop of the size of U fires after "
          "twice the window",
          "[oscillation]")
{
  // d_k = (-1)^k v with U alternating between 0 and v (reference |v|):
  // from k = 1 every increment reverses with |d| = reference, so the run
  // is k long and 2 x 6 is reached at k = 12.
  OscillationDetector detector(6);
  CHECK(first_alarm(detector, -1.0, 50, 1e-3, 1e-9, 1e-3) ==
        std::make_pair(12, Verdict::sustained));
  CHECK(detector.sustained_length() == 12);
  // the same flip-flop, small against U (|d| = |U|/10): never
  OscillationDetector small(6);
  CHECK(first_alarm(small, -1.0, 200, 1e-3, 1e-9, 1e-2).first == -1);
}

TEST_CASE("oscillation detector: decaying, monotone, tiny or switched-off "
          "sequences never fire",
          "[oscillation]")
{
  OscillationDetector decaying(6), monotone(6), tiny(6), off(0);
  CHECK(first_alarm(decaying, -0.8, 200, 1e-3, 1e-9, 1e-3).first == -1);
  CHECK(first_alarm(monotone, 1.5, 40, 1e-3, 1e-9, 1e-3).first == -1);
  CHECK(first_alarm(off, -2.0, 40, 1e-3, 1e-9, 1e-3).first == -1);
  // Below the floor nothing counts: 1e-3 1.5^k < 1 up to k = 17, so the
  // growing run starts at k = 18 and is 6 long at k = 23.
  CHECK(first_alarm(tiny, -1.5, 23, 1e-3, 1.0).first == -1);
  tiny.reset();
  CHECK(first_alarm(tiny, -1.5, 40, 1e-3, 1.0) ==
        std::make_pair(23, Verdict::growing));
}
