// The oedometer test's flow (the source paper's §3.3-3.4): the specimen,
// the test properties and cell, the loading schedule, the outputs.
#include <cases/scenes/oedometer/oedometer_scene.h>

#include <cases/run/checkpointing.h>
#include <cases/run/output_checks.h>

#include <dem/io/checkpoint.h>
#include <dem/io/model_check.h>
#include <dem/io/vtk_writer.h>

#include <boost/archive/binary_iarchive.hpp>
#include <boost/archive/binary_oarchive.hpp>
#include <boost/serialization/set.hpp>
#include <boost/serialization/string.hpp>
#include <boost/serialization/utility.hpp>
#include <boost/serialization/vector.hpp>

#include <chrono>
#include <cstdio>
#include <sstream>

namespace rockfill::cases
{
  /// A pipeline stage's record in run checkpoints.
  template <class Archive>
  void
  serialize(Archive &ar, PipelineStage &s, const unsigned int)
  {
    ar &s.name &s.wall_seconds &s.steps &s.criterion_met &s.note;
  }

  OedometerScene::OedometerScene(std::unique_ptr<OedometerCell> cell)
      : cell_(std::move(cell))
  {
  }

  OedometerScene::Records::Records(const std::vector<std::string> &columns)
      : history(columns)
      , stages(columns)
      , psd({"stage", "target_stress_Pa", "size_m", "mass_fraction_passing"})
  {
  }

  void
  OedometerScene::declare_parameters(dealii::ParameterHandler &prm)
  {
    p_.declare(prm);
    cell_->declare_parameters(prm);
  }

  void
  OedometerScene::parse_parameters(dealii::ParameterHandler &prm)
  {
    ErrorList errors;
    p_.parse(errors);
    cell_->parse_parameters(prm, errors);
    errors.throw_if_any();
  }

  CellSettings
  OedometerScene::cell_settings() const
  {
    const LoadingParameters &l = p_.loading;
    CellSettings             s;
    s.both_platens       = l.both_platens;
    s.gain               = l.gain;
    s.max_speed          = l.max_speed;
    s.servo_response     = l.servo_response;
    s.stress_tolerance   = l.stress_tolerance;
    s.ratio_tolerance    = l.ratio_tolerance;
    s.max_stage_duration = l.max_stage_duration;
    s.prep_stress        = p_.specimen.prep.stress;
    s.wall_law           = p_.walls.law;
    return s;
  }

  void
  OedometerScene::prepare(const SceneInfo &info)
  {
    info_ = info;
    cell_->attach(specimen_, cell_settings());
    if (p_.specimen.source == "file")
      {
        // read now: a bad file is bad input (nothing written yet)
        pipeline_ = make_specimen(p_.specimen,
                                  p_.grains,
                                  p_.integration,
                                  info.directory,
                                  info.seed,
                                  StageControl{info.progress, nullptr, {}},
                                  specimen_);
      }
  }

  void
  OedometerScene::run(RunContext &ctx)
  {
    // a stop leaves no writer behind that points into this run
    struct WriterGuard
    {
      Checkpointing *c;
      ~WriterGuard()
      {
        if (c)
          c->writer = nullptr;
      }
    } writer_guard{ctx.checkpoints};
    records_ = std::make_unique<Records>(all_columns());
    restore_or_start(ctx);
    if (at_.phase == 0)
      {
        make_the_specimen(ctx);
        start_the_test(ctx);
      }
    const unsigned peak_stage = run_schedule(ctx);
    write_outputs(ctx, peak_stage);
    write_results(ctx, peak_stage);
    cell_->finish(ctx, peak_stage);
  }

  /// The run's state beyond the DEM model: where it is, the specimen, the
  /// tables and snapshot series so far. A stage's model and servo flags
  /// are kept by the stage cursor.
  template <class Archive>
  void
  OedometerScene::serialize_state(Archive &ar, RunContext &ctx)
  {
    ar &at_.phase &at_.stage &at_.next_record &at_.e0 &at_.chains_left;
    ar &at_.h0 &at_.exo_area &at_.member_area &at_.broken_at_start;
    ar &specimen_.width &specimen_.height &specimen_.density;
    ar &specimen_.exo_radii &specimen_.body_grain;
    ar &specimen_.bonds_broken_in_preparation &specimen_.sim;
    ar                                        &pipeline_;
    Records                                   &r = *records_;
    for (CsvTable *t : {&r.history, &r.stages, &r.psd})
      {
        auto rows = t->rows();
        ar  &rows;
        if constexpr (Archive::is_loading::value)
          for (auto &row : rows)
            t->add_row(std::move(row));
      }
    for (SnapshotSeries *series : {&r.members, &r.contacts, &r.bonds, &r.walls})
      ar & series->entries();
    bool has_fragments = fragments_ != nullptr;
    ar  &has_fragments;
    if (has_fragments)
      {
        if (!fragments_)
          fragments_ =
            std::make_unique<dem::FragmentTracker>(specimen_.sim.particles,
                                                   specimen_.sim.bonds(),
                                                   specimen_.body_grain);
        ar &*fragments_;
      }
    std::vector<std::string> written = ctx.output.written();
    ar                      &written;
    for (const auto &w : written)
      ctx.output.add_written(w);
  }

