// The rockfill command line.
#include "cli.h"

#include "input_error.h"
#include "json.h"
#include "run_control.h"
#include "scene.h"
#include "scene_file.h"
#include "study.h"
#include "weibull_command.h"

#include <dem/simulation.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#ifndef ROCKFILL_VERSION
#  define ROCKFILL_VERSION "unknown"
#endif
#ifndef ROCKFILL_GIT
#  define ROCKFILL_GIT "unknown"
#endif

namespace rockfill::cases
{
  namespace
  {
    const char *usage_text =
      "Usage:\n"
      "  rockfill run SCENE.prm [--output DIR] [--set \"sub/param=value\"]...\n"
      "      Runs a scene; results go to DIR (default: output/directory, or\n"
      "      results/<scene name>): summary.json, CSV curves, PVD/VTU, PNG.\n"
      "  rockfill print-parameters [SCENE.prm] [--set ...]\n"
      "      Prints every parameter of the scene's type with its value,\n"
      "      default, allowed values and documentation.\n"
      "  rockfill weibull FILE.csv [--column NAME] [--output DIR]\n"
      "                  [--plotting-position \"mean rank|median rank|hazen\"]\n"
      "      Weibull statistics (regression and maximum likelihood with 95 %\n"
      "      intervals, exact Kolmogorov-Smirnov test) of one column of\n"
      "      positive strengths; writes weibull.json and weibull.png.\n"
      "  rockfill study STUDY.prm [--output DIR] [--jobs N] [--quiet]\n"
      "                [--base SCENE] [--set P=V]...\n"
      "      Runs the variants of a base scene (one at a time, timed; --jobs N\n"
      "      runs N at once, untimed) and writes study.csv, study.json and\n"
      "      error_vs_time.png: error against the reference variant and\n"
      "      wall-clock, Pareto front marked (README: error against run\n"
      "      time). --base replaces the study's base scene; --set applies to\n"
      "      every variant.\n"
      "  rockfill --help | --version\n"
      "Options:\n"
      "  --output DIR     output folder of the run\n"
      "  --set P=V        overrides parameter P (path sub/sub/name) with V;\n"
      "                   may be repeated; applied after the scene file\n"
      "  --quiet          no progress line\n"
      "  --force          write into an output folder that holds another\n"
      "                   scene's results (they are removed)\n"
      "Exit status: 0 ok, 1 run failed (see summary.json), 2 bad input,\n"
      "128 + signal number when stopped by SIGINT or SIGTERM (summary.json\n"
      "says interrupted).\n";

    std::string
    version_text()
    {
      return std::string("rockfill ") + ROCKFILL_VERSION + " (git " +
             ROCKFILL_GIT + ")";
    }

    struct Options
    {
      std::string              command;
      std::string              scene;
      std::string              output;
      std::vector<std::string> sets;
      bool                     quiet = false;
      bool                     force = false;
      std::string              column, plotting = "mean rank";
    };

    Options
    parse_options(int argc, char **argv)
    {
      Options o;
      if (argc < 2)
        throw InputError("no command given; try 'rockfill --help'");
      o.command = argv[1];
      if (o.command == "--help" || o.command == "-h" || o.command == "--version")
        return o;
      if (o.command != "run" && o.command != "print-parameters" &&
          o.command != "weibull")
        throw InputError("unknown command '" + o.command +
                         "'; allowed: run, print-parameters, weibull, --help, "
                         "--version");
      const bool weibull = o.command == "weibull";
      for (int k = 2; k < argc; ++k)
        {
          const std::string a = argv[k];
          auto value = [&](const std::string &opt) -> std::string {
            if (k + 1 >= argc)
              throw InputError("option " + opt + " needs a value");
            return argv[++k];
          };
          if (a == "--output" && o.command != "print-parameters")
            o.output = value(a);
          else if (a.rfind("--output=", 0) == 0 && o.command != "print-parameters")
            o.output = a.substr(9);
          else if (a == "--column" && weibull)
            o.column = value(a);
          else if (a == "--plotting-position" && weibull)
            o.plotting = value(a);
          else if (a == "--set" && !weibull)
            o.sets.push_back(value(a));
          else if (a.rfind("--set=", 0) == 0 && !weibull)
            o.sets.push_back(a.substr(6));
          else if (a == "--quiet" && o.command == "run")
            o.quiet = true;
          else if (a == "--force" && o.command == "run")
            o.force = true;
          else if (a == "--help" || a == "-h")
            {
              o.command = "--help";
              return o;
            }
          else if (!a.empty() && a[0] == '-')
            throw InputError("unknown option '" + a + "' for '" + o.command +
                             "'; try 'rockfill --help'");
          else if (o.scene.empty())
            o.scene = a;
          else
            throw InputError("unexpected argument '" + a + "' (one " +
                             (weibull ? "CSV" : "scene") + " file only)");
        }
      if (o.command == "run" && o.scene.empty())
        throw InputError("'rockfill run' needs a scene file: rockfill run "
                         "SCENE.prm");
      if (weibull && o.scene.empty())
        throw InputError("'rockfill weibull' needs a CSV file: rockfill weibull "
                         "FILE.csv [--column NAME]");
      return o;
    }

