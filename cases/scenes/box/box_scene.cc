// The `box` scene: settle under gravity, compress with the top wall.
#include <cases/input/parameter_binding.h>
#include <cases/io/csv.h>
#include <cases/scenes/box/box_scene.h>

#include <cases/input/input_error.h>
#include <cases/io/plot.h>
#include <cases/run/stage_runner.h>

#include <dem/builders/packing.h>
#include <dem/io/vtk_writer.h>

#include <deal.II/base/timer.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <random>
#include <sstream>

namespace rockfill::cases
{
  using dealii::ParameterHandler;
  namespace Patterns = dealii::Patterns;

  namespace
  {
    enum WallIndex
    {
      bottom = 0,
      right  = 1,
      top    = 2,
      left   = 3
    };

    const std::vector<std::string> base_columns  = {"time_s",
                                                    "step",
                                                    "stage",
                                                    "top_wall_y_m",
                                                    "top_wall_stress_Pa",
                                                    "bottom_wall_stress_Pa",
                                                    "left_wall_stress_Pa",
                                                    "right_wall_stress_Pa",
                                                    "void_ratio",
                                                    "kinetic_energy_J",
                                                    "unbalanced_ratio",
                                                    "n_contacts",
                                                    "coordination_number",
                                                    "time_step_s"};
    const std::vector<std::string> grain_columns = {"broken_bonds",
                                                    "broken_bond_fraction",
                                                    "n_fragments"};
  } // namespace

