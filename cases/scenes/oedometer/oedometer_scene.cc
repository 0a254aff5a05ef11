// The rigid-wall oedometer (the source paper's §3.3-3.4).
#include <cases/input/parameter_binding.h>
#include <cases/scenes/oedometer/oedometer_scene.h>

#include <dem/core/parallel.h>

#include <cases/input/input_error.h>
#include <cases/io/plot.h>
#include <cases/run/checkpointing.h>

#include <dem/io/checkpoint.h>
#include <dem/io/vtk_writer.h>

#include <boost/archive/binary_iarchive.hpp>
#include <boost/archive/binary_oarchive.hpp>
#include <boost/serialization/set.hpp>
#include <boost/serialization/string.hpp>
#include <boost/serialization/utility.hpp>
#include <boost/serialization/vector.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <set>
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

  using dealii::ParameterHandler;
  namespace Patterns = dealii::Patterns;

  namespace
  {
    /// The schedule's order: strictly rising to its peak (loading), then
    /// strictly falling (unloading); chain stresses are loading stages;
    /// the grains' area (each at least pi d_min^2/4) below the densest
    /// random packing of disks, about 0.82 of the cell (Berryman 1983).
    void
    check_schedule_and_specimen(const std::vector<double> &stresses,
                                const std::vector<double> &chains,
                                const SpecimenParameters  &sp,
                                ErrorList                 &errors)
    {
      std::size_t peak = 0;
      for (std::size_t k = 0; k < stresses.size(); ++k)
        if (stresses[k] > stresses[peak])
          peak = k;
      for (std::size_t k = 1; k < stresses.size(); ++k)
        {
          const bool rising = k <= peak;
          if (rising ? !(stresses[k] > stresses[k - 1]) :
                       !(stresses[k] < stresses[k - 1]))
            {
              std::ostringstream m;
              m << "loading/stresses: stage " << k + 1 << " = " << stresses[k]
                << " Pa after " << stresses[k - 1]
                << " Pa is out of order; allowed: "
                << "strictly rising to the peak " << stresses[peak]
                << " Pa (loading), then strictly falling (unloading)";
              errors.add(m.str());
              break;
            }
        }
      for (const double c : chains)
        {
          bool found = false;
          for (std::size_t k = 0; k <= peak && k < stresses.size(); ++k)
            found = found || std::abs(c - stresses[k]) <= 1e-9 * c;
          if (!found)
            {
              std::ostringstream m;
              m << "loading/chain stresses: " << c
                << " Pa is not a loading stage of loading/stresses";
              errors.add(m.str());
            }
        }
      if (sp.source == "generate")
        {
          const double solids = sp.n_grains * M_PI * 0.25 * sp.d_min * sp.d_min;
          const double cell   = sp.width * sp.height;
          if (solids > 0.82 * cell)
            {
              std::ostringstream m;
              m << "specimen/number of grains = " << sp.n_grains
                << ": even at specimen/minimum diameter they cover "
                << solids / cell << " of the " << sp.width << " x " << sp.height
                << " m cell; allowed: at most 0.82 (random close packing of "
                   "disks)";
              errors.add(m.str());
            }
        }
    }

    const std::vector<std::string> columns = {"time_s",
                                              "stage",
                                              "target_stress_Pa",
                                              "top_stress_Pa",
                                              "bottom_stress_Pa",
                                              "axial_strain",
                                              "void_ratio",
                                              "void_ratio_members",
                                              "lateral_stress_Pa",
                                              "K0",
                                              "broken_bonds_percent",
                                              "n_fragments",
                                              "coordination_number",
                                              "unbalanced_ratio",
                                              "kinetic_energy_J"};
  } // namespace

  void
  OedometerScene::declare_parameters(ParameterHandler &prm)
  {
    integration_.declare(prm);
    contact_.declare(prm, "member-member contacts in the test");
    walls_.declare(prm, "walls", "member-wall contacts in the test");
    grains_.declare(prm);
    specimen_p_.declare(prm);
    prm.enter_subsection("humidity");
    bind_parameter(
      prm,
      "relative humidity",
      relative_humidity_percent_,
      "Relative humidity of the test (%); selects the bond stiffness "
      "calibrated for it (grains/bond ... stiffness is not used by this "
      "scene)",
      Patterns::Double(0.01, 100.0));
    bind_parameter(
      prm,
      "calibration",
      calibration_,
      "Bond normal and shear stiffness (N/m per bond) at calibrated "
      "humidities, as RH%:stiffness (the paper's Table 4; higher suction, "
      "i.e. RH 50 %, taken as the stiffer). Other RH values are "
      "interpolated linearly in suction and refused outside the "
      "calibrated range",
      Patterns::Map(Patterns::Double(), Patterns::Double(), 1));
    bind_parameter(prm,
                   "temperature",
                   temperature_,
                   "Temperature of Kelvin's law (K)",
                   Patterns::Double(200.0, 400.0));
    prm.leave_subsection();
    prm.enter_subsection("loading");
    bind_parameter(
      prm,
      "stresses",
      stresses_,
      "Target axial stresses of the stages (Pa), in order: ten stages of "
      "100 kPa to 1 MPa, then unloading",
      Patterns::List(Patterns::Double(), 1));
    bind_parameter(
      prm,
      "platens",
      platens_,
      "both: top and bottom platens move towards each other (the bottom "
      "mirrors the servo-controlled top); top: only the top platen moves",
      Patterns::Selection("both|top"));
    bind_parameter(prm,
                   "max speed",
                   max_speed_,
                   "Speed cap of the platens (m/s; 0.01 in the paper after "
                   "its rate study)",
                   Patterns::Double(1e-9, 100.0));
    bind_parameter(prm,
                   "gain factor",
                   gain_,
                   "Servo gain alpha: v = alpha (F_target - F)/(K dt)",
                   Patterns::Double(1e-6, 1.0));
    bind_parameter(prm,
                   "density scaling",
                   density_scaling_,
                   "Inertial masses are this many times the real ones in "
                   "the test (1 = none; a speed knob for quasi-static tests, "
                   "see the error-against-run-time studies)",
                   Patterns::Double(1.0, 1e8));
    bind_parameter(prm,
                   "servo response time",
                   servo_response_,
                   "First-order lag of the platen speed (s); 0 = the servo "
                   "speed is applied at once",
                   Patterns::Double(0.0, 10.0));
    bind_parameter(prm,
                   "stress tolerance",
                   stress_tolerance_,
                   "A stage holds until |stress/target - 1| is below this...",
                   Patterns::Double(1e-6, 1.0));
    bind_parameter(prm,
                   "unbalanced ratio tolerance",
                   ratio_tolerance_,
                   "... and the unbalanced-force ratio is below this",
                   Patterns::Double(1e-12, 1.0));
    bind_parameter(prm,
                   "max stage duration",
                   max_stage_duration_,
                   "Longest stage (simulated s); a stage ended by it is "
                   "reported as not in equilibrium",
                   Patterns::Double(1e-6, 1e6));
    bind_parameter(prm,
                   "save specimen",
                   save_specimen_,
                   "Write the generated specimen to specimen.txt (read it "
                   "back with specimen/source = file)",
                   Patterns::Bool());
    bind_parameter(
      prm,
      "chain stresses",
      chain_stresses_,
      "Loading stages whose contact-force chains are plotted (Pa; the "
      "paper's Figure 7)",
      Patterns::List(Patterns::Double()));
    prm.leave_subsection();
    prm.enter_subsection("recording");
    bind_parameter(prm,
                   "history interval",
                   history_interval_,
                   "Simulated time between history rows (s)",
                   Patterns::Double(1e-9, 1e6));
    prm.leave_subsection();
  }

  void
  OedometerScene::parse_parameters(ParameterHandler &)
  {
    ErrorList errors;
    errors.collect([&] { grains_.check(true); });
    errors.collect([&] { specimen_p_.check(); });
    both_platens_      = platens_ == "both";
    relative_humidity_ = relative_humidity_percent_ / 100.0;
    check_schedule_and_specimen(stresses_,
                                chain_stresses_,
                                specimen_p_,
                                errors);
    for (const double s : stresses_)
      if (!(s > 0.0))
        errors.add("loading/stresses: " + std::to_string(s) +
                   " Pa is not positive");
    errors.collect([&] {
      const auto cal  = HumidityCalibration(calibration_, temperature_);
      bond_stiffness_ = cal.value_at(relative_humidity_);
      suction_        = kelvin_suction(relative_humidity_, temperature_);
    });
    specimen_p_.both_platens   = both_platens_;
    specimen_p_.servo_gain     = gain_;
    specimen_p_.servo_response = servo_response_;
    errors.throw_if_any();
  }

  void
  OedometerScene::prepare(const SceneInfo &info)
  {
    info_ = info;
    if (specimen_p_.source == "file")
      {
        // read now: a bad file is bad input (nothing written yet)
        pipeline_ = make_specimen(specimen_p_,
                                  grains_,
                                  integration_,
                                  info.directory,
                                  info.seed,
                                  StageControl{info.progress, nullptr},
                                  specimen_);
      }
  }

  void
  OedometerScene::switch_to_test_properties()
  {
    auto &sim   = specimen_.sim;
    sim.contact = contact_.law();
    for (auto &w : sim.walls)
      w.set_contact_law(walls_.law);
    // bonds: the humidity's stiffness (per bond -> per area, dem::
    // per_area_stiffness), the final strengths (optionally random)
    auto      &bonds   = *sim.bonds();
    const auto sampler = grains_.strength_sampler(info_.seed ^ 0xb0a7d5ULL);
    for (unsigned k = 0; k < bonds.size(); ++k)
      {
        bonds.kn[k] = bonds.ks[k] =
          dem::per_area_stiffness(bond_stiffness_, bonds.section[k]);
        auto [st, ss]    = sampler ? sampler() :
                                     std::make_pair(grains_.tensile_strength,
                                                 grains_.shear_strength);
        bonds.sigma_c[k] = st;
        bonds.tau_c[k]   = ss;
      }
    sim.settings             = integration_.settings();
    sim.particles.mass_scale = density_scaling_;
    sim.properties_changed();
  }

  double
  OedometerScene::grain_coordination() const
  {
    const auto   &sim = specimen_.sim;
    unsigned long n   = 0;
    for (const auto &c : sim.contacts())
      n += specimen_.body_grain[sim.particles.body[c.i]] !=
           specimen_.body_grain[sim.particles.body[c.j]];
    return 2.0 * n / std::max(1u, specimen_.n_grains());
  }

  OedometerScene::CellState
  OedometerScene::cell_state() const
  {
    const auto &sim = specimen_.sim;
    CellState   c;
    c.height_m         = specimen_.gap();
    c.width_m          = specimen_.width;
    c.top_stress_Pa    = sim.walls[top_wall].stress();
    c.bottom_stress_Pa = sim.walls[bottom_wall].stress();
    // lateral stress over the specimen height, per thickness t = 1 m
    c.lateral_stress_Pa = 0.5 *
                          (sim.walls[left_wall].normal_force() +
                           sim.walls[right_wall].normal_force()) /
                          (c.height_m * dem::thickness_2d);
    return c;
  }

  PipelineStage
  OedometerScene::run_to_stress(
    const std::string                                     &name,
    const double                                           target,
    const StageControl                                    &control,
    const std::function<void(dem::Simulation<2> &)>       &every_step,
    const std::function<bool(const dem::Simulation<2> &)> &wants_record)
  {
    return cycle_to_stress(specimen_.sim,
                           name,
                           target,
                           both_platens_,
                           gain_,
                           max_speed_,
                           servo_response_,
                           stress_tolerance_,
                           ratio_tolerance_,
                           max_stage_duration_,
                           control,
                           every_step,
                           wants_record);
  }

  std::vector<std::string>
  OedometerScene::all_columns() const
  {
    auto c = columns;
    for (const auto &e : extra_columns())
      c.push_back(e);
    return c;
  }

  std::vector<double>
  OedometerScene::measure(const unsigned stage, const double target) const
  {
    const auto     &sim  = specimen_.sim;
    const auto     &d    = sim.diagnostics();
    const CellState cell = cell_state();
    const double    h    = cell.height_m;
    const double    top  = cell.top_stress_Pa;
    const double    lat  = cell.lateral_stress_Pa;
    const auto     *b    = sim.bonds();
    const double    broken =
      b ? 100.0 * (b->n_broken() - broken_at_start_) / b->size() : 0.0;
    // void ratio e = (A_cell - A_s)/A_s; solids = exo-disk (grain) area, the
    // paper's convention, and member-disk area
    const double        a_cell = cell.width_m * h;
    std::vector<double> row    = {sim.time(),
                                  static_cast<double>(stage),
                                  target,
                                  top,
                                  cell.bottom_stress_Pa,
                                  (h0_ - h) / h0_,
                                  (a_cell - exo_area_) / exo_area_,
                                  (a_cell - member_area_) / member_area_,
                                  lat,
                               top > 0 ? lat / top : 0.0,
                                  broken,
                               fragments_ ? static_cast<double>(
                                              fragments_->n_fragments()) :
                                               std::nan(""),
                                  grain_coordination(),
                                  d.unbalanced_ratio,
                                  d.kinetic_energy};
    measure_extra(row);
    return row;
  }

  void
  OedometerScene::run(RunContext &ctx)
  {
    using Clock            = std::chrono::steady_clock;
    JsonNode specimen_json = ctx.summary["specimen"];
    auto    &sim           = specimen_.sim;

    // --- run checkpoints
    // ------------------------------------------------------ The run's state
    // beyond the DEM model: where it is (run_phase_, run_stage_), the specimen,
    // the tables and snapshot series so far. A stage's model and servo flags
    // are kept by the stage cursor.
    CsvTable history(all_columns()), stages(all_columns());
    CsvTable psd(
      {"stage", "target_stress_Pa", "size_m", "mass_fraction_passing"});
    SnapshotSeries members("members"), contacts("contacts"), bonds("bonds"),
      walls("walls");
    std::set<double> chains_left(chain_stresses_.begin(),
                                 chain_stresses_.end());
    double           next_record = 0.0, e0 = 0.0;
    Checkpointing   *ckpt            = ctx.checkpoints;
    auto             serialize_state = [&](auto &ar) {
      ar &run_phase_ &run_stage_ &next_record &e0 &chains_left;
      ar &h0_ &exo_area_ &member_area_            &broken_at_start_;
      ar &specimen_.width &specimen_.height &specimen_.density &specimen_
        .exo_radii;
      ar &specimen_.body_grain &specimen_.bonds_broken_in_preparation &specimen_
        .sim;
      ar &pipeline_;
      for (CsvTable *t : {&history, &stages, &psd})
        {
          auto rows = t->rows();
          ar  &rows;
          if constexpr (std::decay_t<decltype(ar)>::is_loading::value)
            for (auto &r : rows)
              t->add_row(std::move(r));
        }
      for (SnapshotSeries *series : {&members, &contacts, &bonds, &walls})
        ar & series->entries();
      bool has_fragments = fragments_ != nullptr;
      ar  &has_fragments;
      if (has_fragments)
        {
          if (!fragments_)
            fragments_ =
              std::make_unique<dem::FragmentTracker>(sim.particles,
                                                     sim.bonds(),
                                                     specimen_.body_grain);
          ar &*fragments_;
        }
      std::vector<std::string> written = ctx.output.written();
      ar                      &written;
      for (const auto &w : written)
        ctx.output.add_written(w);
    };
    struct WriterGuard
    {
      Checkpointing *c;
      ~WriterGuard()
      {
        if (c)
          c->writer = nullptr;
      }
    } writer_guard{ckpt};
    const auto enable_checkpoints = [&]() {
      if (!ckpt)
        return;
      ckpt->writer = [&, serialize_state](std::ostream &out) mutable {
        boost::archive::binary_oarchive ar(out);
        serialize_state(ar);
        std::ostringstream extra;
        save_extra(extra);
        std::string e = extra.str();
        ar         &e;
      };
    };
    const bool resumed = ckpt && ckpt->resuming();
    if (resumed)
      {
        std::istringstream              in(ckpt->scene_state());
        boost::archive::binary_iarchive ar(in);
        serialize_state(ar);
        std::string        e;
        ar                &e;
        std::istringstream extra(e);
        load_extra(extra);
        ckpt->scene_restored();
        if (fragments_)
          sim.end_of_step_hooks.push_back([this](dem::Simulation<2> &s) {
            if (!s.newly_broken_bonds().empty())
              fragments_->update(s.bonds(), s.n_steps());
          });
      }
    else
      run_phase_ = run_stage_ = 0;

    // snapshots of the specimen (at stage 0 and every stage end)
    auto snapshot = [&]() {
      members.add(ctx.output, sim.time(), [&](std::ostream &o) {
        dem::write_members_vtu(o, sim.particles);
      });
      const auto c = sim.contacts();
      contacts.add(ctx.output, sim.time(), [&](std::ostream &o) {
        dem::write_contacts_vtu(o, sim.particles, c);
      });
      bonds.add(ctx.output, sim.time(), [&](std::ostream &o) {
        dem::write_bonds_vtu(o, sim.particles, *sim.bonds());
      });
      walls.add(ctx.output, sim.time(), [&](std::ostream &o) {
        dem::write_walls_vtu(o, sim.walls);
      });
    };

    // --- the specimen ------------------------------------------------------
    if (run_phase_ == 0)
      {
        if (specimen_p_.source == "generate")
          {
            // the exo-disk stages are short and not resumable (a stop waits
            // for the grains); the grain cycling is
            if (!resumed)
              pipeline_ = make_specimen_grains(specimen_p_,
                                               grains_,
                                               integration_,
                                               info_.directory,
                                               info_.seed,
                                               ctx.control(),
                                               specimen_);
            enable_checkpoints();
            pipeline_.push_back(
              cycle_specimen_grains(specimen_p_, ctx.control(), specimen_));
            if (ckpt)
              ckpt->writer = nullptr;
          }
        JsonNode pl = specimen_json["pipeline"];
        pl.assign(Json::array());
        for (const auto &s : pipeline_)
          {
            Json j             = Json::object();
            j["stage"]         = (s.name);
            j["wall_clock_s"]  = (s.wall_seconds);
            j["steps"]         = (s.steps);
            j["criterion_met"] = (s.criterion_met);
            j["end"]           = (s.note);
            pl.push(j);
            if (!s.criterion_met)
              ctx.summary["warnings"].push("specimen stage '" + s.name +
                                           "' ended by its limit: " + s.note);
          }
        if (specimen_p_.source == "generate" && save_specimen_)
          {
            const std::string path = ctx.output.file("specimen.txt");
            if (!ctx.info.mpi_worker)
              {
                specimen_.save(path + ".tmp");
                std::rename((path + ".tmp").c_str(), path.c_str());
                ctx.output.add_written("specimen.txt");
              }
          }
        exo_area_    = specimen_.exo_area();
        member_area_ = specimen_.member_area();
        specimen_json.set("grains", specimen_.n_grains());
        specimen_json.set("clumps", sim.particles.n_bodies());
        specimen_json.set("members", sim.particles.n_members());
        specimen_json.set("bonds", sim.bonds() ? sim.bonds()->size() : 0u);
        specimen_json.set("bonds_broken_in_preparation",
                          specimen_.bonds_broken_in_preparation);
        specimen_json.set("paper",
                          "317 grains, 1520 clumps, 6023 members, e0 = 0.26, "
                          "no bond broken in preparation");

        // --- test properties
        // ----------------------------------------------------
        broken_at_start_ = sim.bonds()->n_broken();
        switch_to_test_properties();
        setup_cell(ctx);
        h0_ = cell_state().height_m;
        if (grains_.track_fragments)
          {
            fragments_ =
              std::make_unique<dem::FragmentTracker>(sim.particles,
                                                     sim.bonds(),
                                                     specimen_.body_grain);
            sim.end_of_step_hooks.push_back([this](dem::Simulation<2> &s) {
              if (!s.newly_broken_bonds().empty())
                fragments_->update(s.bonds(), s.n_steps());
            });
          }
        sim.request_diagnostics();
        sim.step();
        const CellState cell0 = cell_state();
        e0 = (cell0.width_m * cell0.height_m - exo_area_) / exo_area_;
        specimen_json.set("initial_void_ratio", e0);
        specimen_json.set("initial_void_ratio_members",
                          (cell0.width_m * cell0.height_m - member_area_) /
                            member_area_);
        specimen_json.set("initial_height_m", h0_);
        JsonNode hum = ctx.results()["humidity"];
        hum.set("relative_humidity_percent", 100.0 * relative_humidity_);
        hum.set("suction_Pa", suction_);
        hum.set("bond_stiffness_N_per_m", bond_stiffness_);

        // --- the loading schedule
        // ------------------------------------------------
        snapshot();
        stages.add_row(measure(0, specimen_p_.prep_stress));
        on_stage_end(ctx, 0, specimen_p_.prep_stress);
        ctx.summary["stages"].assign(Json::array());
        next_record = sim.time();
        run_phase_  = 1;
        run_stage_  = 0;
      } // run_phase_ == 0: preparation and test set-up
    JsonNode stage_json = ctx.summary["stages"];
    unsigned peak_stage = 0;
    double   peak       = 0.0;
    // the schedule before the stage to run (a resumed run starts later)
    for (unsigned k = 0; k < run_stage_ && k < stresses_.size(); ++k)
      if (stresses_[k] > peak)
        {
          peak       = stresses_[k];
          peak_stage = k + 1;
        }
    enable_checkpoints();
    // throughput of the schedule's stages in this process (benchmarks)
    unsigned long loading_steps = 0;
    double        loading_wall  = 0.0;
    for (unsigned &k = run_stage_; run_phase_ == 1 && k < stresses_.size(); ++k)
      {
        const double target  = stresses_[k];
        const bool   loading = target > peak;
        if (loading)
          {
            peak       = target;
            peak_stage = k + 1;
          }
        char name[64];
        std::snprintf(
          name, sizeof name, "stage %u: %.0f kPa", k + 1, target / 1e3);
        const auto t0 = Clock::now();
        const auto st = run_to_stress(
          name,
          target,
          ctx.control(),
          [&](dem::Simulation<2> &s) {
            history.add_row(measure(k + 1, target));
            next_record = s.time() + history_interval_;
          },
          [&](const dem::Simulation<2> &s) { return s.time() >= next_record; });
        loading_steps += st.steps;
        loading_wall += st.wall_seconds;
        sim.request_diagnostics();
        sim.step();
        const auto row = measure(k + 1, target);
        stages.add_row(row);
        if (fragments_)
          {
            CsvTable one({"size_m", "mass_fraction_passing"});
            for (const auto &p : dem::particle_size_distribution(
                   fragments_->fragments(sim.particles)))
              {
                psd.add_row(
                  {double(k + 1), target, p.size, p.fraction_passing});
                one.add_row({p.size, p.fraction_passing});
              }
            ctx.output.write("psd_stage" + std::to_string(k + 1) + ".csv",
                             [&](std::ostream &o) { one.write(o); });
          }
        snapshot();
        on_stage_end(ctx, k + 1, target);
        Json j                    = Json::object();
        j["stage"]                = (k + 1);
        j["target_stress_Pa"]     = (target);
        j["top_stress_Pa"]        = (row[3]);
        j["bottom_stress_Pa"]     = (row[4]);
        j["axial_strain"]         = (row[5]);
        j["void_ratio"]           = (row[6]);
        j["K0"]                   = (row[9]);
        j["broken_bonds_percent"] = (row[10]);
        j["steps"]                = (st.steps);
        j["simulated_s"]          = (sim.time());
        j["wall_clock_s"] =
          (std::chrono::duration<double>(Clock::now() - t0).count());
        j["equilibrium"] = (st.criterion_met);
        if (!st.criterion_met)
          ctx.summary["warnings"].push(std::string(name) +
                                       " ended by its maximum duration before "
                                       "equilibrium (" +
                                       st.note + ")");
        stage_json.push(j);
        // force chains (Figure 7) at the requested loading stages
        for (const double cs : chain_stresses_)
          if (loading && std::abs(cs - target) <= 1e-9 * cs &&
              chains_left.count(cs))
            {
              chains_left.erase(cs);
              CsvTable chains(
                {"x1_m", "y1_m", "x2_m", "y2_m", "normal_force_N"});
              double fmax = 0.0;
              for (const auto &c : sim.contacts())
                {
                  chains.add_row({sim.particles.mx[c.i].x(),
                                  sim.particles.mx[c.i].y(),
                                  sim.particles.mx[c.j].x(),
                                  sim.particles.mx[c.j].y(),
                                  c.fn});
                  fmax = std::max(fmax, c.fn);
                }
              char file[64];
              std::snprintf(file, sizeof file, "chains_%.0fkPa", cs / 1e3);
              ctx.output.write(std::string(file) + ".csv",
                               [&](std::ostream &o) { chains.write(o); });
              if (ctx.info.plots && fmax > 0)
                {
                  // line width grows with the force: eight classes of
                  // force / max force, the k-th drawn with width 0.5 + k
                  std::ostringstream g;
                  g << "set size ratio -1\nunset key\nunset xtics\nunset "
                       "ytics\n"
                    << "set title 'Contact forces at " << cs / 1e3
                    << " kPa (line width grows with the force; max " << fmax
                    << " N)'\nplot ";
                  for (int c = 0; c < 8; ++c)
                    g << (c ? ", \\\n  " : "") << "'" << file
                      << ".csv' every ::1 using 1:2:($3-$1):($4-$2):($5 > "
                      << fmax * c / 8.0 << " && $5 <= " << fmax * (c + 1) / 8.0
                      << " ? 1 : 1/0) with vectors nohead lw " << 0.5 + c
                      << " lc rgb 'black'";
                  g << "\n";
                  std::string msg;
                  if (!make_custom_plot(
                        ctx.output, std::string(file) + ".png", g.str(), msg))
                    ctx.summary["warnings"].push(msg);
                }
            }
      }

    // --- outputs
    // ---------------------------------------------------------------- a stop
    // between two files: a checkpoint, and a resumed run writes them all again
    run_phase_          = 2;
    const auto poll_out = [&]() {
      if (ckpt)
        ckpt->poll();
    };
    poll_out();
    ctx.output.write("history.csv", [&](std::ostream &o) { history.write(o); });
    poll_out();
    ctx.output.write("stages.csv", [&](std::ostream &o) { stages.write(o); });
    poll_out();
    if (fragments_)
      ctx.output.write("psd.csv", [&](std::ostream &o) { psd.write(o); });
    poll_out();
    if (ctx.info.plots)
      write_plots(ctx, history, stages, peak_stage);
    poll_out();

    JsonNode    r        = ctx.results();
    const auto &rows     = stages.rows();
    const auto &peak_row = rows[peak_stage];
    r.set("initial_void_ratio", e0);
    r.set("axial_strain_at_peak", peak_row[5]);
    r.set("peak_stress_Pa", peak_row[3]);
    r.set("broken_bonds_percent_at_peak", peak_row[10]);
    r.set("broken_bonds_percent_final", rows.back()[10]);
    r.set("residual_axial_strain", rows.back()[5]);
    r.set("final_void_ratio", rows.back()[6]);
    r.set("K0_at_peak", peak_row[9]);
    r.set("paper",
          "irrecoverable compression beyond 100 kPa; 3.5 % of bonds "
          "broken at 1 MPa; inelastic unloading with breakage "
          "practically ceased; the wetter specimen more compressible");
    JsonNode counts = ctx.summary["counts"];
    counts.set("grains", specimen_.n_grains());
    counts.set("clumps", sim.particles.n_bodies());
    counts.set("members", sim.particles.n_members());
    counts.set("bonds", sim.bonds()->size());
    counts.set("steps", sim.n_steps());
    counts.set("time_step_s", sim.time_step());
    counts.set("neighbor_list_builds", sim.neighbors().n_builds());
    JsonNode prof = ctx.summary["step_profile_s"];
    for (unsigned k = 0; k < dem::StepProfile::n_phases; ++k)
      prof.set(dem::StepProfile::name(k), sim.profile().seconds[k]);
    JsonNode tp = r["throughput"];
    tp.set("stage", "loading schedule (this process)");
    tp.set("members", sim.particles.n_members());
    tp.set("bonds", sim.bonds()->size());
    tp.set("steps", static_cast<double>(loading_steps));
    tp.set("wall_clock_s", loading_wall);
    tp.set("member_steps_per_second",
           loading_wall > 0.0 ?
             sim.particles.n_members() * static_cast<double>(loading_steps) /
               loading_wall :
             0.0);
    tp.set("threads", dem::n_threads());
    finish(ctx, ctx.info.plots, peak_stage);
  }

  void
  OedometerScene::write_plots(RunContext     &ctx,
                              const CsvTable &history,
                              const CsvTable &stages,
                              const unsigned  peak_stage)
  {
    std::string msg;
    bool        ok = true;
    // loading and unloading branches of the history and of the stage ends
    const auto columns = all_columns();
    CsvTable   load(columns), unload(columns), sload(columns), sunload(columns);
    for (const auto &row : history.rows())
      (row[1] <= peak_stage ? load : unload).add_row(row);
    for (const auto &row : stages.rows())
      (row[1] <= peak_stage ? sload : sunload).add_row(row);
    // the unloading branch starts at the peak
    CsvTable sunload_full(columns);
    sunload_full.add_row(stages.rows()[peak_stage]);
    for (const auto &row : sunload.rows())
      sunload_full.add_row(row);
    ctx.output.write("loading.csv", [&](std::ostream &o) { load.write(o); });
    ctx.output.write("unloading.csv",
                     [&](std::ostream &o) { unload.write(o); });
    ctx.output.write("stages_loading.csv",
                     [&](std::ostream &o) { sload.write(o); });
    ctx.output.write("stages_unloading.csv",
                     [&](std::ostream &o) { sunload_full.write(o); });

    PlotSpec ss{"stress_strain.png",
                "Oedometer: axial stress against axial strain",
                "axial strain",
                "axial stress (Pa)",
                {}};
    ss.series.push_back(
      {"loading.csv", "axial_strain", "top_stress_Pa", "loading"});
    ss.series.push_back(
      {"unloading.csv", "axial_strain", "top_stress_Pa", "unloading"});
    ss.series.push_back({"stages_loading.csv",
                         "axial_strain",
                         "top_stress_Pa",
                         "stage ends",
                         "points pt 7"});
    ss.series.push_back({"stages_unloading.csv",
                         "axial_strain",
                         "top_stress_Pa",
                         "stage ends (unloading)",
                         "points pt 5"});
    ok = make_plot(ctx.output, ss, msg) && ok;

    PlotSpec ev{"void_ratio.png",
                "Void ratio (solids = grain circles) against axial stress",
                "axial stress (Pa)",
                "void ratio",
                {}};
    ev.log_x = true;
    ev.series.push_back({"stages_loading.csv",
                         "top_stress_Pa",
                         "void_ratio",
                         "loading",
                         "linespoints pt 7"});
    ev.series.push_back({"stages_unloading.csv",
                         "top_stress_Pa",
                         "void_ratio",
                         "unloading",
                         "linespoints pt 5"});
    ok = make_plot(ctx.output, ev, msg) && ok;

    PlotSpec bb{"broken_bonds.png",
                "Broken bonds against axial stress (Figure 9)",
                "axial stress (Pa)",
                "bonds broken (%)",
                {}};
    bb.series.push_back(
      {"loading.csv", "top_stress_Pa", "broken_bonds_percent", "loading"});
    bb.series.push_back(
      {"unloading.csv", "top_stress_Pa", "broken_bonds_percent", "unloading"});
    ok = make_plot(ctx.output, bb, msg) && ok;

    PlotSpec k0{
      "k0.png", "Lateral stress ratio K0", "axial stress (Pa)", "K0", {}};
    k0.series.push_back({"stages_loading.csv",
                         "top_stress_Pa",
                         "K0",
                         "loading",
                         "linespoints pt 7"});
    k0.series.push_back({"stages_unloading.csv",
                         "top_stress_Pa",
                         "K0",
                         "unloading",
                         "linespoints pt 5"});
    ok = make_plot(ctx.output, k0, msg) && ok;

    if (fragments_)
      {
        // one PSD curve per loading stage end (Figures 10b, 11b)
        PlotSpec ps{"psd.png",
                    "Particle size distribution at the loading stage ends",
                    "minimum Feret width (m)",
                    "mass fraction passing",
                    {}};
        ps.log_x = true;
        for (unsigned k = 1; k <= peak_stage; ++k)
          {
            const std::string name = "psd_stage" + std::to_string(k) + ".csv";
            ps.series.push_back({name,
                                 "size_m",
                                 "mass_fraction_passing",
                                 "stage " + std::to_string(k),
                                 "steps"});
          }
        ok = make_plot(ctx.output, ps, msg) && ok;
      }
    if (!ok)
      ctx.summary["warnings"].push(msg);
  }
} // namespace rockfill::cases
