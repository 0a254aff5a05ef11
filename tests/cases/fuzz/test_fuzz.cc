// Fuzz test: random mutations of shipped scene files, of a specimen file and
// of a run checkpoint (a fixed seed, a bounded count). Whatever the mutation,
// rockfill must answer with exit status 0, 1 or 2 (never a signal, never
// exit >= 128), within a time limit (never a hang), and never end `ok` with
// a non-finite number in summary.json or a CSV; a refusal (exit 2) writes
// nothing and says why on "rockfill: error:" lines.
#include <tests/cases/cli_helpers.h>

#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

using namespace rockfill::testing;
namespace fs = std::filesystem;

namespace
{
  const std::string source = ROCKFILL_SOURCE_DIR;

  /// the seed of every mutation sequence (a failure is reproducible)
  constexpr unsigned fuzz_seed = 20261218;

  /// a mutated run that takes longer than this is counted as a hang; the
  /// unmutated runs below take a few seconds
  constexpr int time_limit_s = 90;

  /// the text values a mutated number becomes
  const std::vector<std::string> hostile_values = {
    "0",    "-1",  "1e300", "-1e300", "1e-300", "nan",   "inf",
    "-inf", "",    "x",     "0x10",   "1e5x",   "1e400", "99999999999",
    "-0",   "1,2", "'",     "`",      "$(x)",   "..",    "/"};

  std::vector<std::string>
  lines_of(const std::string &text)
  {
    std::vector<std::string> out;
    std::istringstream       in(text);
    std::string              l;
    while (std::getline(in, l))
      out.push_back(l);
    return out;
  }

  std::string
  joined(const std::vector<std::string> &lines)
  {
    std::string s;
    for (const auto &l : lines)
      s += l + "\n";
    return s;
  }

  /// one random change of a text file: a number replaced by a hostile
  /// value, a line deleted or repeated, a byte changed, or the file cut
  std::string
  mutate_text(const std::string &text, std::mt19937 &rng, std::string &what)
  {
    auto lines = lines_of(text);
    if (lines.empty())
      return text;
    std::uniform_int_distribution<std::size_t> pick_line(0, lines.size() - 1);
    const int  kind = std::uniform_int_distribution<int>(0, 5)(rng);
    const auto k    = pick_line(rng);
    if (kind <= 1)
      {
        // the n-th number-like token of the line
        auto &l   = lines[k];
        auto  pos = l.find_first_of("0123456789");
        if (pos == std::string::npos)
          {
            what = "line " + std::to_string(k + 1) + " deleted";
            lines.erase(lines.begin() + k);
            return joined(lines);
          }
        auto end = l.find_first_of(" \t,:", pos);
        if (end == std::string::npos)
          end = l.size();
        const auto &v =
          hostile_values[std::uniform_int_distribution<std::size_t>(
            0, hostile_values.size() - 1)(rng)];
        what = "line " + std::to_string(k + 1) + ": '" +
               l.substr(pos, end - pos) + "' -> '" + v + "'";
        l.replace(pos, end - pos, v);
        return joined(lines);
      }
    if (kind == 2)
      {
        what = "line " + std::to_string(k + 1) + " deleted";
        lines.erase(lines.begin() + k);
        return joined(lines);
      }
    if (kind == 3)
      {
        what = "line " + std::to_string(k + 1) + " repeated";
        lines.insert(lines.begin() + k, lines[k]);
        return joined(lines);
      }
    std::string s = text;
    const auto  at =
      std::uniform_int_distribution<std::size_t>(0, s.size() - 1)(rng);
    if (kind == 4)
      {
        const char c = char(std::uniform_int_distribution<int>(0, 255)(rng));
        what         = "byte " + std::to_string(at) + " set to " +
               std::to_string(int((unsigned char)c));
        s[at] = c;
        return s;
      }
    what = "cut after byte " + std::to_string(at);
    return s.substr(0, at);
  }

  /// one random change of a binary file: bytes flipped or the file cut
  std::string
  mutate_binary(std::string bytes, std::mt19937 &rng, std::string &what)
  {
    const auto at =
      std::uniform_int_distribution<std::size_t>(0, bytes.size() - 1)(rng);
    if (std::uniform_int_distribution<int>(0, 3)(rng) == 0)
      {
        what = "cut after byte " + std::to_string(at);
        return bytes.substr(0, at);
      }
    const int x = std::uniform_int_distribution<int>(1, 255)(rng);
    what        = "byte " + std::to_string(at) + " of " +
           std::to_string(bytes.size()) + " xor " + std::to_string(x);
    bytes[at] = char(bytes[at] ^ x);
    return bytes;
  }

