// `rockfill study`: the error metrics against hand values, the runner on a
// tiny base scene, bad study files; and the watchdog's diagnosis of a
// forced unstable scene in summary.json.
#include <tests/cases/cli_helpers.h>
#include <tests/cases/column_scene.h>
#include <tests/cases/study/study_helpers.h>

#include <cases/study/study.h>
#include <cases/study/study_steps.h>

#include <boost/property_tree/json_parser.hpp>
#include <boost/property_tree/ptree.hpp>

#include <catch2/catch.hpp>

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

using namespace rockfill::testing;
using rockfill::cases::CsvData;
using rockfill::cases::CurveError;
using rockfill::cases::CurveMetricSpec;

namespace
{
  /// A history: loading to 1 MPa, unloading to 0.2 MPa; sigma = E eps on
  /// loading, sigma = 1e6 - E_u (eps_peak - eps) on unloading.
  CsvData
  history(const double load_factor, const double strain_factor)
  {
    CsvData d;
    d.columns = {"stage", "target_stress_Pa", "axial_strain", "top_stress_Pa"};
    const double E = 1e8, Eu = 4e8, eps_peak = 1e6 / E;
    for (int k = 0; k <= 100; ++k)
      {
        const double eps = eps_peak * k / 100.0;
        d.rows.push_back({k < 50 ? 1.0 : 2.0,
                          k < 50 ? 5e5 : 1e6,
                          strain_factor * eps,
                          load_factor * E * eps});
      }
    for (int k = 1; k <= 100; ++k)
      {
        const double s   = 1e6 - 8e5 * k / 100.0;
        const double eps = eps_peak - (1e6 - s) / Eu;
        d.rows.push_back({3.0, 2e5, strain_factor * eps, load_factor * s});
      }
    return d;
  }

  /// Stage ends: strain of each stage.
  CsvData
  stages(const double strain_factor)
  {
    CsvData d;
    d.columns = {"stage", "target_stress_Pa", "axial_strain", "top_stress_Pa"};
    d.rows    = {{0, 5e3, 0.0, 5e3},
                 {1, 5e5, strain_factor * 0.005, 5e5},
                 {2, 1e6, strain_factor * 0.01, 1e6},
                 {3, 2e5, strain_factor * 0.008, 2e5}};
    return d;
  }

  /// A study of the column scene over the given safety factors of the
  /// automatic step, the first one the reference.
  std::string
  column_study_of(const std::vector<std::string> &safety_factors)
  {
    std::string s = "# safety factors of the automatic step\n"
                    "subsection study\n"
                    "  set base scene = column.prm\n"
                    "  set reference  = sf " +
                    safety_factors.front() + "\nend\n";
    for (const auto &f : safety_factors)
      s += "subsection variant sf " + f +
           "\n  set integration/safety factor = " + f + "\nend\n";
    return s;
  }

  const std::string column_study = column_study_of({"0.05", "0.2", "0.5", "1"});

  /// The study file with `lines` added to its subsection study (which
  /// comes first and ends at the first "end").
  std::string
  with_study_lines(std::string study, const std::string &lines)
  {
    study.insert(study.find("end\n"), lines);
    return study;
  }
} // namespace

