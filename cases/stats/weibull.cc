// Weibull fits, Kolmogorov-Smirnov test, size effect (docs/physics.md §6).
#include <cases/stats/weibull.h>

#include <boost/math/distributions/normal.hpp>
#include <boost/math/distributions/students_t.hpp>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <stdexcept>

namespace rockfill::cases
{
  PlottingPosition
  plotting_position_from_string(const std::string &s)
  {
    if (s == "mean rank")
      return PlottingPosition::mean_rank;
    if (s == "median rank")
      return PlottingPosition::median_rank;
    if (s == "hazen")
      return PlottingPosition::hazen;
    throw std::invalid_argument("unknown plotting position '" + s + "'");
  }

  std::string
  to_string(const PlottingPosition p)
  {
    switch (p)
      {
        case PlottingPosition::mean_rank:
          return "mean rank: S_i = 1 - i/(N+1)";
        case PlottingPosition::median_rank:
          return "median rank: S_i = 1 - (i-0.3)/(N+0.4)";
        default:
          return "Hazen: S_i = 1 - (i-0.5)/N";
      }
  }

  double
  survival_at_rank(const unsigned i, const unsigned n, const PlottingPosition p)
  {
    switch (p)
      {
        case PlottingPosition::mean_rank:
          return 1.0 - static_cast<double>(i) / (n + 1.0);
        case PlottingPosition::median_rank:
          return 1.0 - (i - 0.3) / (n + 0.4);
        default:
          return 1.0 - (i - 0.5) / n;
      }
  }

  namespace
  {
    void
    check_sample(const std::vector<double> &s)
    {
      if (s.size() < 3)
        throw std::invalid_argument(
          "Weibull statistics need at least 3 values");
      for (const double v : s)
        if (!(v > 0.0) || !std::isfinite(v))
          throw std::invalid_argument("Weibull statistics need positive, "
                                      "finite values");
    }

    double
    t_quantile_975(const unsigned dof)
    {
      boost::math::students_t t(dof);
      return boost::math::quantile(t, 0.975);
    }
  } // namespace

  namespace
  {
    /// regression estimates (m, sigma0) only
    std::pair<double, double>
    regression_estimate(std::vector<double> s, const PlottingPosition pp)
    {
      std::sort(s.begin(), s.end());
      const unsigned      n  = s.size();
      double              xm = 0, ym = 0;
      std::vector<double> x(n), y(n);
      for (unsigned i = 0; i < n; ++i)
        {
          x[i] = std::log(s[i]);
          y[i] = std::log(std::log(1.0 / survival_at_rank(i + 1, n, pp)));
          xm += x[i] / n;
          ym += y[i] / n;
        }
      double sxx = 0, sxy = 0;
      for (unsigned i = 0; i < n; ++i)
        {
          sxx += (x[i] - xm) * (x[i] - xm);
          sxy += (x[i] - xm) * (y[i] - ym);
        }
      const double b = sxy / sxx, a = ym - b * xm;
      return {b, std::exp(-a / b)};
    }

    /// (m_hat, m_hat ln sigma0_hat) of the regression on one sample of the
    /// standard law (sigma0 = m = 1), drawn already sorted: the order
    /// statistics of the unit exponential, E_(i) = sum_{j<=i} Z_j/(n-j+1)
    /// (Renyi 1953), so no sort is needed. yc: the centred ranks' y.
    std::pair<double, double>
    standard_pivots(const std::vector<double> &yc,
                    const double               ym,
                    std::mt19937_64           &rng,
                    std::vector<double>       &x)
    {
      std::exponential_distribution<double> z;
      const std::size_t                     n = yc.size();
      double                                e = 0.0, xm = 0.0;
      for (std::size_t i = 0; i < n; ++i)
        {
          e += z(rng) / static_cast<double>(n - i);
          x[i] = std::log(e);
          xm += x[i];
        }
      xm /= n;
      double sxx = 0.0, sxy = 0.0;
      for (std::size_t i = 0; i < n; ++i)
        {
          sxx += (x[i] - xm) * (x[i] - xm);
          sxy += (x[i] - xm) * yc[i];
        }
      const double b = sxy / sxx;
      return {b, b * xm - ym}; // b ln(sigma0_hat) = b (xm - ym/b)
    }

