// Specimen generation (the source paper's §3.3), saving and loading.
#include <cases/input/parameter_binding.h>
#include <cases/scenes/oedometer/specimen.h>

#include <cases/input/input_error.h>
#include <cases/run/servo_hold.h>
#include <cases/run/stage_runner.h>

#include <dem/builders/grain_builder.h>
#include <dem/builders/packing.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <numeric>
#include <random>
#include <sstream>

namespace rockfill::cases
{
  using dealii::ParameterHandler;
  namespace Patterns = dealii::Patterns;

  double
  Specimen::exo_area() const
  {
    double a = 0.0;
    for (const double r : exo_radii)
      a += M_PI * r * r;
    return a;
  }

  double
  Specimen::member_area() const
  {
    double a = 0.0;
    for (const double r : sim.particles.radius)
      a += M_PI * r * r;
    return a;
  }

  double
  Specimen::gap() const
  {
    return sim.walls[top_wall].a.y() - sim.walls[bottom_wall].a.y();
  }

  void
  SpecimenParameters::declare(ParameterHandler &prm)
  {
    prm.enter_subsection("specimen");
    bind_parameter(prm,
                   "source",
                   source,
                   "generate: run the generation pipeline; file: read a "
                   "specimen saved by an earlier run (specimen.txt)",
                   Patterns::Selection("generate|file"));
    bind_parameter(prm,
                   "file",
                   file,
                   "Saved specimen (source = file), relative to the scene "
                   "file's folder",
                   Patterns::Anything());
    declare_grading(prm);
    declare_preparation(prm);
    bind_parameter(prm,
                   "preparation stress",
                   prep.stress,
                   "Axial stress of the last preparation equilibrium (Pa)",
                   Patterns::Double(0.0, 1e9));
    bind_parameter(prm,
                   "stress tolerance",
                   prep.stress_tolerance,
                   "Relative tolerance on the preparation stress",
                   Patterns::Double(1e-6, 1.0));
    bind_parameter(prm,
                   "unbalanced ratio tolerance",
                   prep.ratio_tolerance,
                   "Equilibrium of the preparation stages: mean unbalanced "
                   "force / mean force of the contacts and bonds. With the "
                   "paper's frictionless, shear-free preparation contacts the "
                   "packing keeps rearranging slowly (measured: 30 exo-disks "
                   "stay near 0.02-0.1 for 1 s), so this is looser than the "
                   "test's",
                   Patterns::Double(1e-12, 1.0));
    bind_parameter(prm,
                   "max duration",
                   prep.max_duration,
                   "Longest cycling stage (simulated s); reported when reached",
                   Patterns::Double(1e-6, 1e6));
    bind_parameter(prm,
                   "drop grains",
                   drop_grains,
                   "When the grains replace the exo-disks they are moved "
                   "straight down, lowest first, until each touches the "
                   "floor or a grain already down (no dynamics): the members "
                   "fill about 76 % of an exo-disk, so no two grains touch "
                   "and the packing would otherwise collapse about 15 % of "
                   "its height under the speed-capped servo (measured on the "
                   "paper-scale specimen: the grain cycling did not reach "
                   "equilibrium in the maximum duration)",
                   Patterns::Bool());
    bind_parameter(prm,
                   "platen speed",
                   prep.platen_speed,
                   "Speed cap of the servo-controlled platens in preparation "
                   "(m/s); the grains occupy less area than the exo-disks, "
                   "so the specimen settles when they replace them",
                   Patterns::Double(1e-9, 100.0));
    prm.leave_subsection();
  }

