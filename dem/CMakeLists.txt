# dem/: the discrete element core. No deal.II here: it builds fast and is
# testable alone (Eigen, Boost and the standard library only).
add_library(rockfill_dem STATIC
  bond_set.cc
  checkpoint.cc
  clump.cc
  contact_forces.cc
  fragments.cc
  grain_builder.cc
  integrator.cc
  neighbor_list.cc
  packing.cc
  particles.cc
  simulation.cc
  time_step.cc
  vtk_writer.cc
)
target_include_directories(rockfill_dem PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(rockfill_dem PUBLIC Eigen3::Eigen Boost::boost Boost::serialization)
if(ROCKFILL_OPENMP)
  # dem/parallel.h: the parallel loops and thread-count independent sums
  target_link_libraries(rockfill_dem PUBLIC OpenMP::OpenMP_CXX)
  target_compile_definitions(rockfill_dem PUBLIC ROCKFILL_WITH_OPENMP)
endif()