    /**
     * 95 % intervals of a regression fit from the pivotal quantities of
     * the Weibull law (Thoman, Bain & Antle 1969): m_hat/m and
     * m_hat ln(sigma0_hat/sigma0) have distributions free of (sigma0, m),
     * estimated from 1000 samples of the standard law (seeded: the same
     * data give the same intervals, on any number of threads; O(n) per
     * sample, so 20 000 values take ~0.3 s on one core). The textbook OLS
     * errors are not used: the residuals of ranked data are correlated and they
     * cover the truth in only ~25-40 % of samples (measured,
     * tests/cases/stats/test_weibull.cc).
     */
    void
    pivotal_intervals(WeibullFit            &f,
                      const unsigned         n,
                      const PlottingPosition pp)
    {
      const int           B = 1000;
      std::vector<double> ratio(B), shift(B), yc(n);
      double              ym = 0.0;
      for (unsigned i = 0; i < n; ++i)
        {
          yc[i] = std::log(std::log(1.0 / survival_at_rank(i + 1, n, pp)));
          ym += yc[i] / n;
        }
      for (double &v : yc)
        v -= ym;
        // each sample its own seeded stream: the same intervals on any
        // number of threads
#ifdef ROCKFILL_WITH_OPENMP
#pragma omp parallel
#endif
      {
        std::vector<double> x(n);
#ifdef ROCKFILL_WITH_OPENMP
#pragma omp for schedule(static)
#endif
        for (int k = 0; k < B; ++k)
          {
            std::seed_seq   seed{0x5eedu, n, static_cast<unsigned>(k)};
            std::mt19937_64 rng(seed);
            std::tie(ratio[k], shift[k]) = standard_pivots(yc, ym, rng, x);
          }
      }
      std::sort(ratio.begin(), ratio.end());
      std::sort(shift.begin(), shift.end());
      const auto q = [&](const std::vector<double> &v, const double p) {
        return v[static_cast<std::size_t>(p * (B - 1))];
      };
      f.m_low       = f.m / q(ratio, 0.975);
      f.m_high      = f.m / q(ratio, 0.025);
      f.sigma0_low  = f.sigma0 * std::exp(-q(shift, 0.975) / f.m);
      f.sigma0_high = f.sigma0 * std::exp(-q(shift, 0.025) / f.m);
    }
  } // namespace

  WeibullFit
  weibull_regression(std::vector<double> s, const PlottingPosition pp)
  {
    check_sample(s);
    if (*std::min_element(s.begin(), s.end()) ==
        *std::max_element(s.begin(), s.end()))
      throw std::invalid_argument("Weibull regression: all values are equal");
    WeibullFit f;
    f.method                = "regression";
    std::tie(f.m, f.sigma0) = regression_estimate(s, pp);
    // R^2 of the line through the ranked points
    std::sort(s.begin(), s.end());
    const unsigned      n  = s.size();
    double              xm = 0, ym = 0, sxx = 0, sxy = 0, syy = 0;
    std::vector<double> x(n), y(n);
    for (unsigned i = 0; i < n; ++i)
      {
        x[i] = std::log(s[i]);
        y[i] = std::log(std::log(1.0 / survival_at_rank(i + 1, n, pp)));
        xm += x[i] / n;
        ym += y[i] / n;
      }
    for (unsigned i = 0; i < n; ++i)
      {
        sxx += (x[i] - xm) * (x[i] - xm);
        sxy += (x[i] - xm) * (y[i] - ym);
        syy += (y[i] - ym) * (y[i] - ym);
      }
    f.r_squared = sxy * sxy / (sxx * syy);
    pivotal_intervals(f, n, pp);
    return f;
  }

