// Weibull statistics and the KS test against independently computed
// references (tests/cases/reference/weibull_reference.py) and tables.
#include <tests/cases/cli_helpers.h>

#include <cases/stats/weibull.h>

#include <boost/property_tree/json_parser.hpp>
#include <boost/property_tree/ptree.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <random>
#include <sstream>

using namespace rockfill::cases;

namespace
{
  // the sample of weibull_reference.py (MPa)
  const std::vector<double> sample = {2.1891, 4.3307, 4.3772,  6.5526, 2.055,
                                      2.884,  4.8336, 4.6031,  5.9265, 4.5585,
                                      5.5726, 5.8196, 5.7046,  4.7576, 2.9805,
                                      4.9035, 2.1222, 6.1779,  4.0684, 6.162,
                                      5.298,  5.2645, 2.8063,  3.0461, 8.6245,
                                      7.3831, 6.0873, 11.4727, 4.386,  1.815};
} // namespace

TEST_CASE("Weibull fits and KS on a fixed sample: independent reference",
          "[weibull]")
{
  // values printed by tests/cases/reference/weibull_reference.py
  const auto r = weibull_regression(sample, PlottingPosition::mean_rank);
  CHECK(r.m == Approx(2.523742225).epsilon(1e-9));
  CHECK(r.sigma0 == Approx(5.540689275).epsilon(1e-9));
  CHECK(r.m_low < r.m);
  CHECK(r.m_high > r.m);
  const auto ml = weibull_maximum_likelihood(sample);
  CHECK(ml.m == Approx(2.531743481).epsilon(1e-8));
  CHECK(ml.sigma0 == Approx(5.513553118).epsilon(1e-8));
  const double d = ks_statistic(sample, r.sigma0, r.m);
  CHECK(d == Approx(0.1348244803).epsilon(1e-8));
  CHECK(1.0 - ks_cdf(30, d) == Approx(0.5992952161).epsilon(1e-8));
  // scale invariance: strengths in Pa give sigma0 in Pa, the same m
  std::vector<double> pa = sample;
  for (double &v : pa)
    v *= 1e6;
  CHECK(weibull_regression(pa, PlottingPosition::mean_rank).sigma0 ==
        Approx(5.540689275e6).epsilon(1e-9));
  CHECK(weibull_maximum_likelihood(pa).m == Approx(2.531743481).epsilon(1e-8));
}

TEST_CASE("KS critical values for n = 30 match the tables", "[weibull][ks]")
{
  // Massey's table (to two decimals) and the exact values (docs/physics.md §6)
  const double c20 = ks_critical_value(30, 0.20);
  const double c10 = ks_critical_value(30, 0.10);
  const double c05 = ks_critical_value(30, 0.05);
  CHECK(std::round(c20 * 100) / 100 == Approx(0.19));
  CHECK(std::round(c10 * 100) / 100 == Approx(0.22));
  CHECK(std::round(c05 * 100) / 100 == Approx(0.24));
  CHECK(c20 == Approx(0.1903).margin(5e-5));
  CHECK(c10 == Approx(0.2176).margin(5e-5));
  CHECK(c05 == Approx(0.2417).margin(5e-5));
  // the exact rational evaluation of weibull_reference.py
  CHECK(1.0 - ks_cdf(30, 0.2176) == Approx(0.09989232295).epsilon(1e-8));
}

TEST_CASE("exact KS distribution: published value and special cases",
          "[weibull][ks]")
{
  // P(D_100 < 0.1) = 0.74731 (UCLA calculator, docs/physics.md §6)
  CHECK(ks_cdf(100, 0.1) == Approx(0.74731).margin(5e-6));
  // exact special cases (Distributions.jl ksdist)
  CHECK(ks_cdf(10, 0.05) == 0.0); // d <= 1/(2n)
  CHECK(ks_cdf(10, 0.08) ==
        Approx(3628800.0 * std::pow(0.06, 10))); // n!(2d-1/n)^n
  CHECK(ks_cdf(10, 0.95) == Approx(1.0 - 2.0 * std::pow(0.05, 10)));
  // monotone and continuous across the branch points
  double prev = 0.0;
  for (double dd = 0.01; dd < 1.0; dd += 0.01)
    {
      const double p = ks_cdf(20, dd);
      CHECK(p >= prev - 1e-12);
      prev = p;
    }
  CHECK(ks_cdf(20, 0.1 - 1e-9) == Approx(ks_cdf(20, 0.1 + 1e-9)).margin(1e-6));
}