  void
  BoxScene::declare_parameters(ParameterHandler &prm)
  {
    p_.contact.declare(prm);
    p_.integration.declare(prm);

    prm.enter_subsection("box");
    bind_parameter(prm,
                   "width",
                   p_.width,
                   "Inner width of the box (m); walls at x = 0 and x = width",
                   Patterns::Double(1e-4, 1e3));
    bind_parameter(prm,
                   "height",
                   p_.height,
                   "Inner height of the box (m); floor at y = 0. 0 = the "
                   "packing file's 'top_wall' header value",
                   Patterns::Double(0.0, 1e3));
    prm.leave_subsection();
    p_.wall.declare(prm, "walls", "member-wall contacts");
    p_.grains.declare(prm);

    prm.enter_subsection("packing");
    bind_parameter(prm,
                   "source",
                   p_.source,
                   "random: disks placed at random without overlap; file: "
                   "read from 'file' (one 'x y r' per line, m)",
                   Patterns::Selection("random|file"));
    bind_parameter(prm,
                   "file",
                   p_.file,
                   "Packing file (source = file), relative to the scene "
                   "file's folder",
                   Patterns::Anything());
    bind_parameter(prm,
                   "number of disks",
                   p_.n_disks,
                   "Number of disks (source = random)",
                   Patterns::Integer(1, 10000000));
    bind_parameter(prm,
                   "minimum radius",
                   p_.r_min,
                   "Smallest disk radius (m); radii uniform in [min, max]",
                   Patterns::Double(1e-6, 10.0));
    bind_parameter(prm,
                   "maximum radius",
                   p_.r_max,
                   "Largest disk radius (m)",
                   Patterns::Double(1e-6, 10.0));
    bind_parameter(prm,
                   "density",
                   p_.density,
                   "Density of the disks (kg/m^3); mass rho pi r^2 t, t = 1 m",
                   Patterns::Double(1.0, 1e5));
    bind_parameter(prm,
                   "fill height",
                   p_.fill_height,
                   "Height of the region the random disks are placed in "
                   "(m); 0 = the box height",
                   Patterns::Double(0.0, 1e3));
    prm.leave_subsection();

    prm.enter_subsection("settle");
    bind_parameter(prm,
                   "max duration",
                   p_.settle_duration,
                   "Longest settling time (simulated s); 0 = no limit",
                   Patterns::Double(0.0, 1e6));
    bind_parameter(prm,
                   "max steps",
                   p_.settle_steps,
                   "Most settling steps; 0 = no limit",
                   Patterns::Integer(0));
    bind_parameter(prm,
                   "unbalanced ratio tolerance",
                   p_.settle_ratio,
                   "Settling ends when the mean unbalanced force over the "
                   "mean contact force is below this; 0 = run to the limit",
                   Patterns::Double(0.0, 1.0));
    bind_parameter(prm,
                   "lower top wall",
                   p_.lower_top_wall,
                   "Before compression, move the top wall down onto the "
                   "packing's surface",
                   Patterns::Bool());
    prm.leave_subsection();

    prm.enter_subsection("compression");
    bind_parameter(prm,
                   "mode",
                   p_.mode,
                   "servo: the top wall is servo-controlled to the target "
                   "stress; velocity: it moves down at 'velocity'",
                   Patterns::Selection("servo|velocity"));
    bind_parameter(prm,
                   "target stress",
                   p_.target_stress,
                   "Servo target of the top-wall stress (Pa)",
                   Patterns::Double(0.0, 1e10));
    bind_parameter(prm,
                   "stress tolerance",
                   p_.stress_tolerance,
                   "Servo stage ends when |stress/target - 1| is below "
                   "this and the unbalanced ratio below its tolerance",
                   Patterns::Double(1e-6, 1.0));
    bind_parameter(prm,
                   "unbalanced ratio tolerance",
                   p_.compression_ratio,
                   "Equilibrium tolerance of the servo stage",
                   Patterns::Double(0.0, 1.0));
    bind_parameter(prm,
                   "gain factor",
                   p_.gain,
                   "Servo gain alpha: v = alpha (F_target - F)/(K dt)",
                   Patterns::Double(1e-6, 1.0));
    bind_parameter(prm,
                   "max speed",
                   p_.max_speed,
                   "Servo speed cap (m/s)",
                   Patterns::Double(1e-9, 100.0));
    bind_parameter(prm,
                   "velocity",
                   p_.velocity,
                   "Downward speed of the top wall (m/s, velocity mode)",
                   Patterns::Double(0.0, 100.0));
    bind_parameter(prm,
                   "max duration",
                   p_.compression_duration,
                   "Longest compression time (simulated s); 0 = no limit",
                   Patterns::Double(0.0, 1e6));
    bind_parameter(prm,
                   "max steps",
                   p_.compression_steps,
                   "Most compression steps; 0 = no limit",
                   Patterns::Integer(0));
    prm.leave_subsection();

    prm.enter_subsection("recording");
    bind_parameter(prm,
                   "rows per stage",
                   p_.rows_per_stage,
                   "History rows recorded per stage (evenly in time over "
                   "the stage's limit)",
                   Patterns::Integer(1, 1000000));
    prm.leave_subsection();
  }