TEST_CASE("study metrics: stress at matched strains and strain at the stage "
          "ends against hand values",
          "[study]")
{
  CurveMetricSpec spec;
  SECTION("stress 1 % high everywhere: relative L2 and max 0.01")
  {
    CurveError e;
    rockfill::cases::curve_stress_error(history(1, 1),
                                        history(1.01, 1),
                                        spec,
                                        e);
    CHECK(e.stress_l2 == Approx(0.01).epsilon(1e-9));
    CHECK(e.stress_max == Approx(0.01).epsilon(1e-9));
    CHECK(e.stress_max_Pa == Approx(0.01 * 1e6).epsilon(1e-9));
    CHECK(e.n_outside == 0);
  }
  SECTION("identical curves: zero")
  {
    CurveError e;
    rockfill::cases::curve_stress_error(history(1, 1), history(1, 1), spec, e);
    CHECK(e.stress_l2 == 0.0);
    CHECK(e.stress_max == 0.0);
  }
  SECTION("strain 2 % larger: the stress at matched strain of the loading "
          "branch is 2 % high; rows beyond the reference strain are left out")
  {
    // loading branch sigma = E eps / 1.02 at the variant's strain x 1.02:
    // at a given strain the variant's stress is 1/1.02 of the reference;
    // the unloading branch is steeper (E_u), its deviation larger
    CurveError e;
    rockfill::cases::curve_stress_error(history(1, 1),
                                        history(1, 1.02),
                                        spec,
                                        e);
    CHECK(e.n_outside > 0);
    CHECK(e.stress_l2 > 1.0 - 1.0 / 1.02 - 1e-12);
  }
  SECTION("stage-end strains 2 % larger: strain L2 and max 0.02")
  {
    CurveError e;
    rockfill::cases::curve_stage_error(stages(1), stages(1.02), spec, e);
    CHECK(e.strain_l2 == Approx(0.02).epsilon(1e-9));
    CHECK(e.strain_max == Approx(0.02).epsilon(1e-9));
    CHECK(e.strain_max_abs == Approx(0.02 * 0.01).epsilon(1e-9));
    CHECK(e.n_stages == 4);
  }
  SECTION("relative differences and the Pareto front by hand")
  {
    CHECK(rockfill::cases::relative_difference(5.0, 4.0) == Approx(0.25));
    CHECK(rockfill::cases::relative_difference(2.43 * 0.9, 2.43) ==
          Approx(0.1));
    // (time, error): (1, 0.1) (2, 0.05) (3, 0.2) (4, 0) (1.5, 0.1)
    const auto f = rockfill::cases::pareto_front({1, 2, 3, 4, 1.5},
                                                 {0.1, 0.05, 0.2, 0.0, 0.1});
    CHECK(f == std::vector<bool>{true, true, false, true, false});
  }
}

TEST_CASE("study runner on a tiny base scene: reference error zero, coarser "
          "steps positive and ordered",
          "[study]")
{
  TempDir dir;
  write_column_scene(dir);
  dir.write("study.prm", column_study);
  const auto r = run_rockfill("study study.prm --output out --quiet", dir);
  INFO(r.out << r.err);
  REQUIRE(r.status == 0);
  CHECK(r.out.find("one at a time") == std::string::npos); // --quiet
  const auto csv = CsvData::read(dir / "out/study.csv");
  REQUIRE(csv.rows.size() == 4);
  const auto e = csv.column("error"), ref = csv.column("reference");
  const auto t = csv.column("wall_clock_s"), p = csv.column("pareto");
  CHECK(csv.rows[0][ref] == 1);
  CHECK(csv.rows[0][e] == 0.0);
  // errors of safety factors 0.2 < 0.5 < 1: positive and ordered
  CHECK(csv.rows[1][e] > 0.0);
  CHECK(csv.rows[1][e] < csv.rows[2][e]);
  CHECK(csv.rows[2][e] < csv.rows[3][e]);
  // the stress error of the coarsest step is small: below 2 %
  CHECK(csv.rows[3][e] < 0.02);
  for (const auto &row : csv.rows)
    CHECK(row[t] > 0.0);
  CHECK(csv.rows[0][p] == 1); // zero error: nothing dominates it
  boost::property_tree::ptree j;
  boost::property_tree::read_json(dir / "out/study.json", j);
  CHECK(j.get<std::string>("metric") == "curve");
  CHECK(j.get<std::string>("timing").find("one at a time") !=
        std::string::npos);
  CHECK(std::filesystem::exists(dir / "out/variants/sf_0.2/summary.json"));
  CHECK(std::filesystem::exists(dir / "out/variants/sf_0.2/history.csv"));

  // untimed parallel runs give the same errors (deterministic runs)
  const auto r2 =
    run_rockfill("study study.prm --output par --quiet --jobs 2", dir);
  REQUIRE(r2.status == 0);
  const auto csv2 = CsvData::read(dir / "par/study.csv");
  for (std::size_t k = 0; k < 4; ++k)
    CHECK(csv2.rows[k][e] ==
          Approx(csv.rows[k][e]).epsilon(1e-6).margin(1e-15));
  boost::property_tree::read_json(dir / "par/study.json", j);
  CHECK(j.get<std::string>("timing").find("NOT comparable") !=
        std::string::npos);
}

