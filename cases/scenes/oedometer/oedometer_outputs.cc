// The oedometer's outputs: the summary's specimen, stage and result
// records, the CSV tables, the force chains and the plots.
#include <cases/io/plot.h>
#include <cases/run/checkpointing.h>
#include <cases/scenes/oedometer/oedometer_columns.h>
#include <cases/scenes/oedometer/oedometer_scene.h>

#include <dem/core/parallel.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace rockfill::cases
{
  namespace col = oedometer_columns;

  void
  OedometerScene::record_pipeline(RunContext &ctx) const
  {
    JsonNode pl = ctx.summary["specimen"]["pipeline"];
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
  }

  void
  OedometerScene::write_specimen_summary(RunContext &ctx) const
  {
    const auto &sim      = specimen_.sim;
    JsonNode    specimen = ctx.summary["specimen"];
    specimen.set("grains", specimen_.n_grains());
    specimen.set("clumps", sim.particles.n_bodies());
    specimen.set("members", sim.particles.n_members());
    specimen.set("bonds", sim.bonds() ? sim.bonds()->size() : 0u);
    specimen.set("bonds_broken_in_preparation",
                 specimen_.bonds_broken_in_preparation);
    specimen.set("paper",
                 "317 grains, 1520 clumps, 6023 members, e0 = 0.26, "
                 "no bond broken in preparation");
  }

  void
  OedometerScene::record_stage(RunContext          &ctx,
                               const unsigned       k,
                               const PipelineStage &st,
                               const double         wall_s) const
  {
    const auto &row           = records_->stages.rows().back();
    const auto &sim           = specimen_.sim;
    Json        j             = Json::object();
    j["stage"]                = (k + 1);
    j["target_stress_Pa"]     = (p_.loading.stresses[k]);
    j["top_stress_Pa"]        = (row[col::top_stress]);
    j["bottom_stress_Pa"]     = (row[col::bottom_stress]);
    j["axial_strain"]         = (row[col::axial_strain]);
    j["void_ratio"]           = (row[col::void_ratio]);
    j["K0"]                   = (row[col::K0]);
    j["broken_bonds_percent"] = (row[col::broken_bonds_percent]);
    j["steps"]                = (st.steps);
    j["simulated_s"]          = (sim.time());
    j["wall_clock_s"]         = (wall_s);
    j["equilibrium"]          = (st.criterion_met);
    if (!st.criterion_met)
      ctx.summary["warnings"].push(st.name +
                                   " ended by its maximum duration before "
                                   "equilibrium (" +
                                   st.note + ")");
    ctx.summary["stages"].push(j);
  }

  void
  OedometerScene::write_psd(RunContext    &ctx,
                            const unsigned stage,
                            const double   target)
  {
    CsvTable one({"size_m", "mass_fraction_passing"});
    for (const auto &p : dem::particle_size_distribution(
           fragments_->fragments(specimen_.sim.particles)))
      {
        records_->psd.add_row(
          {double(stage), target, p.size, p.fraction_passing});
        one.add_row({p.size, p.fraction_passing});
      }
    ctx.output.write("psd_stage" + std::to_string(stage) + ".csv",
                     [&](std::ostream &o) { one.write(o); });
  }

  void
  OedometerScene::write_chains(RunContext &ctx, const double cs) const
  {
    const auto &sim = specimen_.sim;
    CsvTable    chains({"x1_m", "y1_m", "x2_m", "y2_m", "normal_force_N"});
    double      fmax = 0.0;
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
    if (!ctx.info.plots || !(fmax > 0))
      return;
    // line width grows with the force: eight classes of force / max
    // force, the k-th drawn with width 0.5 + k
    std::ostringstream g;
    g << "set size ratio -1\nunset key\nunset xtics\nunset "
         "ytics\n"
      << "set title 'Contact forces at " << cs / 1e3
      << " kPa (line width grows with the force; max " << fmax << " N)'\nplot ";
    for (int c = 0; c < 8; ++c)
      g << (c ? ", \\\n  " : "") << "'" << file
        << ".csv' every ::1 using 1:2:($3-$1):($4-$2):($5 > " << fmax * c / 8.0
        << " && $5 <= " << fmax * (c + 1) / 8.0
        << " ? 1 : 1/0) with vectors nohead lw " << 0.5 + c
        << " lc rgb 'black'";
    g << "\n";
    std::string msg;
    if (!make_custom_plot(ctx.output, std::string(file) + ".png", g.str(), msg))
      ctx.summary["warnings"].push(msg);
  }

  void
  OedometerScene::write_outputs(RunContext &ctx, const unsigned peak_stage)
  {
    // a stop between two files: a checkpoint, and a resumed run writes
    // them all again
    at_.phase           = 2;
    const auto poll_out = [&]() {
      if (ctx.checkpoints)
        ctx.checkpoints->poll();
    };
    const Records &r = *records_;
    poll_out();
    ctx.output.write("history.csv",
                     [&](std::ostream &o) { r.history.write(o); });
    poll_out();
    ctx.output.write("stages.csv", [&](std::ostream &o) { r.stages.write(o); });
    poll_out();
    if (fragments_)
      ctx.output.write("psd.csv", [&](std::ostream &o) { r.psd.write(o); });
    poll_out();
    if (ctx.info.plots)
      write_plots(ctx, peak_stage);
    poll_out();
  }

  void
  OedometerScene::write_results(RunContext    &ctx,
                                const unsigned peak_stage) const
  {
    const auto &sim      = specimen_.sim;
    JsonNode    r        = ctx.results();
    const auto &rows     = records_->stages.rows();
    const auto &peak_row = rows[peak_stage];
    r.set("initial_void_ratio", at_.e0);
    r.set("axial_strain_at_peak", peak_row[col::axial_strain]);
    r.set("peak_stress_Pa", peak_row[col::top_stress]);
    r.set("broken_bonds_percent_at_peak", peak_row[col::broken_bonds_percent]);
    r.set("broken_bonds_percent_final", rows.back()[col::broken_bonds_percent]);
    r.set("residual_axial_strain", rows.back()[col::axial_strain]);
    r.set("final_void_ratio", rows.back()[col::void_ratio]);
    r.set("K0_at_peak", peak_row[col::K0]);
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
    JsonNode     tp    = r["throughput"];
    const double steps = static_cast<double>(at_.loading_steps);
    tp.set("stage", "loading schedule (this process)");
    tp.set("members", sim.particles.n_members());
    tp.set("bonds", sim.bonds()->size());
    tp.set("steps", steps);
    tp.set("wall_clock_s", at_.loading_wall);
    tp.set("member_steps_per_second",
           at_.loading_wall > 0.0 ?
             sim.particles.n_members() * steps / at_.loading_wall :
             0.0);
    tp.set("threads", dem::n_threads());
  }

  void
  OedometerScene::write_branch_tables(RunContext    &ctx,
                                      const unsigned peak_stage) const
  {
    const CsvTable &history = records_->history;
    const CsvTable &stages  = records_->stages;
    // loading and unloading branches of the history and of the stage ends
    const auto columns = all_columns();
    CsvTable   load(columns), unload(columns), sload(columns), sunload(columns);
    for (const auto &row : history.rows())
      (row[col::stage] <= peak_stage ? load : unload).add_row(row);
    for (const auto &row : stages.rows())
      (row[col::stage] <= peak_stage ? sload : sunload).add_row(row);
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
  }

  void
  OedometerScene::write_plots(RunContext &ctx, const unsigned peak_stage) const
  {
    write_branch_tables(ctx, peak_stage);
    std::string msg;
    bool        ok = true;
    PlotSpec    ss{"stress_strain.png",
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
      ok = plot_psd(ctx, peak_stage, msg) && ok;
    if (!ok)
      ctx.summary["warnings"].push(msg);
  }

  bool
  OedometerScene::plot_psd(RunContext    &ctx,
                           const unsigned peak_stage,
                           std::string   &msg) const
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
    return make_plot(ctx.output, ps, msg);
  }
} // namespace rockfill::cases
