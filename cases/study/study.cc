// The error-against-run-time study: variants of a base scene run as
// separate `rockfill run` processes, compared with a reference variant.
// run_study() takes the steps of study_steps.h in order.
#include <cases/study/study.h>
#include <cases/study/study_steps.h>

#include <cases/input/input_error.h>
#include <cases/input/scene_file.h>
#include <cases/io/output_folder.h>

#include <filesystem>
#include <iostream>
#include <memory>

namespace rockfill::cases
{
  namespace fs = std::filesystem;
  using study::Study;

  namespace
  {
    /// The study file read, --set added and every variant's scene checked;
    /// --jobs replaces the study file's parallel jobs; the threads of each
    /// run settled.
    Study
    prepared_study(const StudyOptions &o, const study::Ranks &ranks)
    {
      std::vector<Assignment> sets;
      for (const auto &text : o.sets)
        sets.push_back(parse_override(text));
      Study st = study::read_study(o.file, o.base);
      // --set: after the study's own 'all variants' overrides
      st.common.insert(st.common.end(), sets.begin(), sets.end());
      study::validate(st);
      if (o.jobs > 0)
        st.jobs = o.jobs;
      // runs that share the machine get one thread each (several
      // multithreaded runs on the same cores wait at every barrier)
      st.ranks   = ranks.size;
      st.threads = o.threads > 0                 ? o.threads :
                   st.jobs > 1 || ranks.size > 1 ? 1 :
                                                   0;
      return st;
    }

    /// --output, else study/output directory, else results/<study name>
    std::string
    output_directory(const StudyOptions &o, const Study &st)
    {
      if (!o.output.empty())
        return o.output;
      if (!st.output.empty())
        return st.output;
      // no text of the study file makes it write outside results/
      require_folder_name(st.name,
                          "parameter 'study/name' (default: the study "
                          "file's name)");
      return (fs::path("results") / st.name).string();
    }

    std::unique_ptr<OutputFolder>
    open_output_folder(const std::string &out_dir)
    {
      try
        {
          return std::make_unique<OutputFolder>(out_dir);
        }
      catch (const std::exception &e)
        {
          throw InputError(std::string("--output/study/output directory: ") +
                           e.what());
        }
    }

    /// A variant's folder that `rockfill run` would refuse (another
    /// scene's results, foreign files) is refused before any variant runs.
    void
    check_variant_folders(const Study &st, const std::string &out)
    {
      ErrorList errors;
      for (const auto &v : st.variants)
        try
          {
            OutputFolder::check_reusable(
              (fs::path(out) / "variants" / v.folder).string(),
              v.scene_name,
              v.scene_type,
              false);
          }
        catch (const InputError &e)
          {
            for (const auto &l : e.lines())
              errors.add("variant '" + v.name + "': " + l);
          }
      errors.throw_if_any();
    }

    void
    announce(const Study &st, const bool timed, const study::Ranks &ranks)
    {
      std::cout << "rockfill study: "
                << (st.ensemble() ?
                      std::to_string(st.groups.size()) + " variants x " +
                        std::to_string(st.replicates) + " replicates (" +
                        st.replicate_mode + ", " +
                        std::to_string(st.variants.size()) + " runs)" :
                      std::to_string(st.variants.size()) + " variants")
                << " of " << st.base_scene << " (" << st.base_type
                << "), reference '" << st.reference << "', metric " << st.metric
                << " (" << st.measure << ")\nrockfill study: "
                << (timed ?
                      "variants run one at a time, so that their wall-clocks "
                      "are comparable" :
                      "variants run " + std::to_string(st.jobs) + " at a time" +
                        (ranks.size > 1 ?
                           " on each of " + std::to_string(ranks.size) +
                             " MPI ranks" :
                           std::string()) +
                        ": wall-clocks are NOT comparable (untimed; "
                        "cpu_time_s is)")
                << "\n"
                << std::flush;
    }
  } // namespace

