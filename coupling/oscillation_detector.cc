// Growing-oscillation detector of the staggered coupling.
#include <coupling/oscillation_detector.h>

#include <cmath>

namespace rockfill::coupling
{
  OscillationDetector::OscillationDetector(const unsigned int window,
                                           const double       growth)
    : window(window)
    , growth(growth)
  {}

  void
  OscillationDetector::reset()
  {
    run            = 0;
    run_start_norm = 0;
    last_norm      = 0;
    previous.clear();
  }

  double
  OscillationDetector::run_growth() const
  {
    return run > 0 && run_start_norm > 0 ? last_norm / run_start_norm : 1.0;
  }

  bool
  OscillationDetector::add(const std::vector<double> &d, const double floor)
  {
    double norm2 = 0, dot = 0;
    const bool comparable = previous.size() == d.size();
    for (std::size_t i = 0; i < d.size(); ++i)
      {
        norm2 += d[i] * d[i];
        if (comparable)
          dot += d[i] * previous[i];
      }
    const double norm = std::sqrt(norm2);
    // reverses (more than 120 degrees from the last increment) and grows
    const bool reverses_and_grows = comparable && norm >= floor &&
                                    norm > last_norm &&
                                    dot < -0.5 * norm * last_norm;
    if (reverses_and_grows)
      {
        if (run == 0)
          run_start_norm = last_norm;
        ++run;
      }
    else
      run = 0;
    previous  = d;
    last_norm = norm;
    return window > 0 && run >= window && run_growth() >= growth;
  }
} // namespace rockfill::coupling