TEST_CASE("samples of a known Weibull law: the 95 % intervals cover it",
          "[weibull]")
{
  // 400 samples of 30 from sigma0 = 5.33 MPa, m = 2.43 (the paper's pooled
  // values). A correct 95 % interval covers the truth in 95 % of samples;
  // with 400 samples the binomial spread is +-2.2 %, so coverage below
  // 90 % would mean the intervals are too narrow.
  std::mt19937_64                   rng(42);
  std::weibull_distribution<double> law(2.43, 5.33e6);
  int                               cover_ml_m = 0, cover_ml_s = 0;
  int                               cover_r_m = 0, cover_r_s = 0;
  const int                         trials = 400;
  for (int t = 0; t < trials; ++t)
    {
      std::vector<double> s(30);
      for (double &v : s)
        v = law(rng);
      const auto ml = weibull_maximum_likelihood(s);
      cover_ml_m += ml.m_low <= 2.43 && 2.43 <= ml.m_high;
      cover_ml_s += ml.sigma0_low <= 5.33e6 && 5.33e6 <= ml.sigma0_high;
      const auto r = weibull_regression(s, PlottingPosition::mean_rank);
      cover_r_m += r.m_low <= 2.43 && 2.43 <= r.m_high;
      cover_r_s += r.sigma0_low <= 5.33e6 && 5.33e6 <= r.sigma0_high;
    }
  INFO("coverage ML m " << cover_ml_m / 4.0 << " %, ML sigma0 "
                        << cover_ml_s / 4.0 << " %, regression m "
                        << cover_r_m / 4.0 << " %, regression sigma0 "
                        << cover_r_s / 4.0 << " %");
  CHECK(cover_ml_m >= 0.90 * trials);
  CHECK(cover_ml_s >= 0.90 * trials);
  CHECK(cover_r_m >= 0.90 * trials);
  CHECK(cover_r_s >= 0.90 * trials);
  // and one large sample recovers the law closely
  std::vector<double> big(20000);
  for (double &v : big)
    v = law(rng);
  const auto ml = weibull_maximum_likelihood(big);
  CHECK(ml.m == Approx(2.43).epsilon(0.02));
  CHECK(ml.sigma0 == Approx(5.33e6).epsilon(0.01));
  CHECK(ml.m_low <= 2.43);
  CHECK(ml.m_high >= 2.43);
}

TEST_CASE("size effect exponent of an exact power law", "[weibull]")
{
  // sigma0 = 7 d^-1.2 exactly: the fit returns -1.2 with R^2 = 1
  const std::vector<double> d = {0.014, 0.022, 0.032, 0.044};
  std::vector<double>       s;
  for (const double v : d)
    s.push_back(7.0 * std::pow(v, -1.2));
  const auto e = size_effect(d, s);
  CHECK(e.exponent == Approx(-1.2).epsilon(1e-12));
  CHECK(e.r_squared == Approx(1.0));
}

TEST_CASE("Weibull statistics refuse bad samples", "[weibull]")
{
  CHECK_THROWS(weibull_regression({1.0, 2.0}, PlottingPosition::mean_rank));
  CHECK_THROWS(
    weibull_regression({1.0, -2.0, 3.0}, PlottingPosition::mean_rank));
  CHECK_THROWS(weibull_maximum_likelihood({1.0, 0.0, 3.0}));
  CHECK_THROWS(
    weibull_regression({2.0, 2.0, 2.0}, PlottingPosition::mean_rank));
}

