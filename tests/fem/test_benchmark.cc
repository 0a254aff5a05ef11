// Hidden benchmark ([.benchmark], not run by ctest): timings of a wall of
// about 20 000 dofs and the cantilever error against refinement.
#include "fem_test_utilities.h"

#include <catch2/catch.hpp>

#include <deal.II/base/mpi.h>

#include <chrono>
#include <iomanip>
#include <iostream>

using namespace rockfill::fem;
using namespace rockfill::fem::test;

namespace
{
  // Timoshenko cantilever of length L, thickness h (plane strain, 1 m wide),
  // under a uniform load q = p * 1 m:
  //   w = q L^4 / (8 E' I) + q L^2 / (2 κ G A),
  // E' = E/(1-ν²), I = h³/12, A = h, G = E/(2(1+ν)), κ = 5/6.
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
} // namespace

TEST_CASE("benchmark: cantilever error against refinement", "[.benchmark]")
{
  const double L = 1.0, h = 0.05, p = 1e4;
  const double w_beam = cantilever_tip(L, h, p, 200e9, 0.3);
  std::cout << "beam theory tip deflection " << std::setprecision(10) << w_beam
            << " m\n";
  for (const unsigned int degree : {1u, 2u})
    for (unsigned int r = 0; r <= (degree == 1 ? 5u : 4u); ++r)
      {
        const auto     t0 = std::chrono::steady_clock::now();
        ElasticBody<2> body(
          box_parameters(0, 0, h, L, 2, 40, degree, x_max, {}, {}, {y_min}, r),
          MPI_COMM_WORLD);
        body.setup();
        body.add_pressure(x_max, p);
        body.solve();
        const double w = -body.displacement_at(dealii::Point<2>(h / 2, L))[0];
        const double t =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0)
            .count();
        std::cout << "Q" << degree << " r=" << r << " dofs " << body.n_dofs()
                  << " w " << std::setprecision(10) << w << " err "
                  << (w - w_beam) / w_beam << " time " << t << "\n";
      }
}
