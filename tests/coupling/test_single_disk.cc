// A single disk pressed onto an FE wall by a constant force: at rest its
// displacement is the series of the contact and the wall compliance.
#include "coupling_test_utilities.h"

#include <catch2/catch.hpp>

#include <deal.II/base/mpi.h>

#include <iostream>

using namespace rockfill;
using namespace rockfill::coupling;
using namespace rockfill::coupling::test;

namespace
{
  // The floor: 0.11 m long and 0.02 m thick, 11 x 2 cells, contact face
  // y_max, fixed at its base.
  fem::ElasticBodyParameters<2>
  floor_block(const unsigned int degree, const double E)
  {
    return block(
      "floor", 0, -0.02, 0.11, 0, 11, 2, degree, y_max, y_min, E, 0.3);
  }
} // namespace

TEST_CASE("single disk on an FE wall: displacement = F/kn + C F, C the "
          "wall's point compliance",
          "[coupled][single_disk]")
{
  const unsigned int degree = GENERATE(1u, 2u);
  INFO("degree " << degree);
  const double E = 1e8, kn = 1e8, F = 1000.0, r = 0.005;
  // The disk touches the middle of a DEM segment (not a joint): x = 0.055,
  // the middle of the central face segment [0.05, 0.06] (Q1, by symmetry
  // the segment stays level), or x = 0.0525, the middle of the Q2
  // sub-segment [0.05, 0.055] (face coordinate xi = 1/4).
  const double x_c = degree == 1 ? 0.055 : 0.0525;

  // Reference, independent of the coupling: the same body under a unit
  // point force at the contact point. The wall point compliance C is the
  // displacement there of the DEM facet, the linear interpolation of its
  // end nodes (for Q1 the FE displacement at the point itself).
  double C = 0;
  {
    fem::ElasticBody<2> reference(floor_block(degree, E), MPI_COMM_WORLD);
    reference.setup();
    dealii::Tensor<1, 2> unit;
    unit[1] = -1.0;
    reference.add_point_force(dealii::Point<2>(x_c, 0.0), unit);
    reference.solve();
    const double h  = 0.01 / degree; // DEM segment length
    const double xa = x_c - h / 2, xb = x_c + h / 2;
    C = -0.5 * (reference.displacement_at(dealii::Point<2>(xa, 0))[1] +
                reference.displacement_at(dealii::Point<2>(xb, 0))[1]);
    if (degree == 1)
      CHECK(-reference.displacement_at(dealii::Point<2>(x_c, 0))[1] ==
            Approx(C).epsilon(1e-12));
  }
  INFO("wall compliance C = " << C << " m/N, contact 1/kn = " << 1 / kn);
  // the wall is about as compliant as the contact: the test sees both
  REQUIRE(C * kn > 0.2);
  REQUIRE(C * kn < 5.0);

  fem::ElasticBody<2> body(floor_block(degree, E), MPI_COMM_WORLD);
  body.setup();
  dem::Simulation<2> sim;
  sim.particles.add_disk(Vec2(x_c, r), r, 2650); // touching, at rest
  // The disk may not turn: a free disk would roll down the slope of a
  // tilting Q2 sub-segment (friction holds sliding, not rolling).
  sim.particles.inv_inertia[0] = 0.0;
  sim.contact                  = law(kn, kn, 0.5);
  sim.settings.local_damping   = 0.7;
  CouplingParameters cp;
  cp.exchange_interval = 20;
  Coupler coupler(sim, cp);
  FeWall &wall = coupler.add_wall(body, law(kn, kn, 0.5));
  // the constant force, pushing the disk into the wall
  sim.post_force_hooks.push_back(
    [&](dem::Simulation<2> &s) { s.particles.mforce[0].y() -= F; });
  sim.initialise();
  for (int k = 0; k < 20000; ++k)
    sim.step();

  double tilt = 0; // of the segment under the disk, rad
  for (const unsigned int w : wall.wall_indices())
    if (sim.walls[w].a.x() < x_c && x_c < sim.walls[w].b.x())
      tilt = std::atan2(sim.walls[w].b.y() - sim.walls[w].a.y(),
                        sim.walls[w].b.x() - sim.walls[w].a.x());
  const double expected = F / kn + C * F;
  const double measured = r - sim.particles.x[0].y();
  std::cout << "single disk, degree " << degree << ": displacement " << measured
            << " m, F/kn + C F = " << expected << " m (relative difference "
            << measured / expected - 1 << "), C kn = " << C * kn
            << ", segment tilt " << tilt << " rad, "
            << coupler.statistics().n_exchanges << " exchanges\n";
  // Tolerance: Q1 at a symmetric position keeps the segment level, and the
  // series formula is exact: 1e-9 (measured 4e-14). The Q2 sub-segment
  // tilts by theta = 1.6e-4 rad under the load at xi = 1/4: the contact force
  // gains a tangential part F sin(theta) and the contact point shifts,
  // first-order effects in theta outside the series formula: 1e-4
  // (measured 1.8e-5).
  const double tolerance = degree == 1 ? 1e-9 : 1e-4;
  CHECK(measured == Approx(expected).epsilon(tolerance));
  // not the rigid-wall answer F/kn
  CHECK(std::abs(measured - F / kn) > 0.2 * F / kn);
  CHECK(std::abs(sim.particles.x[0].x() - x_c) < tolerance * r);
  // the staggered exchange has converged: U = U~ at the last exchange
  CHECK(coupler.statistics().last_residual_m < 1e-9 * C * F);

  // the wall carries F: nodal loads N_a(xi) F, the segment profile, the
  // support reaction, the force check of every exchange
  const double              xi = degree == 1 ? 0.5 : 0.25;
  const std::vector<double> N  = degree == 1 ?
                                   std::vector<double>{1 - xi, xi} :
                                   std::vector<double>{(1 - xi) * (1 - 2 * xi),
                                                       4 * xi * (1 - xi),
                                                       xi * (2 * xi - 1)};
  const auto                f  = body.contact_face_nodal_loads();
  const auto                X  = body.contact_face_nodes();
  for (unsigned int a = 0; a < X.size(); ++a)
    {
      const double x     = X[a][0];
      double       share = 0;
      for (unsigned int j = 0; j <= degree; ++j)
        if (std::abs(x - (0.05 + 0.01 * j / degree)) < 1e-12)
          share = N[j];
      CHECK(std::abs(f[a][1] + share * F) < 10 * tolerance * F);
    }
  double profile = 0;
  for (const auto &s : wall.segment_loads())
    {
      profile += s.normal_stress_Pa * s.length_m * dem::thickness_2d;
      if (std::abs(s.midpoint[0] - x_c) < 1e-12)
        CHECK(s.normal_stress_Pa ==
              Approx(F / (s.length_m * dem::thickness_2d)).epsilon(tolerance));
    }
  CHECK(profile == Approx(F).epsilon(1e-9));
  const auto balance = coupler.support_balance();
  CHECK(balance.reactions.y() == Approx(F).epsilon(1e-9));
  CHECK(balance.relative_imbalance < 1e-10);
  CHECK(coupler.statistics().max_force_mismatch < 1e-12);
  CHECK(coupler.statistics().n_exchanges == 20000 / 20);
  CHECK(wall.max_deflection() > 0.9 * C * F);
}