  void
  OedometerScene::enable_checkpoints(RunContext &ctx)
  {
    if (!ctx.checkpoints)
      return;
    ctx.checkpoints->writer = [this, &ctx](std::ostream &out) {
      boost::archive::binary_oarchive ar(out);
      serialize_state(ar, ctx);
      std::ostringstream cell;
      cell_->save(cell);
      std::string c = cell.str();
      ar         &c;
    };
  }

  void
  OedometerScene::restore_or_start(RunContext &ctx)
  {
    Checkpointing *ckpt = ctx.checkpoints;
    if (!(ckpt && ckpt->resuming()))
      {
        at_.phase = at_.stage = 0;
        at_.chains_left = std::set<double>(p_.loading.chain_stresses.begin(),
                                           p_.loading.chain_stresses.end());
        return;
      }
    at_.resumed = true;
    try
      {
        std::istringstream              in(ckpt->scene_state());
        boost::archive::binary_iarchive ar(in);
        serialize_state(ar, ctx);
        std::string        c;
        ar                &c;
        std::istringstream cell(c);
        cell_->load(cell, at_.phase == 1);
        // the model between two stages comes from the scene state (a
        // stage's own model is checked by Checkpointing::read())
        dem::check_model(specimen_.sim);
      }
    catch (const std::exception &e)
      {
        // the file's CRC-32 was right: written so by a program that
        // differs from this one, or made by hand
        throw std::runtime_error(
          "checkpoint '" + ckpt->path() +
          "': its scene state cannot be restored: " + e.what());
      }
    ckpt->scene_restored();
    if (fragments_)
      track_fragments();
  }

  void
  OedometerScene::track_fragments()
  {
    specimen_.sim.end_of_step_hooks.push_back([this](dem::Simulation<2> &s) {
      if (!s.newly_broken_bonds().empty())
        fragments_->update(s.bonds(), s.n_steps());
    });
  }

  void
  OedometerScene::make_the_specimen(RunContext &ctx)
  {
    const SpecimenParameters &sp = p_.specimen;
    if (sp.source == "generate")
      {
        // the exo-disk stages are short and not resumable (a stop waits
        // for the grains); the grain cycling is
        if (!at_.resumed)
          pipeline_ = make_specimen_grains(sp,
                                           p_.grains,
                                           p_.integration,
                                           info_.directory,
                                           info_.seed,
                                           ctx.control(),
                                           specimen_);
        enable_checkpoints(ctx);
        pipeline_.push_back(
          cycle_specimen_grains(sp, ctx.control(), specimen_));
        if (ctx.checkpoints)
          ctx.checkpoints->writer = nullptr;
      }
    record_pipeline(ctx);
    if (sp.source == "generate" && p_.loading.save_specimen)
      {
        const std::string path = ctx.output.file("specimen.txt");
        if (!ctx.info.mpi_worker)
          {
            specimen_.save(path + ".tmp");
            std::rename((path + ".tmp").c_str(), path.c_str());
            ctx.output.add_written("specimen.txt");
          }
      }
    at_.exo_area    = specimen_.exo_area();
    at_.member_area = specimen_.member_area();
    write_specimen_summary(ctx);
  }

  void
  OedometerScene::start_the_test(RunContext &ctx)
  {
    auto &sim = specimen_.sim;
    // a specimen file with "bonds 0" is a packing of unbonded grains (a
    // legitimate granular specimen, nothing to crush): the test runs on it
    // with an empty bond set, so that every bond output reads 0
    sim.enable_bonds();
    at_.broken_at_start = sim.bonds()->n_broken();
    switch_to_test_properties();
    cell_->build(ctx);
    at_.h0 = cell_->state().height_m;
    if (p_.grains.track_fragments)
      {
        fragments_ =
          std::make_unique<dem::FragmentTracker>(sim.particles,
                                                 sim.bonds(),
                                                 specimen_.body_grain);
        track_fragments();
      }
    sim.request_diagnostics();
    sim.step();
    const CellState cell0 = cell_->state();
    const double    a0    = cell0.width_m * cell0.height_m;
    at_.e0                = (a0 - at_.exo_area) / at_.exo_area;
    JsonNode specimen     = ctx.summary["specimen"];
    specimen.set("initial_void_ratio", at_.e0);
    specimen.set("initial_void_ratio_members",
                 (a0 - at_.member_area) / at_.member_area);
    specimen.set("initial_height_m", at_.h0);
    JsonNode hum = ctx.results()["humidity"];
    hum.set("relative_humidity_percent", 100.0 * p_.humidity.relative_humidity);
    hum.set("suction_Pa", p_.humidity.suction);
    hum.set("bond_stiffness_N_per_m", p_.humidity.bond_stiffness);

    // stage 0: the specimen under the preparation stress
    snapshot(ctx);
    add_stage_row(0, p_.specimen.prep.stress);
    cell_->stage_end(ctx, 0, p_.specimen.prep.stress);
    ctx.summary["stages"].assign(Json::array());
    at_.next_record = sim.time();
    at_.phase       = 1;
    at_.stage       = 0;
  }