  /// a number spelled by nlohmann::json for NaN/inf (null) or by a CSV
  bool
  holds_non_finite(const std::string &text)
  {
    for (const char *bad : {"null", "nan", "inf", "NaN", "Infinity"})
      {
        auto pos = text.find(bad);
        while (pos != std::string::npos)
          {
            // a word of its own (not part of e.g. "information")
            const bool start =
              pos == 0 || !std::isalpha((unsigned char)text[pos - 1]);
            const auto e = pos + std::string(bad).size();
            const bool stop =
              e >= text.size() || !std::isalpha((unsigned char)text[e]);
            if (start && stop)
              return true;
            pos = text.find(bad, pos + 1);
          }
      }
    return false;
  }

  /// The first cell of a CSV table that is not a finite number, as
  /// "COLUMN, line N", or "". Two columns may say nan by design
  /// (docs/outputs.md: unbalanced_ratio while nothing carries load,
  /// n_fragments without fragment tracking).
  std::string
  non_finite_cell(const std::string &csv)
  {
    const auto lines = lines_of(csv);
    if (lines.empty())
      return "";
    std::vector<std::string> columns;
    std::stringstream        head(lines.front());
    for (std::string c; std::getline(head, c, ',');)
      columns.push_back(c);
    for (std::size_t n = 1; n < lines.size(); ++n)
      {
        std::stringstream row(lines[n]);
        std::size_t       k = 0;
        for (std::string cell; std::getline(row, cell, ','); ++k)
          {
            const std::string col = k < columns.size() ? columns[k] : "?";
            if (col == "unbalanced_ratio" || col == "n_fragments")
              continue;
            if (holds_non_finite(cell))
              return col + ", line " + std::to_string(n + 1);
          }
      }
    return "";
  }

  /// The first entry of a summary that is null (how nlohmann::json writes
  /// NaN and infinities), other than the two entries that are null by
  /// design ("checkpoint": none left, "reason": no failure); "" if none.
  std::string
  non_finite_entry(const nlohmann::json &j, const std::string &at = "")
  {
    if (j.is_null())
      return at;
    if (j.is_number_float() && !std::isfinite(j.get<double>()))
      return at;
    if (j.is_object())
      for (const auto &[k, v] : j.items())
        if (k != "checkpoint" && k != "reason")
          if (auto bad = non_finite_entry(v, at + "/" + k); !bad.empty())
            return bad;
    if (j.is_array())
      for (std::size_t k = 0; k < j.size(); ++k)
        if (auto bad = non_finite_entry(j[k], at + "/" + std::to_string(k));
            !bad.empty())
          return bad;
    return "";
  }

  /// Runs one mutated case and checks the contract.
  void
  check_contract(const std::string &args,
                 const TempDir     &dir,
                 const std::string &what)
  {
    const auto r = run_program("/usr/bin/timeout",
                               "-k 5 " + std::to_string(time_limit_s) + " '" +
                                 std::string(ROCKFILL_EXECUTABLE) + "' " + args,
                               dir);
    INFO("mutation: " << what << "\nrockfill " << args << "\nexit status "
                      << r.status << "\nstderr:\n"
                      << r.err);
    CHECK(r.status != 124); // timeout: a hang
    CHECK((r.status == 0 || r.status == 1 || r.status == 2));
    const fs::path out = fs::path(dir.path()) / "out";
    if (r.status == 2)
      {
        CHECK(r.err.rfind("rockfill: error: ", 0) == 0);
        CHECK_FALSE(fs::exists(out / "summary.json"));
      }
    if (r.status == 0 && fs::is_directory(out))
      for (const auto &e : fs::directory_iterator(out))
        {
          const auto ext = e.path().extension();
          if (ext == ".csv" || e.path().filename() == "summary.json")
            {
              INFO("output " << e.path().filename());
              const auto text = slurp(e.path().string());
              if (ext == ".csv")
                CHECK(non_finite_cell(text).empty());
              else
                CHECK(non_finite_entry(nlohmann::json::parse(text)).empty());
            }
        }
  }

