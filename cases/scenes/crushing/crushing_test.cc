// Single-particle crushing test (the source paper's §2.3, in 2D).
#include <cases/scenes/crushing/crushing_test.h>

#include <cases/input/parameter_binding.h>

#include <cases/input/input_error.h>
#include <cases/run/stop_signals.h>

#include <dem/builders/fragments.h>
#include <dem/builders/grain_builder.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <random>

namespace rockfill::cases
{
  using dealii::ParameterHandler;
  namespace Patterns = dealii::Patterns;

  void
  CrushingSetup::declare(ParameterHandler &prm)
  {
    contact.declare(prm);
    platen.declare(prm, "platens", "member-platen contacts");
    integration.declare(prm);
    grains.declare(prm);
    prm.enter_subsection("crushing");
    bind_parameter(prm,
                   "density",
                   density,
                   "Density of the grain (kg/m^3; the granite's 2400-2540)",
                   Patterns::Double(1.0, 1e5));
    bind_parameter(prm,
                   "platen speed",
                   platen_speed,
                   "Speed of the lower platen towards the upper one (m/s); "
                   "slow enough to be quasi-static (the rate study: "
                   "docs/measurements/2026-12-13-crushing-campaign.md)",
                   Patterns::Double(1e-9, 100.0));
    bind_parameter(prm,
                   "load drop threshold",
                   load_drop,
                   "F_c: the running maximum of the force just before the "
                   "force first falls below (1 - threshold) x that maximum",
                   Patterns::Double(1e-4, 1.0));
    bind_parameter(prm,
                   "split fraction",
                   split_fraction,
                   "F_f: the largest force before the largest fragment "
                   "holds less than this fraction of the grain mass",
                   Patterns::Double(0.01, 0.999));
    bind_parameter(prm,
                   "post failure travel",
                   post_failure,
                   "The test stops when the platen has moved a further "
                   "this fraction of its travel at the split",
                   Patterns::Double(0.0, 100.0));
    bind_parameter(prm,
                   "max strain",
                   max_strain,
                   "Platen travel / h0 at which a test without a major "
                   "split gives up (status 'no split')",
                   Patterns::Double(1e-5, 0.9));
    bind_parameter(prm,
                   "clump size mode",
                   clump_size_mode,
                   "relative: clump size = clump size ratio x d (grains of "
                   "all sizes alike); absolute: grains/clump size (m)",
                   Patterns::Selection("relative|absolute"));
    bind_parameter(prm,
                   "clump size ratio",
                   clump_size_ratio,
                   "Clump size / grain diameter in relative mode (10 mm "
                   "clumps in the paper's 28.6 mm mean oedometer grain)",
                   Patterns::Double(0.01, 1.0));
    bind_parameter(prm,
                   "curve interval",
                   curve_interval,
                   "Steps between two records of the force-displacement curve",
                   Patterns::Integer(1, 10000000));
    bind_parameter(prm,
                   "orientation",
                   orientation,
                   "resting: the grain lies on a face of its hexagonal "
                   "packing (a lattice row on the lower platen), as a grain "
                   "at rest under gravity does; random: a random angle",
                   Patterns::Selection("resting|random"));
    prm.leave_subsection();
  }

  void
  CrushingSetup::check()
  {
    grains.check(true);
  }

  namespace
  {
    /// The platens' indices in Simulation::walls.
    enum Platen : unsigned
    {
      lower_platen = 0, ///< moves up at the platen speed
      upper_platen = 1  ///< fixed; its force is the test's force
    };

    dem::Wall<2>
    platen(const WallContactParameters &c,
           const dem::Vec<2>           &a,
           const dem::Vec<2>           &b,
           const char                  *name)
    {
      dem::Wall<2> w;
      w.name = name;
      w.a    = a;
      w.b    = b;
      w.set_contact_law(c.law);
      return w;
    }

