// The stability suite (issue 8): stiff and extreme scenes either run
// stably (energy bounded, nothing escapes, no NaN, the time step adapted)
// or stop with a message naming the cause and the remedy.
#include <dem/builders/packing.h>
#include <dem/solver/simulation.h>

#include <catch2/catch.hpp>

#include <cmath>

using namespace rockfill::dem;

namespace
{
  constexpr double rho = 2650.0;

  /// Four walls, counter-clockwise (normals into the box): bottom, right,
  /// top, left.
  void
  box_walls(Simulation<2> &sim, const double W, const double H, const double kn)
  {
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
    // anything outside the box (plus a margin) has escaped
    sim.watchdog.lo = Vec<2>(-0.1 * W, -0.1 * H);
    sim.watchdog.hi = Vec<2>(1.1 * W, 1.1 * H);
  }

  /// 30 equal disks of 40 mm (r = 20 mm) at random in a 0.3 m box.
  Simulation<2>
  grain_box(const double kn)
  {
    Simulation<2> sim;
    const double  W = 0.3, H = 0.3, r = 0.02;
    const auto pack = random_packing(30, r, r, Vec<2>(0, 0), Vec<2>(W, H), 5);
    for (std::size_t i = 0; i < pack.radii.size(); ++i)
      sim.particles.add_disk(pack.centres[i], pack.radii[i], rho);
    box_walls(sim, W, H, kn);
    sim.contact.linear().kn       = kn;
    sim.contact.linear().ks       = kn;
    sim.contact.linear().friction = 0.5;
    sim.settings.gravity          = Vec<2>(0.0, -9.81);
    sim.settings.local_damping    = 0.7;
    return sim;
  }

  double
  total_energy(Simulation<2> &sim)
  {
    sim.request_diagnostics();
    sim.step();
    return sim.diagnostics().total_energy();
  }
} // namespace

TEST_CASE("stiff contacts of 5e10 N/m: stable, step from the stiffness",
          "[stability]")
{
  const double kn  = 5e10;
  auto         sim = grain_box(kn);
  sim.initialise();
  // hand bounds of the automatic step: dt = 0.8 min_i sqrt(m_i / K_i),
  // K_i between one contact (kn) and six contacts plus two walls (8 kn)
  const double m = rho * M_PI * 0.02 * 0.02;
  CHECK(sim.time_step() <= 0.8 * std::sqrt(m / kn) * (1 + 1e-12));
  CHECK(sim.time_step() >= 0.8 * std::sqrt(m / (8 * kn)));
  const double E0 = total_energy(sim);
  // damped, walls fixed: the total energy never exceeds its start
  // (tolerance: the leapfrog's energy error, 1e-3 of |E0|)
  for (int k = 0; k < 40; ++k)
    {
      for (int s = 0; s < 100; ++s)
        REQUIRE_NOTHROW(sim.step());
      CHECK(total_energy(sim) <= E0 + 1e-3 * std::abs(E0));
    }
}

TEST_CASE("100-fold stiffness switch between preparation and test: the "
          "step follows at once, energy bounded",
          "[stability]")
{
  for (const double factor : {100.0, 0.01})
    {
      INFO("stiffness factor " << factor);
      const double kn0     = factor > 1 ? 5e8 : 5e10;
      auto         sim     = grain_box(kn0);
      sim.settings.gravity = Vec<2>(0.0, -9.81);
      for (int s = 0; s < 3000; ++s)
        sim.step();
      const double dt0 = sim.time_step();
      // the switch, as a scene does it (no explicit properties_changed():
      // step() detects it)
      sim.contact.linear().kn *= factor;
      sim.contact.linear().ks *= factor;
      for (auto &w : sim.walls)
        w.kn *= factor, w.ks *= factor;
      const double E_switch = total_energy(sim);
      // every stiffness scaled by f: dt scales by 1/sqrt(f) (same lists)
      CHECK(sim.time_step() / dt0 ==
            Approx(1.0 / std::sqrt(factor)).epsilon(1e-9));
      double e_max = E_switch;
      for (int k = 0; k < 30; ++k)
        {
          for (int s = 0; s < 100; ++s)
            REQUIRE_NOTHROW(sim.step());
          e_max = std::max(e_max, total_energy(sim));
        }
      // the stored elastic energy grows with the stiffness (soft -> stiff),
      // then damping dissipates it: never above the energy at the switch
      CHECK(e_max <= E_switch + 1e-3 * std::abs(E_switch));
    }
}