  std::string
  read_file(const std::string &path)
  {
    std::ifstream      in(path, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
  }

  /// settings after the mutated file that keep each run to seconds (they
  /// are not mutated; every other parameter is)
  const std::string box_caps =
    " --set 'packing/number of disks=60' --set 'settle/max duration=0.3'"
    " --set 'compression/max duration=0.3' --set output/plots=false"
    " --set output/progress=false";
  const std::string oedometer_caps =
    " --set specimen/source=file --set specimen/file=specimen.txt"
    " --set 'loading/stresses=1e5' --set 'loading/chain stresses=1e5'"
    " --set 'loading/max stage duration=0.05' --set output/plots=false"
    " --set output/progress=false";
} // namespace

TEST_CASE("fuzz: mutated scene files keep the contract", "[fuzz]")
{
  std::mt19937                                           rng(fuzz_seed);
  const std::vector<std::pair<std::string, std::string>> scenes = {
    {"cases/box_demo.prm", box_caps},
    {"cases/oedometer_small.prm", oedometer_caps}};
  const std::string specimen =
    read_file(source + "/tests/cases/data/specimen_14_grains.txt");
  constexpr int n_per_scene = 12;
  for (const auto &[file, caps] : scenes)
    {
      const std::string text = read_file(source + "/" + file);
      for (int k = 0; k < n_per_scene; ++k)
        {
          TempDir     dir;
          std::string what;
          dir.write("scene.prm", mutate_text(text, rng, what));
          dir.write("specimen.txt", specimen);
          check_contract("run scene.prm --output out" + caps,
                         dir,
                         file + ": " + what);
        }
    }
}

TEST_CASE("fuzz: mutated specimen files keep the contract", "[fuzz]")
{
  std::mt19937      rng(fuzz_seed + 1);
  const std::string specimen =
    read_file(source + "/tests/cases/data/specimen_14_grains.txt");
  constexpr int n = 16;
  for (int k = 0; k < n; ++k)
    {
      TempDir     dir;
      std::string what;
      dir.write("specimen.txt", mutate_text(specimen, rng, what));
      check_contract("run '" + source +
                       "/cases/oedometer_small.prm' --output "
                       "out" +
                       oedometer_caps + " --set 'specimen/file=" + dir.path() +
                       "/specimen.txt'",
                     dir,
                     "specimen: " + what);
    }
}

TEST_CASE("fuzz: damaged checkpoints are refused", "[fuzz]")
{
  // an oedometer run stopped by SIGTERM at its 300th poll writes a
  // checkpoint
  TempDir origin;
  origin.write("specimen.txt",
               read_file(source + "/tests/cases/data/specimen_14_grains.txt"));
  const auto r =
    run_program(ROCKFILL_STOP_TRIGGER,
                "poll:300 run '" + source +
                  "/cases/oedometer_small.prm' --output out" + oedometer_caps +
                  " --set 'specimen/file=" + origin.path() + "/specimen.txt'",
                origin);
  REQUIRE(r.status != 0);
  std::string ckpt;
  for (const auto &e : fs::directory_iterator(origin / "out"))
    if (e.path().filename().string().rfind("checkpoint", 0) == 0)
      ckpt = e.path().filename().string();
  REQUIRE_FALSE(ckpt.empty());
  const std::string bytes = read_file(origin / ("out/" + ckpt));
  std::mt19937      rng(fuzz_seed + 2);
  constexpr int     n = 16;
  for (int k = 0; k < n; ++k)
    {
      TempDir dir;
      fs::copy(origin / "out", dir / "out", fs::copy_options::recursive);
      std::string what;
      std::ofstream(dir / ("out/" + ckpt), std::ios::binary)
        << mutate_binary(bytes, rng, what);
      const auto res =
        run_program("/usr/bin/timeout",
                    "-k 5 " + std::to_string(time_limit_s) + " '" +
                      ROCKFILL_EXECUTABLE + "' resume out",
                    dir);
      INFO("checkpoint mutation: " << what << "\nexit status " << res.status
                                   << "\nstderr:\n"
                                   << res.err);
      // any damage is found by the checksum before anything is restored
      CHECK(res.status == 2);
      CHECK(res.err.find(ckpt) != std::string::npos);
    }
}
