// The `crushing` scene.
#include <cases/io/csv.h>
#include <cases/scenes/crushing/crushing_scene.h>

#include <cases/input/parameter_binding.h>
#include <cases/io/output_folder.h>
#include <cases/io/plot.h>

#include <dem/io/vtk_writer.h>

#include <functional>

namespace rockfill::cases
{
  namespace
  {
    /// members, bonds and walls for ParaView at the test's snapshots
    class Snapshots
    {
    public:
      explicit Snapshots(OutputFolder &output)
          : output_(output)
      {
      }

      void
      operator()(const dem::Simulation<2> &sim, const std::string &)
      {
        members_.add(output_, sim.time(), [&](std::ostream &o) {
          dem::write_members_vtu(o, sim.particles);
        });
        bonds_.add(output_, sim.time(), [&](std::ostream &o) {
          dem::write_bonds_vtu(o, sim.particles, *sim.bonds());
        });
        walls_.add(output_, sim.time(), [&](std::ostream &o) {
          dem::write_walls_vtu(o, sim.walls);
        });
      }

    private:
      OutputFolder  &output_;
      SnapshotSeries members_{"members"}, bonds_{"bonds"}, walls_{"walls"};
    };

    /// curve.csv: the force-displacement curve
    void
    write_curve(RunContext &ctx, const CrushingResult &r)
    {
      CsvTable curve({"platen_displacement_m",
                      "force_N",
                      "broken_bonds",
                      "largest_fragment_mass_fraction"});
      for (const auto &p : r.curve)
        curve.add_row({p[curve_travel],
                       p[curve_force],
                       p[curve_broken_bonds],
                       p[curve_largest_fragment]});
      ctx.output.write("curve.csv", [&](std::ostream &o) { curve.write(o); });
    }

    /// force_displacement.png from curve.csv
    void
    plot_curve(RunContext &ctx, const double diameter)
    {
      PlotSpec plot{"force_displacement.png",
                    "Single-particle crushing",
                    "platen displacement (m)",
                    "force (N per m thickness)",
                    {}};
      plot.series.push_back({"curve.csv",
                             "platen_displacement_m",
                             "force_N",
                             "d = " + std::to_string(diameter) + " m"});
      std::string msg;
      if (!make_plot(ctx.output, plot, msg))
        ctx.summary["warnings"].push(msg);
    }

    /// results, counts and timings of summary.json
    void
    write_results(RunContext &ctx, const CrushingResult &r)
    {
      JsonNode res = ctx.results();
      res.set("diameter_m", r.d);
      res.set("h0_m", r.h0);
      res.set("F_c_N", r.F_c);
      res.set("F_f_N", r.F_f);
      res.set("sigma_f_Pa", r.sigma_f);
      res.set("sigma_f_definition", "F_f/(h0 t), t = 1 m (2D slice)");
      res.set("displacement_at_F_f_m", r.displacement_at_F_f);
      res.set("largest_fragment_mass_fraction", r.largest_fragment);
      res.set("fragments", r.n_fragments);
      res.set("test_status", r.status);
      JsonNode counts = ctx.summary["counts"];
      counts.set("clumps", r.n_clumps);
      counts.set("members", r.n_members);
      counts.set("bonds", r.n_bonds);
      counts.set("broken_bonds", r.n_broken);
      counts.set("steps", r.steps);
      ctx.summary["timings_s"].set("test", r.wall_seconds);
      if (r.status != "ok")
        ctx.summary["warnings"].push("crushing test: " + r.status);
    }
  } // namespace

  void
  CrushingScene::declare_parameters(dealii::ParameterHandler &prm)
  {
    setup_.declare(prm);
    prm.enter_subsection("grain");
    bind_parameter(prm,
                   "diameter",
                   diameter_,
                   "Diameter d of the exo-disk the grain is built from (m)",
                   dealii::Patterns::Double(1e-4, 10.0));
    prm.leave_subsection();
  }

  void
  CrushingScene::parse_parameters(dealii::ParameterHandler &)
  {
    setup_.check();
  }

  void
  CrushingScene::prepare(const SceneInfo &info)
  {
    info_ = info;
  }

  void
  CrushingScene::run(RunContext &ctx)
  {
    Snapshots            snapshots(ctx.output);
    const CrushingResult r = run_crushing_test(
      setup_, diameter_, ctx.info.seed, true, std::ref(snapshots));
    write_curve(ctx, r);
    if (ctx.info.plots)
      plot_curve(ctx, diameter_);
    write_results(ctx, r);
    // the one test of the scene failed (unstable, non-finite): so did the
    // run, with its outputs written for the diagnosis
    if (r.status.rfind("failed", 0) == 0)
      throw dem::SimulationError("crushing test " + r.status);
  }
} // namespace rockfill::cases