  /// the cell and the grains' sizes and density
  void
  SpecimenParameters::declare_grading(ParameterHandler &prm)
  {
    bind_parameter(prm,
                   "width",
                   width,
                   "Cell width (m; the paper's 0.5 m)",
                   Patterns::Double(1e-3, 100.0));
    bind_parameter(prm,
                   "height",
                   height,
                   "Cell height before loading (m; the paper's 0.474 m)",
                   Patterns::Double(1e-3, 100.0));
    bind_parameter(prm,
                   "number of grains",
                   n_grains,
                   "Number of grains (the paper's 317)",
                   Patterns::Integer(1, 1000000));
    bind_parameter(prm,
                   "minimum diameter",
                   d_min,
                   "D_min of the grain-size distribution (m)",
                   Patterns::Double(1e-5, 10.0));
    bind_parameter(prm,
                   "maximum diameter",
                   d_max,
                   "D_max of the grain-size distribution (m)",
                   Patterns::Double(1e-5, 10.0));
    bind_parameter(prm,
                   "size distribution",
                   size_distribution,
                   "linear by mass: mass passing grows linearly from D_min "
                   "to D_max (number density ~ 1/D^2 for disks); uniform by "
                   "number: D uniform in [D_min, D_max]",
                   Patterns::Selection("linear by mass|uniform by number"));
    bind_parameter(prm,
                   "density",
                   density,
                   "Grain density (kg/m^3; the paper's 2052)",
                   Patterns::Double(1.0, 1e5));
    bind_parameter(prm,
                   "placement size factor",
                   placement_factor,
                   "Exo-disks are placed at this fraction of their radius, "
                   "then expanded",
                   Patterns::Double(0.05, 1.0));
    bind_parameter(prm,
                   "expansion duration",
                   expansion_duration,
                   "Simulated time of the radius expansion (s): radii grow "
                   "as exp(g t) to full size, so that disk surfaces approach "
                   "at about (1 - factor) d / duration",
                   Patterns::Double(1e-6, 1e3));
  }

  /// the preparation's contact, wall and bond properties (Table 3)
  void
  SpecimenParameters::declare_preparation(ParameterHandler &prm)
  {
    bind_parameter(prm,
                   "preparation contact stiffness",
                   prep.contact_kn,
                   "Normal contact stiffness during preparation (N/m; 100 "
                   "times the specimen's 5e8 in the paper); no shear "
                   "stiffness, no friction",
                   Patterns::Double(1.0, 1e16));
    bind_parameter(prm,
                   "preparation shear stiffness",
                   prep.contact_ks,
                   "Shear contact stiffness during preparation (N/m; 0 in "
                   "the paper)",
                   Patterns::Double(0.0, 1e16));
    bind_parameter(prm,
                   "preparation friction",
                   prep.friction,
                   "Contact friction during preparation (0 in the paper)",
                   Patterns::Double(0.0, 10.0));
    bind_parameter(prm,
                   "preparation damping ratio",
                   prep.damping,
                   "Viscous normal damping ratio of the contacts and the "
                   "walls during preparation only (a numerical aid): with "
                   "bonds 5000 times softer than the contacts (9e6 against "
                   "5e10 N/m) clumps rattle against their neighbours like "
                   "impact oscillators, which local damping hardly damps "
                   "(measured: unbalanced forces 100 times a clump's weight "
                   "after 0.2 s)",
                   Patterns::Double(0.0, 0.99));
    bind_parameter(
      prm,
      "preparation local damping",
      prep.local_damping,
      "Cundall's local damping coefficient alpha during preparation "
      "(integration/local damping is the test's). Without friction it "
      "acts like a sliding friction of alpha times the fluctuating "
      "contact forces and holds back the rearrangement towards rest "
      "(docs/physics.md §1, \"local damping without friction\")",
      Patterns::Double(0.0, 0.99));
    bind_parameter(
      prm,
      "preparation density scaling",
      prep.density_scaling,
      "Inertial masses are this many times the real ones while "
      "the grains are cycled at the preparation stress (density "
      "scaling: the time step grows by its square root; gravity "
      "keeps the real masses). 1 = none, the default: the "
      "grain cycling is not quasi-static. The dropped grains "
      "settle under gravity, which with scaled masses takes "
      "sqrt(factor) times longer, and a platen at the "
      "preparation speed v drives a stress wave rho c v that "
      "grows by sqrt(factor) (c = sqrt(M/rho), M the "
      "constrained modulus; loading/density scaling has the "
      "same argument). Measured on cases/oedometer_small.prm, "
      "seeds 7-10, first stage to 100 kPa: at 100 the cycling "
      "ends at its maximum duration with a grain coordination "
      "of 1.7-2.4 and the bottom platen at 0.8-4 times the top "
      "one's stress, and the test's first stage then "
      "collapses the specimen by 1.4-3.8 %; at 1, coordination "
      "2.9-4.1 and 0.02-0.5 %, for ten times the cycling's "
      "steps (docs/measurements/2026-12-14-preparation-density-scaling.md). "
      "The exo-disk stages are never scaled",
      Patterns::Double(1.0, 1e8));
    bind_parameter(prm,
                   "preparation platen stiffness",
                   prep.wall_kn,
                   "Normal stiffness of the platens during preparation (N/m)",
                   Patterns::Double(1.0, 1e16));
    bind_parameter(prm,
                   "preparation lateral wall stiffness",
                   prep.lateral_kn,
                   "Normal stiffness of the lateral walls during preparation "
                   "(N/m; ten times softer in the paper)",
                   Patterns::Double(1.0, 1e16));
    bind_parameter(prm,
                   "preparation bond stiffness",
                   prep.bond_k,
                   "Bond normal and shear stiffness during preparation (N/m "
                   "per bond; the paper's 9e6)",
                   Patterns::Double(1e-6, 1e16));
    bind_parameter(prm,
                   "preparation bond strength",
                   prep.bond_strength,
                   "Bond strengths during preparation (Pa; the paper's 1e9)",
                   Patterns::Double(1.0, 1e16));
  }

