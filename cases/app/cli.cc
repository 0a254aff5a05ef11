// The rockfill command line (CLI11): the commands and their options are
// declared once here, the usage text is generated from those declarations,
// and every problem of a command line is reported (exit status 2).
#include <cases/app/cli.h>
#include <cases/app/commands.h>
#include <cases/app/weibull_command.h>
#include <cases/input/input_error.h>

#include <dem/core/parallel.h>
#include <dem/io/text_input.h>

#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <sstream>

#ifndef ROCKFILL_VERSION
#define ROCKFILL_VERSION "unknown"
#endif
#include "rockfill_git.h" // ROCKFILL_GIT (build/, scripts/git_version.cmake)

namespace rockfill::cases
{
  std::string
  version_text()
  {
    return std::string("rockfill ") + ROCKFILL_VERSION + " (git " +
           ROCKFILL_GIT + ")";
  }

  namespace
  {
    /// Every option of every command, as typed (validated after parsing,
    /// so that all problems are reported together).
    struct CommandLine
    {
      RunOptions             run;
      ResumeOptions          resume;
      PrintParametersOptions print;
      WeibullCommandOptions  weibull;
      StudyOptions           study;
      std::string threads, checkpoint_every, jobs, plotting = "mean rank";
    };

    /// --checkpoint-every and --threads, options of run and resume
    void
    declare_run_options(CLI::App *s, CommandLine &c)
    {
      s->add_option("--checkpoint-every",
                    c.checkpoint_every,
                    "Also write DIR/checkpoint.ckpt every SECONDS (>= 1) of "
                    "wall clock (scenes with checkpoints); SIGINT/SIGTERM "
                    "write one anyway")
        ->type_name("SECONDS");
      s->add_option("--threads",
                    c.threads,
                    "Threads of the DEM loops (default: OMP_NUM_THREADS, "
                    "else all cores); a fixed N gives bitwise the same "
                    "results, other N agree to round-off")
        ->type_name("N");
    }

    void
    declare_run(CLI::App &app, CommandLine &c)
    {
      auto *run = app.add_subcommand(
        "run",
        "Runs a scene; results go to DIR (default: output/directory, or "
        "results/<scene name>): summary.json, CSV curves, PVD/VTU, PNG");
      run->add_option("scene", c.run.scene, "The scene file")
        ->type_name("SCENE.prm");
      run->add_option("--output", c.run.output, "Output folder of the run")
        ->type_name("DIR");
      run
        ->add_option("--set",
                     c.run.sets,
                     "Overrides parameter P (path sub/sub/name) with V, after "
                     "the scene file; may be repeated")
        ->type_name("P=V")
        ->allow_extra_args(false);
      declare_run_options(run, c);
      run->add_flag("--force",
                    c.run.force,
                    "Write into an output folder that holds another scene's "
                    "results (they are removed)");
      run->add_flag("--quiet", c.run.quiet, "No progress line");
    }

    void
    declare_resume(CLI::App &app, CommandLine &c)
    {
      auto *resume = app.add_subcommand(
        "resume",
        "Continues the stopped run in DIR from DIR/checkpoint.ckpt with the "
        "parameters saved in it, and writes the outputs of the whole run "
        "(one thread: an uninterrupted run's files, bit for bit)");
      resume->add_option("folder", c.resume.folder, "The run's output folder")
        ->type_name("DIR");
      declare_run_options(resume, c);
      resume->add_flag("--quiet", c.resume.quiet, "No progress line");
    }

    void
    declare_print_parameters(CLI::App &app, CommandLine &c)
    {
      auto *print = app.add_subcommand(
        "print-parameters",
        "Prints every parameter of the scene's type with its value, default, "
        "allowed values and documentation (itself a valid scene file)");
      print->add_option("scene", c.print.scene, "The scene file (optional)")
        ->type_name("SCENE.prm");
      print->add_option("--set", c.print.sets, "As for run")
        ->type_name("P=V")
        ->allow_extra_args(false);
    }

