# cases/: scene files, case drivers, analysis and the rockfill executable.
add_library(rockfill_cases STATIC
  box_scene.cc
  checkpointing.cc
  cli.cc
  crushing_campaign.cc
  crushing_scene.cc
  crushing_test.cc
  dem_parameters.cc
  grain_parameters.cc
  humidity.cc
  json.cc
  oedometer_coupled_scene.cc
  oedometer_scene.cc
  output_folder.cc
  plot.cc
  progress.cc
  scene.cc
  scene_file.cc
  servo_hold.cc
  specimen.cc
  study.cc
  weibull.cc
  weibull_command.cc
)
target_include_directories(rockfill_cases PUBLIC ${CMAKE_SOURCE_DIR})
# rockfill_coupling brings fem/ (deal.II, PETSc); only the coupled scene
# creates FE bodies or initialises MPI/PETSc
target_link_libraries(rockfill_cases PUBLIC rockfill_dem rockfill_coupling)
rockfill_use_dealii(rockfill_cases)
target_compile_definitions(rockfill_cases PRIVATE ROCKFILL_VERSION="${PROJECT_VERSION}")
# ROCKFILL_GIT from build/rockfill_git.h (scripts/git_version.cmake)
target_include_directories(rockfill_cases PRIVATE ${CMAKE_BINARY_DIR})
add_dependencies(rockfill_cases rockfill_git_version)

add_executable(rockfill main.cc)
target_link_libraries(rockfill PRIVATE rockfill_cases)
# the executable lives at build/rockfill
set_target_properties(rockfill PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
