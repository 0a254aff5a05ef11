# fem/: elastic bodies on deal.II with PETSc solvers (issue 6, "Deformable
# walls and platens"). Users include <fem/elastic_body.h>.
add_library(rockfill_fem STATIC
  box_cell_locator.cc
  elastic_body.cc
  elastic_body_parameters.cc
  linear_solver.cc
  linear_solver_parameters.cc
  stress_postprocessor.cc
)
target_include_directories(rockfill_fem PUBLIC ${CMAKE_SOURCE_DIR})
rockfill_use_dealii(rockfill_fem)