  namespace
  {
    /// The study's status from its variants: interrupted by a signal,
    /// failed (a variant or its error), or ok.
    void
    settle_status(Study &st)
    {
      st.status = "ok";
      for (const auto &v : st.variants)
        if (!v.ok || !v.error_failure.empty())
          st.status = "failed";
      if (st.stop_signal != 0)
        st.status = "interrupted";
    }

    void
    write_failed_study(Study              &st,
                       OutputFolder       &folder,
                       const bool          timed,
                       const StudyOptions &o,
                       const std::string  &reason)
    {
      try
        {
          study::compute_errors(st, folder.path());
          st.status = "failed";
          st.reason = reason;
          study::write_outputs(st, folder, timed, o.command_line, o.executable);
        }
      catch (const std::exception &)
        {
          // the reason is on stderr; the folder takes no file
        }
    }

    /// Exit status: 128 + the signal (as `rockfill run`), 1 failed, 0 ok.
    int
    exit_status(const Study &st)
    {
      return st.status == "interrupted" ? 128 + st.stop_signal :
             st.status == "failed"      ? 1 :
                                          0;
    }
  } // namespace

  namespace
  {
    /// Rank 0 opens the output folder; false on the other ranks if it
    /// could not (rank 0 throws why).
    bool
    open_on_root(const std::string             &out,
                 const study::Ranks            &ranks,
                 std::unique_ptr<OutputFolder> &folder)
    {
      if (ranks.root())
        try
          {
            folder = open_output_folder(out);
          }
        catch (...)
          {
            study::broadcast_from_root(ranks, 0);
            throw;
          }
      return study::broadcast_from_root(ranks, 1) == 1;
    }

    /// This rank's runs; a runtime failure stops every rank (on one rank
    /// study.json says why).
    void
    run_share(Study              &st,
              const study::Ranks &ranks,
              const StudyOptions &o,
              OutputFolder       *folder,
              const std::string  &out_dir,
              const bool          timed)
    {
      try
        {
          study::run_variants(
            st, ranks, o.executable, out_dir, o.quiet, o.reuse);
        }
      catch (const std::exception &e)
        {
          study::abort_all_ranks(ranks, e.what());
          write_failed_study(st, *folder, timed, o, e.what());
          throw std::runtime_error(std::string("study stopped: ") + e.what());
        }
    }

    /// On rank 0, once every run ended: the errors, the status, the files
    /// and the table; the exit status.
    int
    finish_on_root(Study              &st,
                   OutputFolder       &folder,
                   const bool          timed,
                   const StudyOptions &o)
    {
      try
        {
          study::compute_errors(st, folder.path());
          settle_status(st);
          study::write_outputs(st, folder, timed, o.command_line, o.executable);
        }
      catch (const std::exception &e)
        {
          // a runtime failure (a folder that cannot be made, a disk full):
          // study.json says so if it can still be written; exit status 1
          write_failed_study(st, folder, timed, o, e.what());
          throw std::runtime_error(std::string("study stopped: ") + e.what());
        }
      study::print_results(st, timed, folder.path());
      return exit_status(st);
    }
  } // namespace

  int
  run_study(const StudyOptions &o)
  {
    const auto         mpi   = MpiSession::start_if_launched();
    const study::Ranks ranks = {mpi_place()};
    Study              st    = prepared_study(o, ranks);
    const bool         timed = st.jobs == 1 && ranks.size == 1;
    const auto         out   = output_directory(o, st);
    check_variant_folders(st, out);

    // --- from here on, things are written --------------------------------
    std::unique_ptr<OutputFolder> folder;
    if (!open_on_root(out, ranks, folder))
      return 2; // rank 0 reports why
    if (!o.quiet && ranks.root())
      announce(st, timed, ranks);
    run_share(
      st, ranks, o, folder.get(), ranks.root() ? folder->path() : out, timed);
    study::share_run_outcomes(st, ranks);
    int status = 1;
    if (ranks.root())
      try
        {
          status = finish_on_root(st, *folder, timed, o);
        }
      catch (...)
        {
          study::broadcast_from_root(ranks, status);
          throw;
        }
    return study::broadcast_from_root(ranks, status);
  }
} // namespace rockfill::cases
