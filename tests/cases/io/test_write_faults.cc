// Faults while writing: a full disk (simulated by a file-size limit,
// writes past it fail with EFBIG) makes the run exit 1, say why, leave
// no temporary and no file that looks complete but is not.
#include <tests/cases/cli_helpers.h>
#include <tests/cases/io/hostile_helpers.h>

#include <cases/io/output_folder.h>

#include <boost/property_tree/json_parser.hpp>
#include <boost/property_tree/ptree.hpp>

#include <catch2/catch.hpp>

#include <filesystem>
#include <stdexcept>
#include <string>

using namespace rockfill::cases;
using namespace rockfill::testing;

TEST_CASE("a failed write leaves neither its temporary nor the file",
          "[write-fault]")
{
  TempDir      dir;
  OutputFolder folder(dir / "out");
  SECTION("the writer throws")
  {
    CHECK_THROWS(folder.write("a.csv", [](std::ostream &o) {
      o << "half";
      throw std::runtime_error("stop");
    }));
  }
  SECTION("the stream fails")
  {
    CHECK_THROWS_WITH(folder.write("a.csv",
                                   [](std::ostream &o) {
                                     o << "half";
                                     o.setstate(std::ios::badbit);
                                   }),
                      Catch::Contains("error while writing"));
  }
  CHECK_FALSE(std::filesystem::exists(folder.file("a.csv")));
  CHECK(files_with_extension(dir.path(), ".tmp").empty());
  CHECK(folder.written().empty());
}

TEST_CASE("a run under a small file-size limit exits 1 and leaves no "
          "temporary, no incomplete PNG and no summary saying running or ok",
          "[write-fault]")
{
  // limits in 512-byte blocks (sh's ulimit -f), against the files of
  // cases/crushing.prm (summary.json about 3 kB, VTU files 1-4 kB, the
  // PNG about 37 kB): 1 kB stops the first summary.json, 3 kB a snapshot
  // in the run, 10 kB only the PNG (which gnuplot truncates, exit 0)
  for (const int blocks : {2, 6, 20})
    {
      TempDir           dir;
      const std::string cmd =
        "trap '' XFSZ; ulimit -f " + std::to_string(blocks) + "; exec '" +
        ROCKFILL_EXECUTABLE "' run '" ROCKFILL_SOURCE_DIR
                            "/cases/crushing.prm' --quiet --output out";
      const auto r = run_program("/bin/sh", "-c \"" + cmd + "\"", dir);
      INFO("limit " << blocks << " blocks\n" << r.out << r.err);
      CHECK(r.status == 1);
      CHECK(r.err.find("rockfill: error: ") != std::string::npos);
      CHECK(files_with_extension(dir.path(), ".tmp").empty());
      for (const auto &png : files_with_extension(dir.path(), ".png"))
        {
          INFO(png);
          CHECK(png_is_complete(png));
        }
      const std::string summary = dir / "out/summary.json";
      if (std::filesystem::exists(summary))
        {
          boost::property_tree::ptree j;
          boost::property_tree::read_json(summary, j);
          CHECK(j.get<std::string>("status") == "failed");
        }
    }
}
