// No text of an input file is ever executed: titles, labels, names and
// folder paths with backticks, $(...), quotes, gnuplot's system() and
// newlines reach gnuplot only as data and never reach a shell; the plots
// are still made. Scene and study names cannot lead outside results/.
#include <tests/cases/cli_helpers.h>
#include <tests/cases/column_scene.h>
#include <tests/cases/io/hostile_helpers.h>

#include <cases/io/external_program.h>
#include <cases/io/plot.h>

#include <catch2/catch.hpp>

#include <filesystem>
#include <string>
#include <vector>

using namespace rockfill::cases;
using namespace rockfill::testing;

namespace
{
  /// Each text runs `touch PWNED<k>` if a shell or gnuplot executes it.
  const std::vector<std::string> hostile = {
    "`touch PWNED1`",
    "$(touch PWNED2)",
    "'; system(\"touch PWNED3\"); print '",
    "\"`touch PWNED4`\"",
    "x'\nsystem('touch PWNED5')\nprint 'y",
    "it's \"quoted\" \\ ` $HOME",
  };

  const std::string crushing = ROCKFILL_SOURCE_DIR "/cases/crushing.prm";

  bool
  have_gnuplot()
  {
    return !find_in_path("gnuplot").empty();
  }
} // namespace

TEST_CASE("gnuplot strings: apostrophes as U+2019, control characters "
          "blanked",
          "[plots][hostile-text]")
{
  CHECK(gnuplot_string("plain") == "'plain'");
  CHECK(gnuplot_string("it's") == "'it\xe2\x80\x99s'");
  CHECK(gnuplot_string("a\nb\rc\td") == "'a b c d'");
  // backticks, $ and backslashes are literal in a single-quoted string
  CHECK(gnuplot_string("`x` $(y) \\n") == "'`x` $(y) \\n'");
  CHECK(gnuplot_string("'; system(\"x\"); print '") ==
        "'\xe2\x80\x99; system(\"x\"); print \xe2\x80\x99'");
}

TEST_CASE("plots with hostile titles, labels and folder: made, nothing runs",
          "[plots][hostile-text]")
{
  if (!have_gnuplot())
    {
      WARN("gnuplot not installed: the plot is not tested");
      return;
    }
  TempDir dir;
  // the folder's name itself is hostile: sh would run it, gnuplot's
  // '' quoting is wrong for sh
  const std::string folder_path = dir / "it's `touch PWNED6` $(touch PWNED7)";
  OutputFolder      folder(folder_path);
  folder.write("d.csv", [](std::ostream &o) { o << "x,y\n0,0\n1,1\n2,4\n"; });
  PlotSpec spec{"p.png", hostile[0] + hostile[4], hostile[1], hostile[2], {}};
  for (const auto &h : hostile)
    spec.series.push_back({"d.csv", "x", "y", h});
  std::string msg;
  CHECK(make_plot(folder, spec, msg));
  INFO(msg);
  CHECK(png_is_complete(folder.file("p.png")));
  CHECK(markers_under(dir.path()).empty());
  CHECK(files_with_extension(dir.path(), ".tmp").empty());
}

TEST_CASE("a failing gnuplot leaves no PNG and no temporary",
          "[plots][write-fault]")
{
  if (!have_gnuplot())
    {
      WARN("gnuplot not installed: the plot is not tested");
      return;
    }
  TempDir      dir;
  OutputFolder folder(dir / "out");
  std::string  msg;
  CHECK_FALSE(make_custom_plot(folder, "p.png", "plot 'missing.csv'\n", msg));
  CHECK(msg.find("exit status") != std::string::npos);
  CHECK_FALSE(std::filesystem::exists(folder.file("p.png")));
  CHECK(files_with_extension(dir.path(), ".tmp").empty());
}

TEST_CASE("a run into a folder with an apostrophe and $(...) gets its plots",
          "[plots][hostile-text]")
{
  TempDir           dir;
  const std::string out = "it's $(touch PWNED1) `touch PWNED2`";
  const auto r = run_rockfill("run '" + crushing + "' --quiet --output \"" +
                                "it's \\$(touch PWNED1) \\`touch PWNED2\\`\"",
                              dir);
  INFO(r.out << r.err);
  REQUIRE(r.status == 0);
  CHECK(markers_under(dir.path()).empty());
  if (have_gnuplot())
    {
      CHECK(r.out.find("plots: force_displacement.png") != std::string::npos);
      CHECK(png_is_complete(dir / (out + "/force_displacement.png")));
    }
}

TEST_CASE("scene/name cannot lead out of results/: exit 2, nothing written",
          "[hostile-text][bad-input]")
{
  for (const std::string name :
       {"../../escaped", "/tmp/rockfill_escaped", "..", "a/b", ".hidden"})
    {
      TempDir    dir;
      const auto r =
        run_rockfill("run '" + crushing + "' --set 'scene/name=" + name + "'",
                     dir);
      INFO(name << ": " << r.err);
      CHECK(r.status == 2);
      CHECK(r.err.find("rockfill: error: parameter 'scene/name' = '" + name +
                       "' cannot name the output folder") == 0);
      CHECK(r.err.find("letters, digits, '-', '_' and '.'") !=
            std::string::npos);
      CHECK(dir.n_entries() == 0);
      CHECK_FALSE(std::filesystem::exists("/tmp/rockfill_escaped"));
    }
}

TEST_CASE("a study's hostile study, variant and reference names are only "
          "labels of its plot",
          "[study][plots][hostile-text]")
{
  TempDir dir;
  write_column_scene(dir);
  // the names become the plot's title and labels (and the variants'
  // folders, sanitised by the study)
  const std::string ref = "ref '; system(\"touch PWNED1\"); print '";
  dir.write("study.prm",
            "subsection study\n"
            "  set base scene = column.prm\n"
            "  set name = it's `touch PWNED2` $(touch PWNED3)\n"
            "  set reference = " +
              ref +
              "\nend\n"
              "subsection variant " +
              ref +
              "\n  set integration/safety factor = 0.1\nend\n"
              "subsection variant sf \"`touch PWNED4`\"\n"
              "  set integration/safety factor = 0.5\nend\n"
              "subsection variant sf $(touch PWNED5)\n"
              "  set integration/safety factor = 1\nend\n");
  const auto r = run_rockfill("study study.prm --output out --quiet", dir);
  INFO(r.out << r.err);
  REQUIRE(r.status == 0);
  CHECK(markers_under(dir.path()).empty());
  if (have_gnuplot())
    CHECK(png_is_complete(dir / "out/error_vs_time.png"));
  CHECK(files_with_extension(dir.path(), ".tmp").empty());
}

TEST_CASE("study/name as the default folder cannot lead out of results/",
          "[study][hostile-text][bad-input]")
{
  TempDir dir;
  write_column_scene(dir);
  dir.write("study.prm",
            "subsection study\n  set base scene = column.prm\n"
            "  set name = ../../escaped\n  set reference = a\nend\n"
            "subsection variant a\n  set integration/safety factor = 0.1\n"
            "end\nsubsection variant b\n"
            "  set integration/safety factor = 0.5\nend\n");
  const auto r = run_rockfill("study study.prm --quiet", dir);
  INFO(r.out << r.err);
  CHECK(r.status == 2);
  CHECK(r.err.find("rockfill: error: parameter 'study/name' (default: the "
                   "study file's name) = '../../escaped' cannot name") == 0);
  CHECK_FALSE(std::filesystem::exists(dir / "results"));
}
