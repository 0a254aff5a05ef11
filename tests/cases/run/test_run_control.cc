// No lost or mixed-up results: another scene's folder is not overwritten
// without --force; SIGTERM/SIGINT end a run with summary.json
// "interrupted"; SIGKILL leaves no file that looks complete but is not;
// the same scene and seed give the same results, and the seed is recorded.
#include <tests/cases/cli_helpers.h>

#include <boost/property_tree/json_parser.hpp>
#include <boost/property_tree/ptree.hpp>

#include <catch2/catch.hpp>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <thread>

using namespace rockfill::testing;

namespace
{
  /// A small box scene; `duration` is the simulated settle limit (s).
  std::string
  box_scene(const std::string &name, const double duration = 0.02)
  {
    return "subsection scene\n  set type = box\n  set name = " + name +
           "\nend\nsubsection packing\n  set number of disks = 30\nend\n"
           "subsection settle\n  set max duration = " +
           std::to_string(duration) +
           "\n  set unbalanced ratio tolerance = 0\nend\n"
           "subsection compression\n  set max duration = 0.02\nend\n"
           "subsection output\n  set plots = false\n  set progress = "
           "false\nend\n";
  }

  boost::property_tree::ptree
  read_summary(const std::string &path)
  {
    boost::property_tree::ptree t;
    boost::property_tree::read_json(path, t);
    return t;
  }

  /// Starts `rockfill ARGS` in `cwd` without waiting; returns its pid.
  pid_t
  start_rockfill(const std::vector<std::string> &args, const TempDir &cwd)
  {
    std::fflush(stdout); // the child must not repeat the parent's buffer
    std::fflush(stderr);
    const pid_t pid = fork();
    if (pid == 0)
      {
        if (chdir(cwd.path().c_str()) != 0)
          _exit(127);
        freopen("/dev/null", "w", stdout);
        freopen((cwd / ".stderr").c_str(), "w", stderr);
        std::vector<char *> argv{const_cast<char *>(ROCKFILL_EXECUTABLE)};
        for (const auto &a : args)
          argv.push_back(const_cast<char *>(a.c_str()));
        argv.push_back(nullptr);
        execv(ROCKFILL_EXECUTABLE, argv.data());
        _exit(127);
      }
    return pid;
  }

  /// Waits until `file` exists (true) or `seconds` passed (false).
  bool
  wait_for(const std::string &file, const double seconds)
  {
    const auto t0 = std::chrono::steady_clock::now();
    while (!std::filesystem::exists(file))
      {
        if (std::chrono::duration<double>(std::chrono::steady_clock::now() - t0)
              .count() > seconds)
          return false;
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
      }
    return true;
  }

  int
  wait_exit(const pid_t pid, int &signal_out)
  {
    int raw = 0;
    waitpid(pid, &raw, 0);
    signal_out = WIFSIGNALED(raw) ? WTERMSIG(raw) : 0;
    return WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  }

  bool
  ends_with(const std::string &s, const std::string &tail)
  {
    return s.size() >= tail.size() &&
           s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
  }
} // namespace

TEST_CASE("run control: another scene's results need --force, the same "
          "scene's are replaced",
          "[cli][run-control]")
{
  TempDir dir;
  dir.write("a.prm", box_scene("alpha"));
  dir.write("b.prm", box_scene("beta"));
  REQUIRE(run_rockfill("run a.prm --output out", dir).status == 0);
  // scene beta into alpha's folder: refused, alpha's results untouched
  auto r = run_rockfill("run b.prm --output out", dir);
  INFO(r.err);
  CHECK(r.status == 2);
  CHECK(r.err.find("holds the results of scene 'alpha' (type box)") !=
        std::string::npos);
  CHECK(r.err.find("--force") != std::string::npos);
  CHECK(read_summary(dir / "out/summary.json").get<std::string>("scene.name") ==
        "alpha");
  // the same scene again: allowed
  CHECK(run_rockfill("run a.prm --output out", dir).status == 0);
  // with --force: beta replaces alpha
  r = run_rockfill("run b.prm --output out --force", dir);
  CHECK(r.status == 0);
  CHECK(read_summary(dir / "out/summary.json").get<std::string>("scene.name") ==
        "beta");
  // a folder of other files (no summary.json) is refused too
  std::filesystem::create_directory(dir / "mine");
  dir.write("mine/notes.txt", "my notes\n");
  r = run_rockfill("run a.prm --output mine", dir);
  CHECK(r.status == 2);
  CHECK(r.err.find("no summary.json") != std::string::npos);
  CHECK(slurp(dir / "mine/notes.txt") == "my notes\n");
}