  void
  SpecimenParameters::check() const
  {
    ErrorList e;
    if (d_min > d_max)
      e.add(
        "specimen/minimum diameter = " + std::to_string(d_min) +
        " is larger than specimen/maximum diameter = " + std::to_string(d_max));
    if (d_max >= std::min(width, height))
      e.add("specimen/maximum diameter = " + std::to_string(d_max) +
            " m does not fit the cell " + std::to_string(width) + " x " +
            std::to_string(height) + " m");
    if (source == "file" && file.empty())
      e.add("specimen/file is empty but specimen/source = file");
    e.throw_if_any();
  }

  void
  set_cell_walls(dem::Simulation<2> &sim,
                 const double        W,
                 const double        H,
                 const double        platen_kn,
                 const double        lateral_kn,
                 const double        mu)
  {
    sim.walls.clear();
    const dem::Vec<2> corner[4] = {{0.0, 0.0}, {W, 0.0}, {W, H}, {0.0, H}};
    const char       *names[4]  = {"bottom", "right", "top", "left"};
    for (int k = 0; k < 4; ++k)
      {
        dem::Wall<2> w;
        w.name     = names[k];
        w.a        = corner[k];
        w.b        = corner[(k + 1) % 4];
        w.kn       = (k % 2 == 0) ? platen_kn : lateral_kn;
        w.friction = mu;
        sim.walls.push_back(w);
      }
  }