  WeibullFit
  weibull_maximum_likelihood(const std::vector<double> &s)
  {
    check_sample(s);
    const unsigned n = s.size();
    // work with s/s_ref for conditioning; s_ref the geometric mean
    double mean_ln = 0.0;
    for (const double v : s)
      mean_ln += std::log(v);
    mean_ln /= n;
    const double        ref = std::exp(mean_ln);
    std::vector<double> z(n), lz(n);
    for (unsigned i = 0; i < n; ++i)
      {
        z[i]  = s[i] / ref;
        lz[i] = std::log(z[i]); // mean(lz) = 0
      }
    // the start: the regression slope (without its bootstrap intervals)
    double m = regression_estimate(s, PlottingPosition::mean_rank).first;
    if (!(m > 0.0))
      m = 1.0;
    // g(m) = sum z^m ln z / sum z^m - 1/m - mean(ln z)
    for (int it = 0; it < 200; ++it)
      {
        double s0 = 0.0, s1 = 0.0, s2 = 0.0;
        for (unsigned i = 0; i < n; ++i)
          {
            const double zm = std::pow(z[i], m);
            s0 += zm;
            s1 += zm * lz[i];
            s2 += zm * lz[i] * lz[i];
          }
        const double g    = s1 / s0 - 1.0 / m;
        const double dg   = s2 / s0 - (s1 / s0) * (s1 / s0) + 1.0 / (m * m);
        double       step = g / dg;
        // damped Newton: stay positive
        while (m - step <= 0.0)
          step *= 0.5;
        m -= step;
        if (std::abs(step) < 1e-14 * m)
          break;
      }
    double mean_zm = 0.0;
    for (unsigned i = 0; i < n; ++i)
      mean_zm += std::pow(z[i], m);
    mean_zm /= n;
    const double eta = ref * std::pow(mean_zm, 1.0 / m);

    // observed information in (m, t = ln eta), which is well conditioned:
    // log L = n ln m - n m t + (m-1) sum ln s - sum u, u = exp(m (ln s - t))
    //   d2/dm2 = -n/m^2 - sum u l^2,  d2/dt2 = -m^2 sum u,
    //   d2/dm dt = -n + sum u + m sum u l,   l = ln s - t
    double su = 0.0, sul = 0.0, sull = 0.0;
    for (const double v : s)
      {
        const double l = std::log(v / eta), u = std::exp(m * l);
        su += u;
        sul += u * l;
        sull += u * l * l;
      }
    const double h_mm = -(n / (m * m)) - sull;
    const double h_tt = -m * m * su;
    const double h_mt = -static_cast<double>(n) + su + m * sul;
    // covariance = (-H)^{-1}
    const double              det   = h_mm * h_tt - h_mt * h_mt;
    const double              var_m = -h_tt / det, var_t = -h_mm / det;
    const boost::math::normal unit;
    const double              zq = boost::math::quantile(unit, 0.975);
    WeibullFit                f;
    f.method = "maximum likelihood";
    f.m      = m;
    f.sigma0 = eta;
    // log-scale intervals: sd(ln x) = sd(x)/x
    f.m_low       = m * std::exp(-zq * std::sqrt(var_m) / m);
    f.m_high      = m * std::exp(zq * std::sqrt(var_m) / m);
    f.sigma0_low  = eta * std::exp(-zq * std::sqrt(var_t));
    f.sigma0_high = eta * std::exp(zq * std::sqrt(var_t));
    return f;
  }

  double
  weibull_cdf(const double s, const double sigma0, const double m)
  {
    return s <= 0.0 ? 0.0 : 1.0 - std::exp(-std::pow(s / sigma0, m));
  }

  double
  ks_statistic(std::vector<double> x, const double sigma0, const double m)
  {
    std::sort(x.begin(), x.end());
    const double n = x.size();
    double       d = 0.0;
    for (std::size_t i = 0; i < x.size(); ++i)
      {
        const double F = weibull_cdf(x[i], sigma0, m);
        d              = std::max({d, (i + 1) / n - F, F - i / n});
      }
    return d;
  }

  namespace
  {
    using Matrix = std::vector<double>; // row-major m x m

    void
    mat_mul(const Matrix &A, const Matrix &B, Matrix &C, const int m)
    {
      for (int i = 0; i < m; ++i)
        for (int j = 0; j < m; ++j)
          {
            double s = 0.0;
            for (int k = 0; k < m; ++k)
              s += A[i * m + k] * B[k * m + j];
            C[i * m + j] = s;
          }
    }