TEST_CASE("bad study files: exit 2, the parameter named, nothing written",
          "[study]")
{
  TempDir dir;
  write_column_scene(dir);
  auto expect = [&](const std::string &from,
                    const std::string &to,
                    const std::string &needle) {
    std::string s   = column_study;
    const auto  pos = s.find(from);
    REQUIRE(pos != std::string::npos);
    s.replace(pos, from.size(), to);
    dir.write("bad.prm", s);
    const auto r = run_rockfill("study bad.prm --output out", dir);
    INFO("stderr: " << r.err);
    CHECK(r.status == 2);
    CHECK(r.err.find(needle) != std::string::npos);
    CHECK_FALSE(std::filesystem::exists(dir / "out"));
  };
  expect("set reference  = sf 0.05",
         "set reference  = sf 0.01",
         "'study/reference' = 'sf 0.01' is not a variant");
  expect("set base scene = column.prm",
         "set base scene = nothing.prm",
         "'study/base scene' = 'nothing.prm': no such file");
  expect("set reference  = sf 0.05",
         "set reference  = sf 0.05\n  set jobs = 2",
         "unknown parameter 'study/jobs'");
  expect("set integration/safety factor = 0.2",
         "set integration/safety factr = 0.2",
         "variant 'sf 0.2'");
  expect("set integration/safety factor = 0.5",
         "set integration/safety factor = 5",
         "'integration/safety factor' = '5' is not allowed");
  expect("set reference  = sf 0.05",
         "set reference  = sf 0.05\n  set parallel jobs = 0",
         "'study/parallel jobs' = '0'");
}

TEST_CASE("a time step forced above the critical one is caught by the "
          "watchdog: status failed with the diagnosis",
          "[study][stability]")
{
  TempDir dir;
  write_column_scene(dir);
  // the critical step of the column is 1.6e-4 s: 1e-3 s is ~6x above it
  // (the code's bound sqrt(m/K) is conservative: 3x still runs)
  const auto refused = run_rockfill(
    "run column.prm --output refused --set 'integration/time step=1e-3'", dir);
  INFO(refused.out << refused.err);
  CHECK(refused.status != 0);
  CHECK((refused.out + refused.err).find("above the critical time step") !=
        std::string::npos);
  const auto r =
    run_rockfill("run column.prm --output out --set 'integration/time "
                 "step=1e-3' --set 'integration/allow supercritical "
                 "time step=true'",
                 dir);
  INFO(r.out << r.err);
  CHECK(r.status == 1);
  boost::property_tree::ptree j;
  boost::property_tree::read_json(dir / "out/summary.json", j);
  CHECK(j.get<std::string>("status") == "failed");
  const std::string reason = j.get<std::string>("reason");
  // the diagnosis: members thrown out of the box (the first check, at
  // step 100) or the kinetic-energy blow-up, with the time step against
  // the critical one as the remedy
  CHECK((reason.find("left the domain") != std::string::npos ||
         reason.find("unstable") != std::string::npos));
  CHECK(reason.find("time step") != std::string::npos);
  CHECK(reason.find("critical") != std::string::npos);
  // within a few watchdog checks (every 100 steps): "at step N", N <= 400
  const auto at = reason.find("at step ");
  REQUIRE(at != std::string::npos);
  CHECK(std::stoul(reason.substr(at + 8)) <= 400);
}

