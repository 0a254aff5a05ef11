// Ensemble statistics (docs/physics.md §13): Student-t intervals and the
// paired t-test, with Boost.Math's Student's t distribution.
#include <cases/stats/ensemble.h>

#include <boost/math/distributions/students_t.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace rockfill::cases
{
  double
  t_quantile_975(const unsigned dof)
  {
    const boost::math::students_t t(static_cast<double>(dof));
    return boost::math::quantile(t, 0.975);
  }

  EnsembleSummary
  summarize(const std::vector<double> &values)
  {
    const double    nan = std::numeric_limits<double>::quiet_NaN();
    EnsembleSummary s;
    double          sum = 0.0;
    for (const double x : values)
      if (std::isfinite(x))
        {
          sum += x;
          ++s.n;
        }
    if (s.n == 0)
      return {0, nan, nan, nan, nan};
    s.mean    = sum / s.n;
    s.std     = nan;
    s.ci_low  = nan;
    s.ci_high = nan;
    if (s.n < 2)
      return s;
    double ss = 0.0; // two passes: no cancellation in sum x^2 - n mean^2
    for (const double x : values)
      if (std::isfinite(x))
        ss += (x - s.mean) * (x - s.mean);
    s.std             = std::sqrt(ss / (s.n - 1));
    const double half = t_quantile_975(s.n - 1) * s.std / std::sqrt(s.n);
    s.ci_low          = s.mean - half;
    s.ci_high         = s.mean + half;
    return s;
  }

  PairedDifference
  paired_difference(const std::vector<double> &x, const std::vector<double> &r)
  {
    std::vector<double> d;
    for (std::size_t k = 0; k < x.size() && k < r.size(); ++k)
      if (std::isfinite(x[k]) && std::isfinite(r[k]))
        d.push_back(x[k] - r[k]);
    PairedDifference p;
    p.difference  = summarize(d);
    p.p_value     = std::numeric_limits<double>::quiet_NaN();
    const auto &s = p.difference;
    if (s.n < 2 || !std::isfinite(s.std))
      return p;
    if (s.std == 0.0)
      {
        // every replicate differs by the same amount: certain unless 0
        p.p_value  = s.mean == 0.0 ? 1.0 : 0.0;
        p.resolved = s.mean != 0.0;
        return p;
      }
    // paired t-test: T = mean / (s / sqrt(n)), n - 1 degrees of freedom
    const double                  T = s.mean / (s.std / std::sqrt(s.n));
    const boost::math::students_t dist(static_cast<double>(s.n - 1));
    p.p_value =
      2.0 * boost::math::cdf(boost::math::complement(dist, std::abs(T)));
    p.resolved = s.ci_low > 0.0 || s.ci_high < 0.0;
    return p;
  }

  RelativeBias
  relative_bias(const std::vector<double> &x,
                const std::vector<double> &r,
                const double               tolerance)
  {
    std::vector<double> d;
    for (std::size_t k = 0; k < x.size() && k < r.size(); ++k)
      if (std::isfinite(x[k]) && std::isfinite(r[k]) && r[k] != 0.0)
        d.push_back(x[k] / r[k] - 1.0);
    RelativeBias b;
    b.bias            = summarize(d);
    b.below_tolerance = b.bias.n >= 2 && std::isfinite(b.bias.ci_low) &&
                        b.bias.ci_low > -tolerance &&
                        b.bias.ci_high < tolerance;
    if (b.bias.n >= 2 && std::isfinite(b.bias.std))
      {
        // the smallest n with t(0.975, n - 1) s / sqrt(n) < tolerance: t >
        // z = 1.959964, so it is at least (z s / tolerance)^2; from there
        // upwards one by one (t approaches z within a few steps)
        constexpr unsigned cap = 100000;
        const double       z   = 1.959963984540054;
        const double       n_z = std::pow(z * b.bias.std / tolerance, 2);
        unsigned           n   = n_z < cap ? std::max(2u, unsigned(n_z)) : cap;
        while (n < cap &&
               !(t_quantile_975(n - 1) * b.bias.std / std::sqrt(n) < tolerance))
          ++n;
        b.replicates_to_resolve = std::min(n, cap);
      }
    return b;
  }
} // namespace rockfill::cases
