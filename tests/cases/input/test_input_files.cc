// Every reader of a user's file (scene, study, CSV, packing, specimen)
// refuses a FIFO and a device at once (no blocking, no endless read), and
// reads a file with a UTF-8 byte-order mark as it reads the file without.
#include <cases/input/input_error.h>
#include <cases/input/scene_file.h>
#include <cases/io/csv.h>
#include <cases/scenes/oedometer/specimen.h>
#include <cases/study/study_steps.h>

#include <dem/builders/packing.h>

#include <catch2/catch.hpp>

#include "../cli_helpers.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <functional>
#include <future>
#include <sstream>

using namespace rockfill;
using namespace rockfill::cases;
using rockfill::testing::TempDir;

namespace
{
  const std::string source = ROCKFILL_SOURCE_DIR;

  /// The message `read` throws, or "" if it returns; a reader still
  /// waiting after 10 s is unblocked (the FIFO opened for writing, then
  /// closed) and reported as blocking.
  std::string
  message_of(const std::function<void()> &read, const std::string &fifo = "")
  {
    auto done = std::async(std::launch::async, [&]() -> std::string {
      try
        {
          read();
        }
      catch (const std::exception &e)
        {
          return e.what();
        }
      return "";
    });
    if (done.wait_for(std::chrono::seconds(10)) == std::future_status::ready)
      return done.get();
    if (!fifo.empty())
      ::close(::open(fifo.c_str(), O_WRONLY | O_NONBLOCK));
    done.wait();
    return "blocked on the FIFO";
  }