    /// Adds the grain of diameter d at the origin; rng draws the seeds of
    /// its shape and of its bond strengths, then its orientation.
    void
    add_test_grain(const CrushingSetup &s,
                   const double         d,
                   std::mt19937_64     &rng,
                   dem::Simulation<2>  &sim)
    {
      const std::uint64_t grain_seed = rng(), strength_seed = rng();
      // resting: a lattice row horizontal (the hexagon lies on a face); the
      // six faces are alike, one of them is drawn
      const double angle =
        s.orientation == "random" ?
          std::uniform_real_distribution<double>(0.0, 2 * M_PI)(rng) :
          M_PI / 3.0 * std::uniform_int_distribution<int>(0, 5)(rng);
      // a clump size ratio of subsection grains (a material's) first
      dem::GrainParameters gp = s.grains.builder_for(d);
      if (s.grains.clump_size_ratio == 0.0 && s.clump_size_mode == "relative")
        {
          // the same relative tolerance as the absolute setting
          gp.clump_size      = s.clump_size_ratio * d;
          gp.clump_tolerance = gp.clump_size *
                               s.grains.builder.clump_tolerance /
                               s.grains.builder.clump_size;
        }
      const auto   blueprint = dem::build_grain(0.5 * d, gp, grain_seed);
      const double bond_radius =
        s.grains.radius_multiplier * gp.member_ratio * 0.5 * d;
      dem::add_grain(sim,
                     blueprint,
                     dem::Vec<2>(0.0, 0.0),
                     angle,
                     s.density,
                     s.grains.bond_properties(bond_radius),
                     0,
                     s.grains.strength_sampler(strength_seed));
    }

    /// Adds the two platens touching the grain, the lower one moving up;
    /// returns h0, the grain's height between them.
    double
    add_platens(const CrushingSetup &s, const double d, dem::Simulation<2> &sim)
    {
      double y_lo = 1e300, y_hi = -1e300;
      for (unsigned m = 0; m < sim.particles.n_members(); ++m)
        {
          y_lo =
            std::min(y_lo, sim.particles.mx[m].y() - sim.particles.radius[m]);
          y_hi =
            std::max(y_hi, sim.particles.mx[m].y() + sim.particles.radius[m]);
        }
      const double half = std::max(0.0375, 0.75 * d); // 75 mm platens or wider
      sim.walls.push_back(
        platen(s.platen, {-half, y_lo}, {half, y_lo}, "lower"));
      sim.walls.push_back(
        platen(s.platen, {half, y_hi}, {-half, y_hi}, "upper"));
      sim.walls[lower_platen].velocity = dem::Vec<2>(0.0, s.platen_speed);
      return y_hi - y_lo;
    }

    /// The largest fragment's share of the grain's mass, updated after
    /// every step that broke a bond.
    class LargestFragment
    {
    public:
      LargestFragment(dem::Simulation<2> &sim, const double grain_mass)
          : grain_mass_(grain_mass)
          , fragments_(sim.particles,
                       sim.bonds(),
                       std::vector<unsigned>(sim.particles.n_bodies(), 0))
      {
        sim.end_of_step_hooks.push_back(
          [this](dem::Simulation<2> &m) { update(m); });
      }
      LargestFragment(const LargestFragment &) = delete;
      LargestFragment &
      operator=(const LargestFragment &) = delete;

      double
      fraction() const
      {
        return largest_;
      }

      unsigned
      n_fragments() const
      {
        return fragments_.n_fragments();
      }

    private:
      void
      update(dem::Simulation<2> &m)
      {
        if (m.newly_broken_bonds().empty())
          return;
        fragments_.update(m.bonds(), m.n_steps());
        largest_ = 0.0;
        for (const auto &f : fragments_.fragments(m.particles))
          largest_ = std::max(largest_, f.mass / grain_mass_);
      }

      double               grain_mass_;
      dem::FragmentTracker fragments_;
      double               largest_ = 1.0;
    };

    /// The force peak followed while loading (F_c and F_f, crushing_test.h).
    struct PeakSearch
    {
      double f_max = 0.0, travel_at_max = 0.0, split_travel = -1.0;
      bool   have_fc = false;

      bool
      split() const
      {
        return split_travel >= 0.0;
      }

