// Single-particle crushing on the shipped scene: quasi-static rate,
// reproducibility, the 2D strength definition; a small campaign end to
// end and independent of the thread count; the weibull command's input
// checks.
#include <tests/cases/cli_helpers.h>

#include <cases/input/scene_file.h>
#include <cases/scenes/crushing/crushing_campaign.h>
#include <cases/scenes/crushing/crushing_scene.h>
#include <cases/scenes/crushing/crushing_test.h>
#include <cases/scenes/scene.h>
#include <cases/stats/weibull.h>
#include <cases/study/study.h>

#include <boost/property_tree/json_parser.hpp>
#include <boost/property_tree/ptree.hpp>

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>

using namespace rockfill::cases;
using namespace rockfill::testing;

namespace
{
  /// The crushing setup of cases/crushing.prm.
  CrushingSetup
  shipped_setup()
  {
    // the setup's fields are bound to the parameters (and outlive prm)
    CrushingSetup            s;
    CommonParameters         common;
    dealii::ParameterHandler prm;
    common.declare(prm);
    s.declare(prm);
    prm.enter_subsection("grain");
    prm.declare_entry("diameter", "0.03"); // CrushingScene's own subsection
    prm.leave_subsection();
    apply_assignments(prm,
                      read_scene_file(ROCKFILL_SOURCE_DIR
                                      "/cases/crushing.prm"));
    s.check();
    return s;
  }
} // namespace

TEST_CASE("crushing: half the platen rate changes F_f by less than 2 % on "
          "average over 8 grains, same seed, same F_f",
          "[crushing]")
{
  // one grain's F_f is one trajectory of a chaotic system: at half the
  // rate single grains differ by up to 8 % (seed 1: 51.4 kN against
  // 47.1 kN), so the rate's effect is the mean of the paired differences
  CrushingSetup s           = shipped_setup();
  double        mean_change = 0.0;
  const int     n           = 8;
  for (int seed = 1; seed <= n; ++seed)
    {
      const auto a = run_crushing_test(s, 0.03, seed, false);
      const auto b = run_crushing_test(s, 0.03, seed, false);
      REQUIRE(a.status == "ok");
      CHECK(a.F_f == b.F_f); // bit for bit
      CHECK(a.steps == b.steps);
      CHECK(a.F_c <= a.F_f);
      // sigma_f = F_f/(h0 t), t = 1 m
      CHECK(a.sigma_f == Approx(a.F_f / (a.h0 * 1.0)).epsilon(1e-15));
      CrushingSetup slow = s;
      slow.platen_speed *= 0.5;
      const auto c = run_crushing_test(slow, 0.03, seed, false);
      REQUIRE(c.status == "ok");
      mean_change += (c.F_f / a.F_f - 1.0) / n;
    }
  INFO("mean relative change of F_f at half the rate: " << mean_change);
  CHECK(std::abs(mean_change) < 0.02);
}

TEST_CASE("crushing: h0 is the grain's height between the platens",
          "[crushing]")
{
  CrushingSetup s = shipped_setup();
  const auto    r = run_crushing_test(s, 0.02, 5, true);
  // resting on a face: the 19-member hexagon (member radius 0.2 R) is
  // 4 sqrt(3) r + 2 r high between two opposite faces
  const double rm = 0.2 * 0.01;
  CHECK(r.h0 == Approx(4.0 * std::sqrt(3.0) * rm + 2.0 * rm).epsilon(1e-9));
  REQUIRE(!r.curve.empty());
  CHECK(r.curve.front()[1] ==
        Approx(0.0).margin(1e-3 * r.F_f)); // starts unloaded
  // up to the travel of F_f the recorded curve (sampled every few steps)
  // stays at or below F_f, and comes within 5 % of it; after the split the
  // fragments are squeezed further and may carry more (the platen moves at
  // constant speed, so travel orders the samples)
  double fmax = 0.0;
  for (const auto &p : r.curve)
    if (p[0] <= r.displacement_at_F_f)
      fmax = std::max(fmax, p[1]);
  CHECK(fmax <= r.F_f);
  CHECK(fmax == Approx(r.F_f).epsilon(0.05));
}