  void
  OedometerScene::switch_to_test_properties()
  {
    auto &sim   = specimen_.sim;
    sim.contact = p_.contact.law();
    for (auto &w : sim.walls)
      w.set_contact_law(p_.walls.law);
    // bonds: the humidity's stiffness (per bond -> per area, dem::
    // per_area_stiffness), the final strengths (optionally random)
    auto       &bonds   = *sim.bonds();
    const auto &g       = p_.grains;
    const auto  sampler = g.strength_sampler(info_.seed ^ 0xb0a7d5ULL);
    for (unsigned k = 0; k < bonds.size(); ++k)
      {
        bonds.kn[k] = bonds.ks[k] =
          dem::per_area_stiffness(p_.humidity.bond_stiffness, bonds.section[k]);
        auto [st, ss]    = sampler ?
                             sampler() :
                             std::make_pair(g.tensile_strength, g.shear_strength);
        bonds.sigma_c[k] = st;
        bonds.tau_c[k]   = ss;
      }
    sim.settings             = p_.integration.settings();
    sim.particles.mass_scale = p_.loading.density_scaling;
    sim.properties_changed();
  }

  unsigned
  OedometerScene::run_schedule(RunContext &ctx)
  {
    const std::vector<double> &stresses = p_.loading.stresses;
    // the peak before the stage to run (a resumed run starts later)
    unsigned peak_stage = 0;
    double   peak       = 0.0;
    for (unsigned k = 0; k < at_.stage && k < stresses.size(); ++k)
      if (stresses[k] > peak)
        {
          peak       = stresses[k];
          peak_stage = k + 1;
        }
    enable_checkpoints(ctx);
    for (; at_.phase == 1 && at_.stage < stresses.size(); ++at_.stage)
      {
        const unsigned k       = at_.stage;
        const bool     loading = stresses[k] > peak;
        if (loading)
          {
            peak       = stresses[k];
            peak_stage = k + 1;
          }
        run_loading_stage(ctx, k, loading);
      }
    return peak_stage;
  }

  void
  OedometerScene::run_loading_stage(RunContext    &ctx,
                                    const unsigned k,
                                    const bool     loading)
  {
    using Clock         = std::chrono::steady_clock;
    auto        &sim    = specimen_.sim;
    const double target = p_.loading.stresses[k];
    char         name[64];
    std::snprintf(name, sizeof name, "stage %u: %.0f kPa", k + 1, target / 1e3);
    const auto t0 = Clock::now();
    const auto st = cell_->run_to_stress(
      name,
      target,
      ctx.control(),
      [&](dem::Simulation<2> &s) {
        records_->history.add_row(measure(k + 1, target));
        at_.next_record = s.time() + p_.loading.history_interval;
      },
      [&](const dem::Simulation<2> &s) { return s.time() >= at_.next_record; });
    at_.loading_steps += st.steps;
    at_.loading_wall += st.wall_seconds;
    sim.request_diagnostics();
    sim.step();
    add_stage_row(k + 1, target);
    if (fragments_)
      write_psd(ctx, k + 1, target);
    snapshot(ctx);
    cell_->stage_end(ctx, k + 1, target);
    record_stage(ctx,
                 k,
                 st,
                 std::chrono::duration<double>(Clock::now() - t0).count());
    // force chains (Figure 7) at the requested loading stages
    for (const double cs : p_.loading.chain_stresses)
      if (loading && std::abs(cs - target) <= 1e-9 * cs &&
          at_.chains_left.count(cs))
        {
          at_.chains_left.erase(cs);
          write_chains(ctx, cs);
        }
  }

  void
  OedometerScene::add_stage_row(const unsigned stage, const double target)
  {
    // the watchdog's last word on the stage: a state that is no longer
    // physical (void ratio <= 0, NaN) stops the run here
    auto &sim = specimen_.sim;
    sim.check_now("at the end of stage " + std::to_string(stage));
    records_->stages.add_row(measure(stage, target));
    require_possible_row(records_->stages.columns(),
                         records_->stages.rows().back(),
                         "at the end of stage " + std::to_string(stage));
  }

  void
  OedometerScene::snapshot(RunContext &ctx)
  {
    auto    &sim = specimen_.sim;
    Records &r   = *records_;
    r.members.add(ctx.output, sim.time(), [&](std::ostream &o) {
      dem::write_members_vtu(o, sim.particles);
    });
    const auto c = sim.contacts();
    r.contacts.add(ctx.output, sim.time(), [&](std::ostream &o) {
      dem::write_contacts_vtu(o, sim.particles, c);
    });
    r.bonds.add(ctx.output, sim.time(), [&](std::ostream &o) {
      dem::write_bonds_vtu(o, sim.particles, *sim.bonds());
    });
    r.walls.add(ctx.output, sim.time(), [&](std::ostream &o) {
      dem::write_walls_vtu(o, sim.walls);
    });
  }
} // namespace rockfill::cases