  std::string
  bom_copy(const TempDir &dir, const std::string &file, const std::string &name)
  {
    std::ifstream      in(file, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    REQUIRE(!s.str().empty());
    return dir.write(name, "\xEF\xBB\xBF" + s.str());
  }

  /// Each reader of a user's file, by the name its messages use.
  const std::vector<
    std::pair<std::string, std::function<void(const std::string &)>>> &
  readers()
  {
    static const std::vector<
      std::pair<std::string, std::function<void(const std::string &)>>>
      all = {
        {"scene file", [](const std::string &p) { read_scene_file(p); }},
        {"study file", [](const std::string &p) { study::read_study(p, ""); }},
        {"CSV file", [](const std::string &p) { read_csv(p); }},
        {"packing file",
         [](const std::string &p) { dem::read_packing_file(p); }},
        {"specimen file",
         [](const std::string &p) {
           Specimen sp;
           Specimen::load(p, sp);
         }},
      };
    return all;
  }
} // namespace

TEST_CASE("input files: every reader refuses a FIFO and /dev/zero at once",
          "[input-files][bad-input]")
{
  TempDir           dir;
  const std::string fifo = dir / "pipe";
  REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
  for (const auto &[what, read] : readers())
    {
      INFO(what);
      // nobody writes to the FIFO: a reader opening it would wait forever
      const auto m = message_of([&, r = read] { r(fifo); }, fifo);
      CHECK_THAT(m,
                 Catch::Contains("is a FIFO (named pipe), not a regular file"));
      CHECK_THAT(m, Catch::Contains(what + " '" + fifo + "'"));
      // /dev/zero never ends: a reader must not start reading it
      const auto z = message_of([&, r = read] { r("/dev/zero"); });
      CHECK_THAT(z, Catch::Contains(what + " '/dev/zero' is a device"));
    }
}

TEST_CASE("input files: a byte-order mark is read as the file without it",
          "[input-files]")
{
  TempDir dir;
  SECTION("scene file")
  {
    const auto original = source + "/cases/oedometer_small.prm";
    const auto a        = read_scene_file(original);
    const auto b        = read_scene_file(bom_copy(dir, original, "s.prm"));
    REQUIRE(a.size() > 5);
    REQUIRE(b.size() == a.size());
    for (std::size_t k = 0; k < a.size(); ++k)
      {
        CHECK(b[k].path() == a[k].path());
        CHECK(b[k].value == a[k].value);
      }
  }
  SECTION("study file")
  {
    const auto original = source + "/cases/studies/oedometer_time_step.prm";
    const auto base     = source + "/cases/oedometer_small.prm";
    const auto a        = study::read_study(original, base);
    const auto b =
      study::read_study(bom_copy(dir, original, "oedometer_time_step.prm"),
                        base);
    REQUIRE(a.variants.size() >= 3);
    REQUIRE(b.variants.size() == a.variants.size());
    for (std::size_t k = 0; k < a.variants.size(); ++k)
      CHECK(b.variants[k].name == a.variants[k].name);
    CHECK(b.reference == a.reference);
    CHECK(b.metric == a.metric);
    CHECK(b.common.size() == a.common.size());
  }
  SECTION("CSV file (as the program writes them)")
  {
    CsvTable t({"axial_strain", "top_stress_Pa"});
    t.add_row({0.0, 1e5});
    t.add_row({0.01, 2.5e5});
    const auto original = dir / "t.csv";
    {
      std::ofstream out(original);
      t.write(out);
    }
    const auto a = read_csv(original);
    const auto b = read_csv(bom_copy(dir, original, "b.csv"));
    CHECK(b.columns == a.columns);
    CHECK(a.columns.front() == "axial_strain");
    CHECK(b.rows == a.rows);
    CHECK(b.number(1, 1) == 2.5e5);
  }
  SECTION("packing file")
  {
    const auto original = source + "/cases/data/bench_dense_packing.txt";
    const auto a        = dem::read_packing_file(original);
    const auto b = dem::read_packing_file(bom_copy(dir, original, "p.txt"));
    REQUIRE(a.radii.size() > 100);
    CHECK(b.radii == a.radii);
    CHECK(b.centres == a.centres);
    CHECK(b.header == a.header);
  }
  SECTION("specimen file")
  {
    const auto original = source + "/cases/data/paper_specimen.txt";
    Specimen   a, b;
    Specimen::load(original, a);
    Specimen::load(bom_copy(dir, original, "sp.txt"), b);
    // the paper's 317 grains in the 0.5 m x 0.474 m cell
    CHECK(a.n_grains() == 317);
    CHECK(a.width == 0.5);
    CHECK(b.n_grains() == a.n_grains());
    CHECK(b.sim.particles.n_bodies() == a.sim.particles.n_bodies());
    CHECK(b.sim.particles.x == a.sim.particles.x);
    CHECK(b.sim.particles.radius == a.sim.particles.radius);
    REQUIRE(a.sim.bonds() != nullptr);
    CHECK(b.sim.bonds()->size() == a.sim.bonds()->size());
  }
}

TEST_CASE("input files: every problem of a packing or specimen file at once",
          "[input-files][bad-input]")
{
  const std::string corpus = source + "/tests/cases/bad_inputs/";
  SECTION("packing: four bad numbers on four lines")
  {
    const auto m = message_of([&] {
      dem::read_packing_file(corpus + "files_packing_bad_numbers.txt");
    });
    CHECK_THAT(m, Catch::Contains(":2: '0x1p-7' is not a finite number"));
    CHECK_THAT(m, Catch::Contains(":3: 'inf' is not a finite number"));
    CHECK_THAT(m, Catch::Contains(":4: '1e5x' is not a finite number"));
    CHECK_THAT(m, Catch::Contains(":5: 'nan' is not a finite number"));
  }
  SECTION("specimen: a density, a body and a bond")
  {
    std::vector<std::string> lines;
    try
      {
        Specimen sp;
        Specimen::load(corpus + "files_specimen_many_problems.txt", sp);
      }
    catch (const InputError &e)
      {
        lines = e.lines();
      }
    std::string all;
    for (const auto &l : lines)
      all += l + "\n";
    INFO(all);
    REQUIRE(lines.size() == 4);
    // in the order of the file
    CHECK_THAT(lines[0], Catch::Contains("line 2: density '2052junk'"));
    CHECK_THAT(lines[1], Catch::Contains("line 11: body x '0x1p-3'"));
    CHECK_THAT(lines[2], Catch::Contains("line 11: body y 'nan'"));
    CHECK_THAT(lines[3], Catch::Contains("line 16: bond radius -0.002 m"));
  }
}
