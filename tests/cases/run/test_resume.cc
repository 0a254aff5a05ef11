// Run checkpoints and `rockfill resume` (issue 9): a small oedometer run
// stopped by SIGTERM at chosen points (in the exo-disk preparation, in the
// grain cycling, mid loading stage, with the platens held, inside the output
// writer, twice in a row) and resumed ends with the curves of an uninterrupted
// run, bit for bit; a run killed by SIGKILL after a periodic checkpoint resumes
// too and leaves no file that looks complete but is not; the coupled oedometer
// (FE walls) stopped in the preparation, between two exchanges, with the
// platen held and in the output writer resumes bit for bit too; scenes
// without checkpoints refuse --checkpoint-every.
#include <tests/cases/cli_helpers.h>
#include <tests/cases/run/small_oedometer.h>

#include <boost/property_tree/json_parser.hpp>
#include <boost/property_tree/ptree.hpp>

#include <catch2/catch.hpp>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <map>
#include <sstream>
#include <thread>

using namespace rockfill::testing;
namespace fs = std::filesystem;

namespace
{
  boost::property_tree::ptree
  read_summary(const std::string &path)
  {
    boost::property_tree::ptree t;
    boost::property_tree::read_json(path, t);
    return t;
  }

  /// `rockfill ARGS` with SIGTERM raised at `trigger` (poll:N, held:N,
  /// output:NAME), injected by the tests' driver (run/stop_trigger_driver.cc).
  CommandResult
  run_with_trigger(const std::string &args,
                   const std::string &trigger,
                   const TempDir     &cwd)
  {
    return run_program(ROCKFILL_STOP_TRIGGER, "'" + trigger + "' " + args, cwd);
  }

  /// The result files (CSV, VTU, PVD) of a folder and their contents.
  std::map<std::string, std::string>
  result_files(const std::string &dir)
  {
    std::map<std::string, std::string> files;
    for (const auto &e : fs::directory_iterator(dir))
      {
        const std::string ext = e.path().extension().string();
        if (ext == ".csv" || ext == ".vtu" || ext == ".pvd" ||
            e.path().filename() == "specimen.txt")
          files[e.path().filename().string()] = slurp(e.path().string());
      }
    return files;
  }

  /// Every result file of `dir` is the reference's, byte for byte after
  /// `normalise` (by default none).
  void
  check_same_results(
    const std::map<std::string, std::string>              &ref,
    const std::string                                     &dir,
    const std::function<std::string(const std::string &)> &normalise =
      [](const std::string &t) { return t; })
  {
    const auto got = result_files(dir);
    CHECK(got.size() == ref.size());
    for (const auto &[name, text] : ref)
      {
        INFO(name);
        REQUIRE(got.count(name) == 1);
        CHECK(normalise(got.at(name)) ==
              normalise(text)); // bit for bit (10 digits in CSV)
      }
  }

  /// The number of polls of the time loops (one per step of a stage run by
  /// run_stage()) before the stage named `until` (a pipeline stage or
  /// "stage K" of the loading) plus `into`, from the reference's
  /// summary.json; the radius expansion has a loop of its own, not polled.
  unsigned long
  poll_number(const boost::property_tree::ptree &s,
              const std::string                 &until,
              const unsigned long                into)
  {
    unsigned long n = 0;
    for (const auto &p : s.get_child("specimen.pipeline"))
      {
        const auto name = p.second.get<std::string>("stage");
        if (name == until)
          return n + into;
        if (name != "radius expansion")
          n += p.second.get<unsigned long>("steps");
      }
    for (const auto &p : s.get_child("stages"))
      {
        if ("stage " + p.second.get<std::string>("stage") == until)
          return n + into;
        n += p.second.get<unsigned long>("steps");
      }
    FAIL("no stage " << until);
    return 0;
  }
} // namespace

