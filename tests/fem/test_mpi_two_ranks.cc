// The same problem on the ranks of MPI_COMM_WORLD and on one rank agrees.
// Hidden ([.mpi]): ctest runs it through `mpirun -np 2 fem_tests "[mpi]"`.
#include "fem_test_utilities.h"

#include <catch2/catch.hpp>

#include <deal.II/base/mpi.h>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <string>

using namespace rockfill::fem;
using namespace rockfill::fem::test;
using dealii::Point;
using dealii::Tensor;

namespace
{
  struct Result
  {
    std::vector<Tensor<1, 2>>                          face_u;
    std::vector<Tensor<1, 2>>                          point_u;
    std::map<dealii::types::boundary_id, Tensor<1, 2>> reactions;
    Tensor<1, 2>                                       load;
  };

  // A side wall (thickness along x, contact face x_max), clamped at its base,
  // on a roller at its top, loaded by DEM-like point forces and a pressure.
  Result
  solve_wall(const MPI_Comm                       communicator,
             const LinearSolverParameters::Method method)
  {
    auto parameters =
      box_parameters(0, 0, 0.04, 0.8, 3, 40, 2, x_max, {}, {y_max}, {y_min});
    parameters.linear_solver.method             = method;
    parameters.linear_solver.relative_tolerance = 1e-12;
    ElasticBody<2> body(parameters, communicator);
    body.setup();
    for (unsigned int k = 0; k < 25; ++k)
      {
        Tensor<1, 2> F;
        F[0] = -500. - 37. * (k % 7);
        F[1] = 11. * (k % 5) - 20.;
        body.add_point_force(Point<2>(0.04, 0.013 + 0.031 * k), F);
      }
    body.add_pressure(x_max, 2e3);
    body.solve();

    Result r;
    r.face_u  = body.contact_face_displacements();
    r.point_u = body.displacements_at(
      {Point<2>(0.02, 0.4), Point<2>(0.0, 0.8), Point<2>(0.033, 0.123)});
    r.reactions = body.support_reactions();
    r.load      = body.total_applied_load();
    return r;
  }
} // namespace

TEST_CASE("one rank and all ranks give the same answer", "[.mpi][mpi]")
{
  const unsigned int n_ranks =
    dealii::Utilities::MPI::n_mpi_processes(MPI_COMM_WORLD);
  const unsigned int rank =
    dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD);
  INFO("rank " << rank << " of " << n_ranks);
  // Only CHECKs below: a failed REQUIRE on one rank would leave the other
  // waiting in a collective call.
  CHECK(n_ranks == 2);

  const Result parallel_direct =
    solve_wall(MPI_COMM_WORLD, LinearSolverParameters::Method::direct);
  const Result parallel_iterative =
    solve_wall(MPI_COMM_WORLD, LinearSolverParameters::Method::iterative);
  // The serial reference, computed on every rank by itself.
  const Result serial =
    solve_wall(MPI_COMM_SELF, LinearSolverParameters::Method::direct);

  const double scale = max_norm(serial.face_u);
  INFO("scale " << scale << " m; |direct N - direct 1| = "
                << max_difference(parallel_direct.face_u, serial.face_u)
                << " m, |iterative N - direct 1| = "
                << max_difference(parallel_iterative.face_u, serial.face_u)
                << " m");
  CHECK(scale > 1e-7);
  CHECK(parallel_direct.face_u.size() == serial.face_u.size());
  // Relative differences at the level of round-off amplified by the
  // condition number of K (a slender wall: cond(K) ~ 1e7, so cond * eps ~
  // 1e-9; the serial direct solution itself carries that error, CG with
  // rtol 1e-12 comes as close). Observed: about 3e-10 for both.
  if (rank == 0)
    std::cout << "[fem] " << n_ranks
              << " ranks vs 1: max |u_N - u_1| / max |u_1| = "
              << max_difference(parallel_direct.face_u, serial.face_u) / scale
              << " (direct), "
              << max_difference(parallel_iterative.face_u, serial.face_u) /
                   scale
              << " (CG + GAMG, rtol 1e-12)\n";
  CHECK(max_difference(parallel_direct.face_u, serial.face_u) < 1e-8 * scale);
  CHECK(max_difference(parallel_direct.point_u, serial.point_u) < 1e-8 * scale);
  CHECK(max_difference(parallel_iterative.face_u, serial.face_u) <
        1e-8 * scale);

  const double F = serial.load.norm();
  CHECK((parallel_direct.load - serial.load).norm() < 1e-12 * F);
  CHECK(parallel_direct.reactions.size() == serial.reactions.size());
  for (const auto &[id, R] : serial.reactions)
    CHECK((parallel_direct.reactions.at(id) - R).norm() < 1e-9 * F);
}

TEST_CASE("the wall is really split over the ranks, and VTU output works in "
          "parallel",
          "[.mpi][mpi]")
{
  ElasticBody<2> body(
    box_parameters(0, 0, 0.04, 0.8, 3, 40, 1, x_max, {}, {}, {y_min}),
    MPI_COMM_WORLD);
  body.setup();
  const auto stats = body.statistics();
  CHECK(stats.n_locally_owned_cells > 0);
  CHECK(stats.n_locally_owned_cells < stats.n_cells);
  CHECK(dealii::Utilities::MPI::sum(stats.n_locally_owned_cells,
                                    MPI_COMM_WORLD) == stats.n_cells);
  CHECK(dealii::Utilities::MPI::sum(stats.n_locally_owned_dofs,
                                    MPI_COMM_WORLD) == stats.n_dofs);
  body.add_pressure(x_max, 1e3);
  body.solve();
  const auto        directory = std::filesystem::path("fem_mpi_output");
  const std::string path      = body.write_vtu(directory.string(), 0);
  CHECK(std::filesystem::exists(path));
  CHECK(std::filesystem::exists(directory / "test_body.pvd"));
  // One piece per rank, each with the cells that rank owns (degree 1: one
  // VTU cell per mesh cell), together the whole mesh.
  std::ifstream     in(path);
  const std::string vtu((std::istreambuf_iterator<char>(in)),
                        std::istreambuf_iterator<char>());
  unsigned int      n_pieces = 0, n_vtu_cells = 0;
  const std::string key = "NumberOfCells=\"";
  for (auto at = vtu.find(key); at != std::string::npos;
       at      = vtu.find(key, at + 1))
    {
           ++n_pieces;
           n_vtu_cells += std::stoul(vtu.substr(at + key.size()));
    }
  CHECK(n_pieces == 2);
  CHECK(n_vtu_cells == stats.n_cells);
  // The tip moves the same on every rank (results are replicated).
  const double u_tip = body.displacement_at(Point<2>(0.02, 0.8))[0];
  CHECK(
    dealii::Utilities::MPI::max(u_tip, MPI_COMM_WORLD) ==
    Approx(dealii::Utilities::MPI::min(u_tip, MPI_COMM_WORLD)).epsilon(1e-15));
  CHECK(u_tip < 0);
}