namespace
{
  /// The 20 000 strengths of weibull_reference.py's big_sample() (MPa): a
  /// 64-bit LCG, u = (x >> 11) / 2^53, s = 5.33 (-ln(1-u))^(1/2.43).
  std::vector<double>
  big_sample()
  {
    std::vector<double> s;
    std::uint64_t       x = 2026;
    for (int k = 0; k < 20000; ++k)
      {
        x              = 6364136223846793005ULL * x + 1442695040888963407ULL;
        const double u = static_cast<double>(x >> 11) / 9007199254740992.0;
        s.push_back(5.33 * std::pow(-std::log(1.0 - u), 1.0 / 2.43));
      }
    return s;
  }

  /// d with 1 - ks_cdf_asymptotic(n, d) = alpha (bisection)
  double
  asymptotic_critical_value(const unsigned n, const double alpha)
  {
    double lo = 0.0, hi = 1.0;
    for (int it = 0; it < 100; ++it)
      {
        const double mid                                    = 0.5 * (lo + hi);
        (1.0 - ks_cdf_asymptotic(n, mid) > alpha ? lo : hi) = mid;
      }
    return 0.5 * (lo + hi);
  }
} // namespace

TEST_CASE("KS: the exact and the asymptotic law agree at the switch n",
          "[weibull][ks]")
{
  const unsigned n = ks_exact_max_n;
  CHECK(ks_method(n) == KsMethod::exact);
  CHECK(ks_method(n + 1) == KsMethod::asymptotic);
  // critical values within 0.3 % (measured: 0.21 % at alpha 0.20, 0.09 %
  // at 0.10, 0.02 % at 0.05, 0.08 % at 0.01)
  for (const double alpha : {0.20, 0.10, 0.05, 0.01})
    {
      INFO("alpha " << alpha);
      CHECK(asymptotic_critical_value(n, alpha) ==
            Approx(ks_critical_value(n, alpha)).epsilon(3e-3));
    }
  // p-values within 0.01 everywhere, 0.003 where p < 0.25 (measured
  // 0.0086 and 0.0026)
  for (double lambda = 0.3; lambda < 3.0; lambda += 0.01)
    {
      const double d  = lambda / std::sqrt(double(n));
      const double pe = 1.0 - ks_cdf_exact(n, d),
                   pa = 1.0 - ks_cdf_asymptotic(n, d);
      INFO("d " << d << ": p exact " << pe << ", asymptotic " << pa);
      CHECK(pa == Approx(pe).margin(pe < 0.25 ? 3e-3 : 1e-2));
    }
  // Massart's shortcut: beyond n d^2 = 18.72 the exact law is 1 (here the
  // matrix would be of order ~260)
  CHECK(ks_cdf_exact(n, 0.31) == 1.0);
  CHECK(1.0 - ks_cdf_exact(n, 0.30) < 1e-13); // 1 to round-off there too
}

TEST_CASE("KS asymptotic law: Kolmogorov's series and Stephens' table",
          "[weibull][ks]")
{
  // weibull_reference.py, by the Jacobi theta series of K(x)
  CHECK(kolmogorov_cdf(0.5) == Approx(0.0360547563351).epsilon(1e-10));
  CHECK(kolmogorov_cdf(1.0) == Approx(0.730000328323).epsilon(1e-10));
  CHECK(kolmogorov_cdf(1.3581) == Approx(0.950000369568).epsilon(1e-10));
  CHECK(kolmogorov_cdf(1.6276) == Approx(0.989998462667).epsilon(1e-10));
  // Stephens (1970), Table 1A, case 0: D (sqrt(n) + 0.12 + 0.11/sqrt(n))
  // at upper-tail 0.15, 0.10, 0.05, 0.025, 0.01 = 1.138, 1.224, 1.358,
  // 1.480, 1.628 (three decimals)
  const unsigned n = 5000;
  const double   f = std::sqrt(double(n)) + 0.12 + 0.11 / std::sqrt(double(n));
  const std::pair<double, double> table[] = {
    {0.15, 1.138}, {0.10, 1.224}, {0.05, 1.358}, {0.025, 1.480}, {0.01, 1.628}};
  for (const auto &[alpha, c] : table)
    CHECK(ks_critical_value(n, alpha) * f == Approx(c).margin(6e-4));
}