    void
    declare_weibull(CLI::App &app, CommandLine &c)
    {
      auto *weibull = app.add_subcommand(
        "weibull",
        "Weibull statistics (regression and maximum likelihood with 95 % "
        "intervals, Kolmogorov-Smirnov test: exact up to 200 values, "
        "asymptotic above) of one column of positive strengths; writes "
        "weibull.json, weibull.png and summary.json");
      weibull->add_option("file", c.weibull.file, "The CSV file")
        ->type_name("FILE.csv");
      weibull
        ->add_option("--column",
                     c.weibull.column,
                     "The column (default: the only one, or sigma_f_Pa)")
        ->type_name("NAME");
      weibull->add_option("--output", c.weibull.output, "Output folder")
        ->type_name("DIR");
      weibull->add_flag("--force",
                        c.weibull.force,
                        "Write into an output folder that holds another "
                        "run's results (they are removed)");
      weibull
        ->add_option("--plotting-position",
                     c.plotting,
                     "mean rank | median rank | hazen")
        ->type_name("P");
    }

    void
    declare_study(CLI::App &app, CommandLine &c)
    {
      auto *study = app.add_subcommand(
        "study",
        "Runs the variants of a base scene (one at a time, timed; --jobs N "
        "runs N at once, untimed) and writes study.csv, study.json and "
        "error_vs_time.png: error against the reference variant and "
        "wall-clock, Pareto front marked");
      study->add_option("file", c.study.file, "The study file")
        ->type_name("STUDY.prm");
      study->add_option("--output", c.study.output, "Output folder")
        ->type_name("DIR");
      study->add_option("--jobs", c.jobs, "Variants run at once (1 to 256)")
        ->type_name("N");
      study
        ->add_option("--threads",
                     c.threads,
                     "Threads of each run, 1 to 1024 (default: 1 when runs "
                     "share the machine, --jobs or MPI ranks > 1, else the "
                     "run's default); the same N gives the same runs "
                     "whatever the split over jobs and ranks")
        ->type_name("N");
      study->add_option("--base", c.study.base, "Replaces the base scene")
        ->type_name("SCENE.prm");
      study->add_option("--set", c.study.sets, "Applies to every variant")
        ->type_name("P=V")
        ->allow_extra_args(false);
      study->add_flag("--reuse",
                      c.study.reuse,
                      "A variant that a run of the same command finished "
                      "(status ok) is read back, not run again");
      study->add_flag("--quiet", c.study.quiet, "No progress lines");
    }

    /// The commands and options (the one place they are declared).
    void
    declare(CLI::App &app, CommandLine &c)
    {
      app.allow_extras();
      app.set_version_flag("--version", version_text(), "Print the version");
      declare_run(app, c);
      declare_resume(app, c);
      declare_print_parameters(app, c);
      declare_weibull(app, c);
      declare_study(app, c);
      for (auto *s : app.get_subcommands({}))
        s->allow_extras();
    }

    /// "rockfill run SCENE.prm [--output DIR] [--set P=V]... [--quiet]",
    /// from the declarations.
    std::string
    synopsis(const CLI::App &s)
    {
      std::string line = "rockfill " + s.get_name();
      for (const CLI::Option *o : s.get_options())
        {
          if (o->get_name() == "--help")
            continue;
          if (o->get_positional())
            {
              // the scene of print-parameters is optional
              line += s.get_name() == "print-parameters" ?
                        " [" + o->get_type_name() + "]" :
                        " " + o->get_type_name();
              continue;
            }
          std::string item = o->get_name();
          if (o->get_items_expected_max() > 0)
            item += " " + o->get_type_name();
          line += " [" + item + "]";
          if (o->get_items_expected_max() > 0 && o->get_lnames()[0] == "set")
            line += "...";
        }
      return line;
    }