TEST_CASE("bond-to-contact stiffness ratio 1e-3 to 1e3: step from contact "
          "plus bond, energy conserved without damping",
          "[stability]")
{
  const double r = 0.005, kc = 1e8, lambda = 0.5;
  for (const double ratio : {1e-3, 1.0, 1e3})
    {
      INFO("bond/contact stiffness ratio " << ratio);
      Simulation<2> sim;
      sim.particles.add_disk(Vec<2>(0.0, 0.0), r, rho);
      sim.particles.add_disk(Vec<2>(2 * r, 0.0), r, rho);
      sim.contact.linear().kn       = kc;
      sim.contact.linear().ks       = kc;
      sim.contact.linear().friction = 0.5;
      const auto     sec            = BondSection2D::of_radius(lambda * r);
      BondProperties bp;
      bp.kn                = ratio * kc / sec.area; // K_bond = kn A = ratio kc
      bp.ks                = bp.kn;
      bp.tensile_strength  = 1e15;
      bp.shear_strength    = 1e15;
      bp.radius_multiplier = lambda;
      sim.enable_bonds().add(sim.particles, 0, 1, bp, 0);
      sim.settings.skin = 1e-3;
      // the leapfrog's energy error per impact is large when a contact is
      // resolved by few steps (measured at the default 0.8 over 1e4 steps:
      // +170 % at ratio 1e-3, +13 % at 1, +7 % at 1e3, a random walk, not
      // a blow-up); at 0.25 it is below 0.6 % for every ratio
      sim.settings.safety_factor = 0.25;
      // head-on and spinning: normal, shear and bending of the bond
      sim.particles.v[1] = Vec<2>(-0.05, 0.02);
      sim.particles.w[1] = 3.0;
      sim.initialise();
      // hand value (dem/solver/time_step.h): K_t = max(kn,ks) + max(kn,ks) A,
      // K_rot = ks l^2 + kn I + ks A l^2 with l = r; I_disk = m r^2 / 2
      const double m  = rho * M_PI * r * r;
      const double Kt = kc + ratio * kc;
      const double Kr =
        kc * r * r + bp.kn * sec.inertia + bp.ks * sec.area * r * r;
      const double crit =
        std::min(std::sqrt(m / Kt), std::sqrt(0.5 * m * r * r / Kr));
      CHECK(sim.critical_step().dt == Approx(crit).epsilon(1e-9));
      CHECK(sim.time_step() == Approx(0.25 * crit).epsilon(1e-9));
      const double E0 = total_energy(sim);
      REQUIRE(E0 > 0.0);
      double worst = 0.0;
      for (int k = 0; k < 50; ++k)
        {
          for (int s = 0; s < 200; ++s)
            REQUIRE_NOTHROW(sim.step());
          worst = std::max(worst, std::abs(total_energy(sim) / E0 - 1.0));
        }
      // leapfrog, no damping (friction slip only dissipates): bounded
      // energy error, measured below 0.6 %
      CHECK(worst < 0.02);
      CHECK(sim.bonds()->n_broken() == 0);
    }
}