    /// The parameters of the scene: read, declared for its type, applied.
    struct LoadedScene
    {
      std::unique_ptr<Scene>   scene;
      dealii::ParameterHandler prm;
      std::string              type;
    };

    void
    load_scene(const Options &o, LoadedScene &s)
    {
      std::vector<Assignment> a;
      if (!o.scene.empty())
        {
          if (!std::filesystem::is_regular_file(o.scene))
            throw InputError("scene file '" + o.scene + "' does not exist " +
                             "or is not a file");
          a = read_scene_file(o.scene);
        }
      for (const auto &text : o.sets)
        a.push_back(parse_override(text));
      s.type  = assigned_value(a, "scene/type", scene_types().front());
      s.scene = create_scene(s.type);
      declare_common_parameters(s.prm);
      s.scene->declare_parameters(s.prm);
      apply_assignments(s.prm, a);
    }

    int
    print_parameters(const Options &o)
    {
      LoadedScene s;
      load_scene(o, s);
      std::cout << "# rockfill " << ROCKFILL_VERSION << ": parameters of scene "
                << "type '" << s.type << "'"
                << (o.scene.empty() ? "" : " as set by " + o.scene) << "\n"
                << "# Each entry: its documentation, default and allowed "
                   "values, then 'set NAME = VALUE'.\n\n";
      print_documented_parameters(s.prm, std::cout);
      return 0;
    }

