// No crash and no silent nonsense during a run (issue 24): the watchdog
// checks every stage end, a stage of a few steps is a warning, a
// supercritical step is stopped by its energy growth, a specimen without
// bonds runs, and a run whose outputs hold a non-finite or impossible
// value ends "failed" naming it.
#include <cases/run/output_checks.h>

#include <dem/solver/simulation.h>

#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <limits>
#include <string>

#include <tests/cases/cli_helpers.h>

using namespace rockfill;
using Catch::Matchers::Contains;
using testing::TempDir;

namespace
{
  const std::string source = ROCKFILL_SOURCE_DIR;

  /// `rockfill run SCENE --output out ARGS` in `tmp`, quiet
  testing::CommandResult
  run_scene(const TempDir     &tmp,
            const std::string &scene,
            const std::string &args)
  {
    return testing::run_rockfill("run '" + scene + "' --output '" +
                                   (tmp / "out") + "' " + args +
                                   " --set output/progress=false"
                                   " --set output/plots=false",
                                 tmp);
  }

  std::string
  summary_of(const TempDir &tmp)
  {
    return testing::slurp(tmp / "out/summary.json");
  }
} // namespace

TEST_CASE("output checks: a non-finite or impossible value is named, a "
          "documented NaN is not",
          "[runtime]")
{
  const double nan = std::nan(""),
               inf = std::numeric_limits<double>::infinity();
  CHECK_THAT(cases::impossible_value("void_ratio", -17.0),
             Contains("void_ratio = -17") && Contains("must be > 0"));
  CHECK(cases::impossible_value("final_void_ratio", 0.26).empty());
  CHECK_THAT(cases::impossible_value("porosity", 1.5), Contains("(0, 1)"));
  CHECK_THAT(cases::impossible_value("top_stress_Pa", nan),
             Contains("top_stress_Pa") && Contains("not finite"));
  CHECK_THAT(cases::impossible_value("kinetic_energy_J", inf),
             Contains("not finite"));
  // docs/outputs.md: NaN without fragment tracking, infinite while nothing
  // carries load
  CHECK(cases::impossible_value("n_fragments", nan).empty());
  CHECK(cases::impossible_value("unbalanced_ratio", inf).empty());

  cases::Json doc = {{"status", "running"},
                     {"results", {{"peak", 1e5}, {"final_void_ratio", -50.0}}}};
  CHECK_THAT(cases::impossible_in_json(doc),
             Contains("results/final_void_ratio: final_void_ratio = -50"));
  doc["results"]["final_void_ratio"] = 0.2;
  CHECK(cases::impossible_in_json(doc).empty());
  doc["stages"] = cases::Json::array({cases::Json{{"K0", nan}}});
  CHECK_THAT(cases::impossible_in_json(doc), Contains("stages/0/K0"));

  TempDir           tmp;
  const std::string csv =
    tmp.write("t.csv", "time_s,n_fragments,void_ratio\n0,nan,0.3\n1,nan,0.2\n");
  CHECK(cases::impossible_in_csv(csv, "t.csv").empty());
  tmp.write("u.csv", "time_s,top_stress_Pa\n0,1\n1,nan\n");
  CHECK_THAT(cases::impossible_in_csv(tmp / "u.csv", "u.csv"),
             Contains("u.csv:3: top_stress_Pa"));
}

TEST_CASE("watchdog: check_now() checks whatever the step count and names "
          "when",
          "[runtime]")
{
  dem::Simulation<2> sim;
  sim.particles.add_disk(dem::Vec<2>(0.0, 0.0), 0.01, 2000.0);
  sim.particles.add_disk(dem::Vec<2>(0.05, 0.0), 0.01, 2000.0);
  sim.contact.linear().kn = 1e6;
  sim.initialise();
  sim.step();
  CHECK_NOTHROW(sim.check_now("at the end of stage 'a'"));
  // a NaN that appeared within the watchdog's interval (100 steps)
  sim.particles.v[1].x() = std::nan("");
  sim.step();
  REQUIRE(sim.n_steps() < sim.watchdog.interval);
  try
    {
      sim.check_now("at the end of stage 'b'");
      FAIL("no error");
    }
  catch (const dem::SimulationError &e)
    {
      CHECK_THAT(std::string(e.what()),
                 Contains("at the end of stage 'b'") && Contains("body 1") &&
                   Contains("non-finite"));
    }
}

namespace
{
  /// a short box scene: 60 disks, 0.05 s of settling, 0.02 s of servo
  const std::string short_box =
    " --set 'packing/number of disks=60' --set 'settle/max duration=0.05'"
    " --set 'compression/max duration=0.02'";
} // namespace

