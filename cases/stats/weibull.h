// Weibull statistics of strengths: regression and maximum-likelihood fits
// with confidence intervals, the one-sample Kolmogorov-Smirnov test with
// its exact finite-n distribution (asymptotic above
// ks_exact_max_n values), and the size effect (docs/physics.md §6).
#pragma once

#include <string>
#include <vector>

namespace rockfill::cases
{
  /// Plotting position S_i of the i-th smallest of N strengths (i = 1..N).
  enum class PlottingPosition
  {
    mean_rank,   ///< S_i = 1 - i/(N+1)
    median_rank, ///< S_i = 1 - (i-0.3)/(N+0.4)
    hazen        ///< S_i = 1 - (i-0.5)/N
  };

  PlottingPosition
  plotting_position_from_string(const std::string &s);
  std::string
  to_string(PlottingPosition p);

  /// Survival probability assigned to rank i (1-based) of n.
  double
  survival_at_rank(unsigned i, unsigned n, PlottingPosition p);

  /// A two-parameter Weibull fit S(s) = exp(-(s/sigma0)^m) with 95 % CIs.
  struct WeibullFit
  {
    std::string method; ///< "regression" or "maximum likelihood"
    double      sigma0 = 0.0, m = 0.0;
    double      sigma0_low = 0.0, sigma0_high = 0.0; ///< 95 % CI
    double      m_low = 0.0, m_high = 0.0;           ///< 95 % CI
    double      r_squared = 0.0;                     ///< regression only
  };

  /**
   * @brief Least squares of y = ln ln(1/S_i) on x = ln(s_i) (docs/physics.md
   * §6): m = slope, sigma0 = exp(-intercept/m). 95 % CIs from the pivotal
   * quantities of the Weibull law (Thoman, Bain & Antle 1969) by a seeded
   * parametric bootstrap of 1000 samples. Needs >= 3 positive values.
   */
  WeibullFit
  weibull_regression(std::vector<double> strengths, PlottingPosition p);

  /**
   * @brief Maximum likelihood (docs/physics.md §6): Newton on
   * g(m) = sum s^m ln s / sum s^m - 1/m - mean(ln s) = 0 from the
   * regression m, then sigma0 = (mean s^m)^(1/m). 95 % CIs from the
   * inverse observed information (asymptotic normality; m and sigma0 on a
   * log scale). The ML m is biased high for small N (ASTM C1239 gives
   * about 0.95 as unbiasing factor at N = 30); it is reported unbiased.
   */
  WeibullFit
  weibull_maximum_likelihood(const std::vector<double> &strengths);

  /// Weibull cumulative probability of failure F(s) = 1 - exp(-(s/sigma0)^m).
  double
  weibull_cdf(double s, double sigma0, double m);

  /**
   * @brief One-sample KS statistic against F:
   * D_n = max_i max(i/n - F(x_(i)), F(x_(i)) - (i-1)/n)  (docs/physics.md §6).
   */
  double
  ks_statistic(std::vector<double> x, double sigma0, double m);

  /// The sample size above which the KS distribution is evaluated
  /// asymptotically: up to it the exact form costs <= ~10 ms at any d
  /// (measured: 9 ms at n = 200 for the largest d it evaluates, 30 ms at n =
  /// 300, 290 ms at n = 1000), and there the asymptotic form agrees with it
  /// within 0.25 % in the critical values at alpha = 0.01..0.20 and within 0.01
  /// in the p-value (tests/cases/stats/test_weibull.cc).
  inline constexpr unsigned ks_exact_max_n = 200;

  /// How P(D_n < d) is evaluated.
  enum class KsMethod
  {
    exact,     ///< Marsaglia, Tsang & Wang (2003), n <= ks_exact_max_n
    asymptotic ///< Kolmogorov's limit with Stephens' (1970) correction
  };

  /// The method ks_cdf() uses for a sample of n.
  KsMethod
  ks_method(unsigned n);
  /// "exact (Marsaglia, Tsang & Wang 2003)" or "asymptotic (...)".
  std::string
  to_string(KsMethod method);

  /**
   * @brief Exact P(D_n < d) for the one-sample KS statistic:
   * Marsaglia, Tsang & Wang (2003, J. Stat. Softw. 8(18)), with the exact
   * special cases d <= 1/(2n), d <= 1/n and d >= 1 - 1/n
   * (docs/physics.md §6). Where Massart's (1990) bound
   * P(D_n >= d) <= 2 exp(-2 n d^2) is below 2^-53 the result is 1 to double
   * precision and is returned without the matrix. Valid for any n; cost
   * grows as (n d)^3 log n, so at most as n^1.5 log n.
   */
  double
  ks_cdf_exact(unsigned n, double d);

  /// Kolmogorov's limit law K(x) = lim P(sqrt(n) D_n < x)
  /// = 1 - 2 sum_{k>=1} (-1)^(k-1) exp(-2 k^2 x^2).
  double
  kolmogorov_cdf(double x);

  /**
   * @brief Asymptotic P(D_n < d): Kolmogorov's limit law evaluated at
   * (sqrt(n) + 0.12 + 0.11/sqrt(n)) d, the small-sample correction of
   * Stephens (1970, J. R. Stat. Soc. B 32, 115-122; docs/physics.md §6).
   */
  double
  ks_cdf_asymptotic(unsigned n, double d);

  /// P(D_n < d) by the method of ks_method(n).
  double
  ks_cdf(unsigned n, double d);

  /// The critical value d with P(D_n >= d) = alpha (bisection on ks_cdf).
  double
  ks_critical_value(unsigned n, double alpha);

  /// Size effect: sigma0 proportional to d^exponent, fitted on log-log.
  struct SizeEffect
  {
    double exponent = 0.0, exponent_low = 0.0, exponent_high = 0.0; ///< 95 %
    double r_squared = 0.0;
  };

  /// Least squares of ln sigma0 on ln d over the classes (>= 2 classes;
  /// with 2 the CI is undefined and reported as the estimate itself).
  SizeEffect
  size_effect(const std::vector<double> &d, const std::vector<double> &sigma0);

  /// Everything the statistics say about one sample, as JSON-ready values.
  struct WeibullReport
  {
    unsigned            n = 0;
    WeibullFit          regression, likelihood;
    double              ks_d = 0.0, ks_p = 0.0; ///< against the regression fit
    KsMethod            ks_method = KsMethod::exact; ///< how ks_p was found
    std::vector<double> ks_alpha{0.20, 0.10, 0.05};
    std::vector<double> ks_critical; ///< at ks_alpha
  };

  WeibullReport
  weibull_report(const std::vector<double> &strengths, PlottingPosition p);
} // namespace rockfill::cases
