// The `box` scene's outputs: the history rows, the snapshots, the tables
// and plots, and the results, counts and timings of summary.json.
#include <cases/io/plot.h>
#include <cases/scenes/box/box_scene.h>

#include <dem/io/vtk_writer.h>

#include <cmath>
#include <utility>

namespace rockfill::cases
{
  namespace
  {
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

  BoxScene::Records::Records(const std::vector<std::string> &history_columns)
      : timer(MPI_COMM_SELF,
              std::cout,
              dealii::TimerOutput::never,
              dealii::TimerOutput::wall_times)
      , history(history_columns)
      , stages(history_columns)
      , psd({"stage", "size_m", "mass_fraction_passing"})
  {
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
    const double a_box = p_.box.width * h;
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
  BoxScene::write_snapshot(RunContext &ctx, Records &records) const
  {
    dealii::TimerOutput::Scope scope(records.timer, "output");
    records.members.add(ctx.output, sim_.time(), [&](std::ostream &o) {
      dem::write_members_vtu(o, sim_.particles);
    });
    const auto c = sim_.contacts();
    records.contacts.add(ctx.output, sim_.time(), [&](std::ostream &o) {
      dem::write_contacts_vtu(o, sim_.particles, c);
    });
    records.walls.add(ctx.output, sim_.time(), [&](std::ostream &o) {
      dem::write_walls_vtu(o, sim_.walls);
    });
    if (sim_.bonds())
      records.bonds.add(ctx.output, sim_.time(), [&](std::ostream &o) {
        dem::write_bonds_vtu(o, sim_.particles, *sim_.bonds());
      });
  }

  void
  BoxScene::record_psd(Records &records, const unsigned stage) const
  {
    if (!fragments_)
      return;
    for (const auto &pt :
         dem::particle_size_distribution(fragments_->fragments(sim_.particles)))
      records.psd.add_row(
        {static_cast<double>(stage), pt.size, pt.fraction_passing});
  }

  void
  BoxScene::write_tables(RunContext &ctx, Records &records) const
  {
    dealii::TimerOutput::Scope scope(records.timer, "output");
    ctx.output.write("history.csv",
                     [&](std::ostream &o) { records.history.write(o); });
    ctx.output.write("stages.csv",
                     [&](std::ostream &o) { records.stages.write(o); });
    if (fragments_)
      ctx.output.write("psd.csv",
                       [&](std::ostream &o) { records.psd.write(o); });
    if (ctx.info.plots)
      write_plots(ctx);
  }

  void
  BoxScene::write_plots(RunContext &ctx) const
  {
    std::string msg;
    bool        ok = true;
    PlotSpec    stress{
      "wall_stresses.png", "Wall stresses", "time (s)", "stress (Pa)", {}};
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
    energy.series.push_back(
      {"history.csv", "time_s", "kinetic_energy_J", "kinetic energy (J)"});
    energy.series.push_back(
      {"history.csv", "time_s", "unbalanced_ratio", "unbalanced ratio"});
    ok = ok && make_plot(ctx.output, energy, msg);
    if (!ok)
      ctx.summary["warnings"].push(msg);
  }

  void
  BoxScene::write_results(RunContext           &ctx,
                          const StageOutcome   &settle,
                          const StageOutcome   &compression,
                          const double          top_wall_start,
                          const ContactSamples &samples) const
  {
    JsonNode            r  = ctx.results();
    const auto         &d  = sim_.diagnostics();
    const dem::Wall<2> &tw = sim_.walls[top];
    r.set("top_wall_stress_Pa", tw.stress());
    r.set("bottom_wall_stress_Pa", sim_.walls[bottom].stress());
    r.set("left_wall_stress_Pa", lateral_stress(left));
    r.set("right_wall_stress_Pa", lateral_stress(right));
    r.set("top_wall_displacement_m", tw.a.y() - top_wall_start);
    r.set("top_wall_contacts", tw.n_contacts);
    r.set("void_ratio", void_ratio());
    r.set("kinetic_energy_J", d.kinetic_energy);
    r.set("unbalanced_ratio", d.unbalanced_ratio);
    r.set("coordination_number",
          2.0 * d.n_contacts / sim_.particles.n_bodies());
    r.set("settle_reached_equilibrium", settle.criterion_met);
    r.set("compression_reached_target", compression.criterion_met);
    if (!settle.criterion_met && p_.settle.unbalanced_ratio > 0)
      ctx.summary["warnings"].push("settle stage ended by its limit (" +
                                   settle.end_reason +
                                   ") before the equilibrium criterion held");
    if (!compression.criterion_met && p_.compression.servo())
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
           samples.n > 0 ? samples.sum / samples.n : 0.0);
  }

  void
  BoxScene::write_counts(RunContext &ctx) const
  {
    const auto &d      = sim_.diagnostics();
    JsonNode    counts = ctx.summary["counts"];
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
  }

  void
  BoxScene::write_timings(RunContext &ctx, const Records &records) const
  {
    JsonNode t = ctx.summary["timings_s"];
    for (const auto &[section, seconds] :
         records.timer.get_summary_data(dealii::TimerOutput::total_wall_time))
      t.set(section, seconds);
    JsonNode prof = ctx.summary["step_profile_s"];
    for (unsigned k = 0; k < dem::StepProfile::n_phases; ++k)
      prof.set(dem::StepProfile::name(k), sim_.profile().seconds[k]);
  }
} // namespace rockfill::cases