TEST_CASE("loads up to 10 MPa: a column of grains against the hand "
          "compression, or the overlap diagnosis when too soft",
          "[stability]")
{
  // three 40 mm disks in a column between platens, the top one servo-
  // controlled to 10 MPa; no gravity. In equilibrium every contact
  // carries F = sigma W t, so the column shortens by F (2/k_wall + 2/kc).
  const double r = 0.02, W = 2 * r * 1.0005, sigma = 1e7;
  auto         column = [&](const double kc) {
    Simulation<2> sim;
    for (int k = 0; k < 3; ++k)
      sim.particles.add_disk(Vec<2>(0.5 * W, r + 2 * r * k), r, rho);
    box_walls(sim, W, 6 * r, 2e10);
    sim.contact.linear().kn       = kc;
    sim.contact.linear().ks       = kc;
    sim.contact.linear().friction = 0.0;
    sim.settings.local_damping    = 0.7;
    Wall<2> &top                  = sim.walls[2];
    top.motion                    = WallMotion::servo;
    top.target_stress             = sigma;
    top.gain_factor               = 0.5;
    top.max_speed                 = 0.05;
    top.response_time             = 0.0;
    return sim;
  };
  SECTION("test stiffness 2e10 N/m: stable, the hand compression")
  {
    const double kc  = 2e10;
    auto         sim = column(kc);
    for (int s = 0; s < 6000; ++s)
      REQUIRE_NOTHROW(sim.step());
    const double F          = sigma * W * thickness_2d;
    const double short_hand = F * (2.0 / 2e10 + 2.0 / kc);
    const double h          = sim.walls[2].a.y() - sim.walls[0].a.y();
    CHECK(sim.walls[2].stress() == Approx(sigma).epsilon(1e-3));
    CHECK(sim.walls[0].stress() == Approx(sigma).epsilon(1e-3));
    CHECK((6 * r - h) == Approx(short_hand).epsilon(1e-3));
  }
  SECTION("contacts of 1e7 N/m: overlap F/k = 2 r, the watchdog stops it")
  {
    auto sim = column(1e7);
    REQUIRE_THROWS_WITH(
      [&] {
        for (int s = 0; s < 200000; ++s)
          sim.step();
      }(),
      Catch::Contains("overlap") &&
        Catch::Contains("stiffness is too low for the load"));
  }
}

TEST_CASE("zero damping: a bouncing disk keeps its height", "[stability]")
{
  // e = 1 without damping: the apex after every bounce is the drop height
  // (energy bound of the leapfrog: tolerance 1 %)
  Simulation<2> sim;
  const double  r = 0.02, h0 = 0.1;
  sim.particles.add_disk(Vec<2>(0.05, h0), r, rho);
  box_walls(sim, 0.1, 0.3, 2e10);
  sim.contact.linear().kn    = 2e10;
  sim.contact.linear().ks    = 2e10;
  sim.settings.gravity       = Vec<2>(0.0, -9.81);
  sim.settings.local_damping = 0.0;
  // an impact resolved by ~13 steps (at 0.8: ~4, apex error 13 %)
  sim.settings.safety_factor = 0.25;
  sim.initialise();
  // apex times: fall time sqrt(2 (h0 - r)/g) each way
  double   apex = 0.0, prev_v = 0.0;
  unsigned bounces = 0;
  double   worst   = 0.0;
  while (bounces < 4)
    {
      sim.step();
      const double vy = sim.particles.v[0].y();
      apex            = std::max(apex, sim.particles.x[0].y());
      if (prev_v > 0.0 && vy <= 0.0) // apex passed
        {
          ++bounces;
          worst = std::max(worst, std::abs(apex / h0 - 1.0));
          apex  = 0.0;
        }
      prev_v = vy;
      REQUIRE(sim.time() < 10.0);
    }
  CHECK(worst < 0.02);
}