    int
    run(const Options &o, int argc, char **argv)
    {
      using Clock   = std::chrono::steady_clock;
      const auto t0 = Clock::now();
      LoadedScene s;
      load_scene(o, s);

      SceneInfo info;
      info.file      = o.scene;
      info.directory = std::filesystem::path(o.scene).parent_path().string();
      s.prm.enter_subsection("scene");
      info.name = s.prm.get("name");
      info.seed = s.prm.get_integer("seed");
      s.prm.leave_subsection();
      if (info.name.empty())
        info.name = std::filesystem::path(o.scene).stem().string();
      s.prm.enter_subsection("output");
      std::string out_dir = s.prm.get("directory");
      info.plots          = s.prm.get_bool("plots");
      info.progress       = s.prm.get_bool("progress") && !o.quiet;
      s.prm.leave_subsection();
      if (!o.output.empty())
        out_dir = o.output;
      if (out_dir.empty())
        out_dir = (std::filesystem::path("results") / info.name).string();

      // under mpirun, ranks > 0 compute but write nothing (no MPI call
      // here: the rank is in the launcher's environment)
      for (const char *name : {"OMPI_COMM_WORLD_RANK", "PMI_RANK"})
        if (const char *v = std::getenv(name))
          info.mpi_worker = std::atoi(v) > 0;
      if (info.mpi_worker)
        info.progress = false;

      s.scene->parse_parameters(s.prm);
      s.scene->prepare(info);
      const double prepare_s =
        std::chrono::duration<double>(Clock::now() - t0).count();

      // another scene's results are not overwritten without --force
      if (!info.mpi_worker)
        OutputFolder::check_reusable(out_dir, info.name, s.type, o.force);

      // --- from here on, things are written ----------------------------
      std::unique_ptr<OutputFolder> folder_ptr;
      try
        {
          folder_ptr = std::make_unique<OutputFolder>(out_dir, !info.mpi_worker);
        }
      catch (const std::exception &e)
        {
          throw InputError(std::string("--output/output directory: ") + e.what());
        }
      OutputFolder &folder = *folder_ptr;
      folder.clear_earlier_results();
      Json         summary = Json::object();
      summary.set("program", "rockfill");
      summary.set("version", version_text());
      summary.set("status", "running");
      Json &scene = summary["scene"];
      scene.set("file", o.scene);
      scene.set("name", info.name);
      scene.set("type", s.type);
      scene.set("seed", info.seed);
      std::string cmdline;
      for (int k = 0; k < argc; ++k)
        cmdline += (k ? " " : "") + std::string(argv[k]);
      summary.set("command", cmdline);
      summary.set("parameters", Json::raw(parameters_as_json(s.prm)));
      summary["warnings"] = Json::array();
      auto write_summary = [&]() {
        folder.write("summary.json", [&](std::ostream &out) {
          summary.write(out);
          out << "\n";
        });
      };
      write_summary();

      int         status = 0;
      std::string reason;
      RunContext  ctx{folder, summary, info};
      install_stop_handlers();
      try
        {
          s.scene->run(ctx);
          summary.set("status", "ok");
        }
      catch (const StopRequested &e)
        {
          reason = e.what();
          summary.set("status", "interrupted");
          summary.set("reason", reason);
          status = 128 + e.signal;
        }
      catch (const dem::SimulationError &e)
        {
          reason = e.what();
          summary.set("status", "failed");
          summary.set("reason", reason);
          status = 1;
        }
      catch (const std::exception &e)
        {
          reason = std::string("error: ") + e.what();
          summary.set("status", "failed");
          summary.set("reason", reason);
          status = 1;
        }
      Json &t = summary["timings_s"];
      t.set("prepare", prepare_s);
      t.set("total", std::chrono::duration<double>(Clock::now() - t0).count());
      write_summary();

      if (info.mpi_worker)
        return status;
      std::cout << "rockfill: run "
                << (status == 0 ? "ok" : status > 128 ? "INTERRUPTED" : "FAILED")
                << "; results in " << folder.path() << "/\n";
      if (status != 0)
        std::cout << "rockfill: reason: " << reason << "\n";
      std::string plots, files;
      for (const auto &f : folder.written())
        {
          if (f.size() > 4 && f.substr(f.size() - 4) == ".png")
            plots += " " + f;
          else if (f.find("_0") == std::string::npos &&
                   f.substr(f.size() - 3) != ".gp")
            files += " " + f;
        }
      std::cout << "rockfill: files:" << files << "\n";
      if (!plots.empty())
        std::cout << "rockfill: plots:" << plots << "\n";
      return status;
    }
  } // namespace

  int
  cli_main(int argc, char **argv)
  {
    if (argc >= 2 && std::string(argv[1]) == "study")
      return study_main(argc, argv);
    try
      {
        const Options o = parse_options(argc, argv);
        if (o.command == "--help" || o.command == "-h")
          {
            std::cout << version_text() << "\n" << usage_text;
            return 0;
          }
        if (o.command == "--version")
          {
            std::cout << version_text() << "\n";
            return 0;
          }
        if (o.command == "print-parameters")
          return print_parameters(o);
        if (o.command == "weibull")
          {
            WeibullCommandOptions w;
            w.file   = o.scene;
            w.column = o.column;
            w.output = o.output;
            try
              {
                w.plotting = plotting_position_from_string(o.plotting);
              }
            catch (const std::invalid_argument &)
              {
                throw InputError("--plotting-position '" + o.plotting +
                                 "': allowed: mean rank, median rank, hazen");
              }
            return run_weibull_command(w);
          }
        return run(o, argc, argv);
      }
    catch (const InputError &e)
      {
        for (const auto &line : e.lines())
          std::cerr << "rockfill: error: " << line << "\n";
        return 2;
      }
    catch (const std::exception &e)
      {
        std::cerr << "rockfill: error: " << e.what() << "\n";
        return 1;
      }
  }
} // namespace rockfill::cases
