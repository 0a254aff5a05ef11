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
    /// --jobs replaces the study file's parallel jobs.
    Study
    prepared_study(const StudyOptions &o)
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
    announce(const Study &st, const bool timed)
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
                      "variants run " + std::to_string(st.jobs) +
                        " at a time: wall-clocks are NOT comparable (untimed)")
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

  int
  run_study(const StudyOptions &o)
  {
    Study      st    = prepared_study(o);
    const bool timed = st.jobs == 1;
    const auto out   = output_directory(o, st);
    check_variant_folders(st, out);

    // --- from here on, things are written --------------------------------
    const auto        folder  = open_output_folder(out);
    const std::string out_dir = folder->path();
    if (!o.quiet)
      announce(st, timed);
    try
      {
        study::run_variants(st, o.executable, out_dir, o.quiet, o.reuse);
        study::compute_errors(st, out_dir);
        settle_status(st);
        study::write_outputs(st, *folder, timed, o.command_line, o.executable);
      }
    catch (const std::exception &e)
      {
        // a runtime failure (a folder that cannot be made, a disk full):
        // study.json says so if it can still be written; exit status 1
        write_failed_study(st, *folder, timed, o, e.what());
        throw std::runtime_error(std::string("study stopped: ") + e.what());
      }
    study::print_results(st, timed, out_dir);
    return exit_status(st);
  }
} // namespace rockfill::cases
