// A packed specimen settling under gravity in a box of FE walls (Q1 and Q2):
// at every exchange the FE load equals the DEM force on the facets to
// round-off; at rest the support reactions carry the specimen's weight.
#include "coupling_test_utilities.h"

#include <dem/builders/packing.h>

#include <catch2/catch.hpp>

#include <deal.II/base/mpi.h>

#include <iostream>

using namespace rockfill;
using namespace rockfill::coupling;
using namespace rockfill::coupling::test;

TEST_CASE("packed specimen in FE walls: DEM force == FE load at every "
          "exchange (1e-12), reactions carry the weight at rest",
          "[coupled][conservation]")
{
  const double W = 0.1, H = 0.16, E = 1e10, kn = 1e7, rho = 2650, g = 9.81;
  // base (Q2, 10 x 1 cells), left (Q1, 1 x 16), right (Q2, 1 x 8); the
  // walls reach above the specimen, which settles from a loose packing
  std::vector<std::unique_ptr<fem::ElasticBody<2>>> bodies;
  bodies.push_back(std::make_unique<fem::ElasticBody<2>>(
    block("base", 0, -0.02, W, 0, 10, 1, 2, y_max, y_min, E), MPI_COMM_WORLD));
  bodies.push_back(std::make_unique<fem::ElasticBody<2>>(
    block("left", -0.02, 0, 0, H, 1, 16, 1, x_max, x_min, E), MPI_COMM_WORLD));
  bodies.push_back(std::make_unique<fem::ElasticBody<2>>(
    block("right", W, 0, W + 0.02, H, 1, 8, 2, x_min, x_max, E),
    MPI_COMM_WORLD));
  for (auto &b : bodies)
    b->setup();

  dem::Simulation<2> sim;
  const auto         pack =
    dem::random_packing(250, 0.002, 0.003, Vec2(0.0, 0.0), Vec2(W, 0.15), 7);
  double weight = 0;
  for (std::size_t i = 0; i < pack.radii.size(); ++i)
    {
      const unsigned b =
        sim.particles.add_disk(pack.centres[i], pack.radii[i], rho);
      weight += sim.particles.mass[b] * g;
    }
  sim.contact                = law(kn, kn, 0.5);
  sim.settings.gravity       = Vec2(0.0, -g);
  sim.settings.local_damping = 0.7;

  CouplingParameters cp;
  cp.exchange_interval = 10;
  Coupler coupler(sim, cp);
  for (auto &b : bodies)
    coupler.add_wall(*b, law(kn, kn, 0.3));

  // The test's own sums of the segments' forces over each interval
  // (a wall hook, as the coupler's, and after it), compared with the FE
  // load totals at every exchange.
  std::vector<Vec2> sums(bodies.size(), Vec2::Zero());
  unsigned int      steps = 0;
  unsigned long     seen  = 0;
  double            worst = 0, worst_abs = 0;
  sim.wall_hooks.push_back([&](dem::Simulation<2> &s) {
    for (unsigned int i = 0; i < coupler.n_walls(); ++i)
      for (const unsigned int w : coupler.wall(i).wall_indices())
        sums[i] += s.walls[w].force;
    ++steps;
    if (coupler.statistics().n_exchanges == seen)
      return;
    seen = coupler.statistics().n_exchanges;
    for (unsigned int i = 0; i < coupler.n_walls(); ++i)
      {
        const auto   F         = coupler.wall(i).body().total_applied_load();
        const Vec2   dem_total = sums[i] / steps;
        const double diff      = (Vec2(F[0], F[1]) - dem_total).norm();
        worst_abs              = std::max(worst_abs, diff);
        if (dem_total.norm() > 1e-3 * weight)
          worst = std::max(worst, diff / dem_total.norm());
        sums[i].setZero();
      }
    steps = 0;
  });

  sim.initialise();
  double ratio = 1;
  // the packing comes to rest (ratio 1e-4) after 137 000 steps in the
  // -march=native Release build; a build without FMA contractions follows
  // another trajectory (ratio 3.2e-3 after 150 000 steps in the sanitizer
  // build): a budget of 400 000 steps, which a settled run never uses
  while (sim.n_steps() < 400000)
    {
      for (int k = 0; k < 499; ++k)
        sim.step();
      sim.request_diagnostics();
      sim.step();
      ratio = sim.diagnostics().unbalanced_ratio;
      if (sim.n_steps() > 10000 && ratio < 1e-4)
        break;
    }
  // finish on an exchange, with the interval's loads at rest
  while (sim.n_steps() % cp.exchange_interval != 0)
    sim.step();

  const auto &st      = coupler.statistics();
  const auto  balance = coupler.support_balance();
  std::cout << "packed specimen: " << sim.n_steps() << " steps, "
            << st.n_exchanges << " exchanges, unbalanced ratio " << ratio
            << "; DEM vs FE load: largest relative difference " << worst
            << " (coupler's own check " << st.max_force_mismatch
            << "); sum of reactions (" << balance.reactions.x() << ", "
            << balance.reactions.y() << ") N against the weight " << weight
            << " N; body imbalance " << balance.relative_imbalance
            << "; wall contacts " << st.last_wall_contacts << " of which "
            << st.last_vertex_contacts << " at a joint's start vertex"
            << "; FE solve time " << st.total_fe_solve_time_s << " s of "
            << st.total_exchange_time_s << " s in exchanges\n";
  REQUIRE(ratio < 1e-4);
  CHECK(seen == st.n_exchanges);
  CHECK(st.n_exchanges == sim.n_steps() / cp.exchange_interval);
  CHECK(worst < 1e-12);
  CHECK(st.max_force_mismatch < 1e-12);
  // Every wall carried load; at rest the reactions carry the weight
  // (tolerance 1e-3: the residual unbalanced force of the packing).
  for (unsigned int i = 0; i < coupler.n_walls(); ++i)
    CHECK(coupler.wall(i).mean_compressive_force() > 0.01 * weight);
  CHECK(balance.reactions.y() == Approx(weight).epsilon(1e-3));
  CHECK(std::abs(balance.reactions.x()) < 1e-3 * weight);
  CHECK(balance.relative_imbalance < 1e-10);
}
