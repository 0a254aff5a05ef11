// Ensemble statistics against values computed independently with SciPy
// (tests/cases/reference/ensemble_reference.py, which prints them).
#include <cases/stats/ensemble.h>

#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

using namespace rockfill::cases;

namespace
{
  const std::vector<double> x     = {1.2, 0.9, 1.5, 1.1, 1.3};
  const std::vector<double> r     = {1.0, 0.8, 1.4, 1.15, 1.1};
  constexpr double          tight = 1e-12; // relative: round-off only
  // figures through Boost.Math's t quantile, whose root finding stops at
  // about 1e-10 relative (measured against SciPy: 1.6e-11 at 1 dof)
  constexpr double quantile = 1e-9;
} // namespace

TEST_CASE("Student t quantiles match SciPy's stats.t.ppf(0.975, dof)",
          "[ensemble]")
{
  CHECK(t_quantile_975(1) == Approx(12.706204736432095).epsilon(quantile));
  CHECK(t_quantile_975(4) == Approx(2.7764451051977987).epsilon(quantile));
  CHECK(t_quantile_975(30) == Approx(2.0422724563012373).epsilon(quantile));
}

TEST_CASE("mean, sample standard deviation and 95 % interval match SciPy",
          "[ensemble]")
{
  const auto s = summarize(x);
  CHECK(s.n == 5);
  CHECK(s.mean == Approx(1.2).epsilon(tight));
  CHECK(s.std == Approx(0.22360679774997896).epsilon(tight));
  CHECK(s.ci_low == Approx(0.92235548948022017).epsilon(quantile));
  CHECK(s.ci_high == Approx(1.4776445105197797).epsilon(quantile));

  // non-finite values (failed runs) are left out; n < 2 has no interval
  auto with_gap = x;
  with_gap.push_back(std::nan(""));
  CHECK(summarize(with_gap).n == 5);
  CHECK(summarize(with_gap).std == Approx(s.std).epsilon(tight));
  const auto one = summarize({3.0});
  CHECK(one.n == 1);
  CHECK(one.mean == 3.0);
  CHECK(std::isnan(one.std));
  CHECK(std::isnan(one.ci_low));
  CHECK(summarize({}).n == 0);
}

TEST_CASE("the paired difference and its t-test match SciPy's ttest_rel",
          "[ensemble]")
{
  const auto p = paired_difference(x, r);
  CHECK(p.difference.n == 5);
  CHECK(p.difference.mean == Approx(0.11000000000000003).epsilon(tight));
  CHECK(p.difference.std == Approx(0.10246950765959591).epsilon(tight));
  CHECK(p.difference.ci_low == Approx(-0.017232698574585301).epsilon(quantile));
  CHECK(p.difference.ci_high == Approx(0.23723269857458534).epsilon(quantile));
  CHECK(p.p_value == Approx(0.074324334826368521).epsilon(1e-10));
  CHECK_FALSE(p.resolved); // the interval holds 0 (p > 0.05)

  // a pair missing in one of the two is left out of both
  auto xr = x;
  xr[2]   = std::nan("");
  CHECK(paired_difference(xr, r).difference.n == 4);

  // a constant, non-zero difference is certain; a zero one is not a change
  const auto c = paired_difference({2.0, 3.0, 4.0}, {1.0, 2.0, 3.0});
  CHECK(c.resolved);
  CHECK(c.p_value == 0.0);
  CHECK_FALSE(paired_difference(r, r).resolved);
}

TEST_CASE("relative bias, its verdict and the replicates to resolve 1 %",
          "[ensemble]")
{
  const auto b = relative_bias(x, r, 0.01);
  CHECK(b.bias.mean == Approx(0.10695369847543759).epsilon(tight));
  CHECK(b.bias.std == Approx(0.098081322299869766).epsilon(tight));
  CHECK(b.bias.ci_low == Approx(-0.014830348320530942).epsilon(quantile));
  CHECK(b.bias.ci_high == Approx(0.22873774527140611).epsilon(quantile));
  CHECK_FALSE(b.below_tolerance);
  CHECK(b.replicates_to_resolve == 372); // SciPy: the smallest such n

  // a 0.5 % bias with little scatter: resolved and below 1 % with 95 %
  const std::vector<double> y     = {1.0059999999999998,
                                     0.80299999999999994,
                                     1.4074999999999998,
                                     1.1557499999999998,
                                     1.105};
  const auto                small = relative_bias(y, r, 0.01);
  CHECK(small.bias.mean == Approx(0.0049305194805193686).epsilon(1e-10));
  CHECK(small.bias.ci_low == Approx(0.0038783008365633927).epsilon(quantile));
  CHECK(small.bias.ci_high == Approx(0.0059827381244753446).epsilon(quantile));
  CHECK(small.below_tolerance);
  CHECK(paired_difference(y, r).p_value ==
        Approx(0.0017638709887961106).epsilon(1e-8));
  CHECK(paired_difference(y, r).resolved);
  // the same bias is not below a 0.5 % tolerance
  CHECK_FALSE(relative_bias(y, r, 0.005).below_tolerance);
}
