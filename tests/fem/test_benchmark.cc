// Hidden benchmarks ([.benchmark], not run by ctest): set-up, factorisation
// and per-right-hand-side times of a wall of about 20 000 dofs, and the
// cantilever error against refinement with run times.
// Run: fem_tests "[.benchmark]" (or under mpirun -np 2).
#include "fem_test_utilities.h"

#include <catch2/catch.hpp>

#include <deal.II/base/conditional_ostream.h>
#include <deal.II/base/mpi.h>

#include <chrono>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <random>

using namespace rockfill::fem;
using namespace rockfill::fem::test;
using dealii::Point;
using dealii::Tensor;

namespace
{
  using Clock = std::chrono::steady_clock;

  double
  seconds_since(const Clock::time_point t0)
  {
    return std::chrono::duration<double>(Clock::now() - t0).count();
  }

  // Timoshenko cantilever tip deflection (see test_cantilever.cc):
  // w = q L^4/(8 E' I) + q L^2/(2 κ G A), E' = E/(1-ν²), κ = 5/6.
  double
  cantilever_tip(const double L,
                 const double h,
                 const double p,
                 const double E,
                 const double nu)
  {
    const double Ep = E / (1 - nu * nu), I = h * h * h / 12, A = h;
    const double G = E / (2 * (1 + nu)), kappa = 5. / 6.;
    return p * L * L * L * L / (8 * Ep * I) + p * L * L / (2 * kappa * G * A);
  }

  // The rank-0 stream.
  dealii::ConditionalOStream &
  out()
  {
    static dealii::ConditionalOStream stream(
      std::cout, dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0);
    return stream;
  }
} // namespace

TEST_CASE("benchmark: a wall of about 20 000 dofs", "[.benchmark]")
{
  // Side wall 50 mm x 1 m, Q2 on 11 x 220 square cells: 20 286 dofs.
  // Right-hand sides: 100 DEM-like point forces at random places of the
  // contact face, new ones for each of 10 solves.
  const double L = 1.0, h = 0.05;
  out() << "\n20k-dof wall (Q2, 11 x 220 cells), "
        << dealii::Utilities::MPI::n_mpi_processes(MPI_COMM_WORLD)
        << " rank(s)\n"
        << std::setw(22) << "solver" << std::setw(8) << "dofs" << std::setw(11)
        << "set-up/s" << std::setw(13) << "factorise/s" << std::setw(13)
        << "solve 1/s" << std::setw(14) << "solve 2-11/s" << std::setw(7)
        << "iters" << std::setw(8) << "n_fact" << '\n';
  using Method         = LinearSolverParameters::Method;
  using Preconditioner = LinearSolverParameters::Preconditioner;
  const std::vector<std::pair<std::string, std::pair<Method, Preconditioner>>>
    solvers = {{"direct (MUMPS)", {Method::direct, Preconditioner::gamg}},
               {"CG + GAMG", {Method::iterative, Preconditioner::gamg}},
               {"CG + BoomerAMG",
                {Method::iterative, Preconditioner::boomeramg}}};
  {
    // Warm-up (first-touch allocations, MUMPS and PETSc initialisation).
    ElasticBody<2> warm_up(
      box_parameters(0, 0, h, L, 11, 220, 2, x_max, {}, {}, {y_min}),
      MPI_COMM_WORLD);
    warm_up.setup();
  }
  std::vector<Tensor<1, 2>> reference;
  double                    load_time = 0;
  for (const auto &[label, solver] : solvers)
    {
      auto parameters =
        box_parameters(0, 0, h, L, 11, 220, 2, x_max, {}, {}, {y_min});
      parameters.linear_solver.method             = solver.first;
      parameters.linear_solver.preconditioner     = solver.second;
      parameters.linear_solver.relative_tolerance = 1e-10;
      ElasticBody<2> body(parameters, MPI_COMM_WORLD);
      body.setup();
      body.add_pressure(x_max, 1e4);
      body.solve();
      const double first = body.statistics().last_solve_time_s;

      std::mt19937                           random(42);
      std::uniform_real_distribution<double> along(0., L), normal(-2e3, -1e2),
        shear(-1e2, 1e2);
      double       rest       = 0;
      unsigned int iterations = 0;
      for (unsigned int s = 0; s < 10; ++s)
        {
          std::vector<Point<2>>     points(100);
          std::vector<Tensor<1, 2>> forces(100);
          for (unsigned int k = 0; k < 100; ++k)
            {
              points[k]    = Point<2>(h, along(random));
              forces[k][0] = normal(random);
              forces[k][1] = shear(random);
            }
          const auto t0 = Clock::now();
          body.clear_loads();
          body.add_point_forces(points, forces);
          load_time += seconds_since(t0);
          body.solve();
          rest += body.statistics().last_solve_time_s;
          iterations = body.statistics().last_n_iterations;
        }
      const auto u = body.contact_face_displacements();
      if (reference.empty())
        reference = u;
      const auto stats = body.statistics();
      out() << std::setw(22) << label << std::setw(8) << stats.n_dofs
            << std::setw(11) << std::setprecision(3) << stats.setup_time_s
            << std::setw(13) << stats.factorisation_time_s << std::setw(13)
            << first << std::setw(14) << rest / 10 << std::setw(7) << iterations
            << std::setw(8) << stats.n_factorisations
            << "   |u - u_direct|/|u| = "
            << max_difference(u, reference) / max_norm(reference) << '\n';
      CHECK(stats.n_factorisations == 1);
    }
  out() << "assembling 100 point forces into f (clear_loads + "
           "add_point_forces): "
        << load_time / 30 << " s per right-hand side\n";
}