    std::string
    usage(const CLI::App &app)
    {
      std::ostringstream u;
      u << version_text() << "\nUsage:\n";
      for (const CLI::App *s : app.get_subcommands({}))
        u << "  " << synopsis(*s) << "\n";
      u << "  rockfill --help | --version\n\n";
      for (const CLI::App *s : app.get_subcommands({}))
        u << s->help() << "\n";
      u << "Exit status: 0 ok, 1 run failed (see summary.json), 2 bad input, "
           "128 + signal number when stopped by SIGINT or SIGTERM "
           "(summary.json says interrupted and names the checkpoint to "
           "resume from).\n";
      return u.str();
    }

    /// The least --checkpoint-every: a checkpoint costs a copy of the whole
    /// model, so a tiny interval would write one at every step.
    constexpr double min_checkpoint_every_s = 1.0;

    /// A finite number of seconds >= min_checkpoint_every_s, or an error
    /// line.
    double
    seconds_option(const std::string &v, ErrorList &errors)
    {
      const auto x = dem::parse_finite(v);
      if (!x || !(*x >= min_checkpoint_every_s))
        errors.add("--checkpoint-every = '" + v +
                   "': allowed: a finite number of wall-clock seconds >= 1");
      return x.value_or(0.0);
    }

    /// A whole number in [lo, hi], or an error line.
    long
    count_option(const std::string &name,
                 const std::string &v,
                 const long         lo,
                 const long         hi,
                 ErrorList         &errors)
    {
      // decimal digits only: no sign, blanks, exponent or hex
      const auto parsed = dem::parse_count(v);
      const long n = parsed && *parsed <= static_cast<unsigned long long>(hi) ?
                       static_cast<long>(*parsed) :
                       lo - 1;
      if (n < lo || n > hi)
        errors.add(name + " = '" + v + "': allowed: a whole number from " +
                   std::to_string(lo) + " to " + std::to_string(hi));
      return n;
    }

    /// The arguments no option took: unknown options, extra arguments.
    void
    check_extras(const CLI::App &s, const std::string &one, ErrorList &errors)
    {
      const auto rest = s.remaining();
      for (std::size_t k = 0; k < rest.size(); ++k)
        {
          const std::string &a    = rest[k];
          const std::string  name = a.substr(0, a.find('='));
          if (s.get_name() == "resume" &&
              (name == "--output" || name == "--set" || name == "--force"))
            {
              errors.add("option " + name +
                         " is not allowed for 'resume': a resumed run keeps "
                         "its folder and parameters");
              k += name != "--force" && name == a; // its value
            }
          else if (!a.empty() && a[0] == '-')
            errors.add("unknown option '" + a + "' for '" + s.get_name() +
                       "'; try 'rockfill " + s.get_name() + " --help'");
          else
            errors.add("unexpected argument '" + a + "' (one " + one +
                       " only)");
        }
    }

    /// Checks what the parse left to us; throws every problem at once.
    void
    validate(const CLI::App &app, const CLI::App &s, CommandLine &c)
    {
      ErrorList         errors;
      const std::string name = s.get_name();
      for (const auto &a : app.remaining())
        errors.add(a.rfind("-", 0) == 0 ?
                     "unknown option '" + a + "'; try 'rockfill --help'" :
                     "unknown command '" + a +
                       "'; allowed: run, resume, print-parameters, weibull, "
                       "study, --help, --version");
      const std::string what = name == "weibull" ? "CSV file" :
                               name == "study"   ? "study file" :
                               name == "resume"  ? "folder" :
                                                   "scene file";
      check_extras(s, what, errors);
      if (name == "run" && c.run.scene.empty())
        errors.add("'rockfill run' needs a scene file: rockfill run SCENE.prm");
      if (name == "resume" && c.resume.folder.empty())
        errors.add("'rockfill resume' needs the output folder of a stopped "
                   "run: rockfill resume DIR");
      if (name == "weibull" && c.weibull.file.empty())
        errors.add("'rockfill weibull' needs a CSV file: rockfill weibull "
                   "FILE.csv [--column NAME]");
      if (name == "study" && c.study.file.empty())
        errors.add(
          "'rockfill study' needs a study file: rockfill study STUDY.prm");
      if (!c.checkpoint_every.empty())
        c.run.checkpoint_every_s = c.resume.checkpoint_every_s =
          seconds_option(c.checkpoint_every, errors);
      if (!c.threads.empty())
        {
          const unsigned n =
            count_option("--threads", c.threads, 1, 1024, errors);
          dem::set_n_threads(n);
          c.study.threads = n;
        }
      if (!c.jobs.empty())
        c.study.jobs = count_option("--jobs", c.jobs, 1, 256, errors);
      if (name == "weibull")
        try
          {
            c.weibull.plotting = plotting_position_from_string(c.plotting);
          }
        catch (const std::invalid_argument &)
          {
            errors.add("--plotting-position '" + c.plotting +
                       "': allowed: mean rank, median rank, hazen");
          }
      errors.throw_if_any();
    }

