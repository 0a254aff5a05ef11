# Tests of dem/ (no deal.II): kernels, small systems, analytic outcomes.
file(GLOB_RECURSE DEM_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_executable(dem_tests ${CMAKE_SOURCE_DIR}/tests/test_names.cc ${DEM_TEST_SOURCES})
target_link_libraries(dem_tests PRIVATE rockfill_dem rockfill_catch_main)
catch_discover_tests(dem_tests TEST_PREFIX "dem/"
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