TEST_CASE("runtime: a step above the critical one, forced, is stopped by "
          "the watchdog naming the kinetic energy",
          "[runtime][scene]")
{
  TempDir    tmp;
  const auto r =
    run_scene(tmp,
              source + "/cases/box_demo.prm",
              short_box + " --set 'integration/time step=1e-3'"
                          " --set 'integration/allow supercritical time "
                          "step=true'");
  INFO(r.out << r.err);
  CHECK(r.status == 1);
  const std::string s = summary_of(tmp);
  CHECK_THAT(s,
             Contains("\"status\": \"failed\"") &&
               Contains("kinetic energy blow-up"));
}

TEST_CASE("runtime: very soft contacts (a step longer than the stages) end "
          "failed, never ok with an impossible void ratio",
          "[runtime][scene]")
{
  TempDir    tmp;
  const auto r = run_scene(tmp,
                           source + "/cases/box_demo.prm",
                           short_box + " --set 'contact/normal stiffness=1e-3'"
                                       " --set 'contact/shear stiffness=1e-3'"
                                       " --set 'walls/normal stiffness=1e-3'"
                                       " --set 'walls/shear stiffness=1e-3'");
  INFO(r.out << r.err);
  CHECK(r.status == 1);
  const std::string s = summary_of(tmp);
  CHECK_THAT(s, Contains("\"status\": \"failed\""));
  // the stages took a step or two: the warning names the step
  CHECK_THAT(s, Contains("took only") && Contains("for a stage of"));
}

namespace
{
  /// a specimen file of nine unbonded one-disk grains (r = 14.9 mm) in a
  /// 0.1 m x 0.1 m cell: "bonds 0"
  std::string
  unbonded_specimen()
  {
    std::string s = "rockfill-specimen 1\ncell 0.1 0.1 2052\nwalls 4\n"
                    "0 0 0.1 0\n0.1 0 0.1 0.1\n0.1 0.1 0 0.1\n0 0.1 0 0\n"
                    "grains 9\n";
    for (int k = 0; k < 9; ++k)
      s += "0.0149\n";
    s += "bodies 9\n";
    for (int k = 0; k < 9; ++k)
      s += std::to_string(0.02 + 0.03 * (k % 3)) + " " +
           std::to_string(0.0151 + 0.03 * (k / 3)) + " 0 0 0 0 1 " +
           std::to_string(k) + "\n0 0 0.0149\n";
    return s + "bonds 0\nbroken_in_preparation 0\nend\n";
  }

  /// the oedometer on that specimen (written into `tmp`): one short stage
  std::string
  unbonded_test(const TempDir &tmp)
  {
    tmp.write("unbonded.txt", unbonded_specimen());
    return " --set specimen/source=file --set 'specimen/file=" +
           (tmp / "unbonded.txt") +
           "' --set 'loading/stresses=1e5' --set 'loading/chain stresses='"
           " --set 'loading/max stage duration=0.01'";
  }
} // namespace

TEST_CASE("runtime: a specimen file with no bonds (unbonded grains) runs: "
          "no crash, zero bonds, a physical void ratio",
          "[runtime][scene]")
{
  TempDir    tmp;
  const auto r =
    run_scene(tmp, source + "/cases/oedometer_small.prm", unbonded_test(tmp));
  INFO(r.out << r.err);
  REQUIRE(r.status == 0);
  const std::string s = summary_of(tmp);
  CHECK_THAT(s,
             Contains("\"status\": \"ok\"") && Contains("\"bonds\": 0") &&
               Contains("\"broken_bonds_percent_final\": 0.0"));
  // e = (A_cell - A_grains)/A_grains = 0.01/(9 pi 0.0149^2) - 1 = 0.593
  // before loading (the summary's initial void ratio)
  CHECK_THAT(s, Contains("\"initial_void_ratio\": 0.593"));
}

TEST_CASE("runtime: contacts without stiffness are stopped before their "
          "first step puts the grains at infinity",
          "[runtime][scene]")
{
  TempDir    tmp;
  const auto r =
    run_scene(tmp,
              source + "/cases/oedometer_small.prm",
              unbonded_test(tmp) + " --set 'contact/normal stiffness=0'"
                                   " --set 'contact/shear stiffness=0'"
                                   " --set 'walls/normal stiffness=0'"
                                   " --set 'walls/shear stiffness=0'");
  INFO(r.out << r.err);
  CHECK(r.status == 1);
  CHECK_THAT(summary_of(tmp),
             Contains("\"status\": \"failed\"") &&
               Contains("the critical time step is inf s"));
}
