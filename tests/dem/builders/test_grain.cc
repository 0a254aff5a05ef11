// Grain builder: hexagonal members, clump partition, bonds; a grain at rest
// under gravity; fragments and PSD.
#include <dem/builders/fragments.h>
#include <dem/builders/grain_builder.h>

#include <catch2/catch.hpp>

#include <chrono>
#include <cmath>
#include <functional>
#include <iostream>
#include <set>

using namespace rockfill::dem;

TEST_CASE("hexagonal packing in a circle: counts for R/r", "[grain]")
{
  // docs/physics.md §5, centre at a lattice node
  const std::pair<double, unsigned> table[] = {
    {3, 7}, {5, 19}, {7, 37}, {10, 73}, {20, 313}, {50, 2173}};
  for (const auto &[ratio, n] : table)
    {
      const auto x = hexagonal_packing_in_circle(ratio, 1.0);
      INFO("R/r = " << ratio);
      CHECK(x.size() == n);
      for (const auto &c : x)
        CHECK(c.norm() <= ratio - 1.0 + 1e-9);
    }
}

TEST_CASE("grain builder: members, clumps and bonds of the paper's grain",
          "[grain]")
{
  GrainParameters p; // member ratio 0.2, clumps 10.0 +- 0.2 mm
  for (const double D : {0.0191, 0.025, 0.030, 0.0381})
    {
      INFO("D = " << D);
      const double R = 0.5 * D, r = 0.2 * R;
      const auto   g = build_grain(R, p, 12345);
      REQUIRE(g.centres.size() == 19); // R/r = 5
      REQUIRE(g.clump_sizes.size() == g.n_clumps);
      // equal members: each clump is 2 r sqrt(n), with n at most the count
      // n* nearest to the target, and most clumps reach n*
      unsigned n_star = 1;
      while (std::abs(2 * r * std::sqrt(n_star + 1.0) - p.clump_size) <
             std::abs(2 * r * std::sqrt(1.0 * n_star) - p.clump_size))
        ++n_star;
      std::vector<unsigned> count(g.n_clumps, 0);
      for (const unsigned c : g.clump_of)
        ++count[c];
      unsigned at_target = 0;
      for (unsigned c = 0; c < g.n_clumps; ++c)
        {
          CHECK(g.clump_sizes[c] == Approx(2 * r * std::sqrt(count[c])));
          CHECK(count[c] <= n_star);
          at_target += count[c] == n_star;
        }
      CHECK(at_target >= g.n_clumps / 2);
      // members of a clump are connected through touching members
      for (unsigned c = 0; c < g.n_clumps; ++c)
        {
          std::vector<unsigned> m;
          for (unsigned i = 0; i < g.centres.size(); ++i)
            if (g.clump_of[i] == c)
              m.push_back(i);
          std::set<unsigned>    reached{m[0]};
          std::vector<unsigned> stack{m[0]};
          while (!stack.empty())
            {
              const unsigned i = stack.back();
              stack.pop_back();
              for (const unsigned j : m)
                if (!reached.count(j) &&
                    (g.centres[i] - g.centres[j]).norm() < 2 * r * (1 + 1e-9))
                  {
                    reached.insert(j);
                    stack.push_back(j);
                  }
            }
          CHECK(reached.size() == m.size());
        }
      // every bond: touching members of different clumps; and every such
      // touching pair has a bond
      std::set<std::pair<unsigned, unsigned>> bonded(g.bonds.begin(),
                                                     g.bonds.end());
      CHECK(bonded.size() == g.bonds.size());
      for (const auto &[i, j] : g.bonds)
        {
          CHECK(g.clump_of[i] != g.clump_of[j]);
          CHECK((g.centres[i] - g.centres[j]).norm() == Approx(2 * r));
        }
      for (unsigned i = 0; i < 19; ++i)
        for (unsigned j = i + 1; j < 19; ++j)
          if ((g.centres[i] - g.centres[j]).norm() < 2 * r * (1 + 1e-9) &&
              g.clump_of[i] != g.clump_of[j])
            CHECK(bonded.count({i, j}) == 1);
    }
}

TEST_CASE("grain builder: same seed, same grain, other seed, other grain",
          "[grain]")
{
  GrainParameters p;
  const auto      a = build_grain(0.0125, p, 7);
  const auto      b = build_grain(0.0125, p, 7);
  CHECK(a.clump_of == b.clump_of);
  CHECK(a.bonds == b.bonds);
  CHECK(a.centres == b.centres);
  bool differs = false;
  for (std::uint64_t s = 8; s < 20 && !differs; ++s)
    differs = build_grain(0.0125, p, s).clump_of != a.clump_of;
  CHECK(differs);
}

