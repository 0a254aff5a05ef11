// `rockfill run SCENE.prm`: a new run of a scene into its output folder.
#include <cases/app/commands.h>
#include <cases/app/loaded_scene.h>
#include <cases/app/run_execution.h>
#include <cases/input/input_error.h>
#include <cases/io/output_folder.h>
#include <cases/scenes/registry.h>

#include <cstdlib>
#include <filesystem>
#include <memory>

namespace rockfill::cases
{
  namespace
  {
    /// A scene without checkpoints refuses --checkpoint-every.
    void
    check_checkpoint_option(const RunOptions &o, const LoadedScene &s)
    {
      if (o.checkpoint_every_s <= 0 || s.scene->supports_checkpoints())
        return;
      std::string with;
      for (const auto &t : scene_types())
        if (create_scene(t)->supports_checkpoints())
          with += (with.empty() ? "" : ", ") + t;
      throw InputError(
        "--checkpoint-every: scene type '" + s.type +
        "' has no checkpoints (scene types with them: " + with +
        "); run it without --checkpoint-every (the scenes without "
        "checkpoints are the short ones: one crushing test or a "
        "120-test campaign takes seconds, a box scene minutes, so "
        "an interrupted run is simply run again)");
    }

    /// The scene's name, seed, folder and output settings; the output
    /// folder's path.
    SceneInfo
    scene_info(const RunOptions &o, const LoadedScene &s, std::string &out_dir)
    {
      SceneInfo info;
      info.file      = o.scene;
      info.directory = std::filesystem::path(o.scene).parent_path().string();
      info.name      = s.common.name;
      info.seed      = s.common.seed;
      if (info.name.empty())
        info.name = std::filesystem::path(o.scene).stem().string();
      out_dir       = s.common.directory;
      info.plots    = s.common.plots;
      info.progress = s.common.progress && !o.quiet;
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
      return info;
    }

    /// scene/name (or, if it is empty, the scene file's name when it
    /// names the folder results/<name>) is one safe folder name: no
    /// input text makes a run write outside results/.
    void
    check_scene_name(const RunOptions &o, const LoadedScene &s)
    {
      if (!s.common.name.empty())
        require_folder_name(s.common.name, "parameter 'scene/name'");
      else if (o.output.empty() && s.common.directory.empty())
        require_folder_name(std::filesystem::path(o.scene).stem().string(),
                            "scene file '" + o.scene +
                              "': its name (scene/name is empty)");
    }

    /// summary.json as the run starts.
    Json
    initial_summary(const RunOptions  &o,
                    const SceneInfo   &info,
                    const LoadedScene &s)
    {
      Json j          = Json::object();
      j["program"]    = "rockfill";
      j["version"]    = version_text();
      j["status"]     = "running";
      j["scene"]      = {{"file", o.scene},
                         {"name", info.name},
                         {"type", s.type},
                         {"seed", info.seed}};
      j["command"]    = o.command_line;
      j["parameters"] = Json::parse(parameters_as_json(s.prm));
      j["warnings"]   = Json::array();
      return j;
    }

    /// The checkpoints of a scene that has them (a worker rank writes none).
    std::unique_ptr<Checkpointing>
    make_checkpoints(const RunOptions   &o,
                     const SceneInfo    &info,
                     const LoadedScene  &s,
                     const OutputFolder &folder,
                     Json               &summary,
                     const RunHooks     &hooks)
    {
      if (!s.scene->supports_checkpoints() || info.mpi_worker)
        return nullptr;
      RunRecord r;
      r.scene_type = s.type;
      r.scene_file = o.scene;
      r.scene_directory =
        std::filesystem::absolute(o.scene).parent_path().string();
      r.scene_name  = info.name;
      r.seed        = info.seed;
      r.plots       = info.plots;
      r.progress    = info.progress;
      r.every_s     = o.checkpoint_every_s;
      r.assignments = s.assignments;
      auto ckpt =
        std::make_unique<Checkpointing>(folder.file("checkpoint.ckpt"),
                                        std::move(r),
                                        summary);
      ckpt->supported = true;
      ckpt->hooks     = hooks;
      return ckpt;
    }
  } // namespace

  int
  run_command(const RunOptions &o, const RunHooks &hooks)
  {
    using Clock       = std::chrono::steady_clock;
    const auto  start = RunStart::now();
    LoadedScene s;
    s.load(o.scene, o.sets);
    check_checkpoint_option(o, s);
    std::string     out_dir;
    const SceneInfo info = scene_info(o, s, out_dir);
    // the name's problem is reported with those of the other parameters
    ErrorList errors;
    errors.collect([&] { check_scene_name(o, s); });
    errors.collect([&] { s.scene->parse_parameters(s.prm); });
    errors.throw_if_any();
    s.scene->prepare(info);
    const double prepare_s =
      std::chrono::duration<double>(Clock::now() - start.wall).count();
    // another scene's results are not overwritten without --force
    if (!info.mpi_worker)
      OutputFolder::check_reusable(out_dir, info.name, s.type, o.force);

    // --- from here on, things are written --------------------------------
    std::unique_ptr<OutputFolder> folder;
    try
      {
        folder = std::make_unique<OutputFolder>(out_dir, !info.mpi_worker);
      }
    catch (const std::exception &e)
      {
        throw InputError(std::string("--output/output directory: ") + e.what());
      }
    folder->before_rename = hooks.before_rename;
    folder->clear_earlier_results();
    Json summary = initial_summary(o, info, s);
    auto ckpt    = make_checkpoints(o, info, s, *folder, summary, hooks);
    return execute_run(s, info, *folder, summary, ckpt.get(), start, prepare_s);
  }
} // namespace rockfill::cases
