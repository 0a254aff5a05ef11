// Packing files and random placement.
#include <dem/packing.h>

#include <catch2/catch.hpp>

#include <cstdio>
#include <fstream>

using namespace rockfill::dem;

namespace
{
  std::string
  write_temp(const std::string &name, const std::string &text)
  {
    const std::string path = "packing_test_" + name + ".txt";
    std::ofstream(path) << text;
    return path;
  }
} // namespace

TEST_CASE("packing file: values and header are read", "[packing]")
{
  const auto path =
    write_temp("good", "# top_wall 0.25\n# a comment line\n0.1 0.2 0.003\n"
                       "\n  0.3 0.4 0.002\n");
  const auto p = read_packing_file(path);
  REQUIRE(p.radii.size() == 2);
  CHECK(p.centres[1].x() == 0.3);
  CHECK(p.radii[0] == 0.003);
  CHECK(p.header.at("top_wall") == "0.25");
  std::remove(path.c_str());
}

TEST_CASE("packing file: bad lines are named", "[packing]")
{
  const std::pair<const char *, const char *> cases[] = {
    {"0.1 0.2\n", ":1: expected 3 columns"},
    {"0.1 0.2 0.003\n0.1 abc 0.003\n", ":2: 'abc' is not a finite number"},
    {"0.1 0.2 -0.003\n", ":1: radius"},
    {"0.1 0.2 nan\n", "not a finite number"},
    {"# only a header\n", "holds no disk"},
  };
  int k = 0;
  for (const auto &[text, expected] : cases)
    {
      const auto path = write_temp("bad" + std::to_string(k++), text);
      try
        {
          read_packing_file(path);
          FAIL("accepted: " << text);
        }
      catch (const PackingError &e)
        {
          INFO(e.what());
          CHECK(std::string(e.what()).find(expected) != std::string::npos);
        }
      std::remove(path.c_str());
    }
  CHECK_THROWS_AS(read_packing_file("no/such/file.txt"), PackingError);
}

TEST_CASE("random packing: in the region, no overlap, reproducible",
          "[packing]")
{
  const auto a = random_packing(500, 0.002, 0.004, Vec<2>(0, 0), Vec<2>(0.3, 0.3), 1);
  const auto b = random_packing(500, 0.002, 0.004, Vec<2>(0, 0), Vec<2>(0.3, 0.3), 1);
  REQUIRE(a.radii.size() == 500);
  CHECK(max_relative_overlap(a) == 0.0);
  for (std::size_t i = 0; i < a.radii.size(); ++i)
    {
      CHECK(a.radii[i] >= 0.002);
      CHECK(a.radii[i] <= 0.004);
      CHECK(a.centres[i].x() - a.radii[i] >= 0.0);
      CHECK(a.centres[i].y() + a.radii[i] <= 0.3);
      CHECK(a.centres[i] == b.centres[i]); // same seed, same packing
    }
  CHECK_THROWS_AS(random_packing(5000, 0.004, 0.004, Vec<2>(0, 0),
                                 Vec<2>(0.1, 0.1), 1, 0.0, 50),
                  PackingError);
}