      /// Takes the force at `travel`; true at the major split.
      bool
      update(const CrushingSetup &s,
             const double         travel,
             const double         force,
             const double         largest,
             CrushingResult      &res)
      {
        if (force > f_max)
          {
            f_max         = force;
            travel_at_max = travel;
          }
        if (!have_fc && f_max > 0.0 && force < (1.0 - s.load_drop) * f_max)
          {
            res.F_c = f_max;
            have_fc = true;
          }
        if (largest < s.split_fraction)
          {
            split_travel            = travel;
            res.F_f                 = f_max;
            res.displacement_at_F_f = travel_at_max;
            return true;
          }
        return false;
      }
    };

    /// Loads until the major split, then a little further (or gives up);
    /// sets F_c, F_f, the status and the curve.
    void
    load_until_split(const CrushingSetup    &s,
                     const bool              keep_curve,
                     const CrushingSnapshot &snapshot,
                     const LargestFragment  &largest,
                     dem::Simulation<2>     &sim,
                     CrushingResult         &res)
    {
      PeakSearch peak;
      for (;;)
        {
          sim.step();
          throw_if_stop_requested(); // SIGINT/SIGTERM: the CLI ends the run
          const double travel = sim.walls[lower_platen].displacement.y();
          const double force  = sim.walls[upper_platen].normal_force();
          if (!std::isfinite(force) || !std::isfinite(sim.particles.x[0].x()))
            {
              res.status = "failed: non-finite force or position (numerical "
                           "instability; use a smaller time step)";
              break;
            }
          if (!peak.split() &&
              peak.update(s, travel, force, largest.fraction(), res) &&
              snapshot)
            snapshot(sim, "split");
          if (keep_curve && sim.n_steps() % s.curve_interval == 0)
            res.curve.push_back({travel,
                                 force,
                                 static_cast<double>(sim.bonds()->n_broken()),
                                 largest.fraction()});
          if (peak.split() &&
              travel > peak.split_travel * (1.0 + s.post_failure))
            break;
          if (!peak.split() && travel > s.max_strain * res.h0)
            {
              res.status = "no split";
              break;
            }
        }
      if (!peak.have_fc)
        res.F_c = res.F_f; // no load drop before the split: the peak itself
    }
  } // namespace

  CrushingResult
  run_crushing_test(const CrushingSetup    &s,
                    const double            d,
                    const std::uint64_t     seed,
                    const bool              keep_curve,
                    const CrushingSnapshot &snapshot)
  {
    using Clock       = std::chrono::steady_clock;
    const auto     t0 = Clock::now();
    CrushingResult res;
    res.d = d;

    dem::Simulation<2> sim;
    std::mt19937_64    rng(seed);
    add_test_grain(s, d, rng, sim);
    res.n_clumps      = sim.particles.n_bodies();
    res.n_members     = sim.particles.n_members();
    res.n_bonds       = sim.bonds()->size();
    double grain_mass = 0.0;
    for (const double m : sim.particles.mass)
      grain_mass += m;

    res.h0       = add_platens(s, d, sim);
    sim.contact  = s.contact.law();
    sim.settings = s.integration.settings();
    sim.initialise();
    LargestFragment largest(sim, grain_mass); // updated by its step hook
    if (snapshot)
      snapshot(sim, "start");

    load_until_split(s, keep_curve, snapshot, largest, sim, res);
    // the watchdog's checks at the end of the test, whatever its interval:
    // a test is one result of a campaign, so its failure is its status
    try
      {
        sim.check_now("at the end of the crushing test");
      }
    catch (const dem::SimulationError &e)
      {
        if (res.status.rfind("failed", 0) != 0)
          res.status = std::string("failed: ") + e.what();
      }
    // sigma_f = F_f/(h0 t), t = 1 m (docs/physics.md §6, 2D convention)
    res.sigma_f          = res.F_f / (res.h0 * dem::thickness_2d);
    res.largest_fragment = largest.fraction();
    res.n_fragments      = largest.n_fragments();
    res.n_broken         = sim.bonds()->n_broken();
    res.steps            = sim.n_steps();
    res.wall_seconds = std::chrono::duration<double>(Clock::now() - t0).count();
    if (snapshot)
      snapshot(sim, "end");
    return res;
  }
} // namespace rockfill::cases
