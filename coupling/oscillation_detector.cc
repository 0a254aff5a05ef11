// Growing- and sustained-oscillation detector of the staggered coupling.
#include <coupling/oscillation_detector.h>

#include <cmath>

namespace rockfill::coupling
{
  OscillationDetector::OscillationDetector(const unsigned int window,
                                           const double       growth)
      : window(window)
      , growth(growth)
  {
  }

  void
  OscillationDetector::reset()
  {
    run            = 0;
    sustained_run  = 0;
    run_start_norm = 0;
    last_norm      = 0;
    previous.clear();
  }

  double
  OscillationDetector::run_growth() const
  {
    return run > 0 && run_start_norm > 0 ? last_norm / run_start_norm : 1.0;
  }

  OscillationDetector::Verdict
  OscillationDetector::add(const std::vector<double> &d,
                           const double               floor,
                           const double               reference)
  {
    double     norm2 = 0, dot = 0;
    const bool comparable = previous.size() == d.size();
    for (std::size_t i = 0; i < d.size(); ++i)
      {
        norm2 += d[i] * d[i];
        if (comparable)
          dot += d[i] * previous[i];
      }
    const double norm = std::sqrt(norm2);
    // more than 120 degrees from the last increment, and not noise
    const bool reverses =
      comparable && norm >= floor && dot < -0.5 * norm * last_norm;
    if (reverses && norm > last_norm)
      {
        if (run == 0)
          run_start_norm = last_norm;
        ++run;
      }
    else
      run = 0;
    if (reverses && norm >= 0.5 * reference)
      ++sustained_run;
    else
      sustained_run = 0;
    previous  = d;
    last_norm = norm;
    if (window == 0)
      return Verdict::none;
    if (run >= window && run_growth() >= growth)
      return Verdict::growing;
    if (sustained_run >= 2 * window)
      return Verdict::sustained;
    return Verdict::none;
  }
} // namespace rockfill::coupling