TEST_CASE("resume: a small oedometer stopped by SIGTERM at five points "
          "(and twice) resumes to the uninterrupted run's results, bit for bit",
          "[cli][run-control][resume]")
{
  TempDir dir;
  REQUIRE(run_rockfill(small_oedometer("ref"), dir).status == 0);
  const auto ref = result_files(dir / "ref");
  REQUIRE(ref.count("history.csv") == 1);
  REQUIRE(ref.count("stages.csv") == 1);
  CHECK(!fs::exists(dir / "ref/checkpoint.ckpt")); // a finished run has none
  const auto s = read_summary(dir / "ref/summary.json");

  const std::string   grains       = "cycle grains at preparation stress";
  const auto          n_grain      = poll_number(s, grains, 0);
  const auto          n_stage2     = poll_number(s, "stage 2", 0);
  const unsigned long stage2_steps = poll_number(s, "stage 3", 0) - n_stage2;
  REQUIRE(n_grain > 10);
  REQUIRE(stage2_steps > 10);
  struct KillPoint
  {
    std::string name, trigger;
  };
  const std::vector<KillPoint> points = {
    // in the exo-disk stages: the stop waits for the grain cycling
    {"exo-disk preparation", "poll:" + std::to_string(n_grain / 2)},
    {"grain cycling", "poll:" + std::to_string(n_grain + 7)},
    {"mid stage 2", "poll:" + std::to_string(n_stage2 + stage2_steps / 2)},
    // the first step with the platens held from stage 2 on (the servo and
    // hold flag is in the checkpoint; without a hold the run would end
    // with status 0 and the test fail)
    {"platens held", "held:" + std::to_string(n_stage2)},
    {"output writer (stages.csv)", "output:stages.csv"},
  };
  for (const auto &p : points)
    {
      INFO("kill point: " << p.name << " (" << p.trigger << ")");
      const std::string out = "k" + std::to_string(&p - points.data());
      const auto r = run_with_trigger(small_oedometer(out), p.trigger, dir);
      INFO(r.err);
      REQUIRE(r.status == 128 + SIGTERM);
      const auto k = read_summary(dir / (out + "/summary.json"));
      CHECK(k.get<std::string>("status") == "interrupted");
      CHECK(k.get<std::string>("reason") == "SIGTERM received");
      CHECK(k.get<std::string>("checkpoint.file") == "checkpoint.ckpt");
      CHECK(k.get<std::string>("checkpoint.resume") ==
            "rockfill resume " + out);
      REQUIRE(fs::exists(dir / (out + "/checkpoint.ckpt")));
      CHECK(r.out.find("continue with: rockfill resume " + out) !=
            std::string::npos);

      const auto q = run_rockfill("resume " + out, dir);
      INFO(q.err);
      REQUIRE(q.status == 0);
      const auto d = read_summary(dir / (out + "/summary.json"));
      CHECK(d.get<std::string>("status") == "ok");
      CHECK(d.get<int>("resumed") == 1);
      CHECK(!fs::exists(dir / (out + "/checkpoint.ckpt")));
      check_same_results(ref, dir / out);
      // the stage counts and key results of summary.json too
      CHECK(d.get<double>("results.axial_strain_at_peak") ==
            s.get<double>("results.axial_strain_at_peak"));
      CHECK(d.get<unsigned long>("counts.steps") ==
            s.get<unsigned long>("counts.steps"));
    }

  // stopped twice: 5 steps before the end of stage 1, then in the resumed
  // run (which counts its polls from its own start) mid stage 3
  unsigned long last_steps = 0;
  for (const auto &p : s.get_child("stages"))
    last_steps = p.second.get<unsigned long>("steps");
  REQUIRE(last_steps > 10);
  const auto r1 = run_with_trigger(small_oedometer("twice"),
                                   "poll:" + std::to_string(n_stage2 - 5),
                                   dir);
  REQUIRE(r1.status == 128 + SIGTERM);
  const auto r2 = run_with_trigger("resume twice",
                                   "poll:" + std::to_string(5 + stage2_steps +
                                                            last_steps / 2),
                                   dir);
  INFO(r2.err);
  REQUIRE(r2.status == 128 + SIGTERM);
  const auto r3 = run_rockfill("resume twice", dir);
  INFO(r3.err);
  REQUIRE(r3.status == 0);
  CHECK(read_summary(dir / "twice/summary.json").get<int>("resumed") == 2);
  check_same_results(ref, dir / "twice");
}

