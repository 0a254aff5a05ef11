# Tests of cases/: scene files, the CLI's handling of bad input, scenes end
# to end.
file(GLOB_RECURSE CASES_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
list(FILTER CASES_TEST_SOURCES EXCLUDE REGEX "stop_trigger_driver\\.cc$")
# rockfill with the tests' stop points injected (tests/cases/run/)
add_executable(rockfill_stop_trigger run/stop_trigger_driver.cc)
target_link_libraries(rockfill_stop_trigger PRIVATE rockfill_cases)
add_executable(cases_tests ${CMAKE_SOURCE_DIR}/tests/test_names.cc ${CASES_TEST_SOURCES})
target_link_libraries(cases_tests PRIVATE rockfill_cases rockfill_catch_main)
target_compile_definitions(cases_tests PRIVATE
  ROCKFILL_EXECUTABLE="$<TARGET_FILE:rockfill>"
  ROCKFILL_STOP_TRIGGER="$<TARGET_FILE:rockfill_stop_trigger>"
  ROCKFILL_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_dependencies(cases_tests rockfill rockfill_stop_trigger)
if(ROCKFILL_WITH_COUPLING)
  catch_discover_tests(cases_tests TEST_PREFIX "cases/"
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
else()
  # a DEM-only build has no coupled scene: its tests are not run
  catch_discover_tests(cases_tests TEST_PREFIX "cases/" TEST_SPEC "~[coupled]"
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
endif()