TEST_CASE("study --reuse: variants finished by the same command are read "
          "back, a changed one runs again",
          "[study]")
{
  namespace fs = std::filesystem;
  TempDir dir;
  write_column_scene(dir);
  const std::string two = column_study_of({"0.05", "1"});
  dir.write("study.prm", two);
  const auto r = run_rockfill("study study.prm --output out --quiet", dir);
  INFO(r.out << r.err);
  REQUIRE(r.status == 0);
  const auto csv = CsvData::read(dir / "out/study.csv");
  REQUIRE(csv.rows.size() == 2);
  const auto     e = csv.column("error"), t = csv.column("wall_clock_s");
  const fs::path ref_summary = dir / "out/variants/sf_0.05/summary.json",
                 var_summary = dir / "out/variants/sf_1/summary.json";
  const auto ref_time        = fs::last_write_time(ref_summary),
             var_time        = fs::last_write_time(var_summary);

  // the same study with --reuse runs nothing: the variants' files are
  // untouched and the table (errors and each variant's own wall-clock) is
  // the same
  const auto r2 = run_rockfill("study study.prm --output out --reuse", dir);
  INFO(r2.out << r2.err);
  REQUIRE(r2.status == 0);
  CHECK(r2.out.find("'sf 1': reused") != std::string::npos);
  CHECK(fs::last_write_time(ref_summary) == ref_time);
  CHECK(fs::last_write_time(var_summary) == var_time);
  const auto csv2 = CsvData::read(dir / "out/study.csv");
  REQUIRE(csv2.rows.size() == 2);
  for (std::size_t k = 0; k < 2; ++k)
    {
      CHECK(csv2.rows[k][e] == csv.rows[k][e]);
      CHECK(csv2.rows[k][t] == csv.rows[k][t]);
    }

  // a changed variant (another command line) runs again, the other not
  auto changed = two;
  changed.replace(changed.find("safety factor = 1"), 17, "safety factor = 0.9");
  dir.write("study.prm", changed);
  const auto r3 =
    run_rockfill("study study.prm --output out --quiet --reuse", dir);
  INFO(r3.out << r3.err);
  REQUIRE(r3.status == 0);
  CHECK(fs::last_write_time(ref_summary) == ref_time);
  CHECK(fs::last_write_time(var_summary) != var_time);
  const auto csv3 = CsvData::read(dir / "out/study.csv");
  REQUIRE(csv3.rows.size() == 2);
  CHECK(csv3.rows[0][e] == 0.0);
  CHECK(csv3.rows[1][e] > 0.0);
  CHECK(csv3.rows[1][e] != csv.rows[1][e]); // safety 0.9, not 1

  // without --reuse every variant runs again
  const auto r4 = run_rockfill("study study.prm --output out --quiet", dir);
  REQUIRE(r4.status == 0);
  CHECK(fs::last_write_time(ref_summary) != ref_time);
}

TEST_CASE("study: a variant name that would leave variants/ is refused at "
          "input",
          "[study][bad-input]")
{
  TempDir dir;
  write_column_scene(dir);
  std::string s = column_study;
  s.replace(s.find("variant sf 0.2"), 14, "variant ..");
  s.replace(s.find("variant sf 0.5"), 14, "variant a/b");
  s.replace(s.find("variant sf 1"), 12, "variant .hidden");
  dir.write("bad.prm", s);
  const auto r = run_rockfill("study bad.prm --output out", dir);
  INFO("stderr: " << r.err);
  CHECK(r.status == 2);
  // all three at once, each with the study file and line
  CHECK(r.err.find("bad.prm:10: variant name '..' starts with '.'") !=
        std::string::npos);
  CHECK(r.err.find("bad.prm:13: variant name 'a/b' contains '/'") !=
        std::string::npos);
  CHECK(r.err.find("variant name '.hidden' starts with '.'") !=
        std::string::npos);
  CHECK(r.err.find("allowed: printable characters except '/'") !=
        std::string::npos);
  CHECK_FALSE(std::filesystem::exists(dir / "out"));
  CHECK_FALSE(std::filesystem::exists(dir / "variants"));
  // a control character in a name: the study file is no text file
  s = column_study;
  s.replace(s.find("variant sf 1"), 12, "variant x\x01y");
  dir.write("bad.prm", s);
  const auto c = run_rockfill("study bad.prm --output out", dir);
  CHECK(c.status == 2);
  CHECK(c.err.find("is not a text file") != std::string::npos);
  CHECK_FALSE(std::filesystem::exists(dir / "out"));
}

