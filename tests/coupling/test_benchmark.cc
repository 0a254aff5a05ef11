// Hidden benchmark ([.benchmark], not run by ctest): the cost of one
// exchange for a wall of realistic size (the 20 000-dof wall of the fem
// benchmark) and of the per-step load recording.
// Run: coupling_tests "[.benchmark]".
#include "coupling_test_utilities.h"

#include <catch2/catch.hpp>

#include <deal.II/base/mpi.h>

#include <chrono>
#include <iostream>

using namespace rockfill;
using namespace rockfill::coupling;
using namespace rockfill::coupling::test;

TEST_CASE("benchmark: exchanges with a 20 000-dof wall", "[.benchmark]")
{
  using Clock = std::chrono::steady_clock;
  for (const unsigned int degree : {1u, 2u})
    {
      // Side wall 50 mm x 1 m on 11 x 220 cells (Q2: 20 286 dofs; Q1 on
      // twice the cells per axis, 22 x 440: 20 286 dofs too), contact face
      // x_max, held at its back face; 100 disks (r = 4 mm) held against it
      // with overlaps of 5 um, sliding slowly along it.
      const unsigned int c = degree == 2 ? 1 : 2;
      auto               p = block(
        "wall", -0.05, 0, 0, 1.0, 11 * c, 220 * c, degree, x_max, x_min, 200e9);
      const auto          t_setup = Clock::now();
      fem::ElasticBody<2> body(p, MPI_COMM_WORLD);
      body.setup();
      const double setup_s =
        std::chrono::duration<double>(Clock::now() - t_setup).count();
      dem::Simulation<2> sim;
      const double       r = 0.004;
      for (unsigned int k = 0; k < 100; ++k)
        {
          const unsigned b =
            sim.particles.add_disk(Vec2(r - 5e-6, 0.005 + 0.0099 * k), r, 2650);
          sim.particles.fix_body(b);
          sim.particles.v[b] = Vec2(0, 1e-3);
        }
      sim.contact = law(1e8, 1e8, 0.5);
      CouplingParameters cp;
      cp.exchange_interval = 50;
      Coupler coupler(sim, cp);
      FeWall &wall = coupler.add_wall(body, law(1e8, 1e8, 0.3));
      sim.initialise();
      // warm-up
      for (unsigned int k = 0; k < 100; ++k)
        sim.step();
      const auto         t0     = Clock::now();
      const double       before = coupler.statistics().total_exchange_time_s;
      const double       solve0 = coupler.statistics().total_fe_solve_time_s;
      const auto         n0     = coupler.statistics().n_exchanges;
      const unsigned int n      = 2000;
      for (unsigned int k = 0; k < n; ++k)
        sim.step();
      const double total =
        std::chrono::duration<double>(Clock::now() - t0).count();
      const auto  &st       = coupler.statistics();
      const double n_ex     = static_cast<double>(st.n_exchanges - n0);
      const double exchange = (st.total_exchange_time_s - before) / n_ex;
      const double solve    = (st.total_fe_solve_time_s - solve0) / n_ex;
      std::cout << "Q" << degree << " wall, " << body.n_dofs() << " dofs, "
                << wall.n_segments() << " segments, " << st.last_wall_contacts
                << " contacts (" << st.last_vertex_contacts
                << " at a joint's start vertex): set-up + "
                   "factorisation "
                << setup_s << " s; per exchange " << exchange * 1e3
                << " ms (FE solve " << solve * 1e3 << " ms); per DEM step "
                << (total - n_ex * exchange) / n * 1e6
                << " us (100 members, recording included)\n";
      CHECK(st.n_exchanges - n0 == n / cp.exchange_interval);
    }
}
