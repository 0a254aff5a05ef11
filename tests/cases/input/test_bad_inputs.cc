// The bad-input corpus (tests/cases/bad_inputs/): every scene file and CSV
// file there is rejected with exit status 2 (not a crash, not a failed run),
// every stderr line is a "rockfill: error:" line, the message holds the
// text listed in bad_inputs/expected.txt, and nothing is written.
#include <tests/cases/cli_helpers.h>

#include <catch2/catch.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

using namespace rockfill::testing;

namespace
{
  const std::string corpus = ROCKFILL_SOURCE_DIR "/tests/cases/bad_inputs";

  struct BadInput
  {
    std::string command, file, extra, expected, index;
    unsigned    line_no = 0;
  };

  bool
  is_index(const std::filesystem::path &p)
  {
    const auto name = p.filename().string();
    return name == "expected.txt" ||
           (name.rfind("expected_", 0) == 0 && p.extension() == ".txt");
  }

  std::string
  trim(const std::string &s)
  {
    const auto b = s.find_first_not_of(" \t");
    if (b == std::string::npos)
      return "";
    return s.substr(b, s.find_last_not_of(" \t") - b + 1);
  }

  /// One index file: "command | file [extra arguments] | expected text"
  void
  read_index_file(const std::filesystem::path &index,
                  std::vector<BadInput>       &cases)
  {
    std::ifstream in(index);
    std::string   line;
    unsigned      n = 0;
    while (std::getline(in, line))
      {
        ++n;
        if (trim(line).empty() || trim(line)[0] == '#')
          continue;
        const auto a = line.find(" | "), b = line.find(" | ", a + 3);
        INFO(index.filename().string() << ":" << n);
        REQUIRE(a != std::string::npos);
        REQUIRE(b != std::string::npos);
        BadInput c;
        c.command         = trim(line.substr(0, a));
        const auto target = trim(line.substr(a + 3, b - a - 3));
        const auto sp     = target.find(' ');
        c.file            = target.substr(0, sp);
        c.extra    = sp == std::string::npos ? "" : target.substr(sp + 1);
        c.expected = trim(line.substr(b + 3));
        c.index    = index.filename().string();
        c.line_no  = n;
        cases.push_back(c);
      }
  }

  /// every index of the corpus: expected.txt and expected_*.txt (one per
  /// class of bad input)
  std::vector<BadInput>
  read_index()
  {
    std::vector<BadInput>              cases;
    std::vector<std::filesystem::path> indices;
    for (const auto &e : std::filesystem::directory_iterator(corpus))
      if (is_index(e.path()))
        indices.push_back(e.path());
    std::sort(indices.begin(), indices.end());
    for (const auto &index : indices)
      read_index_file(index, cases);
    return cases;
  }
} // namespace

TEST_CASE("bad-input corpus: each file gives exit status 2, its message and "
          "no output",
          "[cli][bad-input]")
{
  const auto cases = read_index();
  // the corpus the issue asks for: at least 30 bad scene and CSV files
  CHECK(cases.size() >= 30);
  std::set<std::string> listed;
  for (const auto &c : cases)
    {
      listed.insert(c.file);
      TempDir    dir;
      const auto args = c.command + " '" + corpus + "/" + c.file + "' " +
                        c.extra + " --output out";
      const auto r = run_rockfill(args, dir);
      INFO(c.index << ":" << c.line_no << ": rockfill " << args
                   << "\nexit status " << r.status << "\nstderr:\n"
                   << r.err);
      CHECK(r.status == 2);
      CHECK(r.out.empty());
      CHECK(r.err.find(c.expected) != std::string::npos);
      // every line of stderr is an error line naming what is wrong
      std::istringstream lines(r.err);
      std::string        l;
      unsigned           n_lines = 0;
      while (std::getline(lines, l))
        {
          ++n_lines;
          CHECK(l.rfind("rockfill: error: ", 0) == 0);
        }
      CHECK(n_lines >= 1);
      // nothing written: no output folder, no default results folder
      CHECK_FALSE(std::filesystem::exists(dir / "out"));
      CHECK_FALSE(std::filesystem::exists(dir / "results"));
    }
  // every file of the corpus is a listed case
  for (const auto &e : std::filesystem::directory_iterator(corpus))
    if (!is_index(e.path()))
      {
        INFO("not in expected.txt: " << e.path().filename());
        CHECK(listed.count(e.path().filename().string()) == 1);
      }
}

TEST_CASE("bad-input corpus: all errors of a file are reported together",
          "[cli][bad-input]")
{
  TempDir    dir;
  const auto r =
    run_rockfill("run '" + corpus + "/many_errors.prm' --output out", dir);
  CHECK(r.status == 2);
  // number of disks = x, friction = -1, colour = red: three lines
  CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 3);
  CHECK(r.err.find("'packing/number of disks' = 'x'") != std::string::npos);
  CHECK(r.err.find("'contact/friction' = '-1'") != std::string::npos);
  CHECK(r.err.find("unknown parameter 'contact/colour'") != std::string::npos);
}