TEST_CASE("study: variants that cannot start are all reported before any "
          "runs",
          "[study][bad-input]")
{
  TempDir dir;
  write_column_scene(dir);
  // a time step 6x above the critical one is refused by `rockfill run`
  // while it builds the scene (prepare), not by the parameter checks
  std::string s = column_study;
  s.replace(s.find("safety factor = 0.5"),
            19,
            "time step = 1e-3\n  set integration/safety factor = 0.5");
  s.replace(s.find("safety factor = 1\n"),
            18,
            "time step = 1e-3\n  set integration/safety factor = 1\n");
  dir.write("bad.prm", s);
  const auto r = run_rockfill("study bad.prm --output out", dir);
  INFO("stderr: " << r.err);
  CHECK(r.status == 2);
  CHECK(r.err.find("variant 'sf 0.5': integration/time step") !=
        std::string::npos);
  CHECK(r.err.find("variant 'sf 1': integration/time step") !=
        std::string::npos);
  CHECK(r.err.find("variant 'sf 0.05'") == std::string::npos);
  CHECK_FALSE(std::filesystem::exists(dir / "out"));
}

TEST_CASE("study: a metric that cannot be computed fails the study (exit 1) "
          "and study.json names the variant and the metric",
          "[study]")
{
  TempDir dir;
  write_column_scene(dir);
  const std::string s = with_study_lines(
    column_study_of({"0.05", "1"}),
    "  set metric  = scalars\n  set scalars = results/no_such_key\n");
  dir.write("study.prm", s);
  const auto r = run_rockfill("study study.prm --output out --quiet", dir);
  INFO(r.out << r.err);
  CHECK(r.status == 1);
  boost::property_tree::ptree j;
  boost::property_tree::read_json(dir / "out/study.json", j);
  CHECK(j.get<std::string>("status") == "failed");
  const auto failures = j.get_child("failures");
  CHECK(failures.size() == 2);
  const std::string first = failures.begin()->second.data();
  CHECK(first.find("variant 'sf 0.05': error not computed: metric scalars: "
                   "scalar 'results/no_such_key'") != std::string::npos);
  for (const auto &[key, v] : j.get_child("variants"))
    {
      CHECK(v.get<std::string>("status") == "ok"); // the runs were fine
      CHECK(v.get<std::string>("error_status") == "failed");
      CHECK(v.get<std::string>("error_reason").find("results/no_such_key") !=
            std::string::npos);
    }
}

TEST_CASE("study: a runtime failure (logs/ is a file) exits 1 with the "
          "reason and does not abort",
          "[study]")
{
  TempDir dir;
  write_column_scene(dir);
  dir.write("study.prm", column_study_of({"0.05", "1"}));
  std::filesystem::create_directory(dir / "out");
  dir.write("out/logs", "not a folder\n");
  const auto r = run_rockfill("study study.prm --output out --quiet", dir);
  INFO(r.out << r.err);
  CHECK(r.status == 1);
  CHECK(r.err.rfind("rockfill: error: study stopped: ", 0) == 0);
  boost::property_tree::ptree j;
  boost::property_tree::read_json(dir / "out/study.json", j);
  CHECK(j.get<std::string>("status") == "failed");
  CHECK(j.get<std::string>("reason").find("logs") != std::string::npos);
}

namespace
{
  /// The pids of the processes in folder `cwd` whose command line holds
  /// `text`.
  std::vector<int>
  processes_with(const std::string &cwd, const std::string &text)
  {
    std::vector<int> pids;
    for (const auto &e : std::filesystem::directory_iterator("/proc"))
      {
        const std::string name = e.path().filename().string();
        if (name.find_first_not_of("0123456789") != std::string::npos)
          continue;
        std::string cmd = slurp(e.path().string() + "/cmdline");
        for (auto &c : cmd)
          c = c == '\0' ? ' ' : c;
        std::error_code ec;
        const auto where = std::filesystem::read_symlink(e.path() / "cwd", ec);
        if (!ec && where == std::filesystem::path(cwd) &&
            cmd.find(text) != std::string::npos)
          pids.push_back(std::stoi(name));
      }
    return pids;
  }

