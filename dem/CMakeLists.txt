# dem/: the discrete element core. No deal.II here: it builds fast and is
# testable alone (Eigen, Boost and the standard library only).
#   core/     types, geometry, threads
#   model/    bodies and members, clumps, walls, bonds
#   laws/     contact and bond laws (and the pair kinematics they share)
#   search/   neighbour lists
#   solver/   the time loop, integration, time step, force passes
#   builders/ packings, grains, fragments
#   io/       ParaView output, checkpoints
add_library(rockfill_dem STATIC
  builders/fragments.cc
  builders/grain_builder.cc
  builders/packing.cc
  io/checkpoint.cc
  io/checkpoint_frame.cc
  io/model_check.cc
  io/text_input.cc
  io/vtk_writer.cc
  model/bond_set.cc
  model/clump.cc
  model/particles.cc
  search/neighbor_list.cc
  solver/bond_pass.cc
  solver/contact_pass.cc
  solver/integrator.cc
  solver/simulation.cc
  solver/time_step.cc
)
target_include_directories(rockfill_dem PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(rockfill_dem PUBLIC Eigen3::Eigen Boost::boost Boost::serialization)
if(ROCKFILL_OPENMP)
  # dem/core/parallel.h: the parallel loops and thread-count independent sums
  target_link_libraries(rockfill_dem PUBLIC OpenMP::OpenMP_CXX)
  target_compile_definitions(rockfill_dem PUBLIC ROCKFILL_WITH_OPENMP)
endif()