TEST_CASE("benchmark: cantilever error against refinement", "[.benchmark]")
{
  const double L = 1.0, h = 0.05, p = 1e4;
  const double w_beam = cantilever_tip(L, h, p, 200e9, 0.3);
  struct Row
  {
    unsigned int degree, refinements;
    std::size_t  dofs;
    double       w, setup, factorise, solve, total;
  };
  std::vector<Row> rows;
  for (const unsigned int degree : {1u, 2u})
    for (unsigned int r = 0; r <= (degree == 1 ? 5u : 4u); ++r)
      {
        const auto     t0 = Clock::now();
        ElasticBody<2> body(
          box_parameters(0, 0, h, L, 2, 40, degree, x_max, {}, {}, {y_min}, r),
          MPI_COMM_WORLD);
        body.setup();
        body.add_pressure(x_max, p);
        body.solve();
        const double w = -body.displacement_at(Point<2>(h / 2, L))[0];
        const auto   s = body.statistics();
        rows.push_back({degree,
                        r,
                        s.n_dofs,
                        w,
                        s.setup_time_s,
                        s.factorisation_time_s,
                        s.last_solve_time_s,
                        seconds_since(t0)});
      }
  // Reference 2D solution: Richardson extrapolation of the three finest Q2
  // results with their observed order.
  const auto &a = rows[rows.size() - 3], &b = rows[rows.size() - 2],
             &c      = rows.back();
  const double order = std::log2((b.w - a.w) / (c.w - b.w));
  const double w_ref = c.w + (c.w - b.w) / (std::pow(2., order) - 1);

  out() << "\nCantilever wall L = 1 m, h = 0.05 m (L/h = 20), p = 10 kPa, "
           "steel, clamped base; cells 2 x 40 refined r times\n"
        << "beam theory (Timoshenko, kappa = 5/6) w = " << std::setprecision(8)
        << w_beam << " m; extrapolated 2D FE w_ref = " << w_ref << " m (order "
        << std::setprecision(3) << order
        << "), w_ref/w_beam - 1 = " << (w_ref / w_beam - 1) << "\n"
        << "deg  r     dofs   tip w/m        err vs beam  err vs w_ref  "
           "order  set-up/s  factor/s  solve/s  total/s\n";
  for (unsigned int k = 0; k < rows.size(); ++k)
    {
      const Row  &row        = rows[k];
      std::string order_text = "   -  ";
      if (k >= 2 && rows[k - 2].degree == row.degree)
        {
          std::ostringstream s;
          s << std::fixed << std::setprecision(2) << std::setw(6)
            << std::log2((rows[k - 1].w - rows[k - 2].w) /
                         (row.w - rows[k - 1].w));
          order_text = s.str();
        }
      out() << " Q" << row.degree << std::setw(3) << row.refinements
            << std::setw(9) << row.dofs << "  " << std::scientific
            << std::setprecision(6) << row.w << std::setprecision(2)
            << std::setw(12) << (row.w - w_beam) / w_beam << std::setw(13)
            << (row.w - w_ref) / w_ref << "  " << order_text << std::fixed
            << std::setprecision(4) << std::setw(10) << row.setup
            << std::setw(10) << row.factorise << std::setw(9) << row.solve
            << std::setw(9) << row.total << std::defaultfloat << '\n';
    }
}