  PipelineStage
  cycle_to_stress(dem::Simulation<2>                              &sim,
                  const std::string                               &name,
                  const double                                     stress,
                  const bool                                       both,
                  const double                                     gain,
                  const double                                     max_speed,
                  const double                                     response,
                  const double                                     stol,
                  const double                                     rtol,
                  const double                                     max_duration,
                  const StageControl                              &control,
                  const std::function<void(dem::Simulation<2> &)> &every_step,
                  const std::function<bool(const dem::Simulation<2> &)> &wants)
  {
    dem::Wall<2> &top = sim.walls[top_wall], &bot = sim.walls[bottom_wall];
    top.motion        = dem::WallMotion::servo;
    top.target_stress = stress;
    // with both platens moving, the gap closes twice as fast as the top
    // platen alone: halve its gain so that the loop gain stays alpha
    top.gain_factor   = both ? 0.5 * gain : gain;
    top.max_speed     = max_speed;
    top.response_time = response;
    // the bottom platen mirrors the top one: both move towards each other
    bot.motion   = dem::WallMotion::velocity;
    bot.velocity = dem::Vec<2>::Zero();
    bot.follows  = both ? static_cast<int>(top_wall) : -1;
    // Servo and hold (servo_and_hold(), shared with the coupled scene):
    // held, the platens stand still while the specimen comes to rest
    ServoPlatens platens;
    platens.top_stress = [](const dem::Simulation<2> &s) {
      return s.walls[top_wall].stress();
    };
    platens.hold = [&](const bool h) {
      top.motion = h ? dem::WallMotion::velocity : dem::WallMotion::servo;
      top.velocity.setZero();
      bot.velocity.setZero();
    };
    platens.status = [&](bool) {
      char buf[160];
      std::snprintf(buf,
                    sizeof buf,
                    "top %.4g Pa, bottom %.4g Pa, ratio %.2g",
                    sim.walls[top_wall].stress(),
                    sim.walls[bottom_wall].stress(),
                    sim.diagnostics().unbalanced_ratio);
      return std::string(buf);
    };
    return servo_and_hold(sim,
                          name,
                          stress,
                          platens,
                          stol,
                          rtol,
                          max_duration,
                          control,
                          every_step,
                          wants);
  }

  namespace
  {
    using Clock = std::chrono::steady_clock;

    void
    report(const PipelineStage &s, const bool progress)
    {
      if (progress)
        std::fprintf(stderr,
                     "[specimen] %s: %.3g s wall, %lu steps%s%s\n",
                     s.name.c_str(),
                     s.wall_seconds,
                     s.steps,
                     s.note.empty() ? "" : ", ",
                     s.note.c_str());
    }

    /// cycle_to_stress() with the preparation's stress, servo and criteria
    PipelineStage
    cycle_at_preparation_stress(dem::Simulation<2>       &sim,
                                const std::string        &name,
                                const SpecimenParameters &p,
                                const StageControl       &control)
    {
      const SpecimenParameters::Preparation &q = p.prep;
      return cycle_to_stress(sim,
                             name,
                             q.stress,
                             q.both_platens,
                             q.servo_gain,
                             q.platen_speed,
                             q.servo_response,
                             q.stress_tolerance,
                             q.ratio_tolerance,
                             q.max_duration,
                             control);
    }

    /// Diameters from the grain-size distribution, largest first.
    std::vector<double>
    draw_diameters(const SpecimenParameters &p, std::mt19937_64 &rng)
    {
      std::uniform_real_distribution<double> u(0.0, 1.0);
      std::vector<double>                    d(p.n_grains);
      for (double &x : d)
        {
          const double v = u(rng);
          if (p.size_distribution == "uniform by number" || p.d_min == p.d_max)
            x = p.d_min + v * (p.d_max - p.d_min);
          else
            // mass passing linear in D: number density ~ D^-2 (disks), so
            // F(D) = (1/a - 1/D)/(1/a - 1/b) and D = 1/(1/a - v (1/a - 1/b))
            x = 1.0 / (1.0 / p.d_min - v * (1.0 / p.d_min - 1.0 / p.d_max));
        }
      std::sort(d.rbegin(), d.rend());
      return d;
    }
  } // namespace

  namespace
  {
    /// The record of a stage that began at t0.
    PipelineStage
    timed_stage(const std::string       &name,
                const Clock::time_point &t0,
                const unsigned long      steps = 0)
    {
      return {name,
              std::chrono::duration<double>(Clock::now() - t0).count(),
              steps,
              true,
              ""};
    }

    /// The time-loop settings of every generated preparation stage: the
    /// scene's, with the preparation's own local damping
    dem::SimulationSettings<2>
    preparation_settings(const SpecimenParameters    &p,
                         const IntegrationParameters &integration)
    {
      dem::SimulationSettings<2> s = integration.settings();
      s.local_damping              = p.prep.local_damping;
      return s;
    }