TEST_CASE("resume: after SIGKILL the periodic checkpoint resumes to the "
          "uninterrupted run's results, and no file looks complete but is not",
          "[cli][run-control][resume]")
{
  TempDir dir;
  REQUIRE(run_rockfill(small_oedometer("ref"), dir).status == 0);
  const auto ref = result_files(dir / "ref");

  // a checkpoint every 1 s of wall clock (the least allowed); killed
  // after the first one
  std::fflush(stdout);
  std::fflush(stderr);
  const pid_t pid = fork();
  if (pid == 0)
    {
      const std::string cmd =
        "cd '" + dir.path() + "' && exec '" ROCKFILL_EXECUTABLE "' " +
        small_oedometer("killed") + " --checkpoint-every 1 > /dev/null 2>&1";
      execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char *>(nullptr));
      _exit(127);
    }
  const auto t0 = std::chrono::steady_clock::now();
  while (!fs::exists(dir / "killed/checkpoint.ckpt") &&
         std::chrono::steady_clock::now() - t0 < std::chrono::seconds(120))
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  REQUIRE(fs::exists(dir / "killed/checkpoint.ckpt"));
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  kill(pid, SIGKILL);
  int raw = 0;
  waitpid(pid, &raw, 0);
  REQUIRE(WIFSIGNALED(raw));
  CHECK(WTERMSIG(raw) == SIGKILL);

  // nothing that looks complete but is not: the summary says running and
  // names the checkpoint; stages.csv/history.csv come only at the end
  const auto k = read_summary(dir / "killed/summary.json");
  CHECK(k.get<std::string>("status") == "running");
  CHECK(k.get<std::string>("checkpoint.file") == "checkpoint.ckpt");
  CHECK(!fs::exists(dir / "killed/history.csv"));
  CHECK(!fs::exists(dir / "killed/stages.csv"));
  for (const auto &e : fs::directory_iterator(dir / "killed"))
    {
      const std::string name = e.path().filename().string();
      INFO(name);
      if (e.path().extension() == ".csv")
        {
          const std::string text = slurp(e.path().string());
          CHECK(!text.empty());
          CHECK(text.back() == '\n');
        }
    }
  const auto q = run_rockfill("resume killed", dir);
  INFO(q.err);
  REQUIRE(q.status == 0);
  check_same_results(ref, dir / "killed");
}

namespace
{
  /// The coupled small oedometer shortened as the coupled scene's test:
  /// 12 grains, two loading stages and one unloading stage of at most
  /// 0.02 s, short preparation stages, inertial masses x100, a fast
  /// servo and a stress tolerance of 5 % (so that the platen is held at
  /// times), no plots; the FE walls exchange every 100 DEM steps (about
  /// 2 s wall clock).
  std::string
  small_coupled(const std::string &out)
  {
    return "run '" + std::string(ROCKFILL_SOURCE_DIR) +
           "/cases/oedometer_coupled_small.prm' --output '" + out +
           "' --set 'specimen/number of grains=12'"
           " --set 'loading/stresses=1e5,2e5,1e5' --set 'loading/chain "
           "stresses=2e5'"
           " --set output/progress=false --set output/plots=false"
           " --set 'specimen/expansion duration=0.01' --set 'specimen/max "
           "duration=0.01'"
           " --set 'loading/max stage duration=0.02' --set 'loading/density "
           "scaling=100'"
           " --set 'loading/max speed=0.5' --set 'loading/stress "
           "tolerance=0.05'";
  }

  /// A file's text without the lines that carry the date and time of the
  /// writing (deal.II's VTU header says when it was written).
  std::string
  without_dates(const std::string &text)
  {
    std::istringstream in(text);
    std::string        line, out;
    while (std::getline(in, line))
      if (line.find("generated by the deal.II library on") == std::string::npos)
        out += line + '\n';
    return out;
  }
} // namespace