  /// Starts `rockfill ARGS...` in `cwd` (stdout, stderr to files there).
  pid_t
  start_rockfill(const TempDir &cwd, std::vector<std::string> args)
  {
    args.insert(args.begin(), ROCKFILL_EXECUTABLE);
    std::vector<char *> argv;
    for (auto &a : args)
      argv.push_back(a.data());
    argv.push_back(nullptr);
    const pid_t pid = fork();
    if (pid == 0)
      {
        if (chdir(cwd.path().c_str()) != 0)
          _exit(127);
        const int out = open(".stdout", O_WRONLY | O_CREAT | O_TRUNC, 0644);
        dup2(out, 1);
        dup2(out, 2);
        execv(argv[0], argv.data());
        _exit(127);
      }
    return pid;
  }
} // namespace

TEST_CASE("study: SIGTERM is forwarded to the running variants, which are "
          "waited for, and study.json says interrupted",
          "[study][signal]")
{
  namespace fs = std::filesystem;
  TempDir dir;
  // a compression of ~minutes: the variants are still running when the
  // signal comes
  std::string slow = column_scene();
  slow.replace(slow.find("set velocity     = 0.05"),
               23,
               "set velocity     = 1e-5");
  slow.replace(slow.find("set max duration = 0.2"),
               22,
               "set max duration = 1000");
  write_column_scene(dir, slow);
  const std::string s = with_study_lines(column_study_of({"0.05", "0.2", "1"}),
                                         "  set parallel jobs = 2\n");
  dir.write("study.prm", s);
  const pid_t study =
    start_rockfill(dir, {"study", "study.prm", "--output", "out", "--quiet"});
  REQUIRE(study > 0);
  // both running variants have started their runs (summary.json "running")
  const auto t0 = std::chrono::steady_clock::now();
  while ((!fs::exists(dir / "out/variants/sf_0.05/summary.json") ||
          !fs::exists(dir / "out/variants/sf_0.2/summary.json")) &&
         std::chrono::steady_clock::now() - t0 < std::chrono::seconds(60))
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  // summary.json is written just before a run installs its stop handler
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  const std::string variants = "out/variants/sf_";
  CHECK(processes_with(dir.path(), variants).size() == 2);
  kill(study, SIGTERM);
  int raw = 0;
  REQUIRE(waitpid(study, &raw, 0) == study);
  INFO(slurp(dir / ".stdout"));
  // the exit status of `rockfill run` stopped by SIGTERM: 128 + 15
  REQUIRE(WIFEXITED(raw));
  CHECK(WEXITSTATUS(raw) == 128 + SIGTERM);
  // no variant outlives the study
  CHECK(processes_with(dir.path(), variants).empty());
  boost::property_tree::ptree j;
  boost::property_tree::read_json(dir / "out/study.json", j);
  CHECK(j.get<std::string>("status") == "interrupted");
  CHECK(j.get<std::string>("stopped_by") == "SIGTERM");
  std::vector<std::string> status;
  for (const auto &[key, v] : j.get_child("variants"))
    status.push_back(v.get<std::string>("status"));
  CHECK(status ==
        std::vector<std::string>{"interrupted", "interrupted", "not run"});
  const auto csv = CsvData::read(dir / "out/study.csv");
  CHECK(csv.rows.size() == 3);
  // each stopped run wrote its own summary: interrupted
  boost::property_tree::read_json(dir / "out/variants/sf_0.2/summary.json", j);
  CHECK(j.get<std::string>("status") == "interrupted");
}