    /// 1. random exo-disks at `placement size factor` of their radii
    void
    place_exo_disks(const SpecimenParameters    &p,
                    const IntegrationParameters &integration,
                    const std::vector<double>   &radii,
                    std::mt19937_64             &rng,
                    dem::Simulation<2>          &exo)
    {
      std::vector<double> small;
      for (const double r : radii)
        small.push_back(p.placement_factor * r);
      dem::Packing<2> pack;
      try
        {
          pack = dem::random_placement(small,
                                       dem::Vec<2>(0, 0),
                                       dem::Vec<2>(p.width, p.height),
                                       rng());
        }
      catch (const dem::PackingError &e)
        {
          throw InputError(
            std::string("specimen: ") + e.what() +
            " (lower specimen/placement size factor or the number of grains)");
        }
      for (std::size_t i = 0; i < pack.radii.size(); ++i)
        exo.particles.add_disk(pack.centres[i], pack.radii[i], p.density);
      set_cell_walls(
        exo, p.width, p.height, p.prep.wall_kn, p.prep.lateral_kn, 0.0);
      // the walls' dashpot as well: with the small preparation local
      // damping a disk bouncing on an undamped wall keeps a restitution of
      // sqrt((1 - alpha)/(1 + alpha)) = 0.90 (docs/physics.md §1)
      for (auto &w : exo.walls)
        w.damping_n = p.prep.damping;
      // no shear stiffness, no friction in the paper
      dem::LinearContact &prep_law = exo.contact.linear();
      prep_law.kn                  = p.prep.contact_kn;
      prep_law.ks                  = p.prep.contact_ks;
      prep_law.friction            = p.prep.friction;
      prep_law.damping_n           = p.prep.damping;
      exo.settings                 = preparation_settings(p, integration);
      exo.initialise();
    }

    /// 2. radius expansion: r(t) = r_final f0 exp(g t), g = -ln(f0)/T
    void
    expand_radii(const SpecimenParameters  &p,
                 const std::vector<double> &radii,
                 dem::Simulation<2>        &exo)
    {
      const double g     = -std::log(p.placement_factor) / p.expansion_duration;
      const double start = exo.time();
      double       f_last = p.placement_factor;
      const double skin   = exo.settings.skin;
      const double r_max  = *std::max_element(radii.begin(), radii.end());
      for (double f = p.placement_factor; f < 1.0;)
        {
          f = std::min(1.0,
                       p.placement_factor * std::exp(g * (exo.time() - start)));
          for (unsigned b = 0; b < exo.particles.n_bodies(); ++b)
            exo.particles.set_disk_radius(b, f * radii[b], p.density);
          // growth eats the skin: rebuild the lists (and the critical step)
          // before two surfaces can have closed it
          if ((f - f_last) * r_max > 0.2 * skin)
            {
              exo.invalidate_neighbors();
              exo.properties_changed();
              f_last = f;
            }
          exo.step();
        }
      exo.invalidate_neighbors();
      exo.properties_changed();
    }

    /// 3. the top platen onto the specimen, cycling to equilibrium at the
    /// preparation stress with the preparation properties (density scaled:
    /// not during the expansion, whose growth is not slow); first (3a)
    /// settling under gravity, platens still: a frictionless packing
    /// driven by a servo keeps compacting (creep), so it first comes to
    /// rest on its own weight (skipped without gravity)
    void
    settle_and_cycle_exo(const SpecimenParameters   &p,
                         const StageControl         &control,
                         dem::Simulation<2>         &exo,
                         std::vector<PipelineStage> &stages)
    {
      if (exo.settings.gravity.squaredNorm() > 0.0)
        {
          const auto out = run_stage(
            exo,
            "settle exo-disks under gravity",
            StageLimits{p.prep.max_duration, 0},
            200,
            "unbalanced ratio below tolerance",
            [&](const dem::Simulation<2> &s) {
              return s.diagnostics().n_contacts > 0 &&
                     s.diagnostics().unbalanced_ratio < p.prep.ratio_tolerance;
            },
            [](const dem::Simulation<2> &) { return false; },
            [](dem::Simulation<2> &) {},
            control);
          stages.push_back(PipelineStage::of(out));
          report(stages.back(), control.progress);
        }
      double y_max = 0.0;
      for (unsigned m = 0; m < exo.particles.n_members(); ++m)
        y_max =
          std::max(y_max, exo.particles.mx[m].y() + exo.particles.radius[m]);
      auto &top = exo.walls[top_wall];
      if (y_max < top.a.y())
        {
          // a small gap above the highest disk; the side walls keep their
          // length (the lateral stress is taken over the specimen height)
          const double y = y_max + 0.01 * p.d_min;
          top.a.y() = top.b.y() = y;
        }
      stages.push_back(cycle_at_preparation_stress(
        exo, "cycle exo-disks at preparation stress", p, control));
      report(stages.back(), control.progress);
    }

