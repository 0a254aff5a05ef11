# cases/: the rockfill application. Scene files stay at the top (*.prm,
# studies/, data/); the code is by role:
#   input/   scene files, parameters, input errors
#   io/      summary.json, CSV, output folder, plots, progress
#   run/     stages, servo and hold, run checkpoints, stop signals
#   stats/   Weibull and ensemble statistics
#   scenes/  one folder per scene type; registry.cc holds their names
#   study/   the study runner (error against run time)
#   app/     the command line, one file per command
# Libraries, each depending only on those before it:
#   rockfill_cases_core (input, io, run, stats; deal.II's ParameterHandler)
#   rockfill_scenes     (box, crushing, oedometer: DEM only)
#   rockfill_scenes_coupled (oedometer coupled: fem/, coupling/; only with
#                        ROCKFILL_WITH_COUPLING)
#   rockfill_cases      (registry, study, app)
add_library(rockfill_cases_core STATIC
  input/dem_parameters.cc
  input/parameter_binding.cc
  input/grain_material.cc
  input/grain_parameters.cc
  input/scene_file.cc
  io/csv.cc
  io/external_program.cc
  io/output_folder.cc
  io/plot.cc
  io/progress.cc
  run/checkpointing.cc
  run/mpi_session.cc
  run/output_checks.cc
  run/servo_hold.cc
  stats/ensemble.cc
  stats/weibull.cc
)
target_include_directories(rockfill_cases_core PUBLIC ${CMAKE_SOURCE_DIR})
find_package(nlohmann_json 3.10 REQUIRED)
# libcsv (Debian libcsv-dev): the CSV reader of cases/io/csv.cc
find_library(ROCKFILL_LIBCSV NAMES csv REQUIRED)
find_path(ROCKFILL_LIBCSV_INCLUDE csv.h REQUIRED)
target_include_directories(rockfill_cases_core PRIVATE ${ROCKFILL_LIBCSV_INCLUDE})
target_link_libraries(rockfill_cases_core
  PUBLIC rockfill_dem nlohmann_json::nlohmann_json
  PRIVATE ${ROCKFILL_LIBCSV})
rockfill_use_dealii(rockfill_cases_core)

add_library(rockfill_scenes STATIC
  scenes/scene.cc
  scenes/box/box_outputs.cc
  scenes/box/box_parameters.cc
  scenes/box/box_scene.cc
  scenes/crushing/crushing_calibration.cc
  scenes/crushing/crushing_campaign.cc
  scenes/crushing/crushing_campaign_outputs.cc
  scenes/crushing/crushing_campaign_plots.cc
  scenes/crushing/crushing_campaign_tests.cc
  scenes/crushing/crushing_scene.cc
  scenes/crushing/crushing_test.cc
  scenes/oedometer/humidity.cc
  scenes/oedometer/oedometer_measurements.cc
  scenes/oedometer/oedometer_outputs.cc
  scenes/oedometer/oedometer_parameters.cc
  scenes/oedometer/oedometer_scene.cc
  scenes/oedometer/rigid_cell.cc
  scenes/oedometer/specimen.cc
  scenes/oedometer/specimen_reader.cc
)
target_link_libraries(rockfill_scenes PUBLIC rockfill_cases_core)

add_library(rockfill_cases STATIC
  app/cli.cc
  app/loaded_scene.cc
  app/print_parameters_command.cc
  app/resume_command.cc
  app/run_command.cc
  app/run_execution.cc
  app/weibull_command.cc
  scenes/registry.cc
  study/study.cc
  study/study_ensemble.cc
  study/study_ensemble_plots.cc
  study/study_errors.cc
  study/study_file.cc
  study/study_metrics.cc
  study/study_outputs.cc
  study/study_ranks.cc
  study/study_runner.cc
)
find_package(CLI11 REQUIRED)
target_link_libraries(rockfill_cases PUBLIC rockfill_scenes CLI11::CLI11)
# scenes/registry.cc (the scene types, and `scene/type` that selects one) is
# here, above every scene library, so that no library needs one after it
if(ROCKFILL_WITH_COUPLING)
  # only the coupled scene creates FE bodies or initialises MPI/PETSc
  add_library(rockfill_scenes_coupled STATIC
    scenes/oedometer/fe_cell.cc
  )
  target_link_libraries(rockfill_scenes_coupled PUBLIC rockfill_scenes rockfill_coupling)
  target_link_libraries(rockfill_cases PUBLIC rockfill_scenes_coupled)
  target_compile_definitions(rockfill_cases PRIVATE ROCKFILL_WITH_COUPLING)
endif()
target_compile_definitions(rockfill_cases PRIVATE ROCKFILL_VERSION="${PROJECT_VERSION}")
# summary.json's resources/build: how this binary was built
if(ROCKFILL_NATIVE AND CMAKE_BUILD_TYPE STREQUAL "Release")
  target_compile_definitions(rockfill_cases PRIVATE ROCKFILL_BUILD_NATIVE=1)
else()
  target_compile_definitions(rockfill_cases PRIVATE ROCKFILL_BUILD_NATIVE=0)
endif()
if(ROCKFILL_WITH_COUPLING)
  target_compile_definitions(rockfill_cases PRIVATE ROCKFILL_BUILD_COUPLING=1)
else()
  target_compile_definitions(rockfill_cases PRIVATE ROCKFILL_BUILD_COUPLING=0)
endif()
# ROCKFILL_GIT from build/rockfill_git.h (scripts/git_version.cmake)
target_include_directories(rockfill_cases PRIVATE ${CMAKE_BINARY_DIR})
add_dependencies(rockfill_cases rockfill_git_version)

add_executable(rockfill app/main.cc)
target_link_libraries(rockfill PRIVATE rockfill_cases)
# the executable lives at build/rockfill
set_target_properties(rockfill PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