  void
  BoxScene::parse_parameters(ParameterHandler &)
  {
    ErrorList errors;
    errors.collect([&] { p_.grains.check(); });

    // cross-checks
    if (p_.r_min > p_.r_max)
      errors.add(
        "packing/minimum radius = " + std::to_string(p_.r_min) +
        " is larger than packing/maximum radius = " + std::to_string(p_.r_max));
    if (2.0 * p_.r_max >= p_.width)
      errors.add("packing/maximum radius = " + std::to_string(p_.r_max) +
                 " m: a disk of that radius is not narrower than box/width = " +
                 std::to_string(p_.width) + " m; allowed: 2 r_max < width");
    if (p_.source == "random" && p_.height > 0.0)
      {
        // the disks' area, each at least pi r_min^2 t, against the region
        // they are placed in: a random (non-overlapping) placement in 2D
        // cannot exceed the densest random packing of disks, about 0.82
        // (Berryman 1983); above it no placement can succeed
        const double fill   = p_.fill_height > 0 ? p_.fill_height : p_.height;
        const double solids = p_.n_disks * M_PI * p_.r_min * p_.r_min;
        const double region = p_.width * fill;
        if (solids > 0.82 * region)
          errors.add("packing/number of disks = " + std::to_string(p_.n_disks) +
                     ": even at packing/minimum radius they cover " +
                     std::to_string(solids / region) +
                     " of the box/width x fill height region; allowed: at most "
                     "0.82 (random close packing of disks)");
      }
    if (p_.source == "file" && p_.file.empty())
      errors.add("packing/file is empty but packing/source = file");
    if (p_.source == "random" && p_.height == 0.0)
      errors.add("box/height = 0 (take it from the packing file) needs "
                 "packing/source = file");
    if (p_.fill_height > p_.height && p_.height > 0.0)
      errors.add("packing/fill height = " + std::to_string(p_.fill_height) +
                 " m is above box/height = " + std::to_string(p_.height) +
                 " m");
    if (p_.settle_duration == 0.0 && p_.settle_steps == 0)
      errors.add("settle: max duration and max steps are both 0 (no limit); "
                 "set one of them");
    if (p_.compression_duration == 0.0 && p_.compression_steps == 0)
      errors.add("compression: max duration and max steps are both 0 (no "
                 "limit); set one of them");
    if (p_.mode == "servo" && p_.target_stress <= 0.0)
      errors.add("compression/target stress must be > 0 in servo mode");
    errors.throw_if_any();
  }

  void
  BoxScene::prepare(const SceneInfo &info)
  {
    info_         = info;
    double height = p_.height;

    dem::Packing<2> pack;
    try
      {
        if (p_.source == "file")
          {
            const std::string path = info.resolve(p_.file);
            pack                   = dem::read_packing_file(path);
            if (height == 0.0)
              {
                const auto it = pack.header.find("top_wall");
                if (it == pack.header.end())
                  throw InputError("box/height = 0 but packing file '" + path +
                                   "' has no '# top_wall' header");
                height = std::stod(it->second);
              }
          }
        else
          {
            const double fill = p_.fill_height > 0 ? p_.fill_height : height;
            pack              = dem::random_packing(p_.n_disks,
                                       p_.r_min,
                                       p_.r_max,
                                       dem::Vec<2>(0.0, 0.0),
                                       dem::Vec<2>(p_.width, fill),
                                       info.seed);
          }
      }
    catch (const dem::PackingError &e)
      {
        throw InputError(std::string("packing: ") + e.what());
      }
    p_.height = height;
    for (std::size_t i = 0; i < pack.radii.size(); ++i)
      {
        const auto  &c = pack.centres[i];
        const double r = pack.radii[i];
        // a settled packing touches the walls: allow an overlap with a
        // wall of up to half the radius, not more
        const double slack = 0.5 * r;
        if (c.x() - r < -slack || c.x() + r > p_.width + slack ||
            c.y() - r < -slack || c.y() + r > height + slack)
          {
            std::ostringstream msg;
            msg << "packing: disk " << i + 1 << " at (" << c.x() << ", "
                << c.y() << ") with radius " << r
                << " m is not inside the box (half a radius of overlap "
                   "allowed) [0, "
                << p_.width << "] x [0, " << height << "] m";
            throw InputError(msg.str());
          }
        if (!p_.grains.enabled)
          {
            sim_.particles.add_disk(c, r, p_.density);
            solid_area_ += M_PI * r * r;
          }
      }
    if (p_.grains.enabled)
      make_grains(pack, info);

    // counter-clockwise box: each wall's normal points inside
    const dem::Vec<2> corner[4] = {{0.0, 0.0},
                                   {p_.width, 0.0},
                                   {p_.width, height},
                                   {0.0, height}};
    const char       *names[4]  = {"bottom", "right", "top", "left"};
    for (int k = 0; k < 4; ++k)
      {
        dem::Wall<2> w;
        w.name = names[k];
        w.a    = corner[k];
        w.b    = corner[(k + 1) % 4];
        w.set_contact_law(p_.wall.law);
        sim_.walls.push_back(w);
      }
    sim_.contact  = p_.contact.law();
    sim_.settings = p_.integration.settings();
    try
      {
        sim_.initialise();
      }
    catch (const dem::SimulationError &e)
      {
        throw InputError(std::string("integration/time step: ") + e.what());
      }
  }