TEST_CASE("a grain added to a model: bodies, masses and bonds", "[grain]")
{
  GrainParameters p;
  const auto      g = build_grain(0.015, p, 3);
  Simulation<2>   sim;
  BondProperties  bp;
  bp.kn                = 1e10;
  bp.ks                = 1e10;
  bp.tensile_strength  = 1e6;
  bp.shear_strength    = 1e6;
  bp.radius_multiplier = 0.5;
  const auto rec = add_grain(sim, g, Vec<2>(0.1, 0.2), 0.3, 2052.0, bp, 0);
  CHECK(rec.n_bodies == g.n_clumps);
  CHECK(sim.particles.n_members() == 19);
  CHECK(rec.n_bonds == g.bonds.size());
  double mass = 0.0;
  for (unsigned b = 0; b < sim.particles.n_bodies(); ++b)
    mass += sim.particles.mass[b];
  const double r = 0.2 * 0.015;
  CHECK(mass == Approx(19 * 2052.0 * M_PI * r * r * thickness_2d));
  // the bonds join members of different bodies that touch
  const auto &bonds = *sim.bonds();
  for (unsigned k = 0; k < bonds.size(); ++k)
    {
      CHECK(sim.particles.body[bonds.a[k]] != sim.particles.body[bonds.b[k]]);
      CHECK(
        (sim.particles.mx[bonds.a[k]] - sim.particles.mx[bonds.b[k]]).norm() ==
        Approx(2 * r));
      CHECK(bonds.section[k].radius == Approx(0.5 * r));
    }
}

namespace
{
  /// A 30 mm grain of the paper resting on a floor under gravity.
  Simulation<2>
  grain_on_floor(const GrainBlueprint &g, const double strength)
  {
    Simulation<2>  sim;
    BondProperties bp;
    const double   R_bar = 0.5 * 0.2 * 0.015;
    bp.kn = bp.ks = per_area_stiffness(0.95e8, BondSection2D::of_radius(R_bar));
    bp.tensile_strength  = strength;
    bp.shear_strength    = strength;
    bp.radius_multiplier = 0.5;
    // the lowest member just touches the floor
    add_grain(sim, g, Vec<2>(0.0, 0.0), 0.0, 2052.0, bp, 0);
    double y_min = 1e9;
    for (unsigned m = 0; m < sim.particles.n_members(); ++m)
      y_min =
        std::min(y_min, sim.particles.mx[m].y() - sim.particles.radius[m]);
    for (unsigned b = 0; b < sim.particles.n_bodies(); ++b)
      sim.particles.x[b].y() -= y_min;
    Wall<2> floor;
    floor.a  = Vec<2>(-0.1, 0.0);
    floor.b  = Vec<2>(0.1, 0.0);
    floor.kn = floor.ks = 2e10;
    floor.friction      = 0.5;
    sim.walls.push_back(floor);
    sim.contact.linear().kn = sim.contact.linear().ks = 2e10;
    sim.contact.linear().friction                     = 0.5;
    sim.settings.gravity                              = Vec<2>(0.0, -9.81);
    sim.settings.local_damping                        = 0.7;
    return sim;
  }
} // namespace

TEST_CASE("a bonded grain at rest under gravity on a wall breaks no bond",
          "[grain]")
{
  // bond strength 0.1 MPa; the grain's weight (14 N) over one bond's area
  // (3e-3 m^2) is 5 kPa, so a bond stress above 20 % of the strength can
  // only come from spurious bond loads
  const auto g   = build_grain(0.015, GrainParameters{}, 99);
  auto       sim = grain_on_floor(g, 1e5);
  sim.initialise();
  double worst = 0.0;
  for (int k = 0; k < 100000; ++k)
    {
      if (k % 100 == 0)
        sim.request_diagnostics();
      sim.step();
      if (k % 100 == 0)
        worst = std::max(worst, sim.diagnostics().max_bond_stress_ratio);
    }
  CHECK(sim.bonds()->n_broken() == 0);
  CHECK(worst < 0.2);
  // at rest: the floor carries the weight
  sim.request_diagnostics();
  sim.step();
  double weight = 0.0;
  for (unsigned b = 0; b < sim.particles.n_bodies(); ++b)
    weight += sim.particles.mass[b] * 9.81;
  CHECK(sim.walls[0].normal_force() == Approx(weight).epsilon(1e-3));
}

