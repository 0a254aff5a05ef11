// Input files: only regular files are read, a UTF-8 byte-order mark is
// dropped, numbers are parsed strictly (dem/io/text_input.h).
#include <dem/io/text_input.h>

#include <catch2/catch.hpp>

#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

using namespace rockfill::dem;

TEST_CASE("strict numbers: a whole finite decimal token or nothing",
          "[io][input]")
{
  CHECK(parse_finite("1e5") == 1e5);
  CHECK(parse_finite("-0.25") == -0.25);
  CHECK(parse_finite("+3") == 3.0);
  CHECK(parse_finite(".5") == 0.5);
  CHECK(parse_finite("0.95e8") == 0.95e8);
  for (const char *bad : {"",
                          " 1",
                          "1 ",
                          "1e5x",
                          "100xyz",
                          "0.95e8junk",
                          "0x10",
                          "0x1p3",
                          "inf",
                          "-inf",
                          "nan",
                          "NaN",
                          "1e999",
                          "-1e999",
                          "e5",
                          "-",
                          "+",
                          "+-1",
                          "1,5"})
    {
      INFO("token '" << bad << "'");
      CHECK_FALSE(parse_finite(bad).has_value());
    }
  CHECK(parse_count("42") == 42u);
  for (const char *bad :
       {"", "-1", "+1", "1e3", "0x10", "4 2", "99999999999999999999999"})
    {
      INFO("token '" << bad << "'");
      CHECK_FALSE(parse_count(bad).has_value());
    }
}

TEST_CASE("input files: a FIFO, a device or a directory is refused at once",
          "[io][input]")
{
  const auto dir = std::filesystem::temp_directory_path() /
                   ("rockfill_text_input_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto fifo = (dir / "pipe").string();
  REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
  // nobody writes to the FIFO: opening it for reading would block forever
  CHECK_THROWS_WITH(read_text_file(fifo, "packing file"),
                    Catch::Contains(
                      "is a FIFO (named pipe), not a regular file") &&
                      Catch::Contains("packing file"));
  CHECK_THROWS_WITH(read_text_file("/dev/zero", "CSV file"),
                    Catch::Contains("'/dev/zero' is a device"));
  CHECK_THROWS_WITH(read_text_file(dir.string(), "scene file"),
                    Catch::Contains("is a directory"));
  CHECK_THROWS_WITH(read_text_file((dir / "missing").string(), "scene file"),
                    Catch::Contains("cannot be opened"));
  const auto big = (dir / "big").string();
  std::ofstream(big) << std::string(100, 'x');
  CHECK_THROWS_WITH(read_text_file(big, "CSV file", 99),
                    Catch::Contains("100 bytes, more than the limit of 99"));
  CHECK(read_text_file(big, "CSV file", 100).size() == 100);
  const auto bom = (dir / "bom").string();
  std::ofstream(bom, std::ios::binary) << "\xEF\xBB\xBFx,y\n1,2\n";
  CHECK(read_text_file(bom, "CSV file") == "x,y\n1,2\n");
  std::filesystem::remove_all(dir);
}