    /// Where the grains go: one per exo-disk, its blueprint, orientation
    /// and centre, in spatial order.
    struct GrainLayout
    {
      std::vector<dem::GrainBlueprint> grain;
      std::vector<double>              angle;
      std::vector<dem::Vec<2>>         centre;
      std::vector<unsigned>            order;
      double dropped_mean = 0.0, dropped_max = 0.0; ///< m
    };

    /// the grains moved straight down onto each other (drop grains)
    void
    drop_grains(const dem::Simulation<2> &exo, GrainLayout &g)
    {
      const unsigned                        n = g.grain.size();
      std::vector<std::vector<dem::Vec<2>>> x(n);
      for (unsigned b = 0; b < n; ++b)
        for (const auto &c : g.grain[b].centres)
          x[b].push_back(g.centre[b] + dem::Rotation<2>::rotate(g.angle[b], c));
      std::vector<std::vector<double>> r(n);
      for (unsigned b = 0; b < n; ++b)
        r[b] = g.grain[b].radii;
      const auto drop = dem::drop_groups(x, r, exo.walls[bottom_wall].a.y());
      for (unsigned b = 0; b < n; ++b)
        {
          g.centre[b].y() -= drop[b];
          g.dropped_mean += drop[b] / n;
          g.dropped_max = std::max(g.dropped_max, drop[b]);
        }
    }

    GrainLayout
    lay_out_grains(const SpecimenParameters   &p,
                   const GrainSceneParameters &gparams,
                   const dem::Simulation<2>   &exo,
                   std::mt19937_64            &rng)
    {
      std::uniform_real_distribution<double> turn(0.0, 2.0 * M_PI);
      const unsigned                         n_exo = exo.particles.n_bodies();
      GrainLayout                            g;
      g.grain.resize(n_exo);
      g.angle.resize(n_exo);
      g.centre.resize(n_exo);
      for (unsigned b = 0; b < n_exo; ++b)
        {
          const double R = exo.particles.radius[exo.particles.member_begin[b]];
          g.grain[b] = dem::build_grain(R, gparams.builder_for(2.0 * R), rng());
          g.angle[b] = turn(rng);
          g.centre[b] = exo.particles.x[b];
        }
      if (p.drop_grains)
        drop_grains(exo, g);
      // the grains in spatial order: rows of height D_max from the bottom,
      // each from left to right. Members that touch then have nearby
      // indices, so a thread's share of the members (a contiguous range) is
      // a band of the specimen and its neighbours are mostly in its own
      // share (cache locality; the exo-disks come in order of size, at
      // random places)
      g.order.resize(n_exo);
      std::iota(g.order.begin(), g.order.end(), 0u);
      const double y0  = exo.walls[bottom_wall].a.y();
      auto         row = [&](const unsigned b) {
        return static_cast<long>(std::floor((g.centre[b].y() - y0) / p.d_max));
      };
      std::stable_sort(g.order.begin(),
                       g.order.end(),
                       [&](const unsigned a, const unsigned b) {
                         const long ra = row(a), rb = row(b);
                         return ra != rb ? ra < rb :
                                           g.centre[a].x() < g.centre[b].x();
                       });
      return g;
    }