TEST_CASE("fragments: cutting the bonds along a line splits a grain in two",
          "[grain][fragments]")
{
  // every member its own clump (clump size below one member)
  GrainParameters p;
  p.clump_size      = 0.001;
  p.clump_tolerance = 0.0;
  const double R = 0.015, r = 0.2 * R;
  const auto   g = build_grain(R, p, 1);
  REQUIRE(g.n_clumps == 19);
  Simulation<2>  sim;
  BondProperties bp;
  bp.kn = bp.ks       = 1e10;
  bp.tensile_strength = bp.shear_strength = 1e6;
  bp.radius_multiplier                    = 0.5;
  add_grain(sim, g, Vec<2>(0.0, 0.0), 0.0, 2000.0, bp, 4);
  FragmentTracker tracker(sim.particles,
                          sim.bonds(),
                          std::vector<unsigned>(sim.particles.n_bodies(), 4));
  CHECK(tracker.n_fragments() == 1);

  // cut between the lattice rows y = 0 and y = sqrt(3) r
  const double cut   = 0.5 * std::sqrt(3.0) * r;
  auto        &bonds = *sim.bonds();
  unsigned     above = 0;
  for (unsigned m = 0; m < sim.particles.n_members(); ++m)
    above += sim.particles.mx[m].y() > cut;
  for (unsigned k = 0; k < bonds.size(); ++k)
    if ((sim.particles.mx[bonds.a[k]].y() > cut) !=
        (sim.particles.mx[bonds.b[k]].y() > cut))
      bonds.state[k] = BondState::tension;
  tracker.update(sim.bonds(), 77);
  REQUIRE(tracker.n_fragments() == 2);
  const auto   f  = tracker.fragments(sim.particles);
  const double mm = 2000.0 * M_PI * r * r * thickness_2d;
  REQUIRE(above == 7); // rows j = 1, 2 of the 19-member lattice: 4 + 3
  std::multiset<double> masses{f[0].mass, f[1].mass};
  CHECK(*masses.begin() == Approx(7 * mm));
  CHECK(*masses.rbegin() == Approx(12 * mm));
  for (const auto &fr : f)
    {
      CHECK(fr.grain == 4);
      CHECK(fr.appeared_at_step == 77);
      CHECK(fr.equivalent_diameter ==
            Approx(2 * r * std::sqrt(fr.bodies.size())));
    }
  // PSD: the smaller fragment's mass fraction passes at its size
  const auto psd = particle_size_distribution(f);
  REQUIRE(psd.size() == 2);
  CHECK(psd[0].fraction_passing == Approx(7.0 / 19.0));
  CHECK(psd[1].fraction_passing == Approx(1.0));
  // nothing breaks, nothing changes: the fragments keep their step
  tracker.update(sim.bonds(), 99);
  for (const auto &fr : tracker.fragments(sim.particles))
    CHECK(fr.appeared_at_step == 77);
}

TEST_CASE("minimum Feret width of disks", "[fragments]")
{
  CHECK(min_feret_width({Vec<2>(1, 2)}, {0.5}) == Approx(1.0));
  // two touching disks: as wide as one, across their axis
  CHECK(min_feret_width({Vec<2>(0, 0), Vec<2>(0.2, 0.2)},
                        {0.1 * std::sqrt(2.0), 0.1 * std::sqrt(2.0)}) ==
        Approx(0.2 * std::sqrt(2.0)).epsilon(1e-4));
  // a 3x1 row of unit disks: width 2 (across), not 6
  CHECK(min_feret_width({Vec<2>(0, 0), Vec<2>(2, 0), Vec<2>(4, 0)},
                        {1, 1, 1}) == Approx(2.0));
}

TEST_CASE("benchmark: one step of a 30 mm grain", "[.benchmark]")
{
  const auto g   = build_grain(0.015, GrainParameters{}, 99);
  auto       sim = grain_on_floor(g, 1e5);
  sim.initialise();
  for (int k = 0; k < 1000; ++k)
    sim.step();
  const int  n  = 200000;
  const auto t0 = std::chrono::steady_clock::now();
  for (int k = 0; k < n; ++k)
    sim.step();
  const double s =
    std::chrono::duration<double>(std::chrono::steady_clock::now() - t0)
      .count();
  std::cout << "30 mm grain: members " << sim.particles.n_members()
            << ", clumps " << sim.particles.n_bodies() << ", bonds "
            << sim.bonds()->size() << ", clumps outside 10.0 +- 0.2 mm: "
            << g.n_clumps_outside(GrainParameters{}) << ", time per step "
            << s / n * 1e9 << " ns\n";
  CHECK(s > 0.0);
}
