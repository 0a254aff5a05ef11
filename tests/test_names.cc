// The one test every test executable has: that ctest can run each of its
// tests (compiled into each of them).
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