    /// the grains into the specimen's model, bonded with the preparation's
    /// stiffness and strength
    void
    add_grains(const SpecimenParameters   &p,
               const GrainSceneParameters &gparams,
               const GrainLayout          &g,
               Specimen                   &sp)
    {
      dem::Simulation<2> &sim = sp.sim;
      for (unsigned k = 0; k < g.order.size(); ++k)
        {
          const unsigned b = g.order[k];
          const double   R = g.grain[b].exo_radius;
          const double   bond_r =
            gparams.radius_multiplier * gparams.builder.member_ratio * R;
          dem::BondProperties bp;
          const auto          sec = dem::BondSection2D::of_radius(bond_r);
          bp.kn = bp.ks        = dem::per_area_stiffness(p.prep.bond_k, sec);
          bp.tensile_strength  = p.prep.bond_strength;
          bp.shear_strength    = p.prep.bond_strength;
          bp.radius_multiplier = gparams.radius_multiplier;
          dem::add_grain(
            sim, g.grain[b], g.centre[b], g.angle[b], p.density, bp, k);
          sp.exo_radii.push_back(R);
          sp.body_grain.resize(sim.particles.n_bodies(), k);
        }
    }

    /// 4. every exo-disk becomes a grain; the cell's walls carried over
    std::string
    replace_exo_disks_by_grains(const SpecimenParameters    &p,
                                const GrainSceneParameters  &gparams,
                                const IntegrationParameters &integration,
                                const dem::Simulation<2>    &exo,
                                std::mt19937_64             &rng,
                                Specimen                    &sp)
    {
      dem::Simulation<2> &sim = sp.sim;
      sim                     = dem::Simulation<2>();
      sp.exo_radii.clear();
      sp.body_grain.clear();
      const GrainLayout g = lay_out_grains(p, gparams, exo, rng);
      add_grains(p, gparams, g, sp);
      sim.walls = exo.walls;
      for (auto &w : sim.walls)
        {
          w.velocity.setZero();
          w.motion = dem::WallMotion::velocity;
        }
      if (p.drop_grains)
        {
          // the top platen follows the specimen down, a small gap above it
          double y_max = sim.walls[bottom_wall].a.y();
          for (unsigned m = 0; m < sim.particles.n_members(); ++m)
            y_max = std::max(y_max,
                             sim.particles.mx[m].y() + sim.particles.radius[m]);
          auto &top = sim.walls[top_wall];
          if (y_max < top.a.y())
            top.a.y() = top.b.y() = y_max + 0.01 * p.d_min;
        }
      sim.contact              = exo.contact;
      sim.settings             = preparation_settings(p, integration);
      sim.particles.mass_scale = p.prep.density_scaling;
      sim.initialise();
      return "replace exo-disks by grains (" +
             std::to_string(sim.particles.n_bodies()) + " clumps, " +
             std::to_string(sim.particles.n_members()) + " members, " +
             std::to_string(sim.bonds()->size()) + " bonds" +
             (p.drop_grains ?
                "; dropped " + std::to_string(1e3 * g.dropped_mean) +
                  " mm on average, " + std::to_string(1e3 * g.dropped_max) +
                  " mm at most" :
                std::string()) +
             ")";
    }
  } // namespace

  std::vector<PipelineStage>
  make_specimen_grains(const SpecimenParameters    &p,
                       const GrainSceneParameters  &gparams,
                       const IntegrationParameters &integration,
                       const std::string           &directory,
                       const std::uint64_t          seed,
                       const StageControl          &control,
                       Specimen                    &sp)
  {
    std::vector<PipelineStage> stages;
    const auto                 done = [&](PipelineStage s) {
      stages.push_back(std::move(s));
      report(stages.back(), control.progress);
    };
    sp.density = p.density;
    auto t0    = Clock::now();
    if (p.source == "file")
      {
        std::string path = p.file;
        if (!path.empty() && path[0] != '/' && !directory.empty())
          path = directory + "/" + path;
        Specimen::load(path, sp);
        sp.sim.settings = integration.settings();
        done(timed_stage("read specimen " + path, t0));
        return stages;
      }
    std::mt19937_64 rng(seed);
    sp.width  = p.width;
    sp.height = p.height;
    std::vector<double> radii;
    for (const double d : draw_diameters(p, rng))
      radii.push_back(0.5 * d);
    dem::Simulation<2> exo;
    place_exo_disks(p, integration, radii, rng, exo);
    done(timed_stage("place exo-disks (" +
                       std::to_string(exo.particles.n_bodies()) + ")",
                     t0));
    t0                     = Clock::now();
    const unsigned long n0 = exo.n_steps();
    expand_radii(p, radii, exo);
    done(timed_stage("radius expansion", t0, exo.n_steps() - n0));
    settle_and_cycle_exo(p, control, exo, stages);
    t0 = Clock::now();
    const std::string grains =
      replace_exo_disks_by_grains(p, gparams, integration, exo, rng, sp);
    done(timed_stage(grains, t0));
    return stages;
  }