TEST_CASE("20 000 values: the asymptotic KS law, against the reference",
          "[weibull][ks]")
{
  const auto s = big_sample();
  const auto r = weibull_report(s, PlottingPosition::mean_rank);
  CHECK(r.ks_method == KsMethod::asymptotic);
  // weibull_reference.py (the same sample)
  CHECK(r.regression.m == Approx(2.424393923).epsilon(1e-8));
  CHECK(r.regression.sigma0 == Approx(5.329418177).epsilon(1e-8));
  CHECK(r.ks_d == Approx(0.006022469611).epsilon(1e-7));
  CHECK(r.ks_p == Approx(0.4616302091).epsilon(1e-6));
  CHECK(r.ks_critical[0] == Approx(0.007579009474).epsilon(1e-8));
  CHECK(r.ks_critical[1] == Approx(0.008646526904).epsilon(1e-8));
  CHECK(r.ks_critical[2] == Approx(0.009595013163).epsilon(1e-8));
}

TEST_CASE("weibull command: the KS method in the outputs, 20 000 values",
          "[weibull][cli]")
{
  rockfill::testing::TempDir dir;
  std::ostringstream         csv;
  csv.precision(17);
  csv << "sigma_f_Pa\n";
  for (const double v : big_sample())
    csv << v << "\n";
  dir.write("big.csv", csv.str());
  const auto r =
    rockfill::testing::run_rockfill("weibull big.csv --output w", dir);
  INFO(r.out << r.err);
  REQUIRE(r.status == 0);
  CHECK(r.out.find("KS distribution: asymptotic") != std::string::npos);
  boost::property_tree::ptree j;
  boost::property_tree::read_json(dir / "w/weibull.json", j);
  CHECK(j.get<std::string>("kolmogorov_smirnov.distribution")
          .rfind("asymptotic", 0) == 0);
  // weibull_reference.py
  CHECK(j.get<double>("kolmogorov_smirnov.p_value") ==
        Approx(0.4616302091).epsilon(1e-6));
  boost::property_tree::read_json(dir / "w/summary.json", j);
  CHECK(j.get<std::string>("status") == "ok");
  CHECK(j.get<std::string>("scene.type") == "weibull");
}

TEST_CASE("weibull command: the output folder check of run", "[weibull][cli]")
{
  namespace fs = std::filesystem;
  rockfill::testing::TempDir dir;
  std::string                csv = "sigma_f_Pa\n";
  for (const double v : sample)
    csv += std::to_string(v) + "\n";
  dir.write("s.csv", csv);
  dir.write("t.csv", csv);
  using rockfill::testing::run_rockfill;
  // --output naming a file: bad input, the file untouched
  dir.write("file", "mine\n");
  auto r = run_rockfill("weibull s.csv --output file", dir);
  CHECK(r.status == 2);
  CHECK(r.err.find("rockfill: error: output folder 'file' exists and is not "
                   "a folder") == 0);
  CHECK(rockfill::testing::slurp(dir / "file") == "mine\n");
  // the same CSV again into its folder: replaced; exact KS at n = 30
  r = run_rockfill("weibull s.csv --output w", dir);
  REQUIRE(r.status == 0);
  CHECK(r.out.find("KS distribution: exact") != std::string::npos);
  r = run_rockfill("weibull s.csv --output w", dir);
  CHECK(r.status == 0);
  // another CSV's results, or a folder with foreign files: refused
  r = run_rockfill("weibull t.csv --output w", dir);
  CHECK(r.status == 2);
  CHECK(r.err.find("holds the results of scene 's' (type weibull)") !=
        std::string::npos);
  fs::create_directory(dir / "other");
  dir.write("other/notes.txt", "keep\n");
  r = run_rockfill("weibull s.csv --output other", dir);
  CHECK(r.status == 2);
  CHECK(r.err.find("holds files but no summary.json") != std::string::npos);
  CHECK_FALSE(fs::exists(dir / "other/weibull.json"));
  // --force: written (foreign files that are no results stay)
  r = run_rockfill("weibull t.csv --output w --force", dir);
  CHECK(r.status == 0);
  r = run_rockfill("weibull s.csv --output other --force", dir);
  CHECK(r.status == 0);
  CHECK(fs::exists(dir / "other/notes.txt"));
}
