// Energy conservation of the undamped scheme: a dense frictionless box, a
// freely spinning bonded grain.
#include <dem/builders/grain_builder.h>
#include <dem/builders/packing.h>
#include <dem/laws/parallel_bond.h>
#include <dem/solver/simulation.h>

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <random>

using namespace rockfill::dem;

TEST_CASE("no damping, no friction, dense elastic box: energy is conserved",
          "[energy]")
{
  Simulation<2> sim;
  const double  W = 0.1, H = 0.1, rho = 2650.0, kn = 1e6;
  const auto    pack =
    random_packing(240, 0.002, 0.003, Vec<2>(0, 0), Vec<2>(W, H), 7);
  std::mt19937_64                        rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (std::size_t i = 0; i < pack.radii.size(); ++i)
    {
      const unsigned b =
        sim.particles.add_disk(pack.centres[i], pack.radii[i], rho);
      sim.particles.v[b] = Vec<2>(u(rng), u(rng));
      sim.particles.w[b] = 100.0 * u(rng);
    }
  const Vec<2> corners[4] = {{0, 0}, {W, 0}, {W, H}, {0, H}};
  for (int k = 0; k < 4; ++k)
    {
      Wall<2> w;
      w.a  = corners[k];
      w.b  = corners[(k + 1) % 4];
      w.kn = kn;
      w.ks = kn;
      sim.walls.push_back(w);
    }
  sim.contact.linear().kn       = kn;
  sim.contact.linear().ks       = kn;
  sim.contact.linear().friction = 0.0;
  // The leapfrog's energy error per collision is O((w dt)^2) and, with the
  // contact switching on between steps, does not cancel: measured on this
  // box, +7 % over 1e5 steps at the default safety factor 0.8 (a collision
  // of the lightest pair resolved by ~8 steps), 0.1 % at 0.25.
  sim.settings.safety_factor = 0.25;
  sim.initialise();

  sim.request_diagnostics();
  sim.step();
  const double E0 = sim.diagnostics().total_energy();
  REQUIRE(E0 > 0.0);
  double        worst    = 0.0;
  unsigned long contacts = 0;
  for (int k = 1; k < 100000; ++k)
    {
      const bool d = k % 100 == 0;
      if (d)
        sim.request_diagnostics();
      sim.step();
      if (d)
        {
          worst =
            std::max(worst,
                     std::abs(sim.diagnostics().total_energy() / E0 - 1.0));
          contacts += sim.diagnostics().n_contacts;
        }
    }
  INFO("largest relative energy deviation " << worst << ", time step "
                                            << sim.time_step() << " s");
  CHECK(contacts > 1000); // it is a dense box: contacts all the time
  CHECK(worst < 0.005);
}

TEST_CASE("a free bonded grain spinning undamped keeps its energy and its "
          "bonds' centripetal loads",
          "[energy][bond]")
{
  // A 38 mm grain of the paper (10 clumps, 33 stiff bonds), no gravity, no
  // damping, turned as a rigid body at w0 = 5 rad/s about its centre of
  // mass. Hand derivation: the motion stays a rigid rotation, the kinetic
  // energy stays (1/2) I_G w0^2 and the bonds carry only the centripetal
  // loads (sum of the clumps' m w0^2 r, below 1 N here), so the elastic
  // energy stays below 1e-9 of the kinetic one. Before the exact normal
  // increment and the mid-step member velocity (docs/physics.md §2, §3)
  // the bond loads grew linearly with time: after 2e5 steps the summed
  // normal force was 1.4 kN, the shear 490 N and the bond energy 1.3e-3 of
  // the kinetic one (docs/measurements/2026-12-18-bond-energy.md).
  const auto     g = build_grain(0.019, GrainParameters{}, 3);
  Simulation<2>  sim;
  BondProperties bp;
  bp.kn = bp.ks =
    per_area_stiffness(2e10, BondSection2D::of_radius(0.5 * 0.2 * 0.019));
  bp.tensile_strength = bp.shear_strength = 1e12;
  bp.radius_multiplier                    = 0.5;
  add_grain(sim, g, Vec<2>(0.0, 0.0), 0.0, 2052.0, bp, 0);
  sim.contact.linear().kn    = 2e10;
  sim.settings.gravity       = Vec<2>(0.0, 0.0);
  sim.settings.local_damping = 0.0;
  const double w0            = 5.0;
  double       M             = 0.0;
  Vec<2>       c             = Vec<2>::Zero();
  for (unsigned b = 0; b < sim.particles.n_bodies(); ++b)
    {
      M += sim.particles.mass[b];
      c += sim.particles.mass[b] * sim.particles.x[b];
    }
  c /= M;
  double I_G = 0.0;
  for (unsigned b = 0; b < sim.particles.n_bodies(); ++b)
    {
      const Vec<2> r     = sim.particles.x[b] - c;
      sim.particles.v[b] = Vec<2>(-w0 * r.y(), w0 * r.x());
      sim.particles.w[b] = w0;
      I_G += sim.particles.mass[b] * r.squaredNorm() + sim.particles.inertia[b];
    }
  sim.initialise();
  const double K0            = 0.5 * I_G * w0 * w0;
  double       worst_elastic = 0.0, worst_kinetic = 0.0;
  for (int k = 0; k < 200000; ++k)
    {
      const bool d = k % 1000 == 0;
      if (d)
        sim.request_diagnostics();
      sim.step();
      if (d)
        {
          const auto &q = sim.diagnostics();
          worst_elastic = std::max(worst_elastic, q.elastic_energy / K0);
          worst_kinetic =
            std::max(worst_kinetic, std::abs(q.kinetic_energy / K0 - 1.0));
        }
    }
  CHECK(sim.bonds()->n_broken() == 0);
  CHECK(worst_elastic < 1e-9);
  CHECK(worst_kinetic < 1e-6);
}