TEST_CASE("resume: the coupled oedometer stopped by SIGTERM in the "
          "preparation, mid stage between two exchanges, with the platen "
          "held and inside the output writer resumes to the uninterrupted "
          "run's results, bit for bit",
          "[cli][run-control][resume][coupled]")
{
  TempDir dir;
  REQUIRE(run_rockfill(small_coupled("ref"), dir).status == 0);
  const auto ref = result_files(dir / "ref");
  for (const char *f : {"history.csv",
                        "stages.csv",
                        "side_wall_profiles.csv",
                        "platen_profiles.csv",
                        "side_walls_stage2.csv",
                        "platen_00003.vtu",
                        "platen.pvd"})
    {
      INFO(f);
      REQUIRE(ref.count(f) == 1);
    }
  const auto s = read_summary(dir / "ref/summary.json");
  REQUIRE(s.get<double>("coupling.n_exchanges") > 10);
  const unsigned interval = s.get<unsigned>("coupling.exchange_interval");
  REQUIRE(interval == 100);

  // The coupler sees every DEM step from the test set-up on: the set-up
  // step, the stage steps (one poll each) and one step at each stage end.
  // A stop at poll P of stage 2 is c steps into an exchange interval,
  // c = (1 + (P - n_stage1) + 1) mod 100; P mid stage 2 with c = 37.
  const auto n_stage1 = poll_number(s, "stage 1", 0);
  const auto n_stage2 = poll_number(s, "stage 2", 0);
  const auto n_stage3 = poll_number(s, "stage 3", 0);
  REQUIRE(n_stage3 - n_stage2 > 2 * interval);
  unsigned long p_mid = n_stage2 + (n_stage3 - n_stage2) / 2;
  while ((2 + p_mid - n_stage1) % interval != 37)
    ++p_mid;
  struct KillPoint
  {
    std::string name, trigger;
  };
  const std::vector<KillPoint> points = {
    {"grain cycling (no FE cell yet)", "poll:" + std::to_string(n_stage1 / 2)},
    {"mid stage 2, 37 steps into an exchange interval",
     "poll:" + std::to_string(p_mid)},
    {"platen held (stage 2 or 3)", "held:" + std::to_string(n_stage2)},
    {"output writer (stages.csv)", "output:stages.csv"},
  };
  for (const auto &p : points)
    {
      INFO("kill point: " << p.name << " (" << p.trigger << ")");
      const std::string out = "c" + std::to_string(&p - points.data());
      const auto r = run_with_trigger(small_coupled(out), p.trigger, dir);
      INFO(r.err);
      REQUIRE(r.status == 128 + SIGTERM);
      const auto k = read_summary(dir / (out + "/summary.json"));
      CHECK(k.get<std::string>("status") == "interrupted");
      REQUIRE(fs::exists(dir / (out + "/checkpoint.ckpt")));

      const auto q = run_rockfill("resume " + out, dir);
      INFO(q.err);
      REQUIRE(q.status == 0);
      const auto d = read_summary(dir / (out + "/summary.json"));
      CHECK(d.get<std::string>("status") == "ok");
      CHECK(d.get<int>("resumed") == 1);
      CHECK(!fs::exists(dir / (out + "/checkpoint.ckpt")));
      // every CSV, PVD and VTU file (FE VTUs without their date line)
      check_same_results(ref, dir / out, without_dates);
      // the key results, counts and coupling figures of summary.json
      for (const char *key : {"results.axial_strain_at_peak",
                              "results.peak_stress_Pa",
                              "results.residual_axial_strain",
                              "results.final_void_ratio",
                              "results.K0_at_peak",
                              "results.broken_bonds_percent_final",
                              "results.max_side_wall_deflection_at_peak_m",
                              "results.max_platen_deflection_at_peak_m",
                              "counts.steps",
                              "coupling.n_exchanges",
                              "coupling.max_force_mismatch",
                              "coupling.last_relative_residual",
                              "coupling.max_facet_step_m",
                              "coupling.min_relaxation_factor",
                              "coupling.max_relaxation_factor",
                              "coupling.support_reaction_imbalance",
                              "coupling.support_reactions_N"})
        {
          INFO(key);
          CHECK(d.get<std::string>(key) == s.get<std::string>(key));
        }
    }
}

TEST_CASE("resume: bad uses are refused with exit status 2",
          "[cli][run-control][resume]")
{
  TempDir dir;
  dir.write("box.prm", "subsection scene\n  set type = box\nend\n");
  // a scene without checkpoints refuses --checkpoint-every, writes nothing
  auto r = run_rockfill("run box.prm --output out --checkpoint-every 60", dir);
  CHECK(r.status == 2);
  CHECK(r.err.find("--checkpoint-every: scene type 'box' has no checkpoints") !=
        std::string::npos);
  CHECK(r.err.find("oedometer") != std::string::npos);
  CHECK(!fs::exists(dir / "out"));
  for (const char *v : {"0", "-1", "abc", "nan", "inf"})
    {
      INFO(v);
      r = run_rockfill(
        std::string("run box.prm --output out --checkpoint-every ") + v, dir);
      CHECK(r.status == 2);
      CHECK(r.err.find("--checkpoint-every = '" + std::string(v) +
                       "': allowed: a finite number of wall-clock seconds "
                       ">= 1") != std::string::npos);
    }
  // resume: no folder, no checkpoint, a damaged or foreign checkpoint
  r = run_rockfill("resume nowhere", dir);
  CHECK(r.status == 2);
  CHECK(r.err.find("'nowhere' is not a folder") != std::string::npos);
  fs::create_directory(dir / "empty");
  r = run_rockfill("resume empty", dir);
  CHECK(r.status == 2);
  CHECK(r.err.find("checkpoint.ckpt' cannot be opened") != std::string::npos);
  fs::create_directory(dir / "foreign");
  dir.write("foreign/checkpoint.ckpt", "hello\n");
  r = run_rockfill("resume foreign", dir);
  CHECK(r.status == 2);
  CHECK(r.err.find("is not a rockfill run checkpoint") != std::string::npos);
  fs::create_directory(dir / "cut");
  dir.write("cut/checkpoint.ckpt",
            std::string("rockfill-run-checkpoint 3\n") +
              std::string("\x16\0\0\0\0\0\0\0serial", 14));
  r = run_rockfill("resume cut", dir);
  CHECK(r.status == 2);
  CHECK(r.err.find("is damaged") != std::string::npos);
  r = run_rockfill("resume empty --set a/b=1", dir);
  CHECK(r.status == 2);
  CHECK(r.err.find("not allowed for 'resume'") != std::string::npos);
}