    // V = A^n with a power-of-ten exponent kept in eV (MTW's mPower)
    void
    mat_pow(const Matrix  &A,
            const int      eA,
            Matrix        &V,
            int           &eV,
            const int      m,
            const unsigned n)
    {
      if (n == 1)
        {
          V  = A;
          eV = eA;
          return;
        }
      mat_pow(A, eA, V, eV, m, n / 2);
      Matrix B(m * m);
      mat_mul(V, V, B, m);
      int eB = 2 * eV;
      if (n % 2 == 0)
        {
          V  = B;
          eV = eB;
        }
      else
        {
          mat_mul(A, B, V, m);
          eV = eA + eB;
        }
      if (V[(m / 2) * m + m / 2] > 1e140)
        {
          for (double &v : V)
            v *= 1e-140;
          eV += 140;
        }
    }
  } // namespace

  KsMethod
  ks_method(const unsigned n)
  {
    return n <= ks_exact_max_n ? KsMethod::exact : KsMethod::asymptotic;
  }

  std::string
  to_string(const KsMethod method)
  {
    return method == KsMethod::exact ?
             "exact (Marsaglia, Tsang & Wang 2003)" :
             "asymptotic (Kolmogorov's limit at (sqrt(n) + 0.12 + "
             "0.11/sqrt(n)) D, Stephens 1970)";
  }

  double
  ks_cdf_exact(const unsigned n, const double d)
  {
    const double nd = n * d;
    if (d <= 0.5 / n)
      return 0.0;
    if (d <= 1.0 / n)
      {
        // n! (2d - 1/n)^n
        double v = 1.0;
        for (unsigned i = 1; i <= n; ++i)
          v *= i * (2.0 * d - 1.0 / n);
        return v;
      }
    if (d >= 1.0)
      return 1.0;
    if (d >= 1.0 - 1.0 / n)
      return 1.0 - 2.0 * std::pow(1.0 - d, n);
    // Massart (1990): 1 - P(D_n < d) <= 2 exp(-2 n d^2) < 2^-53 for
    // n d^2 > 27 ln 2 = 18.71: 1 to double precision. This bounds the
    // matrix size to ~8.7 sqrt(n) (a poor fit of many values would
    // otherwise cost a matrix of order 2 n d).
    if (nd * d > 18.72)
      return 1.0;

    // Marsaglia, Tsang & Wang (2003)
    const int    k = static_cast<int>(nd) + 1;
    const int    m = 2 * k - 1;
    const double h = k - nd;
    Matrix       H(m * m);
    for (int i = 0; i < m; ++i)
      for (int j = 0; j < m; ++j)
        H[i * m + j] = (i - j + 1 < 0) ? 0.0 : 1.0;
    for (int i = 0; i < m; ++i)
      {
        H[i * m + 0] -= std::pow(h, i + 1);
        H[(m - 1) * m + i] -= std::pow(h, m - i);
      }
    H[(m - 1) * m + 0] +=
      (2.0 * h - 1.0 > 0.0 ? std::pow(2.0 * h - 1.0, m) : 0.0);
    for (int i = 0; i < m; ++i)
      for (int j = 0; j < m; ++j)
        if (i - j + 1 > 0)
          for (int g = 1; g <= i - j + 1; ++g)
            H[i * m + j] /= g;
    Matrix Q;
    int    eQ = 0;
    mat_pow(H, 0, Q, eQ, m, n);
    double s = Q[(k - 1) * m + (k - 1)];
    for (unsigned i = 1; i <= n; ++i)
      {
        s = s * i / n;
        if (s < 1e-140)
          {
            s *= 1e140;
            eQ -= 140;
          }
      }
    return s * std::pow(10.0, eQ);
  }

  double
  kolmogorov_cdf(const double x)
  {
    if (x <= 0.0)
      return 0.0;
    // small x: K(x) is tiny and the terms of the alternating series
    // cancel, so the dual (Jacobi theta) form, which converges fast there,
    // K(x) = sqrt(2 pi)/x sum_{k>=1} exp(-(2k-1)^2 pi^2 / (8 x^2))
    // (the split at 1.18 as in Press et al., Numerical Recipes, 3rd ed.,
    // §6.14.12)
    const double pi = 3.14159265358979323846;
    double       s  = 0.0;
    if (x < 1.18)
      {
        for (int k = 1; k <= 20; ++k)
          s += std::exp(-(2 * k - 1) * (2 * k - 1) * pi * pi / (8 * x * x));
        return std::sqrt(2.0 * pi) / x * s;
      }
    for (int k = 1; k <= 100; ++k)
      {
        const double t = std::exp(-2.0 * k * k * x * x);
        s += (k % 2 ? t : -t);
        if (t < 1e-17)
          break;
      }
    return 1.0 - 2.0 * s;
  }