TEST_CASE("members of 0.5 mm beside 40 mm grains: the light member sets "
          "the step, stable",
          "[stability]")
{
  Simulation<2> sim;
  const double  R = 0.02, r = 0.00025, kn = 2e10;
  sim.particles.add_disk(Vec<2>(0.03, R), R, rho);
  sim.particles.add_disk(Vec<2>(0.07, R), R, rho);
  // the small member on top of the first grain, moving at 1 m/s at it
  const unsigned small =
    sim.particles.add_disk(Vec<2>(0.03, 2 * R + r * 1.01), r, rho);
  sim.particles.v[small] = Vec<2>(0.3, -1.0);
  box_walls(sim, 0.1, 0.1, kn);
  sim.contact.linear().kn    = kn;
  sim.contact.linear().ks    = kn;
  sim.settings.gravity       = Vec<2>(0.0, -9.81);
  sim.settings.local_damping = 0.7;
  sim.initialise();
  const double m = rho * M_PI * r * r;
  CHECK(sim.critical_step().body == small);
  // the rotational bound sqrt(I / (ks r^2)) = sqrt(m / (2 ks)) is the
  // smaller one for a disk with one candidate contact
  CHECK(sim.time_step() <= 0.8 * std::sqrt(m / (2 * kn)) * (1 + 1e-12));
  const double E0 = total_energy(sim);
  for (int k = 0; k < 100; ++k)
    {
      for (int s = 0; s < 100; ++s)
        REQUIRE_NOTHROW(sim.step());
      CHECK(total_energy(sim) <= E0 + 1e-3 * std::abs(E0));
    }
}

TEST_CASE("forced supercritical step: the watchdog stops the run within "
          "a few checks",
          "[stability]")
{
  // two disks joined by a parallel bond only (no contact stiffness), pulled
  // apart along x: a linear oscillator of omega = sqrt(2 K/m), K = kn A.
  // The leapfrog is unstable for omega dt > 2, the amplitude growing by
  // |lambda| a step, lambda + 1/lambda = 2 - (omega dt)^2. At omega dt =
  // 2.05 (|lambda| = 1.56, kinetic energy x2.4 a step) the kinetic-energy
  // check, every 20 steps, catches it while all is finite (the spin, whose
  // bending stiffness sets the critical step, grows faster from round-off
  // and overflows by step 300: a check every 100 steps sees it as
  // non-finite); at omega dt = 6 (|lambda| = 34) values overflow within
  // 200 steps and the non-finite check catches it.
  for (const double wdt : {2.05, 6.0})
    {
      Simulation<2> sim;
      const double  r = 0.005, K = 1e8, lambda = 0.5;
      sim.particles.add_disk(Vec<2>(0.0, 0.0), r, rho);
      sim.particles.add_disk(Vec<2>(2 * r, 0.0), r, rho);
      sim.contact.linear().kn = 0.0;
      sim.contact.linear().ks = 0.0;
      const auto     sec      = BondSection2D::of_radius(lambda * r);
      BondProperties bp;
      bp.kn = bp.ks        = K / sec.area;
      bp.tensile_strength  = 1e300;
      bp.shear_strength    = 1e300;
      bp.radius_multiplier = lambda;
      sim.enable_bonds().add(sim.particles, 0, 1, bp, 0);
      sim.particles.v[1]                    = Vec<2>(0.01, 0.0);
      sim.settings.skin                     = 1e-3;
      sim.settings.allow_supercritical_step = true;
      sim.watchdog.interval                 = wdt < 3 ? 20 : 100;
      const double m                        = rho * M_PI * r * r;
      const double omega                    = std::sqrt(2 * K / m);
      sim.settings.time_step                = wdt / omega;
      sim.initialise();
      REQUIRE(sim.time_step() > sim.critical_step().dt);
      std::string message;
      try
        {
          for (int s = 0; s < 100000; ++s)
            sim.step();
        }
      catch (const SimulationError &e)
        {
          message = e.what();
        }
      INFO("omega dt = " << wdt << ": " << message);
      // a slow growth is caught by the energy and travel checks; a fast
      // one (omega dt = 6: 1e302 J by step 100) by the same checks before
      // the numbers overflow, or else by the non-finite check
      const bool blow_up =
        message.find("kinetic energy blow-up") != std::string::npos;
      const bool non_finite = message.find("non-finite") != std::string::npos;
      CHECK((wdt < 3 ? blow_up : (blow_up || non_finite)));
      CHECK(message.find("unstable") != std::string::npos);
      CHECK(message.find("smaller time step") != std::string::npos);
      // three growing checks after the first one: within 4 intervals
      CHECK(sim.n_steps() <= 4 * sim.watchdog.interval);
    }
}
