// The factorisation is computed once and reused for every new right-hand
// side; a changed matrix is detected and counted.
#include "fem_test_utilities.h"

#include <catch2/catch.hpp>

#include <deal.II/base/mpi.h>
#include <deal.II/lac/dynamic_sparsity_pattern.h>

#include <iostream>

using namespace rockfill::fem;
using namespace rockfill::fem::test;
using dealii::Point;
using dealii::Tensor;

TEST_CASE("a second right-hand side reuses the factorisation",
          "[fem][factorisation]")
{
  // A cantilever wall of 2 898 dofs (Q2, 4 x 80 cells).
  ElasticBody<2> body(
    box_parameters(0, 0, 0.05, 1.0, 4, 80, 2, x_max, {}, {}, {y_min}),
    MPI_COMM_WORLD);
  const long petsc_before = petsc_event_count("MatCholFctrNum");
  body.setup();
  CHECK(body.statistics().n_factorisations == 1);

  Tensor<1, 2> F1, F2;
  F1[0] = -1000.;
  F2[0] = -250.;
  F2[1] = 40.;

  // Load 1: a point force near the tip.
  body.add_point_force(Point<2>(0.05, 0.9), F1);
  body.solve();
  const auto u1     = body.contact_face_displacements();
  const auto stats1 = body.statistics();

  // Load 2: another point force and a pressure; the matrix is untouched.
  body.clear_loads();
  body.add_point_force(Point<2>(0.05, 0.4), F2);
  body.add_pressure(x_max, 500.);
  body.solve();
  const auto u2     = body.contact_face_displacements();
  const auto stats2 = body.statistics();

  // Load 1 + 2 at once: by linearity u = u1 + u2 (so solve 2 used the
  // current right-hand side and a correct factorisation).
  body.clear_loads();
  body.add_point_force(Point<2>(0.05, 0.9), F1);
  body.add_point_force(Point<2>(0.05, 0.4), F2);
  body.add_pressure(x_max, 500.);
  body.solve();
  const auto                u12 = body.contact_face_displacements();
  std::vector<Tensor<1, 2>> sum(u1.size());
  for (unsigned int k = 0; k < u1.size(); ++k)
    sum[k] = u1[k] + u2[k];
  CHECK(max_difference(u12, sum) < 1e-10 * max_norm(u12));
  CHECK(max_norm(u1) > 0);

  const auto stats = body.statistics();
  CHECK(stats2.n_factorisations == 1);
  CHECK(stats.n_factorisations == 1);
  CHECK(stats.n_solves == 3);
  // PETSc's own log agrees: one numeric Cholesky factorisation in total.
  const long petsc_after = petsc_event_count("MatCholFctrNum");
  if (petsc_before >= 0)
    CHECK(petsc_after - petsc_before == 1);
  // A triangular solve is much cheaper than the factorisation.
  CHECK(stats2.last_solve_time_s < stats.factorisation_time_s);
  std::cout << "[fem] factorisation reuse, " << stats.n_dofs << " dofs: set-up "
            << stats.setup_time_s << " s, factorisation "
            << stats.factorisation_time_s << " s, solve 1 "
            << stats1.last_solve_time_s << " s, solve 2 "
            << stats2.last_solve_time_s << " s\n";
}

namespace
{
  // K = tridiag(-1, 2 + s, -1) of size n on one rank.
  void
  make_laplacian(LA::MPI::SparseMatrix &K,
                 const unsigned int     n,
                 const double           shift)
  {
    dealii::IndexSet all(n);
    all.add_range(0, n);
    dealii::DynamicSparsityPattern dsp(n, n);
    for (unsigned int i = 0; i < n; ++i)
      for (unsigned int j = (i > 0 ? i - 1 : 0); j < std::min(n, i + 2); ++j)
        dsp.add(i, j);
    K.reinit(all, all, dsp, MPI_COMM_SELF);
    for (unsigned int i = 0; i < n; ++i)
      {
        K.set(i, i, 2. + shift);
        if (i > 0)
          K.set(i, i - 1, -1.);
        if (i + 1 < n)
          K.set(i, i + 1, -1.);
      }
    K.compress(dealii::VectorOperation::insert);
  }
} // namespace

TEST_CASE("LinearSolver counts a refactorisation that PETSc does silently",
          "[fem][factorisation]")
{
  // The counter must be able to fail: change the matrix behind the solver's
  // back, and PETSc refactorises inside KSPSolve; the counter sees it.
  const auto method = GENERATE(LinearSolverParameters::Method::direct,
                               LinearSolverParameters::Method::iterative);
  LinearSolverParameters parameters;
  parameters.method             = method;
  parameters.relative_tolerance = 1e-12;
  const unsigned int    n       = 200;
  LA::MPI::SparseMatrix K;
  make_laplacian(K, n, 0.);
  dealii::IndexSet all(n);
  all.add_range(0, n);
  LA::MPI::Vector b(all, MPI_COMM_SELF), x(all, MPI_COMM_SELF);
  b = 1.;

  LinearSolver solver(parameters, MPI_COMM_SELF);
  solver.set_up(K);
  solver.solve(x, b);
  solver.solve(x, b);
  CHECK(solver.n_factorisations() == 1);
  CHECK(solver.n_solves() == 2);

  // K -> K + I: a new matrix state.
  for (unsigned int i = 0; i < n; ++i)
    K.add(i, i, 1.);
  K.compress(dealii::VectorOperation::add);
  const long before = petsc_event_count("MatCholFctrNum");
  solver.solve(x, b);
  CHECK(solver.n_factorisations() == 2);
  if (method == LinearSolverParameters::Method::direct && before >= 0)
    CHECK(petsc_event_count("MatCholFctrNum") - before == 1);

  // And x solves the new system: (K + I) x = b, residual check.
  LA::MPI::Vector r(all, MPI_COMM_SELF);
  K.vmult(r, x);
  r -= b;
  CHECK(r.l2_norm() < 1e-9 * b.l2_norm());
}