TEST_CASE("run control: SIGTERM and SIGINT end a run with status "
          "interrupted and exit status 128 + signal",
          "[cli][run-control]")
{
  for (const int sig : {SIGTERM, SIGINT})
    {
      TempDir dir;
      // settling for 100 simulated s: far longer than the test waits
      dir.write("s.prm", box_scene("long", 100.0));
      const pid_t pid =
        start_rockfill({"run", "s.prm", "--output", "out"}, dir);
      REQUIRE(wait_for(dir / "out/summary.json", 60.0));
      std::this_thread::sleep_for(std::chrono::milliseconds(200));
      kill(pid, sig);
      int        killed_by = 0;
      const auto status    = wait_exit(pid, killed_by);
      INFO("signal " << sig << "; stderr: " << slurp(dir / ".stderr"));
      CHECK(killed_by == 0); // it ended by itself, not by the signal
      CHECK(status == 128 + sig);
      const auto s = read_summary(dir / "out/summary.json");
      CHECK(s.get<std::string>("status") == "interrupted");
      CHECK(s.get<std::string>("reason") ==
            std::string(sig == SIGTERM ? "SIGTERM" : "SIGINT") + " received");
    }
}

TEST_CASE("run control: after SIGKILL every file that looks complete is "
          "complete",
          "[cli][run-control]")
{
  // kill points: at the first summary.json, then later in the run
  for (const int delay_ms : {0, 150, 600})
    {
      TempDir dir;
      dir.write("s.prm", box_scene("killed", 100.0));
      const pid_t pid =
        start_rockfill({"run", "s.prm", "--output", "out"}, dir);
      REQUIRE(wait_for(dir / "out/summary.json", 60.0));
      std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms));
      kill(pid, SIGKILL);
      int killed_by = 0;
      wait_exit(pid, killed_by);
      CHECK(killed_by == SIGKILL);
      INFO("killed " << delay_ms << " ms after the first summary.json");
      // the summary is whole and says the run did not finish
      CHECK(read_summary(dir / "out/summary.json").get<std::string>("status") ==
            "running");
      for (const auto &e : std::filesystem::directory_iterator(dir / "out"))
        {
          const std::string name = e.path().filename().string();
          const std::string text = slurp(e.path().string());
          INFO(name);
          if (ends_with(name, ".tmp"))
            continue; // a temporary name: never taken for a result
          if (ends_with(name, ".vtu") || ends_with(name, ".pvd"))
            CHECK(ends_with(text, "</VTKFile>\n"));
          else if (ends_with(name, ".json"))
            CHECK(ends_with(text, "}\n"));
          else if (ends_with(name, ".csv"))
            CHECK(ends_with(text, "\n"));
        }
    }
}

TEST_CASE("determinism: the same scene and seed give the same curves, the "
          "seed is in summary.json",
          "[cli][run-control][determinism]")
{
  TempDir dir;
  dir.write("s.prm", box_scene("det"));
  REQUIRE(run_rockfill("run s.prm --output a --set scene/seed=7", dir).status ==
          0);
  REQUIRE(run_rockfill("run s.prm --output b --set scene/seed=7", dir).status ==
          0);
  REQUIRE(run_rockfill("run s.prm --output c --set scene/seed=8", dir).status ==
          0);
  CHECK(read_summary(dir / "a/summary.json").get<int>("scene.seed") == 7);
  CHECK(read_summary(dir / "c/summary.json").get<int>("scene.seed") == 8);
  const auto a = slurp(dir / "a/history.csv"), b = slurp(dir / "b/history.csv"),
             c = slurp(dir / "c/history.csv");
  CHECK(a.size() > 1000);
  CHECK(a == b); // bit for bit (10 digits)
  CHECK(slurp(dir / "a/stages.csv") == slurp(dir / "b/stages.csv"));
  CHECK(a != c); // the seed matters
  // a crushing test: the same F_f to the last digit in summary.json
  dir.write("c.prm",
            "subsection scene\n  set type = crushing\nend\nsubsection output\n"
            "  set plots = false\n  set progress = false\nend\n");
  REQUIRE(
    run_rockfill("run c.prm --output ca --set scene/seed=3", dir).status == 0);
  REQUIRE(
    run_rockfill("run c.prm --output cb --set scene/seed=3", dir).status == 0);
  CHECK(slurp(dir / "ca/curve.csv") == slurp(dir / "cb/curve.csv"));
  CHECK(read_summary(dir / "ca/summary.json").get<double>("results.F_f_N") ==
        read_summary(dir / "cb/summary.json").get<double>("results.F_f_N"));
}
