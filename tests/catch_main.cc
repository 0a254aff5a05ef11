// The Catch2 main, compiled once for all test executables, and the one
// test every executable has: that ctest can run each of its tests.
#define CATCH_CONFIG_MAIN
#include <catch2/catch.hpp>

#include <string>

TEST_CASE("every test name can be run by ctest (no semicolon, which "
          "CMake's test discovery splits into two names that match no test)",
          "[tests]")
{
  const auto &tests =
    Catch::getRegistryHub().getTestCaseRegistry().getAllTests();
  for (const auto &t : tests)
    {
      INFO(t.name);
      CHECK(t.name.find(';') == std::string::npos);
    }
  CHECK(tests.size() >= 2); // this one and the executable's own
}
