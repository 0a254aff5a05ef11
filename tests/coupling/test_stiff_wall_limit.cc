// Stiff-wall limit: a hexagonal packing loaded by a servo platen to a few
// stress stages; with FE walls of growing modulus the stage-end strains
// converge to those of rigid walls.
#include "coupling_test_utilities.h"

#include <catch2/catch.hpp>

#include <deal.II/base/mpi.h>

#include <iostream>

using namespace rockfill;
using namespace rockfill::coupling;
using namespace rockfill::coupling::test;

namespace
{
  // Hexagonal packing of 95 disks (r = 5 mm, 10 rows, 10 / 9 per row) in a
  // 0.1 m wide box, unbonded and frictionless: a unique elastic equilibrium
  // per stress. No gravity: the platen's stress alone loads it.
  constexpr double          r = 0.005, W = 0.1, kn = 1e8, rho = 2650;
  constexpr unsigned int    n_rows = 9;
  const double              H0     = 2 * r + (n_rows - 1) * std::sqrt(3.0) * r;
  const std::vector<double> stages = {1e5, 3e5, 1e5}; // Pa

  void
  add_specimen(dem::Simulation<2> &sim)
  {
    for (const auto &c : hexagonal_packing(r, 10, n_rows))
      sim.particles.add_disk(c, r, rho);
    sim.contact                = law(kn, kn, 0.0);
    sim.settings.local_damping = 0.7;
  }

  // Steps until the platen stress is within 1e-6 of the target and the
  // packing at rest (unbalanced ratio < 1e-6); returns the steps taken.
  template <typename Stress>
  unsigned long
  run_stage(dem::Simulation<2> &sim, const double target, Stress &&stress)
  {
    const unsigned long start = sim.n_steps();
    for (;;)
      {
        for (int k = 0; k < 199; ++k)
          sim.step();
        sim.request_diagnostics();
        sim.step();
        if (std::abs(stress() / target - 1) < 1e-6 &&
            sim.diagnostics().unbalanced_ratio < 1e-6)
          return sim.n_steps() - start;
        if (sim.n_steps() - start > 400000)
          FAIL("stage " << target << " Pa did not reach equilibrium");
      }
  }

  // Stage-end axial strains with rigid DEM walls: the platen's
  // displacement over the initial height.
  std::vector<double>
  rigid_strains()
  {
    dem::Simulation<2> sim;
    add_specimen(sim);
    const auto   c  = law(kn, kn, 0.0);
    const double Hs = 0.12;
    sim.walls.push_back(rigid_wall("base", Vec2(0, 0), Vec2(W, 0), c));
    sim.walls.push_back(rigid_wall("right", Vec2(W, 0), Vec2(W, Hs), c));
    sim.walls.push_back(rigid_wall("top", Vec2(W, H0), Vec2(0, H0), c));
    sim.walls.push_back(rigid_wall("left", Vec2(0, Hs), Vec2(0, 0), c));
    dem::Wall<2> &top = sim.walls[2];
    top.motion        = dem::WallMotion::servo;
    top.gain_factor   = 0.5;
    top.max_speed     = 0.05;
    sim.initialise();
    std::vector<double> strains;
    for (const double s : stages)
      {
        sim.walls[2].target_stress = s;
        run_stage(sim, s, [&] { return sim.walls[2].stress(); });
        strains.push_back(-sim.walls[2].displacement.y() / H0);
      }
    return strains;
  }

  // The same with four FE walls of modulus E (steel's nu), held at their
  // back faces (left Q1, right Q2, base Q2, platen Q1), the platen on a
  // servo of its rigid translation; the strain is the platen's back-face
  // displacement over the initial height.
  std::vector<double>
  coupled_strains(const double E, const unsigned int interval)
  {
    // Meshes with no face node within 1.6 mm of a wall contact (the
    // members touch at y = r + 2 sqrt(3) r j on the sides, x = r + 2 r i on
    // base and platen; side nodes every 12 mm, base and platen nodes every
    // 10 mm): a member that touches a segment near the start vertex of the
    // next one is also touched by that vertex (a second contact, see the
    // report on dem::Wall<2> joints), which a regular packing would hit
    // at every joint.
    const double        t = 0.02, Hs = 0.12;
    fem::ElasticBody<2> left(
      block("left", -t, 0, 0, Hs, 1, 10, 1, x_max, x_min, E), MPI_COMM_WORLD);
    fem::ElasticBody<2> right(
      block("right", W, 0, W + t, Hs, 1, 5, 2, x_min, x_max, E),
      MPI_COMM_WORLD);
    fem::ElasticBody<2> base(
      block("base", 0, -t, W, 0, 5, 1, 2, y_max, y_min, E), MPI_COMM_WORLD);
    fem::ElasticBody<2> platen(
      block("platen", 0, H0, W, H0 + t, 10, 2, 1, y_min, y_max, E),
      MPI_COMM_WORLD);
    for (auto *b : {&left, &right, &base, &platen})
      b->setup();
    dem::Simulation<2> sim;
    add_specimen(sim);
    CouplingParameters cp;
    cp.exchange_interval = interval;
    Coupler    coupler(sim, cp);
    const auto c = law(kn, kn, 0.0);
    coupler.add_wall(left, c);
    coupler.add_wall(right, c);
    coupler.add_wall(base, c);
    FeWall &top             = coupler.add_wall(platen, c);
    top.servo().enabled     = true;
    top.servo().gain_factor = 0.5;
    top.servo().max_speed   = 0.05;
    sim.initialise();
    std::vector<double> strains;
    for (const double s : stages)
      {
        top.servo().target_stress_Pa = s;
        run_stage(sim, s, [&] {
          return top.compressive_force() /
                 (top.face_length() * dem::thickness_2d);
        });
        strains.push_back(-top.rigid_displacement().y() / H0);
      }
    std::cout << "  E = " << E << " Pa: " << sim.n_steps() << " steps, "
              << coupler.statistics().n_exchanges << " exchanges, "
              << coupler.statistics().total_exchange_time_s
              << " s in exchanges, platen deflection " << top.max_deflection()
              << " m\n";
    return strains;
  }
} // namespace

TEST_CASE("stiff-wall limit: hexagonal packing, coupled strains converge "
          "to the rigid-wall ones as E grows (1 % at E = 2e13 Pa)",
          "[coupled][stiff_limit]")
{
  const std::vector<double> rigid = rigid_strains();
  std::cout << "stiff-wall limit: rigid-wall stage-end strains";
  for (const double e : rigid)
    std::cout << " " << e;
  std::cout << "\n";
  for (const double e : rigid)
    REQUIRE(e > 1e-4); // the specimen did compress

  const std::vector<double> moduli = {2e9, 2e11, 2e13};
  std::vector<double>       error; // largest relative strain difference
  for (const double E : moduli)
    {
      const auto coupled = coupled_strains(E, 10);
      double     d       = 0;
      for (std::size_t s = 0; s < stages.size(); ++s)
        d = std::max(d, std::abs(coupled[s] / rigid[s] - 1));
      error.push_back(d);
      std::cout << "  E = " << E << " Pa: largest relative strain "
                << "difference " << d << "\n";
    }
  // the limit check: within 1 % at E = 2e13 Pa
  CHECK(error.back() < 0.01);
  // and the difference falls with E: the wall compliance adds a strain
  // ~ 1/E, so a hundredfold E should cut it by far more than tenfold
  CHECK(error[1] < 0.1 * error[0]);
  CHECK(error[2] < 0.1 * error[1]);
  CHECK(error[0] > 1e-3); // at 2 GPa the walls matter
}