TEST_CASE("crushing campaign end to end, the same with 1 and 2 threads",
          "[crushing][campaign]")
{
  TempDir           dir;
  const std::string args =
    "run '" ROCKFILL_SOURCE_DIR "/cases/crushing_campaign.prm' --quiet "
    "--set 'campaign/size classes=0.02-0.025, 0.04-0.05' "
    "--set 'campaign/tests per class=6' --set output/plots=false ";
  const auto a =
    run_rockfill(args + "--set campaign/threads=1 --output one", dir);
  const auto b =
    run_rockfill(args + "--set campaign/threads=2 --output two", dir);
  INFO(a.err << b.err);
  REQUIRE(a.status == 0);
  REQUIRE(b.status == 0);
  boost::property_tree::ptree s;
  boost::property_tree::read_json(dir / "one/summary.json", s);
  CHECK(s.get<int>("counts.tests") == 12);
  CHECK(s.get<int>("counts.tests_failed") == 0);
  const double sigma0 =
    s.get<double>("results.statistics.pooled.regression.sigma0_Pa");
  CHECK(sigma0 > 0.0);
  // the pooled fit equals the statistics recomputed from tests.csv
  std::istringstream csv(slurp(dir / "one/tests.csv"));
  std::string        line;
  std::getline(csv, line);
  std::vector<double> sigma;
  while (std::getline(csv, line))
    {
      std::stringstream row(line);
      std::string       cell;
      for (int c = 0; c <= 6 && std::getline(row, cell, ','); ++c)
        if (c == 6)
          sigma.push_back(std::stod(cell));
    }
  REQUIRE(sigma.size() == 12);
  CHECK(weibull_regression(sigma, PlottingPosition::mean_rank).sigma0 ==
        Approx(sigma0).epsilon(1e-8));
  // thread count does not change any result (wall-clock column aside)
  auto strip = [](const std::string &text) {
    std::istringstream in(text);
    std::string        l, out;
    while (std::getline(in, l))
      {
        // drop the second-to-last column (wall_clock_s)
        const auto last = l.rfind(',');
        const auto prev = l.rfind(',', last - 1);
        out += l.substr(0, prev) + l.substr(last) + "\n";
      }
    return out;
  };
  CHECK(strip(slurp(dir / "one/tests.csv")) ==
        strip(slurp(dir / "two/tests.csv")));
  for (const char *f : {"curves.csv", "survival.csv"})
    CHECK(std::filesystem::exists(dir / ("one/" + std::string(f))));
}

TEST_CASE("weibull command: statistics of a CSV column", "[weibull][cli]")
{
  TempDir           dir;
  std::stringstream csv;
  csv << "id,strength_MPa\n";
  const double v[] = {2.1891, 4.3307, 4.3772, 6.5526,  2.055,  2.884,
                      4.8336, 4.6031, 5.9265, 4.5585,  5.5726, 5.8196,
                      5.7046, 4.7576, 2.9805, 4.9035,  2.1222, 6.1779,
                      4.0684, 6.162,  5.298,  5.2645,  2.8063, 3.0461,
                      8.6245, 7.3831, 6.0873, 11.4727, 4.386,  1.815};
  for (int k = 0; k < 30; ++k)
    csv << k << "," << v[k] << "\n";
  dir.write("s.csv", csv.str());
  const auto r =
    run_rockfill("weibull s.csv --column strength_MPa --output w", dir);
  INFO(r.err);
  REQUIRE(r.status == 0);
  boost::property_tree::ptree j;
  boost::property_tree::read_json(dir / "w/weibull.json", j);
  // the reference values of tests/cases/reference/weibull_reference.py
  CHECK(j.get<double>("regression.m") == Approx(2.523742225).epsilon(1e-8));
  CHECK(j.get<double>("maximum_likelihood.sigma0") ==
        Approx(5.513553118).epsilon(1e-8));
  CHECK(j.get<double>("kolmogorov_smirnov.D_n") ==
        Approx(0.1348244803).epsilon(1e-8));
}

