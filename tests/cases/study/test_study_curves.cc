// The pictures of an ensemble: the mean stage-end curve of each variant
// with its 95 % interval (curves.csv, curves.png) and the error against
// run time with error bars (ensemble_plot.csv, error_vs_time.png), against
// the runs' own summary.json figures.
#include <tests/cases/cli_helpers.h>
#include <tests/cases/study/study_helpers.h>

#include <cases/study/study.h>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <vector>

using namespace rockfill::testing;
using nlohmann::json;
using rockfill::cases::CsvData;

namespace
{
  /// 12 grains, loading to 1e5 and 2e5 Pa and unloading to 1e5 Pa, short
  /// stages with inertial masses x100 (about 1 s a run): two servo speeds
  /// on 3 specimens.
  std::string
  small_oedometer_study()
  {
    return "subsection study\n"
           "  set base scene  = " +
           std::string(ROCKFILL_SOURCE_DIR) +
           "/cases/oedometer_small.prm\n"
           "  set reference   = fast\n"
           "  set replicates  = 3\n"
           "  set seed        = 5\n"
           "  set parallel jobs = 2\n"
           "end\n"
           "subsection all variants\n"
           "  set specimen/number of grains = 12\n"
           "  set loading/stresses = 1e5, 2e5, 1e5\n"
           "  set loading/chain stresses = 2e5\n"
           "  set specimen/expansion duration = 0.01\n"
           "  set specimen/max duration = 0.01\n"
           "  set loading/max stage duration = 0.02\n"
           "  set loading/density scaling = 100\n"
           "  set loading/stress tolerance = 0.05\n"
           "  set loading/save specimen = false\n"
           "end\n"
           "subsection variant fast\n"
           "  set loading/max speed = 0.5\n"
           "end\n"
           "subsection variant slow\n"
           "  set loading/max speed = 0.25\n"
           "end\n";
  }

  json
  read_json(const std::string &file)
  {
    std::ifstream in(file);
    return json::parse(in);
  }

  double
  mean(const std::vector<double> &x)
  {
    double s = 0.0;
    for (const double v : x)
      s += v;
    return s / x.size();
  }

  double
  sample_std(const std::vector<double> &x)
  {
    const double m = mean(x);
    double       s = 0.0;
    for (const double v : x)
      s += (v - m) * (v - m);
    return std::sqrt(s / (x.size() - 1));
  }
} // namespace

TEST_CASE("study ensemble curves: the mean stage-end curve with its 95 % "
          "interval, the error against run time with error bars",
          "[study][ensemble]")
{
  TempDir dir;
  dir.write("oed.prm", small_oedometer_study());
  const auto r = run_rockfill("study oed.prm --output out --quiet", dir);
  INFO(r.out << r.err);
  REQUIRE(r.status == 0);
  const json study = read_json(dir / "out/study.json");

  // every run's stage ends, read from its own summary.json
  const auto curves = CsvData::read(dir / "out/curves.csv");
  // t(0.975, 2) = 4.302652729911275 (scipy.stats.t.ppf(0.975, 2))
  const double t2 = 4.302652729911275;
  // strain[g][s][k]: variant g, stage end s, replicate k
  std::vector<std::vector<std::vector<double>>> strain_of(2);
  for (std::size_t g = 0; g < 2; ++g)
    {
      const auto &runs = study.at("variants").at(g).at("runs");
      REQUIRE(runs.size() == 3);
      std::vector<json> stages;
      for (const auto &run : runs)
        stages.push_back(
          read_json(dir / ("out/" + run.at("folder").get<std::string>() +
                           "/summary.json"))["stages"]);
      const std::size_t n_stages = stages[0].size();
      REQUIRE(n_stages >= 3);
      std::set<std::size_t> checked;
      std::vector<int>      branch_of_row;
      for (std::size_t row = 0; row < curves.rows.size(); ++row)
        {
          const auto &c = curves.rows[row];
          if (c[curves.column("variant_index")] != double(g))
            continue;
          const auto          s = std::size_t(c[curves.column("stage")]);
          std::vector<double> strain, e;
          for (const auto &st : stages)
            {
              strain.push_back(st.at(s).at("axial_strain").get<double>());
              e.push_back(st.at(s).at("void_ratio").get<double>());
            }
          INFO("variant " << g << ", stage " << s);
          CHECK(c[curves.column("n")] == 3);
          CHECK(c[curves.column("target_stress_Pa")] ==
                stages[0].at(s).at("target_stress_Pa").get<double>());
          CHECK(c[curves.column("axial_strain_mean")] ==
                Approx(mean(strain)).epsilon(1e-9));
          CHECK(c[curves.column("axial_strain_std")] ==
                Approx(sample_std(strain)).epsilon(1e-8));
          CHECK(c[curves.column("void_ratio_ci95_high")] ==
                Approx(mean(e) + t2 * sample_std(e) / std::sqrt(3.0))
                  .epsilon(1e-9));
          checked.insert(s);
          strain_of[g].resize(n_stages);
          strain_of[g][s] = strain;
          branch_of_row.push_back(int(c[curves.column("branch")]));
        }
      CHECK(checked.size() == n_stages);
      // loading to 1e5 and 2e5 Pa, unloading to 1e5 Pa: two branches, the
      // turning stage end (2e5 Pa) in both
      CHECK(branch_of_row == std::vector<int>{0, 0, 1, 1});
    }

  // the slow variant's paired strain difference from the fast one
  for (const auto &c : curves.rows)
    if (c[curves.column("variant_index")] == 1)
      {
        const auto          s = std::size_t(c[curves.column("stage")]);
        std::vector<double> d;
        for (unsigned k = 0; k < 3; ++k)
          d.push_back(strain_of[1][s][k] - strain_of[0][s][k]);
        INFO("stage " << s);
        CHECK(c[curves.column("axial_strain_diff_mean")] ==
              Approx(mean(d)).epsilon(1e-9).margin(1e-15));
        CHECK(c[curves.column("axial_strain_diff_ci95_high")] ==
              Approx(mean(d) + t2 * sample_std(d) / std::sqrt(3.0))
                .epsilon(1e-8)
                .margin(1e-15));
      }

  // error against run time (CPU time: the runs ran 2 at a time): each
  // variant's mean with its interval, from runs.csv
  const auto runs = CsvData::read(dir / "out/runs.csv");
  const auto plot = CsvData::read(dir / "out/ensemble_plot.csv");
  REQUIRE(plot.rows.size() == 2);
  std::vector<double> slow_error, slow_cpu;
  for (const auto &row : runs.rows)
    if (row[runs.column("reference")] == 0)
      {
        slow_error.push_back(row[runs.column("error")]);
        slow_cpu.push_back(row[runs.column("cpu_time_s")]);
      }
  REQUIRE(slow_error.size() == 3);
  const auto &slow = plot.rows[1];
  CHECK(slow[plot.column("error_mean")] ==
        Approx(mean(slow_error)).epsilon(1e-9));
  CHECK(slow[plot.column("error_ci95_low")] ==
        Approx(mean(slow_error) - t2 * sample_std(slow_error) / std::sqrt(3.0))
          .epsilon(1e-8));
  CHECK(slow[plot.column("cpu_time_s_mean")] ==
        Approx(mean(slow_cpu)).epsilon(1e-9));
  CHECK(plot.rows[0][plot.column("error_mean")] == 0.0); // the reference
  // the pictures, where gnuplot (a set-up package) is installed
  CHECK(std::filesystem::file_size(dir / "out/curves.png") > 1000);
  CHECK(std::filesystem::file_size(dir / "out/error_vs_time.png") > 1000);
}
