// `rockfill resume DIR`: the stopped run of DIR continues from its
// checkpoint, with the parameters saved in it.
#include <cases/app/commands.h>
#include <cases/app/loaded_scene.h>
#include <cases/app/run_execution.h>
#include <cases/input/input_error.h>

#include <filesystem>

namespace rockfill::cases
{
  namespace
  {
    /// The scene facts of the stopped run.
    SceneInfo
    scene_info(const RunRecord &r, const bool quiet)
    {
      SceneInfo info;
      info.file      = r.scene_file;
      info.directory = r.scene_directory;
      info.name      = r.scene_name;
      info.seed      = r.seed;
      info.plots     = r.plots;
      info.progress  = r.progress && !quiet;
      return info;
    }
  } // namespace

  int
  resume_command(const ResumeOptions &o, const RunHooks &hooks)
  {
    using Clock             = std::chrono::steady_clock;
    const auto        start = RunStart::now();
    const std::string dir   = o.folder;
    std::error_code   ec;
    if (!std::filesystem::is_directory(dir, ec))
      throw InputError(
        "'rockfill resume " + dir + "': '" + dir +
        "' is not a folder (the output folder of a stopped run)");
    const std::string path =
      (std::filesystem::path(dir) / "checkpoint.ckpt").string();
    RunRecord   r;
    Json        summary;
    StageCursor cursor;
    std::string state;
    Checkpointing::read(path, r, summary, cursor, state);

    LoadedScene s;
    s.load(r.scene_type, r.assignments);
    const SceneInfo info = scene_info(r, o.quiet);
    r.progress           = info.progress;
    s.scene->parse_parameters(s.prm);
    s.scene->prepare(info);
    const double prepare_s =
      std::chrono::duration<double>(Clock::now() - start.wall).count();

    OutputFolder folder(dir);
    folder.before_rename = hooks.before_rename;
    // temporaries of the stopped (or killed) run: never results
    for (const auto &e : std::filesystem::directory_iterator(dir, ec))
      if (e.is_regular_file() && e.path().extension() == ".tmp")
        std::filesystem::remove(e.path(), ec);
    ++r.n_resumes;
    if (o.checkpoint_every_s > 0)
      r.every_s = o.checkpoint_every_s;
    summary["status"]         = "running";
    summary["reason"]         = nullptr;
    summary["resumed"]        = r.n_resumes;
    summary["resume_command"] = o.command_line;
    Checkpointing ckpt(path, r, summary);
    ckpt.supported = true;
    ckpt.hooks     = hooks;
    ckpt.set_resume(std::move(cursor), std::move(state));
    return execute_run(s, info, folder, summary, &ckpt, start, prepare_s);
  }
} // namespace rockfill::cases
