# Catch2 tests, one file per unit under test, mirroring the module layout.
# Each TEST_CASE becomes one ctest test (catch_discover_tests); each module's
# folder has its own CMakeLists.txt.
add_library(rockfill_catch_main STATIC catch_main.cc)
target_link_libraries(rockfill_catch_main PUBLIC Catch2::Catch2)

foreach(module dem fem coupling cases)
  if((module STREQUAL "coupling" OR module STREQUAL "fem") AND NOT ROCKFILL_WITH_COUPLING)
    continue()
  endif()
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()

# The documentation against the tree and the executable (tests/docs/
# check_docs.py): README.md at most 300 lines, its layout table naming the
# code folders, docs/user-guide.md naming every parameter of every scene type
# as `rockfill print-parameters` prints it, no reference outside the
# repository.
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  set(ROCKFILL_DOCS_CHECK_ARGS "")
  if(NOT ROCKFILL_WITH_COUPLING)
    list(APPEND ROCKFILL_DOCS_CHECK_ARGS --dem-only)
  endif()
  add_test(NAME docs
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/docs/check_docs.py
            ${CMAKE_SOURCE_DIR} $<TARGET_FILE:rockfill> ${ROCKFILL_DOCS_CHECK_ARGS})
else()
  message(STATUS "python3 not found: the 'docs' test is not registered")
endif()