    std::string
    joined(int argc, char **argv)
    {
      std::string s;
      for (int k = 0; k < argc; ++k)
        s += (k ? " " : "") + std::string(argv[k]);
      return s;
    }

    /// The rockfill executable that runs a study's variants.
    std::string
    this_executable(const char *argv0)
    {
      std::error_code   ec;
      const std::string exe =
        std::filesystem::read_symlink("/proc/self/exe", ec).string();
      return ec || exe.empty() ? std::string(argv0) : exe;
    }

    int
    dispatch(const CLI::App &s, CommandLine &c, const RunHooks &hooks)
    {
      const std::string name = s.get_name();
      if (name == "run")
        return run_command(c.run, hooks);
      if (name == "resume")
        return resume_command(c.resume, hooks);
      if (name == "print-parameters")
        return print_parameters_command(c.print);
      if (name == "weibull")
        return run_weibull_command(c.weibull);
      return run_study(c.study);
    }

    /// A structural problem of the command line in our words.
    std::string
    parse_problem(const CLI::ParseError &e)
    {
      const std::string what = e.what();
      // "--set: 1 required TEXT missing"
      const auto colon = what.find(':');
      if (dynamic_cast<const CLI::ArgumentMismatch *>(&e) &&
          colon != std::string::npos)
        return "option " + what.substr(0, colon) + " needs a value";
      return what;
    }
  } // namespace

  int
  cli_main(int argc, char **argv, const RunHooks &hooks)
  {
    CLI::App    app("rockfill: a bonded-clump DEM coupled to deal.II FE walls",
                 "rockfill");
    CommandLine c;
    declare(app, c);
    try
      {
        if (argc < 2)
          throw InputError("no command given; try 'rockfill --help'");
        try
          {
            app.parse(argc, argv);
          }
        catch (const CLI::CallForHelp &)
          {
            const auto subs = app.get_subcommands();
            std::cout << (subs.empty() ? usage(app) : subs.front()->help());
            return 0;
          }
        catch (const CLI::CallForVersion &)
          {
            std::cout << version_text() << "\n";
            return 0;
          }
        catch (const CLI::ParseError &e)
          {
            throw InputError(parse_problem(e));
          }
        const auto subs = app.get_subcommands();
        if (subs.empty())
          {
            ErrorList errors;
            for (const auto &a : app.remaining())
              errors.add("unknown command '" + a +
                         "'; allowed: run, resume, print-parameters, "
                         "weibull, study, --help, --version");
            errors.throw_if_any();
            throw InputError("no command given; try 'rockfill --help'");
          }
        validate(app, *subs.front(), c);
        c.run.command_line = c.resume.command_line = c.study.command_line =
          c.weibull.command_line                   = joined(argc, argv);
        c.study.executable                         = this_executable(argv[0]);
        return dispatch(*subs.front(), c, hooks);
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
