# Writes OUT (a header defining ROCKFILL_GIT) from `git describe` of SRC at
# every build, rewriting it only when the description changed, so that the
# version that a run records (summary.json "version") is the commit the
# executable was built from, not the one of the last CMake configure.
# Run: cmake -DSRC=<source dir> -DOUT=<header> -P git_version.cmake
execute_process(COMMAND git describe --always --dirty --tags
  WORKING_DIRECTORY ${SRC} OUTPUT_VARIABLE git OUTPUT_STRIP_TRAILING_WHITESPACE
  ERROR_QUIET)
if(NOT git)
  set(git "unknown")
endif()
file(WRITE ${OUT}.tmp "#define ROCKFILL_GIT \"${git}\"\n")
execute_process(COMMAND ${CMAKE_COMMAND} -E copy_if_different ${OUT}.tmp ${OUT})
file(REMOVE ${OUT}.tmp)