TEST_CASE("weibull command: bad CSV files give exit status 2", "[weibull][cli]")
{
  TempDir                                   dir;
  const std::pair<std::string, std::string> cases[] = {
    {"", "is empty"},
    {"a,b\n1,2\n3,4\n5,6\n", "none named sigma_f_Pa"},
    {"sigma_f_Pa\n1\n2\n", "at least 3"},
    {"sigma_f_Pa\n1\nx\n3\n",
     ":3: 'x' in column 'sigma_f_Pa' is not a finite number"},
    {"sigma_f_Pa\n1\n-2\n3\n",
     ":3: '-2' in column 'sigma_f_Pa' is not positive"},
    {"sigma_f_Pa\n1\n0\n3\n", "is not positive"},
    {"sigma_f_Pa\n1\nnan\n3\n", "not a finite number"},
    {"sigma_f_Pa\n2\n2\n2\n", "all values"},
    {std::string("sig\0\x01\x02", 6), "not a text file"},
  };
  int k = 0;
  for (const auto &[text, expected] : cases)
    {
      const std::string name = "bad" + std::to_string(k++) + ".csv";
      dir.write(name, text);
      const auto r = run_rockfill("weibull " + name + " --output out", dir);
      INFO(name << ": " << r.err);
      CHECK(r.status == 2);
      CHECK(r.err.find(expected) != std::string::npos);
      CHECK_FALSE(std::filesystem::exists(dir / "out"));
    }
  dir.write("two.csv", "a,b\n1,2\n3,4\n5,6\n");
  auto r = run_rockfill("weibull two.csv --column c --output out", dir);
  CHECK(r.status == 2);
  CHECK(r.err.find("no column 'c' (columns: a, b)") != std::string::npos);
  r = run_rockfill("weibull missing.csv --output out", dir);
  CHECK(r.status == 2);
  CHECK(r.err.find("cannot be opened") != std::string::npos);
  r = run_rockfill("weibull two.csv --column a --plotting-position odd", dir);
  CHECK(r.status == 2);
  CHECK_FALSE(std::filesystem::exists(dir / "out"));
}

TEST_CASE("crushing calibration over campaigns: it matches the mean of the "
          "campaigns' fits, each campaign the one its seed gives alone",
          "[crushing][campaign]")
{
  TempDir           dir;
  const std::string campaign =
    "run '" ROCKFILL_SOURCE_DIR "/cases/crushing_campaign.prm' --quiet "
    "--set 'campaign/tests per class=4' --set output/plots=false ";
  const auto cal = run_rockfill(
    campaign + "--set calibration/enabled=true --set calibration/campaigns=2 "
               "--set 'calibration/max iterations=1' --output cal",
    dir);
  INFO(cal.err);
  REQUIRE(cal.status == 0);
  // the two campaigns on their own: the scene seed's and the derived one
  std::vector<double> sigma0, m;
  for (const unsigned k : {0u, 1u})
    {
      const std::string out = "c" + std::to_string(k);
      const auto        r   = run_rockfill(campaign + "--set scene/seed=" +
                                    std::to_string(campaign_seed(2026, k)) +
                                    " --output " + out,
                                  dir);
      REQUIRE(r.status == 0);
      boost::property_tree::ptree j;
      boost::property_tree::read_json(dir / (out + "/summary.json"), j);
      sigma0.push_back(
        j.get<double>("results.statistics.pooled.regression.sigma0_Pa"));
      m.push_back(j.get<double>("results.statistics.pooled.regression.m"));
    }
  CHECK(campaign_seed(2026, 0) == 2026);
  CHECK(campaign_seed(2026, 1) != 2026);
  CHECK(sigma0[0] != sigma0[1]);
  const auto table = CsvData::read(dir / "cal/calibration.csv");
  REQUIRE(table.rows.size() == 1);
  const auto &row = table.rows[0];
  CHECK(row[table.column("campaigns")] == 2);
  CHECK(row[table.column("sigma0_Pa")] ==
        Approx(0.5 * (sigma0[0] + sigma0[1])).epsilon(1e-9));
  // (calibration.csv holds 10 significant digits)
  CHECK(row[table.column("m")] == Approx(0.5 * (m[0] + m[1])).epsilon(1e-9));
  // s of two values: |a - b| / sqrt(2)
  CHECK(row[table.column("sigma0_std_Pa")] ==
        Approx(std::abs(sigma0[0] - sigma0[1]) / std::sqrt(2.0)).epsilon(1e-9));
}