  double
  ks_cdf_asymptotic(const unsigned n, const double d)
  {
    if (d <= 0.5 / n)
      return 0.0; // exact: D_n >= 1/(2n) always
    if (d >= 1.0)
      return 1.0;
    const double rn = std::sqrt(static_cast<double>(n));
    return kolmogorov_cdf((rn + 0.12 + 0.11 / rn) * d);
  }

  double
  ks_cdf(const unsigned n, const double d)
  {
    return ks_method(n) == KsMethod::exact ? ks_cdf_exact(n, d) :
                                             ks_cdf_asymptotic(n, d);
  }

  double
  ks_critical_value(const unsigned n, const double alpha)
  {
    // Massart's bound P(D_n >= d) <= 2 exp(-2 n d^2) puts the critical
    // value below sqrt(ln(2/alpha)/(2n)): the bisection never evaluates
    // the exact form at a large d (a matrix of order ~n at d = 0.5)
    double lo = 0.5 / n,
           hi = std::min(1.0, std::sqrt(std::log(2.0 / alpha) / (2.0 * n)));
    for (int it = 0; it < 100 && hi - lo > 1e-13; ++it)
      {
        const double mid = 0.5 * (lo + hi);
        if (1.0 - ks_cdf(n, mid) > alpha)
          lo = mid;
        else
          hi = mid;
      }
    return 0.5 * (lo + hi);
  }

  SizeEffect
  size_effect(const std::vector<double> &d, const std::vector<double> &s0)
  {
    if (d.size() != s0.size() || d.size() < 2)
      throw std::invalid_argument("size effect needs >= 2 classes");
    const unsigned      n = d.size();
    std::vector<double> x(n), y(n);
    for (unsigned i = 0; i < n; ++i)
      {
        x[i] = std::log(d[i]);
        y[i] = std::log(s0[i]);
      }
    const double xm  = std::accumulate(x.begin(), x.end(), 0.0) / n;
    const double ym  = std::accumulate(y.begin(), y.end(), 0.0) / n;
    double       sxx = 0, sxy = 0, syy = 0;
    for (unsigned i = 0; i < n; ++i)
      {
        sxx += (x[i] - xm) * (x[i] - xm);
        sxy += (x[i] - xm) * (y[i] - ym);
        syy += (y[i] - ym) * (y[i] - ym);
      }
    SizeEffect e;
    e.exponent  = sxy / sxx;
    e.r_squared = syy > 0 ? sxy * sxy / (sxx * syy) : 1.0;
    if (n > 2)
      {
        double sse = 0;
        for (unsigned i = 0; i < n; ++i)
          sse += std::pow(y[i] - ym - e.exponent * (x[i] - xm), 2);
        const double se = std::sqrt(sse / (n - 2) / sxx);
        const double t  = t_quantile_975(n - 2);
        e.exponent_low  = e.exponent - t * se;
        e.exponent_high = e.exponent + t * se;
      }
    else
      e.exponent_low = e.exponent_high = e.exponent;
    return e;
  }

  WeibullReport
  weibull_report(const std::vector<double> &s, const PlottingPosition p)
  {
    WeibullReport r;
    r.n          = s.size();
    r.regression = weibull_regression(s, p);
    r.likelihood = weibull_maximum_likelihood(s);
    r.ks_d       = ks_statistic(s, r.regression.sigma0, r.regression.m);
    r.ks_p       = 1.0 - ks_cdf(r.n, r.ks_d);
    r.ks_method  = ks_method(r.n);
    for (const double a : r.ks_alpha)
      r.ks_critical.push_back(ks_critical_value(r.n, a));
    return r;
  }
} // namespace rockfill::cases
