# coupling/: FE contact faces as DEM wall facets, DEM contact forces as FE
# loads, FE displacements as facet motion; sub-cycling and relaxation (issue
# "Coupling layer"). Users include <coupling/coupler.h>.
add_library(rockfill_coupling STATIC
  aitken_relaxation.cc
  checkpoint.cc
  coupler.cc
  coupling_parameters.cc
  fe_wall.cc
  oscillation_detector.cc
)
target_include_directories(rockfill_coupling PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(rockfill_coupling PUBLIC rockfill_dem rockfill_fem)