  void
  BoxScene::make_grains(const dem::Packing<2> &pack, const SceneInfo &info)
  {
    // one seed per grain, derived from the scene seed (same seed, same
    // grains); a random orientation per grain
    std::mt19937_64                        rng(info.seed);
    std::uniform_real_distribution<double> turn(0.0, 2.0 * M_PI);
    const auto                             sampler =
      p_.grains.strength_sampler(info.seed + 0x9e3779b97f4a7c15ULL);
    std::vector<unsigned> body_grain;
    try
      {
        for (std::size_t i = 0; i < pack.radii.size(); ++i)
          {
            const std::uint64_t grain_seed = rng();
            const double        angle      = turn(rng);
            const auto          g =
              dem::build_grain(pack.radii[i], p_.grains.builder, grain_seed);
            const double bond_radius = p_.grains.radius_multiplier *
                                       p_.grains.builder.member_ratio *
                                       pack.radii[i];
            grains_.push_back(
              dem::add_grain(sim_,
                             g,
                             pack.centres[i],
                             angle,
                             p_.density,
                             p_.grains.bond_properties(bond_radius),
                             i,
                             sampler));
            clumps_outside_ += g.n_clumps_outside(p_.grains.builder);
            body_grain.resize(sim_.particles.n_bodies(), i);
            for (const double r : g.radii)
              solid_area_ += M_PI * r * r;
          }
      }
    catch (const std::invalid_argument &e)
      {
        throw InputError(std::string("grains: ") + e.what());
      }
    if (p_.grains.track_fragments)
      {
        fragments_ = std::make_unique<dem::FragmentTracker>(sim_.particles,
                                                            sim_.bonds(),
                                                            body_grain);
        sim_.end_of_step_hooks.push_back([this](dem::Simulation<2> &s) {
          if (!s.newly_broken_bonds().empty())
            fragments_->update(s.bonds(), s.n_steps());
        });
      }
  }

  std::vector<std::string>
  BoxScene::history_columns() const
  {
    std::vector<std::string> c = base_columns;
    if (p_.grains.enabled)
      c.insert(c.end(), grain_columns.begin(), grain_columns.end());
    return c;
  }

  double
  BoxScene::void_ratio() const
  {
    // e = (A_box - A_s)/A_s, solids = total disk area (docs/physics.md §4)
    const double h     = sim_.walls[top].a.y() - sim_.walls[bottom].a.y();
    const double a_box = p_.width * h;
    return (a_box - solid_area_) / solid_area_;
  }

  double
  BoxScene::lateral_stress(const unsigned wall) const
  {
    // normal force over the specimen height (not the wall's length, which
    // may reach above the top wall), per thickness t = 1 m
    const double h = sim_.walls[top].a.y() - sim_.walls[bottom].a.y();
    return sim_.walls[wall].normal_force() / (h * dem::thickness_2d);
  }

  std::vector<double>
  BoxScene::history_row(const unsigned stage) const
  {
    const auto         &d = sim_.diagnostics();
    std::vector<double> row{sim_.time(),
                            static_cast<double>(sim_.n_steps()),
                            static_cast<double>(stage),
                            sim_.walls[top].a.y(),
                            sim_.walls[top].stress(),
                            sim_.walls[bottom].stress(),
                            lateral_stress(left),
                            lateral_stress(right),
                            void_ratio(),
                            d.kinetic_energy,
                            d.unbalanced_ratio,
                            static_cast<double>(d.n_contacts),
                            2.0 * d.n_contacts / sim_.particles.n_bodies(),
                            sim_.time_step()};
    if (p_.grains.enabled)
      {
        const auto  *b      = sim_.bonds();
        const double broken = b ? static_cast<double>(b->n_broken()) : 0.0;
        row.push_back(broken);
        row.push_back(b && b->size() > 0 ? broken / b->size() : 0.0);
        row.push_back(fragments_ ? fragments_->n_fragments() : std::nan(""));
      }
    return row;
  }