TEST_CASE("study replicates: paired seeds, statistics from the runs' own "
          "values, a replicate reproduced by its seed",
          "[study][ensemble]")
{
  TempDir dir;
  write_crushing_study(dir,
                       "  set replicates    = 3\n"
                       "  set seed          = 7\n"
                       "  set parallel jobs = 2\n");
  const auto r = run_rockfill("study ens.prm --output out", dir);
  INFO(r.out << r.err);
  REQUIRE(r.status == 0);
  CHECK(r.out.find("paired") != std::string::npos);
  boost::property_tree::ptree j;
  boost::property_tree::read_json(dir / "out/study.json", j);
  CHECK(j.get<std::string>("replicates.mode") == "specimens");
  const auto &variants = j.get_child("variants");
  REQUIRE(variants.size() == 2);

  // the F_f of every run, read from its own summary.json
  std::vector<std::vector<double>> ff(2);
  std::vector<std::vector<long>>   seeds(2);
  std::size_t                      g = 0;
  for (const auto &[key, v] : variants)
    {
      REQUIRE(v.get_child("runs").size() == 3);
      for (const auto &[k2, run] : v.get_child("runs"))
        {
          seeds[g].push_back(run.get<long>("seed"));
          ff[g].push_back(json_double(
            dir / ("out/" + run.get<std::string>("folder") + "/summary.json"),
            "results.F_f_N"));
        }
      ++g;
    }
  // paired: replicate k of both variants has the same seed, derived from
  // the study's; the replicates' seeds differ and so do their specimens
  CHECK(seeds[0] == seeds[1]);
  for (unsigned k = 0; k < 3; ++k)
    CHECK(seeds[0][k] == rockfill::cases::study::replicate_seed(7, k));
  CHECK(seeds[0][0] != seeds[0][1]);
  CHECK(ff[0][0] != ff[0][1]);

  // statistics by hand: mean, s with n - 1, t(0.975, 2) = 4.302652729911275
  // (scipy.stats.t.ppf(0.975, 2))
  auto mean = [](const std::vector<double> &v) {
    return (v[0] + v[1] + v[2]) / 3.0;
  };
  auto sdev = [&](const std::vector<double> &v) {
    const double m = mean(v);
    return std::sqrt(((v[0] - m) * (v[0] - m) + (v[1] - m) * (v[1] - m) +
                      (v[2] - m) * (v[2] - m)) /
                     2.0);
  };
  const auto &slow = variants.front().second;
  const auto &fast = variants.back().second;
  CHECK(slow.get<double>("metrics.F_f_N.mean") ==
        Approx(mean(ff[0])).epsilon(1e-12));
  CHECK(slow.get<double>("metrics.F_f_N.std") ==
        Approx(sdev(ff[0])).epsilon(1e-10));
  CHECK(
    slow.get_child("metrics.F_f_N.ci95").front().second.get_value<double>() ==
    Approx(mean(ff[0]) - 4.302652729911275 * sdev(ff[0]) / std::sqrt(3.0))
      .epsilon(1e-8)); // Boost.Math's t quantile: ~1e-10 relative
  CHECK(slow.get<unsigned>("metrics.F_f_N.n") == 3);
  CHECK_FALSE(bool(slow.get_child_optional("difference_vs_reference")));
  std::vector<double> d = {ff[1][0] - ff[0][0],
                           ff[1][1] - ff[0][1],
                           ff[1][2] - ff[0][2]};
  CHECK(fast.get<double>("difference_vs_reference.F_f_N.mean") ==
        Approx(mean(d)).epsilon(1e-10));
  CHECK(fast.get<double>("difference_vs_reference.F_f_N.std") ==
        Approx(sdev(d)).epsilon(1e-10));
  const double p = fast.get<double>("difference_vs_reference.F_f_N.p_value");
  CHECK(p > 0.0);
  CHECK(p <= 1.0);

  // study.csv: one row per variant; runs.csv: one row per run
  const auto csv = CsvData::read(dir / "out/study.csv");
  REQUIRE(csv.rows.size() == 2);
  CHECK(csv.rows[0][csv.column("f_f_n_mean")] ==
        Approx(mean(ff[0])).epsilon(1e-9));
  CHECK(csv.rows[1][csv.column("f_f_n_diff_mean")] ==
        Approx(mean(d)).epsilon(1e-9));
  CHECK(CsvData::read(dir / "out/runs.csv").rows.size() == 6);

  // a replicate is reproduced by `rockfill run` with its recorded seed
  const auto again =
    run_rockfill("run crushing.prm --output again --quiet --set "
                 "output/plots=false --set \"crushing/platen speed=0.05\" "
                 "--set scene/seed=" +
                   std::to_string(seeds[1][2]),
                 dir);
  REQUIRE(again.status == 0);
  CHECK(json_double(dir / "again/summary.json", "results.F_f_N") == ff[1][2]);
}

