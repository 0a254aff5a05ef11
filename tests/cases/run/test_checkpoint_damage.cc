// Damaged run checkpoints (issue 24): a real checkpoint of a short run with
// single bytes flipped at 40 positions spread over the file, truncated at
// seven lengths and extended by one byte is refused by `rockfill resume`
// with exit status 2 and a message naming the checkpoint, without a crash,
// and nothing in the output folder changes; a FIFO as the checkpoint is
// refused at once; --checkpoint-every has a lower bound of 1 s.
#include <tests/cases/cli_helpers.h>
#include <tests/cases/run/small_oedometer.h>

#include <catch2/catch.hpp>

#include <signal.h>
#include <sys/stat.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <set>
#include <sstream>

using namespace rockfill::testing;
namespace fs = std::filesystem;

namespace
{
  /// Every file of `dir` with its content (what a refused resume must leave
  /// as it was).
  std::map<std::string, std::string>
  folder_state(const fs::path &dir)
  {
    std::map<std::string, std::string> files;
    for (const auto &e : fs::directory_iterator(dir))
      files[e.path().filename().string()] = slurp(e.path().string());
    return files;
  }

  void
  write_file(const fs::path &path, const std::string &bytes)
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  }

  /// `rockfill resume DIR` is refused: exit 2, every stderr line an error
  /// line, the checkpoint named (not the scene file), the folder unchanged.
  void
  check_refused(const TempDir &dir, const std::string &folder)
  {
    const auto before = folder_state(dir / folder);
    const auto r      = run_rockfill("resume " + folder, dir);
    INFO(r.err);
    CHECK(r.status == 2);
    CHECK(r.err.find("checkpoint '" + folder + "/checkpoint.ckpt'") !=
          std::string::npos);
    CHECK(r.err.find("scene file") == std::string::npos);
    std::istringstream lines(r.err);
    for (std::string l; std::getline(lines, l);)
      CHECK(l.rfind("rockfill: error: ", 0) == 0);
    CHECK(folder_state(dir / folder) == before);
  }
} // namespace

TEST_CASE("checkpoint damage: flipped bytes, truncations and an extension "
          "of a real run checkpoint are refused with exit 2 naming it",
          "[cli][run-control][resume][checkpoint-damage]")
{
  TempDir dir;
  // stopped at the first poll of the grain cycling: the checkpoint holds a
  // stage model (the cursor) and the scene state
  const auto r = run_program(ROCKFILL_STOP_TRIGGER,
                             "'poll:1' " + small_oedometer("stopped"),
                             dir);
  INFO(r.err);
  REQUIRE(r.status == 128 + SIGTERM);
  const fs::path    ckpt = dir / "stopped/checkpoint.ckpt";
  const std::string good = slurp(ckpt.string());
  REQUIRE(good.size() > 10000);

  // 40 positions: the first line's bytes and 32 spread over the archive
  // (one in each 32nd of the file, at a fixed pseudo-random offset)
  std::set<std::size_t> positions = {0, 10, 23, 24, 25, 27, 40, 50};
  std::mt19937          rng(24);
  for (std::size_t k = 0; k < 32; ++k)
    positions.insert(k * good.size() / 32 + rng() % (good.size() / 32));
  REQUIRE(positions.size() >= 38);
  for (const std::size_t p : positions)
    {
      INFO("byte " << p << " of " << good.size() << " flipped");
      std::string bad = good;
      bad[p]          = static_cast<char>(bad[p] ^ 0x5a);
      write_file(ckpt, bad);
      check_refused(dir, "stopped");
    }
  for (const std::size_t n : {std::size_t(0),
                              std::size_t(20),
                              std::size_t(60),
                              std::size_t(200),
                              good.size() / 2,
                              good.size() - 8,
                              good.size() - 1})
    {
      INFO("truncated to " << n << " bytes");
      write_file(ckpt, good.substr(0, n));
      check_refused(dir, "stopped");
    }
  write_file(ckpt, good + "x");
  check_refused(dir, "stopped");

  // the undamaged file still resumes (the refusals above changed nothing)
  write_file(ckpt, good);
  const auto q = run_rockfill("resume stopped", dir);
  INFO(q.err);
  CHECK(q.status == 0);
}

TEST_CASE("checkpoint damage: a FIFO as the checkpoint is refused at once",
          "[cli][run-control][resume][checkpoint-damage]")
{
  TempDir dir;
  fs::create_directory(dir / "fifo");
  REQUIRE(::mkfifo((dir / "fifo/checkpoint.ckpt").c_str(), 0600) == 0);
  // `timeout`: a resume that waits on the FIFO fails the test, not hangs it
  const auto r =
    run_program("timeout", "20 '" ROCKFILL_EXECUTABLE "' resume fifo", dir);
  INFO(r.err);
  CHECK(r.status == 2);
  CHECK(r.err.find("checkpoint 'fifo/checkpoint.ckpt' is a FIFO") !=
        std::string::npos);
}

TEST_CASE("checkpoint damage: --checkpoint-every is at least 1 s and finite",
          "[cli][run-control][resume][checkpoint-damage]")
{
  TempDir dir;
  dir.write("box.prm", "subsection scene\n  set type = box\nend\n");
  for (const char *v : {"1e-300", "0.5", "0.999", "0x10", "1e999", "2s"})
    for (const char *cmd : {"run box.prm --output out", "resume out"})
      {
        INFO(cmd << " --checkpoint-every " << v);
        const auto r =
          run_rockfill(std::string(cmd) + " --checkpoint-every " + v, dir);
        CHECK(r.status == 2);
        CHECK(r.err.find("--checkpoint-every = '" + std::string(v) +
                         "': allowed: a finite number of wall-clock seconds "
                         ">= 1") != std::string::npos);
        CHECK(!fs::exists(dir / "out"));
      }
  // 1 s passes the bound: the box scene then refuses checkpoints as such
  const auto r =
    run_rockfill("run box.prm --output out --checkpoint-every 1", dir);
  CHECK(r.status == 2);
  CHECK(r.err.find("allowed: a finite") == std::string::npos);
  CHECK(r.err.find("scene type 'box' has no checkpoints") != std::string::npos);
}
