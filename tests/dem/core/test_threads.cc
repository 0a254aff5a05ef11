// Threads (dem/core/parallel.h, dem/core/thread_loads.h): for a fixed thread
// count a run is bitwise reproducible; runs at 1 and 2 threads agree to
// round-off; the neighbour lists (built in fixed chunks) do not depend on the
// threads. The model is large enough (> parallel_threshold members) for the
// force passes (member pairs, bonds) to split over the threads.
#include <dem/builders/grain_builder.h>
#include <dem/builders/packing.h>
#include <dem/core/parallel.h>
#include <dem/solver/simulation.h>

#include <catch2/catch.hpp>

#include <tests/dem/servo_box.h>

#include <algorithm>
#include <cmath>
#include <random>

using namespace rockfill::dem;

namespace
{
  /// 2700 frictional, damped disks on a square grid of 4 mm, with radii
  /// from 2.0 to 2.1 mm (every disk starts compressed against its four
  /// neighbours), and a row of 16 crushable grains (19 members each, 3004
  /// members in all) above them, in a box whose top wall is a servo at
  /// 100 kPa: contacts, bonds (some break), walls and the servo all act.
  Simulation<2>
  make_model()
  {
    Simulation<2>                          sim;
    std::mt19937                           rng(21);
    std::uniform_real_distribution<double> radius(0.0020, 0.0021);
    for (int row = 0; row < 45; ++row)
      for (int col = 0; col < 60; ++col)
        sim.particles.add_disk(Vec<2>(0.002 + 0.004 * col, 0.002 + 0.004 * row),
                               radius(rng),
                               2650.0);
    GrainParameters gp;
    gp.member_ratio = 0.2;
    gp.clump_size   = 0.004;
    BondProperties bond;
    bond.kn = bond.ks      = 1e11;
    bond.tensile_strength  = 3e5;
    bond.shear_strength    = 3e5;
    bond.radius_multiplier = 0.5;
    for (int g = 0; g < 16; ++g)
      add_grain(sim,
                build_grain(0.006, gp, 5 + g),
                Vec<2>(0.0075 + 0.0148 * g, 0.188),
                0.3 * g,
                2650.0,
                bond,
                g);
    test::add_servo_box(sim, 0.24, 0.196, 1e5, 2.0);
    sim.initialise();
    return sim;
  }

  struct Run
  {
    std::vector<Vec<2>>   x;
    std::vector<double>   q;
    double                wall_force;
    unsigned long         broken;
    unsigned              pairs;
    std::vector<unsigned> partner;
    double                kinetic_energy;
  };

  /// `prefix` steps at one thread, then `steps` at `threads`
  Run
  run(const int threads, const unsigned steps, const unsigned prefix = 0)
  {
    set_n_threads(1);
    Simulation<2> sim = make_model();
    for (unsigned s = 0; s < prefix; ++s)
      sim.step();
    set_n_threads(threads);
    for (unsigned s = 0; s < steps; ++s)
      {
        if (s + 1 == steps)
          sim.request_diagnostics();
        sim.step();
      }
    set_n_threads(1);
    return {sim.particles.x,
            sim.particles.q,
            sim.walls[2].force.y(),
            sim.bonds()->n_broken(),
            sim.neighbors().n_pairs(),
            sim.neighbors().partner,
            sim.diagnostics().kinetic_energy};
  }
} // namespace

TEST_CASE("threads: bitwise reproducible at a fixed thread count", "[threads]")
{
  // 3000 steps of falling, colliding disks and grains whose bonds break
  const unsigned steps = 3000;
  const Run      a = run(2, steps), b = run(2, steps);
  REQUIRE(a.x.size() > parallel_threshold / 19); // bodies
  REQUIRE(a.broken > 0);
  CHECK(a.x == b.x); // every position, bit for bit
  CHECK(a.q == b.q);
  CHECK(a.wall_force == b.wall_force);
  CHECK(a.kinetic_energy == b.kinetic_energy);
  CHECK(a.broken == b.broken);
  // neighbour lists are built in fixed chunks: identical lists
  CHECK(a.partner == b.partner);
}

TEST_CASE("threads: 1 and 2 threads agree to round-off", "[threads]")
{
  // The same terms summed in another order (dem/core/thread_loads.h): the
  // results differ by round-off, which a granular system amplifies; over 300
  // steps (after 500 common ones) the largest position difference must
  // stay below 1e-12 m (5e-10 of the smallest radius; a double near 0.2 m
  // resolves 2.8e-17 m), and it must not be zero: the order did change.
  // (Over 3000 steps of this violent run the two diverge: a bond breaks
  // one step earlier and the histories part; that is chaos, not a bug.)
  const unsigned steps = 300;
  const Run      a1 = run(1, steps, 500), a2 = run(2, steps, 500);
  REQUIRE(a1.x.size() == a2.x.size());
  double dmax = 0.0;
  for (std::size_t b = 0; b < a1.x.size(); ++b)
    dmax = std::max(dmax, (a1.x[b] - a2.x[b]).norm());
  INFO("largest position difference 1 vs 2 threads: " << dmax << " m");
  CHECK(dmax < 1e-12);
  CHECK(dmax > 0.0);
  CHECK(a1.broken == a2.broken);
  CHECK(a1.partner == a2.partner);
  CHECK(std::abs(a1.wall_force - a2.wall_force) <=
        1e-9 * std::abs(a1.wall_force) + 1e-12);
  CHECK(std::abs(a1.kinetic_energy - a2.kinetic_energy) <=
        1e-9 * std::abs(a1.kinetic_energy));
}

