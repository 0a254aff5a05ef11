// The `box` scene: the model built from the packing, the settle and the
// compression stages.
#include <cases/scenes/box/box_scene.h>

#include <cases/input/input_error.h>
#include <cases/run/output_checks.h>

#include <dem/builders/packing.h>
#include <dem/io/text_input.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <sstream>

namespace rockfill::cases
{
  namespace
  {
    /// A settled packing touches the walls: a disk may overlap a wall by
    /// up to half its radius, not more.
    void
    check_inside_box(const std::size_t  i,
                     const dem::Vec<2> &c,
                     const double       r,
                     const double       width,
                     const double       height)
    {
      const double slack = 0.5 * r;
      if (c.x() - r < -slack || c.x() + r > width + slack ||
          c.y() - r < -slack || c.y() + r > height + slack)
        {
          std::ostringstream msg;
          msg << "packing: disk " << i + 1 << " at (" << c.x() << ", " << c.y()
              << ") with radius " << r
              << " m is not inside the box (half a radius of overlap "
                 "allowed) [0, "
              << width << "] x [0, " << height << "] m";
          throw InputError(msg.str());
        }
    }

    /// The box height a packing file's `# top_wall H` header gives: one
    /// finite decimal number in box/height's range (0, 1000] m; a NaN or an
    /// absurd height would reach every stress of the run.
    double
    top_wall_height(const std::string &path, const dem::Packing<2> &pack)
    {
      const std::string &text = pack.header.at("top_wall");
      const auto         h    = dem::parse_finite(text);
      if (h && *h > 0.0 && *h <= 1e3)
        return *h;
      throw InputError("packing: " + path + ":" +
                       std::to_string(pack.header_line.at("top_wall")) +
                       ": '# top_wall " + text + "' is not allowed; allowed: " +
                       "one number, the box height in m, 0 < top_wall <= 1000 "
                       "(box/height's range)");
    }

    /// When the next history row is due: rows evenly over the stage's
    /// limit.
    class HistoryClock
    {
    public:
      HistoryClock(const StageLimits        &lim,
                   const dem::Simulation<2> &sim,
                   const unsigned            rows_per_stage)
      {
        const double dt = sim.time_step();
        const double t_limit =
          lim.max_duration > 0 ? lim.max_duration : lim.max_steps * dt;
        const double s_limit = lim.max_steps > 0 ? lim.max_steps * dt : t_limit;
        const double span    = std::min(t_limit, s_limit);
        interval_            = span / rows_per_stage;
        next_                = sim.time();
      }

      bool
      due(const dem::Simulation<2> &s) const
      {
        return s.time() + 0.5 * s.time_step() >= next_;
      }

      void
      recorded(const dem::Simulation<2> &s)
      {
        next_ = s.time() + interval_;
      }

    private:
      double interval_ = 0.0, next_ = 0.0;
    };
  } // namespace

  void
  BoxScene::declare_parameters(dealii::ParameterHandler &prm)
  {
    p_.declare(prm);
  }

  void
  BoxScene::parse_parameters(dealii::ParameterHandler &)
  {
    p_.check();
  }