TEST_CASE("study replicates: a variant's own count, trajectories mode's "
          "gravity perturbation",
          "[study][ensemble]")
{
  TempDir dir;
  write_column_scene(dir);
  std::string s =
    with_study_lines(column_study_of({"0.05", "0.5"}),
                     "  set replicates     = 3\n"
                     "  set replicate mode = trajectories\n"
                     "  set scalars        = results/top_wall_stress_Pa\n");
  s += "subsection variant sf 0.5\n  set replicates = 2\nend\n";
  dir.write("traj.prm", s);
  const auto r = run_rockfill("study traj.prm --output out --quiet", dir);
  INFO(r.out << r.err);
  REQUIRE(r.status == 0);
  boost::property_tree::ptree j;
  boost::property_tree::read_json(dir / "out/study.json", j);
  const auto &variants = j.get_child("variants");
  REQUIRE(variants.size() == 2);
  const auto &ref = variants.front().second;
  REQUIRE(ref.get_child("runs").size() == 3);
  CHECK(variants.back().second.get_child("runs").size() == 2);
  // replicate k: gravity 9.81 (1 + 1e-9 k), the first one unperturbed
  unsigned k = 0;
  for (const auto &[key, run] : ref.get_child("runs"))
    {
      CHECK(run.get<double>("gravity_m_per_s2") ==
            Approx(9.81 * (1.0 + 1e-9 * k)).epsilon(1e-15));
      ++k;
    }
  // the difference is paired over the 2 replicates both variants have
  CHECK(variants.back().second.get<unsigned>(
          "difference_vs_reference.wall_clock_s.n") == 2);
}

TEST_CASE("study replicates: bad counts and modes a scene cannot do are "
          "refused before anything runs (exit 2, nothing written)",
          "[study][ensemble]")
{
  TempDir dir;
  write_crushing_study(dir, "");
  write_column_scene(dir);
  auto expect = [&](const std::string &file,
                    const std::string &text,
                    const std::string &needle) {
    dir.write(file, text);
    const auto r = run_rockfill("study " + file + " --output out", dir);
    INFO("stderr: " << r.err);
    CHECK(r.status == 2);
    CHECK(r.err.find(needle) != std::string::npos);
    CHECK_FALSE(std::filesystem::exists(dir / "out"));
  };
  const std::string crushing = slurp(dir / "ens.prm");
  auto              with     = [&](const std::string &lines) {
    return with_study_lines(crushing, lines);
  };
  expect("a.prm",
         with("  set replicates = 0\n"),
         "'study/replicates' = '0' is not allowed; allowed: an integer "
         "1..10000");
  expect("b.prm",
         with("  set replicates = 10001\n"),
         "'study/replicates' = '10001' is not allowed");
  expect("c.prm",
         with("  set replicates = 2\n  set replicate mode = shuffled\n"),
         "'study/replicate mode' = 'shuffled' is not allowed");
  expect("d.prm",
         with("  set replicates = 2\n  set replicate mode = trajectories\n"),
         "integration/gravity = 0");
  expect("e.prm",
         with("  set replicates = 2\n  set seed = -3\n"),
         "'study/seed' = '-3' is not allowed");
  expect("g.prm",
         crushing + "subsection variant fast\n  set replicates = 3\nend\n",
         "variant 'fast' has 3 replicates, the reference 'slow' only 1");
  expect("f.prm",
         with_study_lines(column_study_of({"0.05", "0.5"}),
                          "  set replicates = 2\n"),
         "packing/source = file reads one specimen");
}

TEST_CASE("every shipped study file is a valid study file (its variants "
          "named, its reference one of them)",
          "[study]")
{
  namespace fs       = std::filesystem;
  const fs::path dir = fs::path(ROCKFILL_SOURCE_DIR) / "cases/studies";
  unsigned       n   = 0;
  for (const auto &e : fs::directory_iterator(dir))
    if (e.path().extension() == ".prm" &&
        slurp(e.path().string()).find("subsection study") != std::string::npos)
      {
        INFO(e.path().string());
        // the study file itself; its base scenes' specimen files are made
        // by other runs, so the variants' scenes are not built here
        CHECK_NOTHROW(
          rockfill::cases::study::read_study(e.path().string(), ""));
        ++n;
      }
  CHECK(n >= 10); // the base scenes of cases/studies/ are not study files
}