TEST_CASE("threads: owner-computes accumulation of member loads by hand",
          "[threads]")
{
  // bodies: a clump of 4 members, then 6 single disks (10 members); two
  // owners: the first body whose first member reaches 10 / 2 = 5 members
  // is body 2 (members 5..9), so thread 0 owns bodies 0-1 (members 0-4)
  Particles<2> p;
  p.add_body({Vec<2>(0, 0), Vec<2>(1, 0), Vec<2>(0, 1), Vec<2>(1, 1)},
             {0.5, 0.5, 0.5, 0.5},
             1000.0);
  for (int k = 0; k < 6; ++k)
    p.add_disk(Vec<2>(3.0 + k, 0), 0.5, 1000.0);
  p.mforce.assign(p.n_members(), Vec<2>(9, 9)); // garbage from a last step
  p.mtorque.assign(p.n_members(), 9.0);
  ThreadLoads<2> loads;
  loads.begin(p, 2);
  REQUIRE(loads.threads() == 2);
  CHECK(loads.body_cut(1) == 2);
  CHECK(loads.member_cut(1) == 5);
  CHECK(loads.member_cut(2) == 10);
  CHECK(loads.owns(0, 4));
  CHECK_FALSE(loads.owns(0, 5));
  CHECK(loads.owns(1, 9));
  CHECK_FALSE(loads.owns(1, 0));
  loads.zero(0);
  loads.zero(1);
  for (unsigned m = 0; m < 10; ++m)
    CHECK(p.mforce[m] == Vec<2>::Zero());
  // thread 0: a pair (3, 6) with force F on 6 and -F on 3; thread 1: a
  // pair (7, 4) and its own member 8
  const Vec<2> F(1.5, -2.0), G(0.25, 4.0);
  p.mforce[3] -= F;
  p.mtorque[3] += 0.1;
  loads.send(0, 6, F, 0.2);
  p.mforce[7] += G;
  loads.send(1, 4, -G, -0.3);
  p.mforce[8] += Vec<2>(1, 1);
  loads.send(0, 8, Vec<2>(0.5, 0.5), 0.0);
  loads.apply_received(0);
  loads.apply_received(1);
  CHECK(p.mforce[3] == -F);
  CHECK(p.mforce[6] == F);
  CHECK(p.mtorque[6] == 0.2);
  CHECK(p.mforce[4] == -G);
  CHECK(p.mtorque[4] == -0.3);
  CHECK(p.mforce[7] == G);
  CHECK(p.mforce[8] == Vec<2>(1.5, 1.5)); // own term, then the received one
  CHECK(p.mforce[0] == Vec<2>::Zero());
  loads.finish();
  CHECK(loads.threads() == 1);
  CHECK(loads.owns(0, 9)); // one thread owns everything

  // balanced by members + neighbour pairs: all 10 pairs in member 0's row,
  // so the prefix weights at the bodies' first members 0, 4, 5, ... are
  // 0, 4 + 10, 5 + 10, ... of a total 20; the first reaching 20 / 2 = 10
  // is body 1 (member 4)
  std::vector<unsigned> rows(p.n_members() + 1, 10u);
  rows[0] = 0;
  loads.begin(p, 2, rows.data());
  CHECK(loads.body_cut(1) == 1);
  CHECK(loads.member_cut(1) == 4);
  CHECK(loads.member_cut(2) == 10);
  loads.finish();
}

TEST_CASE("threads: a wall hook after the fused body pass computes what the "
          "same hook computes as a post-force hook",
          "[threads]")
{
  // The hook reads the walls' loads of the step and moves a wall, as the
  // FE coupler does (dem/solver/simulation.h, wall_hooks). As a post-force
  // hook it sends the step down the serial path, as a wall hook it runs
  // after the fused body pass; neither touches the bodies, so the two runs
  // must agree bit for bit, at two threads.
  struct Hooked
  {
    std::vector<Vec<2>> x;
    std::vector<double> top_force; // what the hook saw, step by step
  };
  const auto hooked = [](const bool as_wall_hook) {
    set_n_threads(2);
    Simulation<2> sim = make_model();
    Hooked        h;
    auto          hook = [&h](Simulation<2> &s) {
      h.top_force.push_back(s.walls[2].force.y());
      // the bottom wall slides with the top wall's load: 1e-9 m/s per N
      s.walls[0].velocity = Vec<2>(1e-9 * s.walls[2].force.y(), 0.0);
    };
    if (as_wall_hook)
      sim.wall_hooks.push_back(hook);
    else
      sim.post_force_hooks.push_back(hook);
    for (unsigned s = 0; s < 1000; ++s)
      sim.step();
    set_n_threads(1);
    h.x = sim.particles.x;
    return h;
  };
  const Hooked post = hooked(false), wall = hooked(true);
  REQUIRE(post.top_force.size() == 1000);
  REQUIRE(wall.top_force.size() == 1000);
  CHECK(std::abs(post.top_force.back()) > 0.0); // the hook saw a load
  CHECK(post.top_force == wall.top_force);
  CHECK(post.x == wall.x);
}