  void
  BoxScene::prepare(const SceneInfo &info)
  {
    info_                      = info;
    const dem::Packing<2> pack = make_packing(info);
    add_disks(pack);
    if (p_.grains.enabled)
      make_grains(pack, info);
    add_walls();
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

  dem::Packing<2>
  BoxScene::make_packing(const SceneInfo &info)
  {
    double          height = p_.box.height;
    dem::Packing<2> pack;
    try
      {
        if (p_.packing.source == "file")
          {
            const std::string path = info.resolve(p_.packing.file);
            pack                   = dem::read_packing_file(path);
            if (height == 0.0)
              {
                const auto it = pack.header.find("top_wall");
                if (it == pack.header.end())
                  throw InputError("box/height = 0 but packing file '" + path +
                                   "' has no '# top_wall' header");
                height = top_wall_height(path, pack);
              }
          }
        else
          {
            const double fill =
              p_.packing.fill_height > 0 ? p_.packing.fill_height : height;
            pack = dem::random_packing(p_.packing.n_disks,
                                       p_.packing.r_min,
                                       p_.packing.r_max,
                                       dem::Vec<2>(0.0, 0.0),
                                       dem::Vec<2>(p_.box.width, fill),
                                       info.seed);
          }
      }
    catch (const dem::PackingError &e)
      {
        // one line per problem of the file
        std::vector<std::string> lines;
        std::istringstream       text(e.what());
        for (std::string l; std::getline(text, l);)
          lines.push_back("packing: " + l);
        throw InputError(lines);
      }
    p_.box.height = height;
    return pack;
  }

  void
  BoxScene::add_disks(const dem::Packing<2> &pack)
  {
    // every disk outside the box is named (the first 20), not only the first
    std::vector<std::string> outside;
    std::size_t              n_outside = 0;
    for (std::size_t i = 0; i < pack.radii.size(); ++i)
      try
        {
          check_inside_box(
            i, pack.centres[i], pack.radii[i], p_.box.width, p_.box.height);
        }
      catch (const InputError &e)
        {
          if (++n_outside <= 20)
            outside.push_back(e.what());
        }
    if (n_outside > 20)
      outside.push_back("packing: " + std::to_string(n_outside - 20) +
                        " more disk(s) outside the box not shown");
    if (!outside.empty())
      throw InputError(outside);
    for (std::size_t i = 0; i < pack.radii.size(); ++i)
      {
        const auto  &c = pack.centres[i];
        const double r = pack.radii[i];
        if (!p_.grains.enabled)
          {
            sim_.particles.add_disk(c, r, p_.packing.density);
            solid_area_ += M_PI * r * r;
          }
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
            const auto builder = p_.grains.builder_for(2.0 * pack.radii[i]);
            const auto g = dem::build_grain(pack.radii[i], builder, grain_seed);
            const double bond_radius = p_.grains.radius_multiplier *
                                       p_.grains.builder.member_ratio *
                                       pack.radii[i];
            grains_.push_back(
              dem::add_grain(sim_,
                             g,
                             pack.centres[i],
                             angle,
                             p_.packing.density,
                             p_.grains.bond_properties(bond_radius),
                             i,
                             sampler));
            clumps_outside_ += g.n_clumps_outside(builder);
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

  void
  BoxScene::add_walls()
  {
    // counter-clockwise box: each wall's normal points inside
    const double      w = p_.box.width, h = p_.box.height;
    const dem::Vec<2> corner[4] = {{0.0, 0.0}, {w, 0.0}, {w, h}, {0.0, h}};
    const char       *names[4]  = {"bottom", "right", "top", "left"};
    for (int k = 0; k < 4; ++k)
      {
        dem::Wall<2> wall;
        wall.name = names[k];
        wall.a    = corner[k];
        wall.b    = corner[(k + 1) % 4];
        wall.set_contact_law(p_.wall.law);
        sim_.walls.push_back(wall);
      }
  }

  void
  BoxScene::run(RunContext &ctx)
  {
    Records records(history_columns());
    record_psd(records, 0);
    JsonNode stage_list = ctx.summary["stages"];
    stage_list.assign(Json::array());
    write_snapshot(ctx, records);

    const StageOutcome settle = run_settle_stage(ctx, records);
    stage_list.push(settle.to_json());
    write_snapshot(ctx, records);

    if (p_.settle.lower_top_wall)
      lower_top_wall();
    set_top_wall_motion();
    const double       top_wall_start = sim_.walls[top].a.y();
    ContactSamples     samples;
    const StageOutcome compression =
      run_compression_stage(ctx, records, samples);
    stage_list.push(compression.to_json());
    write_snapshot(ctx, records);

    write_tables(ctx, records);
    step_with_diagnostics(); // the final state's diagnostics
    write_results(ctx, settle, compression, top_wall_start, samples);
    write_counts(ctx);
    write_timings(ctx, records);
  }

  StageOutcome
  BoxScene::run_settle_stage(RunContext &ctx, Records &records)
  {
    dealii::TimerOutput::Scope scope(records.timer, "settle");
    const StageLimits          lim{p_.settle.max_duration, p_.settle.max_steps};
    HistoryClock               clock(lim, sim_, p_.recording.rows_per_stage);
    const double               tol = p_.settle.unbalanced_ratio;
    const StageOutcome         out = run_stage(
      sim_,
      "settle",
      lim,
      100,
      "unbalanced ratio below " + std::to_string(tol),
      [tol](const dem::Simulation<2> &s) {
        return tol > 0 && s.diagnostics().unbalanced_ratio < tol;
      },
      [&clock](const dem::Simulation<2> &s) { return clock.due(s); },
      [&](dem::Simulation<2> &s) {
        records.history.add_row(history_row(0));
        clock.recorded(s);
      },
      ctx.control(),
      tol > 0);
    end_stage(records, 0);
    return out;
  }

  void
  BoxScene::lower_top_wall()
  {
    dem::Wall<2> &tw    = sim_.walls[top];
    double        y_max = 0.0;
    for (unsigned m = 0; m < sim_.particles.n_members(); ++m)
      y_max =
        std::max(y_max, sim_.particles.mx[m].y() + sim_.particles.radius[m]);
    const double shift = (y_max + 0.05 * p_.packing.r_max) - tw.a.y();
    if (shift < 0.0)
      {
        tw.a.y() += shift;
        tw.b.y() += shift;
        // side walls end at the top wall (left runs top -> bottom)
        sim_.walls[right].b.y() = tw.a.y();
        sim_.walls[left].a.y()  = tw.a.y();
      }
  }

  void
  BoxScene::set_top_wall_motion()
  {
    dem::Wall<2> &tw = sim_.walls[top];
    if (p_.compression.servo())
      {
        tw.motion        = dem::WallMotion::servo;
        tw.target_stress = p_.compression.target_stress;
        tw.gain_factor   = p_.compression.gain;
        tw.max_speed     = p_.compression.max_speed;
      }
    else
      tw.velocity = p_.compression.velocity * tw.normal();
  }

  StageOutcome
  BoxScene::run_compression_stage(RunContext     &ctx,
                                  Records        &records,
                                  ContactSamples &samples)
  {
    dealii::TimerOutput::Scope scope(records.timer, "compression");
    const StageLimits          lim{p_.compression.max_duration,
                          p_.compression.max_steps};
    HistoryClock               clock(lim, sim_, p_.recording.rows_per_stage);
    const double               target = p_.compression.target_stress,
                 stol                 = p_.compression.stress_tolerance,
                 rtol                 = p_.compression.unbalanced_ratio;
    const bool         servo          = p_.compression.servo();
    const StageOutcome out            = run_stage(
      sim_,
      "compression",
      lim,
      servo ? 100 : 0,
      "stress within tolerance and unbalanced ratio below tolerance",
      [target, stol, rtol](const dem::Simulation<2> &s) {
        return std::abs(s.walls[top].stress() / target - 1.0) < stol &&
               s.diagnostics().unbalanced_ratio < rtol;
      },
      [&clock](const dem::Simulation<2> &s) { return clock.due(s); },
      [&](dem::Simulation<2> &s) {
        records.history.add_row(history_row(1));
        clock.recorded(s);
        const auto &d = s.diagnostics();
        samples.sum +=
          (2.0 * d.n_contacts + d.n_wall_contacts) / s.particles.n_members();
        ++samples.n;
      },
      ctx.control(),
      servo);
    end_stage(records, 1);
    return out;
  }

  void
  BoxScene::step_with_diagnostics()
  {
    sim_.request_diagnostics();
    sim_.step();
  }

  void
  BoxScene::end_stage(Records &records, const unsigned stage)
  {
    step_with_diagnostics();
    // the watchdog's last word on the stage: a state that is no longer
    // physical (void ratio <= 0, NaN) stops the run here
    const std::string when = "at the end of stage " + std::to_string(stage);
    sim_.check_now(when);
    records.stages.add_row(history_row(stage));
    require_possible_row(records.stages.columns(),
                         records.stages.rows().back(),
                         when);
    record_psd(records, stage + 1);
  }
} // namespace rockfill::cases