  void
  BoxScene::run(RunContext &ctx)
  {
    dealii::TimerOutput timer(MPI_COMM_SELF,
                              std::cout,
                              dealii::TimerOutput::never,
                              dealii::TimerOutput::wall_times);
    CsvTable            history(history_columns()), stages(history_columns());
    CsvTable            psd({"stage", "size_m", "mass_fraction_passing"});
    SnapshotSeries members("members"), contacts("contacts"), walls("walls"),
      bonds("bonds");
    auto snapshot = [&]() {
      dealii::TimerOutput::Scope scope(timer, "output");
      members.add(ctx.output, sim_.time(), [&](std::ostream &o) {
        dem::write_members_vtu(o, sim_.particles);
      });
      const auto c = sim_.contacts();
      contacts.add(ctx.output, sim_.time(), [&](std::ostream &o) {
        dem::write_contacts_vtu(o, sim_.particles, c);
      });
      walls.add(ctx.output, sim_.time(), [&](std::ostream &o) {
        dem::write_walls_vtu(o, sim_.walls);
      });
      if (sim_.bonds())
        bonds.add(ctx.output, sim_.time(), [&](std::ostream &o) {
          dem::write_bonds_vtu(o, sim_.particles, *sim_.bonds());
        });
    };
    auto record_psd = [&](const unsigned stage) {
      if (!fragments_)
        return;
      for (const auto &pt : dem::particle_size_distribution(
             fragments_->fragments(sim_.particles)))
        psd.add_row({static_cast<double>(stage), pt.size, pt.fraction_passing});
    };
    record_psd(0);
    JsonNode stage_list = ctx.summary["stages"];
    stage_list.assign(Json::array());
    snapshot();

    // history rows evenly over the stage's limit
    auto recorder = [&](const StageLimits &lim, const unsigned stage) {
      const double dt = sim_.time_step();
      const double t_limit =
        lim.max_duration > 0 ? lim.max_duration : lim.max_steps * dt;
      const double s_limit  = lim.max_steps > 0 ? lim.max_steps * dt : t_limit;
      const double span     = std::min(t_limit, s_limit);
      const double interval = span / p_.rows_per_stage;
      auto         next     = std::make_shared<double>(sim_.time());
      auto         wants    = [this, next](const dem::Simulation<2> &s) {
        return s.time() + 0.5 * s.time_step() >= *next;
      };
      auto record =
        [this, next, interval, stage, &history](dem::Simulation<2> &s) {
          history.add_row(history_row(stage));
          *next = s.time() + interval;
        };
      return std::make_pair(wants, record);
    };

    // --- stage 1: settle ------------------------------------------------
    StageOutcome settle;
    {
      dealii::TimerOutput::Scope scope(timer, "settle");
      const StageLimits          lim{p_.settle_duration, p_.settle_steps};
      auto [wants, record] = recorder(lim, 0);
      const double tol     = p_.settle_ratio;
      settle               = run_stage(
        sim_,
        "settle",
        lim,
        100,
        "unbalanced ratio below " + std::to_string(tol),
        [tol](const dem::Simulation<2> &s) {
          return tol > 0 && s.diagnostics().unbalanced_ratio < tol;
        },
        wants,
        record,
        ctx.control(),
        tol > 0);
      sim_.request_diagnostics();
      sim_.step();
      stages.add_row(history_row(0));
      record_psd(1);
    }
    stage_list.push(settle.to_json());
    snapshot();

    // --- stage 2: compression by the top wall -----------------------------
    dem::Wall<2> &tw = sim_.walls[top];
    if (p_.lower_top_wall)
      {
        double y_max = 0.0;
        for (unsigned m = 0; m < sim_.particles.n_members(); ++m)
          y_max = std::max(y_max,
                           sim_.particles.mx[m].y() + sim_.particles.radius[m]);
        const double shift = (y_max + 0.05 * p_.r_max) - tw.a.y();
        if (shift < 0.0)
          {
            tw.a.y() += shift;
            tw.b.y() += shift;
            // side walls end at the top wall (left runs top -> bottom)
            sim_.walls[right].b.y() = tw.a.y();
            sim_.walls[left].a.y()  = tw.a.y();
          }
      }
    if (p_.mode == "servo")
      {
        tw.motion        = dem::WallMotion::servo;
        tw.target_stress = p_.target_stress;
        tw.gain_factor   = p_.gain;
        tw.max_speed     = p_.max_speed;
      }
    else
      tw.velocity = p_.velocity * tw.normal();
    const double  y_start = tw.a.y();
    StageOutcome  compression;
    double        sum_contacts = 0.0;
    unsigned long n_samples    = 0;
    {
      dealii::TimerOutput::Scope scope(timer, "compression");
      const StageLimits lim{p_.compression_duration, p_.compression_steps};
      auto [wants, record0] = recorder(lim, 1);
      auto record = [&, rec = record0](dem::Simulation<2> &s) mutable {
        rec(s);
        const auto &d = s.diagnostics();
        sum_contacts +=
          (2.0 * d.n_contacts + d.n_wall_contacts) / s.particles.n_members();
        ++n_samples;
      };
      const double target = p_.target_stress, stol = p_.stress_tolerance,
                   rtol = p_.compression_ratio;
      const bool servo  = p_.mode == "servo";
      compression       = run_stage(
        sim_,
        "compression",
        lim,
        servo ? 100 : 0,
        "stress within tolerance and unbalanced ratio below tolerance",
        [&, target, stol, rtol](const dem::Simulation<2> &s) {
          return std::abs(s.walls[top].stress() / target - 1.0) < stol &&
                 s.diagnostics().unbalanced_ratio < rtol;
        },
        wants,
        record,
        ctx.control(),
        servo);
      sim_.request_diagnostics();
      sim_.step();
      stages.add_row(history_row(1));
      record_psd(2);
    }
    stage_list.push(compression.to_json());
    snapshot();

    // --- results ----------------------------------------------------------
    {
      dealii::TimerOutput::Scope scope(timer, "output");
      ctx.output.write("history.csv",
                       [&](std::ostream &o) { history.write(o); });
      ctx.output.write("stages.csv", [&](std::ostream &o) { stages.write(o); });
      if (fragments_)
        ctx.output.write("psd.csv", [&](std::ostream &o) { psd.write(o); });
      if (ctx.info.plots)
        {
          std::string msg;
          bool        ok = true;
          PlotSpec    stress{"wall_stresses.png",
                          "Wall stresses",
                          "time (s)",
                          "stress (Pa)",
                          {}};
          for (const auto &[col, label] :
               std::vector<std::pair<std::string, std::string>>{
                 {"top_wall_stress_Pa", "top"},
                 {"bottom_wall_stress_Pa", "bottom"},
                 {"left_wall_stress_Pa", "left"},
                 {"right_wall_stress_Pa", "right"}})
            stress.series.push_back({"history.csv", "time_s", col, label});
          ok = ok && make_plot(ctx.output, stress, msg);
          PlotSpec voids{"void_ratio.png",
                         "Void ratio (solids = disk area)",
                         "time (s)",
                         "void ratio",
                         {}};
          voids.series.push_back({"history.csv", "time_s", "void_ratio", "e"});
          ok = ok && make_plot(ctx.output, voids, msg);
          PlotSpec energy{"equilibrium.png",
                          "Kinetic energy and unbalanced ratio",
                          "time (s)",
                          "J  /  -",
                          {}};
          energy.log_y = true;
          energy.series.push_back({"history.csv",
                                   "time_s",
                                   "kinetic_energy_J",
                                   "kinetic energy (J)"});
          energy.series.push_back(
            {"history.csv", "time_s", "unbalanced_ratio", "unbalanced ratio"});
          ok = ok && make_plot(ctx.output, energy, msg);
          if (!ok)
            ctx.summary["warnings"].push(msg);
        }
    }

    JsonNode r = ctx.results();
    sim_.request_diagnostics();
    sim_.step();
    const auto &d = sim_.diagnostics();
    r.set("top_wall_stress_Pa", tw.stress());
    r.set("bottom_wall_stress_Pa", sim_.walls[bottom].stress());
    r.set("left_wall_stress_Pa", lateral_stress(left));
    r.set("right_wall_stress_Pa", lateral_stress(right));
    r.set("top_wall_displacement_m", tw.a.y() - y_start);
    r.set("top_wall_contacts", tw.n_contacts);
    r.set("void_ratio", void_ratio());
    r.set("kinetic_energy_J", d.kinetic_energy);
    r.set("unbalanced_ratio", d.unbalanced_ratio);
    r.set("coordination_number",
          2.0 * d.n_contacts / sim_.particles.n_bodies());
    r.set("settle_reached_equilibrium", settle.criterion_met);
    r.set("compression_reached_target", compression.criterion_met);
    if (!settle.criterion_met && p_.settle_ratio > 0)
      ctx.summary["warnings"].push("settle stage ended by its limit (" +
                                   settle.end_reason +
                                   ") before the equilibrium criterion held");
    if (!compression.criterion_met && p_.mode == "servo")
      ctx.summary["warnings"].push(
        "compression stage ended by its limit (" + compression.end_reason +
        ") before the target stress and equilibrium held");

    JsonNode tp = r["throughput"];
    tp.set("stage", "compression");
    tp.set("members", sim_.particles.n_members());
    tp.set("steps", compression.steps);
    tp.set("wall_clock_s", compression.wall_seconds);
    tp.set("member_steps_per_second",
           compression.wall_seconds > 0 ?
             sim_.particles.n_members() *
               static_cast<double>(compression.steps) /
               compression.wall_seconds :
             0.0);
    tp.set("mean_contacts_per_member",
           n_samples > 0 ? sum_contacts / n_samples : 0.0);

    JsonNode counts = ctx.summary["counts"];
    counts.set("bodies", sim_.particles.n_bodies());
    counts.set("members", sim_.particles.n_members());
    counts.set("walls", static_cast<unsigned>(sim_.walls.size()));
    if (p_.grains.enabled)
      {
        counts.set("grains", static_cast<unsigned>(grains_.size()));
        counts.set("clumps", sim_.particles.n_bodies());
        counts.set("clumps_outside_size_tolerance", clumps_outside_);
        counts.set("bonds", sim_.bonds()->size());
        counts.set("broken_bonds", sim_.bonds()->n_broken());
        if (fragments_)
          counts.set("fragments", fragments_->n_fragments());
      }
    counts.set("contacts", d.n_contacts);
    counts.set("wall_contacts", d.n_wall_contacts);
    counts.set("steps", sim_.n_steps());
    counts.set("neighbor_list_builds", sim_.neighbors().n_builds());
    counts.set("time_step_s", sim_.time_step());
    counts.set("critical_time_step_s", sim_.critical_step().dt);

    JsonNode t = ctx.summary["timings_s"];
    for (const auto &[section, seconds] :
         timer.get_summary_data(dealii::TimerOutput::total_wall_time))
      t.set(section, seconds);
    JsonNode prof = ctx.summary["step_profile_s"];
    for (unsigned k = 0; k < dem::StepProfile::n_phases; ++k)
      prof.set(dem::StepProfile::name(k), sim_.profile().seconds[k]);
  }
} // namespace rockfill::cases