  PipelineStage
  cycle_specimen_grains(const SpecimenParameters &p,
                        const StageControl       &control,
                        Specimen                 &sp)
  {
    dem::Simulation<2>        &sim = sp.sim;
    std::vector<PipelineStage> stages;
    // --- 5. cycling to equilibrium at the preparation stress
    // -------------------
    stages.push_back(cycle_at_preparation_stress(
      sim, "cycle grains at preparation stress", p, control));
    report(stages.back(), control.progress);
    sp.bonds_broken_in_preparation = sim.bonds()->n_broken();
    return stages.back();
  }

  std::vector<PipelineStage>
  make_specimen(const SpecimenParameters    &p,
                const GrainSceneParameters  &gparams,
                const IntegrationParameters &integration,
                const std::string           &directory,
                const std::uint64_t          seed,
                const StageControl          &control,
                Specimen                    &sp)
  {
    auto stages = make_specimen_grains(
      p, gparams, integration, directory, seed, control, sp);
    if (p.source == "generate")
      stages.push_back(cycle_specimen_grains(p, control, sp));
    return stages;
  }

  void
  Specimen::save(const std::string &path) const
  {
    std::ofstream out(path);
    out << std::setprecision(17);
    out << "rockfill-specimen 1\n";
    out << "cell " << width << ' ' << height << ' ' << density << '\n';
    out << "walls " << sim.walls.size() << '\n';
    for (const auto &w : sim.walls)
      out << w.a.x() << ' ' << w.a.y() << ' ' << w.b.x() << ' ' << w.b.y()
          << '\n';
    out << "grains " << exo_radii.size() << '\n';
    for (const double r : exo_radii)
      out << r << '\n';
    const auto &p = sim.particles;
    out << "bodies " << p.n_bodies() << '\n';
    for (unsigned b = 0; b < p.n_bodies(); ++b)
      {
        out << p.x[b].x() << ' ' << p.x[b].y() << ' ' << p.q[b] << ' '
            << p.v[b].x() << ' ' << p.v[b].y() << ' ' << p.w[b] << ' '
            << p.n_members_of(b) << ' ' << body_grain[b] << '\n';
        for (unsigned m = p.member_begin[b]; m < p.member_begin[b + 1]; ++m)
          out << p.offset[m].x() << ' ' << p.offset[m].y() << ' ' << p.radius[m]
              << '\n';
      }
    const auto *bonds = sim.bonds();
    out << "bonds " << (bonds ? bonds->size() : 0u) << '\n';
    if (bonds)
      for (unsigned k = 0; k < bonds->size(); ++k)
        out << bonds->a[k] << ' ' << bonds->b[k] << ' '
            << bonds->section[k].radius << ' ' << bonds->kn[k] << ' '
            << bonds->ks[k] << ' ' << bonds->sigma_c[k] << ' '
            << bonds->tau_c[k] << ' ' << bonds->load[k].fn << ' '
            << bonds->load[k].fs << ' ' << bonds->load[k].m << ' '
            << static_cast<int>(bonds->state[k]) << ' ' << bonds->grain[k]
            << '\n';
    out << "broken_in_preparation " << bonds_broken_in_preparation << "\nend\n";
    if (!out)
      throw std::runtime_error("cannot write the specimen to '" + path + "'");
  }
} // namespace rockfill::cases
