# Catch2 tests, one file per unit under test, mirroring the module layout.
# Each TEST_CASE becomes one ctest test (catch_discover_tests).
add_library(rockfill_catch_main STATIC catch_main.cc)
target_link_libraries(rockfill_catch_main PUBLIC Catch2::Catch2)

file(GLOB DEM_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/dem/*.cc)
add_executable(dem_tests ${DEM_TEST_SOURCES})
target_link_libraries(dem_tests PRIVATE rockfill_dem rockfill_catch_main)
catch_discover_tests(dem_tests TEST_PREFIX "dem/")
